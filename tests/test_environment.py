"""The world around the clouds: the cloud shadow map, the ground, light shafts and aerial perspective.

References are independent of the passes under test: a fine direct march toward the sun
through the same density (tests/glsl/direct_sun_march.glsl) for the shadow map, the
closed-form Lambertian ground for the ground.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from playground.probe import evaluate
from render_helpers import fast_values, renderer

TESTS_GLSL = Path(__file__).resolve().parent / "glsl"


def probe(r, expression: str, includes, **inputs) -> np.ndarray:
    uniforms, textures, defines = r.bindings()
    try:
        return evaluate(expression, includes=includes, include_dirs=[TESTS_GLSL], uniforms=uniforms,
                        textures=textures, defines=defines, **inputs)
    finally:
        r.ctx.detect_framebuffer(0).use()


SHADOW = dict(coverage=0.6, shadow_map_size=32, shadow_extent=8000.0, shadow_steps=48, sun_elevation=40.0)


@pytest.fixture(scope="module")
def shadowed():
    r = renderer()
    values = fast_values(**SHADOW)
    r.render(values, (16, 16))
    return r, values


def test_the_shadow_map_gives_the_ground_the_transmittance_of_a_direct_march(shadowed):
    """At the ground points of texel centres, exp(-tau) from the map (48 steps a ray) against a
    1024-step march from the point toward the sun through the same density. Measured: mean
    error 0.0024, worst 0.09 (a cloud edge the coarser march steps over), 30 % of the points
    shadowed. Planted: the map's optical depth 20 % low gives mean 0.0081; its rays a
    half texel off gives mean 0.066 and worst 0.99."""
    r, values = shadowed
    i, j = np.meshgrid(np.arange(32.0), np.arange(32.0))
    i, j = i.ravel(), j.ravel()
    got = probe(r, "cloudShadow(shadowTexelPoint(i, j, 0.0))",
                ["direct_sun_march.glsl", "shadow/cloud_shadow.glsl"], i=i, j=j)
    want = probe(r, "directSunTransmittance(shadowTexelPoint(i, j, 0.0), 1024)", ["direct_sun_march.glsl"], i=i, j=j)
    assert 0.15 < np.mean(want < 0.95) < 0.9  # the region holds both shadow and light
    error = np.abs(got - want)
    assert error.mean() < 0.005 and error.max() < 0.15, (error.mean(), error.max())


def test_the_shadow_map_inside_the_layer_follows_the_beer_shadow_map_approximation(shadowed):
    """Mid-layer the map's tau = min(tau_max, g (d - d_front)) assumes a mean extinction over
    the cloud's span: measured mean error 0.016 (worst 0.62 where a ray crosses two clouds)."""
    r, values = shadowed
    i, j = np.meshgrid(np.arange(32.0), np.arange(32.0))
    i, j = i.ravel(), j.ravel()
    h = 0.5 * (values["cloud_bottom"] + values["cloud_top"])
    got = probe(r, "cloudShadow(shadowTexelPoint(i, j, h))", ["direct_sun_march.glsl", "shadow/cloud_shadow.glsl"],
                i=i, j=j, h=h)
    want = probe(r, "directSunTransmittance(shadowTexelPoint(i, j, h), 1024)", ["direct_sun_march.glsl"],
                 i=i, j=j, h=h)
    assert np.abs(got - want).mean() < 0.03
