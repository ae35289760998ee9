"""Light in one fetch (``light_volume``): the optical depth toward the sun that a lit sample reads from
the light volume against a direct march of the same light steps, at random points of the layer, and
the frame with the volume against the frame without it."""

from __future__ import annotations

import numpy as np

from playground.light_volume import light_volume_defines
from playground.probe import evaluate
from render_helpers import fast_values, render, renderer

#: A small volume over a small region: 48 texels a side over 12 km (250 m texels, the default's 312 m).
VOLUME = {"light_volume": True, "light_volume_size": 48, "light_volume_extent": 6000.0, "coverage": 0.7,
          "camera_position": (0.0, 800.0, 0.0), "camera_target": (0.0, 4500.0, -15000.0)}


def _layer_points(rng, n: int, values) -> np.ndarray:
    """Random points of the layer over the volume's region (the camera's (x, z) is its centre)."""
    e = 0.95 * values["light_volume_extent"]
    x, z = rng.uniform(-e, e, n), rng.uniform(-e, e, n)
    r = values["planet_radius"] + rng.uniform(values["cloud_bottom"], values["cloud_top"], n)
    return np.stack([x, np.sqrt(r * r - x * x - z * z) - values["planet_radius"], z], 1)


def optical_depths(values, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(from the volume, by the direct march) at the points p, as the last frame saw the clouds."""
    r = renderer()
    render(values, (16, 16))
    uniforms, textures, defines = r.bindings()
    args = dict(includes=["lighting/sun.glsl", "lighting/light_volume.glsl"], uniforms=uniforms, textures=textures,
                defines={**defines, **light_volume_defines()}, x=p[:, 0], y=p[:, 1], z=p[:, 2])
    got = evaluate("lightOpticalDepth(vec3(x, y, z), sunDirection(), u_lightSteps, FULL_DETAIL)", **args)
    want = evaluate("marchOpticalDepth(vec3(x, y, z), sunDirection(), true, u_lightSteps, FULL_DETAIL)", **args)
    return got, want


def test_the_volume_gives_the_direct_marchs_optical_depth_toward_the_sun():
    values = fast_values(**VOLUME)
    got, want = optical_depths(values, _layer_points(np.random.default_rng(3), 4096, values))
    lit = want > 0.05
    assert lit.sum() > 500  # the light crosses cloud
    dt = np.abs(np.exp(-got) - np.exp(-want))  # the sunlight's transmittance, what the image sees
    relative = np.median(np.abs(got - want)[lit] / want[lit])
    # The tolerance: the sunlight's transmittance within 0.012 on average and 0.022 at the 95th
    # percentile, the optical depth within 8 % (median) where it is above 0.05.
    assert dt.mean() < 0.012 and np.percentile(dt, 95) < 0.022 and relative < 0.08, \
        (dt.mean(), np.percentile(dt, 95), relative)
    # Measured (761 points lit through cloud): 0.0091, 0.0153 and 4.7 % (the largest difference, 0.91,
    # at a cloud's edge, where a texel's neighbour 250 m away sees another cloud). With the slice below
    # alone, no interpolation through the height (the nearest wrong code): 0.0161, 0.0306 and 11.6 %;
    # with the volume's march from the first step, counting the exact near step twice: 0.0296, 0.207
    # and 56.8 %.


def test_the_frame_with_the_volume_matches_the_frame_without_it():
    from playground.bench import rmse

    marched = render(fast_values(light_volume=False), (64, 36))
    volume = render(fast_values(light_volume=True), (64, 36))
    assert rmse(volume, marched) < 0.0045
    # Measured: RMSE 0.0037 (48.7 dB, largest difference 23/255). With the slice below alone: 0.0050; with
    # the near step counted twice: 0.0090.
