"""The land under the clouds: which ground lies where, on the tile that the simulated weather runs over.

One classification serves both: :func:`land_types` draws lakes and sea, forest, fields and bare ground from
tiling value noise, the simulated weather's surface map (:func:`playground.world.weather.surface_map`) gives
each type how it heats and how wet it is, and :func:`land_map` gives the renderer each type's share per
texel (``glsl/lighting/land.glsl`` turns the shares into albedo, and water into a mirror). The noise is a
continuous function of the tile's coordinates, so the map at any resolution describes the same ground.
"""

from __future__ import annotations

import functools

import numpy as np

from ..schema import LAND_TYPES

#: The land types' indices: the order of the land map's channels (r, g, b, a) and of the albedos' columns
#: that ``glsl/lighting/land.glsl`` reads (``u_landAlbedos``).
WATER, FOREST, FIELDS, BARE = (LAND_TYPES.index(kind) for kind in ("water", "forest", "fields", "bare"))
#: Texels a side of the land map the renderer reads (about 60 m each on the default 60 km tile).
LAND_MAP_SIZE = 1024


def periodic_noise(rng: np.random.Generator, size: int, cells: int) -> np.ndarray:
    """Value noise that tiles: a random grid of ``cells`` per side, bilinear with smoothstep weights."""
    grid = rng.random((cells, cells))
    x = (np.arange(size) + 0.5) * cells / size
    i = np.floor(x).astype(int)
    f = x - i
    f = f * f * (3.0 - 2.0 * f)
    i0, i1 = i % cells, (i + 1) % cells
    rows = grid[i0][:, i0] * (1 - f)[None, :] + grid[i0][:, i1] * f[None, :]
    rows1 = grid[i1][:, i0] * (1 - f)[None, :] + grid[i1][:, i1] * f[None, :]
    return rows * (1 - f)[:, None] + rows1 * f[:, None]


def land_types(seed: int, size: int) -> np.ndarray:
    """(size, size) int8 of LAND_TYPES indices, deterministic from ``seed``: water where the broad noise is
    low, fields in patches of the land, bare ground in some of the fields, forest elsewhere. Row j is the
    tile's v = (j + 0.5) / size (world z), column i its u (world x)."""
    rng = np.random.default_rng(seed + 9173)
    land = 0.65 * periodic_noise(rng, size, 4) + 0.35 * periodic_noise(rng, size, 12)
    fields = periodic_noise(rng, size, 24)
    bare = periodic_noise(rng, size, 16)
    out = np.full((size, size), FOREST, np.int8)
    out[fields > 0.5] = FIELDS
    out[(fields > 0.5) & (bare > 0.72)] = BARE
    out[land < 0.4] = WATER
    return out


@functools.lru_cache(maxsize=4)
def land_map(seed: int, size: int = LAND_MAP_SIZE) -> np.ndarray:
    """The shares of the land types per texel, (size, size, 4) uint8 in LAND_TYPES order, 255 for the texel's
    kind and 0 for the others (``ground = land``; the sea needs no map). Read only: the array is shared."""
    types = land_types(seed, size)
    out = (np.arange(len(LAND_TYPES))[None, None, :] == types[..., None]).astype(np.uint8) * 255
    out.setflags(write=False)
    return out
