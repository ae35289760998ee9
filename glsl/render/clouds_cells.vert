#version 330 core
// The clouds pass's geometry: its target in cells of CLOUD_CELL x CLOUD_CELL texels, a point of that size
// each (the host's CloudsPass draws one vertex a cell). With GROUND_CULL a cell is left out, its
// point moved off the target, where the rays through its corners, widened by a texel for the pixel jitter,
// all meet the ground before the layer (model/layer.glsl's meetsGroundFirst; the rays through the cell lie
// between its corners' in a cap that holds them all). The ray march would find nothing there: the pass
// clears its target to what it writes for such a ray first. A software rasteriser (llvmpipe) runs every
// loop of the march once for a group of pixels whose rays meet no layer, and its early tests skip no
// fragment of a full-screen triangle.

#include "params.glsl"
#include "camera.glsl"
#include "../model/layer.glsl"

#ifndef GROUND_CULL
#define GROUND_CULL 0
#endif

// How far inside the ground's cone, in cosine, a corner's ray must be (about a tenth of a pixel's width at 360 rows).
const float GROUND_MARGIN = 3e-4;

// Whether every ray through the texels [first, last) of the clouds target meets the ground before the layer.
bool cellMeetsGround(vec2 first, vec2 last) {
#if GROUND_CULL
    vec2 lo = first - 1.0, hi = last + 1.0;
    return meetsGroundFirst(u_cameraPosition, cameraRay(frameUv(lo)), GROUND_MARGIN)
        && meetsGroundFirst(u_cameraPosition, cameraRay(frameUv(vec2(hi.x, lo.y))), GROUND_MARGIN)
        && meetsGroundFirst(u_cameraPosition, cameraRay(frameUv(vec2(lo.x, hi.y))), GROUND_MARGIN)
        && meetsGroundFirst(u_cameraPosition, cameraRay(frameUv(hi)), GROUND_MARGIN);
#else
    return false;
#endif
}

void main() {
    ivec2 size = ivec2(u_targetSize);
    int columns = (size.x + CLOUD_CELL - 1) / CLOUD_CELL;
    ivec2 index = ivec2(gl_VertexID % columns, gl_VertexID / columns);
    vec2 first = vec2(index * CLOUD_CELL), last = vec2(min((index + 1) * CLOUD_CELL, size));
    // A point is drawn where its centre lies on the target: the last row's and column's move inward (and
    // cover a few texels of the cells before them again, which they shade alike).
    vec2 centre = min(first + 0.5 * float(CLOUD_CELL), vec2(size) - 0.5);
    gl_PointSize = float(CLOUD_CELL);
    gl_Position = cellMeetsGround(first, last) ? vec4(2.0, 2.0, 0.0, 1.0) : vec4(centre / u_targetSize * 2.0 - 1.0, 0.0, 1.0);
}
