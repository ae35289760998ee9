"""The phase functions in float64 numpy, written here from the papers (docs/technique.md, section 2.6)
apart from the package's own (playground/phase.py)."""

import numpy as np


def f32(x) -> np.ndarray:
    """The values the shader sees: rounded to float32, then widened for the reference."""
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def hg(mu, g):
    return (1 - g * g) / (4 * np.pi * (1 + g * g - 2 * g * mu) ** 1.5)


def draine(mu, g, alpha):
    return hg(mu, g) * (1 + alpha * mu * mu) / (1 + alpha * (1 + 2 * g * g) / 3)


def jde_parameters(d):
    """(g_HG, g_D, alpha, w) of Jendersie and d'Eon's fit, d in um."""
    return (np.exp(-0.0990567 / (d - 1.67154)),
            np.exp(-2.20679 / (d + 3.91029) - 0.428934),
            np.exp(3.62489 - 8.29288 / (d + 5.52825)),
            np.exp(-0.599085 / (d - 0.641583) - 0.665888))


def jde_from_parameters(mu, g_hg, g_d, alpha, w):
    return (1 - w) * hg(mu, g_hg) + w * draine(mu, g_d, alpha)
