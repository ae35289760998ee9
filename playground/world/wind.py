"""The wind's drift: how far the maps and noises have moved with the air at a time.

The shaders read it as the per-frame uniform ``u_windOffset`` (glsl/model/wind.glsl): computed once
here rather than at every sample of every ray, where a software rasteriser pays a sine and a cosine
each time the model reads a map.
"""

from __future__ import annotations

import math
from typing import Any, Mapping


def wind_offset(values: Mapping[str, Any], time: float) -> tuple[float, float, float]:
    """The drift (x, y, z) [m] at ``time`` [s]: ``wind_speed`` times the time, toward ``wind_direction``
    (clockwise from -z: 0 toward -z, 90 toward +x, the sun's azimuth convention)."""
    a = math.radians(float(values["wind_direction"]))
    drift = float(values["wind_speed"]) * float(time)
    return (math.sin(a) * drift, 0.0, -math.cos(a) * drift)
