// The medium the path tracer crosses: the renderer's own clouds (model/density.glsl), or, with
// TRUTH_FIXTURE, a density grid in a box (the analytic and Mitsuba tests' fixtures), and for
// each a majorant: an upper bound of sigma_t rho along a chunk of a ray, for delta tracking.
//
// The clouds' bound, for a chunk of at most one majorant cell's width: model/density_bound.glsl.
//
// Reference: E. Woodcock et al., "Techniques used in the GEM code for Monte Carlo neutronics
// calculations in reactors", 1965; J. Novak, I. Georgiev, J. Hanika, W. Jarosz, "Monte Carlo
// methods for volumetric light transport simulation", Eurographics STAR 2018.

#include "params.glsl"
#include "../model/density.glsl"
#include "../model/density_bound.glsl"

#ifndef TRUTH_FIXTURE
#define TRUTH_FIXTURE 0
#endif

uniform float u_truthChunk;  // length of a majorant chunk (at most a majorant cell's width) [m]

#if TRUTH_FIXTURE
uniform sampler3D u_fixtureDensity;  // rho on the box's voxels (nearest filtering)
uniform vec3 u_fixtureMin;           // the box's corners [m]
uniform vec3 u_fixtureMax;
uniform float u_fixtureMajorant;     // the grid's largest rho

float truthDensity(vec3 p) {
    return textureLod(u_fixtureDensity, (p - u_fixtureMin) / (u_fixtureMax - u_fixtureMin), 0.0).r;
}

// The ray's stretch [t0, t1] inside the box (t1 <= t0: it misses).
vec2 truthSegment(vec3 o, vec3 d, float maxDistance) {
    vec3 inv = 1.0 / d;
    vec3 a = (u_fixtureMin - o) * inv, b = (u_fixtureMax - o) * inv;
    vec3 lo = min(a, b), hi = max(a, b);
    float t0 = max(max(lo.x, lo.y), max(lo.z, 0.0));
    float t1 = min(min(hi.x, hi.y), min(hi.z, maxDistance));
    return vec2(t0, t1);
}

float chunkMajorant(vec3 a, vec3 b) {
    return (u_sigmaS + u_sigmaA) * u_fixtureMajorant;
}

// "Up" for the environment's two hemispheres.
vec3 truthUp(vec3 p) { return vec3(0.0, 1.0, 0.0); }
#else
float truthDensity(vec3 p) {
    return cloudDensity(p);
}

vec2 truthSegment(vec3 o, vec3 d, float maxDistance) {
    return layerSegment(o, d, maxDistance);
}

// sigma_t times a bound of rho on the chunk from a to b (|b - a| <= u_truthChunk).
float chunkMajorant(vec3 a, vec3 b) {
    return (u_sigmaS + u_sigmaA) * chunkDensityBound(a, b, u_truthChunk);
}

vec3 truthUp(vec3 p) { return normalize(p - vec3(0.0, -u_planetRadius, 0.0)); }
#endif

// Whether the sun is above the planet's horizon from p (the clouds; a fixture always sees it).
float sunAboveHorizon(vec3 p, vec3 sunDir) {
#if TRUTH_FIXTURE
    return 1.0;
#else
    return intersectAltitude(p, sunDir, 0.0).x > 0.0 ? 0.0 : 1.0;
#endif
}
