// One texel of a cloud Beer shadow map (cloud_shadow.frag, the near map's pass and the far one's): the ray toward -l
// through the texel at uv of the map of frame f, marched through the layer in u_shadowSteps samples,
//
//   r = d_front   the depth of the first cloud along the ray [m]
//   g = mean extinction sigma_t rho over the cloud's span [1/m]
//   b = tau_max   the optical depth of the whole ray
//
// The span's ends are found by bisection between the samples either side of them
// (cloudEdge), not rounded to the samples: every ray's samples sit at the same altitudes
// (they start at the layer's top), so rounded fronts would fall on a few altitudes one
// step apart, and g of a dense cloud (tenths per metre) turns a front tens of metres early
// into an optical depth of tens: the ambient light of the clouds' sides (lighting/ambient.glsl)
// in horizontal bands one shadow step apart (417 m of altitude for the storm preset's 24 steps).
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering in
// Frostbite", SIGGRAPH 2016 course, section 5.8 (Beer shadow maps); docs/environment.md.

#include "params.glsl"
#include "shadow_frame.glsl"
#include "../model/density.glsl"

// The density the map's rays read: the model's own, or for the far map (u_farShadowPass), whose texels lie
// kilometres apart, its base at a coarse level and the detail's mean: a texel's ray then reads the cloud
// averaged over about its own width rather than a point of the finest noise (and a software rasteriser
// fetches texels that lie near one another: the far map at 64x64 cost 15.5 ms at level 0). A uniform, not a
// define: both passes run one program, compiled once.
uniform bool u_farShadowPass;
const NoiseLod FAR_SHADOW_LOD = NoiseLod(3.0, 3.0, 1.0);
float shadowDensity(vec3 p) {
    return u_farShadowPass ? cheapCloudDensity(p, FAR_SHADOW_LOD) : cloudDensity(p);
}

//: Halvings of the interval between an empty and a dense sample that place a span's end:
//: 2^-6 of a step (7 m of altitude for the storm preset's steps), below a pixel's footprint.
const int SHADOW_EDGE_BISECTIONS = 6;

// The depth between `outside` (no cloud) and `inside` (cloud) along start - l t where the
// cloud begins, by bisection on its density (either order of the two depths).
float cloudEdge(vec3 start, vec3 l, float outside, float inside) {
    for (int k = 0; k < SHADOW_EDGE_BISECTIONS; ++k) {
        float mid = 0.5 * (outside + inside);
        if (shadowDensity(start - l * mid) > 0.0) inside = mid; else outside = mid;
    }
    return 0.5 * (outside + inside);
}

vec4 shadowMapTexel(ShadowFrame f, vec2 uv) {
    vec3 start = f.origin + f.l * f.far + ((2.0 * uv.x - 1.0) * f.x + (2.0 * uv.y - 1.0) * f.y) * f.extent;
    vec2 segment = layerSegment(start, -f.l, 4.0 * f.far);
    float sigmaT = u_sigmaS + u_sigmaA;
    float tau = 0.0, front = -1.0, back = 0.0;
    if (segment.y > segment.x) {
        float dt = (segment.y - segment.x) / float(u_shadowSteps);
        for (int i = 0; i < u_shadowSteps; ++i) {
            float t = segment.x + (float(i) + 0.5) * dt;
            float rho = shadowDensity(start - f.l * t);
            if (rho > 0.0) {
                front = front < 0.0 ? cloudEdge(start, f.l, max(t - dt, segment.x), t) : front;
                back = t;
                tau += sigmaT * rho * dt;
            }
        }
        if (front >= 0.0) back = cloudEdge(start, f.l, min(back + dt, segment.y), back);
    }
    float span = max(back - front, 1.0);
    return front < 0.0 ? vec4(f.far * 4.0, 0.0, 0.0, 1.0) : vec4(front, tau / span, tau, 1.0);
}
