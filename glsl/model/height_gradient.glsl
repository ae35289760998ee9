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

float trapezoid(vec4 g, float h) {
    return smoothstep(g.x, max(g.y, g.x + 1e-4), h) * (1.0 - smoothstep(g.z, max(g.w, g.z + 1e-4), h));
}

float heightGradient(float type, float h) {
    if (h < 0.0 || h > 1.0) return 0.0;
    return mix(trapezoid(u_stratusGradient, h), trapezoid(u_cumulusGradient, h), type);
}

// The most trapezoid(g, h) takes for h in [lo, hi]: it rises, stays at 1, then falls, so its
// largest value on an interval is at the point of the interval nearest its plateau's middle.
float trapezoidMax(vec4 g, float lo, float hi) {
    return trapezoid(g, clamp(0.5 * (max(g.y, g.x + 1e-4) + g.z), lo, hi));
}

// The most heightGradient(type, h) takes for any type and h in [lo, hi] (a mix lies between its ends).
float heightGradientBound(float lo, float hi) {
    if (hi < 0.0 || lo > 1.0) return 0.0;
    lo = max(lo, 0.0);
    hi = min(hi, 1.0);
    return max(trapezoidMax(u_stratusGradient, lo, hi), trapezoidMax(u_cumulusGradient, lo, hi));
}

// The x in [0, 1] where smoothstep(0, 1, x) = y: the cubic 3x^2 - 2x^3 inverted.
float smoothstepInverse(float y) {
    return 0.5 - sin(asin(1.0 - 2.0 * saturate(y)) / 3.0);
}

// The greatest height fraction at which trapezoid g (trapezoid, above) can exceed
// level (in [0, 1)): its fall 1 - smoothstep(f0, f1, h) must.
float trapezoidTop(vec4 g, float level) {
    return g.z + (max(g.w, g.z + 1e-4) - g.z) * smoothstepInverse(1.0 - level);
}
