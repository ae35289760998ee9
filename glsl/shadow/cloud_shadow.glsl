// The clouds' transmittance along the sunlight at any point, from the Beer shadow
// map (cloud_shadow.frag): tau(p) = min(tau_max, g max(0, d(p) - d_front)).
// Beyond the map's region, the far map's (far_shadows); outside both, or with cloud_shadows off,
// the clouds cast no shadow.
//
// Reference: S. Hillaire, SIGGRAPH 2016 course (Beer shadow maps); docs/environment.md.

#include "params.glsl"
#include "shadow_frame.glsl"

// vec2(tau(p), tau_max) from the map of frame f and its texture (one fetch), and in z the weight of the
// fetch: 1 inside the map, 0 outside it.
vec3 shadowMapDepths(ShadowFrame f, sampler2D map, vec3 p) {
    vec3 c = shadowCoordinates(f, p);
    if (any(lessThan(c.xy, vec2(0.0))) || any(greaterThan(c.xy, vec2(1.0)))) return vec3(0.0);
    vec3 s = textureLod(map, c.xy, 0.0).rgb;
    return vec3(min(s.b, s.g * max(0.0, c.z - s.r)), s.b, 1.0);
}

// vec2(tau(p), tau_max): the clouds' optical depth from the sun's side to p, and that of the
// whole shadow-map ray through p; 0 outside the maps or without cloud shadows. The near map
// (frame f, the same for every pixel: a caller with many points builds it once), and beyond it
// the far map (far_shadows), blended over the near map's outer tenth so that the join is not seen.
vec2 cloudShadowDepths(ShadowFrame f, vec3 p) {
#if CLOUD_SHADOWS
    vec3 near = shadowMapDepths(f, u_cloudShadowMap, p);
#if FAR_SHADOWS
    vec2 c = abs(2.0 * shadowCoordinates(f, p).xy - 1.0);
    float w = near.z * (1.0 - smoothstep(0.9, 1.0, max(c.x, c.y)));
    if (w < 1.0) return mix(shadowMapDepths(farShadowFrame(), u_cloudShadowMapFar, p).xy, near.xy, w);
#endif
    return near.xy;
#else
    return vec2(0.0);
#endif
}

vec2 cloudShadowDepths(vec3 p) {
    return cloudShadowDepths(shadowFrame(), p);
}

float cloudShadowOpticalDepth(vec3 p) {
    return cloudShadowDepths(p).x;
}

float cloudShadow(vec3 p) {
    return exp(-cloudShadowOpticalDepth(p));
}
