"""The baked noise textures: tiling, value ranges, the equalised coverage channel, and the disk cache."""

import numpy as np
import pytest

from playground.render import noise
from playground import schema
from playground.probe import context

from helpers.render import FAST


@pytest.fixture()
def small(monkeypatch, tmp_path):
    monkeypatch.setenv("CLOUD_PLAYGROUND_CACHE", str(tmp_path))
    return schema.override(schema.defaults(), {k: v for k, v in FAST.items() if k.endswith("size")}, "test")


def wrap_step(volume, axis):
    """Mean |difference| across the wrap-around seam and between ordinary neighbours, along an axis."""
    v = volume.astype(float)
    seam = np.abs(np.take(v, 0, axis) - np.take(v, -1, axis)).mean()
    inner = np.abs(np.diff(v, axis=axis)).mean()
    return seam, inner


def test_textures_tile_seamlessly(small):
    arrays = noise.bake_arrays(context(), small)
    for name in ("base", "detail"):
        vol = arrays[name]
        assert vol.shape == (small[f"{name}_noise_size"],) * 3 + (4,)
        for axis in range(3):
            seam, inner = wrap_step(vol[..., 0], axis)
            assert seam < 1.6 * inner, (name, axis, seam, inner)  # no seam: the wrap is like any neighbour step
    seam, inner = wrap_step(arrays["weather"][..., 1], 0)
    assert seam < 1.6 * inner


def test_value_ranges_and_the_equalised_coverage(small):
    arrays = noise.bake_arrays(context(), small)
    base = arrays["base"].reshape(-1, 4) / 255.0
    assert base.std(axis=0).min() > 0.05  # all four channels carry noise
    coverage = arrays["weather"][..., 0].ravel() / 255.0
    # Equalised: the share of texels above 1 - c is c.
    for c in (0.1, 0.3, 0.5, 0.7, 0.9):
        assert abs(np.mean(coverage > 1 - c) - c) < 0.02


def test_bakes_are_cached_by_their_parameters(small, monkeypatch, tmp_path):
    first = noise.bake_arrays(context(), small)
    files = sorted(p.name for p in tmp_path.iterdir())
    assert len(files) == 4  # base, detail, weather, curl

    def refuse(*args, **kwargs):
        raise AssertionError("baked again although cached")

    monkeypatch.setattr(noise, "_bake_volume", refuse)
    monkeypatch.setattr(noise, "_run_pass", refuse)
    again = noise.bake_arrays(context(), small)
    for key in first:
        np.testing.assert_array_equal(first[key], again[key])
    # A different seed is a different entry (and is baked).
    with pytest.raises(AssertionError, match="baked again"):
        noise.bake_arrays(context(), schema.override(small, {"noise_seed": 7}, "test"))
