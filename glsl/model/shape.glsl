// Shape by height: the coverage that admits cloud changes with the height fraction h,
// so that a column is not its coverage blob pulled upward.
//
//   anvil:  c_a = c^e(h),  e(h) = 1 - 0.75 anvil_bias smoothstep(0.6, 0.9, h)
//           (tall clouds spread at the top: the soft margin of a blob rises toward 1)
//   domes:  c_h = saturate((c_a - s h^2) / (1 - s h^2)),  s = coverage_shape
//           (the threshold rises with height: the margin drops out first, the core last)
//
// With both at 0 c_h = c, the talk's plain model. A short cloud never reaches h = 0.6,
// so the anvil acts only on the tall ones.
//
// Reference: A. Schneider, "Real-Time Volumetric Cloudscapes", GPU Pro 7 (2016): coverage
// shaped by height and the anvil bias; three-clouds' sampleWeather (a threshold rising with height).

#include "params.glsl"
#include "../common/math.glsl"

// The anvil's exponent at height fraction h (1: no spreading).
float anvilExponent(float h) {
    return 1.0 - 0.75 * u_anvilBias * smoothstep(0.6, 0.9, h);
}

// Coverage c (coverageFromNoise) shaped with the anvil's spread of height fraction hSpread and the
// domes' threshold of height fraction hThreshold (the same h for a sample; see shapedCoverageBound).
float shapedCoverageAt(float c, float hSpread, float hThreshold) {
    hSpread = saturate(hSpread);
    hThreshold = saturate(hThreshold);
    float spread = u_anvilBias > 0.0 && c > 0.0 ? pow(c, anvilExponent(hSpread)) : c;
    float threshold = u_coverageShape * hThreshold * hThreshold;
    return saturate((spread - threshold) / max(1.0 - threshold, 1e-4));
}

// Coverage c (coverageFromNoise) at height fraction h, shaped into domes and anvils.
// SHAPED_COVERAGE (schema.defines): 1 when either term is above 0; at 0 the terms are compiled
// out, the talk's model bit for bit (behind a uniform test llvmpipe paid 15 % of the frame).
float shapedCoverage(float c, float h) {
#if SHAPED_COVERAGE
    return shapedCoverageAt(c, h, h);
#else
    return c;
#endif
}

// The most shapedCoverage(c, h) takes for h in [lo, hi]: the spread grows with h (c <= 1, so a
// smaller exponent raises it), the threshold with h too and the result falls as it rises, so the
// bound takes the spread at hi and the threshold at lo (the path tracer's majorant, glsl/truth).
float shapedCoverageBound(float c, float lo, float hi) {
#if SHAPED_COVERAGE
    return shapedCoverageAt(c, hi, lo);
#else
    return c;
#endif
}
