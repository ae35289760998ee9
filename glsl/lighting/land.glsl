// The land under the clouds (ground = land or sea): each kind of ground's share at a point, from the
// land map (playground/world/land.py: water, forest, fields, bare ground, the channels r, g, b, a; with
// the simulated weather, the ground it runs over), and the albedo they make.
//
// The map's texels are tens of metres across; below that the ground is drawn from the map's own
// statistics, so that it reads as land from a few hundred metres as well as from ten kilometres:
//   - coastlines and the edges of woods and fields move by a 300 m noise, and the shares sharpen toward
//     one kind where the pixel's footprint is much smaller than a texel;
//   - fields come in parcels of about 250 m, each brighter or darker, greener or yellower;
//   - forest is mottled at 25 m and 150 m, bare ground at 400 m.
// Every variation has a mean of 1 (the shares' sharpening is symmetric about an even mix), and each
// fades out as the pixel's footprint on the ground reaches its scale, so that a far or high view sees
// the map's mean albedo rather than aliased detail (the map itself is mipmapped and read with the
// footprint's gradients). tests/render/test_ground.py measures the mean from 10 km against the map's.

#include "params.glsl"
#include "../common/math.glsl"
#include "../noise/hash.glsl"

uniform sampler2D u_landMap;

// The pixel's footprint on the ground: the ground point's derivatives along the screen's x and y [m].
struct Footprint {
    vec3 dx;
    vec3 dy;
};

// Smooth value noise in [-1, 1] at x (in units of its cells).
float landNoise(vec2 x, int seed) {
    vec2 i = floor(x), f = x - i;
    f = f * f * (3.0 - 2.0 * f);
    ivec3 c = ivec3(ivec2(i), 0);
    float a = hash33(c, seed).x, b = hash33(c + ivec3(1, 0, 0), seed).x;
    float d = hash33(c + ivec3(0, 1, 0), seed).x, e = hash33(c + ivec3(1, 1, 0), seed).x;
    return 2.0 * mix(mix(a, b, f.x), mix(d, e, f.x), f.y) - 1.0;
}

// How much of a detail of size `scale` a footprint of size `width` shows: 1 well below it, 0 at it.
float detailFade(float scale, float width) {
    return 1.0 - smoothstep(0.25, 1.0, width / scale);
}

const float LAND_WARP_SCALE = 300.0;   // the noise that moves the map's edges [m]
const float LAND_WARP = 60.0;          // how far it moves them [m]
const float PARCEL_SIZE = 250.0;       // a field [m]

// The shares of water, forest, fields and bare ground at the ground point xz.
vec4 landShares(vec2 xz, Footprint fp) {
#if GROUND == GROUND_SEA
    return vec4(1.0, 0.0, 0.0, 0.0);
#else
    float width = max(length(fp.dx), length(fp.dy));
    float fade = detailFade(LAND_WARP_SCALE, width);
    vec2 uv = xz * u_landScaleInverse;
    if (fade > 0.0)  // a branch: far pixels (most of a view) skip the noise
        uv += vec2(landNoise(xz / LAND_WARP_SCALE, 11), landNoise(xz / LAND_WARP_SCALE, 12)) * LAND_WARP * fade
              * u_landScaleInverse;
    vec4 share = textureGrad(u_landMap, uv, fp.dx.xz * u_landScaleInverse, fp.dy.xz * u_landScaleInverse);
    // Sharpen toward the dominant kind where a texel spans many pixels: share^k, renormalised.
    float texel = 1.0 / (u_landScaleInverse * float(textureSize(u_landMap, 0).x));
    float k = 1.0 + 7.0 * (1.0 - smoothstep(0.1, 1.0, width / texel));
    share = pow(max(share, vec4(0.0)), vec4(k));
    return share / max(dot(share, vec4(1.0)), 1e-6);
#endif
}

// Each kind's albedo at xz with its variation (the columns of u_landAlbedos, in the shares' order), as
// a matrix that the shares multiply.
mat4x3 landAlbedos(vec2 xz, Footprint fp) {
    mat4x3 albedo = u_landAlbedos;
#if GROUND == GROUND_LAND
    float width = max(length(fp.dx), length(fp.dy));
    // Each detail in a branch of its own, taken only where it has not faded (far pixels skip them all).
    // Fields: parcels on a grid turned by 20 degrees, each its own brightness (mean 1) and tint (mean 0).
    float parcel = detailFade(PARCEL_SIZE, width);
    if (parcel > 0.0) {
        vec2 q = mat2(0.9397, 0.3420, -0.3420, 0.9397) * xz / PARCEL_SIZE;
        vec3 h = hash33(ivec3(ivec2(floor(q)), 0), 21);
        float tint = (h.y - 0.5) * 0.5 * parcel;
        albedo[2] *= (1.0 + (h.x - 0.5) * 0.9 * parcel) * vec3(1.0 + tint, 1.0, 1.0 - tint);
    }
    // Forest: crowns and clearings.
    float crowns = detailFade(25.0, width), clearings = detailFade(150.0, width);
    if (clearings > 0.0)
        albedo[1] *= 1.0 + 0.25 * landNoise(xz / 25.0, 31) * crowns + 0.2 * landNoise(xz / 150.0, 32) * clearings;
    float rock = detailFade(400.0, width);
    if (rock > 0.0) albedo[3] *= 1.0 + 0.3 * landNoise(xz / 400.0, 41) * rock;
#endif
    return albedo;
}
