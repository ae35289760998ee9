// The march toward the sun: optical depth from a sample to the edge of the
// light's reach, for the transmittance of single and multiple scattering.
//
//   tau_sun(x) = sum_j sigma_t rho(x + (j + f) ds l_sun) ds,   ds = length / steps
//
// f = 1/2 (the midpoint rule), or in the clouds pass the frame's fraction of each step (render/jitter.glsl's
// segmentFraction), so that over the temporal window the light's samples, too, take one place in each
// of N sub-steps: a light step of hundreds of metres no longer decides, by where its one sample falls in
// the cloud's small shapes, whether a lit sample is bright or dark for good (the stratocumulus speckle).
//
// With the ladder's optimisations (earlyOuts) the first LIGHT_DETAIL_STEPS samples,
// nearest the lit point, erode by the detail noise and the farther ones by its mean:
// Schneider's cheap light samples, one texture fetch fewer where the light has
// already crossed some cloud. Two loops, so that no sample pays for both kinds.
//
// Reference: J. Fong et al., "Production Volume Rendering", SIGGRAPH 2017 course.

#include "params.glsl"
#include "../model/density.glsl"

// earlyOuts: cloudDensity, which skips the noise where the profile is 0, and the cheap samples;
// without, referenceDensity, which reads every map and noise at every sample (the optimisation
// ladder's reference).
// `steps` samples over the march's length, read at the level of detail `lod` (the
// reference reads full detail).
float marchOpticalDepth(vec3 p, vec3 sunDir, bool earlyOuts, int steps, NoiseLod lod, float f) {
    float ds = u_lightMarchLength / float(steps);
    float sigmaT = u_sigmaS + u_sigmaA;
    int detailed = earlyOuts ? min(LIGHT_DETAIL_STEPS, steps) : steps;
    float tau = 0.0;
    for (int j = 0; j < detailed; ++j) {
        vec3 q = p + sunDir * ((float(j) + f) * ds);
        tau += (earlyOuts ? cloudDensity(q, lod) : referenceDensity(q)) * sigmaT * ds;
    }
    for (int j = detailed; j < steps; ++j)
        tau += cheapCloudDensity(p + sunDir * ((float(j) + f) * ds), lod) * sigmaT * ds;
    return tau;
}

float marchOpticalDepth(vec3 p, vec3 sunDir, bool earlyOuts, int steps, NoiseLod lod) {
    return marchOpticalDepth(p, sunDir, earlyOuts, steps, lod, 0.5);
}

float marchOpticalDepth(vec3 p, vec3 sunDir, bool earlyOuts) {
    return marchOpticalDepth(p, sunDir, earlyOuts, u_lightSteps, FULL_DETAIL);
}

float marchOpticalDepth(vec3 p, vec3 sunDir) {
    return marchOpticalDepth(p, sunDir, true);
}
