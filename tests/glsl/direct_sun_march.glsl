// Test helpers for the cloud shadow map: a texel's ray, and a fine direct march toward the sun.

#include "shadow/shadow_frame.glsl"
#include "model/density.glsl"

// The point at altitude h on the shadow-map ray through texel centre (i, j).
vec3 shadowTexelPoint(float i, float j, float h) {
    ShadowFrame f = shadowFrame();
    vec2 uv = (vec2(i, j) + 0.5) / float(u_shadowMapSize);
    vec3 start = f.origin + f.l * f.far + ((2.0 * uv.x - 1.0) * f.x + (2.0 * uv.y - 1.0) * f.y) * u_shadowExtent;
    vec2 hit = intersectAltitude(start, -f.l, h);
    return start - f.l * hit.x;
}

// exp(-tau) from p toward the sun through the layer, in n steps: the reference.
float directSunTransmittance(vec3 p, int n) {
    vec3 l = shadowFrame().l;
    vec2 seg = layerSegment(p, l, 1e6);
    if (seg.y <= seg.x) return 1.0;
    float dt = (seg.y - seg.x) / float(n), tau = 0.0;
    for (int i = 0; i < n; ++i) tau += (u_sigmaS + u_sigmaA) * cloudDensity(p + l * (seg.x + (float(i) + 0.5) * dt)) * dt;
    return exp(-tau);
}

// The shadow map's front depth d_front at texel (i, j).
float shadowMapFront(float i, float j) {
    return texelFetch(u_cloudShadowMap, ivec2(i, j), 0).r;
}

// Where texel (i, j)'s ray first meets cloud, by a march of n steps from its start (depth along
// the ray, as d_front), or -1 where it meets none: the reference for the map's front.
float directFront(float i, float j, int n) {
    ShadowFrame f = shadowFrame();
    vec2 uv = (vec2(i, j) + 0.5) / float(u_shadowMapSize);
    vec3 start = f.origin + f.l * f.far + ((2.0 * uv.x - 1.0) * f.x + (2.0 * uv.y - 1.0) * f.y) * u_shadowExtent;
    vec2 seg = layerSegment(start, -f.l, 4.0 * f.far);
    float dt = (seg.y - seg.x) / float(n);
    for (int k = 0; k < n; ++k) {
        float t = seg.x + (float(k) + 0.5) * dt;
        if (cloudDensity(start - f.l * t) > 0.0) return t;
    }
    return -1.0;
}

// The length of texel (i, j)'s ray through the layer.
float shadowRayLength(float i, float j) {
    ShadowFrame f = shadowFrame();
    vec2 uv = (vec2(i, j) + 0.5) / float(u_shadowMapSize);
    vec3 start = f.origin + f.l * f.far + ((2.0 * uv.x - 1.0) * f.x + (2.0 * uv.y - 1.0) * f.y) * u_shadowExtent;
    vec2 seg = layerSegment(start, -f.l, 4.0 * f.far);
    return seg.y - seg.x;
}
