"""The optimisation ladder's parameters (glsl/render/clouds.frag, glsl/render/march.glsl,
glsl/render/upsample.glsl): the density split the skipping relies on, and bounds on
how much early exit, skipping and reduced resolution change the image.

Bounds are on the tone-mapped 8-bit image in [0, 1]: RMSE over the frame and the
largest change of one channel of one pixel.
"""

from __future__ import annotations

import numpy as np
import pytest

from playground.bench import ladder as bench
from playground import schema
from playground.bench.ladder import PLAIN_MODEL, rmse
from playground.render.noise import NoiseTextures, bake_arrays, detail_mean, detail_minimum
from playground.render.renderer import Renderer
from playground.render.uniforms import render_size
from playground.probe import context, evaluate

from helpers.render import fast_values

SIZE = (48, 27)


@pytest.fixture(scope="module")
def r():
    renderer = Renderer(context())
    yield renderer
    renderer.release()


def image(r: Renderer, values: dict, size=SIZE, converged: bool = False) -> np.ndarray:
    r.reset_history()
    (r.render_converged if converged else r.render)(values, size)
    return r.read()


# -- The density split: the cheap part first, the detail only where it can matter ----------------

@pytest.fixture(scope="module")
def model():
    values = fast_values()
    ctx = context()
    noise = NoiseTextures.create(ctx, values)
    detail = bake_arrays(ctx, values)["detail"]
    yield values, noise, (detail_minimum(detail), detail_mean(detail))
    noise.release()


def probe_march(expression, model, includes=("render/march.glsl",), values=None, **inputs):
    model_values, noise, (dmin, dmean) = model
    uniforms = {**schema.uniforms(values or model_values), "u_time": 0.0, "u_detailMinimum": dmin,
                "u_detailMean": dmean}
    textures = {"u_baseNoise": noise.base, "u_baseNoiseNearest": noise.base_nearest, "u_detailNoise": noise.detail,
                "u_weatherMap": noise.weather}
    # The one count the light march takes as a define (the switches stay off: the plain model).
    defines = {"LIGHT_DETAIL_STEPS": int((values or model_values)["light_detail_steps"])}
    try:
        return evaluate(expression, includes=list(includes), uniforms=uniforms, textures=textures, defines=defines,
                        **inputs)
    finally:
        context().detect_framebuffer(0).use()  # as conftest's probe fixture does, for the same reason


def layer_points(values, n=4000, seed=5):
    rng = np.random.default_rng(seed)
    return dict(x=rng.uniform(-30000, 30000, n), z=rng.uniform(-30000, 30000, n),
                y=rng.uniform(values["cloud_bottom"] - 200, values["cloud_top"] + 200, n))


def eroded_density(values, base_noise, dp, detail):
    """The documented erosion in numpy: base = saturate(N - (1 - dp)) (0 where dp is 0), then
    saturate(remap(base, e * detail, 1, 0, 1)) * multiplier, remap(x, a, 1, 0, 1) = (x - a) / (1 - a)."""
    base = np.where(dp > 0, np.clip(base_noise - (1.0 - dp), 0.0, 1.0), 0.0)
    a = float(values["erosion"]) * detail.astype(np.float64)
    return np.clip((base - a) / (1.0 - a), 0.0, 1.0) * float(values["density_multiplier"])


def test_the_split_density_is_the_model_density(model):
    """The model's density, the march's split (cheap base, then detail) and the reference's
    density all equal the erosion formula evaluated in numpy on the probed noises and profile."""
    pts = layer_points(model[0])
    p = "vec3(x, y, z)"
    noise = probe_march(f"baseShape({p})", model, **pts)
    dp = probe_march(f"dimensionalProfile({p})", model, **pts)
    detail = probe_march(f"detailErosion({p})", model, **pts)
    want = eroded_density(model[0], noise, dp, detail)
    base = f"baseDensity({p}, dimensionalProfile({p}))"
    assert (want > 0).sum() > 100  # the points do meet cloud
    # Measured: at most 2.2e-8 for each. With erodedBase's "1 - dp" written "dp": 0.88 (0.92 for
    # the reference); erodeByDetail without its remap (saturate(base - e * detail)): 0.093.
    for expression in (f"cloudDensity({p})", f"{base} > 0.0 ? detailedDensity({p}, {base}) : 0.0",
                       f"referenceDensity({p})"):
        got = probe_march(expression, model, **pts)
        np.testing.assert_allclose(got, want, atol=2e-6, rtol=0, err_msg=expression)


