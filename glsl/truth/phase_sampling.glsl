// Sampling the renderer's phase function (lighting/cloud_phase.glsl) for the path tracer, exactly:
// every phase the renderer offers is a mixture of at most two lobes, each Henyey-Greenstein or
// Draine, so a direction drawn lobe by lobe (the lobe picked by its weight) has the phase itself as
// its pdf and the path's weight is 1. Henyey-Greenstein is inverted in closed form; Draine,
// HG(g) (1 + alpha cos^2) / norm, by rejection: an HG(g) draw kept with probability
// (1 + alpha cos^2) / (1 + alpha), about (1 + alpha) / norm = 1.8 tries for J&dE's Draine lobe at
// d = 10 um (alpha = 22, g = 0.56). The Jendersie-d'Eon mixture's narrow forward peak
// (g_HG = 0.988 at d = 10 um) is its HG lobe, drawn exactly.
//
// Why exact: a weight cloudPhase / pdf that is not 1 multiplies at every event. Drawing the Draine
// lobe from HG(g_D) alone gave weights 0.08 .. 1.79 per event whose products over a path carried
// most of the all-orders truth's variance (README, 'Ground truth').
//
//   HG inversion: cos = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g)
//
// Reference: L. G. Henyey, J. L. Greenstein 1941; M. Pharr, W. Jakob, G. Humphreys, "Physically
// Based Rendering", 4th ed., sections 2.3.4 (rejection) and 11.3; Jendersie and d'Eon 2023.

#include "params.glsl"
#include "../lighting/cloud_phase.glsl"
#include "random.glsl"

// (g of lobe 1 (HG), g of lobe 2, weight of lobe 2, alpha of lobe 2: 0 for HG, Draine's else) for PHASE_FUNCTION.
vec4 phaseLobes() {
#if PHASE_FUNCTION == PHASE_FUNCTION_HG
    return vec4(u_hgG, u_hgG, 0.0, 0.0);
#elif PHASE_FUNCTION == PHASE_FUNCTION_TWO_LOBE_HG
    return vec4(u_hgG, u_hgBackG, u_hgBackWeight, 0.0);
#elif PHASE_FUNCTION == PHASE_FUNCTION_DRAINE
    return vec4(u_draineG, u_draineG, 1.0, u_draineAlpha);
#else
    vec4 p = jendersieDEonParameters(u_dropletDiameter);
    return vec4(p.x, p.y, p.w, p.z);
#endif
}

float sampleHenyeyGreensteinCos(float g, float u) {
    if (abs(g) < 1e-3) return 1.0 - 2.0 * u;
    float s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    return clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
}

// Draws of Draine's rejection before it gives up (each kept with probability at least 1 / (1 + alpha)).
const int DRAINE_TRIES = 32;

// A cosine from Draine(g, alpha) (alpha >= 0; 0 is HG, kept at the first draw). After DRAINE_TRIES
// rejections (4e-12 for J&dE at 10 um) one more HG draw weighted Draine / HG: w times that, so
// the rare fallback keeps the estimate unbiased.
float sampleDraineCos(float g, float alpha, inout uint rng, inout float w) {
    for (int k = 0; k < DRAINE_TRIES; ++k) {
        float c = sampleHenyeyGreensteinCos(g, random01(rng));
        if (random01(rng) * (1.0 + alpha) < 1.0 + alpha * c * c) return c;
    }
    float c = sampleHenyeyGreensteinCos(g, random01(rng));
    w *= (1.0 + alpha * c * c) / (1.0 + alpha * (1.0 + 2.0 * g * g) / 3.0);
    return c;
}

// A unit vector at cosine cosTheta from d, at azimuth 2 pi u about it.
vec3 directionAround(vec3 d, float cosTheta, float u) {
    vec3 a = abs(d.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    vec3 t = normalize(cross(d, a)), b = cross(d, t);
    float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
    float phi = 2.0 * PI * u;
    return normalize(d * cosTheta + (t * cos(phi) + b * sin(phi)) * sinTheta);
}

// The forward peak taken out (truth_forward_cone): scattering within the cone of forward counts as
// no scattering, so the phase that scatters is the rest, p~ = p [cos < cos_c] / (1 - f), and the
// medium's extinction loses sigma_s f (path_trace.frag). Without the peak the sun's next-event
// estimate meets no narrow spike of the phase; with it, thousands of samples per pixel are
// needed (J&dE's forward lobe, g = 0.988). f comes from the host.
// Reference: W. J. Wiscombe, "The delta-M method", J. Atmos. Sci. 34, 1977 (the truncated peak).
uniform float u_truthForwardCos;     // cos of the cone's angle (2: no cone)
uniform float u_truthForwardShare;   // f, the phase's share in the cone

const int FORWARD_TRIES = 16;

float scatteringPhase(float cosTheta) {
    return cosTheta > u_truthForwardCos ? 0.0 : cloudPhase(cosTheta, 1.0) / (1.0 - u_truthForwardShare);
}

// A new direction for a path going along d, drawn from cloudPhase itself; w becomes 1 (but for
// Draine's fallback, see sampleDraineCos).
vec3 samplePhaseOnce(vec3 d, inout uint rng, out float w) {
    vec4 lobes = phaseLobes();
    w = 1.0;
    float cosTheta = random01(rng) < lobes.z ? sampleDraineCos(lobes.y, lobes.w, rng, w)
                                             : sampleHenyeyGreensteinCos(lobes.x, random01(rng));
    return directionAround(d, cosTheta, random01(rng));
}

// A direction from p~: cloudPhase's draws outside the cone, which are p~'s (their weight stays
// that of samplePhaseOnce). After FORWARD_TRIES draws in the cone (probability f^16) the path ends.
vec3 samplePhase(vec3 d, inout uint rng, out float w) {
    for (int k = 0; k < FORWARD_TRIES; ++k) {
        vec3 n = samplePhaseOnce(d, rng, w);
        if (dot(n, d) <= u_truthForwardCos) return n;
    }
    w = 0.0;
    return d;
}
