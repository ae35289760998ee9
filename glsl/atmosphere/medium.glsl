// The air: Rayleigh and Mie scattering, Mie and ozone absorption, over a planet
// whose atmosphere ends u_atmosphereHeight above the ground.
//
//   sigma_s,R(h) = beta_R exp(-h / H_R)                (Rayleigh, no absorption)
//   sigma_s,M(h) = beta_M exp(-h / H_M),  sigma_a,M(h) = alpha_M exp(-h / H_M)
//   sigma_a,O(h) = alpha_O max(0, 1 - |h - h_O| / w_O) (ozone tent)
//   sigma_t = sigma_s,R + sigma_s,M + sigma_a,M + sigma_a,O
//   p_R(mu) = 3 / (16 pi) (1 + mu^2)
//   p_M(mu) = 3 / (8 pi) (1 - g^2)(1 + mu^2) / ((2 + g^2)(1 + g^2 - 2 g mu)^1.5)  (Cornette-Shanks)
//
// The schema gives the coefficients per megametre (Mm^-1, the units of the
// paper's table); they are converted to per metre here, the scene's unit.
// The planet is the one of model/layer.glsl (centre (0, -R, 0)); its altitude()
// and intersectAltitude() avoid float cancellation at R ~ 6e6 m.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 4 and table 1; W. M. Cornette and
// J. G. Shanks, "Physically reasonable analytic expression for the single-
// scattering phase function", Applied Optics 31(16), 1992.

#include "params.glsl"
#include "../common/math.glsl"
#include "../lighting/phase.glsl"
#include "../model/layer.glsl"

const float PER_MM = 1e-6;  // Mm^-1 -> m^-1

struct Medium {
    vec3 rayleighScattering;  // [1/m]
    vec3 mieScattering;       // [1/m]
    vec3 extinction;          // [1/m] all four terms
};

// The medium at altitude h [m].
Medium sampleMedium(float h) {
    float rayleighDensity = exp(-h / u_rayleighScaleHeight);
    float mieDensity = exp(-h / u_mieScaleHeight);
    float ozoneDensity = max(0.0, 1.0 - abs(h - u_ozoneCenter) / u_ozoneWidth);
    Medium m;
    m.rayleighScattering = u_rayleighScattering * (PER_MM * rayleighDensity);
    m.mieScattering = vec3(u_mieScattering * PER_MM * mieDensity);
    vec3 absorption = vec3(u_mieAbsorption * PER_MM * mieDensity) + u_ozoneAbsorption * (PER_MM * ozoneDensity);
    m.extinction = m.rayleighScattering + m.mieScattering + absorption;
    return m;
}

// Both phases are Draine's with alpha = 1 (lighting/phase.glsl): Cornette-Shanks,
// which at g = 0 is exactly Rayleigh's.
float rayleighPhase(float mu) {
    return phaseDraine(mu, 0.0, 1.0);
}

float miePhase(float mu) {
    return phaseDraine(mu, u_mieG, 1.0);
}

// Unit "up" at p: the direction away from the planet's centre.
vec3 upAt(vec3 p) {
    return normalize(vec3(p.x, p.y + u_planetRadius, p.z));
}

// The stretch [t0, t1] of the ray o + t d inside the atmosphere and above the
// ground, from t >= 0; t1 <= t0 when it misses. .z is 1 when the ray ends on the ground.
vec3 atmosphereSegment(vec3 o, vec3 d) {
    vec2 top = intersectAltitude(o, d, u_atmosphereHeight);
    if (top.y <= 0.0) return vec3(0.0, -1.0, 0.0);
    vec2 ground = intersectAltitude(o, d, 0.0);
    float t0 = max(top.x, 0.0);
    bool hitsGround = ground.x > 0.0;
    return vec3(t0, hitsGround ? ground.x : top.y, hitsGround ? 1.0 : 0.0);
}
