"""Mie scattering by a cloud of water droplets, from miepython's coefficients.

The reference the phase-function figure and ``tests/glsl/test_mie.py`` compare the
shaders' phase functions with. A cloud of droplets, refractive index 1.333 with a
trace of absorption, averaged over a size distribution and over the visible
spectrum: a Hansen gamma distribution of radii with effective radius d/2 and
effective variance 0.1 (a typical cloud spread), 32 radii, and 10 wavelengths from
400 to 700 nm with equal weight. Each (radius, wavelength) contributes its
differential scattering cross-section, so the sizes are weighted by
n(r) sigma_sca(r); the sum is then normalised to integrate to 1 over the sphere.

miepython (an independent Mie code, the ``test`` and ``figures`` extras) supplies the
Mie coefficients a_n, b_n and the efficiencies; the amplitude sums S1, S2 are done
here as one matrix product over all angles and sizes (miepython's own S1_S2 loops
over angles in Python, ~0.4 s per size); ``tests/glsl/test_mie.py`` checks them against
``miepython.i_unpolarized``.

Reference: C. F. Bohren, D. R. Huffman, "Absorption and Scattering of Light by Small
Particles", Wiley 1983, chapter 4; J. E. Hansen, "Multiple scattering of polarized
light in planetary atmospheres. Part II", J. Atmos. Sci. 28, 1971.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

WATER = 1.333 - 1e-9j  # miepython's convention: m = n - i k, k > 0 absorbs
WAVELENGTHS_UM = np.linspace(0.40, 0.70, 10)
EFFECTIVE_VARIANCE = 0.1
RADII = 32  # per distribution, from 0.3 to 2.6 effective radii
COMPARE_FROM_DEG = 15.0


def sphere_theta(n: int = 4001) -> np.ndarray:
    """theta in [0, pi], quadratically dense at both ends (diffraction peak, glory)."""
    t = np.linspace(0.0, 1.0, n)
    return np.pi * t * t * (3.0 - 2.0 * t)


def trapezoid(y: np.ndarray, x: np.ndarray, axis: int = -1) -> np.ndarray:
    """The trapezoidal rule (numpy's own is trapz before 2.0 and trapezoid after)."""
    y, x = np.moveaxis(np.asarray(y), axis, -1), np.asarray(x)
    return np.sum(0.5 * (y[..., 1:] + y[..., :-1]) * np.diff(x), axis=-1)


def sphere_integral(p: np.ndarray, theta: np.ndarray) -> float:
    return float(2 * np.pi * trapezoid(p * np.sin(theta), theta))


def asymmetry(p: np.ndarray, theta: np.ndarray) -> float:
    """g, the mean cosine of a phase function given on a theta grid."""
    return float(2 * np.pi * trapezoid(p * np.cos(theta) * np.sin(theta), theta))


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
    import miepython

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
    theta_cmp: np.ndarray   # the comparison grid (by default uniform over [COMPARE_FROM_DEG, 180] deg)
    p_cmp: np.ndarray       # phase function on theta_cmp
    g: float                # asymmetry parameter from the averaged phase function
    g_efficiencies: float   # the same from miepython's per-size g, weighted by sigma_sca
    closure: float          # worst |integral of the intensity / (pi x^2 Q_sca) - 1| over sizes


def default_compare_theta() -> np.ndarray:
    return np.radians(np.linspace(COMPARE_FROM_DEG, 180.0, 661))


def mie_cloud(diameter_um: float, theta_cmp: np.ndarray | None = None) -> MieCloud:
    """The cloud's phase function on the sphere grid and on ``theta_cmp`` (radians)."""
    import miepython

    theta_cmp = default_compare_theta() if theta_cmp is None else np.asarray(theta_cmp, np.float64)
    a_eff, v = diameter_um / 2, EFFECTIVE_VARIANCE
    r = np.linspace(0.3, 2.6, RADII) * a_eff
    number = r ** ((1 - 3 * v) / v) * np.exp(-r / (a_eff * v))  # Hansen (1971) gamma
    weight_r = number * np.gradient(r)

    k = np.repeat(2 * np.pi / WAVELENGTHS_UM, r.size)
    x = np.tile(r, WAVELENGTHS_UM.size) * k
    weight = np.tile(weight_r, WAVELENGTHS_UM.size)

    theta = sphere_theta()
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
        g=asymmetry(p[:theta.size], theta),
        g_efficiencies=float(np.sum(sigma_sca * g_size) / np.sum(sigma_sca)),
        closure=float(closure),
    )
