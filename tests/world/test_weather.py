"""The simulated weather: its advection conserves water, it is deterministic, clouds form over heated
ground and not over cold water, and the scrubbed clock catches up from cached states."""

from __future__ import annotations

import numpy as np
import pytest

from playground import schema
from playground.render.renderer import Renderer

SIZE = 32


def _values(**changes):
    base = {"weather": "simulated", "weather_size": SIZE, "time_of_day": 6.0, "time_speed": 3600.0,
            "atmosphere": False, "cloud_shadows": False, "taa_frames": 1}
    return schema.override(schema.defaults(), {**base, **changes}, "test")


def _ground(heated: np.ndarray, exchange: int = 255) -> np.ndarray:
    """Cold water everywhere but where ``heated``: dry fields."""
    g = np.zeros((SIZE, SIZE, 4), np.uint8)
    g[...] = (0, 255, exchange, 255)
    g[heated] = (255, 100, exchange, 255)
    return g


@pytest.fixture
def renderer(ctx):
    r = Renderer(ctx)
    yield r
    r.release()


def _simulate(renderer, values, hours, surface=None):
    sim = renderer.pass_named("weather_state")
    sim.surface = surface
    renderer.render(values, (8, 8), time=hours)
    return sim


def test_advection_conserves_the_total_water(renderer):
    # No exchange with the ground: condensation and evaporation only move water between vapour and cloud,
    # and the advection (a wind of 3.37 texels a step, not a whole number) must keep the sum.
    patch = np.zeros((SIZE, SIZE), bool)
    patch[8:20, 4:14] = True
    values = _values(wind_speed=28.0, wind_direction=33.0, coverage_scale=20000.0)
    sim = _simulate(renderer, values, 0.0, _ground(patch, exchange=0))
    start = sim.state()[..., :2].sum(dtype=np.float64)
    sim = _simulate(renderer, values, 5.0, _ground(patch, exchange=0))  # 300 steps
    assert sim.step == 300
    state = sim.state()
    assert state[..., 1].max() > 0.01  # clouds formed and drifted: the test exercises both terms
    # Measured drift 1.8e-8 (float32 sums); the tile's edges clamped instead of periodic lose 7.7 %.
    assert state[..., :2].sum(dtype=np.float64) == pytest.approx(start, rel=1e-4)


def test_clouds_form_over_a_heated_patch_and_not_over_cold_water(renderer):
    patch = np.zeros((SIZE, SIZE), bool)
    patch[10:22, 10:22] = True
    sim = _simulate(renderer, _values(wind_speed=0.0), 7.0, _ground(patch))  # 13:00
    qc = sim.state()[..., 1]
    # Measured: at least 0.26 over the fields, exactly 0 over the water; heating the water as well (the
    # nearest wrong ground) gives the water the fields' 0.26.
    assert qc[patch].min() > 0.05
    assert qc[~patch].max() == 0.0
    coverage = renderer.weather_map()[..., 0]
    assert coverage[patch].min() > 100 and coverage[~patch].max() == 0


def test_cumulus_form_in_the_afternoon_and_decay_in_the_evening(renderer):
    patch = np.zeros((SIZE, SIZE), bool)
    patch[4:28, 4:28] = True
    means = []
    for hours in (1.0, 7.0, 14.0):  # 07:00, 13:00, 20:00
        means.append(_simulate(renderer, _values(wind_speed=0.0), hours, _ground(patch)).state()[patch, 1].mean())
    # Measured 0.005, 0.26, 0.0009: hardly any in the morning, cloud at midday, gone by the evening.
    assert means[0] < 0.01 and means[1] > 0.05 and means[2] < 0.01


def test_the_same_seed_and_time_give_the_same_map_and_another_seed_another(ctx):
    maps = []
    for seed in (3, 3, 4):
        r = Renderer(ctx)
        r.render(_values(noise_seed=seed), (8, 8), time=6.5)
        maps.append(r.weather_map())
        r.release()
    assert maps[0][..., 0].max() > 0  # there is cloud to compare
    np.testing.assert_array_equal(maps[0], maps[1])
    assert np.abs(maps[0].astype(int) - maps[2]).max() > 50


def test_the_clock_catches_up_from_a_cached_hour(renderer):
    values = _values()
    sim = _simulate(renderer, values, 6.0)  # 12:00 from the morning: 360 steps
    first = renderer.weather_map()
    assert sim.steps_run == 360
    _simulate(renderer, values, 2.5)  # back to 08:30: from the cached 08:00
    assert sim.steps_run == 360 + 30
    _simulate(renderer, values, 6.0)  # and on to 12:00 again: from 12:00's cached state, no step
    assert sim.steps_run == 390
    np.testing.assert_array_equal(renderer.weather_map(), first)


