"""playground compare's measures against numpy, the light_sources switch that isolates its terms,
the truth's restart on a change, and the CLI's --truth / --out FILE.npy."""

import numpy as np
import pytest

from playground import cli
from playground.truth.compare import BLOCK, errors, luminance, truth_key

from helpers.render import fast_values, renderer


def test_errors_are_block_mean_luminance_over_cloud_blocks():
    rng = np.random.default_rng(1)
    truth = rng.uniform(0.5, 1.5, (32, 48, 3)).astype(np.float32)
    real = truth * 1.1
    real[:16, :16] = truth[:16, :16] * 0.5  # one block darker by half
    cloud = np.array([[True, True, True], [True, True, False]])
    row = errors("t", real, truth, cloud)
    # Independent: the block means by loops.
    y_rt, y_tr = luminance(real), luminance(truth)
    d, t = [], []
    for by in range(2):
        for bx in range(3):
            if cloud[by, bx]:
                t.append(y_tr[by * BLOCK:(by + 1) * BLOCK, bx * BLOCK:(bx + 1) * BLOCK].mean())
                d.append(y_rt[by * BLOCK:(by + 1) * BLOCK, bx * BLOCK:(bx + 1) * BLOCK].mean() - t[-1])
    d, t = np.array(d), np.array(t)
    assert row.rmse == pytest.approx(np.sqrt(np.mean(d ** 2)) / t.mean(), rel=1e-5)
    assert row.bias == pytest.approx(d.mean() / t.mean(), rel=1e-5)
    assert row.worst_block == pytest.approx(0.5, rel=1e-4)
    # The block left out (False) would add a 10 % block: with it counted (the nearest wrong code,
    # every block counted) the bias is -0.0016 instead of -0.0204.
    assert row.bias == pytest.approx(-0.0204, abs=0.002)


def test_light_sources_split_the_real_time_image_into_sun_and_sky():
    r = renderer()

    def term(view, sources):
        r.render_converged(fast_values(view=view, light_sources=sources), (32, 18))
        return r.read_float("resolved")[..., :3]

    both, sun, sky = (term("ambient", s) for s in ("sun-and-sky", "sun", "sky"))
    assert both.max() > 0 and sun.max() > 0 and sky.max() > 0
    # Light adds up: the two switches' terms sum to the term with both lights (float32 rounding).
    # With the sky's share left on under "sun" (the nearest wrong code) the sum is 1.98x both.
    np.testing.assert_allclose(sun + sky, both, rtol=1e-4, atol=1e-6)
    assert np.abs(term("single", "sky")).max() == 0.0


def test_truth_restarts_when_a_parameter_changes():
    r = renderer()
    truth = r.pass_named("truth")
    values = fast_values(render_mode="path-traced")
    for k in range(3):
        r.render(values, (16, 9), frame=k)
    assert truth.samples == 3
    np.testing.assert_array_equal(r.read_float("resolved")[..., 3] >= 0, True)
    r.render(fast_values(render_mode="path-traced", coverage=0.3), (16, 9), frame=3)
    assert truth.samples == 1  # kept at 4 by a tracer that ignored the change
    r.render(fast_values(render_mode="path-traced", coverage=0.3, exposure=2.0), (16, 9), frame=4)
    assert truth.samples == 2  # exposure is the present pass's alone


def test_the_light_march_leaves_the_truth_and_its_cache_alone():
    """The tracer's shadow rays cross the whole layer: the real-time light march's settings change
    neither its image (bit for bit) nor its sums (the samples go on) nor compare's cache key, so a
    measurement of them reuses one truth. Planted: light_steps left out of NOT_TRACED, the samples
    restart at 1 (kept: 2) and the key changes."""
    r = renderer()
    truth = r.pass_named("truth")
    values = fast_values(render_mode="path-traced", light_beyond_march=False)
    march = dict(light_steps=32, light_march_length=20000.0, light_detail_steps=32, light_beyond_march=True)
    r.render(values, (16, 9), frame=0)
    first = r.read_float("resolved").copy()
    r.render({**values, **march}, (16, 9), frame=1)
    assert truth.samples == 2
    r.render({**values, "coverage": 0.3}, (16, 9), frame=2)  # a traced change: the sums restart
    r.render({**values, **march}, (16, 9), frame=0)
    assert truth.samples == 1
    np.testing.assert_array_equal(r.read_float("resolved"), first)
    assert truth_key(r, values, (16, 9), 4) == truth_key(r, {**values, **march}, (16, 9), 4)


