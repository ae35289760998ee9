"""Phase functions (glsl/lighting/phase.glsl) against float64 numpy references.

Each probe evaluates the shader once per (cosTheta, parameter) pair; the
references are computed in float64 from the same inputs rounded to float32, so
the comparison measures the shader's arithmetic, not the rounding of its inputs.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import simpson

from helpers.phase import draine, f32, hg, jde_from_parameters, jde_parameters

PHASE = ("lighting/phase.glsl",)


def phase(probe, expression: str, **inputs) -> np.ndarray:
    """Evaluate an expression over lighting/phase.glsl, widened to float64."""
    return probe(expression, includes=PHASE, **inputs).astype(np.float64)


# --- numpy references (docs/technique.md, section 2.6) ---------------------------------------

# --- grids ---------------------------------------------------------------------------------

def cos_grid() -> np.ndarray:
    """cosTheta over [-1, 1], dense, plus points piling up on both ends (the peaks)."""
    near = np.geomspace(1e-7, 1e-2, 40)
    return f32(np.concatenate([np.linspace(-1.0, 1.0, 2001), 1.0 - near, -1.0 + near]))


def pairs(mu: np.ndarray, *params: np.ndarray):
    """Every cosTheta with every parameter row: per-pixel arrays for one probe call."""
    rows = np.column_stack(params) if params else np.zeros((1, 0))
    cols = [np.repeat(f32(rows[:, j]), mu.size) for j in range(rows.shape[1])]
    return (np.tile(mu, len(rows)), *cols)


def sphere_theta(n: int = 4001) -> np.ndarray:
    """theta in [0, pi], quadratically dense at both ends, where forward and back peaks sit."""
    t = np.linspace(0.0, 1.0, n)
    return np.pi * t * t * (3.0 - 2.0 * t)


def sphere_integral(p: np.ndarray, theta: np.ndarray) -> float:
    """2 pi * integral of p sin(theta) dtheta: the phase function over the whole sphere."""
    return 2 * np.pi * simpson(p * np.sin(theta), x=theta)


G_VALUES = np.array([-0.99, -0.9, -0.5, -0.3, 0.0, 0.3, 0.5, 0.8, 0.9, 0.99])
DIAMETERS = np.array([5.0, 10.0, 20.0, 35.0, 50.0])


# --- formulas ------------------------------------------------------------------------------

def test_henyey_greenstein_matches_formula(probe):
    mu, g = pairs(cos_grid(), G_VALUES)
    got = phase(probe, "phaseHenyeyGreenstein(mu, g)", mu=mu, g=g)
    for value in f32(G_VALUES):
        m = g == value
        assert_allclose(got[m], hg(mu[m], g[m]), rtol=1e-5, atol=0, err_msg=f"g = {value}")


def test_two_lobe_henyey_greenstein_matches_formula(probe):
    lobes = np.array([(0.8, -0.3, 0.2), (0.99, -0.5, 0.5), (0.5, -0.9, 0.1), (0.3, 0.3, 0.7), (0.9, 0.0, 0.999)])
    mu, gf, gb, w = pairs(cos_grid(), lobes[:, 0], lobes[:, 1], lobes[:, 2])
    got = phase(probe, "phaseTwoLobeHenyeyGreenstein(mu, gf, gb, w)", mu=mu, gf=gf, gb=gb, w=w)
    want = (1 - w) * hg(mu, gf) + w * hg(mu, gb)
    for row in f32(lobes):
        m = (gf == row[0]) & (gb == row[1]) & (w == row[2])
        assert_allclose(got[m], want[m], rtol=1e-5, atol=0, err_msg=f"(gForward, gBack, w) = {tuple(row)}")


def test_draine_matches_formula(probe):
    grid = np.array([(g, a) for g in (-0.5, 0.0, 0.3, 0.5567, 0.9, 0.99) for a in (0.0, 0.5, 1.0, 5.0, 21.9955, 100.0)])
    mu, g, alpha = pairs(cos_grid(), grid[:, 0], grid[:, 1])
    got = phase(probe, "phaseDraine(mu, g, alpha)", mu=mu, g=g, alpha=alpha)
    want = draine(mu, g, alpha)
    for gv, av in f32(grid):
        m = (g == gv) & (alpha == av)
        assert_allclose(got[m], want[m], rtol=1e-5, atol=0, err_msg=f"g = {gv}, alpha = {av}")


def test_jendersie_deon_matches_formula(probe):
    """phaseJendersieDEon is the HG + Draine blend at the parameters the shader computes.

    Given its own float32 parameters the blend matches to 1e-5. End to end, against the
    float64 fit, the forward peak is ill-conditioned: g_HG = 0.998 at 50 um, one float32
    ulp of g is 3e-5 of 1 - g_HG and the peak goes as (1 - g_HG)^-2, so there the bound is
    1e-4 (measured 3.7e-5); the parameters themselves are checked to 1e-5 below.
    """
    mu, d = pairs(cos_grid(), DIAMETERS)
    got = phase(probe, "phaseJendersieDEon(mu, d)", mu=mu, d=d)
    params = phase(probe, "jendersieDEonParameters(d)", d=d)
    blend = jde_from_parameters(mu, *params.T)
    exact = jde_from_parameters(mu, *jde_parameters(d))
    for value in DIAMETERS:
        m = d == value
        assert_allclose(got[m], blend[m], rtol=1e-5, atol=0, err_msg=f"d = {value} um, shader's parameters")
        assert_allclose(got[m], exact[m], rtol=1e-4, atol=0, err_msg=f"d = {value} um, float64 fit")


# --- normalisation -------------------------------------------------------------------------

def _integrals(probe, expression: str, rows: np.ndarray, names: tuple[str, ...]):
    theta = sphere_theta()
    mu, *cols = pairs(np.cos(theta), *rows.T)
    got = phase(probe, expression, mu=mu, **dict(zip(names, cols)))
    return [(tuple(row), sphere_integral(got[k * theta.size:(k + 1) * theta.size], theta))
            for k, row in enumerate(rows)]


def test_henyey_greenstein_integrates_to_one(probe):
    for (g,), total in _integrals(probe, "phaseHenyeyGreenstein(mu, g)", G_VALUES[:, None], ("g",)):
        assert total == pytest.approx(1.0, abs=1e-3), f"g = {g}"


def test_two_lobe_henyey_greenstein_integrates_to_one(probe):
    lobes = np.array([(0.8, -0.3, 0.2), (0.99, -0.5, 0.5), (0.5, -0.99, 0.1), (0.9, 0.0, 0.999)])
    for row, total in _integrals(probe, "phaseTwoLobeHenyeyGreenstein(mu, gf, gb, w)", lobes, ("gf", "gb", "w")):
        assert total == pytest.approx(1.0, abs=1e-3), f"(gForward, gBack, w) = {row}"


def test_draine_integrates_to_one(probe):
    grid = np.array([(g, a) for g in (-0.5, 0.0, 0.5567, 0.9, 0.99) for a in (0.0, 1.0, 21.9955, 100.0)])
    for (g, a), total in _integrals(probe, "phaseDraine(mu, g, alpha)", grid, ("g", "alpha")):
        assert total == pytest.approx(1.0, abs=1e-3), f"g = {g}, alpha = {a}"


def test_jendersie_deon_integrates_to_one(probe):
    """Very peaked (g_HG = 0.995 at 20 um, 0.998 at 50 um): the theta grid is quadratic at 0."""
    diameters = np.array([5.0, 10.0, 20.0, 50.0])
    for (d,), total in _integrals(probe, "phaseJendersieDEon(mu, d)", diameters[:, None], ("d",)):
        assert total == pytest.approx(1.0, abs=1e-3), f"d = {d} um"


# --- the Jendersie-d'Eon fit ---------------------------------------------------------------

def test_jendersie_deon_parameters_match_the_fit(probe):
    """The shader's (g_HG, g_D, alpha, w) against the published fit in float64, over 5..50 um."""
    d = f32(np.linspace(5.0, 50.0, 91))
    got = phase(probe, "jendersieDEonParameters(d)", d=d)
    # Measured: at most 4.2e-7 relative (alpha). A coefficient's last digit dropped: 8.29288 ->
    # 8.2928 moves alpha by 7.6e-6, 0.428934 -> 0.42893 moves g_D by 4.2e-6.
    assert_allclose(got, np.column_stack(jde_parameters(d)), rtol=2e-6, atol=0)


