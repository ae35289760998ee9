// Sampling the renderer's phase function (lighting/cloud_phase.glsl) for the path tracer: a
// direction is drawn from a mixture of two Henyey-Greenstein lobes close to it and weighted by
// cloudPhase / pdf. Henyey-Greenstein and the two-lobe form are their own proposal (weight 1);
// Draine is HG(g) times (1 + alpha cos^2) / norm, a weight at most (1 + alpha) / norm; the
// Jendersie-d'Eon mixture takes its own HG lobe and HG(g_D) for its Draine lobe, so its narrow
// forward peak (g_HG = 0.988 at d = 10 um) is drawn exactly.
//
//   HG inversion: cos = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g)
//
// Reference: L. G. Henyey, J. L. Greenstein 1941; M. Pharr, W. Jakob, G. Humphreys, "Physically
// Based Rendering", 4th ed., section 11.3; Jendersie and d'Eon 2023.

#include "params.glsl"
#include "../lighting/cloud_phase.glsl"
#include "random.glsl"

// (g1, g2, weight of lobe 2) of the proposal for PHASE_FUNCTION.
vec3 phaseProposal() {
#if PHASE_FUNCTION == PHASE_FUNCTION_HG
    return vec3(u_hgG, u_hgG, 0.0);
#elif PHASE_FUNCTION == PHASE_FUNCTION_TWO_LOBE_HG
    return vec3(u_hgG, u_hgBackG, u_hgBackWeight);
#elif PHASE_FUNCTION == PHASE_FUNCTION_DRAINE
    return vec3(u_draineG, u_draineG, 0.0);
#else
    vec4 p = jendersieDEonParameters(u_dropletDiameter);
    return vec3(p.x, p.y, p.w);
#endif
}

float sampleHenyeyGreensteinCos(float g, float u) {
    if (abs(g) < 1e-3) return 1.0 - 2.0 * u;
    float s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    return clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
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
// needed (J&dE's forward lobe, g = 0.988). f and the proposal's share q come from the host.
// Reference: W. J. Wiscombe, "The delta-M method", J. Atmos. Sci. 34, 1977 (the truncated peak).
uniform float u_truthForwardCos;     // cos of the cone's angle (2: no cone)
uniform float u_truthForwardShare;   // f, the phase's share in the cone
uniform float u_truthProposalShare;  // q, the proposal's share in the cone

const int FORWARD_TRIES = 16;

float scatteringPhase(float cosTheta) {
    return cosTheta > u_truthForwardCos ? 0.0 : cloudPhase(cosTheta, 1.0) / (1.0 - u_truthForwardShare);
}

// A new direction for a path going along d; w becomes cloudPhase / pdf (1 for an exact proposal).
vec3 samplePhaseOnce(vec3 d, vec3 u, out float w) {
    vec3 q = phaseProposal();
    float cosTheta = sampleHenyeyGreensteinCos(u.x < q.z ? q.y : q.x, u.y);
    float pdf = mix(phaseHenyeyGreenstein(cosTheta, q.x), phaseHenyeyGreenstein(cosTheta, q.y), q.z);
    w = cloudPhase(cosTheta, 1.0) / pdf;
    return directionAround(d, cosTheta, u.z);
}

// A direction from p~: the proposal's draws outside the cone (pdf / (1 - q) there), weighted
// p~ / that. After FORWARD_TRIES draws in the cone (probability q^16) the path ends.
vec3 samplePhase(vec3 d, inout uint rng, out float w) {
    for (int k = 0; k < FORWARD_TRIES; ++k) {
        vec3 n = samplePhaseOnce(d, vec3(random01(rng), random01(rng), random01(rng)), w);
        if (dot(n, d) <= u_truthForwardCos) {
            w *= (1.0 - u_truthProposalShare) / (1.0 - u_truthForwardShare);
            return n;
        }
    }
    w = 0.0;
    return d;
}
