#version 330 core
// The clouds pass: march each view ray through the layer and integrate the
// radiance equation
//
//   L(c, -v) = Tr(c, p) L0(p, v) + integral_0^|p-c| Tr(c, c - vt) L_scat(c - vt, v) sigma_s dt
//
// at the render resolution (the output's, or half or quarter of it), for frame k
// of the temporal window: the sample inside the pixel and inside each step are
// jittered (render/jitter.glsl). The optimisation ladder, each a parameter:
// early exit below a transmittance (u_earlyExitTransmittance); skipping low-density
// samples (SKIP_EMPTY: the cheap density first, an upper bound of the full one; the
// detail noise and the lighting only where it exceeds u_skipDensity; long steps of
// u_emptyStepFactor primary steps through empty space and a step back on entering
// cloud); a variable step size (u_stepGrowth), capped inside far cloud by the optical
// depth of a step (render/march.glsl's primaryStep, with LOD); the light march's step count
// (u_lightSteps). With SKIP_EMPTY off the march is the ladder's reference: every
// noise, the light march and the lighting at every step.
//
// Output 0: rgb = the in-scattered integral (premultiplied radiance), a = Tr(c, p),
// so the present pass can add the sky L0 behind at full resolution. With the
// atmosphere, rgb has crossed the air to the camera (aerial perspective at the
// cloud's depth, below). The debug
// views put one term alone in rgb; view cloud-light is the final term before the air.
// Output 1: r = the cloud's depth, the distance of the in-scattering weighted by
// the opacity each step adds (u_maxDistance where the ray meets no cloud), which
// the resolve pass reprojects through.
//
// Reference: J. Fong, M. Wrenninge, C. Kulla, R. Habel, "Production Volume
// Rendering", SIGGRAPH 2017 course; Schneider 2015/2017; Wrenninge 2015; Hillaire 2016.

#include "params.glsl"
#include "camera.glsl"
#include "jitter.glsl"
#include "../model/density.glsl"
#include "march.glsl"
#include "space_skipping.glsl"
#include "lod.glsl"
#include "../lighting/sunlight.glsl"
#include "../lighting/light_march.glsl"
#include "../lighting/light_volume.glsl"
#include "../lighting/light_beyond_march.glsl"
#include "../lighting/cloud_phase.glsl"
#include "../lighting/multiple_scattering.glsl"
#include "../lighting/ms_table.glsl"
#include "../lighting/ambient.glsl"
#include "../lighting/light_sources.glsl"
#include "../lighting/integration.glsl"
#include "../atmosphere/aerial_perspective.glsl"

layout(location = 0) out vec4 o_cloud;
layout(location = 1) out vec4 o_depth;

// Consecutive empty primary samples after which the march goes back to long steps.
const int EMPTY_RUN_TO_LONG_STEPS = 2;

// Top-down map views cover one tile of the maps, centred under the camera, -z up.
vec2 mapPosition(vec2 uv) {
    vec2 offset = (uv - 0.5) * vec2(u_resolution.x / u_resolution.y, 1.0) * u_coverageScale;
    return u_cameraPosition.xz + vec2(offset.x, -offset.y);
}

// The cheap part of a sample: x = the profile view's density, or the base shape
// (render/march.glsl); y = an upper bound of the full density from it alone.
vec2 cheapDensity(vec3 p, NoiseLod lod) {
    float h = layerFraction(p);
    float dp = dimensionalProfile(p, h);
#if VIEW == VIEW_PROFILE
    return vec2(dp * u_densityMultiplier);
#else
    float base = baseDensity(p, dp, lod);
    return vec2(base, densityBound(base, h));
#endif
}

// The long steps' probe for cloud: cheapDensity's bound (y), with NEAREST_PROBE from the base volume's
// nearest texel rather than eight filtered (model/density.glsl's baseShapeNearest): the light-volume rung's
// frame at 640x360 87.7 -> 83.9 ms (medians of 12, one process), 42.26 -> 42.06 dB against the reference.
float probeBound(vec3 p, NoiseLod lod) {
#if NEAREST_PROBE && VIEW != VIEW_PROFILE
    float h = layerFraction(p);
    return densityBound(erodeByProfile(baseShapeNearest(p, lod.base), dimensionalProfile(p, h)), h);
#else
    return cheapDensity(p, lod).y;
#endif
}

