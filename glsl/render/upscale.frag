#version 330 core
// The upscale pass of temporal upscaling (the host's UpscalePass): the render-resolution
// image from this frame's clouds pass, which marched one pixel of every
// UPSCALE_BLOCK x UPSCALE_BLOCK block (u_upscalePixel), and the history (the last frame's
// output of this pass):
//
//   marched pixel:  v = h + (c - h) / n,   n = min(samples + 1, N)   (the window's running mean)
//   other pixels:   v = clamp(h, min_3x3 c, max_3x3 c)   where h may be stale, else h
//   h = history(x'),  x' = where the history's camera saw the cloud point c + v d(x)
//
// c: the new sample of the pixel's block, d its cloud depth; the clamp range is that of the
// new samples of the 3x3 blocks around, so that history made stale by the camera's motion or
// by a change of the clouds takes the new frame's range and does not ghost. Without history
// (a new size) a pixel takes its block's sample. After a restart of the window (a changed
// parameter) the running means restart: a pixel's next sample replaces its value. A pixel
// marched since the last change of the camera, the clock or the window (its flag, kept in the
// history) is not stale and is kept unclamped: the clamp would thin what is finer than a block.
//
// Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero Dawn",
// SIGGRAPH 2015; B. Karis, "High Quality Temporal Supersampling", SIGGRAPH 2014.

#include "params.glsl"
#include "reprojection.glsl"
#include "upscale_layout.glsl"

uniform sampler2D u_clouds;        // this frame's samples, one texel per block
uniform sampler2D u_depth;         // their cloud depth [m]
uniform sampler2D u_history;       // the last output (rgb radiance, a transmittance)
uniform sampler2D u_historyCount;  // r: samples in each pixel's running mean, g: 1 if marched since the last change
uniform int u_historyValid;        // 0: no history yet
uniform int u_restart;             // 1: the window restarted this frame
uniform int u_changed;             // 1: the camera, the clock or the window changed this frame
uniform int u_clampHistory;        // 0: no clamp (a planted fault, for the tests)
uniform int u_historyMoved;        // 1: the history's camera is not the current one
uniform vec3 u_historyPosition;    // the history's camera
uniform vec3 u_historyTarget;
uniform float u_historyFov;

layout(location = 0) out vec4 o_colour;
layout(location = 1) out vec4 o_count;

#ifndef UPSCALE_BLOCK
#define UPSCALE_BLOCK 4
#endif

// The block's texel of this frame's samples (the nearest block, for one outside the frame).
ivec2 sampleTexel(ivec2 block) {
    return texelOfBlock(clamp(block, ivec2(0), ivec2(u_upscaleLayout.y, textureSize(u_clouds, 0).y) - 1));
}

vec4 sampleOf(ivec2 block) {
    return texelFetch(u_clouds, sampleTexel(block), 0);
}

// The history at this pixel, reprojected by the camera's motion; .a < 0 where it saw nothing.
vec4 reprojectedHistory(ivec2 pixel, ivec2 block, out vec2 samples) {
    samples = vec2(0.0);
    vec2 size = vec2(textureSize(u_history, 0));
#if REPROJECT
    if (u_historyMoved == 0) {  // read exactly where it lies: a still camera's history is not resampled
        samples = texelFetch(u_historyCount, pixel, 0).rg;
        return texelFetch(u_history, pixel, 0);
    }
    vec2 uv = (vec2(pixel) + 0.5) * u_renderScale / u_resolution;
    vec3 ray = cameraRayOf(u_cameraPosition, u_cameraTarget, u_fov, uv);
    float depth = texelFetch(u_depth, sampleTexel(block), 0).r;
    vec2 texel = projectToFrame(u_historyPosition, u_historyTarget, u_historyFov, u_cameraPosition + ray * depth)
                 * u_resolution / u_renderScale;
#else
    vec2 texel = vec2(pixel) + 0.5;
#endif
    if (any(lessThan(texel, vec2(0.0))) || any(greaterThanEqual(texel, size))) return vec4(-1.0);
    samples = texelFetch(u_historyCount, ivec2(texel), 0).rg;
    return textureLod(u_history, texel / size, 0.0);
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    ivec2 block = pixel / UPSCALE_BLOCK;
    vec4 current = sampleOf(block);
    bool marched = pixel - block * UPSCALE_BLOCK == ivec2(u_upscalePixel);
    vec2 samples = vec2(0.0);  // (samples in the mean, marched since the last change)
    vec4 history = u_historyValid != 0 ? reprojectedHistory(pixel, block, samples) : vec4(-1.0);
    if (u_restart != 0) samples.x = 0.0;
    if (u_changed != 0) samples.y = 0.0;
    if (history.a < 0.0) {  // nothing seen there: the block's sample, a fresh mean
        o_colour = current;
        o_count = vec4(marched ? 1.0 : 0.0, float(marched), 0.0, 0.0);
        return;
    }
    if (marched) {
        float n = min(samples.x + 1.0, float(u_taaFrames));
        o_colour = history + (current - history) / n;
        o_count = vec4(n, 1.0, 0.0, 0.0);
        return;
    }
    if (u_clampHistory != 0 && samples.y == 0.0) {
        vec4 lo = current, hi = current;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                vec4 v = sampleOf(block + ivec2(dx, dy));
                lo = min(lo, v);
                hi = max(hi, v);
            }
        history = clamp(history, lo, hi);
    }
    o_colour = history;
    o_count = vec4(samples, 0.0, 0.0);
}
