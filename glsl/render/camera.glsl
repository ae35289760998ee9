// The pinhole camera: a view ray for a point uv in [0, 1]^2 of the frame.

#include "params.glsl"

vec3 cameraRay(vec2 uv) {
    vec3 forward = normalize(u_cameraTarget - u_cameraPosition);
    vec3 worldUp = abs(forward.y) > 0.999 ? vec3(0.0, 0.0, -1.0) : vec3(0.0, 1.0, 0.0);
    vec3 right = normalize(cross(forward, worldUp));
    vec3 up = cross(right, forward);
    float halfHeight = tan(radians(u_fov) * 0.5);
    vec2 ndc = (uv * 2.0 - 1.0) * vec2(u_resolution.x / u_resolution.y, 1.0) * halfHeight;
    return normalize(forward + ndc.x * right + ndc.y * up);
}

// A point of the clouds target (in its pixels) as uv in [0, 1]^2 of the output frame.
vec2 frameUv(vec2 pixel) {
    return pixel * u_renderScale / u_resolution;
}
