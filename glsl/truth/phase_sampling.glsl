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

// A new direction for a path going along d; w becomes cloudPhase / pdf (1 for an exact proposal).
vec3 samplePhase(vec3 d, vec3 u, out float w) {
    vec3 q = phaseProposal();
    float cosTheta = sampleHenyeyGreensteinCos(u.x < q.z ? q.y : q.x, u.y);
    float pdf = mix(phaseHenyeyGreenstein(cosTheta, q.x), phaseHenyeyGreenstein(cosTheta, q.y), q.z);
    w = cloudPhase(cosTheta, 1.0) / pdf;
    return directionAround(d, cosTheta, u.z);
}
