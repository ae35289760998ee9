#version 330 core
// The coverage majorant: for each cell of MAJORANT_CELL x MAJORANT_CELL weather-map texels, the
// largest coverage noise (R) that bilinear filtering can reach from a chunk of ray starting in the
// cell and ending within MAJORANT_REACH cells of it: every texel of those cells, widened by one
// texel (a filtered point mixes the texels around it). The map tiles, so the reach wraps.
// The path tracer's majorant and the march's empty-space skipping read it (model/density_bound.glsl);
// The host's coverage_majorant (its majorant module) is its numpy statement.

#include "params.glsl"

uniform sampler2D u_weatherMap;

out vec4 o_majorant;

void main() {
    ivec2 size = textureSize(u_weatherMap, 0);
    ivec2 first = ivec2(gl_FragCoord.xy) * MAJORANT_CELL - MAJORANT_REACH * MAJORANT_CELL - 1;
    int reach = (2 * MAJORANT_REACH + 1) * MAJORANT_CELL + 2;
    float n = 0.0;
    for (int j = 0; j < reach; ++j) {
        for (int i = 0; i < reach; ++i) {
            ivec2 texel = (first + ivec2(i, j) + 4 * size) % size;
            n = max(n, texelFetch(u_weatherMap, texel, 0).r);
        }
    }
    o_majorant = vec4(n, 0.0, 0.0, 1.0);
}
