// Height gradients: potential density by altitude fraction h of the layer, one
// gradient per cloud type, interpolated by type (0 stratus, 1 cumulus).
// Each gradient is a trapezoid given by four fractions (rise start, rise end,
// fall start, fall end):
//
//   g(h) = smoothstep(r0, r1, h) * (1 - smoothstep(f0, f1, h))
//   height_gradient(type, h) = mix(g_stratus(h), g_cumulus(h), type)
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero Dawn", SIGGRAPH 2015.

#include "params.glsl"
#include "../common/math.glsl"

// smoothstep(e0, e1, x) given s = 1 / (e1 - e0): no division at every sample.
float smoothstepScaled(float e0, float s, float x) {
    float t = saturate((x - e0) * s);
    return t * t * (3.0 - 2.0 * t);
}

// inverse: the reciprocals of the rise's and the fall's widths, each at least 1e-4
// (u_stratusGradientInverse, u_cumulusGradientInverse: schema.DERIVED_UNIFORMS).
float trapezoid(vec4 g, vec2 inverse, float h) {
    return smoothstepScaled(g.x, inverse.x, h) * (1.0 - smoothstepScaled(g.z, inverse.y, h));
}

float heightGradient(float type, float h) {
    if (h < 0.0 || h > 1.0) return 0.0;
    return mix(trapezoid(u_stratusGradient, u_stratusGradientInverse, h),
               trapezoid(u_cumulusGradient, u_cumulusGradientInverse, h), type);
}

// The most trapezoid(g, inverse, h) takes for h in [lo, hi]: it rises, stays at 1, then falls, so its
// largest value on an interval is at the point of the interval nearest its plateau's middle.
float trapezoidMax(vec4 g, vec2 inverse, float lo, float hi) {
    return trapezoid(g, inverse, clamp(0.5 * (max(g.y, g.x + 1e-4) + g.z), lo, hi));
}

// The most heightGradient(type, h) takes for any type and h in [lo, hi] (a mix lies between its ends).
float heightGradientBound(float lo, float hi) {
    if (hi < 0.0 || lo > 1.0) return 0.0;
    lo = max(lo, 0.0);
    hi = min(hi, 1.0);
    return max(trapezoidMax(u_stratusGradient, u_stratusGradientInverse, lo, hi),
               trapezoidMax(u_cumulusGradient, u_cumulusGradientInverse, lo, hi));
}

// The x in [0, 1] where smoothstep(0, 1, x) = y: the cubic 3x^2 - 2x^3 inverted.
float smoothstepInverse(float y) {
    return 0.5 - sin(asin(1.0 - 2.0 * saturate(y)) / 3.0);
}

// The greatest height fraction at which trapezoid g (trapezoid, above) can exceed
// level (in [0, 1)): its fall 1 - smoothstep(f0, f1, h) must.
float trapezoidTop(vec4 g, vec2 inverse, float level) {
    return g.z + smoothstepInverse(1.0 - level) / inverse.y;
}
