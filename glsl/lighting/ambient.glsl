// Ambient light: sky light scattered in from all around, graded by height in the
// layer (the base sees less open sky than the top). Isotropic, so its phase
// integral is 1 and the in-scattered source is sigma_s * rho * L_ambient.
//
// With the physical atmosphere, the sky's own light from above and from below
// (the sky-ambient LUT, atmosphere/sky_ambient.glsl: each hemisphere's
// irradiance over pi), times E and a tint for art direction (white by default),
// each crossing the cloud between the sample and that hemisphere by the
// two-stream transmittance t_d (lighting/cloud_transmittance.glsl): from the
// cloud shadow map, the optical depth toward the sun above the sample, tau_s, and
// the rest of its shadow ray's, below it, made vertical by mu_s:
// tau_a = tau_s mu_s, tau_b = (tau_max - tau_s) mu_s. The sunlight the cloud above has scattered arrives as diffuse light,
// the share of t_d beyond the direct beam. In-scattering with a phase function
// close to isotropic for diffuse light sees the mean of the two hemispheres:
//
//   L_above' = L_above t_d(tau_a) + mu_s / pi T_atm (t_d(tau_a) - exp(-tau_s)) w(tau_s)
//   L_below' = L_below t_d(tau_b)
//   L_ambient = E sky_ambient_tint (L_above' + L_below') / 2
//
// (the diffuse light is what the octaves' short march toward the sun misses deep
// in a deck, and what greys an overcast's base: w = smoothstep(4, 32, tau_s) keeps it
// out where the octaves already carry it);
// without it, a colour graded by ambient_bottom:
//
//   L_ambient(h) = ambient_color * ambient_strength * mix(ambient_bottom, 1, h)
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero
// Dawn", SIGGRAPH 2015 (height-graded ambient); Fong et al. 2017, section 2.

#include "params.glsl"
#include "sun.glsl"
#include "sunlight.glsl"
#include "cloud_transmittance.glsl"
#include "../shadow/cloud_shadow.glsl"
#include "../atmosphere/sky_ambient.glsl"
#include "light_sources.glsl"

// What a ray's ambient light needs, found once where it meets the layer.
struct Ambient {
    float mu;             // cos of the sun's zenith angle there
    vec3 sunTop;          // E T_atm at the layer's top
    ShadowFrame shadows;  // the cloud shadow map's frame
    vec3 skyAbove;        // SKY_LIGHT L_above E tint: the open sky's light from above, before the cloud's
    vec3 skyBelow;        // the same from below (read from the sky-ambient LUT once a ray, not a sample)
};

// The share of the diffuse sunlight that the octaves do not already carry: they follow the
// light toward the sun for light_march_length and hold the first orders of scattering there,
// so near a sunlit surface (tau_s up to a few) the diffuse term would count that light twice;
// deep in a cloud (tau_s of tens) the octaves' light is gone and the diffuse light is all.
float beyondOctaves(float tauSun) {
    return smoothstep(4.0, 32.0, tauSun);
}

// The open sky's light from above and below, times E and the tint (with the physical atmosphere).
vec3 openSky(bool above) {
#if ATMOSPHERE
    return SKY_LIGHT * (above ? skyAboveRadiance() : skyBelowRadiance()) * sunRadiance() * u_skyAmbientTint;
#else
    return vec3(0.0);
#endif
}

Ambient rayAmbient(vec3 p, vec3 sunDir, Sunlight light) {
    vec3 up = normalize(p - vec3(0.0, -u_planetRadius, 0.0));
    return Ambient(max(dot(up, sunDir), 0.0), light.top, shadowFrame(), openSky(true), openSky(false));
}

vec3 ambientRadiance(Ambient a, vec3 p, float h) {
    h = clamp(h, 0.0, 1.0);
#if ATMOSPHERE
    vec2 tau = cloudShadowDepths(a.shadows, p);
    float t = cloudDiffuseTransmittance(tau.x * a.mu);
    vec3 above = a.skyAbove * t
                 + SUN_LIGHT * a.mu / PI * a.sunTop * max(t - exp(-tau.x), 0.0) * beyondOctaves(tau.x) * u_skyAmbientTint;
    vec3 below = a.skyBelow * cloudDiffuseTransmittance((tau.y - tau.x) * a.mu);
    return 0.5 * (above + below);
#else
    return SKY_LIGHT * u_ambientColor * u_ambientStrength * mix(u_ambientBottom, 1.0, h);
#endif
}

// Out of any cloud: the clear sky's ambient light at p (or the teaching model's constant).
vec3 ambientRadiance(vec3 p, float h) {
    return ambientRadiance(Ambient(1.0, vec3(0.0), shadowFrame(), openSky(true), openSky(false)), p, h);
}
