#version 330 core
// The present pass: clouds over the sky behind them (L = scattered + Tr * L0),
// exposure, tone mapping and the sRGB encoding, at the output resolution.
// A clouds pass at half or quarter resolution is upsampled here (render/upsample.glsl);
// the sky is evaluated per output pixel, so it stays sharp at any render scale.
// Debug views of a term's radiance skip the sky; views of a value in [0, 1]
// (maps, profile, density, transmittance) show it as it is.

#include "params.glsl"
#include "camera.glsl"
#include "upsample.glsl"
#include "../lighting/sky.glsl"
#include "../common/tone_mapping.glsl"

uniform sampler2D u_clouds;  // the resolved window at the render resolution

out vec4 o_color;

vec3 displayed(vec3 radiance) {
    radiance *= u_exposure;
#if TONE_MAPPING == TONE_MAPPING_ACES
    radiance = toneMapAces(radiance);
#elif TONE_MAPPING == TONE_MAPPING_REINHARD
    radiance = toneMapReinhard(radiance);
#endif
    return encodeSrgb(radiance);
}

// UPSAMPLE (set by the pipeline): 1 when the clouds pass is at half or quarter resolution.
// A define, not a test of u_renderScale: llvmpipe still paid for the upsample behind that
// uniform test at full resolution (4.2 against 1.5 ms at 320x180).
vec4 cloudsAt(vec2 fragCoord) {
#if !UPSAMPLE
    return texelFetch(u_clouds, ivec2(fragCoord), 0);
#else
    vec2 pos = fragCoord / u_renderScale;
  #if UPSAMPLE_FILTER == UPSAMPLE_FILTER_EDGE_AWARE
    return upsampleEdgeAware(u_clouds, pos);
  #elif UPSAMPLE_FILTER == UPSAMPLE_FILTER_CATMULL_ROM
    return upsampleCatmullRom(u_clouds, pos);
  #else
    return upsampleBilinear(u_clouds, pos);
  #endif
#endif
}

void main() {
    vec2 uv = gl_FragCoord.xy / u_resolution;
    vec4 clouds = cloudsAt(gl_FragCoord.xy);
#if VIEW == VIEW_FINAL
    o_color = vec4(displayed(clouds.rgb + clouds.a * skyRadiance(cameraRay(uv))), 1.0);
#elif VIEW == VIEW_SINGLE || VIEW == VIEW_MULTIPLE || VIEW == VIEW_AMBIENT
    o_color = vec4(displayed(clouds.rgb), 1.0);
#else
    o_color = vec4(clamp(clouds.rgb, 0.0, 1.0), 1.0);
#endif
}
