#version 330 core
// The present pass: what is behind the clouds, the clouds over it, the air in
// front of both, then exposure, tone mapping and the sRGB encoding, at the output
// resolution. A clouds pass at half or quarter resolution is upsampled here
// (render/upsample.glsl); the sky and the ground are evaluated per output pixel,
// so they stay sharp at any render scale.
//
// Behind the clouds, L0: the sky (the sky-view LUT and the sun's disc, which hold
// the whole air along the ray), or the ground (lighting/ground.glsl) seen through
// the air to it, T_air L_ground + S_air. Over it the clouds, whose light the clouds
// pass has already carried through the air in front of them (aerial perspective
// at the cloud's depth):
//
//   L = Tr_c L0 + L_c'
//
// T_air, S_air: the aerial-perspective volume.
// Debug views of a term's radiance skip the sky; views of a value in [0, 1]
// (maps, profile, density, transmittance, shadow) show it as it is.
// With render_mode split or difference the truth is composed beside the clouds
// (render/truth_display.glsl): the difference view compares the final image and
// the radiance views (single, multiple, ambient, cloud-light: the clouds' light before the air).
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, sections 5.3-5.4; docs/environment.md.

#include "params.glsl"
#include "camera.glsl"
#include "upsample.glsl"
#include "../lighting/ground.glsl"
#include "../atmosphere/background.glsl"
#include "../atmosphere/aerial_perspective.glsl"
#include "../common/tone_mapping.glsl"
#include "truth_display.glsl"

uniform sampler2D u_clouds;      // the resolved window at the render resolution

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

// The air between the camera and distance d along the ray of uv: (in-scattered radiance, transmittance).
vec4 airTo(vec2 uv, float d) {
#if ATMOSPHERE
    vec4 ap = aerialPerspective(uv, d);
    return vec4(ap.rgb * sunRadiance(), ap.a);
#else
    return vec4(0.0, 0.0, 0.0, 1.0);
#endif
}

// The air between the camera and the ground at distance t along rd. Within the aerial-perspective
// volume, its table (with light shafts); beyond it, the whole ray to the ground: its light from the
// sky-view table (which integrates down to the ground) and its transmittance as the ratio of two
// upward rays' in the transmittance table (Bruneton 2017), blended over the volume's last fifth.
vec4 airToGround(vec2 uv, vec3 ro, vec3 rd, float t) {
    vec4 near = airTo(uv, t);
#if ATMOSPHERE
    float far = smoothstep(0.8, 1.0, t / u_aerialPerspectiveDistance);
    if (far > 0.0) {
        vec3 g = ro + rd * t;
        vec3 up = atmosphereTransmittance(altitude(ro), dot(upAt(ro), -rd));
        vec3 down = atmosphereTransmittance(altitude(g), dot(upAt(g), -rd));
        vec3 transmittance = clamp(down / max(up, vec3(1e-6)), 0.0, 1.0);
        vec4 whole = vec4(skyViewRadiance(rd) * sunRadiance(), dot(transmittance, vec3(1.0 / 3.0)));
        return mix(near, whole, far);
    }
#endif
    return near;
}

void main() {
    vec2 uv = gl_FragCoord.xy / u_resolution;
    vec4 clouds = cloudsAt(gl_FragCoord.xy);
#if SPLIT_VIEW
    if (inTruthHalf(gl_FragCoord.xy)) clouds = truthAt(gl_FragCoord.xy);  // composed as the clouds are
#endif
    vec3 ro = u_cameraPosition, rd = cameraRay(uv), sunDir = sunDirection();
    float tGround = groundDistance(ro, rd);
    vec3 pGround = ro + rd * max(tGround, 0.0);
#if VIEW == VIEW_FINAL || VIEW == VIEW_AERIAL
    // Branches, not selects: a software rasteriser skips a branch that no pixel of its group takes,
    // so the sky's pixels pay nothing for the ground and the ground's nothing for the sky.
    vec4 airGround = vec4(0.0, 0.0, 0.0, 1.0);
    if (tGround > 0.0) airGround = airToGround(uv, ro, rd, tGround);
#endif
#if VIEW == VIEW_FINAL
    vec3 behind;
    if (tGround > 0.0) behind = groundRadiance(pGround, sunDir) * airGround.a + airGround.rgb;
    else behind = backgroundRadiance(rd);
  #if DIFFERENCE_VIEW
    vec4 truth = truthAt(gl_FragCoord.xy);
    o_color = vec4(differenceDisplayed(truth.a * behind + truth.rgb - (clouds.a * behind + clouds.rgb)), 1.0);
  #else
    o_color = vec4(displayed(clouds.a * behind + clouds.rgb), 1.0);
  #endif
#elif VIEW == VIEW_ATMOSPHERE
    o_color = vec4(displayed(backgroundRadiance(rd)), 1.0);
#elif VIEW == VIEW_AERIAL
    // What the air adds in front of what is seen: before the clouds (the clouds pass's rgb in this
    // view), and before the ground where the clouds let it through.
    o_color = vec4(displayed(clouds.rgb + (tGround > 0.0 ? clouds.a * airGround.rgb : vec3(0.0))), 1.0);
#elif VIEW == VIEW_GROUND
    o_color = vec4(displayed(tGround > 0.0 ? groundRadiance(pGround, sunDir) : vec3(0.0)), 1.0);
#elif VIEW == VIEW_SHADOW
    o_color = vec4(vec3(tGround > 0.0 ? cloudShadow(pGround) : 0.0), 1.0);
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