// The full density from the cheap part (where its bound is above 0).
float fullDensity(vec3 p, vec2 cheap, NoiseLod lod) {
#if VIEW == VIEW_PROFILE
    return cheap.x;
#else
    return detailedDensity(p, cheap.x, lod);
#endif
}

// The octaves' weighted phase values for this pixel's ray, and its ambient light (set once in main).
float rayPhases[MAX_SCATTERING_OCTAVES];
Ambient rayLight;

// The octaves that the sun's source sums at a sample: all of them, or with ms_model = slab or
// escape single scattering alone (the octaves i >= 1 are gathered apart, in rayOctaves or rayOrders),
// and with ms_model = table single scattering alone (the table's light is added in sampleLight).
#if MS_MODEL == MS_MODEL_SLAB || MS_MODEL == MS_MODEL_ESCAPE || MS_MODEL == MS_MODEL_TABLE
  #define SOURCE_OCTAVES 1
#else
  #define SOURCE_OCTAVES MS_OCTAVES
#endif

// The in-scattered source sigma_s * L_scat at p (or the debug view's term) for
// density rho and optical depth toward the sun tauSun.
vec3 inScatteredSource(vec3 p, float rho, float tauSun, float cosTheta, vec3 sun, vec3 abc) {
    float sigmaT = u_sigmaS + u_sigmaA;
#if VIEW == VIEW_PROFILE || VIEW == VIEW_DENSITY
    return vec3(sigmaT * rho);  // rgb becomes the opacity 1 - Tr
#elif VIEW == VIEW_TRANSMITTANCE
    return vec3(sigmaT * rho * beerLambert(tauSun));  // sunlight reaching what is seen
#elif VIEW == VIEW_SINGLE
    return u_sigmaS * rho * sun * powdered(scatteringOctavesFromPhases(rayPhases, tauSun, 0, 1, abc.x), rho);
#elif VIEW == VIEW_MULTIPLE && (MS_MODEL == MS_MODEL_SLAB || MS_MODEL == MS_MODEL_ESCAPE || MS_MODEL == MS_MODEL_TABLE)
    return vec3(0.0);  // all in rayOctaves or rayOrders, or the table's (sampleLight)
#elif VIEW == VIEW_MULTIPLE
    return u_sigmaS * rho * sun * powdered(scatteringOctavesFromPhases(rayPhases, tauSun, 1, MS_OCTAVES, abc.x), rho);
#elif VIEW == VIEW_AMBIENT
    return u_sigmaS * rho * ambientRadiance(rayLight, p, layerFraction(p));
#else
    return u_sigmaS * rho * (sun * powdered(scatteringOctavesFromPhases(rayPhases, tauSun, 0, SOURCE_OCTAVES, abc.x), rho)
                             + ambientRadiance(rayLight, p, layerFraction(p)));
#endif
}

#if MS_MODEL == MS_MODEL_SLAB && (VIEW == VIEW_FINAL || VIEW == VIEW_MULTIPLE || VIEW == VIEW_CLOUD_LIGHT)
  #define SLAB_OCTAVES 1
#else
  #define SLAB_OCTAVES 0
#endif
#if SLAB_OCTAVES
// ms_model = slab: the octaves i >= 1 in-scattered along the ray, before the slab's albedo
// (lighting/multiple_scattering.glsl's slabAlbedo) scales them at its end.
vec3 rayOctaves = vec3(0.0);
#endif
#if MS_MODEL == MS_MODEL_ESCAPE && (VIEW == VIEW_FINAL || VIEW == VIEW_MULTIPLE || VIEW == VIEW_CLOUD_LIGHT)
  #define ESCAPE_OCTAVES 1
#else
  #define ESCAPE_OCTAVES 0
#endif
#if ESCAPE_OCTAVES
// ms_model = escape: each octave i >= 1 in-scattered along the ray, before the chance of scattering
// again in the ray's cloud (lighting/multiple_scattering.glsl's rescatteredOctaves) weighs it at its end.
vec3 rayOrders[MAX_SCATTERING_OCTAVES] = vec3[MAX_SCATTERING_OCTAVES](vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0),
                                                                      vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
#endif

#if MS_MODEL == MS_MODEL_TABLE && (VIEW == VIEW_FINAL || VIEW == VIEW_MULTIPLE || VIEW == VIEW_CLOUD_LIGHT)
  #define TABLE_ORDERS 1
#else
  #define TABLE_ORDERS 0