def test_render_truth_writes_linear_radiance_npy(tmp_path):
    out = tmp_path / "t.npy"
    assert cli.main(["render", "--truth", "--spp", "2", "--size", "16x9", "--set", "base_noise_size=32",
                     "detail_noise_size=16", "weather_size=64", "--out", str(out)]) == 0
    a = np.load(out)
    assert a.shape == (9, 16, 3) and a.dtype == np.float32
    assert np.isfinite(a).all() and a.max() > 1.0  # linear: the sun's disc and sky exceed 1 untouched
    assert cli.main(["render", "--spp", "0", "--out", str(out)]) == 2


def test_truth_noise_is_half_the_rmse_of_its_two_halves():
    rng = np.random.default_rng(2)
    h0 = rng.uniform(0.5, 1.5, (32, 32, 3)).astype(np.float32)
    h1 = h0 * rng.uniform(0.8, 1.2, (32, 32, 1)).astype(np.float32)
    truth = 0.5 * (h0 + h1)
    cloud = np.ones((2, 2), bool)
    row = errors("t", truth, truth, cloud, (h0, h1))
    # Independent: the block means by loops; the mean of two halves has half their difference's
    # spread. Without the factor 1/2 (the nearest wrong code) the noise doubles.
    y0, y1, yt = luminance(h0), luminance(h1), luminance(truth)
    d = [y0[i:i + BLOCK, j:j + BLOCK].mean() - y1[i:i + BLOCK, j:j + BLOCK].mean() for i in (0, 16) for j in (0, 16)]
    m = np.mean([yt[i:i + BLOCK, j:j + BLOCK].mean() for i in (0, 16) for j in (0, 16)])
    assert row.noise == pytest.approx(0.5 * np.sqrt(np.mean(np.square(d))) / m, rel=1e-5)
    assert row.rmse == 0.0
    # Per pixel, over the pixels with cloud (here the left half): the same statistic without the block means,
    # by loops (0.060 here, the blocks 0.0037). Planted: the block noise reported for it fails.
    pixels = np.zeros((32, 32), bool)
    pixels[:, :16] = True
    row = errors("t", truth, truth, cloud, (h0, h1), cloud_pixels=pixels)
    dp = [y0[i, j] - y1[i, j] for i in range(32) for j in range(16)]
    mp = np.mean([0.5 * (y0[i, j] + y1[i, j]) for i in range(32) for j in range(16)])
    assert row.pixel_noise == pytest.approx(0.5 * np.sqrt(np.mean(np.square(dp))) / mp, rel=1e-5)
    assert row.pixel_noise > 3 * row.noise


def test_converged_march_changes_only_the_march():
    from playground import schema
    from playground.truth.compare import CONVERGED_MARCH, march_values
    from playground.errors import PlaygroundError

    values = schema.defaults()
    converged = march_values(values, "converged")
    changed = {k for k in values if converged[k] != values[k]}
    assert changed <= {p.name for p in schema.PARAMS if p.group == "march"}
    assert converged["step_growth"] == 0.0 and converged["light_steps"] == 32
    assert march_values(values, "as-set") == values
    schema.check(converged, "converged")  # every override within the schema's bounds
    with pytest.raises(PlaygroundError, match="--march"):
        march_values(values, "fast")
    assert set(CONVERGED_MARCH) <= set(values)


def test_cloud_light_view_is_the_sum_of_the_terms_before_the_air():
    # view = cloud-light (the bench's measure against the truth) is the clouds' light with no air in
    # front: the sum of the separately rendered terms compare adds up (single, octaves and diffuse
    # sunlight, sky ambient), each of which leaves the air out.
    from playground.truth.compare import real_time_terms

    r = renderer()
    values = fast_values()
    terms = real_time_terms(r, values, (32, 18))
    r.render_converged({**values, "view": "cloud-light"}, (32, 18))
    light = r.read_float("resolved")
    assert terms["final"].max() > 0.05
    np.testing.assert_allclose(light[..., :3], terms["final"], rtol=1e-3, atol=1e-5)
    np.testing.assert_allclose(light[..., 3], terms["alpha"], atol=1e-6)
    # The final view is the same light after the air (with the atmosphere): 4 % off here, where
    # the sum above agrees to float rounding; cloud-light with the air applied fails the first check
    # (1.14 relative off).
    r.render_converged(values, (32, 18))
    final = r.read_float("resolved")[..., :3]
    assert np.abs(final - terms["final"]).max() > 20 * np.abs(light[..., :3] - terms["final"]).max()
