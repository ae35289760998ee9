// The sun: direction from elevation and azimuth (clockwise from -z), and its
// illuminance E above the atmosphere (sun_color * sun_intensity: with the
// physical atmosphere the air colours it, and sun_color is a tint, white by default).

#include "params.glsl"

vec3 sunDirection() {
    float el = radians(u_sunElevation), az = radians(u_sunAzimuth);
    return vec3(sin(az) * cos(el), sin(el), -cos(az) * cos(el));
}

vec3 sunRadiance() {
    return u_sunColor * u_sunIntensity;
}
