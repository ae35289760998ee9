#version 330 core
// The transmittance LUT pass: per texel, exp(-optical depth) from altitude h along
// cos zenith mu to the top of the atmosphere (axes: see transmittance.glsl).
//
//   T(h, mu) = exp(-sum_i sigma_t(h(t_i)) dt),  t_i the midpoints of TRANSMITTANCE_STEPS equal steps
//
// Target: u_targetSize texels (256x64 suggested), RGBA16F or RGBA32F; rgb = T, a = 1.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 4; E. Bruneton, "Precomputed
// Atmospheric Scattering: a New Implementation", 2017.

#include "params.glsl"
#include "transmittance.glsl"

#ifndef TRANSMITTANCE_STEPS
#define TRANSMITTANCE_STEPS 256
#endif


layout(location = 0) out vec4 o_transmittance;

// Optical depth (rgb) from altitude h along cos zenith mu to the top.
vec3 opticalDepthToTop(float h, float mu) {
    vec3 o = vec3(0.0, h, 0.0);
    vec3 d = vec3(sqrt(max(1.0 - mu * mu, 0.0)), mu, 0.0);
    float dt = distanceToTop(h, mu) / float(TRANSMITTANCE_STEPS);
    vec3 depth = vec3(0.0);
    for (int i = 0; i < TRANSMITTANCE_STEPS; ++i) {
        depth += sampleMedium(altitude(o + d * ((float(i) + 0.5) * dt))).extinction;
    }
    return depth * dt;
}

void main() {
    vec2 p = transmittanceLutParams(texelToUnit(gl_FragCoord.xy / u_targetSize, u_targetSize));
    o_transmittance = vec4(exp(-opticalDepthToTop(p.x, p.y)), 1.0);
}