def test_the_cheap_density_bounds_the_full_density(model):
    pts = layer_points(model[0], seed=6)
    full = probe_march("cloudDensity(vec3(x, y, z))", model, **pts)
    bound = probe_march("densityBound(baseDensity(vec3(x, y, z), dimensionalProfile(vec3(x, y, z))))", model, **pts)
    assert np.all(bound >= full - 1e-6)
    assert np.mean(bound > 0) < 0.9  # and it is not trivially 1: it does rule space out


@pytest.mark.parametrize("level, read", [(0.0, 0), (0.3, 0), (0.8, 1), (1.2, 1), (1.7, 2), (2.4, 2)])
def test_the_nearest_probe_reads_the_texel_the_filter_centres_on(model, level, read):
    """A long step's probe (NEAREST_PROBE: baseShapeNearest) reads one texel of the level that the
    filtered fetch at mip level `level` reads (the nearest: LINEAR_MIPMAP_NEAREST). At that level's texel
    centres, where the filter weighs that texel alone, the two agree (measured: exactly); at points a third
    of a texel off the centres, the probe still reads the centre's texel. Planted: the sampler's levels
    blended (NEAREST_MIPMAP_LINEAR), 0.02 to 0.05 apart; its texels filtered (LINEAR), up to 0.065."""
    values = model[0]
    side = int(values["base_noise_size"]) >> read
    rng = np.random.default_rng(11)
    cells = rng.integers(0, side, size=(600, 3))
    centres = (cells + 0.5) / side * float(values["base_scale"])
    pts = dict(x=centres[:, 0], y=centres[:, 1], z=centres[:, 2])
    at = "vec3(x, y, z) + windOffset()"
    filtered = probe_march(f"baseShape({at}, {float(read)})", model, **pts)
    nearest = probe_march(f"baseShapeNearest({at}, {level})", model, **pts)
    assert np.ptp(filtered) > 0.2  # the texels differ: a wrong texel shows
    np.testing.assert_allclose(nearest, filtered, atol=1e-6, rtol=0)
    off = centres + rng.uniform(-1.0, 1.0, size=centres.shape) * float(values["base_scale"]) / side / 3.0
    shifted = probe_march(f"baseShapeNearest(vec3(x, y, z) + windOffset(), {level})", model,
                          x=off[:, 0], y=off[:, 1], z=off[:, 2])
    np.testing.assert_allclose(shifted, filtered, atol=1e-6, rtol=0)


def test_the_nearest_probe_reads_each_pixels_own_level(model):
    """Neighbouring pixels probing at different levels each read their own level. Measured: exactly, as at
    one level for all; through texelFetch, whose level llvmpipe takes from the first pixel of each 2x2 quad,
    59 % of the pixels read another level's texel (up to 0.40 apart)."""
    rng = np.random.default_rng(3)
    n = 4096
    pts = {k: rng.uniform(0.0, float(model[0]["base_scale"]), n) for k in ("x", "y", "z")}
    levels = rng.choice([0.0, 1.0, 2.0], n)
    mixed = probe_march("baseShapeNearest(vec3(x, y, z), level)", model, level=levels, **pts)
    alone = np.zeros(n)
    for level in (0.0, 1.0, 2.0):
        at = levels == level
        alone[at] = probe_march(f"baseShapeNearest(vec3(x, y, z), {level})", model, **pts)[at]
    np.testing.assert_array_equal(mixed, alone)


SUN = "normalize(vec3(0.3, 0.8, -0.52))"


def test_the_reference_light_march_is_the_model_light_march(model):
    # With every light step detailed, the optimised light march is the reference's.
    pts = layer_points(model[0], n=6000, seed=7)
    values = schema.override(model[0], {"light_detail_steps": 32}, "test")
    want = probe_march(f"marchOpticalDepth(vec3(x, y, z), {SUN})", model,
                       includes=("render/march.glsl", "lighting/light_march.glsl"), values=values, **pts)
    got = probe_march(f"referenceOpticalDepth(vec3(x, y, z), {SUN})", model, values=values, **pts)
    assert (want > 0).sum() > 100
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)


