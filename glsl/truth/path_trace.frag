#version 330 core
// The path tracer: the truth the real-time march approximates, for the same clouds, sun and sky.
// Each frame adds one path per pixel to running float32 sums (a ping-pong pair of targets):
//
//   L = E[ sum over scattering events k of  beta_k T_sun(x_k) p(v_k . l) E_sun(x_k)
//          + beta_n L_sky(v_n) where the path leaves the layer ]
//
// Free paths by delta (Woodcock) tracking against a majorant per chunk of the ray
// (truth/medium.glsl); at every real collision the path's weight beta takes the single-scattering
// albedo sigma_s / sigma_t, the sun is reached by next-event estimation through a ratio-tracked
// shadow ray, and the next direction is drawn from the renderer's own phase function
// (truth/phase_sampling.glsl); every order, ended by Russian roulette. The sky is the same light
// the real-time ambient term starts from (atmosphere/sky_ambient.glsl): the upper and lower
// hemispheres' radiance, where a path escapes. Linear radiance, no air in front of the clouds.
//
// One loop does at most u_truthMaxIterations steps (a tentative collision of the path or of its
// shadow ray, or a new majorant chunk): llvmpipe stops any shader after 65535 iterations in all,
// so the work per pixel per frame is bounded and a path cut short is counted, not hidden.
//
// With truth_forward_cone the phase's peak within the cone counts as no scattering (delta-M,
// phase_sampling.glsl): its light stays in the sun's beam. A camera ray pointing within the cone of
// the sun would then miss the peak's light scattered once toward it (the silver lining), so camera
// rays near the sun (within the cone, and within NEAR_SUN_DEG) take the sun's estimate with the exact
// phase at every collision, real or null, up to their first event, at least NEAR_SUN_COLLISIONS a
// chunk with cloud. The camera ray's point in its pixel is stratified over the samples
// (pixel_sampling.glsl).
//
// Output 0: rgb += the path's in-scattered radiance (paths that scattered at least once), a += 1.
// Output 1: r += 1 where the camera ray left the medium without scattering (its transmittance,
// so L_final = L + T L_behind), g += 1 for a path cut short.
//
// Reference: J. Novak, I. Georgiev, J. Hanika, W. Jarosz, "Monte Carlo methods for volumetric
// light transport simulation", Eurographics STAR 2018 (delta and ratio tracking); Fong et al.,
// "Production Volume Rendering", SIGGRAPH 2017 course.

#include "params.glsl"
#include "../render/camera.glsl"
#include "../lighting/sun.glsl"
#include "../lighting/sunlight.glsl"
#include "../lighting/light_sources.glsl"
#include "../atmosphere/sky_ambient.glsl"
#include "random.glsl"
#include "medium.glsl"
#include "phase_sampling.glsl"
#include "pixel_sampling.glsl"

uniform sampler2D u_previousSum;    // the sums so far (ignored at sample 0)
uniform sampler2D u_previousExtra;
uniform int u_truthSample;          // samples already in the sums
uniform int u_truthSeed;            // another seed: an independent truth

layout(location = 0) out vec4 o_sum;
layout(location = 1) out vec4 o_extra;

// Shadow rays and paths farther than this from their start have left any medium [m].
const float FAR = 1e6;
// Russian roulette: a shadow ray's transmittance, a path's weight below these plays for its life.
const float SHADOW_ROULETTE = 0.1;
const float PATH_ROULETTE = 0.25;
// Camera rays this near the sun [deg] score single scattering at every collision (see main).
const float NEAR_SUN_DEG = 10.0;
const float NEAR_SUN_COLLISIONS = 4.0;

// A ray being delta-tracked: origin, direction, distance reached, end of the medium, end of the
// current majorant chunk and sigma_t times its majorant.
struct Track {
    vec3 o;
    vec3 d;
    float t;
    float end;
    float chunk;
    float mu;
};

Track newTrack(vec3 o, vec3 d, float maxDistance) {
    vec2 seg = truthSegment(o, d, maxDistance);
    return Track(o, d, seg.x, seg.y, seg.x, 0.0);
}

