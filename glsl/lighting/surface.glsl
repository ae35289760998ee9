// What the ground sends toward the camera, by the `ground` parameter:
//   uniform: the Lambertian ground of ground_albedo (lighting/ground.glsl);
//   land, sea: the land's kinds (lighting/land.glsl), each Lambertian with its albedo, except water:
//
//   L_water = F(v) L_mirror + (1 - F(v)) a_w / pi (E_sun + E_sky)
//             + E_direct F(h.v) D(h) G(v, l) / (4 cos theta_v)
//
// F Schlick's Fresnel for water (F0 = 0.02, n = 1.33), a_w the light scattered back from below the
// surface (water_albedo), and the sun's glint a microfacet reflection of the direct beam on waves
// whose slopes are Gaussian with Cox and Munk's mean square 0.003 + 5.12e-3 U (U the wind over the
// sea [m/s], here SURFACE_WIND times the clouds' wind_speed): D Beckmann's distribution of that
// variance, G Smith's masking for it. L_mirror, the mirrored ray's light: the sky (the sky-view table,
// seen from the camera's altitude), and the clouds, a cheap look-up rather than a march: where the
// mirrored ray crosses the middle of the layer, the shadow map's optical depth of the column toward
// the sun, tau_c, gives the clouds' optical depth along the ray, tau_c sin(elevation of the sun) /
// sin(elevation of the ray), and their underside's light, what the column lets through diffusely,
// E cos(theta_s) T_atm t_d(tau_c cos(theta_s)) / pi + E_sky t_d (lighting/ground.glsl's terms).
//
// Reference: C. Cox, W. Munk, "Measurement of the Roughness of the Sea Surface from Photographs of the
// Sun's Glitter", J. Opt. Soc. Am. 44, 1954; B. Walter et al., "Microfacet Models for Refraction
// through Rough Surfaces", EGSR 2007 (Beckmann, Smith); C. Schlick, "An Inexpensive BRDF Model for
// Physically-based Rendering", Eurographics 1994; docs/environment.md.

#include "params.glsl"
#include "ground.glsl"
#include "land.glsl"
#include "sky.glsl"
#include "../atmosphere/sky_view.glsl"

// The wind over the sea as a share of the clouds' wind: the wind slows toward the surface.
const float SURFACE_WIND = 0.5;

float waterFresnel(float cosTheta) {
    float m = 1.0 - saturate(cosTheta);
    float m2 = m * m;
    return 0.02 + 0.98 * m2 * m2 * m;
}

// The sea's mean squared slope (Cox and Munk).
float seaSlopeVariance() {
    return 0.003 + 5.12e-3 * SURFACE_WIND * u_windSpeed;
}

// Beckmann's distribution of facet normals at cos theta_h from the mean normal, mean squared slope m2.
float beckmann(float cosH, float m2) {
    float c2 = max(cosH * cosH, 1e-6);
    return exp((c2 - 1.0) / (c2 * m2)) / (PI * m2 * c2 * c2);
}

// Smith's masking of Beckmann facets seen at cos theta (Walter et al.'s rational fit).
float smithBeckmann(float cosTheta, float m2) {
    float c = saturate(cosTheta);
    float a = c / sqrt(m2 * max(1.0 - c * c, 1e-6));
    return a < 1.6 ? (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a) : 1.0;
}

// The sun's glint per unit direct beam: F(h.v) D(h) G(v) G(l) / (4 cos theta_v), 0 where the sun is below.
float sunGlint(vec3 n, vec3 v, vec3 l) {
    float cosV = dot(n, v), cosL = dot(n, l);
    if (cosV <= 0.0 || cosL <= 0.0) return 0.0;
    vec3 h = normalize(v + l);
    float m2 = seaSlopeVariance();
    return waterFresnel(dot(h, v)) * beckmann(dot(n, h), m2) * smithBeckmann(cosV, m2) * smithBeckmann(cosL, m2)
           / (4.0 * cosV);
}

// The sky along r, without the sun's disc (the glint is the sun's reflection).
vec3 mirroredSky(vec3 r) {
#if ATMOSPHERE
    return skyViewRadiance(r) * sunRadiance();
#else
    return skyGradient(r);
#endif
}

// The clouds' share of the mirrored ray r from the ground point p: (their underside's light, the ray's
// transmittance through them), by the look-up at the middle of the layer (see the top).
vec4 mirroredClouds(vec3 p, vec3 r, vec3 sunDir) {
    vec2 seg = layerSegment(p, r, FAR_FIELD_DISTANCE);
    if (seg.y <= seg.x) return vec4(0.0, 0.0, 0.0, 1.0);
    vec3 q = p + r * mix(seg.x, seg.y, 0.5);
    vec3 up = upAt(q);
    float sinSun = dot(up, sunDir);
    float column = cloudShadowDepths(q).y * max(sinSun, 0.05);
    float diffuse = cloudDiffuseTransmittance(column);
    vec3 underside = (sunThroughAir(q, sunDir) * max(sinSun, 0.0) + PI * groundSkyRadiance()) * diffuse / PI;
    return vec4(underside, exp(-column / max(dot(up, r), 0.02)));
}

// The light along the mirrored ray r from the ground point p: the sky behind the clouds.
vec3 mirroredLight(vec3 p, vec3 r, vec3 sunDir) {
    vec4 clouds = mirroredClouds(p, r, sunDir);
    return clouds.rgb + clouds.a * mirroredSky(r);
}

// The facet that mirrors the sky toward the viewer v on a rough sea: of the facets v sees, the mean one
// tilts toward it by about one standard deviation of the slopes, the more so the more grazing the view
// (none looking straight down), so that a rough sea mirrors a higher sky, at a less grazing Fresnel
// angle, than a calm one.
vec3 mirroringFacet(vec3 n, vec3 v) {
    vec3 toward = v - n * dot(n, v);  // its length: the sine of the view's angle from the normal
    return normalize(n + toward * sqrt(seaSlopeVariance()));
}

vec3 surfaceRadiance(vec3 p, vec3 rd, vec3 sunDir, Footprint fp) {
#if GROUND == GROUND_UNIFORM
    return groundRadiance(p, sunDir);
#else
    GroundLight light = groundLight(p, sunDir);
    vec4 share = landShares(p.xz, fp);
    vec3 n = upAt(p), v = -rd, facet = mirroringFacet(n, v);
    float fresnel = waterFresnel(dot(facet, v));
    mat4x3 albedo = landAlbedos(p.xz, fp);
    vec3 diffuse = albedo * (share * vec4(1.0 - fresnel, 1.0, 1.0, 1.0)) / PI * (light.sun + light.sky);
    if (share.r <= 0.0) return diffuse;
    vec3 r = reflect(rd, facet);
    r = normalize(r - n * min(dot(r, n) - 1e-3, 0.0));  // above the horizon
    vec3 mirror = fresnel * mirroredLight(p + n, r, sunDir) + light.direct * sunGlint(n, v, sunDir);
    return diffuse + share.r * mirror;
#endif
}
