// The sky's ambient light for the clouds: the irradiance from the upper and from
// the lower hemisphere at the middle of the cloud layer, each as the isotropic
// radiance that gives it (E_hemisphere / pi), per unit sun illuminance E, graded
// through the layer as lighting/ambient.glsl grades its constant ambient:
//
//   L_ambient(h) = mix(L_below, L_above, h)     h: height fraction in the layer
//
// (the base of a cloud sees mostly the lit ground below, its top the open sky).
// The 2x1 LUT (sky_ambient_lut.frag) holds L_above at texel 0, L_below at texel 1.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.6 (sky irradiance from the LUTs);
// A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero Dawn",
// SIGGRAPH 2015 (height-graded ambient).

uniform sampler2D u_skyAmbientLut;

vec3 skyAmbient(float heightFraction) {
    vec3 above = texelFetch(u_skyAmbientLut, ivec2(0, 0), 0).rgb;
    vec3 below = texelFetch(u_skyAmbientLut, ivec2(1, 0), 0).rgb;
    return mix(below, above, clamp(heightFraction, 0.0, 1.0));
}
