// The primary ray march's helpers: the step length, the density split into a
// cheap part and the detail, and the reference's density and light march.
//
//   variable step:   dt(t) = max(step_size, step_growth * t)
//   base:            base = saturate(N_base - (1 - dp))              (no detail noise)
//   full density:    rho  = saturate(remap(base, e * detail, 1, 0, 1)) * multiplier
//   cheap density:   rho_max = saturate(remap(base, e * detail_min, 1, 0, 1)) * multiplier
//
// The split gives exactly model/density.glsl's cloudDensity (tests/test_ladder.py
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

// Length of the primary step that starts at distance t from the camera.
float stepLength(float t) {
    return max(u_stepSize, u_stepGrowth * t);
}

// The cheap density at p, given its dimensional profile dp: the base shape only.
float baseDensity(vec3 p, float dp) {
    if (dp <= 0.0) return 0.0;
    return erodedBase(p, dp);
}

// An upper bound of the full density, from the base alone: the least detail erodes least.
float densityBound(float base) {
    return erodeByDetail(base, u_detailMinimum);
}

// The full density from the base (where base > 0): the detail noise erodes it.
float detailedDensity(vec3 p, float base) {
    return erodeByDetail(base, detailErosion(p));
}

// marchOpticalDepth (lighting/light_march.glsl) with the reference's density.
float referenceOpticalDepth(vec3 p, vec3 sunDir) {
    return marchOpticalDepth(p, sunDir, false);
}
