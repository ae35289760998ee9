// The two-stream (diffuse) transmittance of a cloud: the share of the light
// falling on a conservatively scattering slab of vertical optical depth tau_v
// that leaves its far side, direct and diffuse together, for droplets'
// asymmetry g = 0.85:
//
//   t_d(tau_v) = 1 / (1 + 3/4 (1 - g) tau_v)
//
// Reference: C. F. Bohren, "Multiple scattering of light and some of its
// observable consequences", Am. J. Phys. 55, 1987, equation 19.

const float CLOUD_ASYMMETRY = 0.85;

float cloudDiffuseTransmittance(float tauV) {
    return 1.0 / (1.0 + 0.75 * (1.0 - CLOUD_ASYMMETRY) * tauV);
}
