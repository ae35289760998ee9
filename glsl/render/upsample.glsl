// Upsampling a reduced clouds pass (half or quarter of each side) to the output.
//
// Bilinear interpolation spreads a cloud's edge over a ramp as wide as the scale
// (2 or 4 output pixels). Catmull-Rom interpolation of the 4x4 texels around the
// point, clamped to the range of the 2x2 nearest so that it cannot ring, keeps
// edges steeper. The edge-aware filter is a joint bilateral upsample on the
// transmittance, guided by the Catmull-Rom transmittance T_cr: each of the 2x2
// nearest texels is weighted by its bilinear weight times its closeness to it,
//
//   w_i = w_bilinear,i * exp(-((T_i - T_cr) / (sigma (T_max - T_min)))^2)
//
// so that next to a cloud's edge an output pixel takes its radiance and
// transmittance from the texels on its own side. Where the 2x2 texels barely
// differ in transmittance (no edge) it is the Catmull-Rom value.
// All three interpolate premultiplied radiance and transmittance together, so the
// sky the present pass adds behind (L = rgb + T L0) never leaks through an edge.
//
// Reference: J. Kopf, M. Cohen, D. Lischinski, M. Uyttendaele, "Joint Bilateral
// Upsampling", SIGGRAPH 2007; E. Catmull, R. Rom, "A class of local interpolating
// splines", 1974.

const float EDGE_SIGMA = 0.25;           // closeness to the guide, as a fraction of the 2x2 range
const vec2 EDGE_RANGE = vec2(0.02, 0.1); // transmittance range over which the filter turns edge-aware

// The texel (rgb premultiplied radiance, a transmittance) at integer texel i, clamped to the texture.
vec4 clampedTexel(sampler2D tex, ivec2 i) {
    return texelFetch(tex, clamp(i, ivec2(0), textureSize(tex, 0) - 1), 0);
}

// In all three, pos is the point in texels of tex (texel i's centre at i + 1/2).
vec4 upsampleBilinear(sampler2D tex, vec2 pos) {
    return textureLod(tex, pos / vec2(textureSize(tex, 0)), 0.0);
}

// The Catmull-Rom weights of the four texels i - 1 .. i + 2 around a point at fraction f past texel i.
vec4 catmullRomWeights(float f) {
    return vec4(f * (-0.5 + f * (1.0 - 0.5 * f)), 1.0 + f * f * (-2.5 + 1.5 * f),
                f * (0.5 + f * (2.0 - 1.5 * f)), f * f * (-0.5 + 0.5 * f));
}

// The 2x2 texels nearest to pos, and pos's fraction past the lower-left one.
struct Nearest {
    vec4 c00, c10, c01, c11;
    vec2 f;
};

Nearest nearestTexels(sampler2D tex, vec2 pos) {
    vec2 p = pos - 0.5;
    ivec2 i = ivec2(floor(p));
    return Nearest(clampedTexel(tex, i), clampedTexel(tex, i + ivec2(1, 0)), clampedTexel(tex, i + ivec2(0, 1)),
                   clampedTexel(tex, i + ivec2(1, 1)), p - floor(p));
}

// v clamped to the range of the 2x2 nearest texels, so that the interpolation cannot ring.
vec4 clampToNearest(vec4 v, Nearest n) {
    return clamp(v, min(min(n.c00, n.c10), min(n.c01, n.c11)), max(max(n.c00, n.c10), max(n.c01, n.c11)));
}

// The unclamped Catmull-Rom sum of the 4x4 texels around pos.
vec4 catmullRomSum(sampler2D tex, vec2 pos) {
    vec2 p = pos - 0.5;
    ivec2 i = ivec2(floor(p));
    vec4 wx = catmullRomWeights(p.x - floor(p.x)), wy = catmullRomWeights(p.y - floor(p.y));
    vec4 sum = vec4(0.0);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            sum += wx[x] * wy[y] * clampedTexel(tex, i + ivec2(x - 1, y - 1));
    return sum;
}

// The same sum in two passes (it is separable): render/upsample_rows.frag interpolates each row of
// tex along x at every output column (`rows`: the output's width, tex's height); here four of those
// rows are interpolated along y. A quarter-resolution upsample then fetches 4 + 4 texels an output
// pixel (the rows and the 2x2 nearest) where the one-pass sum fetched 16 + 4 (+ 4 for the edge-aware
// filter): the clamping of texel coordinates to the texture is per axis, so the sum is the same but
// for float rounding.
vec4 catmullRomSumFromRows(sampler2D rows, vec2 pos, int column) {
    float p = pos.y - 0.5;
    int j = int(floor(p));
    vec4 wy = catmullRomWeights(p - floor(p));
    int last = textureSize(rows, 0).y - 1;
    vec4 sum = vec4(0.0);
    for (int y = 0; y < 4; ++y)
        sum += wy[y] * texelFetch(rows, ivec2(column, clamp(j + y - 1, 0, last)), 0);
    return sum;
}

// One row of the separable sum: tex's row `row` interpolated along x at the point x (in texels).
vec4 catmullRomRow(sampler2D tex, float x, int row) {
    float p = x - 0.5;
    int i = int(floor(p));
    vec4 wx = catmullRomWeights(p - floor(p));
    vec4 sum = vec4(0.0);
    for (int k = 0; k < 4; ++k)
        sum += wx[k] * clampedTexel(tex, ivec2(i + k - 1, row));
    return sum;
}

vec4 upsampleCatmullRom(sampler2D tex, vec2 pos) {
    return clampToNearest(catmullRomSum(tex, pos), nearestTexels(tex, pos));
}

// The edge-aware blend of the clamped Catmull-Rom value `guide` with the 2x2 nearest texels n.
vec4 edgeAwareBlend(vec4 guide, Nearest n) {
    vec4 T = vec4(n.c00.a, n.c10.a, n.c01.a, n.c11.a);
    float range = max(max(T.x, T.y), max(T.z, T.w)) - min(min(T.x, T.y), min(T.z, T.w));
    float edge = smoothstep(EDGE_RANGE.x, EDGE_RANGE.y, range);
    vec2 f = n.f;
    vec4 w = vec4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
    vec4 d = (T - guide.a) / max(EDGE_SIGMA * range, 1e-6);
    w *= exp(-d * d);
    vec4 sharp = (w.x * n.c00 + w.y * n.c10 + w.z * n.c01 + w.w * n.c11) / max(dot(w, vec4(1.0)), 1e-20);
    return mix(guide, sharp, edge);
}

vec4 upsampleEdgeAware(sampler2D tex, vec2 pos) {
    Nearest n = nearestTexels(tex, pos);
    return edgeAwareBlend(clampToNearest(catmullRomSum(tex, pos), n), n);
}
