// Figure support: one ray into a cloud whose density rises along it, marched with the
// library's integrateStep (lighting/integration.glsl), for the step-convergence figure.
//
// Over a ray of length len the density is rho(x) = 3 (x / len)^2, with extinction
// sigmaT = tau / len at density 1, so the ray's whole optical depth is tau. The source
// is the extinction times a single-scattering albedo of 1 under unit light,
// S(x) = sigmaT rho(x), so the exact in-scattered radiance is 1 - exp(-tau). Each step
// samples the density at its midpoint, as the renderer's sub-segment centres do.
// (A symmetric bump such as sin^2 would not do: the midpoint rule integrates it exactly.)

#include "lighting/integration.glsl"

// The radiance gathered by `steps` equal steps; hillaire > 0.5 selects Hillaire's step.
float marchRisingCloud(float tau, float len, float steps, float hillaire) {
    int n = int(steps + 0.5);
    float dx = len / float(n);
    float sigmaT = tau / len;
    vec4 state = vec4(0.0, 0.0, 0.0, 1.0);
    for (int i = 0; i < n; ++i) {
        float u = (float(i) + 0.5) / float(n);
        float extinction = sigmaT * 3.0 * u * u;
        state = integrateStep(state, vec3(extinction), extinction, dx, hillaire > 0.5);
    }
    return state.r;
}
