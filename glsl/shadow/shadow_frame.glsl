// The cloud shadow map's frame: an orthographic view from the sun over the region
// around the camera. Texel (u, v) is a ray toward -l (l: the direction to the sun)
// through the point o + (2u - 1) X e + (2v - 1) Y e, where o is the camera's
// ground point snapped to the texel grid (so that the map does not swim as the
// camera moves; u_shadowOrigin, snapped on the host so that the map is rebuilt
// only when o moves), X, Y span the plane perpendicular to l, and e = u_shadowExtent.
// Depth along a ray is measured from the plane through o + l D, D far enough
// that every texel's ray starts above the layer: d(p) = D - dot(p - o, l).
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering in
// Frostbite", SIGGRAPH 2016 course (the Beer shadow map); docs/environment.md.

#include "params.glsl"
#include "../lighting/sun.glsl"

uniform sampler2D u_cloudShadowMap;     // r: front depth [m], g: mean extinction [1/m], b: optical depth
uniform sampler2D u_cloudShadowMapFar;  // the same over far_shadow_extent (far_shadows)

struct ShadowFrame {
    vec3 origin;  // o
    vec3 x, y;    // X, Y
    vec3 l;       // toward the sun
    float far;    // D
    float extent; // e
};

// The frame of a map centred on `origin` (x, z) over a half-width of `extent` [m].
ShadowFrame shadowFrameOf(vec2 origin, float extent) {
    ShadowFrame f;
    f.l = sunDirection();
    // Below the horizon the map looks straight down: a sun there lights nothing anyway.
    if (f.l.y < 0.02) f.l = normalize(vec3(f.l.x, 0.02, f.l.z));
    f.origin = vec3(origin.x, 0.0, origin.y);
    vec3 side = abs(f.l.y) > 0.999 ? vec3(1.0, 0.0, 0.0) : normalize(cross(vec3(0.0, 1.0, 0.0), f.l));
    f.x = side;
    f.y = cross(f.l, side);
    f.extent = extent;
    // Every texel's ray starts above the layer, the lowest corner of the tilted plane too.
    f.far = (u_cloudTop + 1000.0 + extent * abs(f.y.y)) / f.l.y;
    return f;
}

// The map around the camera (shadow_extent), and the far map beyond it (far_shadow_extent).
ShadowFrame shadowFrame() {
    return shadowFrameOf(u_shadowOrigin, u_shadowExtent);
}

ShadowFrame farShadowFrame() {
    return shadowFrameOf(u_farShadowOrigin, u_farShadowExtent);
}

// (uv, depth) of p in the map.
vec3 shadowCoordinates(ShadowFrame f, vec3 p) {
    vec3 q = p - f.origin;
    vec2 uv = vec2(dot(q, f.x), dot(q, f.y)) / f.extent * 0.5 + 0.5;
    return vec3(uv, f.far - dot(q, f.l));
}
