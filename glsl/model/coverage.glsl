// The coverage map: potential density over longitude and latitude (world x, z).
// The weather map's R channel holds the combined coverage noise (inverted Worley
// FBM, Perlin and remapped Worley, see noise/bake_weather.frag), equalised so that
// u_coverage is the fraction of the map that admits cloud:
//
//   coverage(x, z) = saturate((n(x, z) - (1 - u_coverage)) / u_coverageSoftness)
//
// Reference: A. Schneider, "Nubis: Authoring Real-Time Volumetric Cloudscapes
// with the Decima Engine", SIGGRAPH 2017.

#include "params.glsl"
#include "wind.glsl"
#include "../common/math.glsl"

uniform sampler2D u_weatherMap;

// The simulated weather (WEATHER_SIMULATED) moves its clouds with the wind itself: its map is read where it is.
vec2 weatherUv(vec2 xz) {
#if WEATHER == WEATHER_SIMULATED
    return xz * u_coverageScaleInverse;
#else
    return (xz - windOffset().xz) * u_coverageScaleInverse;
#endif
}

vec4 weatherAt(vec2 xz) {
    return textureLod(u_weatherMap, weatherUv(xz), 0.0);
}

float coverageFromNoise(float n, float coverage) {
    return coverage <= 0.0 ? 0.0 : saturate((n - (1.0 - coverage)) * u_coverageSoftnessInverse);
}

float coverageAt(vec2 xz) {
    return coverageFromNoise(weatherAt(xz).r, u_coverage);
}
