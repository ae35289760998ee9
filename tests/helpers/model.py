"""The cloud model's height terms in numpy."""

import numpy as np


def smoothstep(a, b, x):
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def trapezoid(g, h):
    return smoothstep(g[0], g[1], h) * (1 - smoothstep(g[2], g[3], h))
