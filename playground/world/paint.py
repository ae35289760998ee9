"""The painted layer: coverage and type painted onto the weather map by hand, over either weather mode.

A layer is a (size, size, 4) uint8 array over the map's texels (row j: the map's v = (j + 0.5) / size);
R and G hold offsets of the coverage and the type, ``(value - 128) / 127`` (128: nothing painted), which
``glsl/weather/weather_map.frag`` adds to the map. It is saved as a PNG beside its preset
(``NAME.paint.png`` next to ``NAME.toml``), atomically, and loaded with it; a broken or misshapen PNG
is refused with one line.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import PlaygroundError
from ..files import atomic_write
from .wind import wind_offset

NEUTRAL = 128
CHANNELS = {"coverage": 0, "type": 1}


def neutral(size: int) -> np.ndarray:
    """A layer with nothing painted."""
    layer = np.full((size, size, 4), NEUTRAL, np.uint8)
    layer[..., 3] = 255
    return layer


def brush_mask(size: int, centre: tuple[float, float], radius: float) -> np.ndarray:
    """The texels under a round brush: those whose centres lie within ``radius`` texels of ``centre``
    (in texels, x then y), on the periodic tile."""
    x = np.arange(size) + 0.5
    dx = (x - centre[0] + size / 2) % size - size / 2
    dy = (x - centre[1] + size / 2) % size - size / 2
    return dx[None, :] ** 2 + dy[:, None] ** 2 <= radius * radius


def segment_mask(size: int, start: tuple[float, float], end: tuple[float, float], radius: float) -> np.ndarray:
    """The texels a brush passes over from ``start`` to ``end`` (texels, the shorter way round the periodic
    tile): round dabs at most a quarter of the radius apart, so that the union misses less than 1 % of the
    radius at the stroke's edge."""
    d = (np.asarray(end, float) - np.asarray(start, float) + size / 2) % size - size / 2
    n = max(1, int(np.ceil(np.hypot(*d) / max(radius / 4.0, 0.25))))
    mask = np.zeros((size, size), bool)
    for k in range(n + 1):
        mask |= brush_mask(size, tuple(np.asarray(start, float) + d * k / n), radius)
    return mask


def apply(layer: np.ndarray, what: str, mask: np.ndarray, strength: float, erase: bool = False) -> np.ndarray:
    """A copy of ``layer`` with ``what`` ('coverage' or 'type') raised by ``strength`` (0..1 of the full
    range) where ``mask`` is set, or lowered with ``erase``."""
    out = layer.copy()
    channel = out[..., CHANNELS[what]]
    delta = round(127 * strength) * (-1 if erase else 1)
    channel[mask] = np.clip(channel[mask].astype(int) + delta, 1, 255).astype(np.uint8)
    return out


def stroke(layer: np.ndarray, what: str, centre: tuple[float, float], radius: float, strength: float,
           erase: bool = False) -> np.ndarray:
    """A copy of ``layer`` with one dab of the brush at ``centre`` (see :func:`apply`)."""
    return apply(layer, what, brush_mask(layer.shape[0], centre, radius), strength, erase)


def resized(layer: np.ndarray, size: int) -> np.ndarray:
    """The layer at another ``weather_size`` (nearest texel), so that it always matches the map it paints."""
    if layer.shape[0] == size:
        return layer
    index = ((np.arange(size) + 0.5) * layer.shape[0] / size).astype(int)
    return layer[index][:, index].copy()


def map_texel(values: Mapping[str, Any], time: float, xz: tuple[float, float], size: int) -> tuple[float, float]:
    """The weather map's texel position (x then y, in texels) that the cloud model reads at world (x, z):
    the host's copy of ``weatherAt`` in glsl/model/coverage.glsl, under the drift the shaders read
    (playground/world/wind.py; the noise drifts with the wind; the simulated weather's map is read where it is)."""
    x, z = float(xz[0]), float(xz[1])
    if values["weather"] != "simulated":
        dx, _, dz = wind_offset(values, time)
        x, z = x - dx, z - dz
    scale = values["coverage_scale"]
    return (x / scale % 1.0) * size, (z / scale % 1.0) * size


def path_for(preset_path: str | Path) -> Path:
    """The painted layer's file beside a preset's."""
    preset_path = Path(preset_path)
    return preset_path.with_name(preset_path.stem + ".paint.png")


def save(layer: np.ndarray, path: str | Path) -> Path:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(layer, np.uint8), "RGBA").save(buffer, format="PNG")
    return atomic_write(path, buffer.getvalue())


def load(path: str | Path, size: int | None = None) -> np.ndarray:
    """A layer from its PNG; a file that is no PNG, or not square (or not ``size`` texels), is refused."""
    from ..files import read_image

    path = Path(path)
    most = max_layer_size()
    layer = np.asarray(read_image(path, (most, most), "the painted layer").convert("RGBA"), np.uint8).copy()
    if layer.shape[0] != layer.shape[1] or (size is not None and layer.shape[0] != size):
        want = f"{size}x{size}" if size is not None else "square"
        raise PlaygroundError(f"{path}: painted layer is {layer.shape[1]}x{layer.shape[0]}; expected {want} "
                              "(weather_size)")
    return layer


def max_layer_size() -> int:
    """The widest layer read: the largest weather map (weather_size)."""
    from ..schema import lookup

    return int(lookup("weather_size", "paint").max)
