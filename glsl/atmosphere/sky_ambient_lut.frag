#version 330 core
// The sky-ambient pass: at the middle of the cloud layer above the camera, the
// irradiance of each hemisphere as its isotropic equivalent radiance E / pi, per
// unit sun illuminance E. Texel 0: the upper hemisphere (the sky); texel 1: the
// lower (the air below and the ground, lit by the sun: albedo / pi T_sun max(0, n.l));
// texel 2: the upper hemisphere at the ground below the camera (the sky light
// of lighting/ground.glsl).
//
//   E / pi = 1/pi integral L(w) cos(w) dw = mean of L over cosine-distributed directions
//
// AMBIENT_SQRT_DIRECTIONS^2 stratified cosine-weighted directions per hemisphere,
// each integrated in AMBIENT_STEPS steps (scattering.glsl).
// Target: 3x1 texels, RGBA16F or RGBA32F; rgb = E / pi, a = 1.
// Reads u_transmittanceLut and u_multiScatteringLut.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.6.

#include "params.glsl"
#include "scattering.glsl"
#include "../lighting/sun.glsl"

#ifndef AMBIENT_SQRT_DIRECTIONS
#define AMBIENT_SQRT_DIRECTIONS 8
#endif
#ifndef AMBIENT_STEPS
#define AMBIENT_STEPS 24
#endif

layout(location = 0) out vec4 o_ambient;

void main() {
    vec3 up = upAt(u_cameraPosition);
    float middle = 0.5 * (u_cloudBottom + u_cloudTop);
    int texel = int(gl_FragCoord.x);
    vec3 x = u_cameraPosition + up * ((texel == 2 ? 1.0 : middle) - altitude(u_cameraPosition));
    vec3 normal = texel == 1 ? -up : up;
    vec3 tangent = normalize(cross(normal, abs(normal.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 0.0, 1.0)));
    vec3 bitangent = cross(normal, tangent);
    vec3 sunDir = sunDirection();
    vec3 sum = vec3(0.0);
    for (int i = 0; i < AMBIENT_SQRT_DIRECTIONS; ++i) {
        for (int j = 0; j < AMBIENT_SQRT_DIRECTIONS; ++j) {
            float r2 = (float(i) + 0.5) / float(AMBIENT_SQRT_DIRECTIONS);  // sin^2 of the angle to the normal
            float phi = 2.0 * PI * (float(j) + 0.5) / float(AMBIENT_SQRT_DIRECTIONS);
            float r = sqrt(r2);
            vec3 dir = normal * sqrt(1.0 - r2) + r * (cos(phi) * tangent + sin(phi) * bitangent);
            sum += integrateScattering(x, dir, 1e30, sunDir, AMBIENT_STEPS, SCATTER_MULTIPLE | SCATTER_GROUND | SCATTER_SHADOWED).radiance;
        }
    }
    o_ambient = vec4(sum / float(AMBIENT_SQRT_DIRECTIONS * AMBIENT_SQRT_DIRECTIONS), 1.0);
}
