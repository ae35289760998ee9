// Transmittance of the atmosphere from a point to its top, and its lookup table.
//
//   T(h, mu) = exp(-integral_0^d sigma_t(h(t)) dt),  d = distance to the top along cos zenith mu
//
// The LUT's axes are Bruneton's: x_r = rho / H and x_mu = (d - d_min) / (d_max - d_min),
// with H = sqrt(R_top^2 - R^2), rho = sqrt(r^2 - R^2), d_min = R_top - r, d_max = rho + H;
// x_mu = 1 is the ray that grazes the ground, so rays below it (which meet the
// ground) are not in the table. Every square difference of radii is written as
// (a - b)(a + b) of altitudes, which float32 holds at R ~ 6e6 m.
//
// Reference: E. Bruneton, "Precomputed Atmospheric Scattering: a New
// Implementation", 2017, functions GetTransmittanceTextureUvFromRMu and
// GetRMuFromTransmittanceTextureUv; S. Hillaire, "A Scalable and Production Ready
// Sky and Atmosphere Rendering Technique", EGSR 2020, section 4.

#include "params.glsl"
#include "medium.glsl"

uniform sampler2D u_transmittanceLut;

// H = sqrt(R_top^2 - R^2): the distance from the ground's horizon point to the top.
float transmittanceLutH() {
    float top = u_atmosphereHeight;
    return sqrt(top * (2.0 * u_planetRadius + top));
}

// Distance from altitude h along cos zenith mu to the top of the atmosphere.
float distanceToTop(float h, float mu) {
    vec3 o = vec3(0.0, h, 0.0);
    vec3 d = vec3(sqrt(max(1.0 - mu * mu, 0.0)), mu, 0.0);
    return max(intersectAltitude(o, d, u_atmosphereHeight).y, 0.0);
}

// (x_mu, x_r) in [0, 1]^2 of altitude h and cos zenith mu.
vec2 transmittanceLutCoords(float h, float mu) {
    float H = transmittanceLutH();
    float hc = clamp(h, 0.0, u_atmosphereHeight);
    float rho = sqrt(hc * (2.0 * u_planetRadius + hc));
    float dMin = u_atmosphereHeight - hc, dMax = rho + H;
    return vec2((distanceToTop(hc, mu) - dMin) / (dMax - dMin), rho / H);
}

// The inverse: vec2(h, mu) of LUT coordinates (x_mu, x_r).
vec2 transmittanceLutParams(vec2 coords) {
    float R = u_planetRadius, top = u_atmosphereHeight;
    float H = transmittanceLutH();
    float rho = H * coords.y;
    float h = rho * rho / (sqrt(rho * rho + R * R) + R);  // r - R
    float dMin = top - h, dMax = rho + H;
    float d = dMin + coords.x * (dMax - dMin);
    // mu = (R_top^2 - r^2 - d^2) / (2 r d)
    float mu = d <= 0.0 ? 1.0 : ((top - h) * (2.0 * R + top + h) - d * d) / (2.0 * (R + h) * d);
    return vec2(h, clamp(mu, -1.0, 1.0));
}

// Texture coordinate of a unit coordinate on an axis of n texels, so that 0 and 1
// land on the first and last texel centres (and the inverse).
vec2 unitToTexel(vec2 x, vec2 n) { return 0.5 / n + x * (1.0 - 1.0 / n); }
vec2 texelToUnit(vec2 uv, vec2 n) { return (uv - 0.5 / n) / (1.0 - 1.0 / n); }

// Transmittance from altitude h [m] along cos zenith mu to the top of the atmosphere.
vec3 atmosphereTransmittance(float altitude, float cosZenith) {
    vec2 size = vec2(textureSize(u_transmittanceLut, 0));
    vec2 coords = clamp(transmittanceLutCoords(altitude, cosZenith), 0.0, 1.0);
    return texture(u_transmittanceLut, unitToTexel(coords, size)).rgb;
}

// Transmittance from p to the sun along sunDir (unit); 0 where the planet is in the way.
vec3 transmittanceToSun(vec3 p, vec3 sunDir) {
    if (intersectAltitude(p, sunDir, 0.0).x > 0.0) return vec3(0.0);
    return atmosphereTransmittance(altitude(p), dot(upAt(p), sunDir));
}
