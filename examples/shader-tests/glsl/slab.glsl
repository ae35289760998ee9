// A slab of cloud lit from behind: how much light crosses it, and the colour it shows.
//
// Includes resolve against this folder (pytest.ini: playground_include_dirs = glsl) and then
// the playground's own library, which gives beerLambert and opticalDepth.

#include "lighting/transmittance.glsl"

// Fraction of light that crosses a uniform slab: extinction sigmaT [1/m] at density rho over depth [m].
float slabTransmittance(float rho, float sigmaT, float depth) {
    return beerLambert(opticalDepth(sigmaT, rho, depth));
}

// The slab's colour for a transmittance t: the warm sunlight that gets through over a cool grey
// where it does not. A look, not physics: its golden image pins it.
vec3 slabTint(float t) {
    vec3 shadow = vec3(0.35, 0.40, 0.50);
    vec3 sun = vec3(1.00, 0.85, 0.60);
    return mix(shadow, sun, t);
}
