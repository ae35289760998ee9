// Empty space in one step (SPACE_SKIPPING): the march crosses a coverage-majorant cell in one
// step where the cell's density bound along the ray (model/density_bound.glsl) is at most
// u_skipDensity, what the long steps through empty space count as none (at 0: exactly empty),
// and so enters cloud no later than those steps would: what it jumps holds none they would light.
//
// Reference: A. Schneider, "Nubis, Evolved: Real-Time Volumetric Clouds for Skies, Environments,
// and VFX", SIGGRAPH 2022 (empty space leapt on a coarse bound of the density).

#include "../model/density_bound.glsl"

// Most cells the walk crosses (the long steps go on from where it stopped).
const int CELLS_PER_WALK = 8;

// Walks the majorant's cells along the ray (ro, rd) from t (a 2-D DDA over the map) while the bound
// of the density on the ray's way through each is at most u_skipDensity: x = where the walk stopped
// (the start of the first cell that may hold cloud, or `end`), y = the end of that cell (the march
// need not read it again before there). The map's side is a whole number of cells (schema.check).
vec2 walkEmptyCells(vec3 ro, vec3 rd, float t, float end) {
    float cellsPerMetre = float(textureSize(u_weatherMap, 0).x) / (u_coverageScale * float(MAJORANT_CELL));
    vec2 q = weatherTexel((ro + rd * t).xz) / float(MAJORANT_CELL);  // in cells
    vec2 d = rd.xz * cellsPerMetre;                                   // cells per metre of ray
    vec2 cell = floor(q);
    vec2 dir = vec2(d.x >= 0.0 ? 1.0 : -1.0, d.y >= 0.0 ? 1.0 : -1.0);
    vec2 across = 1.0 / max(abs(d), vec2(1e-12));                     // metres of ray per cell crossed
    vec2 next = t + (dir * (cell - q) + max(dir, 0.0)) * across;      // where the ray leaves the cell, per axis
    for (int i = 0; i < CELLS_PER_WALK && t < end; ++i) {
        float exit = min(min(next.x, next.y), end);
        float n = majorantCell(ivec2(cell));
        // Most cells are empty by their coverage alone, before any height; a cell the ray only
        // touches (at its start, on a boundary) holds none of it.
        if (exit > t && coverageFromNoise(n, u_coverage) > 0.0
            && profileDensityBound(n, ro + rd * t, ro + rd * exit, exit - t) > u_skipDensity) {
            return vec2(t, exit);
        }
        t = exit;
        bool alongX = next.x < next.y;
        cell += alongX ? vec2(dir.x, 0.0) : vec2(0.0, dir.y);
        next += alongX ? vec2(across.x, 0.0) : vec2(0.0, across.y);
    }
    return vec2(t, t);
}
