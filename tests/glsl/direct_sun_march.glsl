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
