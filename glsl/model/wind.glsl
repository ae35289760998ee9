// Wind: the maps and noises drift with the air, offset by wind speed times time.
// Direction is clockwise from -z (0: toward -z, 90: toward +x), the same
// convention as the sun's azimuth.

#include "params.glsl"

// The host computes the drift once a frame (its wind module): u_windOffset.
vec3 windOffset() {
    return u_windOffset;
}
