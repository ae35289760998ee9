// The sky behind the clouds, L0: Hillaire's atmosphere (the sky-view LUT and the
// sun's disc, per unit E, times E) or, with ATMOSPHERE 0, the gradient sky of
// lighting/sky.glsl. E, the sun's illuminance, is the lighting group's sun:
//
//   L0(v) = E (L_sky(v) + L_disc(v)),   E = sun_color * sun_intensity
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.3.

#include "params.glsl"
#include "../lighting/sky.glsl"
#include "sky_view.glsl"

#ifndef ATMOSPHERE
#define ATMOSPHERE 1
#endif

vec3 backgroundRadiance(vec3 dir) {
#if ATMOSPHERE
    return (skyViewRadiance(dir) + sunDisc(dir)) * sunRadiance();
#else
    return skyRadiance(dir);
#endif
}
