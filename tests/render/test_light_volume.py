"""Light in one fetch (``light_volume``): the optical depth toward the sun that a lit sample reads from
the light volume against a direct march of the same light steps, at random points of the layer near the
camera and far from it, and the frame with the volume against the frame without it."""

from __future__ import annotations

import numpy as np
import pytest

from playground.render.light_volume import light_volume_defines, near_texel
from playground.probe import evaluate
from helpers.render import fast_values, render, renderer

#: A small volume: 64 texels a side out to 30 km, finest within 3 km (texels of 124 m at the camera, 420 m
#: at 6 km; the default's 95 m and 240 m).
VOLUME = {"light_volume": True, "light_volume_size": 256, "light_volume_near": 4000.0, "max_distance": 80000.0,
          "coverage": 0.7, "camera_position": (0.0, 800.0, 0.0), "camera_target": (0.0, 4500.0, -15000.0)}


def _layer_points(rng, n: int, values, inner: float, outer: float) -> np.ndarray:
    """Random points of the layer between distances inner and outer of the camera along x or z (the
    camera's (x, z) is the volume's centre)."""
    d = rng.uniform(inner, outer, n) * rng.choice([-1.0, 1.0], n)
    across = rng.uniform(-outer, outer, n)
    x, z = np.where(rng.random(n) < 0.5, (d, across), (across, d))
    r = values["planet_radius"] + rng.uniform(values["cloud_bottom"], values["cloud_top"], n)
    return np.stack([x, np.sqrt(r * r - x * x - z * z) - values["planet_radius"], z], 1)


def optical_depths(values, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(from the volume, by the direct march) at the points p, as the last frame saw the clouds."""
    r = renderer()
    render(values, (16, 16))
    uniforms, textures, defines = r.bindings()
    args = dict(includes=["lighting/sun.glsl", "lighting/light_volume.glsl"], uniforms=uniforms, textures=textures,
                defines={**defines, **light_volume_defines()}, x=p[:, 0], y=p[:, 1], z=p[:, 2])
    got = evaluate("lightOpticalDepth(vec3(x, y, z), sunDirection(), FULL_DETAIL)", **args)
    want = evaluate("marchOpticalDepth(vec3(x, y, z), sunDirection(), true, u_lightSteps, FULL_DETAIL)", **args)
    return got, want


@pytest.mark.parametrize("band, bounds", [
    # Within 6 km of the camera (texels of 95 to 240 m). Measured (686 points lit through cloud): the
    # sunlight's transmittance within 0.0071 on average and 0.0061 at the 95th percentile, the optical
    # depth within 4.1 % (median; the largest difference, 5.1, at a cloud's edge, where a texel's
    # neighbour sees another cloud). The nearest wrong codes: the slice below alone, no interpolation
    # through the height, 0.0126, 0.0109 and 9.1 %; the volume's march from the first step, counting the
    # exact near step twice, 0.028, 0.20 and 58 %; the slices read as an unwarped grid, 0.077, 0.86, 39 %.
    ((0.0, 6000.0), (0.010, 0.009, 0.065)),
    # 15 to 30 km away (texels of 450 to 800 m, where a pixel spans 50 to 100 m and the clouds are
    # small on screen). Measured: 0.020, 0.088 and 9.2 %; the slice below alone 0.030, 0.18 and 16.7 %;
    # the near step twice 0.050, 0.42 and 59 %; unwarped 0.10, 0.99 and 37 %.
    ((15000.0, 30000.0), (0.025, 0.13, 0.13)),
], ids=["near", "far"])
def test_the_volume_gives_the_direct_marchs_optical_depth_toward_the_sun(band, bounds):
    values = fast_values(**VOLUME)
    got, want = optical_depths(values, _layer_points(np.random.default_rng(3), 4096, values, *band))
    lit = want > 0.05
    assert lit.sum() > 500  # the light crosses cloud
    dt = np.abs(np.exp(-got) - np.exp(-want))  # the sunlight's transmittance, what the image sees
    relative = np.median(np.abs(got - want)[lit] / want[lit])
    mean, p95, most = bounds
    assert dt.mean() < mean and np.percentile(dt, 95) < p95 and relative < most, \
        (dt.mean(), np.percentile(dt, 95), relative)


def test_the_volume_reaches_every_sample_and_its_centre_follows_the_camera_by_whole_steps():
    from playground.render.light_volume import ORIGIN_STEP_TEXELS, light_volume_origin
    from playground.schema import light_volume_warp

    values = fast_values(**VOLUME)
    a, big_l = values["light_volume_near"], light_volume_warp(values)
    assert a * (np.exp(big_l) - 1.0) == pytest.approx(values["max_distance"], rel=1e-12)  # s = 1: max_distance
    texel = near_texel(values)
    assert texel == pytest.approx(2.0 * a * big_l / values["light_volume_size"])  # dx/ds at 0, times 2 / size
    step = ORIGIN_STEP_TEXELS * texel  # the centre moves in whole steps of texels, not with every move
    moved = fast_values(**{**VOLUME, "camera_position": (0.4 * step, 800.0, -2.6 * step)})
    assert light_volume_origin(moved) == pytest.approx((0.0, -3.0 * step))
    nudged = fast_values(**{**VOLUME, "camera_position": (0.4 * step + 3.0 * texel, 800.0, -2.6 * step)})
    assert light_volume_origin(nudged) == light_volume_origin(moved)


def test_the_frame_with_the_volume_matches_the_frame_without_it():
    from playground.bench.ladder import rmse

    view = dict(step_growth=0.03, nearest_probe=False)  # the steps and the probe the bound was measured at
    marched = render(fast_values(light_volume=False, **view), (64, 36))
    volume = render(fast_values(light_volume=True, **view), (64, 36))
    assert rmse(volume, marched) < 0.0047
    # Measured: RMSE 0.0044 (47.1 dB, largest difference 22/255; the far samples differ the most: the
    # volume holds all the light steps at full detail where the march far away takes fewer, by the level of
    # detail). The nearest wrong codes: the slices read as an unwarped grid, 0.0049; the slice below
    # alone, 0.0058; the near step counted twice, 0.0096.