def test_a_stable_layer_makes_fewer_clouds(renderer):
    patch = np.zeros((SIZE, SIZE), bool)
    patch[4:28, 4:28] = True
    qc = [_simulate(renderer, _values(wind_speed=0.0, lapse_rate=g), 7.0, _ground(patch)).state()[patch, 1].mean()
          for g in (6.0, 3.0)]
    # Measured 0.26 and 0.14: in stable air the thermals need more excess to reach the base (a threshold
    # that ignores the lapse rate gives both 0.26).
    assert qc[1] < 0.7 * qc[0]


# -- painting --------------------------------------------------------------------------------------

def test_painting_changes_exactly_the_texels_under_the_brush():
    from playground.world import paint

    layer = paint.neutral(SIZE)
    out = paint.stroke(layer, "coverage", (5.0, 30.0), 3.0, 0.5)
    # The reference: texel centres (i + 0.5, j + 0.5) within 3 texels of (5, 30) on the periodic tile.
    c = np.arange(SIZE) + 0.5
    dx = np.minimum(np.abs(c - 5.0), SIZE - np.abs(c - 5.0))
    dy = np.minimum(np.abs(c - 30.0), SIZE - np.abs(c - 30.0))
    under = dx[None, :] ** 2 + dy[:, None] ** 2 <= 9.0
    assert under[0].any()  # the brush wraps over the top edge
    changed = (out != layer).any(axis=2)
    np.testing.assert_array_equal(changed, under)  # a brush without the wrap misses the 6 texels of row 0
    assert (out[under, 0] == 128 + 64).all() and (out[..., 1:] == layer[..., 1:]).all()
    erased = paint.stroke(out, "coverage", (5.0, 30.0), 3.0, 0.5, erase=True)
    np.testing.assert_array_equal(erased, layer)


def test_painting_raises_the_map_under_the_brush_in_either_mode(renderer):
    from playground.world import paint

    for mode in ("noise", "simulated"):
        values = _values(weather=mode)
        renderer.set_paint(None)
        renderer.render(values, (8, 8), time=2.0)
        before = renderer.weather_map()
        layer = paint.stroke(paint.neutral(SIZE), "coverage", (16.0, 16.0), 4.0, 0.4)
        renderer.set_paint(layer)
        renderer.render(values, (8, 8), time=2.0)
        after = renderer.weather_map()
        under = (layer[..., :2] != 128).any(axis=2)
        # +0.4 of the range is an offset of round(127 * 0.4) / 127 = 51 / 127 of the coverage, clipped at 1
        # (102.4 levels; an offset decoded as (v - 128) / 255, the nearest wrong scale, gives 51).
        want = np.round(np.minimum(before[..., 0] / 255.0 + 51.0 / 127.0, 1.0) * 255.0)
        # The noise map's texels are 8-bit already: exact. The simulated map adds the paint to its float
        # coverage before the map is quantised: within one level of the quantised one plus the paint.
        slack = 0 if mode == "noise" else 1
        assert np.abs(after[under, 0] - want[under]).max() <= slack
        np.testing.assert_array_equal(after[~under], before[~under])


def test_a_preset_with_a_painted_layer_saves_and_loads_back_identical(tmp_path):
    from playground.world import paint
    from playground import presets

    layer = paint.stroke(paint.neutral(SIZE), "type", (3.0, 7.0), 5.0, 0.7, erase=True)
    values = _values()
    path = presets.save(tmp_path / "painted.toml", values, "a painted map", paint=layer)
    assert (tmp_path / "painted.paint.png").is_file()
    np.testing.assert_array_equal(presets.paint_layer(path, SIZE), layer)
    assert presets.values_for(path) == values


def test_a_broken_painted_layer_is_refused_in_one_line(tmp_path):
    from playground import presets
    from playground.errors import PlaygroundError

    path = presets.save(tmp_path / "broken.toml", _values(), "")
    (tmp_path / "broken.paint.png").write_bytes(b"\x89PNG\r\n\x1a\nnot really")
    with pytest.raises(PlaygroundError, match=r"broken\.paint\.png: not a readable image for the painted layer") as info:
        presets.paint_layer(path, SIZE)
    assert "\n" not in str(info.value)
    with pytest.raises(PlaygroundError, match="painted layer is 32x32; expected 64x64"):
        presets.paint_layer(presets.save(tmp_path / "small.toml", _values(), "", paint=np.full((32, 32, 4), 128, np.uint8)), 64)


@pytest.mark.parametrize("side", [30000, 4096])  # past PIL's own bomb limit, and past the largest weather map only
def test_a_painted_layer_the_size_of_a_bomb_is_refused_before_it_is_decoded(tmp_path, side):
    from helpers.images import png_header_only
    from playground import presets
    from playground.errors import PlaygroundError

    path = presets.save(tmp_path / "bomb.toml", _values(), "")
    (tmp_path / "bomb.paint.png").write_bytes(png_header_only(side, side))
    with pytest.raises(PlaygroundError) as info:
        presets.paint_layer(path, SIZE)
    text = str(info.value)
    assert "\n" not in text and "bomb.paint.png: the painted layer is " in text and "at most 2048x2048 is read" in text
    assert (f"{side}x{side}" in text) or (f"{side * side:,} pixels" in text), text
