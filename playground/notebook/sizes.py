"""A scene's sizes: the one it is asked for, checked, and a fraction of it (the sliders' preview)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import schema
from ..errors import PlaygroundError

#: the largest side a scene renders
MAX_SIDE = 16384


def check_size(size: Any, where: str = "size") -> tuple[int, int]:
    """``(width, height)``, each a whole number from 1 to 16384; anything else one line."""
    try:
        width, height = size
        ok = all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in (width, height))
    except (TypeError, ValueError):
        ok = False
    if not ok or not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        raise PlaygroundError(f"{where}={schema.clip(repr(size))}: expected (width, height), whole numbers from 1 "
                              f"to {MAX_SIDE}, e.g. (640, 360)")
    return int(width), int(height)


def scaled(size: tuple[int, int], scale: float) -> tuple[int, int]:
    """``size`` times ``scale``, each side rounded up and at least 1."""
    return max(1, math.ceil(size[0] * scale)), max(1, math.ceil(size[1] * scale))
