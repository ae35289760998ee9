// Random numbers for the path tracer: the PCG hash (O'Neill 2014; Jarzynski and Olano, "Hash
// Functions for GPU Rendering", JCGT 9(3), 2020), one 32-bit state per pixel and sample.

uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// The state of pixel (x, y) for sample number n: a hash of each, so neighbours are uncorrelated.
uint randomSeed(ivec2 pixel, int n) {
    return pcgHash(uint(pixel.x) + pcgHash(uint(pixel.y) + pcgHash(uint(n))));
}

// A uniform number in [0, 1), advancing the state.
float random01(inout uint state) {
    state = pcgHash(state);
    return float(state >> 8) * (1.0 / 16777216.0);
}
