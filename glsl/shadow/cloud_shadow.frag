#version 330 core
// The cloud shadow pass: one ray per texel from the sun's side through the layer
// (shadow_frame.glsl), holding what the ground and the air need to know of the
// clouds' optical depth along the sunlight, as a Beer shadow map:
//
//   r = d_front   the depth of the first cloud along the ray [m]
//   g = mean extinction sigma_t rho over the cloud's span [1/m]
//   b = tau_max   the optical depth of the whole ray
//
// so that at any depth d, tau(d) = min(tau_max, g max(0, d - d_front))
// (cloud_shadow.glsl). One texel answers the ground, the air in front of the
// clouds (light shafts) and any point inside the layer with one fetch.
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering in
// Frostbite", SIGGRAPH 2016 course, section 5.8 (Beer shadow maps); docs/environment.md.

#include "params.glsl"
#include "shadow_frame.glsl"
#include "../model/density.glsl"

out vec4 o_shadow;

void main() {
    ShadowFrame f = shadowFrame();
    vec2 uv = gl_FragCoord.xy / float(u_shadowMapSize);
    vec3 start = f.origin + f.l * f.far + ((2.0 * uv.x - 1.0) * f.x + (2.0 * uv.y - 1.0) * f.y) * u_shadowExtent;
    vec2 segment = layerSegment(start, -f.l, 4.0 * f.far);
    float sigmaT = u_sigmaS + u_sigmaA;
    float tau = 0.0, front = -1.0, back = 0.0;
    if (segment.y > segment.x) {
        float dt = (segment.y - segment.x) / float(u_shadowSteps);
        for (int i = 0; i < u_shadowSteps; ++i) {
            float t = segment.x + (float(i) + 0.5) * dt;
            float rho = cloudDensity(start - f.l * t);
            if (rho > 0.0) {
                front = front < 0.0 ? t - 0.5 * dt : front;
                back = t + 0.5 * dt;
                tau += sigmaT * rho * dt;
            }
        }
    }
    float span = max(back - front, 1.0);
    o_shadow = front < 0.0 ? vec4(f.far * 4.0, 0.0, 0.0, 1.0) : vec4(front, tau / span, tau, 1.0);
}
