"""The bounded height (``height_bound``): above render/march.glsl's densityTop the cheap samples' density
bound is at most skip_density at random points of the layer under the worst weather map (coverage noise 1
everywhere), the top is not far above the highest point where the bound exceeds it, and the bounded
march renders the frame of the whole layer's."""

from __future__ import annotations

import moderngl
import numpy as np
import pytest

from playground import presets, schema
from playground.render.noise import NoiseTextures
from playground.probe import context, evaluate
from helpers.render import fast_values

#: The cheap samples' bound, as the march computes it (render/clouds.frag's cheapDensity).
BOUND = "densityBound(baseDensity(vec3(x, y, z), dimensionalProfile(vec3(x, y, z))), layerFraction(vec3(x, y, z)))"


def _full_coverage_map(ctx, size: int = 16):
    """A weather map whose coverage noise and type noise are 1 everywhere: the densest the model allows."""
    tex = ctx.texture((size, size), 4, np.full((size, size, 4), 255, np.uint8).tobytes())
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = True
    return tex


def _probe(values, expression, **inputs):
    ctx = context()
    noise = NoiseTextures.create(ctx, values)
    weather = _full_coverage_map(ctx)
    try:
        uniforms = {**schema.uniforms(values), "u_time": 0.0, "u_windOffset": (0.0, 0.0, 0.0),
                    "u_detailMinimum": noise.detail_minimum, "u_detailMaximum": noise.detail_maximum,
                    "u_detailMean": noise.detail_mean}
        textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": weather}
        return evaluate(expression, includes=["render/march.glsl"], uniforms=uniforms, textures=textures,
                        defines=schema.defines(values), **inputs)
    finally:
        weather.release()
        noise.release()


@pytest.mark.parametrize("changes", [
    {},                                                          # the defaults: billows, domes
    {"coverage": 0.9, "coverage_softness": 0.2, "anvil_bias": 0.8, "skip_density": 0.0},
    {"detail_billow_height": 0.0, "erosion": 0.9, "skip_density": 0.1, "cloud_type": 1.0},
], ids=["defaults", "anvils-at-0", "no-billows"])
def test_above_the_density_top_the_bound_is_at_most_skip_density(changes):
    values = fast_values(**changes)
    threshold = values["skip_density"]
    top = float(_probe(values, "densityTop(t)", t=threshold)[0])
    rng = np.random.default_rng(5)
    n = 8192
    bottom, height = values["cloud_bottom"], values["cloud_top"] - values["cloud_bottom"]
    h = rng.uniform(top - 0.25, 1.0, n)
    x, z = rng.uniform(-30000, 30000, n), rng.uniform(-30000, 30000, n)
    bound = _probe(values, BOUND, x=x, y=bottom + h * height, z=z)
    above = h >= top
    assert above.sum() > 1000 and (~above).sum() > 1000
    assert bound[above].max() <= threshold + 1e-6, f"{(bound[above] > threshold).sum()} points above the top exceed it"
    # Not far above where the bound can exceed the threshold: the top is the profile's, with N <= 1
    # (the base noise's largest value is below 1, and the domes narrow the top).
    highest = h[bound > threshold].max()
    assert top - highest < 0.08, (top, highest)
    # Measured (defaults, anvils-at-0, no-billows): tops 0.814, 0.846, 0.735, above which the largest
    # bound is 0 (thresholds 0.02, 0, 0.1); the highest exceeding points 0.750, 0.801, 0.693 (gaps 0.064,
    # 0.045, 0.043). With the fall inverted at the level rather than at 1 - level (the nearest wrong
    # code) the tops are 0.588, 0.556, 0.667 and 1084, 2193, 0 points above them exceed the threshold,
    # by up to 0.36, 0.73; with the detail's erosion left out of b* the gaps are 0.148, 0.151, 0.155.



def _cumulus(**changes):
    from helpers.render import FAST
    return schema.override(presets.values_for("cumulus"), {**FAST, **changes}, "test")


#: The preset's view, from below the layer, where most rays leave through its top.
FROM_BELOW = {}


def _converged(values, size=(64, 36)):
    """The window's converged image, as floats."""
    from helpers.render import renderer
    r = renderer()
    for frame in range(int(values["taa_frames"])):
        r.render(values, size, frame=frame)
    return r.read_float("resolved")[..., :4].astype(np.float64)


def test_the_bounded_march_renders_the_whole_layers_frame():
    """The march ends at the bounded top and keeps its start: the same steps up to there, none after."""
    on = _converged(_cumulus(**FROM_BELOW))
    off = _converged(_cumulus(**FROM_BELOW, height_bound=False))
    rmse = float(np.sqrt(np.mean((on - off) ** 2)))
    assert rmse < 1e-3, rmse
    # Measured: RMSE 0 (the images are the same; the march takes 7.0 long steps a pixel against 8.1).
    # With densityTop at most 0.5 (a top that cuts the clouds' upper part, the nearest wrong code) the
    # RMSE is 0.021 and the largest difference 0.54.
