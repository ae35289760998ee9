// Temporal upscaling's clouds target (the host's upscale_layout): one texel per 4x4 block
// of render pixels, its block columns in UPSCALE_COLUMN_GROUPS groups, column b in group
// g = b mod groups at x = g * stride + b div groups, each group starting on a tile of its own. A
// software rasteriser (llvmpipe) bins a pass into 64x64 tiles and runs each tile on one thread: the
// blocks of a 640x360 frame (40x23) fitted one tile, and the pass ran on one of two threads. The
// texels between the groups stand for no block; the clouds pass discards them, which llvmpipe skips
// for a whole group of pixels.
//
//   u_upscaleLayout = (stride, blocks across)

#include "params.glsl"

#ifndef UPSCALE_COLUMN_GROUPS
#define UPSCALE_COLUMN_GROUPS 2
#endif

// The block that texel `texel` of the target stands for (its x at least the blocks across: none).
ivec2 blockOfTexel(ivec2 texel) {
    int group = texel.x / u_upscaleLayout.x;
    return ivec2((texel.x - group * u_upscaleLayout.x) * UPSCALE_COLUMN_GROUPS + group, texel.y);
}

// The texel of the target that holds block `block`.
ivec2 texelOfBlock(ivec2 block) {
    int group = block.x % UPSCALE_COLUMN_GROUPS;
    return ivec2(group * u_upscaleLayout.x + block.x / UPSCALE_COLUMN_GROUPS, block.y);
}
