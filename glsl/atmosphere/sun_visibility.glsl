// Visibility of the sun from a point in the air, for the aerial-perspective LUT's
// in-scattering: with light shafts, the clouds' transmittance toward the sun from
// the cloud shadow map, so that the air in a cloud's shadow scatters no sunlight
// and gaps between clouds send visible rays; without, 1.
//
//   V(p) = exp(-tau_clouds(p))     (shadow/cloud_shadow.glsl)
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.4 (volumetric shadows in the
// camera-volume LUT); docs/environment.md.

#include "params.glsl"
#include "../shadow/cloud_shadow.glsl"
#include "../lighting/cloud_transmittance.glsl"

float sunVisibility(vec3 p) {
#if LIGHT_SHAFTS && CLOUD_SHADOWS
    return cloudShadow(p);
#else
    return 1.0;
#endif
}

// The share of the sky's diffuse light that reaches p through the clouds above it, with light shafts:
// the clouds' diffuse transmittance (lighting/cloud_transmittance.glsl) of the vertical optical depth
// above p, the shadow map's slant one times the sun's height (as lighting/ambient.glsl takes it).
float diffuseVisibility(float tau) {
    return cloudDiffuseTransmittance(tau * max(sunDirection().y, 0.02));
}

// vec2(V(p), the diffuse visibility) from one look-up of the shadow maps; (1, 1) without light shafts.
vec2 airVisibility(vec3 p) {
#if LIGHT_SHAFTS && CLOUD_SHADOWS
    float tau = cloudShadowOpticalDepth(p);
    return vec2(exp(-tau), diffuseVisibility(tau));
#else
    return vec2(1.0);
#endif
}
