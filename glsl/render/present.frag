#version 330 core
// The present pass: the clouds over what is behind them, the air in front of both,
// then exposure, tone mapping and the sRGB encoding, at the output resolution. A
// clouds pass at half or quarter resolution is upsampled here (render/upsample.glsl).
//
// Behind the clouds, L0: the background pass's (render/background.frag, cached: the
// sky, or the ground seen through the air to it, evaluated per output pixel, so it
// stays sharp at any render scale), one fetch per pixel. Over it the clouds, whose
// light the clouds pass has already carried through the air in front of them
// (aerial perspective at the cloud's depth):
//
//   L = Tr_c L0 + L_c'
//
// Debug views of a term's radiance skip the sky; views of a value in [0, 1]
// (maps, profile, density, transmittance, shadow) show it as it is; the views of
// a term of the background (atmosphere, aerial, ground, shadow) take it from the
// background pass, which gives that term in those views.
// With render_mode split or difference the truth is composed beside the clouds
// (render/truth_display.glsl): the difference view compares the final image and
// the radiance views (single, multiple, ambient, cloud-light: the clouds' light before the air).
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, sections 5.3-5.4; docs/environment.md.

#include "params.glsl"
#include "upsample.glsl"
#include "../common/tone_mapping.glsl"
#include "truth_display.glsl"

uniform sampler2D u_clouds;      // the resolved window at the render resolution
uniform sampler2D u_upsampleRows; // its rows interpolated along x at the output width (SEPARABLE_UPSAMPLE)
uniform sampler2D u_background;  // L0 at the output resolution or a share of it (render/background.frag)

out vec4 o_color;

// LINEAR_OUTPUT (set by the pipeline): the output is float, and takes the linear radiance as it is.
vec3 displayed(vec3 radiance) {
#if LINEAR_OUTPUT
    return radiance;
#endif
    radiance *= u_exposure;
#if TONE_MAPPING == TONE_MAPPING_ACES
    radiance = toneMapAces(radiance);
#elif TONE_MAPPING == TONE_MAPPING_REINHARD
    radiance = toneMapReinhard(radiance);
#endif
    return encodeSrgb(radiance);
}

// UPSAMPLE (set by the pipeline): 1 when the clouds pass is at half or quarter resolution;
// SEPARABLE_UPSAMPLE: 1 when the rows pass ran (the Catmull-Rom and edge-aware filters).
// A define, not a test of u_renderScale: llvmpipe still paid for the upsample behind that
// uniform test at full resolution (4.2 against 1.5 ms at 320x180).
vec4 cloudsAt(vec2 fragCoord) {
#if !UPSAMPLE
    return texelFetch(u_clouds, ivec2(fragCoord), 0);
#else
    vec2 pos = fragCoord / u_renderScale;
  #if SEPARABLE_UPSAMPLE
    // The Catmull-Rom sum from the rows pass (render/upsample_rows.frag): 4 fetches, not 16.
    Nearest n = nearestTexels(u_clouds, pos);
    vec4 guide = clampToNearest(catmullRomSumFromRows(u_upsampleRows, pos, int(fragCoord.x)), n);
    #if UPSAMPLE_FILTER == UPSAMPLE_FILTER_EDGE_AWARE
    return edgeAwareBlend(guide, n);
    #else
    return guide;
    #endif
  #elif UPSAMPLE_FILTER == UPSAMPLE_FILTER_EDGE_AWARE
    return upsampleEdgeAware(u_clouds, pos);
  #elif UPSAMPLE_FILTER == UPSAMPLE_FILTER_CATMULL_ROM
    return upsampleCatmullRom(u_clouds, pos);
  #else
    return upsampleBilinear(u_clouds, pos);
  #endif
#endif
}

#if BACKGROUND
// L0 at the output pixel: the background's own texel at the output's size, or with a reduced background
// (background_scale) its bilinear stretch.
vec3 backgroundAt(vec2 pixel) {
    if (textureSize(u_background, 0) == ivec2(u_resolution)) return texelFetch(u_background, ivec2(pixel), 0).rgb;
    return texture(u_background, pixel / u_resolution).rgb;
}
#endif

void main() {
    vec4 clouds = cloudsAt(gl_FragCoord.xy);
#if SPLIT_VIEW
    if (inTruthHalf(gl_FragCoord.xy)) clouds = truthAt(gl_FragCoord.xy);  // composed as the clouds are
#endif
// BACKGROUND (set by the pipeline): 1 in the views that show the background or a term of it.
#if BACKGROUND
    vec3 behind = backgroundAt(gl_FragCoord.xy);
#endif
#if VIEW == VIEW_FINAL
  #if DIFFERENCE_VIEW
    vec4 truth = truthAt(gl_FragCoord.xy);
    o_color = vec4(differenceDisplayed(truth.a * behind + truth.rgb - (clouds.a * behind + clouds.rgb)), 1.0);
  #else
    o_color = vec4(displayed(clouds.a * behind + clouds.rgb), 1.0);
  #endif
#elif VIEW == VIEW_ATMOSPHERE || VIEW == VIEW_GROUND
    o_color = vec4(displayed(behind), 1.0);
#elif VIEW == VIEW_AERIAL
    // What the air adds in front of what is seen: before the clouds (the clouds pass's rgb in this
    // view), and before the ground (the background, 0 over the sky) where the clouds let it through.
    o_color = vec4(displayed(clouds.rgb + clouds.a * behind), 1.0);
#elif VIEW == VIEW_SHADOW
    o_color = vec4(behind, 1.0);
#elif VIEW == VIEW_SINGLE || VIEW == VIEW_MULTIPLE || VIEW == VIEW_AMBIENT || VIEW == VIEW_CLOUD_LIGHT
  #if DIFFERENCE_VIEW
    o_color = vec4(differenceDisplayed(truthAt(gl_FragCoord.xy).rgb - clouds.rgb), 1.0);
  #else
    o_color = vec4(displayed(clouds.rgb), 1.0);
  #endif
#else
    o_color = vec4(clamp(clouds.rgb, 0.0, 1.0), 1.0);
#endif
#if SPLIT_VIEW && !LINEAR_OUTPUT
    if (onSplitDivider(gl_FragCoord.xy)) o_color = vec4(SPLIT_DIVIDER, 1.0);
#endif
}
