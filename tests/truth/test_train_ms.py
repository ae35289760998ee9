"""playground train-ms's fit (playground/truth/train_ms.py) on scenes made up from a known table: it finds
the table back, and judges held-out scenes by compare's measure."""

from __future__ import annotations

import numpy as np
import pytest

from playground.render import ms_table
from playground.truth import train_ms

SHAPE = (2, 2, 3, 4)  # a small table: the fit's algebra does not depend on the size


def made_up_scenes(table: np.ndarray, count: int = 24, blocks: int = 30, seed: int = 7):
    """Scenes whose truth's sunlight is S + sum_k w_k B_k exactly, with independent halves around it."""
    rng = np.random.default_rng(seed)
    scenes = []
    for j in range(count):
        basis = rng.uniform(0.0, 1.0, (blocks, table.size)) * rng.uniform(0.2, 5.0)  # scenes of any brightness
        fixed, sky = rng.uniform(0.0, 0.5, blocks), rng.uniform(0.0, 0.3, blocks)
        sun = fixed + basis @ table.ravel()
        final = sun + sky
        noise = rng.normal(0.0, 0.01, blocks) * final
        scenes.append(train_ms.SceneData(f"s{j}", "held-out" if j % 4 == 0 else "training", basis, fixed, sky,
                                         octaves=0.5 * basis.sum(axis=1) / table.size, truth_sun=sun, truth_final=final,
                                         halves_final=(final + noise, final - noise)))
    return scenes


def test_the_fit_finds_a_known_table_back():
    grid = np.meshgrid(*(np.linspace(0.0, 1.0, n) for n in SHAPE), indexing="ij")
    table = 0.3 * np.exp(-2.0 * grid[3]) * (0.5 + grid[0]) * (1.0 + 0.5 * grid[1]) * (1.0 - 0.4 * grid[2])
    scenes = made_up_scenes(table)
    found, report = train_ms.train(scenes, shape=SHAPE, lambdas=(1e-9, 1e-3))
    assert report["lambda"] == 1e-9  # the exact data need no smoothing: cross-validation says so
    np.testing.assert_allclose(found, table, atol=1e-4 * table.max())
    held = report["held-out"]
    assert held["table"]["scenes"] == 6 and held["table"]["worst"] < 1e-4
    # Against it, the made-up "octaves" are off by tens of per cent; and the truth's noise is its halves'.
    assert held["wrenninge"]["mean"] > 0.1
    assert abs(held["table"]["truth_noise"] - 0.01 * 0.8) < 0.004


def test_each_scene_weighs_alike_whatever_its_brightness():
    """The objective is each scene's error relative to its truth's mean, so a thousand times dimmer scenes
    count as much as bright ones. With the rows left unweighed (the nearest wrong code) the bright scenes
    decide the table alone and the dim ones are off by half."""
    from scipy.optimize import nnls

    table = np.full(SHAPE, 0.2)
    scenes = made_up_scenes(table, count=12, seed=3)
    dim = scenes[::2]
    for s in dim:  # a dim population that wants twice the table
        s.basis, s.fixed, s.sky = s.basis * 1e-3, s.fixed * 1e-3, s.sky * 1e-3
        s.truth_sun = s.fixed + s.basis @ (2 * table.ravel())
        s.truth_final = s.truth_sun + s.sky
        s.halves_final = (s.truth_final, s.truth_final)
    w = train_ms.solve(scenes, SHAPE, 1e-9)
    unweighed, _ = nnls(np.concatenate([s.basis for s in scenes]),
                        np.concatenate([s.truth_sun - s.fixed for s in scenes]))

    def mean_error(group, x):
        return float(np.mean([train_ms.final_error(s, s.basis @ x) for s in group]))

    bright = [s for s in scenes if s not in dim]
    assert mean_error(dim, unweighed) > 0.3  # the wrong code: the dim scenes ignored
    assert mean_error(dim, w) < 0.8 * mean_error(dim, unweighed)
    # and the whole objective, the scenes' squared relative errors, is the least of the two
    assert np.mean([train_ms.final_error(s, s.basis @ w) ** 2 for s in scenes]) < \
        np.mean([train_ms.final_error(s, s.basis @ unweighed) ** 2 for s in scenes])
    assert mean_error(bright, w) > mean_error(bright, unweighed)  # the price: the bright ones give some up


def test_the_scenes_own_weights_are_the_shaders_slices():
    """ray_weights: the (mu_sun, coverage, g) nodes' hat weights, mu_sun the sine of the sun's elevation and g
    the phase function's asymmetry."""
    from playground import schema

    values = schema.override(schema.defaults(), {"sun_elevation": 30.0, "coverage": 0.625, "phase_function": "hg",
                                                 "hg_g": 0.65}, "test")
    w = train_ms.ray_weights(values)
    assert w.shape == ms_table.SHAPE[:3]
    want = np.zeros(ms_table.SHAPE[:3])
    want[1, 1, 1] = 1.0
    np.testing.assert_allclose(w, want, atol=1e-12)
    w = train_ms.ray_weights({**values, "sun_elevation": 90.0, "coverage": 0.1, "hg_g": 0.2})  # clamped to the ends
    np.testing.assert_allclose(w[-1, 0, 0], 1.0)


def test_the_asymmetry_is_the_phase_functions_mean_cosine():
    """playground.phase.asymmetry (the table's g) against the phase function integrated, for each choice."""
    from playground import schema
    from playground.phase import asymmetry, phase_value

    # the forward peaks (Jendersie-d'Eon's g_HG reaches 0.996) need a grid that is fine toward mu = 1
    mu = np.unique(np.concatenate([np.linspace(-1.0, 0.9, 20001), 1.0 - np.geomspace(0.1, 1e-12, 40001), [1.0]]))
    for changes in ({"phase_function": "hg"}, {"phase_function": "two-lobe-hg"}, {"phase_function": "draine"},
                    {"phase_function": "jendersie-deon", "droplet_diameter": 8.0},
                    {"phase_function": "jendersie-deon", "droplet_diameter": 25.0}):
        values = schema.override(schema.defaults(), changes, "test")
        p = phase_value(values, mu)
        mean = np.trapezoid(p * mu, mu) / np.trapezoid(p, mu)
        assert asymmetry(values) == pytest.approx(mean, abs=2e-4), changes
