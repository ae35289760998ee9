// The clouds' transmittance along the sunlight at any point, from the Beer shadow
// map (cloud_shadow.frag): tau(p) = min(tau_max, g max(0, d(p) - d_front)).
// Outside the map's region, or with cloud_shadows off, the clouds cast no shadow.
//
// Reference: S. Hillaire, SIGGRAPH 2016 course (Beer shadow maps); docs/environment.md.

#include "params.glsl"
#include "shadow_frame.glsl"

// vec2(tau(p), tau_max): the clouds' optical depth from the sun's side to p, and that of the
// whole shadow-map ray through p (one fetch); 0 outside the map or without cloud shadows.
// The frame is the same for every pixel: a caller with many points builds it once.
vec2 cloudShadowDepths(ShadowFrame f, vec3 p) {
#if CLOUD_SHADOWS
    vec3 c = shadowCoordinates(f, p);
    if (any(lessThan(c.xy, vec2(0.0))) || any(greaterThan(c.xy, vec2(1.0)))) return vec2(0.0);
    vec3 s = textureLod(u_cloudShadowMap, c.xy, 0.0).rgb;
    return vec2(min(s.b, s.g * max(0.0, c.z - s.r)), s.b);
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
