"""The coverage majorant: a coarse map of upper bounds of the coverage noise, baked once per change of
the weather map (``glsl/model/coverage_majorant.frag``), that the path tracer's delta tracking
(``glsl/truth/medium.glsl``) and the march's empty-space skipping (``space_skipping``) bound the
density with (``glsl/model/density_bound.glsl``). :func:`coverage_majorant` is its numpy statement.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import moderngl
import numpy as np

from ..gpu.passes import Pass
from ..schema import SPACE_SKIPPING_CELL


@dataclass(frozen=True)
class Majorant:
    """One coverage majorant: cells of ``cell`` weather texels a side, each bounding the chunks of ray that
    start in it and end within ``reach`` (0 or 1) cells of it."""

    name: str
    cell: int
    reach: int

    def defines(self) -> dict[str, int]:
        """The defines of a shader that reads this majorant."""
        return {"MAJORANT_CELL": self.cell, "MAJORANT_REACH": self.reach}

    def cell_width(self, values: Mapping[str, Any]) -> float:
        """The width of one cell [m]."""
        return float(values["coverage_scale"]) * self.cell / int(values["weather_size"])

    def make_pass(self, enabled) -> Pass:
        """The cached pass that bakes it from the weather map, where ``enabled(values)``."""
        return Pass(self.name, "model/coverage_majorant.frag", inputs={"u_weatherMap": "weather_map"},
                    cached=True, size=lambda v: (-(-int(v["weather_size"]) // self.cell),) * 2,
                    components=1, filter=moderngl.NEAREST, repeat_x=True, repeat_y=True, schema_defines=(),
                    defines=lambda v: self.defines(), enabled=enabled)


#: The path tracer's: its chunks of one cell's width start anywhere in a cell, so they reach the cells around.
TRUTH_MAJORANT = Majorant("coverage_majorant", cell=8, reach=1)
#: The march's space skipping: its jumps end on their own cell's boundary, so the cells are finer and alone.
SKIP_MAJORANT = Majorant("space_majorant", cell=SPACE_SKIPPING_CELL, reach=0)


def coverage_majorant(weather_r: np.ndarray, cell: int = TRUTH_MAJORANT.cell, reach: int = 1) -> np.ndarray:
    """The largest coverage noise each chunk starting in a cell can meet: (cells, cells) float32.

    ``weather_r``: the weather map's coverage channel in [0, 1], (size, size), tiling. Bilinear
    filtering at a point mixes the texels around it, so each texel first takes the largest of its
    3x3 neighbours; each cell then takes the largest of its texels, and with ``reach`` 1 of its 3x3
    neighbouring cells, since a chunk no longer than a cell's width ends at most one cell away.
    """
    size = weather_r.shape[0]
    if size % cell or weather_r.shape[1] != size:
        raise ValueError(f"the weather map ({weather_r.shape}) must be square and a multiple of {cell} texels")
    m = _dilate(weather_r.astype(np.float32))
    cells = m.reshape(size // cell, cell, size // cell, cell).max(axis=(1, 3))
    return _dilate(cells) if reach else cells


def _dilate(a: np.ndarray) -> np.ndarray:
    """Each element the largest of its 3x3 neighbourhood, wrapping (the maps tile)."""
    out = a.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            out = np.maximum(out, np.roll(np.roll(a, dy, 0), dx, 1))
    return out
