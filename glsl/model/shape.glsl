// Shape by height: the coverage that admits cloud changes with the height fraction h,
// so that a column is not its coverage blob pulled upward.
//
//   anvil:  c_a = c^e(h),  e(h) = 1 - 0.75 anvil_bias smoothstep(0.6, 0.9, h)
//           (tall clouds spread at the top: the soft margin of a blob rises toward 1)
//   domes:  c_h = saturate((c_a - t(h)) / (1 - t(h))),  t(h) = s h^2 (1 - anvil_bias smoothstep(0.6, 0.9, h)),
//           s = coverage_shape (the threshold rises with height: the margin drops out first, the
//           core last; where the anvil spreads, the threshold gives way, so a tower that narrows
//           into a dome can still open into an anvil above it)
//
// With both at 0 c_h = c, the talk's plain model. A short cloud never reaches h = 0.6,
// so the anvil acts only on the tall ones.
//
// Reference: A. Schneider, "Real-Time Volumetric Cloudscapes", GPU Pro 7 (2016): coverage
// shaped by height and the anvil bias; three-clouds' sampleWeather (a threshold rising with height).

#include "params.glsl"
#include "../common/math.glsl"

// The anvil's share at height fraction h, anvil_bias smoothstep(0.6, 0.9, h). ANVIL (schema.defines): 1
// when anvil_bias is above 0; at 0 the anvil is compiled out, as SHAPED_COVERAGE compiles out both
// terms (below), so that the domes alone do not pay a power and a smoothstep at every sample.
float anvilShare(float h) {
#if ANVIL
    return u_anvilBias * smoothstep(0.6, 0.9, h);
#else
    return 0.0;
#endif
}

// The anvil's exponent at height fraction h (1: no spreading).
float anvilExponent(float h) {
    return 1.0 - 0.75 * anvilShare(h);
}

// The domes' coverage threshold at height fraction h: it rises with h and gives way where the anvil spreads.
float domeThreshold(float h) {
    return u_coverageShape * h * h * (1.0 - anvilShare(h));
}

// Coverage c (coverageFromNoise) shaped with the anvil's spread of height fraction hSpread and the
// domes' threshold t (domeThreshold; the same h for a sample, see shapedCoverageBound).
float shapedCoverageAt(float c, float hSpread, float threshold) {
    hSpread = saturate(hSpread);
#if ANVIL
    float spread = c > 0.0 ? pow(c, anvilExponent(hSpread)) : c;
#else
    float spread = c;
#endif
    return saturate((spread - threshold) / max(1.0 - threshold, 1e-4));
}

// Coverage c (coverageFromNoise) at height fraction h, shaped into domes and anvils.
// SHAPED_COVERAGE (schema.defines): 1 when either term is above 0; at 0 the terms are compiled
// out, the talk's model bit for bit (behind a uniform test llvmpipe paid 15 % of the frame).
float shapedCoverage(float c, float h) {
#if SHAPED_COVERAGE
    return shapedCoverageAt(c, h, domeThreshold(saturate(h)));
#else
    return c;
#endif
}

// The most shapedCoverage(c, h) takes for h in [lo, hi] (the path tracer's majorant, glsl/truth):
// the spread grows with h (c <= 1, so a smaller exponent raises it), so it is taken at hi; the
// result falls as the threshold rises, so it takes a lower bound of the threshold over [lo, hi].
// Below 0.6 the threshold rises with h (its least value is at lo); above, where the anvil gives
// way, it can fall and rise again, but never below s 0.6^2 (1 - anvil_bias).
float shapedCoverageBound(float c, float lo, float hi) {
#if SHAPED_COVERAGE
    lo = saturate(lo);
    hi = saturate(hi);
    float least = domeThreshold(lo);
    if (hi > 0.6) least = min(least, u_coverageShape * 0.36 * (1.0 - u_anvilBias));
    return shapedCoverageAt(c, hi, least);
#else
    return c;
#endif
}
