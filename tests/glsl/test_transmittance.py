"""Transmittance and step integration (lighting/transmittance.glsl, lighting/integration.glsl).

The march tests push a camera ray through a homogeneous slab with
``tests/fixtures/glsl/slab_march.glsl``, which loops the library's ``integrateStep``.
For a slab of extinction sigma = sigma_t rho, length L and constant source S
(per metre), the exact answers are T = exp(-sigma L) and
L_scat = S / sigma (1 - exp(-sigma L)).
"""

from __future__ import annotations


import numpy as np
import pytest
from numpy.testing import assert_allclose

from helpers import FIXTURES

TESTS_GLSL = FIXTURES / "glsl"
SOURCE = 0.75
COLOURS = np.array([1.0, 0.5, 0.25])  # the slab shader's source colour, times SOURCE


def f32(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def march(probe, sigma_t, rho, length, steps, hillaire: bool) -> np.ndarray:
    """vec4(L rgb, T) after marching each (sigma_t, rho, length, steps) row; float64."""
    return probe("marchSlab(sigmaT, rho, source, len, steps, hillaire)",
                 includes=["slab_march.glsl"], include_dirs=[TESTS_GLSL],
                 sigmaT=sigma_t, rho=rho, source=SOURCE, len=length, steps=steps,
                 hillaire=1.0 if hillaire else 0.0).astype(np.float64)


def slab_radiance(sigma_t, rho, length) -> np.ndarray:
    """Exact in-scattered radiance of the slab, per colour channel: (n, 3)."""
    sigma = f32(sigma_t) * f32(rho)  # the shader multiplies the float32 inputs
    return (SOURCE / sigma * -np.expm1(-sigma * f32(length)))[:, None] * COLOURS


def cases(slabs, steps):
    """Every slab (sigma_t, rho, L) with every step count, as per-pixel columns."""
    rows = np.array([(*s, n) for s in slabs for n in steps], dtype=np.float64)
    return tuple(rows[:, j] for j in range(4))


# optical depths 0.025 to 10; at 1, 3 and 100 steps none has a per-step depth in 1e-3..3e-3 (see test_hillaire_is_exact_for_thin_steps)
SLABS = [(0.05, 1.0, 20.0), (0.02, 0.499, 100.0), (0.1, 0.8, 100.0), (0.04, 0.25, 9.0),
         (1.0, 1.0, 10.0), (0.001, 0.5, 50.0)]


# --- Beer-Lambert and optical depth --------------------------------------------------------

def test_beer_lambert_matches_exp(probe):
    """1e-6 up to tau = 10; beyond it llvmpipe's exp drifts by ~tau * 2^-24 (GLSL allows
    3 + 2|x| ulp), to 1.07e-6 at tau = 20, so the bound there is 2e-6."""
    tau = f32(np.linspace(0.0, 20.0, 20001))
    got = probe("beerLambert(tau)", includes=["lighting/transmittance.glsl"], tau=tau).astype(np.float64)
    want = np.exp(-tau)
    assert_allclose(got[tau <= 10], want[tau <= 10], rtol=1e-6, atol=0)
    assert_allclose(got, want, rtol=2e-6, atol=0)


def test_beer_lambert_decreases_with_optical_depth(probe):
    tau = np.linspace(0.0, 20.0, 4001)  # steps of 0.005: far above float32 resolution
    got = probe("beerLambert(tau)", includes=["lighting/transmittance.glsl"], tau=tau)
    assert got[0] == 1.0
    assert np.all(np.diff(got) < 0)


def test_optical_depth_is_extinction_times_density_times_length(probe):
    rng = np.random.default_rng(7)
    sigma_t, rho, length = f32(rng.uniform(0.0, 0.2, 500)), f32(rng.uniform(0.0, 1.0, 500)), f32(rng.uniform(0.0, 500.0, 500))
    got = probe("opticalDepth(sigmaT, rho, len)", includes=["lighting/transmittance.glsl"],
                sigmaT=sigma_t, rho=rho, len=length)
    assert_allclose(got, sigma_t * rho * length, rtol=1e-6, atol=0)


# --- the slab march ------------------------------------------------------------------------

@pytest.mark.parametrize("hillaire", [False, True], ids=["naive", "hillaire"])
def test_march_transmittance_is_beer_lambert(probe, hillaire):
    """Both steps multiply T by exp(-sigma dx): after n steps, exp(-sigma L) to 1e-5.
    (Each step's exp rounding repeats n times, so the error grows with n: 6e-6 at 100.)"""
    sigma_t, rho, length, steps = cases(SLABS, [1, 3, 10, 100])
    got = march(probe, sigma_t, rho, length, steps, hillaire)
    assert_allclose(got[:, 3], np.exp(-f32(sigma_t) * f32(rho) * f32(length)), rtol=1e-5, atol=0)


def test_hillaire_is_exact_for_a_homogeneous_slab(probe):
    """At 1, 3 and 100 steps, every slab, every channel: relative error < 1e-5."""
    sigma_t, rho, length, steps = cases(SLABS, [1, 3, 100])
    got = march(probe, sigma_t, rho, length, steps, hillaire=True)
    assert_allclose(got[:, :3], slab_radiance(sigma_t, rho, length), rtol=1e-5, atol=0)


def test_hillaire_is_exact_for_thin_steps(probe):
    """Per-step optical depth 1e-3 .. 3e-3 (e.g. 100 steps through tau = 0.1 .. 0.3)."""
    per_step = f32(np.geomspace(1.0e-3, 3.0e-3, 12))
    sigma_t = f32(per_step * 100 / 10.0)
    got = march(probe, sigma_t, 1.0, 10.0, 100.0, hillaire=True)
    assert_allclose(got[:, :3], slab_radiance(sigma_t, np.ones(12), np.full(12, 10.0)), rtol=1e-5, atol=0)


def test_naive_sum_is_a_left_riemann_sum(probe):
    """The naive step adds T S dx with T at the start of the step: S dx sum_k exp(-k sigma dx)."""
    sigma_t, rho, length, steps = cases(SLABS, [1, 3, 10, 100])
    got = march(probe, sigma_t, rho, length, steps, hillaire=False)
    sigma, dx = f32(sigma_t) * f32(rho), f32(length) / steps
    riemann = SOURCE * dx * -np.expm1(-sigma * f32(length)) / -np.expm1(-sigma * dx)
    assert_allclose(got[:, :3], riemann[:, None] * COLOURS, rtol=1e-5, atol=0)


def test_naive_sum_converges_to_first_order(probe):
    """Error against the exact slab ~ sigma dx / 2: a log-log fit over 4 .. 512 steps has slope -1."""
    slabs = [(0.02, 1.0, 100.0), (0.1, 0.8, 25.0), (0.04, 0.25, 90.0)]
    counts = 2 ** np.arange(2, 10)
    sigma_t, rho, length, steps = cases(slabs, counts)
    got = march(probe, sigma_t, rho, length, steps, hillaire=False)
    error = np.abs(got[:, 0] / slab_radiance(sigma_t, rho, length)[:, 0] - 1)
    for k, slab in enumerate(slabs):
        e = error[k * counts.size:(k + 1) * counts.size]
        assert np.all(np.diff(e) < 0), f"slab {slab}: error does not shrink with the step"
        slope = np.polyfit(np.log(counts), np.log(e), 1)[0]
        assert slope == pytest.approx(-1.0, abs=0.05), f"slab {slab}: order {-slope:.3f}"


def test_naive_sum_overshoots_with_long_steps(probe):
    """1 to 4 steps through optical depth 1 to 10: the naive sum is off by more than 10%."""
    slabs = [(0.05, 1.0, 20.0), (0.1, 0.8, 100.0), (1.0, 1.0, 10.0)]
    sigma_t, rho, length, steps = cases(slabs, [1, 2, 3, 4])
    got = march(probe, sigma_t, rho, length, steps, hillaire=False)
    exact = slab_radiance(sigma_t, rho, length)
    assert np.all(got[:, :3] / exact - 1 > 0.10)


# --- where a step's light is found ------------------------------------------------------------

@pytest.mark.parametrize("sigma_t, dt", [(0.05, 300.0), (0.01, 300.0), (0.2, 50.0), (1e-7, 100.0)])
def test_hillaires_step_finds_its_light_by_the_steps_own_transmittance(probe, sigma_t, dt):
    """lightPoint over a window of N stratified fractions f = (k + 1/2) / N: the points' mean and mean
    square are those of the exponential truncated to the step, the transmittance-weighted distribution
    (analytic: E[s] = 1/sigma - dt e^(-x) / (1 - e^(-x)), x = sigma dt, E[s^2] by parts), within 1e-3
    of dt; a thin step's point is f dt; the naive sum's always f dt. Measured worst 1.1e-5 of dt (mean),
    7.9e-5 (root mean square).
    Planted: the point at f dt for Hillaire's step too -> its mean 150 against 20.0 m (sigma 0.05)."""
    n = 2000
    f = (np.arange(n) + 0.5) / n
    got = probe("lightPoint(0.0, dt, sigmaT, f, true)", includes=["lighting/integration.glsl"],
                dt=np.full(n, dt), sigmaT=np.full(n, sigma_t), f=f).astype(np.float64)
    x = sigma_t * dt
    if x < 1e-3:
        assert_allclose(got, f * dt, rtol=0, atol=1e-3 * dt)
    else:
        z = -np.expm1(-x)  # 1 - e^(-x)
        mean = 1.0 / sigma_t - dt * np.exp(-x) / z
        square = (2.0 / sigma_t ** 2 - np.exp(-x) * (dt ** 2 + 2 * dt / sigma_t + 2.0 / sigma_t ** 2)) / z
        assert abs(got.mean() - mean) < 1e-3 * dt, (got.mean(), mean)
        assert abs(np.sqrt((got ** 2).mean()) - np.sqrt(square)) < 1e-3 * dt
    naive = probe("lightPoint(0.0, dt, sigmaT, f, false)", includes=["lighting/integration.glsl"],
                  dt=np.full(n, dt), sigmaT=np.full(n, sigma_t), f=f).astype(np.float64)
    assert_allclose(naive, f * dt, rtol=1e-6, atol=1e-4)
