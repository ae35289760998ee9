// Level of detail by distance: the noise levels and the light steps of a primary sample,
// from its footprint.
//
//   footprint w = pixel angle * t                          (the pixel's width at distance t)
//   base level  = log2(w / base voxel),   detail level = log2(w / detail voxel)
//   fade        = smoothstep(1/2, 1, w / detail cell)      (the detail's first octave)
//   light steps = max(LOD_MIN_LIGHT_STEPS, round(light_steps / (1 + base level)))
//
// A sample stands for the pixel's width across the ray: noise whose cells are smaller than
// that aliases into grain that the four frames of the temporal window cannot average away;
// pre-filtered levels (the volumes' mipmaps, read one level per fetch with textureLod)
// remove those cells before they are sampled. The fade erodes by the detail's mean where
// its cells are lost, so density is conserved on average. Without LOD every sample reads
// level 0 at full detail. The step's length along the ray is not in the footprint: the
// far steps are many times the pixel's width (3 % of the distance against 0.3 % at fov 65
// and 360 rows), but a footprint of an eighth, a quarter or half of the step, tried, left the
// stratocumulus speckle as it was (27.4 -> 27.4, 27.2, 27.2: scripts/speckle); long steps
// into cloud are capped by their optical depth instead (render/march.glsl).
//
// Reference: three-clouds (texture level, detail fade and light steps by distance);
// L. Williams, "Pyramidal Parametrics", SIGGRAPH 1983 (mipmaps).

#include "params.glsl"
#include "../model/density.glsl"

//: Fewest light steps far away.
const int LOD_MIN_LIGHT_STEPS = 2;

//: The detail level (log2 of the footprint in detail voxels) from which primary steps into
//: cloud are capped by their optical depth (render/march.glsl's primaryStep).
const float CAPPED_STEP_LEVEL = 1.0;

// Width of one pixel of the clouds pass at distance 1, in radians.
float pixelAngle() {
    return 2.0 * tan(radians(u_fov) * 0.5) * u_renderScale / u_resolution.y;
}

// The per-ray constants of the levels: the levels at distance 1 (log2 of the pixel's width there in
// each volume's voxels), and so on. The march reads them at every step; computed once (lodScale),
// a software rasteriser no longer pays a tangent, the divisions and one of two logarithms a sample.
struct LodScale {
    float base;        // log2(pixel angle / base voxel)
    float detail;      // log2(pixel angle / detail voxel)
    float fadeWidth;   // pixel angle / detail cell
    float cappedFrom;  // the distance from which the detail level reaches CAPPED_STEP_LEVEL
};

LodScale lodScale() {
    float angle = pixelAngle();
    float baseVoxel = u_baseScale / float(textureSize(u_baseNoise, 0).x);
    float detailVoxel = u_detailScale / float(textureSize(u_detailNoise, 0).x);
    float detailCell = u_detailScale / float(u_detailFrequency);
    float detail = log2(angle / detailVoxel);
    return LodScale(log2(angle / baseVoxel), detail, angle / detailCell, exp2(CAPPED_STEP_LEVEL - detail));
}

// The levels of a sample at distance t.
NoiseLod noiseLod(float t, LodScale s) {
#if LOD
    float level = log2(t);  // + log2(pixel angle / voxel): log2 of the footprint in voxels
    return NoiseLod(max(0.0, level + s.base), max(0.0, level + s.detail), smoothstep(0.5, 1.0, t * s.fadeWidth));
#else
    return FULL_DETAIL;
#endif
}

// The levels at distance t, the constants found anew (for a lone sample).
NoiseLod noiseLod(float t) {
    return noiseLod(t, lodScale());
}

// The light march's step count at a sample read at `lod`.
int lightStepsAt(NoiseLod lod) {
#if LOD
    return max(min(LOD_MIN_LIGHT_STEPS, u_lightSteps), int(round(float(u_lightSteps) / (1.0 + lod.base))));
#else
    return u_lightSteps;
#endif
}

// Whether the primary steps starting at distance t are capped by their optical depth: only
// where a pixel spans several detail voxels. There a long step's one sample, opaque in cloud
// and clear in a gap, differs from its neighbour's below the size of a pixel: grain. Nearer,
// the same differences span pixels and are the clouds' edges, which capping only blurs (and
// pays for: a cap from 4 km, where the steps start to grow, cost 15 % of the default frame).
bool stepsCapped(float t, LodScale s) {
#if LOD
    return t >= s.cappedFrom;  // noiseLod(t, s).detail >= CAPPED_STEP_LEVEL
#else
    return false;
#endif
}