def test_the_cheap_light_samples_erode_by_the_detail_mean(model):
    # The first light_detail_steps samples read the detail noise, the rest erode by its mean:
    # the march equals that sum, taken here sample by sample in numpy.
    values = schema.override(model[0], {"light_detail_steps": 1}, "test")
    pts = layer_points(values, n=3000, seed=8)
    steps, length = int(values["light_steps"]), float(values["light_march_length"])
    sigma_t = float(values["sigma_s"] + values["sigma_a"])
    sun = np.array([0.3, 0.8, -0.52]) / np.linalg.norm([0.3, 0.8, -0.52])
    ds = length / steps
    want = np.zeros(len(pts["x"]))
    for j in range(steps):
        q = {k: pts[k] + sun[i] * (j + 0.5) * ds for i, k in enumerate("xyz")}
        fn = "cloudDensity" if j == 0 else "cheapCloudDensity"
        want += probe_march(f"{fn}(vec3(x, y, z))", model, values=values, **q) * sigma_t * ds
    got = probe_march(f"marchOpticalDepth(vec3(x, y, z), {SUN})", model,
                      includes=("render/march.glsl", "lighting/light_march.glsl"), values=values, **pts)
    assert (want > 0).sum() > 100
    # (float32 positions near a steep edge of the profile move a few samples by up to 1 %)
    np.testing.assert_allclose(got, want, rtol=2e-2, atol=1e-4)
    detailed = probe_march(f"referenceOpticalDepth(vec3(x, y, z), {SUN})", model, values=values, **pts)
    lit = want > 0
    assert np.mean(np.abs(detailed - want)[lit] > 0.05 * want[lit]) > 0.1  # the cheap samples do differ
    # and a cheap sample is the model's erosion with the mean in place of the detail
    base = probe_march("baseDensity(vec3(x, y, z), dimensionalProfile(vec3(x, y, z)))", model, values=values, **pts)
    cheap = probe_march("cheapCloudDensity(vec3(x, y, z))", model, values=values, **pts)
    e, mean = float(values["erosion"]), model[2][1]
    expected = np.clip((base - e * mean) / (1.0 - e * mean), 0.0, 1.0) * float(values["density_multiplier"])
    np.testing.assert_allclose(cheap, np.where(base > 0, expected, 0.0), atol=2e-6)


def test_the_detail_mean_is_the_mean_the_shader_samples(model):
    # Trilinear samples at random points average to the volume's mean FBM.
    rng = np.random.default_rng(9)
    pts = {k: rng.uniform(-50000, 50000, 20000) for k in "xyz"}
    sampled = probe_march("detailErosion(vec3(x, y, z))", model, **pts)
    assert abs(sampled.mean() - model[2][1]) < 0.01
    assert 0.05 < model[2][1] < 0.95


def test_the_variable_step_grows_with_distance(model):
    values = model[0]
    t = np.array([0.0, 1000.0, 30000.0, 60000.0])
    got = probe_march("stepLength(t)", model, t=t)
    np.testing.assert_allclose(got, np.maximum(values["step_size"], values["step_growth"] * t), rtol=1e-6)


# -- Early exit and skipping change the image by less than a stated bound -----------------------

#: Short fixed steps and no temporal window, so that only the rung under test differs; the talk's
#: lighting (no atmosphere, no cloud shadows), so that the bounds measure the clouds alone; full detail
#: at every distance (lod off), as the reference reads it; the talk's model (bench.PLAIN_MODEL: the
#: added terms neutral), on which the bounds were measured (with the default domes and billows the
#: skip at 0.05 moves the image by 0.0031 RMSE: the billowed detail leaves more thin cloud to skip).
PLAIN = dict(step_size=60.0, max_steps=2000, max_distance=30000.0, taa_frames=1, blue_noise=False,
             step_growth=0.0, early_exit_transmittance=0.0, skip_empty=False, skip_density=0.0,
             light_detail_steps=32, atmosphere=False, cloud_shadows=False, space_skipping=False,
             light_volume=False, **PLAIN_MODEL)


