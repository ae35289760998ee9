"""``playground figures``: the numbers behind the figures against numpy, and the command itself.

The data functions (playground/teach/figures/data.py) need no matplotlib: the phase functions,
the octaves, the integration, the height gradients and the erosion are checked against
numpy's formulas (tests/glsl/test_phase.py's for the phase functions), the Mie curve by its
normalisation and its g against miepython's own. The command test makes every figure at
the quick sizes, and is skipped where matplotlib is not installed.
"""

from __future__ import annotations

import importlib.util
import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from PIL import Image

from playground import cli
from playground.errors import PlaygroundError
from playground.teach.figures import FIGURES, NAMES, options, selected
from playground.teach.figures import data
from playground.teach.figures.mie import asymmetry, sphere_integral

from helpers.phase import draine, f32, hg, jde_from_parameters, jde_parameters
from helpers.model import trapezoid

#: A ladder as ``playground bench --json`` writes it (numbers of no run: the figure only draws them).
BENCH_ROWS = [
    {"rung": "reference", "step_size": 9.0, "ms": 2000.0, "speedup": 1.0, "psnr_db": None},
    {"rung": "early-exit", "step_size": 9.0, "ms": 1000.0, "speedup": 2.0, "psnr_db": 50.5},
    {"rung": "quarter-resolution", "step_size": 120.0, "ms": 4.0, "speedup": 500.0, "psnr_db": 38.25},
]


@pytest.fixture
def bench_json(tmp_path):
    path = tmp_path / "bench.json"
    path.write_text(json.dumps(BENCH_ROWS))
    return path


@pytest.fixture(scope="module")
def values():
    return options(quick=True).values


# --- the numbers ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def phase():
    return data.phase_functions((5.0,))


def test_phase_curves_are_the_formulas(ctx, phase):
    """JdE, HG and Draine through the GLSL are the float64 formulas on the figure's grid to 1e-4.

    Measured: 8.3e-6 relative at worst (JdE's forward peak), HG 2.7e-7, Draine 3.1e-7. JdE evaluated
    at twice the diameter: 4.8; HG given -g: 1162. (Half the diameter goes unseen at 5 um: the
    shader clamps d to the fit's 5..50 um.)
    """
    mu = f32(np.cos(phase["theta"]))
    c = phase["curves"][5.0]
    g = f32(c["g"])
    assert_allclose(c["jendersie_deon"], jde_from_parameters(mu, *jde_parameters(f32(5.0))), rtol=1e-4, atol=0)
    assert_allclose(c["hg"], hg(mu, g), rtol=1e-4, atol=0)
    assert_allclose(c["draine"], draine(mu, g, 1.0), rtol=1e-4, atol=0)


def test_phase_curves_integrate_to_one_and_mie_has_miepythons_g(ctx, phase):
    """On the figure's grid each curve integrates to 1 within 1e-4, and the Mie curve's mean cosine
    (numpy) is miepython's sigma_sca-weighted g within 1e-4.

    Measured: integrals within 1.7e-6 of 1; g 0.826347 against miepython's 0.826348. The Mie
    curve reversed in angle: g = -0.826.
    """
    theta, c = phase["theta"], phase["curves"][5.0]
    for name in ("mie", "jendersie_deon", "hg", "draine"):
        assert sphere_integral(c[name], theta) == pytest.approx(1.0, abs=1e-4), name
    assert asymmetry(c["mie"], theta) == pytest.approx(c["g_miepython"], abs=1e-4)
    assert 0.80 < c["g_miepython"] < 0.85  # 5 um droplets in the visible


def jde_scaled(mu, d, s):
    """cloudPhase for Jendersie-d'Eon: both lobes' g scaled by s (Wrenninge's c^i)."""
    g_hg, g_d, alpha, w = jde_parameters(f32(d))
    return (1 - w) * hg(mu, f32(g_hg) * s) + w * draine(mu, f32(g_d) * s, alpha)


