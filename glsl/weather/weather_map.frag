#version 330 core
// The weather map the cloud model reads (model/coverage.glsl, model/cloud_type.glsl), at weather_size:
//   R coverage, G type variation, B the local cloud top (a fraction of the layer; simulated only),
// from the baked noise map (WEATHER_NOISE: its texels as they are) or from the simulated state
// (WEATHER_SIMULATED: coverage from the cloud water, type and top from the buoyancy: strong thermals make
// tall cumulus, weak ones flat stratiform cloud), then the painted layer added on top (u_paint: each
// channel's offset (v - 128/255) * 255/127, 0 where nothing is painted).

#include "params.glsl"
#include "../common/math.glsl"

uniform sampler2D u_noiseWeather;
uniform sampler2D u_simState;
uniform sampler2D u_paint;

out vec4 o_weather;

const float COVERAGE_GAIN = 4.0;  // cloud water at which a column is at full coverage: 1 / gain
const float B_TALL = 3.0;         // buoyancy [K] of the tallest, most cumuliform clouds

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy);
#if WEATHER == WEATHER_SIMULATED
    vec4 s = texelFetch(u_simState, texel, 0);
    float strength = saturate(s.b / B_TALL);
    vec4 weather = vec4(saturate(s.g * COVERAGE_GAIN), strength, mix(0.35, 1.0, sqrt(strength)), 1.0);
#else
    vec4 weather = texelFetch(u_noiseWeather, texel, 0);
#endif
    vec2 paint = texture(u_paint, (vec2(texel) + 0.5) / u_targetSize).rg;
    vec2 offset = (paint * 255.0 - 128.0) / 127.0;
    o_weather = vec4(clamp(weather.rg + offset, 0.0, 1.0), weather.ba);
}
