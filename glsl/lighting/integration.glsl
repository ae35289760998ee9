// Integrating in-scattered light along a ray, one step at a time.
// The march state is vec4(L, T): radiance gathered so far (rgb) and the
// transmittance from the camera to the start of the step (a).
//
// Over a step of length dx with extinction sigmaT and in-scattered source S
// (sigma_s times the scattered radiance, both at the sample's density):
//
//   naive (Riemann) sum:  L += T * S * dx
//   Hillaire:             L += T * (S - S * exp(-sigmaT dx)) / sigmaT
//                         (the exact integral of exp(-sigmaT x) S over the step)
//   both:                 T *= exp(-sigmaT dx)
//
// The naive sum overshoots when steps are long; Hillaire's form conserves
// energy at any step length for a medium that is homogeneous within the step.
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering
// in Frostbite", SIGGRAPH 2016 course, section 5.6.3.

#include "transmittance.glsl"

// (1 - exp(-x)) / x without the cancellation of small x: below 0.05 its Taylor
// series (next term x^4/120 < 6e-8), above it the closed form, which float32
// then holds to about 1e-6.
float oneMinusExpOverX(float x) {
    return x < 0.05 ? 1.0 - x * (0.5 - x * (1.0 / 6.0 - x / 24.0)) : (1.0 - exp(-x)) / x;
}

// The share of its source S that a step scatters in before the transmittance to its start
// (L += T S share): Hillaire's, dx (1 - exp(-sigmaT dx)) / (sigmaT dx), or the naive sum's dx.
float stepShare(float sigmaT, float dx, bool hillaire) {
    return hillaire ? dx * oneMinusExpOverX(sigmaT * dx) : dx;
}

// Where along the step [t0, t0 + dt] of extinction sigmaT its light is found, at the frame's fraction f
// of the step (render/jitter.glsl). Each point s of the step sends its light times the transmittance
// from the step's start, sigmaT e^(-sigmaT s): Hillaire's step draws the point from that, the inverse of
// the truncated exponential's distribution,
//
//   s = -ln(1 - f (1 - e^(-sigmaT dt))) / sigmaT,
//
// so that over the temporal window the step's light is its transmittance-weighted mean. A thin step's
// point stays at f dt; a dense one's, hundreds of metres long far away, lies near the face the ray
// enters by rather than wherever its one jittered sample fell (in a lit cloud's shadow or on its lit
// face: the stratocumulus speckle). The naive sum, which does not attenuate within a step, keeps f dt.
float lightPoint(float t0, float dt, float sigmaT, float f, bool hillaire) {
    float x = sigmaT * dt;
    if (!hillaire || x < 1e-3) return t0 + f * dt;
    return t0 - log(1.0 - f * (1.0 - exp(-x))) / sigmaT;
}

// One step of the march state (rgb: L, a: T): Hillaire's step when hillaire is true, else the naive
// sum. The clouds pass applies the same share (render/clouds.frag, marchedStep), keeping a step's
// light to find after its stretch is marched.
vec4 integrateStep(vec4 state, vec3 source, float sigmaT, float dx, bool hillaire) {
    return vec4(state.rgb + state.a * source * stepShare(sigmaT, dx, hillaire), state.a * beerLambert(sigmaT * dx));
}
