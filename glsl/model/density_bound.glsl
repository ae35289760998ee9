// Upper bounds of the cloud density over a chunk of a ray, from the coverage majorant
// (model/coverage_majorant.frag, baked once per change of the weather map) and the height
// profile's analytic bound. The path tracer's majorant (truth/medium.glsl) and the march's
// empty-space skipping (render/clouds.frag, SPACE_SKIPPING) read them.
//
// The density is
//   rho = erodeByDetail(saturate(N - (1 - dp)), detail) <= erodeByDetail(dp, detail_min)
// (N <= 1; erodeByDetail rises with its base and falls with the detail), and the profile
//   dp = shapedCoverage(coverage(n), h) heightGradient(type, h)
// is bounded by the largest coverage noise n a chunk of at most a cell's width starting in the
// cell can meet (the majorant's texel) and by the height profile's largest value over the chunk's
// heights. The simulated weather stretches the profile under its local top b >= 0.05 (h / b), so
// there the heights reach up to hi / 0.05.

#include "params.glsl"
#include "coverage.glsl"
#include "height_gradient.glsl"
#include "layer.glsl"
#include "shape.glsl"
#include "density.glsl"

uniform sampler2D u_coverageMajorant;  // the largest coverage noise each cell's chunks can meet

// The lowest local top the simulated weather stretches its profile under (model/density.glsl).
const float LEAST_LOCAL_TOP = 0.05;

// The weather-map texel coordinates (unwrapped) of the point xz.
vec2 weatherTexel(vec2 xz) {
    return weatherUv(xz) * vec2(textureSize(u_weatherMap, 0));
}

// The majorant's value for the cell holding the weather texel q (unwrapped).
float cellCoverageNoise(vec2 q) {
    ivec2 size = textureSize(u_weatherMap, 0);
    ivec2 texel = ivec2(floor(q)) % size;
    texel += size * ivec2(lessThan(texel, ivec2(0)));
    return texelFetch(u_coverageMajorant, texel / MAJORANT_CELL, 0).r;
}

// The majorant's value for the cell at index `cell` of the majorant's grid (unwrapped).
float majorantCell(ivec2 cell) {
    ivec2 cells = textureSize(u_coverageMajorant, 0);
    cell %= cells;
    cell += cells * ivec2(lessThan(cell, ivec2(0)));
    return texelFetch(u_coverageMajorant, cell, 0).r;
}

// An upper bound of rho on a chunk of length l from a to b whose largest coverage noise is at most n.
float profileDensityBound(float n, vec3 a, vec3 b, float l) {
    float ha = layerFraction(a), hb = layerFraction(b);
    // A straight chord dips below its ends' heights by at most its sagitta, l^2 / (8 R).
    float sag = l * l / (8.0 * u_planetRadius) / (u_cloudTop - u_cloudBottom);
    float lo = min(ha, hb) - sag, hi = max(ha, hb);
#if WEATHER == WEATHER_SIMULATED
    hi /= LEAST_LOCAL_TOP;
#endif
    float dp = shapedCoverageBound(coverageFromNoise(n, u_coverage), max(lo, 0.0), min(hi, 1.0))
             * heightGradientBound(lo, hi);
    return dp > 0.0 ? erodeByDetail(dp, u_detailMinimum) : 0.0;
}

// An upper bound of rho on a chunk of length l starting at a (in a's cell, l at most a cell's
// width) and ending at b.
float chunkDensityBound(vec3 a, vec3 b, float l) {
    return profileDensityBound(cellCoverageNoise(weatherTexel(a.xz)), a, b, l);
}
