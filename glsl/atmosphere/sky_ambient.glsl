// The sky's ambient light for the clouds and the ground: the irradiance from the
// upper and from the lower hemisphere at the middle of the cloud layer, and from
// the upper at the ground, each as the isotropic radiance that gives it
// (E_hemisphere / pi), per unit sun illuminance E (lighting/ambient.glsl carries
// them through the clouds).
//
// The 3x1 LUT (sky_ambient_lut.frag) holds L_above at texel 0, L_below at texel 1, and the
// upper hemisphere's at the ground at texel 2.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.6 (sky irradiance from the LUTs).

uniform sampler2D u_skyAmbientLut;

vec3 skyAboveRadiance() { return texelFetch(u_skyAmbientLut, ivec2(0, 0), 0).rgb; }
vec3 skyBelowRadiance() { return texelFetch(u_skyAmbientLut, ivec2(1, 0), 0).rgb; }
vec3 skyGroundRadiance() { return texelFetch(u_skyAmbientLut, ivec2(2, 0), 0).rgb; }  // at the ground, from above

