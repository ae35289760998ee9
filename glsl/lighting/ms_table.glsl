// ms_model = table (lighting/multiple_scattering.glsl holds the other models of the higher orders).
// Its constants, MS_TABLE_*, are the clouds pass's defines from playground/render/ms_table.py.
//
// ms_model = table: the light scattered more than once at a sample, per unit of the sunlight that
// reaches the layer (E T_atm) and of sigma_s rho, read from a table fitted to the path-traced truth
// over a distribution of scenes (playground train-ms; docs/truth.md, "A table of the higher orders"):
//
//   sigma_s L_ms(x, -v) = sigma_s rho E M(tau_sun, tau_below; mu_sun, coverage, g),
//
// tau_sun the optical depth toward the sun (the light march's), tau_below the cloud's optical depth
// on the same line past the sample, out of the layer's far side (the cloud shadow map's): light
// scattered many times diffuses through the cloud on both sides of a sample, as in a slab's diffusion
// profile. mu_sun (the sine of the sun's elevation: the flux a layer takes in per unit area), the global
// coverage (how much cloud around sends light on to the sample's) and g (the phase function's asymmetry,
// u_msPhaseAsymmetry: how deep along the sun its forward peak carries the light) are the same along a ray,
// so each ray blends the eight tables of the nodes around them once (msTableSlices). Each depth axis is
// mapped onto [0, 1] by x = tau / (tau + K) and its nodes lie at the texel centres, so the texture's
// bilinear filter is the fit's basis of hat functions; the tables of the scene-wide nodes are the
// texture's layers. The constants (MS_TABLE_*) and the same table in numpy come from
// playground/render/ms_table.py. The table's red channel is M; with MS_TABLE_BASIS (the fit's renders)
// each channel is one basis function, the same in every layer.
uniform sampler3D u_msTable;
uniform float u_msPhaseAsymmetry;

// The eight layers around (mu_sun, coverage, g) and their weights, once a ray.
struct MsTableSlices {
    vec4 layerA, layerB;  // the layers' z coordinates
    vec4 weightA, weightB;
};

float msTableNode(float x, float n, out float f) {
    float u = clamp(x, 0.0, 1.0) * (n - 1.0);
    float i = min(floor(u), n - 2.0);
    f = u - i;
    return i;
}

MsTableSlices msTableSlices(float muSun, float coverage, float g) {
    float fm, fc, fg;
    float im = msTableNode(muSun, float(MS_TABLE_MU_NODES), fm);
    float ic = msTableNode((coverage - MS_TABLE_COVERAGE_MIN) / (1.0 - MS_TABLE_COVERAGE_MIN),
                           float(MS_TABLE_COVERAGE_NODES), fc);
    float ig = msTableNode((g - MS_TABLE_G_MIN) / (1.0 - MS_TABLE_G_MIN), float(MS_TABLE_G_NODES), fg);
    float nc = float(MS_TABLE_COVERAGE_NODES), ng = float(MS_TABLE_G_NODES);
    float layers = float(MS_TABLE_MU_NODES) * nc * ng;
    float z = (im * nc + ic) * ng + ig;
    // the corners (mu, coverage, g) in the order 000, 001, 010, 011 | 100, 101, 110, 111
    vec4 corner = vec4(0.0, 1.0, ng, ng + 1.0);
    vec4 wcg = vec4((1.0 - fc) * (1.0 - fg), (1.0 - fc) * fg, fc * (1.0 - fg), fc * fg);
    return MsTableSlices((z + corner + 0.5) / layers, (z + nc * ng + corner + 0.5) / layers,
                         (1.0 - fm) * wcg, fm * wcg);
}

vec3 msTable(MsTableSlices slices, float tauSun, float tauBelow) {
    vec2 tau = max(vec2(tauSun, tauBelow), 0.0);
    vec2 x = tau / (tau + vec2(MS_TABLE_SUN_SCALE, MS_TABLE_BELOW_SCALE));
    vec2 n = vec2(textureSize(u_msTable, 0).xy);
    vec2 xy = (x * (n - 1.0) + 0.5) / n;
    vec3 m = vec3(0.0);
    for (int k = 0; k < 4; ++k) {
        m += slices.weightA[k] * texture(u_msTable, vec3(xy, slices.layerA[k])).rgb
           + slices.weightB[k] * texture(u_msTable, vec3(xy, slices.layerB[k])).rgb;
    }
    return m;
}
