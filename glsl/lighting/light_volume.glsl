// Light in one fetch (LIGHT_VOLUME): the optical depth toward the sun from a point of the layer,
// as the light march's first u_lightDetailSteps steps (exact, with the detail noise: the edges'
// detail) plus the rest of the march read from the light volume (lighting/light_volume.frag):
// LIGHT_VOLUME_SLICES slices at heights spread evenly through the layer, each a square grid over
// u_lightVolumeOrigin +- light_volume_extent, packed side by side in one texture, filtered
// bilinearly within a slice and linearly between the two slices around the point (two fetches).
// Outside the region the march is marched.
//
// Reference: S. Hillaire, "Physically Based Sky, Atmosphere and Cloud Rendering in Frostbite",
// SIGGRAPH 2016 course (optical depth toward the sun kept in maps); Schneider 2015 (the near light
// samples with the detail).

#include "params.glsl"
#include "../model/density.glsl"
#include "light_march.glsl"

uniform sampler2D u_lightVolume;  // r: the far part's optical depth

// The point of the volume's slice grid at texel coordinate uv in [0, 1]^2 and height fraction h.
vec3 lightVolumePoint(vec2 uv, float h) {
    vec2 xz = u_lightVolumeOrigin + (2.0 * uv - 1.0) * u_lightVolumeExtent;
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

// The far part at p from the volume (two fetches), or -1 outside its region.
float lightVolumeDepth(vec3 p) {
    vec2 uv = (p.xz - u_lightVolumeOrigin) / (2.0 * u_lightVolumeExtent) + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return -1.0;
    float size = float(textureSize(u_lightVolume, 0).y);
    uv = clamp(uv, 0.5 / size, 1.0 - 0.5 / size);  // never filter across into the next slice
    float s = saturate(layerFraction(p)) * float(LIGHT_VOLUME_SLICES - 1);
    float k = min(floor(s), float(LIGHT_VOLUME_SLICES - 2));
    float below = textureLod(u_lightVolume, vec2((k + uv.x) / float(LIGHT_VOLUME_SLICES), uv.y), 0.0).r;
    float above = textureLod(u_lightVolume, vec2((k + 1.0 + uv.x) / float(LIGHT_VOLUME_SLICES), uv.y), 0.0).r;
    return mix(below, above, s - k);
}

// The optical depth toward the sun from p: the first u_lightDetailSteps steps marched with the
// detail, the rest from the volume (the whole march at `steps` outside it). One march serves both:
// llvmpipe runs an `if` body for its whole group of pixels whenever one pixel of the group takes it
// (and even when none does), so an early return into the whole march outside the volume cost every
// lit sample the whole march, and the volume saved nothing (the frame was 5 % slower with it). A loop
// runs as long as its longest pixel needs: a group inside the volume marches its detailed steps alone.
float lightOpticalDepth(vec3 p, vec3 sunDir, int steps, NoiseLod lod) {
    float far = lightVolumeDepth(p);
    bool inside = far >= 0.0;
    int n = inside ? u_lightSteps : steps;
    int detailed = min(u_lightDetailSteps, n);
    int marched = inside ? detailed : n;
    float ds = u_lightMarchLength / float(n);
    float tau = 0.0;
    for (int j = 0; j < detailed; ++j)
        tau += cloudDensity(p + sunDir * ((float(j) + 0.5) * ds), lod);
    for (int j = detailed; j < marched; ++j)
        tau += cheapCloudDensity(p + sunDir * ((float(j) + 0.5) * ds), lod);
    return tau * (u_sigmaS + u_sigmaA) * ds + max(far, 0.0);
}
