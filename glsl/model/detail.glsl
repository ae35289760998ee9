// The detail noise at a sample: wisps below and billows above, curl-noise turbulence
// near the base, and the level of detail chosen from the sample's footprint.
//
//   uvw  = (p - 1.5 wind) / detail_scale + s (1 - h) (c.x, 0, c.y)
//          c = the baked curl field at p.xz (noise/bake_curl.frag), s = curl_strength
//   d    = FBM of the detail texture's channels at mip level L (0 without LOD)
//   d    = mix(d, mean, fade)                             (LOD: the detail fades to its mean)
//   d_h  = mix(1 - d, d, saturate(h / detail_billow_height))
//          (the inverted detail, wispy, at the base; the detail itself, billowy, above)
//
// Each term is compiled out at its neutral value (DETAIL_BILLOWS, CURL_DETAIL and LOD,
// derived in schema.defines), which leaves the talk's plain detail bit for bit. The blend
// is linear in d, so the mean and the extremes of d_h are those of d blended the same
// way (detailMeanAt, detailMinimumAt): the cheap density stays an upper bound.
//
// Reference: A. Schneider, "Real-Time Volumetric Cloudscapes", GPU Pro 7 (2016): the
// detail inverted with height and the curl-noise distortion; three-clouds (level of detail
// by distance).

#include "params.glsl"
#include "wind.glsl"
#include "layer.glsl"
#include "../common/math.glsl"

uniform sampler3D u_detailNoise;
uniform sampler2D u_curlNoise;  // rg = the curl field's x, z in [0, 1] (0.5: still), tiling

//: Detail tiles per tile of the curl field: the turbulence is larger than the detail's cells.
const float CURL_TILE_IN_DETAIL_TILES = 4.0;

// The noise levels a sample reads: mip levels of the base and detail volumes, and the
// weight of the detail's mean in place of the detail (0 at full detail).
struct NoiseLod {
    float base;
    float detail;
    float fade;
};

const NoiseLod FULL_DETAIL = NoiseLod(0.0, 0.0, 0.0);

// The detail noise d (or a statistic of it) at height fraction h: inverted at the base, itself above.
float billowed(float d, float h) {
#if DETAIL_BILLOWS
    return mix(1.0 - d, d, saturate(h * u_detailBillowHeightInverse));
#else
    return d;
#endif
}

// Where the detail volume is read at p (height fraction h), in detail tiles.
vec3 detailCoordinates(vec3 p, float h) {
    // The detail drifts faster than the base, as small eddies do.
    vec3 uvw = (p - 1.5 * windOffset()) / u_detailScale;
#if CURL_DETAIL
    vec2 c = textureLod(u_curlNoise, uvw.xz / CURL_TILE_IN_DETAIL_TILES, 0.0).rg * 2.0 - 1.0;
    uvw.xz += u_curlStrength * (1.0 - saturate(h)) * c;
#endif
    return uvw;
}

// The detail noise's FBM at p, at the given level of detail.
float detailNoise(vec3 p, NoiseLod lod) {
    float h = layerFraction(p);
    vec3 n = textureLod(u_detailNoise, detailCoordinates(p, h), lod.detail).rgb;
    float d = dot(n, vec3(0.625, 0.25, 0.125));
#if LOD
    d = mix(d, u_detailMean, lod.fade);
#endif
    return billowed(d, h);
}

// The detail's mean and least value at height fraction h (the cheap samples' erosion, the bound's).
float detailMeanAt(float h) {
    return billowed(u_detailMean, h);
}

float detailMinimumAt(float h) {
#if DETAIL_BILLOWS
    return min(billowed(u_detailMinimum, h), billowed(u_detailMaximum, h));
#else
    return u_detailMinimum;
#endif
}

// The least detailMinimumAt(h) over all heights: a blend of 1 - d and d lies between them, so
// with the billows it is the least of the detail's minimum and its inverted maximum.
float detailLeast() {
#if DETAIL_BILLOWS
    return min(u_detailMinimum, 1.0 - u_detailMaximum);
#else
    return u_detailMinimum;
#endif
}
