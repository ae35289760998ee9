#version 330 core
// The first pass of the separable Catmull-Rom upsample (render/upsample.glsl, catmullRomSumFromRows):
// at the output's width and the clouds pass's height, each texel is its row of the clouds interpolated
// along x at the output column's point. The present pass interpolates four of these rows along y.

#include "params.glsl"
#include "upsample.glsl"

uniform sampler2D u_clouds;  // the resolved window at the render resolution

out vec4 o_rows;

void main() {
    o_rows = catmullRomRow(u_clouds, gl_FragCoord.x / u_renderScale, int(gl_FragCoord.y));
}
