"""The ground as land or sea (lighting/land.glsl, lighting/surface.glsl): the land's albedo seen from high
up against the land map's in numpy, and the sun's glint on the sea against the mirror direction."""

from __future__ import annotations

import numpy as np
import pytest

from helpers.march import camera_rays, sun_direction
from helpers.render import fast_values, renderer
from playground.render.still import render_radiance
from playground.world.land import land_map

SIZE = (64, 36)
#: 10 km up, looking 60 degrees down toward -z; the sun high behind the camera, so that no glint is seen.
HIGH = {"coverage": 0.0, "camera_position": (3000.0, 10000.0, 2000.0), "camera_target": (3000.0, 0.0, -3773.5),
        "sun_elevation": 60.0, "sun_azimuth": 180.0, "view": "ground", "taa_frames": 1}


def ground_hits(values, size) -> np.ndarray:
    """The ground points (x, z) of each pixel's ray, top row first, NaN where the ray misses the ground."""
    rays = camera_rays(values, size)[::-1]
    eye, R = np.asarray(values["camera_position"], float), values["planet_radius"]
    oc = eye + [0.0, R, 0.0]
    b = rays @ oc
    disc = b * b - (oc @ oc - R * R)
    t = -b - np.sqrt(np.where(disc > 0, disc, np.nan))
    t = np.where(t > 0, t, np.nan)  # an upward ray meets the sphere behind the camera, if at all
    return (eye[None, None, :] + rays * t[..., None])[..., [0, 2]]


def map_shares(values, xz: np.ndarray) -> np.ndarray:
    """The land map's shares of each kind at ground points (x, z), sampled bilinearly on the tiling map
    (texel centres at (i + 0.5) / n)."""
    shares = land_map(values["noise_seed"]).astype(float) / 255.0
    n = shares.shape[0]
    uv = xz / values["land_scale"] * n - 0.5
    i0 = np.floor(uv).astype(int)
    f = uv - i0
    u0, v0 = i0[..., 0] % n, i0[..., 1] % n
    u1, v1 = (u0 + 1) % n, (v0 + 1) % n
    fu, fv = f[..., :1], f[..., 1:]
    return ((shares[v0, u0] * (1 - fu) + shares[v0, u1] * fu) * (1 - fv)
            + (shares[v1, u0] * (1 - fu) + shares[v1, u1] * fu) * fv)


def map_albedo(values, shares: np.ndarray) -> np.ndarray:
    """The kinds' albedos weighted by their shares (water: the light from below its surface alone)."""
    return shares @ np.array([values[f"{kind}_albedo"] for kind in ("water", "forest", "fields", "bare")])


@pytest.fixture(scope="module")
def seen_from_10_km():
    """(the image's albedo: the land's radiance over a white Lambertian ground's, the map's albedo there, the
    map's share of water there)."""
    r = renderer()
    values = fast_values(**HIGH, ground="land")
    land = render_radiance(r, values, SIZE)
    white = render_radiance(r, fast_values(**HIGH, ground="uniform", ground_albedo=(1.0, 1.0, 1.0)), SIZE)
    shares = map_shares(values, ground_hits(values, SIZE))
    return land / white, map_albedo(values, shares), shares[..., 0]


def test_from_10_km_the_land_shows_the_land_maps_mean_albedo(seen_from_10_km):
    """The mean albedo of the land in the image (its radiance over that of a white ground under the same
    light, where the map has no water) against the land map's mean over the same ground points, per
    channel: within 20 %. Measured 0.944, 0.913, 0.881 (R, G, B: the mipmapped map's coasts mix in the
    dark sea; water is not Lambertian, what it mirrors is tested below). Planted: the map read at twice
    its scale -> 0.60, 0.60, 0.85."""
    got, want, water = seen_from_10_km
    land = water < 0.01
    ratio = got[land].mean(0) / want[land].mean(0)
    assert land.mean() > 0.2  # the view holds land
    assert np.all(np.abs(ratio - 1) < 0.2), ratio


def test_from_10_km_the_land_is_where_the_map_puts_it(seen_from_10_km):
    """Block by block (8x8 pixels, about 3 km), the image's albedo follows the map's: correlation of the
    blocks' luminance at least 0.9 (measured 0.992). Planted: the forest's and the fields' shares swapped
    in land.glsl -> 0.79 (the mean above then holds: 1.04, 0.98, 0.94); the map read at twice its scale -> 0.14."""
    got, want, _ = seen_from_10_km
    lum = np.array([0.2126, 0.7152, 0.0722])
    blocks = [(a @ lum).reshape(SIZE[1] // 4, 4, SIZE[0] // 8, 8).mean((1, 3)).ravel() for a in (got, want)]
    assert np.corrcoef(*blocks)[0, 1] > 0.9, np.corrcoef(*blocks)[0, 1]


def mirror_pixel(values, size) -> np.ndarray:
    """(column, row) of the pixel whose ray, mirrored by the sea's mean surface where it meets it, points
    nearest the sun (numpy: the sphere's normal at each hit)."""
    rays = camera_rays(values, size)[::-1]
    R = values["planet_radius"]
    xz = ground_hits(values, size)
    n = np.stack([xz[..., 0], np.zeros(xz.shape[:2]), xz[..., 1]], -1)
    n[..., 1] = np.sqrt(R * R - xz[..., 0] ** 2 - xz[..., 1] ** 2)  # the hit's offset from the planet's centre
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    mirrored = rays - 2 * (rays * n).sum(-1, keepdims=True) * n
    cos = np.where(np.isnan(xz[..., 0]), -2.0, mirrored @ sun_direction(values))
    row, column = np.unravel_index(np.nanargmax(cos), cos.shape)
    return np.array([column, row])


@pytest.mark.parametrize("sun_elevation, sun_azimuth", [(20.0, 0.0), (35.0, 20.0)])
def test_the_suns_glint_on_the_sea_lies_in_the_mirror_direction(sun_elevation, sun_azimuth):
    """The brightest pixel of the sea (calm: no wind, Cox and Munk's least slopes) within 2 pixels of the
    mirror direction found in numpy; at least 20 times the sea's median. Measured 1.0 and 1.0 pixels,
    1239 and 117 times. Planted: the half vector taken with the view ray rd in place of the direction
    toward the camera -> 9.0 and 29.2 pixels."""
    values = fast_values(coverage=0.0, ground="sea", wind_speed=0.0, view="ground", taa_frames=1,
                         camera_position=(0.0, 300.0, 0.0), camera_target=(0.0, -500.0, -3000.0),
                         sun_elevation=sun_elevation, sun_azimuth=sun_azimuth)
    image = render_radiance(renderer(), values, SIZE)
    lum = image @ [0.2126, 0.7152, 0.0722]
    row, column = np.unravel_index(np.argmax(lum), lum.shape)
    want = mirror_pixel(values, SIZE)
    assert np.linalg.norm(np.array([column, row]) - want) <= 2.0, ((column, row), want)
    assert lum[row, column] > 20 * np.median(lum)  # a glint, not a brighter stretch of sea
