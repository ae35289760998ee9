// The truth beside the real-time image in one frame (render_mode split or difference): the present
// pass reads the path tracer's mean (glsl/truth/mean.frag) as u_truth, at the output's resolution.
//
// split: the real-time image on the left half, the truth on the right, composed over the same
// background (sky, ground, air), with a one-pixel divider between them.
// difference: the truth's luminance minus the real-time image's (linear radiance), divided by
// truth_difference_scale and clamped to [-1, 1], in a diverging colour scale: black where they agree,
// red toward +1 (the truth brighter), blue toward -1 (the truth darker). Into a float output
// (--out FILE.npy) the signed difference per channel instead.

#include "params.glsl"

uniform sampler2D u_truth;        // the truth: (mean in-scattered radiance, mean transmittance)
uniform vec3 u_luminanceWeights;  // Rec. 709, from the host (the path tracer's LUMINANCE)

const vec3 DIFFERENCE_BRIGHTER = vec3(1.0, 0.35, 0.1);  // the colour at +1
const vec3 DIFFERENCE_DARKER = vec3(0.15, 0.45, 1.0);   // the colour at -1
const vec3 SPLIT_DIVIDER = vec3(1.0);

vec4 truthAt(vec2 fragCoord) {
    return texelFetch(u_truth, ivec2(fragCoord), 0);
}

// The first column of the right half (the truth's); the divider is drawn over it.
float splitColumn() {
    return floor(0.5 * u_resolution.x);
}

bool inTruthHalf(vec2 fragCoord) {
    return floor(fragCoord.x) >= splitColumn();
}

bool onSplitDivider(vec2 fragCoord) {
    return floor(fragCoord.x) == splitColumn();
}

// d: the signed, scaled difference; the display colour (not tone mapped: the scale is the legend).
vec3 differenceColour(float d) {
    d = clamp(d, -1.0, 1.0);
    return d >= 0.0 ? d * DIFFERENCE_BRIGHTER : -d * DIFFERENCE_DARKER;
}

// delta: truth minus real-time radiance, per channel.
vec3 differenceDisplayed(vec3 delta) {
#if LINEAR_OUTPUT
    return delta;
#else
    return differenceColour(dot(delta, u_luminanceWeights) / u_truthDifferenceScale);
#endif
}