def change(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    return rmse(a, b), float(np.abs(a.astype(int) - b.astype(int)).max()) / 255.0


@pytest.mark.parametrize("threshold, bound_rmse, bound_max", [(0.01, 0.002, 4 / 255), (0.05, 0.005, 12 / 255)])
def test_early_exit_changes_the_image_by_less_than_a_bound(r, threshold, bound_rmse, bound_max):
    """Stopping at transmittance T_exit leaves out at most T_exit of what lies behind:
    with 0.01 the image moves by under 0.2 % RMSE and 4 levels of 255 anywhere."""
    full = image(r, fast_values(**PLAIN))
    early = image(r, fast_values(**{**PLAIN, "early_exit_transmittance": threshold}))
    e_rmse, e_max = change(early, full)
    assert 0 < e_rmse < bound_rmse and e_max <= bound_max, (e_rmse, e_max)


@pytest.mark.parametrize("changes, bound_rmse, bound_max", [
    ({"empty_step_factor": 1.0}, 1e-9, 0.0),               # exact: the cheap density bounds the full one
    ({"empty_step_factor": 2.0}, 0.002, 4 / 255),
    ({"empty_step_factor": 4.0}, 0.005, 12 / 255),
    ({"empty_step_factor": 2.0, "skip_density": 0.05}, 0.002, 8 / 255),
    # cheap light samples beyond the first (of light_steps 3): the light's transmittance only
    ({"empty_step_factor": 1.0, "light_detail_steps": 1}, 0.003, 12 / 255),
    ({"empty_step_factor": 1.0, "light_detail_steps": 0}, 0.008, 24 / 255),
])
def test_skipping_low_density_changes_the_image_by_less_than_a_bound(r, changes, bound_rmse, bound_max):
    """Against the reference march (full density and lighting at every step)."""
    full = image(r, fast_values(**PLAIN))
    skipped = image(r, fast_values(**{**PLAIN, "skip_empty": True, **changes}))
    e_rmse, e_max = change(skipped, full)
    assert e_rmse <= bound_rmse and e_max <= bound_max, (e_rmse, e_max)


def test_the_march_lights_its_samples_alike_in_stretches_of_any_length(r):
    """The march lights its lit samples after each stretch of at most LIT_SAMPLES (8) of them, and a
    stretch that fills goes on in the next: with stretches of one sample, every lit sample after the
    first a stretch resumed, the clouds target is the default's."""
    from playground.render.passes import default_passes

    values = fast_values()  # variable steps, capped in far cloud by the last sample's bound, which resuming keeps
    image(r, values)
    stretches_of_8 = r.read_float("clouds")
    passes = default_passes()
    next(p for p in passes if p.name == "clouds").defines = lambda v: {"LIT_SAMPLES": 1}
    one = Renderer(context(), passes=passes)
    try:
        image(one, values)
        stretches_of_1 = one.read_float("clouds")
    finally:
        one.release()
    lit = stretches_of_8[..., 3] < 0.99
    assert lit.mean() > 0.2  # a quarter of the view is cloud
    np.testing.assert_allclose(stretches_of_1, stretches_of_8, rtol=1e-5, atol=1e-6)
    # Measured: equal. With a full stretch ending its span (resume never set, the nearest wrong code:
    # the next stretch starts a span, its long step and bound anew) 8 % of the cloud's texels differ,
    # by up to 0.34 in transmittance.


def test_the_reference_rung_reaches_the_end_of_every_ray(r):
    """The bench's view limits: more steps than that change nothing."""
    values = fast_values(max_distance=5000.0)
    distance, steps = bench.view_limits(values)
    assert steps * bench.REFERENCE_STEP >= distance
    reference = {**bench.REFERENCE, "max_distance": distance, "max_steps": steps}
    a = image(r, schema.override(values, reference, "test"), size=(24, 14))
    b = image(r, schema.override(values, {**reference, "max_steps": steps + 300}, "test"), size=(24, 14))
    np.testing.assert_array_equal(a, b)
    # The default preset's 80 km is capped to what 8192 steps of 9 m reach.
    distance, steps = bench.view_limits(schema.defaults())
    assert steps <= 8192 and steps * bench.REFERENCE_STEP >= distance >= 70000.0


# -- Render scale: exact sizes, and edges kept ------------------------------------------------------

@pytest.mark.parametrize("scale, clouds", [("full", (65, 37)), ("half", (33, 19)), ("quarter", (17, 10))])
def test_render_scale_renders_the_clouds_at_the_right_size(r, scale, clouds):
    values = fast_values(render_scale=scale, max_steps=32)
    assert render_size(values, (65, 37)) == clouds
    out = image(r, values, size=(65, 37))
    assert out.shape == (37, 65, 3)
    assert r.read_float("clouds").shape == (clouds[1], clouds[0], 4)
    assert r.read_float("resolved").shape == (clouds[1], clouds[0], 4)


def _luminance_gradient(img: np.ndarray) -> np.ndarray:
    gy, gx = np.gradient(img.astype(np.float64).mean(axis=2) / 255.0)
    return np.hypot(gx, gy)


@pytest.fixture(scope="module")
def edges(r):
    """The full-resolution converged frame and its cloud edges (steep transmittance)."""
    values = fast_values(step_size=150.0, max_steps=400, max_distance=30000.0)
    full = image(r, values, size=(96, 54), converged=True)
    gy, gx = np.gradient(r.read_float("resolved")[..., 3])
    edge = np.hypot(gx, gy) > 0.15
    assert edge.sum() > 300
    return values, full, edge


@pytest.mark.parametrize("scale, bound_mae, bound_sharpness", [("half", 0.025, 0.7), ("quarter", 0.035, 0.42)])
def test_reduced_resolution_keeps_cloud_edges(r, edges, scale, bound_mae, bound_sharpness):
    """On the full-resolution frame's cloud edges: the upsampled frame is within a mean
    absolute error of bound_mae of it, and its edges keep at least bound_sharpness of
    its steepness, more than bilinear upsampling keeps."""
    values, full, edge = edges
    sharpness = {}
    for filt in ("bilinear", "edge-aware"):
        up = image(r, schema.override(values, {"render_scale": scale, "upsample_filter": filt}, "test"),
                   size=(96, 54), converged=True)
        mae = np.abs(up.astype(np.float64) - full).mean(axis=2)[edge].mean() / 255.0
        sharpness[filt] = _luminance_gradient(up)[edge].mean() / _luminance_gradient(full)[edge].mean()
        if filt == "edge-aware":
            assert mae <= bound_mae, mae
    assert sharpness["edge-aware"] >= bound_sharpness, sharpness
    assert sharpness["edge-aware"] > sharpness["bilinear"] + 0.05, sharpness


@pytest.mark.parametrize("scale, upsample_filter", [("quarter", "edge-aware"), ("half", "edge-aware"),
                                                     ("quarter", "catmull-rom")])
def test_the_separable_upsample_is_the_one_pass_upsample(scale, upsample_filter):
    """The rows pass and the present pass's four fetches along y (render/upsample.glsl's
    catmullRomSumFromRows) give the one-pass Catmull-Rom sum of 16 texels, but for float rounding:
    measured 2.2e-7 of the image's largest radiance (quarter, edge-aware). Planted: the rows pass
    reading one row up (int(gl_FragCoord.y) + 1): 0.41; the weights along y reversed: 0.45."""
    from playground.render.still import render_radiance

    values = fast_values(render_scale=scale, upsample_filter=upsample_filter, max_distance=30000.0, max_steps=400,
                         step_size=150.0)
    one_pass = Renderer(context())
    one_pass.pass_named("upsample_rows").enabled = lambda v: False
    separable = Renderer(context())
    try:
        a = render_radiance(one_pass, values, (64, 36), spp=1)
        b = render_radiance(separable, values, (64, 36), spp=1)
        assert "upsample_rows" in separable._last.textures and "upsample_rows" not in one_pass._last.textures
    finally:
        one_pass.release()
        separable.release()
    assert a.max() > 0.1
    assert float(np.abs(a - b).max()) <= 1e-5 * float(a.max())
