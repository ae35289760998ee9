#version 330 core
// The multiple-scattering LUT pass: Hillaire's psi_ms(h, mu_s) per texel, from
// 64 directions around a point at altitude h with the sun at cos zenith mu_s.
//
//   L_2nd = 1/N sum_dirs L'(x, -w)       (isotropic single scattering + lit ground, per unit E)
//   f_ms  = 1/N sum_dirs L_f(x, -w)      (the transfer: the unlit, isotropic scattering)
//   psi_ms = L_2nd F_ms,  F_ms = 1 + f_ms + f_ms^2 + ... = 1 / (1 - f_ms)
//
// N = 64 directions of a stratified uniform sphere (8 x 8 in azimuth and cos);
// each ray to the top or the ground in MULTISCATTERING_STEPS steps.
// Target: u_targetSize texels (32x32), RGBA16F or RGBA32F; rgb = psi_ms, a = 1.
// Reads u_transmittanceLut.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.5, equations 5-9.

#include "params.glsl"
#include "scattering.glsl"

#ifndef MULTISCATTERING_STEPS
#define MULTISCATTERING_STEPS 20
#endif
const int SQRT_DIRECTIONS = 8;


layout(location = 0) out vec4 o_psi;

// Direction k (i, j) of the stratified uniform sphere; y is up.
vec3 sphereDirection(int i, int j) {
    float phi = 2.0 * PI * (float(i) + 0.5) / float(SQRT_DIRECTIONS);
    float cosTheta = 1.0 - 2.0 * (float(j) + 0.5) / float(SQRT_DIRECTIONS);
    float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
    return vec3(sinTheta * cos(phi), cosTheta, sinTheta * sin(phi));
}

void main() {
    vec2 p = multiScatteringLutParams(texelToUnit(gl_FragCoord.xy / u_targetSize, u_targetSize));
    vec3 x = vec3(0.0, max(p.x, 1.0), 0.0);  // a metre up: a ray from the ground itself must see the sky
    vec3 sunDir = vec3(sqrt(max(1.0 - p.y * p.y, 0.0)), p.y, 0.0);
    vec3 secondOrder = vec3(0.0), transfer = vec3(0.0);
    for (int i = 0; i < SQRT_DIRECTIONS; ++i) {
        for (int j = 0; j < SQRT_DIRECTIONS; ++j) {
            Scattering s = integrateScattering(x, sphereDirection(i, j), 1e30, sunDir, MULTISCATTERING_STEPS,
                                               SCATTER_ISOTROPIC | SCATTER_GROUND);
            secondOrder += s.radiance;
            transfer += s.transfer;
        }
    }
    float n = float(SQRT_DIRECTIONS * SQRT_DIRECTIONS);
    secondOrder /= n;
    transfer /= n;
    o_psi = vec4(secondOrder / (1.0 - transfer), 1.0);
}
