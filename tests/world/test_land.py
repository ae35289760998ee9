"""The land map (playground/world/land.py) and the simulated weather's ground describe one ground."""

from __future__ import annotations

import numpy as np

from playground.world import land, weather


def test_the_land_map_at_the_renderers_resolution_is_the_ground_the_weather_runs_over():
    """The renderer's 1024-texel land map, each 4x4 block's centre, against the weather's 256-texel surface
    map: the same kind of ground (water, forest or fields with bare ground, which heats as fields do) on at
    least 97 % of the texels (measured 99.3 %: the two disagree only along edges, where a block's centre
    and the texel's centre fall on either side). Planted: the land drawn from another seed -> 33 %."""
    shares = land.land_map(1).astype(int)
    kinds = shares.argmax(-1)
    centre = kinds[1::4, 1::4]  # texel centres (4j + 1.5) / 1024 against (j + 0.5) / 256: the nearest
    heating = weather.surface_map(1, 256)[..., 0]
    expect = np.select([centre == land.WATER, centre == land.FOREST], [0, 140], 255)
    assert np.mean(np.abs(heating.astype(int) - expect) <= 1) >= 0.97


def test_the_land_map_holds_every_kind_in_proportions_of_a_landscape():
    """Every kind is there, water neither everywhere nor nowhere, and the shares are one kind a texel.
    Measured water 0.52, forest 0.23, fields 0.20, bare 0.054. Planted: water wherever the broad noise is
    below 0.9 (in place of 0.4) -> water 1.0, the other kinds 0."""
    shares = land.land_map(1)
    fractions = np.bincount(shares.argmax(-1).ravel(), minlength=4) / shares[..., 0].size
    assert np.all(fractions > 0.02) and 0.2 < fractions[land.WATER] < 0.8, fractions
    assert np.all(shares.astype(int).sum(-1) == 255)
