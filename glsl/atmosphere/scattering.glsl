// Light scattered into a ray through the atmosphere, per unit sun illuminance E:
// Hillaire's IntegrateScatteredLuminance, shared by the sky-view, aerial-
// perspective, multiple-scattering and sky-ambient passes.
//
//   L = sum_i T_i S_i dt (1 - exp(-sigma_t dt)) / (sigma_t dt),   T_{i+1} = T_i exp(-sigma_t dt)
//   S = V(x) T_sun(x) (sigma_s,R p_R(mu) + sigma_s,M p_M(mu)) + (sigma_s,R + sigma_s,M) psi_ms(x) D(x)
//   (+ T_end T_sun T_clouds albedo / pi max(0, n.l) where the ray ends on the ground,
//    T_clouds from the cloud shadow map)
//
// Shadowed (SCATTER_SHADOWED), V is the clouds' transmittance toward the sun (sun_visibility.glsl) and D
// the diffuse transmittance of the clouds above x (cloud_transmittance.glsl, of the shadow map's optical
// depth): under a deck the air's multiply scattered light is the little the deck lets through, not the
// clear sky's (without D, the air beneath an overcast deck glowed blue toward the horizon). Unshadowed, 1.
//
// Steps are quadratically spaced (t_i = t_max (i / N)^2, sampled at their
// midpoints): denser near the start, where a ray leaving the camera meets the
// densest air. The isotropic variant (the multiple-scattering pass) uses the
// phase 1 / (4 pi) and also sums the transfer f = sum T sigma_s dt (...).
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, sections 4 and 5 (equations 1-5, 7-8);
// the step integral: Hillaire, SIGGRAPH 2016 course, section 5.6.3.

#include "params.glsl"
#include "medium.glsl"
#include "transmittance.glsl"
#include "multiscattering.glsl"
#include "sun_visibility.glsl"
#include "../lighting/integration.glsl"
#include "../lighting/cloud_transmittance.glsl"

struct Scattering {
    vec3 radiance;       // in-scattered radiance per unit E
    vec3 transmittance;  // from the start to the end of the integrated stretch
    vec3 transfer;       // isotropic variant only: Hillaire's L_f (scattering into the ray, unlit)
};

// What the integral includes.
const int SCATTER_ISOTROPIC = 1;  // phase 1 / (4 pi) instead of Rayleigh and Mie; sums the transfer
const int SCATTER_MULTIPLE = 2;   // adds sigma_s psi_ms (the multiple-scattering LUT)
const int SCATTER_GROUND = 4;     // adds the lit ground where the ray ends on it
const int SCATTER_SHADOWED = 8;   // the sun term times sunVisibility(p), the ground's by its cloud shadow

bool has(int flags, int flag) { return (flags / flag) % 2 == 1; }

vec3 oneMinusExpOverX(vec3 x) {
    return vec3(oneMinusExpOverX(x.r), oneMinusExpOverX(x.g), oneMinusExpOverX(x.b));
}

// The scattering along o + t d (d unit) for t in [0, tMax], clipped to the
// atmosphere and the ground, in `steps` quadratically spaced steps.
Scattering integrateScattering(vec3 o, vec3 d, float tMax, vec3 sunDir, int steps, int flags) {
    Scattering s = Scattering(vec3(0.0), vec3(1.0), vec3(0.0));
    vec3 segment = atmosphereSegment(o, d);
    float t0 = segment.x, t1 = min(segment.y, tMax);
    if (t1 <= t0) return s;
    float mu = dot(d, sunDir);
    bool isotropic = has(flags, SCATTER_ISOTROPIC);
    float phaseR = isotropic ? 0.25 / PI : rayleighPhase(mu);
    float phaseM = isotropic ? 0.25 / PI : miePhase(mu);
    float n = float(steps);
    for (int i = 0; i < steps; ++i) {
        float a = float(i) / n, b = float(i + 1) / n;
        float ta = t0 + (t1 - t0) * a * a, tb = t0 + (t1 - t0) * b * b;
        float dt = tb - ta;
        vec3 p = o + d * (0.5 * (ta + tb));
        float h = altitude(p);
        Medium m = sampleMedium(h);
        vec3 scattering = m.rayleighScattering + m.mieScattering;
        vec2 visible = has(flags, SCATTER_SHADOWED) ? airVisibility(p) : vec2(1.0);  // (V, D)
        vec3 sun = transmittanceToSun(p, sunDir) * visible.x;
        vec3 source = sun * (m.rayleighScattering * phaseR + m.mieScattering * phaseM);
        if (has(flags, SCATTER_MULTIPLE)) source += scattering * multipleScattering(h, dot(upAt(p), sunDir)) * visible.y;
        vec3 weight = s.transmittance * dt * oneMinusExpOverX(m.extinction * dt);
        s.radiance += weight * source;
        s.transfer += weight * scattering;
        s.transmittance *= exp(-m.extinction * dt);
    }
    if (has(flags, SCATTER_GROUND) && segment.z > 0.5 && segment.y <= tMax) {
        vec3 ground = o + d * t1;
        float cosSun = dot(upAt(ground), sunDir);
        // Shadowed: the clouds' shadow on that ground (their direct beam's transmittance).
        float clouds = has(flags, SCATTER_SHADOWED) ? cloudShadow(ground) : 1.0;
        s.radiance += s.transmittance * atmosphereTransmittance(0.0, cosSun) * max(cosSun, 0.0) * u_groundAlbedo / PI
                      * clouds;
    }
    return s;
}
