"""Decks to the horizon: under the overcast preset's own render the strip just above the horizon has the
deck's colour, not the clear sky's, whatever max_distance is (the far cloud shadow map, the air's
multiple scattering under the deck, the far field beyond the march: docs/environment.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from playground import presets, schema
from playground.render.still import render_still

from helpers.march import camera_rays
from helpers.render import renderer

SIZE = (640, 360)


def horizon_row(values, size) -> int:
    """The first row (from the top) whose centre column's view ray meets the ground: the rays as
    glsl/render/camera.glsl makes them (helpers.march.camera_rays) against the planet's curve (the horizon
    dips below level)."""
    radius, height = values["planet_radius"], values["camera_position"][1]
    dip = math.acos(radius / (radius + height))
    column = camera_rays(values, size)[::-1, size[0] // 2]  # row 0 at the top
    below = np.nonzero(np.arcsin(column[:, 1]) < -dip)[0]
    assert below.size, "no ground in view"
    return int(below[0])


def blue_over_red(image: np.ndarray, rows: range) -> float:
    band = image[rows.start:rows.stop, :, :3].astype(np.float64)
    return float(band[..., 2].mean() / band[..., 0].mean())


@pytest.mark.parametrize("max_distance", [None, 20000.0])
def test_under_an_overcast_deck_the_horizon_has_the_decks_colour(max_distance):
    """B/R of the five rows just above the horizon against the deck's ten rows higher (the issue's check),
    at the preset's own 640x360, and with the march stopping at 20 km; the horizon is the first row whose
    ray meets the ground (276). Measured: 1.147 against 1.136 (ratio 1.010), 1.142 against 1.128 at 20 km
    (1.013). Before (the air beyond the 20 km shadow map in unshadowed sunlight, the clear sky's multiple
    scattering under the deck, the deck ending at max_distance): 1.137 against 1.754 (0.648: the blue strip
    ten rows up, a white line in the five). Planted, each alone: no far shadow map 0.693; no far field 0.964,
    which the brightness check below catches (200.7 against the deck's 129.5; 211 at 20 km)."""
    values = presets.values_for("overcast")
    if max_distance is not None:
        values = schema.override(values, {"max_distance": max_distance}, "test")
    r = renderer()
    render_still(r, values, SIZE)
    image = r.read()
    h = horizon_row(values, SIZE)
    strip, deck = blue_over_red(image, range(h - 5, h)), blue_over_red(image, range(h - 15, h - 10))
    assert abs(strip / deck - 1.0) < 0.05, (h, strip, deck)
    # No white line: the strip no brighter than the deck above it (beyond the march the clear sky's
    # horizon glowed: 210 against the deck's 125).
    assert image[h - 5:h, :, :3].mean() < 1.1 * image[h - 15:h - 10, :, :3].mean()
