"""ms_model = table: the shader's table (lighting/ms_table.glsl's msTable) against its numpy
evaluation (playground/render/ms_table.py), for a random table and for the committed model; and the
premise of playground train-ms, that the clouds pass's light with a table is the sum of its basis
functions' renders weighed by the table's values."""

from __future__ import annotations

import numpy as np
import pytest

from playground import GLSL_ROOT
from playground.render import ms_table
from playground.truth.compare import luminance

from helpers.render import fast_values, renderer


def inputs(n: int = 400, seed: int = 3):
    """Optical depths over the axes' whole range (0 to 500, log-spaced, the ends among them), the sun's
    height, the coverage and g over theirs and past them (clamped)."""
    rng = np.random.default_rng(seed)
    ends = np.array([[0.0, 0.0, 500.0, 0.0], [0.0, 500.0, 0.0, 0.0]])
    taus = [np.concatenate([e, np.exp(rng.uniform(np.log(0.01), np.log(500.0), n - 4))]) for e in ends]
    mu = np.concatenate([[0.0, 1.0, 0.5, 0.25], rng.uniform(-0.1, 1.0, n - 4)])
    coverage = np.concatenate([[0.25, 1.0, 0.1, 0.625], rng.uniform(0.0, 1.0, n - 4)])
    g = np.concatenate([[0.3, 1.0, 0.0, 0.65], rng.uniform(0.0, 1.0, n - 4)])
    return tuple(x.astype(np.float32) for x in (*taus, mu, coverage, g))


def shader_table(probe, ctx, table: np.ndarray, tau_sun, tau_below, mu, coverage, g) -> np.ndarray:
    tex = ms_table.texture(ctx, table)
    try:
        return probe("msTable(msTableSlices(mu, coverage, g), tauSun, tauBelow).r", includes=["lighting/ms_table.glsl"],
                     textures={"u_msTable": tex}, defines=ms_table.table_defines(), tauSun=tau_sun,
                     tauBelow=tau_below, mu=mu, coverage=coverage, g=g).astype(np.float64)
    finally:
        tex.release()


def test_the_shaders_table_is_the_numpy_one(probe, ctx):
    rng = np.random.default_rng(5)
    table = rng.uniform(0.0, 1.0, ms_table.SHAPE).astype(np.float32)
    args = inputs()
    got = shader_table(probe, ctx, table, *args)
    want = ms_table.evaluate(table, *args)
    # llvmpipe filters in float: 1e-6 at most here. A GPU's filter weighs with 8 bits (1/256 of a node's step).
    np.testing.assert_allclose(got, want, atol=5e-3)
    # The nearest wrong code, the table read with the depth below for the sun's: far off.
    tau_sun, tau_below, *rest = args
    swapped = ms_table.evaluate(table, tau_below, tau_sun, *rest)
    assert np.mean(np.abs(got - swapped)) > 0.05


def test_the_committed_table_in_the_shader_is_its_numpy_evaluation(probe, ctx):
    table = ms_table.Table.read(GLSL_ROOT / ms_table.TABLE_FILE)
    assert table.values.shape == ms_table.SHAPE and (table.values >= 0).all()
    assert table.manifest["held-out"]["scenes"] >= 40  # its figures are in its manifest (docs/truth.md)
    args = inputs(seed=4)
    got = shader_table(probe, ctx, table.values, *args)
    want = ms_table.evaluate(table.values, *args)
    span = float(table.values.max())
    np.testing.assert_allclose(got, want, atol=5e-3 * span)
    tau_sun, tau_below, *rest = args
    swapped = ms_table.evaluate(table.values, tau_below, tau_sun, *rest)
    assert np.mean(np.abs(got - swapped)) > 0.02 * span


def test_the_tables_light_is_the_sum_of_its_basis_renders(tmp_path, capsys):
    """What train-ms fits: the model's light with table W is sum_k W_k B_k, B_k the render of node k alone."""
    from playground.truth.compare import CONVERGED_MARCH
    from playground.truth.train_ms import BASIS_FRAMES, scene_features

    values = fast_values(ms_model="table", sun_elevation=20.0)
    size = (16, 9)
    features = scene_features(renderer(), values, size)
    rng = np.random.default_rng(2)
    table = rng.uniform(0.0, 0.5, ms_table.SHAPE).astype(np.float32)
    # The model's own path: the table read from a file of its own, times the sunlight's colour.
    path = tmp_path / "ms_table.json"
    path.write_bytes(ms_table.Table(table, {}).write_json())
    r = renderer()
    r.set_ms_table_file(path)
    view = {**values, **CONVERGED_MARCH, "view": "multiple", "light_sources": "sun", "taa_frames": BASIS_FRAMES}
    try:
        r.render_converged(view, size)
        whole = luminance(r.read_float("resolved"))
        # A broken save of the table (a hand edit, a half-written file) keeps the last good one, in one line.
        path.write_text('{"shape": [3, 3, 3, 4, 8], "values": [')
        r.render_converged(view, size)
        np.testing.assert_array_equal(luminance(r.read_float("resolved")), whole)
        assert "ms_table.json: not a multiple-scattering table" in capsys.readouterr().err
    finally:
        r.set_ms_table_file(None)
    from playground.truth.train_ms import ray_weights

    depths = np.tensordot(ray_weights(values), table, axes=3)  # the scene's blend of the layers: (below, sun)
    summed = np.tensordot(depths.ravel(), features["basis"], axes=1)
    assert whole.max() > 0
    np.testing.assert_allclose(summed, whole, rtol=1e-3, atol=1e-4 * whole.max())
    # Each node's image is its own: with the sun's axis read backwards (the nearest wrong bookkeeping)
    # the sum is off by far more.
    flipped = np.tensordot(depths[:, ::-1].ravel(), features["basis"], axes=1)
    assert np.abs(flipped - whole).mean() > 0.05 * whole.mean()


def test_a_broken_table_file_names_the_file(tmp_path):
    from playground.errors import PlaygroundError

    bad = tmp_path / "ms_table.json"
    bad.write_text('{"shape": [3, 3, 3, 4, 8], "values": [1, 2]}')
    with pytest.raises(PlaygroundError, match="ms_table.json: not a multiple-scattering table"):
        ms_table.Table.read(bad)
