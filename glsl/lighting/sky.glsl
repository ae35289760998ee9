// The sky behind the clouds, L0 in the radiance equation: a gradient from the
// horizon colour to the zenith colour, a darker ground below the horizon, and
// the sun's disc (0.53 degrees across) with a soft glow.

#include "params.glsl"
#include "sun.glsl"

// x^12 by squaring (pow is an exp2 and a log2 per call on a software rasteriser).
float pow12(float x) {
    float x2 = x * x, x4 = x2 * x2;
    return x4 * x4 * x4;
}

// The gradient alone, without the sun.
vec3 skyGradient(vec3 dir) {
    float up = dir.y;
    vec3 sky = mix(u_skyHorizonColor, u_skyZenithColor, pow(clamp(up, 0.0, 1.0), 0.45));
    vec3 ground = u_skyHorizonColor * 0.12;
    return up >= 0.0 ? sky : mix(u_skyHorizonColor, ground, clamp(-up * 8.0, 0.0, 1.0));
}

vec3 skyRadiance(vec3 dir) {
    float up = dir.y;
    vec3 color = skyGradient(dir);
    float cosSun = dot(dir, sunDirection());
    float disc = smoothstep(cos(radians(0.30)), cos(radians(0.25)), cosSun);
    float glow = pow(max(cosSun, 0.0), 600.0) * 0.6 + pow12(max(cosSun, 0.0)) * 0.08;
    return color + sunRadiance() * (disc * 50.0 + glow) * step(0.0, up + 0.01);
}
