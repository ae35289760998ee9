// Aerial perspective: lookup of Hillaire's camera-volume LUT, the light scattered
// in (per unit sun illuminance E) and the mean transmittance between the camera
// and a point at some distance along the view ray of a frame position uv.
//
//   slice k in 0..N-1 holds distance D ((k + 1) / N)^2   (quadratic: finer near the camera)
//   s(d) = N sqrt(d / D) - 1,  value = mix(slice floor(s), slice floor(s) + 1, fract(s))
//   with "slice -1" the identity (0, 0, 0, 1): exactly that at d = 0
//
// The LUT is an atlas of N square slices of S x S texels side by side
// ((N S) x S; N = width / height); the slices' own bilinear fetches stay inside
// each slice, and the interpolation across slices is done here by hand.
// Beyond D the last slice holds (the scattering there is under-counted).
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.4.

#include "params.glsl"

uniform sampler2D u_aerialPerspectiveLut;

// Distance [m] of slice k of n.
float aerialSliceDistance(float k, float n) {
    float f = (k + 1.0) / n;
    return u_aerialPerspectiveDistance * f * f;
}

// The bilinear value of slice k at frame position uv.
vec4 aerialSlice(float k, vec2 uv, vec2 size) {
    float side = size.y;
    vec2 inside = clamp(uv, 0.5 / side, 1.0 - 0.5 / side);
    return texture(u_aerialPerspectiveLut, vec2((k + inside.x) * side / size.x, inside.y));
}

// vec4(in-scattered radiance per unit E, mean transmittance) from the camera to
// `distance` [m] along the view ray of uv in [0, 1]^2.
vec4 aerialPerspective(vec2 uv, float distance) {
    vec2 size = vec2(textureSize(u_aerialPerspectiveLut, 0));
    float n = size.x / size.y;
    float s = min(n * sqrt(max(distance, 0.0) / u_aerialPerspectiveDistance) - 1.0, n - 1.0);
    float k = floor(s);
    vec4 near = k < 0.0 ? vec4(0.0, 0.0, 0.0, 1.0) : aerialSlice(k, uv, size);
    vec4 far = aerialSlice(min(k + 1.0, n - 1.0), uv, size);
    return mix(near, far, s - k);
}
