// The sky seen from the camera: lookup of the sky-view LUT (the sky's in-scattered
// radiance per unit sun illuminance E, without the sun's disc) and the sun's disc.
//
// LUT axes (Hillaire): u = sqrt(1/2 - cos(azimuth from the sun) / 2), and v
// non-linear in the view zenith angle theta, with the horizon at v = 1/2:
//   above:  v = (1 - sqrt(1 - theta / theta_h)) / 2,     theta_h = pi - beta
//   below:  v = (1 + sqrt((theta - theta_h) / beta)) / 2, beta = atan(R, rho)
// so that texels crowd at the horizon, where the sky changes fastest.
//
// Sun disc (angular radius theta_s), limb darkened (Hestroffer and Magnan 1998,
// as in Unreal Engine's SkyAtmosphere), normalised so that it integrates to E T:
//   L(theta) = T_sun (theta / theta_s -> m = sqrt(1 - (theta/theta_s)^2)) m^a (1 + a/2) / Omega_s,
//   a = (0.397, 0.503, 0.652),  Omega_s = 4 pi sin^2(theta_s / 2)
//
// Reference: S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR 2020, section 5.3; D. Hestroffer and C. Magnan,
// "Wavelength dependency of the Solar limb darkening", A&A 333, 1998.

#include "params.glsl"
#include "transmittance.glsl"
#include "../lighting/sun.glsl"

uniform sampler2D u_skyViewLut;

const vec3 LIMB_DARKENING_EXPONENT = vec3(0.397, 0.503, 0.652);  // R, G, B (680, 550, 440 nm)

// Beta: the angle from the camera's horizon (the ray that grazes the ground) down to the nadir.
float horizonBeta(float h) {
    float hc = max(h, 0.0);
    return atan(u_planetRadius, sqrt(hc * (2.0 * u_planetRadius + hc)));
}

// The camera's frame for the LUT: up, the sun's direction along the ground, and their side.
mat3 skyViewFrame(vec3 sunDir) {
    vec3 up = upAt(u_cameraPosition);
    vec3 along = sunDir - up * dot(sunDir, up);
    if (dot(along, along) < 1e-8) along = abs(up.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 0.0, 1.0);
    along = normalize(along - up * dot(along, up));
    return mat3(along, cross(up, along), up);
}

// (u, v) in [0, 1]^2 of a view direction (unit).
vec2 skyViewLutCoords(vec3 dir, vec3 sunDir) {
    mat3 frame = skyViewFrame(sunDir);
    vec3 local = transpose(frame) * dir;
    float beta = horizonBeta(altitude(u_cameraPosition));
    float thetaH = PI - beta;
    float theta = acos(clamp(local.z, -1.0, 1.0));
    float v = theta < thetaH ? 0.5 * (1.0 - sqrt(max(1.0 - theta / thetaH, 0.0)))
                             : 0.5 * (1.0 + sqrt(min((theta - thetaH) / beta, 1.0)));
    float horizontal = length(local.xy);
    float cosAzimuth = horizontal > 1e-6 ? local.x / horizontal : 1.0;
    return vec2(sqrt(clamp(0.5 - 0.5 * cosAzimuth, 0.0, 1.0)), v);
}

// The view direction of LUT coordinates (u, v): the inverse, with the azimuth in [0, pi].
vec3 skyViewLutDirection(vec2 coords, vec3 sunDir) {
    float beta = horizonBeta(altitude(u_cameraPosition));
    float thetaH = PI - beta;
    float theta;
    if (coords.y < 0.5) {
        float c = 1.0 - 2.0 * coords.y;
        theta = thetaH * (1.0 - c * c);
    } else {
        float c = 2.0 * coords.y - 1.0;
        theta = thetaH + beta * c * c;
    }
    float cosAzimuth = 1.0 - 2.0 * coords.x * coords.x;
    float sinAzimuth = sqrt(max(1.0 - cosAzimuth * cosAzimuth, 0.0));
    vec3 local = vec3(sin(theta) * cosAzimuth, sin(theta) * sinAzimuth, cos(theta));
    return skyViewFrame(sunDir) * local;
}

// The sky's radiance toward dir (unit), per unit E, without the sun's disc.
vec3 skyViewRadiance(vec3 dir) {
    vec2 size = vec2(textureSize(u_skyViewLut, 0));
    return texture(u_skyViewLut, unitToTexel(skyViewLutCoords(dir, sunDirection()), size)).rgb;
}

// The sun's disc toward dir (unit), per unit E: 0 outside u_sunAngularRadius [deg].
vec3 sunDisc(vec3 dir) {
    vec3 sunDir = sunDirection();
    float radius = radians(u_sunAngularRadius);
    float angle = 2.0 * asin(min(0.5 * length(dir - sunDir), 1.0));  // no acos cancellation near 0
    if (angle >= radius) return vec3(0.0);
    float x = angle / radius;
    vec3 limb = pow(vec3(sqrt(1.0 - x * x)), LIMB_DARKENING_EXPONENT);
    float s = sin(0.5 * radius);
    float solidAngle = 4.0 * PI * s * s;
    return transmittanceToSun(u_cameraPosition, sunDir) * limb * (1.0 + 0.5 * LIMB_DARKENING_EXPONENT) / solidAngle;
}
