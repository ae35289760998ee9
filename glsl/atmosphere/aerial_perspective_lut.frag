#version 330 core
// The aerial-perspective (camera-volume) LUT pass: per froxel, the radiance (per
// unit sun illuminance E) scattered into the view ray of the froxel's frame
// position between the camera and its slice's distance, and the mean (over
// r, g, b) transmittance over that stretch (slices: see aerial_perspective.glsl).
//
//   L(uv, d_k) = integral_0^d_k T(c, x) (V(x) T_sun(x) (sigma_s,R p_R + sigma_s,M p_M) + sigma_s psi_ms(x)) dt
//
// V is sunVisibility (sun_visibility.glsl: the light shafts' shadow). The view
// ray is cameraRay(uv) (render/camera.glsl: u_cameraPosition, u_cameraTarget,
// u_fov and u_resolution's aspect). AERIAL_STEPS quadratically spaced steps.
// Target: u_targetSize = (N S) x S texels (32 slices of 32x32: 1024x32), RGBA16F or
// RGBA32F; rgb = L, a = mean T. Reads u_transmittanceLut and u_multiScatteringLut.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.4.

#include "params.glsl"
#include "scattering.glsl"
#include "aerial_perspective.glsl"
#include "../lighting/sun.glsl"
#include "../render/camera.glsl"

#ifndef AERIAL_STEPS
#define AERIAL_STEPS 16
#endif


layout(location = 0) out vec4 o_scattering;

void main() {
    float side = u_targetSize.y;
    float slice = floor(gl_FragCoord.x / side);
    vec2 uv = vec2(gl_FragCoord.x - slice * side, gl_FragCoord.y) / side;
    float distance = aerialSliceDistance(slice, u_targetSize.x / side);
    Scattering s = integrateScattering(u_cameraPosition, cameraRay(uv), distance, sunDirection(), AERIAL_STEPS,
                                       SCATTER_MULTIPLE | SCATTER_SHADOWED);
    o_scattering = vec4(s.radiance, dot(s.transmittance, vec3(1.0 / 3.0)));
}
