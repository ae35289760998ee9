// The ground: a Lambertian planet surface at altitude 0 with the ground albedo,
// lit by the sun through the air and the clouds (the cloud shadow map), and by
// the sky from its upper hemisphere:
//
//   L_ground = albedo / pi (E cos(theta_s) T_atm(p) T_clouds(p) + E_sky t_d)
//
// Through a cloud of optical depth tau toward the sun the direct beam keeps
// exp(-tau); what the cloud scatters forward arrives as diffuse light, so the
// total that crosses it is the two-stream transmittance of a conservatively
// scattering slab of vertical optical depth tau_v = tau cos(theta_s) and
// asymmetry g (0.85 for cloud droplets):
//
//   T_clouds = max(exp(-tau), t_d),   t_d = 1 / (1 + 3/4 (1 - g) tau_v)
//
// (the grey light under an overcast); the sky's light crosses the deck by t_d too.
// With no cloud both are 1.
//
// E_sky, the sky's irradiance on the ground: with the physical atmosphere
// pi E L_above(0) from the sky-ambient LUT's ground texel (atmosphere/sky_ambient.glsl);
// without it, pi times the constant ambient radiance.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.6; C. F. Bohren, "Multiple scattering
// of light and some of its observable consequences", Am. J. Phys. 55, 1987 (the
// two-stream transmittance of a cloud); docs/environment.md.

#include "params.glsl"
#include "sun.glsl"
#include "ambient.glsl"
#include "cloud_transmittance.glsl"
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
    return skyGroundRadiance() * sunRadiance() * u_skyAmbientTint;
#else
    return u_ambientColor * u_ambientStrength;
#endif
}

// The light that reaches the ground at p, before any albedo: the sun's beam through the air and the
// clouds (with what they scatter forward, on level ground), the sky's through the clouds, and the beam
// alone (exp(-tau), what a mirror reflects).
struct GroundLight {
    vec3 sun;     // E cos(theta_s) T_atm max(exp(-tau), t_d)
    vec3 sky;     // pi E_sky t_d
    vec3 direct;  // E T_atm exp(-tau), on a surface facing the sun
};

// E T_atm: the sun's illuminance at p through the air alone.
vec3 sunThroughAir(vec3 p, vec3 sunDir) {
#if ATMOSPHERE
    vec3 air = transmittanceToSun(p, sunDir);
#else
    vec3 air = vec3(step(0.0, sunDir.y));
#endif
    return sunRadiance() * air;
}

GroundLight groundLight(vec3 p, vec3 sunDir) {
    vec3 n = normalize(p - vec3(0.0, -u_planetRadius, 0.0));
    float cosSun = max(dot(n, sunDir), 0.0);
    float tau = cloudShadowOpticalDepth(p);
    float diffuse = cloudDiffuseTransmittance(tau * cosSun);
    vec3 beam = sunThroughAir(p, sunDir);
    return GroundLight(beam * cosSun * max(exp(-tau), diffuse), PI * groundSkyRadiance() * diffuse,
                       beam * exp(-tau));
}

// The Lambertian ground of albedo groundAlbedo() (ground = uniform).
vec3 groundRadiance(vec3 p, vec3 sunDir) {
    GroundLight light = groundLight(p, sunDir);
    return groundAlbedo() / PI * (light.sun + light.sky);
}