def test_jendersie_deon_parameters_are_clamped_to_the_fit_range(probe):
    """The shader documents a clamp to 5..50 um: outside it, the end values."""
    got = phase(probe, "jendersieDEonParameters(d)", d=np.array([0.0, 2.0, 4.9, 5.0, 50.0, 50.1, 80.0]))
    assert_allclose(got[:3], np.tile(got[3], (3, 1)), rtol=0, atol=0)
    assert_allclose(got[5:], np.tile(got[4], (2, 1)), rtol=0, atol=0)


def test_the_slides_parameters_are_the_fit_at_10um():
    """The talk's slide labels "20" the values (0.9881, 0.5567, 21.9955, 0.4824); the published fit
    gives its alpha, 21.9955 to four decimals, only within 1e-4 of d = 10 um (at 20 um alpha is
    27.11), and there g_HG = 0.98818, which the slide truncates. (Its g_D and w are off by 1.0e-3
    and 4.4e-4 from the fit at any d: a slip on the slide or in its OCR.) This is why the schema's
    droplet_diameter says the slide's values are d = 10 um."""
    g_hg, _, alpha, _ = jde_parameters(np.array([10.0, 20.0, 9.9999, 10.0001]))
    assert round(alpha[0], 4) == 21.9955 and round(alpha[1], 2) == 27.11
    assert round(alpha[2], 4) != 21.9955 and round(alpha[3], 4) != 21.9955
    assert np.floor(g_hg[0] * 1e4) / 1e4 == 0.9881


# --- invariants ----------------------------------------------------------------------------

def test_isotropic_henyey_greenstein_is_one_over_four_pi(probe):
    mu = np.linspace(-1.0, 1.0, 257)
    # g as a uniform: with a literal 0.0 the compiler folds mu away, and the probe
    # cannot bind an input the program no longer has.
    got = phase(probe, "phaseHenyeyGreenstein(mu, g)", mu=mu, g=0.0)
    assert_allclose(got, np.full(mu.size, 1 / (4 * np.pi)), rtol=1e-6, atol=0)


def test_henyey_greenstein_increases_with_cos_theta_for_positive_g(probe):
    gs = np.array([0.1, 0.5, 0.9, 0.99])
    mu, g = pairs(f32(np.linspace(-1.0, 1.0, 2001)), gs)
    got = phase(probe, "phaseHenyeyGreenstein(mu, g)", mu=mu, g=g)
    for k, value in enumerate(gs):
        p = got[k * 2001:(k + 1) * 2001]
        assert np.all(np.diff(p) > 0), f"g = {value}: not increasing in cosTheta"
