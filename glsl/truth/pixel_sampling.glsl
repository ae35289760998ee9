// Where in its pixel a path tracer's camera ray starts: the pixel's box filter, its samples
// stratified by the R2 sequence (Roberts 2018) of the sample's number, shifted by a random offset of
// the pixel and the truth's seed (a Cranley-Patterson rotation: each sample uniform over the pixel,
// so every pixel's estimate stays unbiased, and the seeds' estimates independent).
//
// Near the sun the single scattering toward the camera follows the phase's peak, which for
// Jendersie-d'Eon's lobe (g = 0.995 at 20 um) changes a hundredfold within one pixel of a 160x90
// view: independent uniform points found it in a few of their draws. Tried and not kept: one-sample
// MIS of these points and directions drawn from the peak's HG lobe about the sun, projected onto the
// image plane (docs/truth.md, "The camera ray near the sun").
//
// Reference: M. Roberts, "The unreasonable effectiveness of quasirandom sequences", 2018 (R2);
// R. Cranley, T. Patterson, "Randomization of number theoretic methods for multiple integration",
// SIAM J. Numer. Anal. 13, 1976.

#include "random.glsl"

// The camera ray's point uv in [0, 1]^2 for sample n of the pixel (of the truth's seed).
vec2 samplePixel(ivec2 pixel, int n, int seed) {
    uint shiftState = randomSeed(pixel, -1 - seed);
    vec2 shift = vec2(random01(shiftState), random01(shiftState));
    vec2 x = vec2(pixel) + fract(shift + float(n) * vec2(0.7548776662466927, 0.5698402909980532));
    return x / u_resolution;
}
