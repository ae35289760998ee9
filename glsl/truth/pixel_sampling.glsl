// Where in its pixel a path tracer's camera ray starts, by one-sample multiple importance sampling of
// two techniques:
//
//   uniform: the pixel's box filter, its samples stratified (the R2 sequence by the sample's number,
//            Roberts 2018, shifted by a random offset of the pixel and seed: Cranley-Patterson);
//   peak:    a direction drawn from the phase's forward lobe about the sun, HG(g), projected onto the
//            image plane: p_peak(x) = HG(w(x) . l) cos^3(theta) / F^2 per pixel area (a pinhole of focal
//            length F pixels, theta the ray's angle to the axis); a draw outside the pixel weighs 0.
//
// The estimate is f(x) / (c p_peak(x) + (1 - c)), c the peak technique's share. Near the sun the
// single scattering toward the camera follows the phase's peak, which for Jendersie-d'Eon's lobe
// (g = 0.988 at 10 um) changes a hundredfold within one pixel of a 160x90 view: uniform samples
// alone found it in a few of their draws. c is a pixel's own (0.5 within PEAK_RADIUS_PX of the
// sun's point, 0 elsewhere and for lobes broader than PEAK_LEAST_G), so every pixel's estimate stays
// unbiased.
//
// Reference: E. Veach, L. J. Guibas, "Optimally combining sampling techniques for Monte Carlo
// rendering", SIGGRAPH 1995 (one-sample MIS, the balance heuristic); M. Roberts, "The unreasonable
// effectiveness of quasirandom sequences", 2018 (R2).

#include "params.glsl"
#include "../lighting/light_sources.glsl"
#include "phase_sampling.glsl"
#include "../render/reprojection.glsl"

//: Lobes broader than this are found by the uniform samples alone.
const float PEAK_LEAST_G = 0.9;
//: Pixels this far from the sun's point [pixels] draw half their samples from the peak.
const float PEAK_RADIUS_PX = 3.0;
const float PEAK_SHARE = 0.5;

// The camera ray's point uv in [0, 1]^2 for sample n of the pixel (of the truth's seed), and its
// weight 1 / pdf (0: the peak's draw fell outside the pixel).
vec2 samplePixel(ivec2 pixel, int n, int seed, vec3 sunDir, inout uint rng, out float weight) {
    uint shiftState = randomSeed(pixel, -1 - seed);
    vec2 shift = vec2(random01(shiftState), random01(shiftState));
    vec2 x = vec2(pixel) + fract(shift + float(n) * vec2(0.7548776662466927, 0.5698402909980532));
    weight = 1.0;
#if LIGHT_SOURCES != LIGHT_SOURCES_SKY  // the sky alone has no peak to find
    float g = phaseLobes().x;
    vec3 o = u_cameraPosition;
    vec2 sun = projectToFrame(o, u_cameraTarget, u_fov, o + sunDir) * u_resolution;  // < 0: behind
    if (g < PEAK_LEAST_G || sun.x < 0.0 || length(sun - (vec2(pixel) + 0.5)) > PEAK_RADIUS_PX) return x / u_resolution;
    if (random01(rng) < PEAK_SHARE) {
        vec3 d = directionAround(sunDir, sampleHenyeyGreensteinCos(g, random01(rng)), random01(rng));
        vec2 q = projectToFrame(o, u_cameraTarget, u_fov, o + d) * u_resolution;
        if (any(notEqual(ivec2(floor(q)), pixel))) {
            weight = 0.0;
            return x / u_resolution;
        }
        x = q;
    }
    vec3 d = cameraRayOf(o, u_cameraTarget, u_fov, x / u_resolution);
    float cosAxis = dot(d, cameraBasis(o, u_cameraTarget)[2]);
    float focal = 0.5 * u_resolution.y / tan(radians(u_fov) * 0.5);  // F [pixels]
    float peak = phaseHenyeyGreenstein(dot(d, sunDir), g) * cosAxis * cosAxis * cosAxis / (focal * focal);
    weight = 1.0 / (PEAK_SHARE * peak + (1.0 - PEAK_SHARE));
#endif
    return x / u_resolution;
}
