// Ambient light: sky light scattered in from all around, graded by height in the
// layer (the base sees less open sky than the top). Isotropic, so its phase
// integral is 1 and the in-scattered source is sigma_s * rho * L_ambient.
//
// With the physical atmosphere, the sky's own irradiance from above and from
// below (the sky-ambient LUT, atmosphere/sky_ambient.glsl), times E and a tint
// for art direction (white by default):
//
//   L_ambient(h) = E sky_ambient_tint mix(L_below, L_above, h)
//
// without it, a colour graded by ambient_bottom:
//
//   L_ambient(h) = ambient_color * ambient_strength * mix(ambient_bottom, 1, h)
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero
// Dawn", SIGGRAPH 2015 (height-graded ambient); Fong et al. 2017, section 2.

#include "params.glsl"
#include "sun.glsl"
#include "../atmosphere/sky_ambient.glsl"

vec3 ambientRadiance(float h) {
#if ATMOSPHERE
    return skyAmbient(h) * sunRadiance() * u_skyAmbientTint;
#endif
    return u_ambientColor * u_ambientStrength * mix(u_ambientBottom, 1.0, clamp(h, 0.0, 1.0));
}
