#version 330 core
// The cloud shadow pass: one ray per texel from the sun's side through the layer
// (shadow_frame.glsl) over shadow_extent around the camera, holding what the ground and the
// air need to know of the clouds' optical depth along the sunlight, as a Beer shadow map
// (shadow_map.glsl), so that at any depth d, tau(d) = min(tau_max, g max(0, d - d_front))
// (cloud_shadow.glsl). One texel answers the ground, the air in front of the clouds
// (light shafts) and any point inside the layer with one fetch.
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering in
// Frostbite", SIGGRAPH 2016 course, section 5.8 (Beer shadow maps); docs/environment.md.

#include "shadow_map.glsl"

out vec4 o_shadow;

void main() {
    // The far map (far_shadows) is the same pass over far_shadow_extent: beyond the near map's region it
    // shadows the air under a deck tens of kilometres away, the far ground and the far clouds' sky light
    // (cloud_shadow.glsl reads it there).
    if (u_farShadowPass)
        o_shadow = shadowMapTexel(farShadowFrame(), gl_FragCoord.xy / float(u_farShadowMapSize));
    else
        o_shadow = shadowMapTexel(shadowFrame(), gl_FragCoord.xy / float(u_shadowMapSize));
}
