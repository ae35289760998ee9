// The cloud layer: a spherical shell between u_cloudBottom and u_cloudTop above a
// planet of radius u_planetRadius centred at (0, -R, 0), so that y is altitude at
// the origin and the horizon is finite.
//
// Float32 loses metres when it subtracts R^2-sized numbers, so altitude and the
// sphere intersections below are written in forms that never do.

#include "params.glsl"

// Altitude of p above the planet's surface: |p - C| - R = (x^2 + y^2 + z^2 + 2yR) / (|p - C| + R).
float altitude(vec3 p) {
    float R = u_planetRadius;
    float len = length(vec3(p.x, p.y + R, p.z));
    return (dot(p, p) + 2.0 * p.y * R) / (len + R);
}

// Height fraction h in [0, 1] of p inside the layer (outside the layer: < 0 or > 1).
float layerFraction(vec3 p) {
    return (altitude(p) - u_cloudBottom) * u_layerThicknessInverse;
}

// The two ray parameters (t0 <= t1) where o + t d crosses the sphere of altitude h,
// or vec2(-1) when it misses. d is unit length.
vec2 intersectAltitude(vec3 o, vec3 d, float h) {
    float R = u_planetRadius;
    float ho = altitude(o);
    float b = dot(o, d) + R * d.y;
    float c = (ho - h) * (2.0 * R + ho + h);  // |o - C|^2 - (R + h)^2 without cancellation
    float disc = b * b - c;
    if (disc < 0.0) return vec2(-1.0);
    float q = -(b + (b >= 0.0 ? 1.0 : -1.0) * sqrt(disc));
    float t0 = q, t1 = c / q;
    return vec2(min(t0, t1), max(t0, t1));
}

// The first stretch [t0, t1] of the ray inside the shell between the altitudes low and high,
// clipped to [0, maxDistance]; t1 <= t0 when the ray never enters it (or meets the ground first).
// The farthest the clouds reach along a ray with the far field (far_field): render/clouds.frag marches
// the layer past max_distance out to here, and the path tracer (truth/path_trace.frag) traces as far.
const float FAR_FIELD_DISTANCE = 300000.0;

vec2 shellSegment(vec3 o, vec3 d, float maxDistance, float low, float high) {
    float ho = altitude(o);
    vec2 top = intersectAltitude(o, d, high);
    vec2 bottom = intersectAltitude(o, d, low);
    vec2 ground = intersectAltitude(o, d, 0.0);
    float tGround = ground.x > 0.0 ? ground.x : 1e30;
    float t0, t1;
    if (ho < low) {                    // below the shell: from its base upward
        if (bottom.y <= 0.0 || tGround < bottom.y) return vec2(0.0, -1.0);
        t0 = bottom.y;
        t1 = top.y;
    } else if (ho <= high) {           // inside the shell
        t0 = 0.0;
        t1 = bottom.x > 0.0 ? bottom.x : top.y;
    } else {                           // above the shell: from its top downward
        if (top.x <= 0.0) return vec2(0.0, -1.0);
        t0 = top.x;
        t1 = bottom.x > 0.0 ? bottom.x : top.y;
    }
    return vec2(max(t0, 0.0), min(t1, maxDistance));
}

// Whether the ray o + t d (d unit length) from below the layer meets the ground before it: then
// shellSegment gives it no stretch of the layer. From altitude h_o in (0, cloud_bottom), it does where d
// points into the ground's tangent cone, whose half-angle's cosine is sin(dip) = sqrt(h_o (2R + h_o)) / (R + h_o)
// (written without cancellation), by more than `margin` in cosine. The directions it holds are a cap of
// less than a hemisphere, so a spherical polygon whose corners all meet the ground does too: the clouds
// pass leaves out cells of its target whose corners' rays do (render/clouds_cells.vert).
bool meetsGroundFirst(vec3 o, vec3 d, float margin) {
    float ho = altitude(o);
    if (ho <= 0.0 || ho >= u_cloudBottom) return false;
    vec3 up = normalize(vec3(o.x, o.y + u_planetRadius, o.z));
    float sinDip = sqrt(ho * (2.0 * u_planetRadius + ho)) / (u_planetRadius + ho);
    return dot(d, up) < -(sinDip + margin);
}

// The first stretch of the ray inside the layer (shellSegment between its base and top).
vec2 layerSegment(vec3 o, vec3 d, float maxDistance) {
    return shellSegment(o, d, maxDistance, u_cloudBottom, u_cloudTop);
}

// The altitude of height fraction h of the layer.
float layerAltitude(float h) {
    return u_cloudBottom + h * (u_cloudTop - u_cloudBottom);
}
