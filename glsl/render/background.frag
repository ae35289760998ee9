#version 330 core
// The background pass: what lies behind the clouds, L0, per output pixel. A cached
// pass (of the host's frame): it runs again only when what it reads changes (the
// camera, the sun, the air, the ground, the shadow map), so that a still view pays
// for the sky and the ground once, and the present pass (render/present.frag)
// fetches it and composes the clouds over it.
//
// L0: the sky (the sky-view LUT and the sun's disc, which hold the whole air along
// the ray), or the ground (lighting/ground.glsl) seen through the air to it,
//
//   L0 = T_air L_ground + S_air
//
// T_air, S_air: the aerial-perspective volume. The debug views that show a term of
// the background take that term instead:
//   atmosphere: the sky alone, where the ground is too;
//   aerial: S_air in front of the ground (0 over the sky);
//   ground: L_ground (0 over the sky);
//   shadow: the clouds' shadow on the ground (0 over the sky), in every channel.
// The target is RGBA32F: the sun's disc (E / its solid angle, 1e4 E and more) would
// overflow a half float.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, sections 5.3-5.4; docs/environment.md.

#include "params.glsl"
#include "camera.glsl"
#include "../lighting/surface.glsl"
#include "../atmosphere/background.glsl"
#include "../atmosphere/aerial_perspective.glsl"
#include "../atmosphere/sun_visibility.glsl"

out vec4 o_color;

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
// The sky-view table knows no clouds: with light shafts its light is taken times the clouds' diffuse
// visibility (atmosphere/sun_visibility.glsl) at three points of the ray beyond the volume, so that
// the far ground under a deck is not seen through sunlit air.
vec4 airToGround(vec2 uv, vec3 ro, vec3 rd, float t) {
    vec4 near = airTo(uv, t);
#if ATMOSPHERE
    float far = smoothstep(0.8, 1.0, t / u_aerialPerspectiveDistance);
    if (far > 0.0) {
        vec3 g = ro + rd * t;
        vec3 up = atmosphereTransmittance(altitude(ro), dot(upAt(ro), -rd));
        vec3 down = atmosphereTransmittance(altitude(g), dot(upAt(g), -rd));
        vec3 transmittance = clamp(down / max(up, vec3(1e-6)), 0.0, 1.0);
        float d0 = u_aerialPerspectiveDistance;
        float lit = (airVisibility(ro + rd * mix(d0, t, 0.1)).y + airVisibility(ro + rd * mix(d0, t, 0.5)).y
                     + airVisibility(ro + rd * mix(d0, t, 0.9)).y) / 3.0;
        vec4 whole = vec4(skyViewRadiance(rd) * sunRadiance() * lit, dot(transmittance, vec3(1.0 / 3.0)));
        return mix(near, whole, far);
    }
#endif
    return near;
}

// The pixel's footprint on the ground at distance t along rd (ray differentials: the ray's change from
// pixel to pixel, met by the ground's tangent plane), for the land's filtering (lighting/land.glsl).
Footprint groundFootprint(vec3 rd, vec3 drdx, vec3 drdy, vec3 p, float t) {
    vec3 n = upAt(p);
    float c = min(dot(rd, n), -1e-3);
    return Footprint(t * (drdx - rd * dot(drdx, n) / c), t * (drdy - rd * dot(drdy, n) / c));
}

void main() {
    vec2 uv = gl_FragCoord.xy / u_targetSize;  // the output's size, or a share of it (background_scale)
    vec3 ro = u_cameraPosition, rd = cameraRay(uv), sunDir = sunDirection();
    vec3 drdx = dFdx(rd), drdy = dFdy(rd);  // here, where every pixel of the group runs (uniform control flow)
    float tGround = groundDistance(ro, rd);
    vec3 pGround = ro + rd * max(tGround, 0.0);
    // Branches, not selects: a software rasteriser skips a branch that no pixel of its group takes,
    // so the sky's pixels pay nothing for the ground and the ground's nothing for the sky.
    vec3 behind = vec3(0.0);
#if VIEW == VIEW_ATMOSPHERE
    behind = backgroundRadiance(rd);
#elif VIEW == VIEW_AERIAL
    if (tGround > 0.0) behind = airToGround(uv, ro, rd, tGround).rgb;
#elif VIEW == VIEW_GROUND
    if (tGround > 0.0) behind = surfaceRadiance(pGround, rd, sunDir, groundFootprint(rd, drdx, drdy, pGround, tGround));
#elif VIEW == VIEW_SHADOW
    if (tGround > 0.0) behind = vec3(cloudShadow(pGround));
#else
    if (tGround > 0.0) {
        vec4 air = airToGround(uv, ro, rd, tGround);
        vec3 ground = surfaceRadiance(pGround, rd, sunDir, groundFootprint(rd, drdx, drdy, pGround, tGround));
        behind = ground * air.a + air.rgb;
    } else {
        behind = backgroundRadiance(rd);
    }
#endif
    o_color = vec4(behind, 1.0);
}
