"""Light in one fetch (``light_volume``): the optical depth toward the sun beyond the light march's
first, exact steps, kept in a few slices through the layer's height over everything the camera sees
(out to ``max_distance``; ``glsl/lighting/light_volume.frag``), rebuilt by a cached pass only when the
clouds, the sun or the region change; a lit sample reads it with two fetches
(``glsl/lighting/light_volume.glsl``). The slices' texels are finest near the camera and widen with the
distance (the warp of :func:`playground.schema.light_volume_warp`).
"""

from __future__ import annotations

import math
from typing import Any, Mapping


from ..gpu.passes import CLOUD_MODEL_INPUTS, Pass
from ..schema import LIGHT_VOLUME_SLICES, light_volume_warp


def light_volume_defines() -> dict[str, int]:
    """The defines of every shader that writes or reads the volume."""
    return {"LIGHT_VOLUME_SLICES": LIGHT_VOLUME_SLICES}


def near_texel(values: Mapping[str, Any]) -> float:
    """The spacing of the slices' texels at their centre [m]: dx/ds there (a L) times 2 / size."""
    return float(values["light_volume_near"]) * light_volume_warp(values) * 2.0 / int(values["light_volume_size"])


#: The region's centre moves in steps of this many central texels: a camera moving across the map rebuilds
#: the volume once a step rather than at every texel (an orbit at 1280x720: once in about nine frames),
#: and sits at most this many of its finest texels off the centre, where they are still about as fine.
ORIGIN_STEP_TEXELS = 8


def light_volume_origin(values: Mapping[str, Any]) -> tuple[float, float]:
    """The region's centre: the camera's (x, z) snapped to a grid of ORIGIN_STEP_TEXELS central texels, so
    that the volume does not swim as the camera moves and, a cached pass keyed on what it reads, is rebuilt
    only when the camera crosses a step."""
    step = near_texel(values) * ORIGIN_STEP_TEXELS
    x, _, z = values["camera_position"]
    return (math.floor(x / step) * step, math.floor(z / step) * step)


def light_volume_on(values: Mapping[str, Any]) -> bool:
    return bool(values["light_volume"] and values["skip_empty"])


def light_volume_pass(enabled) -> Pass:
    """The cached pass that builds the volume, where ``enabled(values)``."""
    return Pass("light_volume", "lighting/light_volume.frag", inputs=CLOUD_MODEL_INPUTS, cached=True,
                size=lambda v: (int(v["light_volume_size"]) * LIGHT_VOLUME_SLICES, int(v["light_volume_size"])),
                components=1, defines=lambda v: light_volume_defines(), enabled=enabled)
