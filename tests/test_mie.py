"""Jendersie-d'Eon's approximate Mie phase function against Mie theory (miepython).

The reference is a cloud of water droplets, refractive index 1.333 with a trace of
absorption, averaged over a size distribution and over the visible spectrum: a
Hansen gamma distribution of radii with effective radius d/2 and effective
variance 0.1 (a typical cloud spread), 32 radii, and 10 wavelengths from 400 to
700 nm with equal weight. Each (radius, wavelength) contributes its differential
scattering cross-section, so the sizes are weighted by n(r) sigma_sca(r); the sum
is then normalised to integrate to 1 over the sphere.

miepython supplies the Mie coefficients a_n, b_n and the efficiencies; the
amplitude sums S1, S2 are done here as one matrix product over all angles and
sizes (miepython's own S1_S2 loops over angles in Python, ~0.4 s per size),
and checked against miepython.i_unpolarized.

The approximation is smooth: it has neither the rainbow (~140 deg) nor the glory
(180 deg), so away from the diffraction peak the comparison is in log space,
where those features are its largest errors.
"""

from __future__ import annotations

from dataclasses import dataclass

import miepython
import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid, trapezoid

PHASE = ("lighting/phase.glsl",)
WATER = 1.333 - 1e-9j  # miepython's convention: m = n - i k, k > 0 absorbs
WAVELENGTHS_UM = np.linspace(0.40, 0.70, 10)
EFFECTIVE_VARIANCE = 0.1
RADII = 32  # per distribution, from 0.3 to 2.6 effective radii
FORWARD_PEAK_DEG = 5.0
COMPARE_FROM_DEG = 15.0


def sphere_theta(n: int = 4001) -> np.ndarray:
    """theta in [0, pi], quadratically dense at both ends (diffraction peak, glory)."""
    t = np.linspace(0.0, 1.0, n)
    return np.pi * t * t * (3.0 - 2.0 * t)


def sphere_integral(p: np.ndarray, theta: np.ndarray) -> float:
    return 2 * np.pi * trapezoid(p * np.sin(theta), theta)


def energy_within(p: np.ndarray, theta: np.ndarray, degrees: float) -> float:
    """Fraction of the scattered energy at angles below ``degrees``."""
    cumulative = cumulative_trapezoid(2 * np.pi * p * np.sin(theta), theta, initial=0.0)
    return float(np.interp(np.radians(degrees), theta, cumulative) / cumulative[-1])


def pi_tau(mu: np.ndarray, n_max: int) -> tuple[np.ndarray, np.ndarray]:
    """Angular functions pi_n(mu), tau_n(mu) for n = 1..n_max, shape (n_max, len(mu)).

    Bohren and Huffman (4.47): pi_n = ((2n-1) mu pi_{n-1} - n pi_{n-2}) / (n-1),
    tau_n = n mu pi_n - (n+1) pi_{n-1}.
    """
    pi = np.zeros((n_max, mu.size))
    pi[0] = 1.0
    if n_max > 1:
        pi[1] = 3.0 * mu
    for n in range(3, n_max + 1):
        pi[n - 1] = ((2 * n - 1) * mu * pi[n - 2] - n * pi[n - 3]) / (n - 1)
    n = np.arange(1, n_max + 1)[:, None]
    previous = np.vstack([np.zeros(mu.size), pi[:-1]])
    return pi, n * mu * pi - (n + 1) * previous


def unpolarized_intensity(m: complex, x: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """(|S1|^2 + |S2|^2) / 2 for each size parameter (columns) at each mu (rows).

    Unnormalised (Bohren and Huffman's convention): its integral over the sphere is
    pi x^2 Q_sca.
    """
    coefficients = [miepython.an_bn(m, float(xi)) for xi in x]
    n_max = max(len(a) for a, _ in coefficients)
    n = np.arange(1, n_max + 1)
    scale = (2 * n + 1) / (n * (n + 1))
    a = np.zeros((n_max, x.size), complex)
    b = np.zeros((n_max, x.size), complex)
    for j, (an, bn) in enumerate(coefficients):
        a[:len(an), j] = scale[:len(an)] * an
        b[:len(bn), j] = scale[:len(bn)] * bn
    pi, tau = pi_tau(mu, n_max)
    s1 = pi.T @ a + tau.T @ b
    s2 = tau.T @ a + pi.T @ b
    return 0.5 * (np.abs(s1) ** 2 + np.abs(s2) ** 2)


@dataclass
class MieCloud:
    """The size- and spectrum-averaged Mie phase function of droplets of diameter d."""

    diameter_um: float
    theta: np.ndarray       # the sphere grid (dense at both ends)
    p: np.ndarray           # phase function on theta, integrates to 1
    theta_cmp: np.ndarray   # uniform grid over [COMPARE_FROM_DEG, 180] deg
    p_cmp: np.ndarray       # phase function on theta_cmp
    g: float                # asymmetry parameter from the averaged phase function
    g_efficiencies: float   # the same from miepython's per-size g, weighted by sigma_sca
    closure: float          # worst |integral of the intensity / (pi x^2 Q_sca) - 1| over sizes


def mie_cloud(diameter_um: float) -> MieCloud:
    a_eff, v = diameter_um / 2, EFFECTIVE_VARIANCE
    r = np.linspace(0.3, 2.6, RADII) * a_eff
    number = r ** ((1 - 3 * v) / v) * np.exp(-r / (a_eff * v))  # Hansen (1971) gamma
    weight_r = number * np.gradient(r)

    k = np.repeat(2 * np.pi / WAVELENGTHS_UM, r.size)
    x = np.tile(r, WAVELENGTHS_UM.size) * k
    weight = np.tile(weight_r, WAVELENGTHS_UM.size)

    theta = sphere_theta()
    theta_cmp = np.radians(np.linspace(COMPARE_FROM_DEG, 180.0, 661))
    mu = np.cos(np.concatenate([theta, theta_cmp]))
    intensity = unpolarized_intensity(WATER, x, mu)

    _, qsca, _, g_size = miepython.efficiencies_mx(np.full(x.size, WATER), x)
    closure = np.max(np.abs(2 * np.pi * trapezoid(intensity[:theta.size] * np.sin(theta)[:, None], theta, axis=0)
                            / (np.pi * x ** 2 * qsca) - 1))

    # differential scattering cross-section (|S1|^2 + |S2|^2) / (2 k^2), summed over the cloud
    cross_section = (intensity / k ** 2) @ weight
    p = cross_section / sphere_integral(cross_section[:theta.size], theta)
    sigma_sca = weight * qsca * np.pi * (x / k) ** 2
    return MieCloud(
        diameter_um=diameter_um,
        theta=theta,
        p=p[:theta.size],
        theta_cmp=theta_cmp,
        p_cmp=p[theta.size:],
        g=float(2 * np.pi * trapezoid(p[:theta.size] * np.cos(theta) * np.sin(theta), theta)),
        g_efficiencies=float(np.sum(sigma_sca * g_size) / np.sum(sigma_sca)),
        closure=float(closure),
    )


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
    """The published Jendersie-d'Eon phase function in float64 (tests/test_phase.py's numpy formulas),
    at cos(theta) rounded to float32 as the probe passes it (the forward peak is steep in it)."""
    from test_phase import f32, jde_from_parameters, jde_parameters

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
