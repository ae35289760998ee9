"""The phase functions in numpy, as ``glsl/lighting/phase.glsl`` and ``cloudPhase`` evaluate them.

The window's phase plot, the path tracer's forward cone (:func:`playground.render.path_tracer.forward_peak`)
and the figures share these; the tests hold them against the GLSL and against an independent Mie code.
Equations: docs/technique.md section 2.6.

Reference: L. G. Henyey and J. L. Greenstein, "Diffuse radiation in the galaxy", ApJ 93, 1941;
B. T. Draine, "Scattering by interstellar dust grains", ApJ 598, 2003; J. Jendersie and E. d'Eon,
"An Approximate Mie Scattering Function for Fog and Cloud Rendering", SIGGRAPH 2023 Talks.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np


def henyey_greenstein(mu: np.ndarray, g: float) -> np.ndarray:
    """Henyey and Greenstein's phase function of asymmetry g at mu = cos(theta) [1/sr]."""
    return (1 - g * g) / (4 * math.pi * (1 + g * g - 2 * g * mu) ** 1.5)


def draine(mu: np.ndarray, g: float, alpha: float) -> np.ndarray:
    """Draine's phase function: Henyey-Greenstein times (1 + alpha mu^2), normalised [1/sr]."""
    return henyey_greenstein(mu, g) * (1 + alpha * mu * mu) / (1 + alpha * (1 + 2 * g * g) / 3)


def jendersie_deon_parameters(d_um: float) -> tuple[float, float, float, float]:
    """(g_HG, g_D, alpha, w) of Jendersie and d'Eon's Mie fit; d clamped to 5..50 um as in phase.glsl."""
    d = min(max(d_um, 5.0), 50.0)
    return (math.exp(-0.0990567 / (d - 1.67154)), math.exp(-2.20679 / (d + 3.91029) - 0.428934),
            math.exp(3.62489 - 8.29288 / (d + 5.52825)), math.exp(-0.599085 / (d - 0.641583) - 0.665888))


def draine_asymmetry(g: float, alpha: float) -> float:
    """<cos theta> of Draine's phase function (Draine 2003, ApJ 598, eq. 6)."""
    return g * (1 + alpha * (3 + 2 * g * g) / 5) / (1 + alpha * (1 + 2 * g * g) / 3)


def asymmetry(values: Mapping[str, Any]) -> float:
    """g = <cos theta> of the phase function the renderer uses for these values (each lobe's, weighed)."""
    choice = values["phase_function"]
    if choice == "hg":
        return float(values["hg_g"])
    if choice == "two-lobe-hg":
        w = values["hg_back_weight"]
        return float((1 - w) * values["hg_g"] + w * values["hg_back_g"])
    if choice == "draine":
        return float(draine_asymmetry(values["draine_g"], values["draine_alpha"]))
    g_hg, g_d, alpha, w = jendersie_deon_parameters(values["droplet_diameter"])
    return float((1 - w) * g_hg + w * draine_asymmetry(g_d, alpha))


def phase_value(values: Mapping[str, Any], mu: np.ndarray) -> np.ndarray:
    """The phase function the renderer uses (``cloudPhase`` at octave 0) for these values."""
    choice = values["phase_function"]
    if choice == "hg":
        return henyey_greenstein(mu, values["hg_g"])
    if choice == "two-lobe-hg":
        w = values["hg_back_weight"]
        return (1 - w) * henyey_greenstein(mu, values["hg_g"]) + w * henyey_greenstein(mu, values["hg_back_g"])
    if choice == "draine":
        return draine(mu, values["draine_g"], values["draine_alpha"])
    g_hg, g_d, alpha, w = jendersie_deon_parameters(values["droplet_diameter"])
    return (1 - w) * henyey_greenstein(mu, g_hg) + w * draine(mu, g_d, alpha)


def phase_curves(values: Mapping[str, Any], n: int = 361) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Angle in degrees and, by label, the current phase function beside Henyey-Greenstein and Draine.

    The comparisons use the schema's ``hg_g`` and ``draine_g``/``draine_alpha``.
    """
    theta = np.linspace(0.0, 180.0, n)
    mu = np.cos(np.radians(theta))
    g, dg, da = values["hg_g"], values["draine_g"], values["draine_alpha"]
    curves = {
        f"current: {values['phase_function']}": phase_value(values, mu),
        f"Henyey-Greenstein g={g:.2f}": henyey_greenstein(mu, g),
        f"Draine g={dg:.2f} alpha={da:.2f}": draine(mu, dg, da),
    }
    return theta, curves