def test_octaves_are_wrenninges_terms(ctx, values):
    """Octave i is b^i p_JdE(cos theta; c^i g) exp(-a^i tau) in numpy, and the total their sum, to 2e-5.

    Measured: 1.3e-6 relative at worst. (a, b, c) passed as (b, a, c): 0.70; the per-octave
    curves drawn as the running sums (octaves 0..i): 21.
    """
    d = data.octave_contributions(values)
    a, b, c = (f32(x) for x in d["abc"])
    assert d["octaves"] == values["ms_octaves"] == 4 and d["phase_function"] == "jendersie-deon"
    tau = f32(d["tau"])
    for angle in d["angles_deg"]:
        mu = f32(math.cos(math.radians(angle)))
        want = [b ** i * jde_scaled(mu, values["droplet_diameter"], c ** i) * np.exp(-(a ** i) * tau)
                for i in range(d["octaves"])]
        for i, (got, w) in enumerate(zip(d["per_octave"][angle], want)):
            assert_allclose(got, w, rtol=2e-5, atol=0, err_msg=f"theta {angle}, octave {i}")
        assert_allclose(d["total"][angle], np.sum(want, axis=0), rtol=2e-5, atol=0)


def test_step_convergence_is_the_discrete_sums_and_their_orders(ctx):
    """The march's radiance is numpy's float64 midpoint sum, naive and Hillaire's, to 1e-5; the
    naive error falls at first order, Hillaire's at second.

    Measured: 1.5e-6 relative at worst; orders 1.00 and 1.08 (naive), 2.01 and 2.08 (Hillaire).
    The naive step of integration.glsl adding T S dx with T at the end of the step: 0.53 off.
    """
    d = data.step_convergence()
    for tau in d["depths"]:
        for n, got_naive, got_hillaire in zip(d["steps"], d["radiance"][(tau, "naive")], d["radiance"][(tau, "hillaire")]):
            u = (np.arange(n) + 0.5) / n
            sigma_dx = tau * 3 * u * u / n  # optical depth of each step
            before = np.exp(-np.concatenate([[0.0], np.cumsum(sigma_dx)[:-1]]))  # transmittance at each step's start
            assert got_naive == pytest.approx(np.sum(before * sigma_dx), rel=1e-5)
            assert got_hillaire == pytest.approx(-np.expm1(-np.sum(sigma_dx)), rel=1e-5)
        assert d["order"][(tau, "naive")] == pytest.approx(1.0, abs=0.15)
        assert d["order"][(tau, "hillaire")] == pytest.approx(2.0, abs=0.15)


def test_height_gradients_and_erosion_are_the_formulas(ctx, values):
    """heightGradient and the erosion curves against numpy's smoothsteps and saturate/remap, to 1e-6.

    Measured: 9e-8 (gradients) and 4e-8 (erosion) at worst. erodeByProfile as saturate(N - dp): 0.6 off.
    """
    h = data.height_gradients(values)
    for t in h["types"]:
        want = (1 - t) * trapezoid(values["stratus_gradient"], f32(h["h"])) + t * trapezoid(values["cumulus_gradient"], f32(h["h"]))
        assert_allclose(h["gradient"][t], want, atol=1e-6)
    e = data.erosion_curves(values)
    n = f32(e["base"])
    for dp, got in e["by_profile"].items():
        assert_allclose(got, np.clip(n - (1 - dp), 0, 1), atol=1e-6)
    base = np.clip(n - (1 - e["detail_profile"]), 0, 1)
    for detail, got in e["by_detail"].items():
        low = e["erosion"] * detail
        assert_allclose(got, np.clip((base - low) / (1 - low), 0, 1) * e["density_multiplier"], atol=1e-6)


def test_the_seam_ratio_sees_a_seam():
    """A periodic pattern tiled 2x2 scores about 1 (measured 1.00), a ramp tiled 2x2 (a seam) far above
    (21). The seam looked for one row and column off: the ramp scores 0.68."""
    u = (np.arange(32) + 0.5) / 32
    periodic = np.sin(2 * np.pi * (u[:, None] + 2 * u[None, :]))
    ramp = u[:, None] + u[None, :]
    assert data._seam_ratio(np.tile(periodic, (2, 2))) < 1.2
    assert data._seam_ratio(np.tile(ramp, (2, 2))) > 5


def test_the_noise_tiles_in_the_shader(ctx, values):
    """baseShape and detailErosion over 2x2 tiles: the four tiles are the same picture, and the step
    across the seams is an ordinary step.

    Measured at the quick sizes: the tiles differ by 0 (to 1e-5 allowed); seam ratios 0.93 (base)
    and 1.16 (detail). The textures sampled with CLAMP_TO_EDGE instead of REPEAT: the tiles
    differ by 0.22 (base).
    """
    d = data.noise_slices(values)
    n = values["base_noise_size"] * 2
    assert d["base"].shape == (2 * n, 2 * n)
    for name in ("base", "detail"):
        image = d[name]
        half = image.shape[0] // 2
        first = image[:half, :half]
        for tile in (image[:half, half:], image[half:, :half], image[half:, half:]):
            assert_allclose(tile, first, atol=1e-5, err_msg=name)
        assert d[f"{name}_seam_ratio"] < 1.5, name
        assert image.std() > 0.02, f"{name}: a flat slice shows no seam either"


