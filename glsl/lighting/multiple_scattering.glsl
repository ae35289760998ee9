// Wrenninge's multiple-scattering approximation: a sum of N "octaves", each a
// single-scattering term with a weaker optical depth, a smaller contribution
// and a less eccentric phase function:
//
//   L_ms = sum_{i=0}^{N-1} b^i p(cosTheta; c^i g) exp(-a^i tau) L_sun,   0 < a, b, c <= 1
//
// Octave 0 is single scattering. The caller supplies the phase function through
// cloudPhase(cosTheta, eccentricityScale), which scales every g of the chosen
// phase function by eccentricityScale (c^i here).
//
// Reference: M. Wrenninge, C. Kulla, V. Lundqvist, "Oz: The Great and Volumetric",
// SIGGRAPH 2013 Talks; M. Wrenninge, "Art-directable multiple volumetric
// scattering", SIGGRAPH 2015 Talks.

#include "transmittance.glsl"

float cloudPhase(float cosTheta, float eccentricityScale);

const int MAX_SCATTERING_OCTAVES = 8;

// The octaves' weighted phase values b^i p(cosTheta; c^i g). cosTheta is the same at
// every sample of a view ray, so a march computes these once per pixel and sums
// them with scatteringOctavesFromPhases at each sample.
void octavePhases(float cosTheta, int octaves, vec3 abc, out float weighted[MAX_SCATTERING_OCTAVES]) {
    float b = 1.0, c = 1.0;  // b^i, c^i, multiplied up because pow(0, 0) is undefined in GLSL
    for (int i = 0; i < MAX_SCATTERING_OCTAVES; ++i) {
        weighted[i] = i < octaves ? b * cloudPhase(cosTheta, c) : 0.0;
        b *= abc.y;
        c *= abc.z;
    }
}

// Sum of octaves [firstOctave, octaves) from their weighted phases; a = abc.x.
float scatteringOctavesFromPhases(float weighted[MAX_SCATTERING_OCTAVES], float tauSun, int firstOctave,
                                  int octaves, float a) {
    float sum = 0.0;
    float ai = 1.0;  // a^i
    for (int i = 0; i < MAX_SCATTERING_OCTAVES; ++i) {
        if (i >= octaves) break;
        if (i >= firstOctave)
            sum += weighted[i] * beerLambert(ai * tauSun);
        ai *= a;
    }
    return sum;
}

// Sum of octaves [firstOctave, octaves): (0, N) is the whole sum, (0, 1) single
// scattering alone, (1, N) the multiple-scattering part alone.
// abc = (a: optical-depth attenuation, b: contribution, c: eccentricity attenuation).
float scatteringOctaves(float cosTheta, float tauSun, int firstOctave, int octaves, vec3 abc) {
    float weighted[MAX_SCATTERING_OCTAVES];
    octavePhases(cosTheta, octaves, abc, weighted);
    return scatteringOctavesFromPhases(weighted, tauSun, firstOctave, octaves, abc.x);
}

// ms_model = slab: light scattered more than once wanders far through the cloud before it
// leaves, and thin cloud lets it out through every side, while a thick cloud sends most of it
// back. The octaves i >= 1 of a view ray are therefore gathered apart and scaled, once per ray,
// by the diffuse albedo of a conservative slab as thick as the ray's cloud (two-stream):
//
//   R(tau) = tau (1 - g) / (2 + tau (1 - g)) = tau / (tau + D),   D = 2 / (1 - g),
//   tau = -ln Tr(ray),   L = L_single + R(tau) L_octaves,
//
// D (ms_slab_depth) the thickness that sends back half; D = 0 leaves the octaves unscaled.
// Octave 0 (single scattering) is left alone: it is right against the truth.
//
// Reference: C. F. Bohren, "Multiple scattering of light and some of its observable
// consequences", Am. J. Phys. 55, 1987 (the two-stream slab).
float slabAlbedo(float transmittance, float depth) {
    float tau = -log(max(transmittance, 1e-30));
    return depth > 0.0 ? tau / (tau + depth) : 1.0;
}

// ms_model = escape: octave i stands for light scattered i + 1 times, and every scattering after
// the first needs the light to meet the cloud again before it leaves. Along a view ray of optical
// depth tau (the ray's cloud, once per ray), light scattered in it meets that cloud again with the
// chance of a free path shorter than the distance out of it,
//
//   P(tau) = 1 - exp(-tau / D),   tau = -ln Tr(ray),   L = L_single + sum_{i>=1} P(tau)^i L_i,
//
// D (ms_escape_depth) the ray's depth per mean depth of escape; D = 0 leaves the octaves
// unscaled (P = 1). Thin cloud keeps its single scattering and loses its high orders fastest;
// in a dense core P = 1 and the octaves are Wrenninge's. The octaves i >= 1 of a ray are
// therefore gathered apart, each order on its own, and weighed at the ray's end.
//
// Reference: C. F. Bohren, "Multiple scattering of light and some of its observable
// consequences", Am. J. Phys. 55, 1987 (the chance of scattering again in a cloud of optical
// depth tau); Wrenninge 2015 (the octaves).
float rescatterChance(float transmittance, float depth) {
    float tau = -log(max(transmittance, 1e-30));
    return depth > 0.0 ? 1.0 - exp(-tau / depth) : 1.0;
}

// The octaves i >= 1 of a ray, gathered order by order, weighed by P^i (rescatterChance).
vec3 rescatteredOctaves(vec3 orders[MAX_SCATTERING_OCTAVES], int octaves, float transmittance, float depth) {
    float chance = rescatterChance(transmittance, depth);
    float weight = 1.0;  // P^i
    vec3 sum = vec3(0.0);
    for (int i = 1; i < MAX_SCATTERING_OCTAVES; ++i) {
        if (i >= octaves) break;
        weight *= chance;
        sum += weight * orders[i];
    }
    return sum;
}

// Adds to orders[i] (i >= 1) octave i's in-scattered light at a sample: light (the sample's
// sigma_s rho E times its step's share) times b^i p(c^i g) exp(-a^i tau_sun).
void gatherOctaves(inout vec3 orders[MAX_SCATTERING_OCTAVES], float weighted[MAX_SCATTERING_OCTAVES],
                   float tauSun, int octaves, float a, vec3 light) {
    float ai = 1.0;  // a^i
    for (int i = 1; i < MAX_SCATTERING_OCTAVES; ++i) {
        if (i >= octaves) break;
        ai *= a;
        orders[i] += light * (weighted[i] * beerLambert(ai * tauSun));
    }
}
