// The primary ray march's helpers: the step length, the density split into a
// cheap part and the detail, and the reference's density and light march.
//
//   variable step:   dt(t) = max(step_size, step_growth * t)
//   in cloud, far:   dt    = min(dt(t), max(step_size, MAX_STEP_OPTICAL_DEPTH / (sigma_t rho_max)))
//                    (rho_max: the last sample's cheap density bound; far: where LOD reads the
//                    detail at level CAPPED_STEP_LEVEL or coarser, render/lod.glsl's stepsCapped)
//   base:            base = saturate(N_base - (1 - dp))              (no detail noise)
//   full density:    rho  = saturate(remap(base, e * detail, 1, 0, 1)) * multiplier
//   cheap density:   rho_max = saturate(remap(base, e * detail_min, 1, 0, 1)) * multiplier
//                    (detail_min: the least detail at the sample's height, detailMinimumAt)
//
// The split gives exactly model/density.glsl's cloudDensity (tests/render/test_ladder.py
// pins that). remap(base, a, 1, 0, 1) falls as a rises, so with detail_min the
// detail texture's least value (u_detailMinimum, from the host) the cheap density
// is an upper bound of the full one: skipping samples whose cheap density is at
// most a threshold skips only samples at most that dense, and at 0 changes nothing.
// The reference (no skipping) evaluates every noise and the light march at every
// step, with no early-outs, as a march without the ladder's optimisations does.
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero
// Dawn", SIGGRAPH 2015 (cheap density first, long steps through empty space).

#include "params.glsl"
#include "../model/density.glsl"
#include "../lighting/light_march.glsl"
#include "../lighting/light_beyond_march.glsl"

// Length of the primary step that starts at distance t from the camera.
float stepLength(float t) {
    return max(u_stepSize, u_stepGrowth * t);
}

// Most optical depth one far primary step may span at the density of the sample before it.
// A far step of the variable step size (1.2 km at 40 km) at cloud density spans an optical
// depth of tens: its one jittered sample then makes the pixel opaque when it lands in cloud
// and clear when it lands in a gap, and neighbouring pixels, sampling at other offsets,
// sparkle (the grain of the horizon band; measured by scripts/horizon-sparkle). Capped,
// a step into cloud is short enough that its sample stands for the step.
const float MAX_STEP_OPTICAL_DEPTH = 1.0;

// The primary step at distance t after a sample whose cheap density bound was `bound`:
// stepLength(t), and where `capped`, shortened to MAX_STEP_OPTICAL_DEPTH at that density but
// never below step_size.
float primaryStep(float t, float bound, bool capped) {
    float sigmaT = u_sigmaS + u_sigmaA;
    float cap = capped ? max(u_stepSize, MAX_STEP_OPTICAL_DEPTH / max(sigmaT * bound, 1e-9)) : stepLength(t);
    return min(stepLength(t), cap);
}

// The cheap density at p, given its dimensional profile dp: the base shape only.
float baseDensity(vec3 p, float dp, NoiseLod lod) {
    if (dp <= 0.0) return 0.0;
    return erodedBase(p, dp, lod);
}

float baseDensity(vec3 p, float dp) {
    return baseDensity(p, dp, FULL_DETAIL);
}

// An upper bound of the full density at height fraction h, from the base alone: the least
// detail erodes least.
float densityBound(float base, float h) {
    return erodeByDetail(base, detailMinimumAt(h));
}

float densityBound(float base) {
    return erodeByDetail(base, u_detailMinimum);
}

// The full density from the base (where base > 0): the detail noise erodes it.
float detailedDensity(vec3 p, float base, NoiseLod lod) {
    return erodeByDetail(base, detailNoise(p, lod));
}

float detailedDensity(vec3 p, float base) {
    return detailedDensity(p, base, FULL_DETAIL);
}

//: Height fraction added to densityTop against float rounding in it and in layerFraction
//: (2.5 m of a 2.5 km layer).
const float DENSITY_TOP_MARGIN = 1e-3;

// The height fraction above which the density bound of the march's cheap samples
// (densityBound, above) is at most `threshold` at every point, whatever the
// weather map holds (0 where it is nowhere above it). That bound is
//   erodeByDetail(saturate(N - (1 - dp)), detail_min(h)) <= erodeByDetail(dp, detailLeast())
// (N <= 1), at most threshold where dp <= b*, and dp = shapedCoverage(c, h) heightGradient(type, h)
// is at most the shaped coverage of the largest coverage noise (1) times the larger of the two
// trapezoids (the type mixes them). The simulated weather reads the profile at h / b >= h: higher,
// where it is no larger. Only the top is bounded: a ray then crosses the bounded part of the layer
// in one stretch wherever it crosses the layer in one (they share the base).
float densityTop(float threshold) {
    if (threshold >= u_densityMultiplier) return 0.0;
    float erosion = u_erosion * detailLeast();
    float most = erosion + threshold / u_densityMultiplier * (1.0 - erosion);  // b*: the most dp at threshold
    float cover = shapedCoverageBound(coverageFromNoise(1.0, u_coverage), 0.0, 1.0);
    if (most >= cover) return 0.0;
    float level = most / cover;  // the height gradient above which the bound can exceed threshold
    float top = max(trapezoidTop(u_stratusGradient, u_stratusGradientInverse, level),
                    trapezoidTop(u_cumulusGradient, u_cumulusGradientInverse, level));
    return min(top + DENSITY_TOP_MARGIN, 1.0);
}

// The part of the layer's stretch `segment` of the ray (ro, rd) that the long steps need to march:
// below the height where the density bound falls to u_skipDensity everywhere (densityTop), what the
// long steps count as empty; with HEIGHT_BOUND off, all of it. The march ends there (render/clouds.frag)
// and keeps its start, so that it takes the same steps as before up to that end.
vec2 boundedSegment(vec3 ro, vec3 rd, vec2 segment) {
#if HEIGHT_BOUND
    vec2 below = shellSegment(ro, rd, u_maxDistance, u_cloudBottom, layerAltitude(densityTop(u_skipDensity)));
    return vec2(max(segment.x, below.x), min(segment.y, below.y));
#else
    return segment;
#endif
}

// marchOpticalDepth (lighting/light_march.glsl) with the reference's density, and what lies beyond
// the march (lighting/light_beyond_march.glsl).
float referenceOpticalDepth(vec3 p, vec3 sunDir) {
    return marchOpticalDepth(p, sunDir, false) + beyondMarchOpticalDepth(p, sunDir);
}
