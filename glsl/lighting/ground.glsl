// The ground: a Lambertian planet surface at altitude 0 with the ground albedo,
// lit by the sun through the air and the clouds (the cloud shadow map), and by
// the sky from its upper hemisphere:
//
//   L_ground = albedo / pi (E cos(theta_s) T_atm(p) T_clouds(p) + E_sky)
//
// E_sky, the sky's irradiance on the ground: with the physical atmosphere
// pi E L_above(0) from the sky-ambient LUT's ground texel (atmosphere/sky_ambient.glsl);
// without it, pi times the constant ambient radiance.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.6; docs/environment.md.

#include "params.glsl"
#include "sun.glsl"
#include "ambient.glsl"
#include "../common/math.glsl"
#include "../model/layer.glsl"
#include "../shadow/cloud_shadow.glsl"
#include "../atmosphere/transmittance.glsl"

// Distance along the ray to the ground, or -1 when the ray misses it.
float groundDistance(vec3 ro, vec3 rd) {
    vec2 hit = intersectAltitude(ro, rd, 0.0);
    return hit.x > 0.0 ? hit.x : -1.0;
}

vec3 groundAlbedo() {
#if ATMOSPHERE
    return u_groundAlbedo;
#else
    return vec3(0.3);
#endif
}

// The sky's irradiance on the ground over pi (the radiance of a uniform sky giving it).
vec3 groundSkyRadiance() {
#if ATMOSPHERE
    return texelFetch(u_skyAmbientLut, ivec2(2, 0), 0).rgb * sunRadiance() * u_skyAmbientTint;
#else
    return u_ambientColor * u_ambientStrength;
#endif
}

// Sunlight reaching the ground point p, before the cosine: E T_atm(p) T_clouds(p).
vec3 groundSunlight(vec3 p, vec3 sunDir) {
#if ATMOSPHERE
    vec3 air = transmittanceToSun(p, sunDir);
#else
    vec3 air = vec3(step(0.0, sunDir.y));
#endif
    return sunRadiance() * air * cloudShadow(p);
}

vec3 groundRadiance(vec3 p, vec3 sunDir) {
    vec3 n = normalize(p - vec3(0.0, -u_planetRadius, 0.0));
    vec3 irradiance = groundSunlight(p, sunDir) * max(dot(n, sunDir), 0.0) + PI * groundSkyRadiance();
    return groundAlbedo() / PI * irradiance;
}
