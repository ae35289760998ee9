// Cloud density: the dimensional profile, eroded by noise.
//
//   dp      = shaped(coverage(x, z), h) * height_gradient(type(x, z), h)
//             (shaped: domes and anvils, model/shape.glsl; identity at their neutral values)
//   N       = Perlin-Worley base shape, dilated by its Worley FBM octaves (Nubis)
//   density = saturate(N - (1 - dp))                      (the talk's erosion)
//   density = saturate(remap(density, e * detail, 1, 0, 1)) * multiplier
//             (high-frequency Worley FBM erodes the edges, strength e; wisps, billows,
//             curl and level of detail in model/detail.glsl)
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero
// Dawn", SIGGRAPH 2015; "Nubis", SIGGRAPH 2017.

#include "params.glsl"
#include "wind.glsl"
#include "coverage.glsl"
#include "cloud_type.glsl"
#include "height_gradient.glsl"
#include "layer.glsl"
#include "shape.glsl"
#include "detail.glsl"

uniform sampler3D u_baseNoise;
uniform sampler3D u_baseNoiseNearest;  // the same, its nearest texel at the nearest level

// The dimensional profile at height fraction h from the weather map's texel (one fetch for both maps).
// The simulated weather's B channel is the local cloud top, a fraction of the layer: the profile is
// stretched under it (weak thermals: low clouds).
float profileFromWeather(vec4 weather, float h) {
#if WEATHER == WEATHER_SIMULATED
    h /= max(weather.b, 0.05);
#endif
    float c = shapedCoverage(coverageFromNoise(weather.r, u_coverage), h);
    return c * heightGradient(cloudTypeFromWeather(weather), h);
}

// The dimensional profile at p, whose height fraction is h (layerFraction(p), for a caller that needs it too).
float dimensionalProfile(vec3 p, float h) {
    if (h < 0.0 || h > 1.0) return 0.0;
    return profileFromWeather(weatherAt(p.xz), h);
}

float dimensionalProfile(vec3 p) {
    return dimensionalProfile(p, layerFraction(p));
}

// The base shape from a texel (or a filtered fetch) n of the base volume: Perlin-Worley (r) dilated by
// its Worley FBM octaves (gba).
float baseShapeOf(vec4 n) {
    float worleyFbm = dot(n.gba, vec3(0.625, 0.25, 0.125));
    return saturate(remap(n.r, worleyFbm - 1.0, 1.0, 0.0, 1.0));
}

// The base shape at mip level `level` of the base volume (0: full resolution).
float baseShape(vec3 p, float level) {
    return baseShapeOf(textureLod(u_baseNoise, (p - windOffset()) * u_baseScaleInverse, level));
}

float baseShape(vec3 p) {
    return baseShape(p, 0.0);
}

// baseShape from the one texel of the base volume nearest p, at the level that mip level `level` reads
// (the nearest), unfiltered: a long step's probe for cloud (render/clouds.frag, NEAREST_PROBE), where a
// software rasteriser pays for each of the eight texels a filtered fetch reads.
float baseShapeNearest(vec3 p, float level) {
    return baseShapeOf(textureLod(u_baseNoiseNearest, (p - windOffset()) * u_baseScaleInverse, level));
}

float detailErosion(vec3 p) {
    return detailNoise(p, FULL_DETAIL);
}

// Samples choose their mip level explicitly (textureLod): the march's loop is non-uniform
// control flow, where implicit derivatives (and so texture()'s automatic level) are undefined.

// The talk's erosion of a base-noise value N by the profile: saturate(N - (1 - dp)).
float erodeByProfile(float base, float dp) {
    return saturate(base - (1.0 - dp));
}

float erodedBase(vec3 p, float dp, NoiseLod lod) {
    return erodeByProfile(baseShape(p, lod.base), dp);
}

float erodedBase(vec3 p, float dp) {
    return erodedBase(p, dp, FULL_DETAIL);
}

// The final density from the eroded base and a detail value (the detail noise, or a
// statistic of it): saturate(remap(base, e * detail, 1, 0, 1)) * multiplier.
float erodeByDetail(float base, float detail) {
    return saturate(remap(base, u_erosion * detail, 1.0, 0.0, 1.0)) * u_densityMultiplier;
}

// Density at p given its dimensional profile dp (0 outside the layer or where dp is 0).
float cloudDensity(vec3 p, float dp, NoiseLod lod) {
    if (dp <= 0.0) return 0.0;
    float density = erodedBase(p, dp, lod);
    if (density <= 0.0) return 0.0;
    return erodeByDetail(density, detailNoise(p, lod));
}

float cloudDensity(vec3 p, NoiseLod lod) {
    return cloudDensity(p, dimensionalProfile(p), lod);
}

float cloudDensity(vec3 p) {
    return cloudDensity(p, FULL_DETAIL);
}

// cloudDensity with the detail noise's mean at p's height (detailMeanAt) in place of the
// detail noise: one texture fetch fewer, for samples whose small-scale shape matters little.
float cheapCloudDensity(vec3 p, NoiseLod lod) {
    float dp = dimensionalProfile(p);
    if (dp <= 0.0) return 0.0;
    return erodeByDetail(erodedBase(p, dp, lod), detailMeanAt(layerFraction(p)));
}

float cheapCloudDensity(vec3 p) {
    return cheapCloudDensity(p, FULL_DETAIL);
}

// cloudDensity(p) with no early-out: every map and noise is read at every sample
// (the optimisation ladder's reference, render/march.glsl).
float referenceDensity(vec3 p) {
    float dp = profileFromWeather(weatherAt(p.xz), layerFraction(p));
    return erodeByDetail(erodedBase(p, dp), detailErosion(p));
}
