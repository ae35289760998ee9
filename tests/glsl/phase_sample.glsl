// Test helper for the path tracer's phase sampling: one draw from the phase about +z for a seed,
// (its cosine, its weight).

#include "truth/phase_sampling.glsl"

vec2 sampledPhase(float seed) {
    uint rng = pcgHash(uint(seed));
    float w;
    vec3 n = samplePhaseOnce(vec3(0.0, 0.0, 1.0), rng, w);
    return vec2(n.z, w);
}