#endif
#if TABLE_ORDERS && MS_TABLE_BASIS
uniform vec3 u_luminanceWeights;
#endif
#if TABLE_ORDERS
MsTableSlices raySlices;  // the ray's layers of the table (set once in main)
#endif

// The light a sample in-scatters toward the camera, times `weight`: the transmittance to the start of
// its step times the step's share of its source (lighting/integration.glsl's stepShare). With
// ms_model = slab its octaves go into rayOctaves, with escape into rayOrders, weighted alike; with
// table the table's higher orders at the sample's optical depths toward the sun and past it on the
// sun's line join its light.
vec3 sampleLight(vec3 p, float rho, float tauSun, float cosTheta, vec3 sun, vec3 abc, float weight) {
#if TABLE_ORDERS
    vec2 line = cloudShadowDepths(rayLight.shadows, p);  // toward the sun from p, and the whole line's
    vec3 m = msTable(raySlices, tauSun, max(line.y - line.x, 0.0));
  #if MS_TABLE_BASIS
    vec3 table = weight * u_sigmaS * rho * dot(sun, u_luminanceWeights) * m;
  #else
    vec3 table = weight * u_sigmaS * rho * sun * m.r;
  #endif
#else
    vec3 table = vec3(0.0);
#endif
#if SLAB_OCTAVES
    rayOctaves += weight * u_sigmaS * rho * sun * powdered(scatteringOctavesFromPhases(rayPhases, tauSun, 1, MS_OCTAVES, abc.x), rho);
#endif
#if ESCAPE_OCTAVES
    gatherOctaves(rayOrders, rayPhases, tauSun, MS_OCTAVES, abc.x, weight * u_sigmaS * rho * sun * powdered(1.0, rho));
#endif
    return table + weight * inScatteredSource(p, rho, tauSun, cosTheta, sun, abc);
}

// A step of extinction sigma and length dt at distance ts, whose sample's light is not yet found: the
// transmittance and the depth's sum go past it (the light's share of lighting/integration.glsl's
// integrateStep), and the result is its light's weight for sampleLight.
float marchedStep(inout vec4 state, inout float depthSum, float sigma, float dt, float ts) {
    float before = state.a;
    state.a *= beerLambert(sigma * dt);
    depthSum += ts * (before - state.a);
    return before * stepShare(sigma, dt, HILLAIRE != 0);
}

// The optical depth toward the sun from p, a sample of density rho > 0 read at `lod` (0 where rho is 0),
// the light's samples at the fraction `along` of their steps, as the primary ones are.
float sunOpticalDepth(vec3 p, vec3 sunDir, float rho, NoiseLod lod, float along) {
#if VIEW == VIEW_PROFILE || VIEW == VIEW_DENSITY
    return 0.0;
#elif LIGHT_VOLUME
    return rho > 0.0 ? lightOpticalDepth(p, sunDir, lod, along) + beyondMarchOpticalDepth(p, sunDir) : 0.0;
#else
    return rho > 0.0 ? marchOpticalDepth(p, sunDir, true, lightStepsAt(lod), lod, along)
                       + beyondMarchOpticalDepth(p, sunDir) : 0.0;
#endif
}

// Most lit samples (density above 0) that the march keeps before it lights them (LitSamples). A define,
// so that a test can make every stretch one sample long (tests/render/test_ladder.py).
// The far field: the layer beyond the march's reach (u_maxDistance), out to where the ray leaves the
// layer (at most FAR_FIELD_DISTANCE, model/layer.glsl), in FAR_FIELD_STEPS steps spaced quadratically (short first),
// jittered as the march's are: the density without its detail (cheapCloudDensity, FAR_FIELD_LOD), the sun's optical
// depth from the cloud shadow maps (the far one beyond the near) in place of a light march, and the
// lighting model of every sample. Only rays cut by u_maxDistance pay for it: those toward the horizon,
// where a deck would otherwise stop short of it and show the clear sky beneath (docs/environment.md).
const int FAR_FIELD_STEPS = 3;
// Its noise: the base at a coarse level and the detail's mean, as the far shadow map reads it (steps of
// tens of kilometres would alias the finest noise, and scattered fetches of it are slow on a CPU).
const NoiseLod FAR_FIELD_LOD = NoiseLod(3.0, 3.0, 1.0);

