"""The Mitsuba fixtures' scenes: small fixed density grids in a box, one camera, one sun, one
medium, as both the project's path tracer (tests/render/test_path_tracer_mitsuba.py) and Mitsuba 3's volpath
(scripts/make-truth-fixtures) render them."""

from __future__ import annotations

from pathlib import Path

import numpy as np

FIXTURES = Path(__file__).resolve().parent.parent / "fixtures" / "truth"
SIZE = (32, 32)
BOX_MIN, BOX_MAX = (-200.0, 0.0, -200.0), (200.0, 400.0, 200.0)
#: Mitsuba gets each coarse voxel repeated this many times per side (nearest filtering either way,
#: so the two agree on where a voxel is to within half a fine voxel)
UPSAMPLE = 8
SIGMA_S, SIGMA_A, HG_G, E_SUN = 0.01, 0.0005, 0.6, 3.0
CAMERA = dict(camera_position=(150.0, 320.0, 1000.0), camera_target=(0.0, 180.0, 0.0), fov=40.0)
SUN = dict(sun_elevation=40.0, sun_azimuth=120.0)


def grids() -> dict[str, np.ndarray]:
    """name -> density [z, y, x] in [0, 1]: a uniform cube, random blocks, a ball with a hole."""
    rng = np.random.default_rng(11)
    z, y, x = np.meshgrid(*(np.linspace(-1, 1, 8),) * 3, indexing="ij")
    ball = ((x * x + y * y + z * z) < 0.9) & ~((x * x + z * z) < 0.1)
    return {"cube": np.full((4, 4, 4), 0.5, np.float32),
            "blocks": rng.uniform(0.0, 1.0, (4, 4, 4)).astype(np.float32),
            "ball": ball.astype(np.float32)}


def sun_direction() -> np.ndarray:
    el, az = np.radians(SUN["sun_elevation"]), np.radians(SUN["sun_azimuth"])
    return np.array([np.sin(az) * np.cos(el), np.sin(el), -np.cos(az) * np.cos(el)])
