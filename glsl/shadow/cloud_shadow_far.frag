#version 330 core
// The far cloud shadow pass: the same Beer shadow map (shadow_map.glsl) over far_shadow_extent,
// coarser, for what lies beyond the near map's region: the air under a deck tens of kilometres away,
// the far ground and the far clouds' sky light (cloud_shadow.glsl reads it outside the near map).
// Without it, the air there scattered unshadowed sunlight and glowed blue under an overcast deck.

#define FAR_SHADOW_MAP 1
#include "shadow_map.glsl"

out vec4 o_shadow;

void main() {
    o_shadow = shadowMapTexel(farShadowFrame(), gl_FragCoord.xy / float(u_farShadowMapSize));
}
