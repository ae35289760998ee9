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

float sunVisibility(vec3 p) {
#if LIGHT_SHAFTS && CLOUD_SHADOWS
    return cloudShadow(p);
#else
    return 1.0;
#endif
}
