// The phase function the renderer uses, chosen by PHASE_FUNCTION, with every
// asymmetry g scaled by eccentricityScale (Wrenninge's c^i for octave i).

#include "params.glsl"
#include "phase.glsl"

float cloudPhase(float cosTheta, float eccentricityScale) {
    float s = eccentricityScale;
#if PHASE_FUNCTION == PHASE_FUNCTION_HG
    return phaseHenyeyGreenstein(cosTheta, u_hgG * s);
#elif PHASE_FUNCTION == PHASE_FUNCTION_TWO_LOBE_HG
    return phaseTwoLobeHenyeyGreenstein(cosTheta, u_hgG * s, u_hgBackG * s, u_hgBackWeight);
#elif PHASE_FUNCTION == PHASE_FUNCTION_DRAINE
    return phaseDraine(cosTheta, u_draineG * s, u_draineAlpha);
#else
    vec4 p = jendersieDEonParameters(u_dropletDiameter);
    return mix(phaseHenyeyGreenstein(cosTheta, p.x * s), phaseDraine(cosTheta, p.y * s, p.z), p.w);
#endif
}

// Schneider's "powder" term: thin parts of a cloud (its edges and the creases between its
// heaps) have gathered little in-scattered light, so a heap reads dense and dark-creased.
//
//   powder(rho) = 1 - exp(-2 rho),   sunlight *= mix(1, powder(rho), u_powder)
//
// with the sample's density rho as its depth. It scales the sun's octaves only (the ambient
// light is left alone); at u_powder 0 the octaves pass through unchanged, bit for bit.
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero Dawn",
// SIGGRAPH 2015 (Beer's-powder).
float powdered(float sunOctaves, float rho) {
    return u_powder > 0.0 ? sunOctaves * mix(1.0, 1.0 - exp(-2.0 * rho), u_powder) : sunOctaves;
}
