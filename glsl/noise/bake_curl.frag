#version 330 core
// Bakes the tiling 2D curl field that swirls the detail noise near the cloud base:
//
//   v(u, w) = (d psi / dw, -d psi / du)       psi = tiling Perlin FBM (the stream function)
//
// A curl is divergence-free, so it swirls without bunching the detail up or thinning it.
// The derivatives are central differences of half a texel; psi tiles, so they do too.
// Stored as 0.5 + 0.5 v / V (R, G; V a bound of |v|, the host stretches the result to
// fill [0, 1]).
//
// Reference: R. Bridson, J. Hourihan, M. Nordenstam, "Curl-Noise for Procedural Fluid
// Flow", SIGGRAPH 2007; A. Schneider, GPU Pro 7 (2016), the curl distortion of the detail.

#include "perlin.glsl"

uniform int u_size;
uniform int u_frequency;
uniform int u_octaves;
uniform int u_seed;

out vec4 o_value;

float streamFunction(vec2 uv) {
    return perlinFbm(vec3(uv, 0.0), u_frequency, u_octaves, u_seed + 809);
}

void main() {
    vec2 uv = gl_FragCoord.xy / float(u_size);
    float e = 0.5 / float(u_size);
    float du = (streamFunction(uv + vec2(e, 0.0)) - streamFunction(uv - vec2(e, 0.0))) / (2.0 * e);
    float dw = (streamFunction(uv + vec2(0.0, e)) - streamFunction(uv - vec2(0.0, e))) / (2.0 * e);
    vec2 v = vec2(dw, -du) / (8.0 * float(u_frequency));
    o_value = vec4(clamp(0.5 + 0.5 * v, 0.0, 1.0), 0.5, 1.0);
}
