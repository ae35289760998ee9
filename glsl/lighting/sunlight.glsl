// The sunlight that reaches the cloud layer along a view ray. With the physical
// atmosphere, the sun's illuminance E times the air's transmittance from the
// layer to the sun, at the layer's base and top where the ray meets the layer
// (between them by the height fraction h); a low sun turns the clouds orange and
// red by itself. Without it, E alone (today's teaching model).
//
//   E_cloud(h) = E mix(T_atm(base), T_atm(top), h)
//
// Two look-ups a ray, not one a sample: over a ray's stretch of the layer the
// transmittance varies with altitude far more than with distance.
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 4; docs/environment.md.

#include "params.glsl"
#include "sun.glsl"
#include "../model/layer.glsl"
#include "../atmosphere/transmittance.glsl"

struct Sunlight {
    vec3 base;  // E T_atm at the layer's base
    vec3 top;   // and at its top
};

// The sunlight of a ray that meets the layer at p.
Sunlight raySunlight(vec3 p, vec3 sunDir) {
    Sunlight s;
    vec3 e = sunRadiance();
#if ATMOSPHERE
    // The points at the layer's base and top above (or below) p.
    vec3 centre = vec3(0.0, -u_planetRadius, 0.0);
    vec3 up = normalize(p - centre);
    s.base = e * transmittanceToSun(centre + up * (u_planetRadius + u_cloudBottom), sunDir);
    s.top = e * transmittanceToSun(centre + up * (u_planetRadius + u_cloudTop), sunDir);
#else
    s.base = s.top = e;
#endif
    return s;
}

vec3 sunlightAt(Sunlight s, float h) {
    return mix(s.base, s.top, clamp(h, 0.0, 1.0));
}
