#version 330 core
// The resolve pass: the unified temporal anti-aliasing's sliding window, at the
// render resolution. The result is the mean of the window's frames, each
// weighted 1/N (1/n while the window refills after a reset, n frames so far):
//
//   resolved(x) = (1/n) sum_j frame_j(x_j)
//
// For a frame taken from the current camera x_j = x, read exactly. For one taken
// from another camera position (the camera moved, and the host kept the history:
// Renderer.reprojection), x_j is where that camera saw the current pixel's cloud
// point, c + v depth(x), and the value read there is clamped to the current
// frame's 3x3 neighbourhood, so that what the move uncovers does not ghost:
// to its min-max box (history_clip = min-max), or to the box's part within one
// standard deviation of the neighbourhood's mean (variance, the default), per channel.
// A frame that did not see the point is left out of the mean.
//
// The host compiles one variant per window length (TAA_FRAMES) and for whether any
// frame needs reprojecting (REPROJECT): a software rasteriser runs every branch of
// a shader whose lanes disagree, so the still window must cost no more than its reads.
//
// References: B. Karis, "High Quality Temporal Supersampling", SIGGRAPH 2014;
// M. Salvi, "An Excursion in Temporal Supersampling", GDC 2016 (variance clipping).

#include "params.glsl"
#include "reprojection.glsl"

const int MAX_TAA_FRAMES = 8;

uniform sampler2D u_frames[MAX_TAA_FRAMES];  // the window's frames (rgb radiance, a transmittance)
uniform sampler2D u_currentFrame;             // the current frame (its slot among u_frames too)
uniform sampler2D u_depth;                    // the current frame's cloud depth [m]
uniform int u_valid[MAX_TAA_FRAMES];           // 1: the slot holds a frame of the window
uniform int u_moved[MAX_TAA_FRAMES];           // 1: the slot's camera is not the current one
uniform bool u_anyMoved;
uniform vec3 u_slotPosition[MAX_TAA_FRAMES];   // each slot's camera
uniform vec3 u_slotTarget[MAX_TAA_FRAMES];
uniform float u_slotFov[MAX_TAA_FRAMES];

out vec4 o_resolved;

vec4 neighbourhoodMin, neighbourhoodMax;
vec3 cloudPoint;

#ifndef TAA_FRAMES
#define TAA_FRAMES MAX_TAA_FRAMES
#endif
#ifndef REPROJECT
#define REPROJECT 1
#endif

void addFrame(sampler2D frame, int slot, inout vec4 sum, inout float count) {
    if (u_valid[slot] == 0) return;
    ivec2 pixel = ivec2(gl_FragCoord.xy);
#if REPROJECT
    if (u_moved[slot] == 0) {
#endif
        sum += texelFetch(frame, pixel, 0);
        count += 1.0;
#if REPROJECT
        return;
    }
    vec2 uv = projectToFrame(u_slotPosition[slot], u_slotTarget[slot], u_slotFov[slot], cloudPoint);
    vec2 texel = uv * u_resolution / u_renderScale;  // in the slot's render pixels
    vec2 size = vec2(textureSize(frame, 0));
    if (any(lessThan(texel, vec2(0.0))) || any(greaterThanEqual(texel, size))) return;
    vec4 value = textureLod(frame, texel / size, 0.0);
    sum += clamp(value, neighbourhoodMin, neighbourhoodMax);
    count += 1.0;
#endif
}

// The current frame at a pixel, clamped to its edges. Its own sampler: a slot of u_frames is read
// with a constant index only (GLSL 3.30), and a switch over the slots fetched from all of them in a
// software rasteriser, which runs every branch.
vec4 fetchCurrent(ivec2 pixel) {
    return texelFetch(u_currentFrame, clamp(pixel, ivec2(0), textureSize(u_currentFrame, 0) - 1), 0);
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
#if REPROJECT
    if (u_anyMoved) {
        neighbourhoodMin = vec4(1e30);
        neighbourhoodMax = vec4(-1e30);
        vec4 sum1 = vec4(0.0), sum2 = vec4(0.0);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                vec4 v = fetchCurrent(pixel + ivec2(dx, dy));
                neighbourhoodMin = min(neighbourhoodMin, v);
                neighbourhoodMax = max(neighbourhoodMax, v);
                sum1 += v;
                sum2 += v * v;
            }
#if HISTORY_CLIP == HISTORY_CLIP_VARIANCE
        vec4 mean = sum1 / 9.0;
        vec4 sigma = sqrt(max(sum2 / 9.0 - mean * mean, 0.0));
        neighbourhoodMin = max(neighbourhoodMin, mean - sigma);
        neighbourhoodMax = min(neighbourhoodMax, mean + sigma);
#endif
        vec2 uv = gl_FragCoord.xy * u_renderScale / u_resolution;
        vec3 ray = cameraRayOf(u_cameraPosition, u_cameraTarget, u_fov, uv);
        cloudPoint = u_cameraPosition + ray * texelFetch(u_depth, pixel, 0).r;
    }
#endif
    vec4 sum = vec4(0.0);
    float count = 0.0;
    addFrame(u_frames[0], 0, sum, count);
#if TAA_FRAMES > 1
    addFrame(u_frames[1], 1, sum, count);
#endif
#if TAA_FRAMES > 2
    addFrame(u_frames[2], 2, sum, count);
#endif
#if TAA_FRAMES > 3
    addFrame(u_frames[3], 3, sum, count);
#endif
#if TAA_FRAMES > 4
    addFrame(u_frames[4], 4, sum, count);
#endif
#if TAA_FRAMES > 5
    addFrame(u_frames[5], 5, sum, count);
#endif
#if TAA_FRAMES > 6
    addFrame(u_frames[6], 6, sum, count);
#endif
#if TAA_FRAMES > 7
    addFrame(u_frames[7], 7, sum, count);
#endif
    o_resolved = sum / count;  // the current frame's slot is always in the window: count >= 1
}