// One step of delta tracking: 1 for a tentative collision at the track's t, -1 when it has left
// the medium, 0 when it only reached the end of a chunk.
// With least > 0, a chunk that may hold cloud gets at least that many tentative collisions on average
// (a higher majorant is still one: the rest are null collisions).
int trackStep(inout Track k, inout uint rng, float least) {
    if (k.t >= k.chunk) {
        if (k.t >= k.end) return -1;
        k.chunk = min(k.t + u_truthChunk, k.end);
        k.mu = chunkMajorant(k.o + k.d * k.t, k.o + k.d * k.chunk);
        if (k.mu > 0.0) k.mu = max(k.mu, least / (k.chunk - k.t));
    }
    float s = k.mu > 0.0 ? -log(1.0 - random01(rng)) / k.mu : FAR;
    if (k.t + s >= k.chunk) {
        k.t = k.chunk;
        return 0;
    }
    k.t += s;
    return 1;
}

// The sky's radiance toward a path leaving the medium at p along d.
vec3 skyLight(vec3 p, vec3 d) {
#if ATMOSPHERE
    vec3 sky = dot(d, truthUp(p)) > 0.0 ? skyAboveRadiance() : skyBelowRadiance();
    return SKY_LIGHT * sky * sunRadiance() * u_skyAmbientTint;
#else
    return SKY_LIGHT * u_ambientColor * u_ambientStrength;
#endif
}

// Russian roulette on w below threshold: 0 with probability 1 - w / threshold, else threshold.
float roulette(float w, float threshold, inout uint rng) {
    if (w >= threshold) return w;
    return random01(rng) * threshold < w ? threshold : 0.0;
}

