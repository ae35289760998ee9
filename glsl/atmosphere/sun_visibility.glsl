// Visibility of the sun from a point in the air, for the aerial-perspective LUT's
// in-scattering (light shafts): 1 here; a cloud shadow map replaces this body.
//
//   V(p) = 1   (no occluder yet)
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.4 (volumetric shadows in the
// camera-volume LUT).

float sunVisibility(vec3 p) {
    return 1.0;
}
