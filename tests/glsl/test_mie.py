"""Jendersie-d'Eon's approximate Mie phase function against Mie theory (miepython).

The reference (playground/teach/figures/mie.py, which the phase-function figure draws too)
is a cloud of water droplets, refractive index 1.333 with a trace of absorption, averaged over a size distribution and over the visible spectrum: a
Hansen gamma distribution of radii with effective radius d/2 and effective
variance 0.1 (a typical cloud spread), 32 radii, and 10 wavelengths from 400 to
700 nm with equal weight. Each (radius, wavelength) contributes its differential
scattering cross-section, so the sizes are weighted by n(r) sigma_sca(r); the sum
is then normalised to integrate to 1 over the sphere.

miepython supplies the Mie coefficients a_n, b_n and the efficiencies; the
amplitude sums S1, S2 are one matrix product over all angles and sizes, checked
here against miepython.i_unpolarized.

The approximation is smooth: it has neither the rainbow (~140 deg) nor the glory
(180 deg), so away from the diffraction peak the comparison is in log space,
where those features are its largest errors.
"""

from __future__ import annotations

import miepython
import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from playground.teach.figures.mie import COMPARE_FROM_DEG, WATER, MieCloud, mie_cloud, sphere_integral, unpolarized_intensity

PHASE = ("lighting/phase.glsl",)
FORWARD_PEAK_DEG = 5.0


def energy_within(p: np.ndarray, theta: np.ndarray, degrees: float) -> float:
    """Fraction of the scattered energy at angles below ``degrees``."""
    cumulative = cumulative_trapezoid(2 * np.pi * p * np.sin(theta), theta, initial=0.0)
    return float(np.interp(np.radians(degrees), theta, cumulative) / cumulative[-1])


@pytest.fixture(scope="module")
def clouds() -> dict[float, MieCloud]:
    return {d: mie_cloud(d) for d in (10.0, 20.0)}


def log_error(p: np.ndarray, reference: np.ndarray) -> tuple[float, float]:
    """RMS and maximum of |log10(p / reference)| (the grid is uniform in theta)."""
    e = np.log10(p / reference)
    return float(np.sqrt(np.mean(e * e))), float(np.max(np.abs(e)))


def jde(probe, cloud: MieCloud, theta: np.ndarray) -> np.ndarray:
    return probe("phaseJendersieDEon(mu, d)", includes=PHASE, mu=np.cos(theta), d=cloud.diameter_um).astype(np.float64)


def hg(probe, theta: np.ndarray, g: float) -> np.ndarray:
    return probe("phaseHenyeyGreenstein(mu, g)", includes=PHASE, mu=np.cos(theta), g=g).astype(np.float64)


# --- the reference itself ------------------------------------------------------------------

def test_vectorised_amplitudes_match_miepython():
    """The matrix-product S1, S2 reproduce miepython.i_unpolarized (normalised to 1)."""
    x = np.array([2 * np.pi * 5.0 / 0.55, 2 * np.pi * 12.3 / 0.43])
    mu = np.cos(np.radians(np.linspace(0.0, 180.0, 37)))
    ours = unpolarized_intensity(WATER, x, mu)
    _, qsca, _, _ = miepython.efficiencies_mx(np.full(x.size, WATER), x)
    for j, xj in enumerate(x):
        theirs = miepython.i_unpolarized(WATER, xj, mu, norm="one")
        np.testing.assert_allclose(ours[:, j] / (np.pi * xj ** 2 * qsca[j]), theirs, rtol=1e-7, err_msg=f"x = {xj}")


@pytest.mark.parametrize("d", [10.0, 20.0])
def test_mie_reference_is_normalised_and_resolved(clouds, d):
    """The angle grid resolves every size's peak: each integrates to pi x^2 Q_sca, and g agrees."""
    cloud = clouds[d]
    assert cloud.closure < 1e-5
    assert sphere_integral(cloud.p, cloud.theta) == pytest.approx(1.0, abs=1e-12)
    assert cloud.g == pytest.approx(cloud.g_efficiencies, abs=1e-5)
    assert 0.84 < cloud.g < 0.88  # cloud droplets in the visible


# --- Jendersie-d'Eon against it --------------------------------------------------------------

def jde_formula(theta: np.ndarray, d: float) -> np.ndarray:
    """The published Jendersie-d'Eon phase function in float64 (tests/glsl/test_phase.py's numpy formulas),
    at cos(theta) rounded to float32 as the probe passes it (the forward peak is steep in it)."""
    from helpers.phase import f32, jde_from_parameters, jde_parameters

    return jde_from_parameters(f32(np.cos(theta)), *jde_parameters(f32(d)))


