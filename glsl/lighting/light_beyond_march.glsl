// The sun's optical depth beyond the light march (light_beyond_march): the march toward the sun
// covers u_lightMarchLength, but a low sun's ray crosses far more of the layer (1/sin e of its
// depth: 95 km of a 2.5 km layer at 1.5 degrees). The cloud past the march's end
// q = p + L l_sun is read from the clouds' Beer shadow map, whose ray through q holds the optical
// depth from the sun's side of the layer down to q (one fetch):
//
//   tau_sun(p) = sum_j sigma_t rho(p + (j + 1/2) ds l_sun) ds  +  tau_shadow(p + L l_sun)
//
// No cloud is counted twice: the map's depth ends at q where the march begins its far end.
// Outside the map's region, or with cloud_shadows off, nothing is added (the march alone).
//
// Reference: S. Hillaire, SIGGRAPH 2016 course (Beer shadow maps); docs/environment.md.

#include "params.glsl"
#include "../shadow/cloud_shadow.glsl"

float beyondMarchOpticalDepth(vec3 p, vec3 sunDir) {
#if LIGHT_BEYOND_MARCH
    return cloudShadowOpticalDepth(p + sunDir * u_lightMarchLength);
#else
    return 0.0;
#endif
}
