#version 330 core
// The path tracer's running sums as the image the present pass composes, like the real-time
// resolve's: rgb = the mean in-scattered radiance, a = the mean transmittance of the camera ray.

#include "params.glsl"

uniform sampler2D u_truthSum;
uniform sampler2D u_truthExtra;

out vec4 o_color;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 sum = texelFetch(u_truthSum, pixel, 0);
    float n = max(sum.a, 1.0);
    o_color = vec4(sum.rgb / n, texelFetch(u_truthExtra, pixel, 0).r / n);
}
