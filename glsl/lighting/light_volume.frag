#version 330 core
// The light volume (lighting/light_volume.glsl): at each texel of each slice, the optical depth toward
// the sun of the light march's steps past its first LIGHT_DETAIL_STEPS, the ones a lit sample would
// march with the detail noise's mean (cheapCloudDensity), at full level of detail.

#include "params.glsl"
#include "../lighting/sun.glsl"
#include "light_volume.glsl"

out vec4 o_depth;

void main() {
    float size = u_targetSize.y;
    float slice = floor(gl_FragCoord.x / size);
    vec2 uv = vec2(gl_FragCoord.x - slice * size, gl_FragCoord.y) / size;
    vec3 p = lightVolumePoint(uv, slice / float(LIGHT_VOLUME_SLICES - 1));
    o_depth = vec4(farOpticalDepth(p, sunDirection(), min(LIGHT_DETAIL_STEPS, u_lightSteps), FULL_DETAIL), 0.0, 0.0, 1.0);
}
