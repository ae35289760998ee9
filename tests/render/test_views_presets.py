"""Every debug view and every preset renders, and each shows what its name says."""

import numpy as np
import pytest

from playground.bench.ladder import PLAIN_MODEL

from playground import presets, schema
from playground.render.noise import NoiseTextures
from playground.probe import context, evaluate

from helpers import march as march_reference
from helpers.render import FAST, render, renderer

SIZE = (64, 36)


def preset_values(name, **changes):
    return schema.override(presets.values_for(name), {**FAST, "max_steps": 200, **changes}, "test")


def cloud_cover(values):
    """Fraction of the pixels above the horizon whose view ray is mostly blocked by cloud."""
    r = renderer()
    r.render(values, SIZE)
    transmittance = r.read_float("clouds")[..., 3]
    return float(np.mean(transmittance[: SIZE[1] // 3] < 0.5))


@pytest.mark.parametrize("view", schema.VIEWS)
def test_each_view_renders(view):
    values = preset_values("cumulus", view=view)
    image = render(values, SIZE)
    assert image.shape == (SIZE[1], SIZE[0], 3)
    assert image.std() > 2, f"{view} is a flat image"
    if view != "final":
        assert not np.array_equal(image, render(preset_values("cumulus"), SIZE))


#: A frame small and short enough for the numpy march: every step full (skip_empty off, the
#: reference branch), one sample at each pixel's and each step's centre (no jitter), 8 km of
#: ray in steps of 200 m that grow as 0.03 t beyond 6.7 km, and the early exit at T < 0.05; the atmosphere
#: off (its light through the air is checked in tests/glsl/test_atmosphere.py and tests/glsl/test_environment.py).
# The talk's lighting (a constant sun and a graded ambient colour) and its model (bench.PLAIN_MODEL):
# with the default domes and billows one pixel of 576 is 4.2e-6 off in float32, 3x the bound.
#: The reference marches to max_distance: the far field beyond it (far_field) is left out of both sides
#: (tests/render/test_far_field.py measures it).
REFERENCE_FRAME = dict(blue_noise=False, taa_frames=1, skip_empty=False, max_distance=8000.0, step_size=200.0,
                       atmosphere=False, far_field=False, **PLAIN_MODEL)
REFERENCE_SIZE = (16, 9)


@pytest.fixture(scope="module")
def reference_march():
    """The cumulus frame's clouds pass marched in numpy (tests/helpers/march.py), on the
    shader's referenceDensity probed at the reference's own sample points."""
    values = preset_values("cumulus", **REFERENCE_FRAME)
    noise = NoiseTextures.create(context(), values)
    textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather}

    def density(points):
        p = points.astype(np.float32)
        return evaluate("referenceDensity(vec3(x, y, z))", includes=["render/march.glsl"],
                        uniforms={**schema.uniforms(values), "u_time": 0.0}, textures=textures,
                        defines=schema.defines(values), x=p[:, 0], y=p[:, 1], z=p[:, 2]).astype(np.float64)

    try:
        return values, march_reference.march(values, REFERENCE_SIZE, density)
    finally:
        noise.release()


def test_the_march_matches_a_numpy_reference(reference_march):
    """The final clouds and the single, multiple and ambient views, radiance and transmittance
    per pixel, equal a numpy march of the same rays: Wrenninge's octaves with Jendersie and
    d'Eon's phase, the graded ambient light, Hillaire's step (each step's light found where the step's own
    transmittance draws it) and the early exit. Planted: the light at the step's sample for Hillaire's step
    too (lightPoint returning f dt) -> 96 of the final view's 576 values outside the bound."""
    values, want = reference_march
    cloudy = want["final"][..., 3] < 0.5
    assert cloudy.sum() >= 10 and want["exited"].sum() >= 5 and (cloudy & ~want["exited"]).any()
    r = renderer()
    for view in march_reference.TERMS:
        r.render(schema.override(values, {"view": view}, "test"), REFERENCE_SIZE)
        # Measured: the worst pixel is at 0.16 of this bound (|diff| <= 7.6e-7, float32 against
        # float64). Planted once each, the worst pixel goes to (in multiples of the bound):
        # the naive sum for Hillaire's step in the final view only 5.9e4 (L 0.542 -> 1.236);
        # the final view's octaves from 1 instead of 0 5.7e3 (0.846 -> 0.745); the ambient
        # graded mix(1, bottom, h) 5.6e4 (ambient view 0.192 -> 0.463); no early exit 2.1e4
        # (T 0.038 -> 0.0007); Jendersie-d'Eon's HG and Draine weights swapped 2.4e3 (single
        # 0.101 -> 0.109); octaves without c^i 4.2e4; each step sampled at its start 2.1e5.
        np.testing.assert_allclose(r.read_float("clouds"), want[view], rtol=2e-5, atol=1e-6, err_msg=view)


def test_map_views_are_the_maps():
    values = preset_values("cumulus", view="coverage")
    r = renderer()
    r.render(values, SIZE)
    coverage = r.read_float("clouds")[..., 0]
    assert 0.0 <= coverage.min() and coverage.max() <= 1.0
    assert abs(np.mean(coverage > 0) - values["coverage"]) < 0.15  # the share of the map with cloud
    r.render(schema.override(values, {"view": "type", "type_variation": 0.0, "cloud_type": 0.3}, "test"), SIZE)
    np.testing.assert_allclose(r.read_float("clouds")[..., 0], 0.3, atol=1e-6)


@pytest.mark.parametrize("name", [p.stem for p in presets.available()])
def test_each_preset_renders(name):
    image = render(preset_values(name), SIZE)
    assert image.std() > 5


def test_presets_look_like_their_names():
    cover = {name: cloud_cover(preset_values(name)) for name in
             ("cumulus", "stratus", "stratocumulus", "overcast", "low-sun-halo", "storm")}
    assert cover["overcast"] > 0.95 and cover["stratus"] > 0.95  # a closed deck
    assert 0.1 < cover["cumulus"] < 0.8 and 0.1 < cover["stratocumulus"] < 0.9  # sky between clouds
    stratus, storm = presets.values_for("stratus"), presets.values_for("storm")
    assert stratus["cloud_top"] - stratus["cloud_bottom"] < 2500 and stratus["cloud_type"] == 0.0
    assert storm["cloud_top"] >= 10000 and storm["cloud_type"] == 1.0
    # Low sun ahead: the sky around the sun is far brighter than the sky behind the camera.
    halo = preset_values("low-sun-halo")
    assert halo["sun_elevation"] < 10 and halo["droplet_diameter"] >= 15
    ahead = render(halo, SIZE).astype(float).mean(axis=2)[: SIZE[1] // 2]
    behind = render(preset_values("low-sun-halo", sun_azimuth=188.0), SIZE).astype(float).mean(axis=2)[: SIZE[1] // 2]
    # Measured: brightest 251 with the sun ahead, 216 with it behind (99th percentiles 242 and 212).
    assert ahead.max() > 240 and ahead.max() > behind.max() + 20
