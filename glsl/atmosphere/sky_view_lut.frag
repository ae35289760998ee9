#version 330 core
// The sky-view LUT pass: per texel, the radiance (per unit sun illuminance E)
// scattered into the camera along the texel's view direction, from the camera's
// position to the top of the atmosphere or the ground (axes: see sky_view.glsl).
//
//   L(v) = integral T(c, x) (T_sun(x) (sigma_s,R p_R + sigma_s,M p_M) + sigma_s psi_ms(x)) dt
//
// SKY_VIEW_STEPS quadratically spaced steps (scattering.glsl); no sun disc, no ground.
// Target: u_targetSize texels (192x108), RGBA16F or RGBA32F; rgb = L, a = 1.
// Reads u_transmittanceLut and u_multiScatteringLut.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.3.

#include "params.glsl"
#include "scattering.glsl"
#include "sky_view.glsl"

#ifndef SKY_VIEW_STEPS
#define SKY_VIEW_STEPS 40
#endif


layout(location = 0) out vec4 o_radiance;

void main() {
    vec3 sunDir = sunDirection();
    vec3 dir = skyViewLutDirection(texelToUnit(gl_FragCoord.xy / u_targetSize, u_targetSize), sunDir);
    Scattering s = integrateScattering(u_cameraPosition, dir, 1e30, sunDir, SKY_VIEW_STEPS, SCATTER_MULTIPLE);
    o_radiance = vec4(s.radiance, 1.0);
}