void marchFarField(inout vec4 state, inout float depthSum, vec3 ro, vec3 rd, float cosTheta, Sunlight light,
                   vec3 abc, float along) {
#if FAR_FIELD && VIEW != VIEW_PROFILE && VIEW != VIEW_DENSITY
    vec2 whole = layerSegment(ro, rd, FAR_FIELD_DISTANCE);
    float t0 = max(u_maxDistance, whole.x), t1 = whole.y;
    // An `if` around the steps, not an early return: llvmpipe skips a branch that no pixel of its group
    // takes, but ran the steps after a return for every group (8 ms of a 100 ms clouds pass).
    if (t1 > t0 && state.a >= u_earlyExitTransmittance) {
        float sigmaT = u_sigmaS + u_sigmaA;
        float n = float(FAR_FIELD_STEPS);
        for (int i = 0; i < FAR_FIELD_STEPS; ++i) {
            float a = float(i) / n, b = float(i + 1) / n;
            float ta = t0 + (t1 - t0) * a * a, tb = t0 + (t1 - t0) * b * b;
            float ts = mix(ta, tb, along);
            vec3 p = ro + rd * ts;
            float rho = cheapCloudDensity(p, FAR_FIELD_LOD);
            if (rho > 0.0) {
                float weight = marchedStep(state, depthSum, sigmaT * rho, tb - ta, ts);
                state.rgb += sampleLight(p, rho, cloudShadowOpticalDepth(p), cosTheta,
                                         SUN_LIGHT * sunlightAt(light, layerFraction(p)), abc, weight);
            }
        }
    }
#endif
}

#ifndef LIT_SAMPLES
#define LIT_SAMPLES 8
#endif

// The lit samples of a stretch of the march, lit after it: where each lies along the ray, its density,
// and the weight of its light (sampleLight). The march's transmittance needs the densities alone, so
// the light toward the sun and the lighting wait until the stretch is marched: a software rasteriser
// (llvmpipe) runs a loop's body for its whole group of pixels while one of them is in it, and lit in
// the loop of primary steps, every primary step of a group paid for the light of any one of its pixels
// (per pixel of a 640x360 frame, 3.5 primary steps, 1.1 of them lit).
struct LitSamples {
    int count;
    float at[LIT_SAMPLES];
    float rho[LIT_SAMPLES];
    float weight[LIT_SAMPLES];
};