// The path scatters at p: its next direction from the phase function, its weight times the draw's and
// played for by Russian roulette; ``last`` when that was its last allowed event. True when it ends.
bool scatter(vec3 p, bool lastEvent, inout Track path, inout float beta, out bool last, inout uint rng) {
    float w;
    vec3 d = samplePhase(path.d, rng, w);
    beta = roulette(beta * w, PATH_ROULETTE, rng);
    last = lastEvent;
    path = newTrack(p, d, FAR);
    return beta <= 0.0;
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    uint rng = randomSeed(pixel, u_truthSample + 7919 * u_truthSeed);
    vec3 sunDir = sunDirection();
    vec2 uv = samplePixel(pixel, u_truthSample, u_truthSeed);  // a box filter over the pixel, stratified
    // Without the forward peak (phase_sampling.glsl), the light it scatters counts as unscattered.
    float sigmaT = u_sigmaS * (1.0 - u_truthForwardShare) + u_sigmaA;
    float albedo = sigmaT > 0.0 ? u_sigmaS * (1.0 - u_truthForwardShare) / sigmaT : 0.0;
    // The peak's own collisions, sigma_s f: along the camera ray they decide whether light leaving
    // the medium unturned was scattered (forward, within the cone) or never met the cloud.
    float sigmaForward = u_sigmaS * u_truthForwardShare;
    int maxEvents = u_truthMaxScattering > 0 ? u_truthMaxScattering : 1 << 30;

    // The camera ray reaches as far as the real-time clouds do: max_distance, or with the far field the
    // layer's exit (model/layer.glsl's FAR_FIELD_DISTANCE).
#if FAR_FIELD
    float reach = FAR_FIELD_DISTANCE;
#else
    float reach = u_maxDistance;
#endif
    Track path = newTrack(u_cameraPosition, cameraRay(uv), reach);
    Sunlight light = raySunlight(u_cameraPosition + path.d * max(path.t, 0.0), sunDir);
    float cosSun = dot(path.d, sunDir);  // the camera ray's scattering cosine toward the sun
    // Within NEAR_SUN_DEG of the sun, and always within the forward cone (whose phase the truncated
    // scattering leaves out), the camera ray scores single scattering at each of its collisions.
    bool nearSun = cosSun > min(u_truthForwardCos, cos(radians(NEAR_SUN_DEG)));
    Track shadow = path;
    bool shadowing = false;  // a shadow ray toward the sun is being tracked
    bool scatterAfter = false; // ... and the path scatters where it started (else the camera ray goes on)
    float score = 0.0;       // what the shadow ray's transmittance is worth there
    bool last = false;       // the path scattered its last allowed time: it only attenuates now
    float sunT = 0.0;        // the shadow ray's transmittance so far
    float beta = 1.0;        // the path's weight
    int events = 0;
    vec3 radiance = vec3(0.0);
    float primaryT = 0.0;
    bool forwardScattered = false;  // the camera ray met the forward peak before any other event
    bool done = false;
    for (int i = 0; i < u_truthMaxIterations && !done; ++i) {
        if (shadowing) {
            // Ratio tracking toward the sun.
            int r = trackStep(shadow, rng, 0.0);
            if (r == 1)
                sunT = roulette(sunT * max(1.0 - sigmaT * truthDensity(shadow.o + shadow.d * shadow.t) / shadow.mu, 0.0),
                                SHADOW_ROULETTE, rng);
            if (r != -1 && sunT > 0.0) continue;
            vec3 p = shadow.o;
            shadowing = false;
            radiance += score * sunT * sunlightAt(light, layerFraction(p));
            // A collision of the camera ray that was not its event: the camera ray goes on.
            if (scatterAfter) done = scatter(p, events >= maxEvents, path, beta, last, rng);
            continue;
        }
        // A camera ray near the sun collides at least NEAR_SUN_COLLISIONS times a chunk with cloud: each
        // collision a sample of its single scattering, in thin cloud too.
        int r = trackStep(path, rng, events == 0 && nearSun ? NEAR_SUN_COLLISIONS : 0.0);
        if (r == -1) {
            // A camera ray that scattered only within the forward cone carries the sky from (almost)
            // straight behind as in-scattered light, not as transmittance: with the exact phase
            // those would be scattering events, so T stays exp(-sigma_t tau) of the exact medium.
            if (events == 0 && !forwardScattered) primaryT = 1.0;
            else radiance += beta * skyLight(path.o + path.d * path.end, path.d);
            done = true;
        } else if (r == 1) {
            vec3 p = path.o + path.d * path.t;
            float rho = truthDensity(p);
            float ratio = sigmaT * rho / path.mu;
            float u = random01(rng);
            if (last) {
                beta *= max(1.0 - ratio, 0.0);  // past the last scattering allowed: ratio tracking to the sky
                done = beta <= 0.0;
            } else if (events == 0 && nearSun) {
                // A camera ray near the sun: single scattering at every collision, real or null, that
                // delta tracking reaches (before and at its first event). Tentative collision i is reached
                // with probability prod_{j<i} (1 - ratio_j), the transmittance's ratio-tracking estimate,
                // so the sum of sigma_s rho p(v.l) T_sun / mu over them is an unbiased estimate of the
                // single-scattering integral, with the exact phase (cone and rest: (1 - f) p~ + f p_cone
                // = p). There the phase's peak makes that light the brightest of the view, and a ray that
                // crosses thin cloud no longer scores it only where it happens to collide.
                bool real = u < ratio;
                forwardScattered = forwardScattered || (!real && u < ratio + sigmaForward * rho / path.mu);
                if (real) {
                    events += 1;
                    beta *= albedo;
                }
                score = SUN_LIGHT * u_sigmaS * rho * cloudPhase(cosSun, 1.0) / path.mu;
                scatterAfter = real;
                if (score > 0.0) {
                    shadow = newTrack(p, sunDir, FAR);
                    sunT = SUN_LIGHT * sunAboveHorizon(p, sunDir);
                    shadowing = true;
                } else if (real) {
                    done = scatter(p, events >= maxEvents, path, beta, last, rng);  // nothing to score here
                }
            } else if (u < ratio) {
                events += 1;
                beta *= albedo;
                shadow = newTrack(p, sunDir, FAR);
                sunT = SUN_LIGHT * sunAboveHorizon(p, sunDir);
                score = beta * scatteringPhase(dot(path.d, sunDir));
                scatterAfter = true;
                shadowing = true;
            } else if (events == 0) {
                forwardScattered = forwardScattered || u < ratio + sigmaForward * rho / path.mu;
            }
        }
    }
    vec4 sum = u_truthSample > 0 ? texelFetch(u_previousSum, pixel, 0) : vec4(0.0);
    vec4 extra = u_truthSample > 0 ? texelFetch(u_previousExtra, pixel, 0) : vec4(0.0);
    o_sum = sum + vec4(radiance, 1.0);
    o_extra = extra + vec4(primaryT, done ? 0.0 : 1.0, 0.0, 0.0);
}
