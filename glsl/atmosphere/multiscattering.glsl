// Lookup of Hillaire's multiple-scattering LUT psi_ms(h, mu_s): the radiance (per
// unit sun illuminance E) that scattering orders 2 and up add at altitude h, for
// a sun at cos zenith mu_s, isotropic; a sample's in-scattering adds sigma_s * psi_ms.
//
//   L_ms(x) = sigma_s(x) psi_ms(h, mu_s),   u = mu_s / 2 + 1/2,  v = h / h_top
//
// MULTIPLE_SCATTERING_LUT 0 (the schema's multiple_scattering_lut) makes it 0:
// single scattering only.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.5, equation 10.

#include "params.glsl"
#include "transmittance.glsl"

#ifndef MULTIPLE_SCATTERING_LUT
#define MULTIPLE_SCATTERING_LUT 1
#endif

uniform sampler2D u_multiScatteringLut;

// (u, v) in [0, 1]^2 of altitude h and cos sun zenith mu_s (and the inverse).
vec2 multiScatteringLutCoords(float h, float cosSunZenith) {
    return clamp(vec2(cosSunZenith * 0.5 + 0.5, h / u_atmosphereHeight), 0.0, 1.0);
}

vec2 multiScatteringLutParams(vec2 coords) {
    return vec2(coords.y * u_atmosphereHeight, coords.x * 2.0 - 1.0);
}

vec3 multipleScattering(float h, float cosSunZenith) {
#if MULTIPLE_SCATTERING_LUT
    vec2 size = vec2(textureSize(u_multiScatteringLut, 0));
    return texture(u_multiScatteringLut, unitToTexel(multiScatteringLutCoords(h, cosSunZenith), size)).rgb;
#else
    return vec3(0.0);
#endif
}
