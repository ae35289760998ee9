// Light in one fetch (LIGHT_VOLUME): the optical depth toward the sun from a point of the layer,
// as the light march's first LIGHT_DETAIL_STEPS steps (exact, with the detail noise: the edges'
// detail) plus the rest of the march read from the light volume (lighting/light_volume.frag):
// LIGHT_VOLUME_SLICES slices at heights spread evenly through the layer, each a square grid of texels
// around u_lightVolumeOrigin out to max_distance (every sample the march takes), packed side by side in
// one texture, filtered bilinearly within a slice and linearly between the two slices around the point
// (two fetches). The grid is warped along each axis, finest near the camera:
//
//   offset x(s) = sign(s) a (e^(|s| L) - 1),   s in [-1, 1] across the slice,
//   a = light_volume_near,  L = ln(1 + max_distance / a)   (u_lightVolumeWarp)
//   texel spacing ~ (a + |x|) L 2 / size    (the default 256 texels, a = 4 km and 80 km: 95 m at
//                                            the camera, 570 m at 20 km, 1.5 km at 60 km)
//
// so that the spacing grows with the distance, as the footprint of a sample does. Beyond max_distance
// (a point the march does not reach) the slices' edge stands for it.
//
// A software rasteriser (llvmpipe) runs every branch of a shader whatever its condition, and a loop's
// body at least once even where no pixel of the group iterates: the near steps are a loop of a
// constant count (LIGHT_DETAIL_STEPS, a define), which the compiler unrolls into straight code, and
// there is no march outside the volume to pay for. (A region of 20 km marched outside it, the march
// through one loop for both, cost 16 % more at 640x360.)
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering in Frostbite",
// SIGGRAPH 2016 course (optical depth toward the sun kept in maps); Schneider 2015 (the near light
// samples with the detail).

#include "params.glsl"
#include "../model/density.glsl"
#include "light_march.glsl"

uniform sampler2D u_lightVolume;  // r: the far part's optical depth

// The offset from the volume's centre of slice coordinates s in [-1, 1]^2, and its inverse.
vec2 lightVolumeOffset(vec2 s) {
    return sign(s) * u_lightVolumeNear * (exp(abs(s) * u_lightVolumeWarp) - 1.0);
}

vec2 lightVolumeCoordinates(vec2 offset) {
    return sign(offset) * log(1.0 + abs(offset) / u_lightVolumeNear) / u_lightVolumeWarp;
}

// The point of the volume's slice grid at texel coordinate uv in [0, 1]^2 and height fraction h.
vec3 lightVolumePoint(vec2 uv, float h) {
    vec2 xz = u_lightVolumeOrigin + lightVolumeOffset(2.0 * uv - 1.0);
    float r = u_planetRadius + u_cloudBottom + h * (u_cloudTop - u_cloudBottom);
    float y = sqrt(max(r * r - dot(xz, xz), 0.0)) - u_planetRadius;
    return vec3(xz.x, y, xz.y);
}

// The optical depth toward the sun of the light march's steps from `first` on, from p.
float farOpticalDepth(vec3 p, vec3 sunDir, int first, NoiseLod lod) {
    float ds = u_lightMarchLength / float(u_lightSteps);
    float tau = 0.0;
    for (int j = first; j < u_lightSteps; ++j)
        tau += cheapCloudDensity(p + sunDir * ((float(j) + 0.5) * ds), lod);
    return tau * (u_sigmaS + u_sigmaA) * ds;
}

// The far part at p from the volume (two fetches).
float lightVolumeDepth(vec3 p) {
    vec2 uv = 0.5 * lightVolumeCoordinates(p.xz - u_lightVolumeOrigin) + 0.5;
    float size = float(textureSize(u_lightVolume, 0).y);
    uv = clamp(uv, 0.5 / size, 1.0 - 0.5 / size);  // never filter across into the next slice
    float s = saturate(layerFraction(p)) * float(LIGHT_VOLUME_SLICES - 1);
    float k = min(floor(s), float(LIGHT_VOLUME_SLICES - 2));
    float below = textureLod(u_lightVolume, vec2((k + uv.x) / float(LIGHT_VOLUME_SLICES), uv.y), 0.0).r;
    float above = textureLod(u_lightVolume, vec2((k + 1.0 + uv.x) / float(LIGHT_VOLUME_SLICES), uv.y), 0.0).r;
    return mix(below, above, s - k);
}

// The optical depth toward the sun from p: the first LIGHT_DETAIL_STEPS steps (at most u_lightSteps)
// marched with the detail, each sampled at its fraction f (1/2: the midpoint; lighting/light_march.glsl),
// the rest from the volume.
float lightOpticalDepth(vec3 p, vec3 sunDir, NoiseLod lod, float f) {
    float ds = u_lightMarchLength / float(u_lightSteps);
    float tau = 0.0;
    for (int j = 0; j < LIGHT_DETAIL_STEPS; ++j)
        tau += j < u_lightSteps ? cloudDensity(p + sunDir * ((float(j) + f) * ds), lod) : 0.0;
    return tau * (u_sigmaS + u_sigmaA) * ds + lightVolumeDepth(p);
}

float lightOpticalDepth(vec3 p, vec3 sunDir, NoiseLod lod) {
    return lightOpticalDepth(p, sunDir, lod, 0.5);
}