@pytest.mark.parametrize("d", [10.0, 20.0])
def test_the_shader_is_the_published_formula_on_the_mie_grids(probe, clouds, d):
    """On both grids the comparisons below use, the shader is the float64 formula to 1e-4."""
    cloud = clouds[d]
    for theta in (cloud.theta, cloud.theta_cmp):
        # Measured: 1.3e-5 (10 um) and 1.1e-5 (20 um) relative, at the forward peak. A Draine lobe
        # without its (1 + alpha cos^2) factor: 0.95 and 0.96.
        np.testing.assert_allclose(jde(probe, cloud, theta), jde_formula(theta, d), rtol=1e-4, atol=0)


@pytest.mark.parametrize("d", [10.0, 20.0])
def test_jendersie_deon_follows_mie_away_from_the_diffraction_peak(probe, clouds, d):
    """Over 15..180 deg, the RMS of |log10(p_JdE / p_Mie)| is under 0.2 (a factor ~1.6).

    The largest errors are at the glory, 180 deg, which the smooth fit leaves out (factors
    4.4 and 4.6), then the rainbow near 140 deg (0.38 and 0.53) and the side-scattering
    minimum near 80 deg (0.31 and 0.30). The shader is held to the formula above; this
    holds the formula to Mie.
    """
    cloud = clouds[d]
    rms, worst = log_error(jde_formula(cloud.theta_cmp, d), cloud.p_cmp)
    print(f"d = {d:g} um: JdE vs Mie over {COMPARE_FROM_DEG:g}..180 deg: RMS log10 {rms:.3f}, max {worst:.3f}")
    # Measured with this reference: RMS 0.169 (10 um), 0.175 (20 um); max 0.64, 0.67.
    # (Doubling the radii or the wavelengths moves the RMS by < 0.004, the max by < 0.05.)
    # The Draine lobe with alpha = 0 (an HG lobe): RMS 0.44 and 0.49, max 0.89 and 0.96.
    assert rms < 0.2
    assert worst < 0.75


@pytest.mark.parametrize("d", [10.0, 20.0])
def test_jendersie_deon_puts_as_much_energy_in_the_forward_peak(probe, clouds, d):
    """Energy below 5 deg: Mie 0.446 vs JdE 0.463 at 10 um, 0.482 vs 0.487 at 20 um (within 0.03)."""
    cloud = clouds[d]
    mie = energy_within(cloud.p, cloud.theta, FORWARD_PEAK_DEG)
    approx = energy_within(jde(probe, cloud, cloud.theta), cloud.theta, FORWARD_PEAK_DEG)
    print(f"d = {d:g} um: energy below {FORWARD_PEAK_DEG:g} deg: Mie {mie:.3f}, JdE {approx:.3f}")
    assert 0.4 < mie < 0.55  # the diffraction peak carries about half the scattered energy
    assert approx == pytest.approx(mie, abs=0.03)


@pytest.mark.parametrize("d", [10.0, 20.0])
def test_henyey_greenstein_with_the_mie_g_fits_worse(probe, clouds, d):
    """Plain HG with Mie's g (0.849 at 10 um, 0.863 at 20 um): RMS log10 error 0.414 and 0.433,
    max 1.20 and 1.21, and only 0.13 and 0.15 of the energy below 5 deg (Mie: 0.45, 0.48):
    the reason for the blend.
    """
    cloud = clouds[d]
    rms_jde, worst_jde = log_error(jde(probe, cloud, cloud.theta_cmp), cloud.p_cmp)
    rms_hg, worst_hg = log_error(hg(probe, cloud.theta_cmp, cloud.g), cloud.p_cmp)
    forward_hg = energy_within(hg(probe, cloud.theta, cloud.g), cloud.theta, FORWARD_PEAK_DEG)
    forward_mie = energy_within(cloud.p, cloud.theta, FORWARD_PEAK_DEG)
    print(f"d = {d:g} um: HG(g = {cloud.g:.4f}) vs Mie: RMS log10 {rms_hg:.3f}, max {worst_hg:.3f}, "
          f"energy below {FORWARD_PEAK_DEG:g} deg {forward_hg:.3f}; JdE RMS {rms_jde:.3f}, max {worst_jde:.3f}")
    assert rms_hg > 2 * rms_jde
    assert worst_hg > 1.5 * worst_jde
    assert forward_hg < 0.5 * forward_mie