def test_blue_noise_spectrum_is_blue_and_white_is_flat():
    """White noise's power is its variance 1/12 in every bin on average (measured 0.081); blue noise's
    lowest quarter of the frequencies holds under a tenth of white noise's there (measured 0.0002;
    white noise in place of the blue: 1)."""
    d = data.noise_spectra(32)
    assert np.mean(d["white_power"]) == pytest.approx(1 / 12, rel=0.15)
    low = d["blue_freq"] <= 4
    assert d["blue_power"][low].mean() < 0.1 * d["white_power"][low].mean()


def test_ladder_reads_the_bench_json(bench_json):
    d = data.ladder(bench_json)
    assert d["rungs"] == tuple(r["rung"] for r in BENCH_ROWS)
    assert_allclose(d["ms"], [r["ms"] for r in BENCH_ROWS])
    assert math.isnan(d["psnr_db"][0]) and d["psnr_db"][2] == 38.25


@pytest.mark.parametrize("text, message", [
    ("[{\"rung\": \"a\",\n \"ms\": }]", "line 2"),
    ("{}", "non-empty list"),
    ("[{\"rung\": \"a\", \"ms\": 1, \"speedup\": 1, \"step_size\": 9, \"psnr_db\": \"x\"}]", "rung 1: key 'psnr_db'"),
    ("[{\"rung\": \"a\", \"speedup\": 1, \"step_size\": 9}]", "rung 1: key 'ms'"),
    ("[{\"rung\": \"a\", \"ms\": 0, \"speedup\": 1, \"step_size\": 9}]", "above 0"),
    ("[{\"ms\": 1}]", "'rung' name"),
])
def test_ladder_refuses_a_bad_bench_json_naming_the_file_and_key(tmp_path, text, message):
    path = tmp_path / "bench.json"
    path.write_text(text)
    with pytest.raises(PlaygroundError, match=message) as info:
        data.ladder(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


# --- the command ---------------------------------------------------------------------------

def test_without_a_bench_json_the_ladder_is_skipped_in_one_line(tmp_path):
    said = []
    chosen = selected(None, options(bench=tmp_path / "none.json"), said.append)
    assert [f.name for f in chosen] == [n for n in NAMES if n != "ladder"]
    assert len(said) == 1 and "none.json" in said[0] and "playground bench" in said[0]
    # asked for by name, it is an error naming the file
    assert cli.main(["figures", "--only", "ladder", "--bench", str(tmp_path / "none.json"),
                     "--out", str(tmp_path / "f")]) == 2


def test_unknown_figure_is_refused(tmp_path, capsys):
    assert cli.main(["figures", "--only", "phases", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "--only phases" in err and "phase" in err and len(err.splitlines()) == 1


def test_missing_matplotlib_is_one_line_naming_the_install(monkeypatch, tmp_path, capsys):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "matplotlib" else real(name, *a))
    assert cli.main(["figures", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "matplotlib" in err and "pip install" in err and "[figures]" in err
    assert not any(tmp_path.iterdir())


def test_the_command_writes_every_figure(ctx, tmp_path, bench_json, capsys):
    """Every figure of the registry as a PNG with something drawn in it, at the quick sizes.

    Planted: the ladder skipped even with a bench JSON given: fails on ladder.png.
    """
    pytest.importorskip("matplotlib")
    out = tmp_path / "figures"
    assert cli.main(["figures", "--quick", "--out", str(out), "--bench", str(bench_json)]) == 0
    printed = capsys.readouterr().out
    for figure in FIGURES:
        path = out / f"{figure.name}.png"
        assert f"wrote {path}" in printed
        image = np.asarray(Image.open(path).convert("L"), np.float64)
        assert image.shape[0] > 200 and image.shape[1] > 300, figure.name
        assert (image < 128).mean() > 0.005, f"{figure.name}: hardly anything dark (axes, text, curves) drawn"
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.png" for n in NAMES)