void main() {
#if TEMPORAL_UPSCALE
    if (blockOfTexel(ivec2(gl_FragCoord.xy)).x >= u_upscaleLayout.y) discard;  // between the column groups
#endif
    vec3 noise = jitterNoise();
    vec2 uv = frameUv(renderPixel() + pixelOffset(noise.xy));
    o_depth = vec4(u_maxDistance, 0.0, 0.0, 0.0);
#if VIEW == VIEW_COVERAGE
    o_cloud = vec4(vec3(coverageAt(mapPosition(uv))), 0.0);
#elif VIEW == VIEW_TYPE
    o_cloud = vec4(vec3(cloudTypeAt(mapPosition(uv))), 0.0);
#else
    vec3 ro = u_cameraPosition;
    vec3 rd = cameraRay(uv);
    vec2 segment = layerSegment(ro, rd, u_maxDistance);
    vec3 sunDir = sunDirection();
    Sunlight light = raySunlight(ro + rd * segment.x, sunDir);  // E through the air, at the layer's base and top
    rayLight = rayAmbient(ro + rd * segment.x, sunDir, light);   // the sky's light, and the deck above
    float cosTheta = dot(rd, sunDir);  // between the sunlight's and the scattered light's directions
    float sigmaT = u_sigmaS + u_sigmaA;
    vec3 abc = vec3(u_msA, u_msB, u_msC);
    octavePhases(cosTheta, MS_OCTAVES, abc, rayPhases);  // the phase is the same along the ray
#if MS_MODEL == MS_MODEL_TABLE
    // The table carries all the sunlight scattered more than once, the diffuse light deep in a deck among
    // it (it is fitted without lighting/ambient.glsl's diffuse sunlight, which reads sunTop alone).
    rayLight.sunTop = vec3(0.0);
#endif
#if TABLE_ORDERS
    raySlices = msTableSlices(sunDir.y, u_coverage, u_msPhaseAsymmetry);
#endif
    float along = segmentFraction(noise.z);  // where inside each step this frame samples

    vec4 state = vec4(0.0, 0.0, 0.0, 1.0);  // (in-scattered radiance, transmittance)
    float depthSum = 0.0;                    // sum of sample distance * opacity added
    float t = segment.x;
#if SKIP_EMPTY
    segment.y = boundedSegment(ro, rd, segment).y;  // its end (the start stays: the same steps up to there)
    LodScale lodAt = lodScale();  // the levels' per-ray constants
    float steps = 0.0;   // steps taken, in step_size lengths: a longer step counts as those it spans
    float budget = float(u_maxSteps);
    bool done = false;   // the ray exited early
    // Empty space and cloud are marched by two loops, one after the other, inside a loop over the
    // ray's spans of cloud. A software rasteriser (llvmpipe) runs a branch for its whole group of
    // pixels whenever one pixel of the group takes it: one loop for both kinds of step would light
    // every empty step of a group in which any pixel had found cloud. It also runs a loop's body for
    // the whole group until the test that ends the loop, and leaves it only there: so every loop here
    // tests its exit at the end of its body, which an `if` opens to the pixels still in it. A test in
    // the loop's header ran one more body, for no pixel, each time a group left a loop (the clouds
    // pass at 640x360: 17 % of its time).
    bool spans = steps < budget && t < segment.y;  // this pixel marches a span
    int span = 0;
    float bound = 0.0;  // the last sample's density bound, which caps the next primary step
    int emptyRun = 0;   // consecutive empty primary samples
    // The march goes in stretches of at most LIT_SAMPLES lit samples, each lit after it is marched.
    // A stretch ends where the ray does, or where its samples fill: the next one then goes on with the
    // run of primary steps it was in (`resume`), or with the next span. At 640x360, 0.4 % of the
    // pixels have more than eight.
    LitSamples lit;
    bool resume = false;
  #if SPACE_SKIPPING
    // Cells whose bound is at most u_skipDensity along the ray are crossed in one step, once a ray, where
    // it starts (render/space_skipping.glsl). Not at every long step: llvmpipe runs the walk's `if` for its
    // whole group of pixels at every step whenever one pixel of the group needs it, and the walk cost more
    // than the steps it saved. Nor at every span: its loop runs once for a group at each, and after a
    // cloud the cells around seldom hold none (the light-volume rung at 640x360: 87.0 -> 84.2 ms, the
    // same 42.06 dB against the reference).
    vec2 walk = walkEmptyCells(ro, rd, t, segment.y);
    steps += (walk.x - t) / u_stepSize;
    t = walk.x;
    spans = steps < budget && t < segment.y;
  #endif
    do {
        lit.count = 0;
        do {
            if (spans) {
                if (!resume) {
                    // Long steps through empty space, on the cheap density, until a sample finds
                    // cloud; then the step back: the primary steps start one step before that sample.
                    bound = 0.0;
                    bool longSteps = steps < budget && t < segment.y;
                    do {
                        if (longSteps) {
                            float dtLong = min(stepLength(t) * u_emptyStepFactor, segment.y - t);
                            steps += dtLong / u_stepSize;
                            float ts = t + along * dtLong;
                            // Judged at the primary steps' level of detail, which the steps after finding
                            // cloud read.
                            bound = probeBound(ro + rd * ts, noiseLod(ts, lodAt));
                            bool found = bound > u_skipDensity;
                            t = found ? max(t, ts - (1.0 + along) * stepLength(ts)) : t + dtLong;
                            longSteps = !found && steps < budget && t < segment.y;
                        }
                    } while (longSteps);
                    emptyRun = 0;
                }
                // Primary steps with the detail noise, until a run of empty samples (or a full stretch).
                bool primarySteps = steps < budget && t < segment.y;
                do {
                    if (primarySteps) {
                        float dt = min(primaryStep(t, bound, stepsCapped(t, lodAt)), segment.y - t);
                        steps += dt / u_stepSize;
                        float ts = t + along * dt;
                        vec3 p = ro + rd * ts;
                        t += dt;
                        NoiseLod lod = noiseLod(ts, lodAt);
                        vec2 cheap = cheapDensity(p, lod);
                        bool empty = cheap.y <= u_skipDensity;  // at most this dense: no detail, no lighting
                        bound = cheap.y;
                        emptyRun = empty ? emptyRun + 1 : 0;
                        float rho = empty ? 0.0 : fullDensity(p, cheap, lod);
                        if (rho > 0.0) {
                            lit.at[lit.count] = lightPoint(t - dt, dt, sigmaT * rho, along, HILLAIRE != 0);
                            lit.rho[lit.count] = rho;
                            lit.weight[lit.count] = marchedStep(state, depthSum, sigmaT * rho, dt, ts);
                            ++lit.count;
                        }
                        done = state.a < u_earlyExitTransmittance;
                        primarySteps = steps < budget && t < segment.y && emptyRun < EMPTY_RUN_TO_LONG_STEPS && !done
                                       && lit.count < LIT_SAMPLES;
                    }
                } while (primarySteps);
                // Stopped by its full stretch alone, the run of primary steps goes on in the next one.
                resume = lit.count == LIT_SAMPLES && steps < budget && t < segment.y
                         && emptyRun < EMPTY_RUN_TO_LONG_STEPS && !done;
                if (!resume) {
                    ++span;
                    spans = span < u_maxSteps && steps < budget && t < segment.y && !done;
                }
            }
        } while (spans && lit.count < LIT_SAMPLES);
        // The stretch's light: toward the sun from each lit sample, and its lighting.
        int k = 0;
        bool lighting = lit.count > 0;
        do {
            if (lighting) {
                float ts = lit.at[k];
                vec3 p = ro + rd * ts;
                float rho = lit.rho[k];
                float tauSun = sunOpticalDepth(p, sunDir, rho, noiseLod(ts, lodAt), along);
                state.rgb += sampleLight(p, rho, tauSun, cosTheta, SUN_LIGHT * sunlightAt(light, layerFraction(p)), abc,
                                         lit.weight[k]);
                ++k;
                lighting = k < lit.count;
            }
        } while (lighting);
    } while (spans);
#else
    // The reference: every noise, the light march and the lighting at every step.
    bool done = false;
    float steps = 0.0;   // in step_size lengths, as above
    while (steps < float(u_maxSteps) && t < segment.y && !done) {
        float dt = min(stepLength(t), segment.y - t);
        steps += dt / u_stepSize;
        float ts = t + along * dt;
        vec3 p = ro + rd * ts;
        t += dt;
  #if VIEW == VIEW_PROFILE
        float rho = dimensionalProfile(p) * u_densityMultiplier;
        float tauSun = 0.0;
  #elif VIEW == VIEW_DENSITY
        float rho = referenceDensity(p);
        float tauSun = 0.0;
  #else
        float rho = referenceDensity(p);
        vec3 lp = ro + rd * lightPoint(t - dt, dt, sigmaT * rho, along, HILLAIRE != 0);  // where the step's light is found, as above
        float tauSun = referenceOpticalDepth(lp, sunDir);
  #endif
  #if VIEW == VIEW_PROFILE || VIEW == VIEW_DENSITY
        vec3 lp = p;
  #endif
        float weight = marchedStep(state, depthSum, sigmaT * rho, dt, ts);
        state.rgb += sampleLight(lp, rho, tauSun, cosTheta, SUN_LIGHT * sunlightAt(light, layerFraction(lp)), abc, weight);
        done = state.a < u_earlyExitTransmittance;
    }
#endif
    marchFarField(state, depthSum, ro, rd, cosTheta, light, abc, along);
#if SLAB_OCTAVES
    state.rgb += slabAlbedo(state.a, u_msSlabDepth) * rayOctaves;
#endif
#if ESCAPE_OCTAVES
    state.rgb += rescatteredOctaves(rayOrders, MS_OCTAVES, state.a, u_msEscapeDepth);
#endif
    float opacity = 1.0 - state.a;
    o_depth.r = opacity > 1e-4 ? depthSum / opacity : u_maxDistance;
  #if ATMOSPHERE && (VIEW == VIEW_FINAL || VIEW == VIEW_AERIAL)
    // Aerial perspective at the cloud's depth, per frame, so that the temporal window averages the
    // depth's jitter with everything else: the air between the camera and the cloud attenuates its
    // light and scatters in its own where the cloud hides what is behind it.
    //   L_c' = T_air(d_c) L_c + S_air(d_c) (1 - Tr_c)
    vec4 air = aerialPerspective(uv, o_depth.r);
    vec3 airLight = air.rgb * sunRadiance() * opacity;
    #if VIEW == VIEW_AERIAL
    state.rgb = airLight;
    #else
    state.rgb = state.rgb * air.a + airLight;
    #endif
  #endif
  #if VIEW == VIEW_FINAL || VIEW == VIEW_SINGLE || VIEW == VIEW_MULTIPLE || VIEW == VIEW_AMBIENT || VIEW == VIEW_CLOUD_LIGHT || VIEW == VIEW_AERIAL
    o_cloud = state;
  #else
    o_cloud = vec4(state.rgb, 0.0);
  #endif
#endif
}
