// The unified temporal anti-aliasing's jitter: where inside its pixel, and where
// inside each ray segment, frame k of the N-frame window takes its sample.
//
//   pixel:   o = fract(b12 + r_k) - 1/2     r_k: the k-th N-rooks offset (host), in pixels
//   segment: f = (k + b3) / N               the sample's fraction of each step
//
// b1, b2, b3 are the pixel's values in three blue-noise textures; with blue noise
// off they are 1/2, so the sample sits at the centre of N-rooks cell k and of
// sub-segment k. With N = 1 and no blue noise: the pixel's and the segment's centres.
// Over the window the N pixel samples put one sample in each row and column of an
// N x N grid over the pixel, and the N segment samples one in each sub-segment.
//
// Reference: R. Ulichney, "The void-and-cluster method for dither array
// generation", 1993; the talk's unified temporal anti-aliasing (docs/technique.md, section 3.2).

#include "params.glsl"
#include "camera.glsl"
#include "upscale_layout.glsl"

uniform sampler2D u_blueNoiseTexture;  // rgb = b1, b2, b3 in (0, 1), tiling, one texel per pixel

#ifndef TEMPORAL_UPSCALE
#define TEMPORAL_UPSCALE 0
#endif

// The centre of the render pixel this fragment marches: its own, or with temporal upscaling
// (the host's UpscalePass) this frame's pixel u_upscalePixel of the block the fragment stands for.
vec2 renderPixel() {
#if TEMPORAL_UPSCALE
    return vec2(blockOfTexel(ivec2(gl_FragCoord.xy))) * float(UPSCALE_BLOCK) + u_upscalePixel + 0.5;
#else
    return gl_FragCoord.xy;
#endif
}

// (b1, b2, b3) of this fragment's render pixel, or 1/2 each without blue noise.
vec3 jitterNoise() {
    if (!u_blueNoise) return vec3(0.5);
    ivec2 size = textureSize(u_blueNoiseTexture, 0);
    return texelFetch(u_blueNoiseTexture, ivec2(renderPixel()) % size, 0).rgb;
}

// The sample's offset from the pixel centre, in [-1/2, 1/2)^2 pixels.
vec2 pixelOffset(vec2 b12) {
    return fract(b12 + u_pixelJitter) - 0.5;
}

// Where inside each step this frame samples: sub-segment u_taaIndex of u_taaFrames.
float segmentFraction(float b3) {
    return (float(u_taaIndex) + b3) / float(u_taaFrames);
}
