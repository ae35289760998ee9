"""Shape terms of the cloud model (domes, anvils) and of its lighting (powder), probed and rendered.

The cross-sections are the area of density > 0 over a fixed x, z grid at one altitude,
counted on the probed cloudDensity; the references are the same counts at other heights
or with the term at its neutral value."""

import numpy as np
import pytest

from playground import schema
from playground.render.noise import NoiseTextures
from playground.probe import context, evaluate

from helpers.render import fast_values

#: A layer of cumulus whose height gradient is flat from 5 % to 95 % of the layer, so that
#: without shaping nothing but the base noise changes the cross-section with height.
FLAT_CUMULUS = dict(cloud_type=1.0, type_variation=0.0, cumulus_gradient=(0.0, 0.05, 0.95, 1.0), coverage=0.4)


@pytest.fixture(scope="module")
def noise():
    tex = NoiseTextures.create(context(), fast_values())
    yield tex
    tex.release()


def cross_section(noise, values, h, n=120):
    """The fraction of an n x n grid over one coverage tile where cloudDensity > 0 at height fraction h."""
    R = values["planet_radius"]
    altitude = values["cloud_bottom"] + h * (values["cloud_top"] - values["cloud_bottom"])
    half = values["coverage_scale"] / 2
    x, z = np.meshgrid(np.linspace(-half, half, n, endpoint=False), np.linspace(-half, half, n, endpoint=False))
    x, z = x.ravel(), z.ravel()
    y = np.sqrt((R + altitude) ** 2 - x**2 - z**2) - R  # on the sphere of that altitude
    uniforms = {**schema.uniforms(values), "u_time": 0.0, "u_detailMean": noise.detail_mean,
                "u_detailMinimum": noise.detail_minimum}
    textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather}
    rho = evaluate("cloudDensity(vec3(x, y, z))", includes=["model/density.glsl"], uniforms=uniforms,
                   textures=textures, defines=schema.defines(values), x=x, y=y, z=z)
    return float(np.mean(rho > 0.0))


def test_coverage_shape_closes_cumulus_into_domes(noise):
    shaped = fast_values(**FLAT_CUMULUS, coverage_shape=0.3)
    plain = fast_values(**FLAT_CUMULUS, coverage_shape=0.0)
    mid, top = cross_section(noise, shaped, 0.5), cross_section(noise, shaped, 0.9)
    # Measured: 0.0425 -> 0.0060 (0.14x). Planted bug, the threshold rising downward
    # (s (1 - h)^2): the top grows, 0.0425 -> 0.0724 (1.7x).
    assert top < 0.5 * mid, (mid, top)
    plain_mid, plain_top = cross_section(noise, plain, 0.5), cross_section(noise, plain, 0.9)
    # Neutral, the base noise alone: measured 0.0700 -> 0.0736 (1.05x). Planted bug, the
    # shaping applied at coverage_shape 0 too (s replaced by 0.3): 0.0425 -> 0.0060 (0.14x).
    assert plain_top > 0.9 * plain_mid, (plain_mid, plain_top)
    assert plain_mid > 0.02  # there is cloud to measure (measured 0.07)


def test_anvil_bias_spreads_the_top_of_tall_clouds(noise):
    anvil = fast_values(**FLAT_CUMULUS, coverage_shape=0.3, anvil_bias=1.0)
    two_thirds, top = cross_section(noise, anvil, 2 / 3), cross_section(noise, anvil, 0.9)
    # Measured: 0.0502 at two-thirds, 0.300 near the top (6x). Planted bug, the exponent
    # above 1 (1 + 0.75 b ramp): 0.0167 -> 0.0, narrower.
    assert top > 2.0 * two_thirds, (two_thirds, top)
    domes = fast_values(**FLAT_CUMULUS, coverage_shape=0.3, anvil_bias=0.0)
    # Without the anvil the same clouds narrow (measured 0.0298 -> 0.0060).
    assert cross_section(noise, domes, 0.9) < cross_section(noise, domes, 2 / 3)


def without_powder(tmp_path):
    """A copy of the shader library whose march calls no powder term: the image before it."""
    import re
    import shutil

    from playground import GLSL_ROOT

    root = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, root)
    frag = root / "render/clouds.frag"
    text, count = re.subn(r"powdered\((scatteringOctavesFromPhases\([^()]*\)), rho\)", r"\1", frag.read_text())
    assert count == 4  # the final, single and multiple views, and ms_model = slab's octaves
    frag.write_text(text)
    return root


@pytest.mark.parametrize("view", ["final", "single", "multiple"])
def test_powder_zero_leaves_the_image_bit_identical(tmp_path, view):
    from playground.render.renderer import Renderer
    from helpers.render import renderer

    values = fast_values(powder=0.0, view=view, coverage=0.6)
    plain = Renderer(context(), glsl_root=without_powder(tmp_path))
    try:
        plain.render(values, (48, 27))
        want = plain.read_float("clouds")
    finally:
        plain.release()
    r = renderer()
    r.render(values, (48, 27))
    got = r.read_float("clouds")
    assert np.any(want[..., :3] > 0)  # there is sunlit cloud in the frame
    # Bit for bit. Planted bug, powdered() without its u_powder > 0 guard (mix(1, P, 0) * x):
    # still identical on llvmpipe, so the guard is belt and braces; planted bug, the
    # factor's 1 replaced by 0.999 and applied always: 1806 of 5184 values differ.
    np.testing.assert_array_equal(got, want)


def test_powder_darkens_thin_cloud_by_schneiders_factor():
    rho = np.linspace(0.0, 2.0, 41)
    for amount in (0.0, 0.4, 1.0):
        got = evaluate("powdered(3.0, rho)", includes=["lighting/cloud_phase.glsl"], rho=rho,
                       uniforms={"u_powder": amount})
        want = 3.0 * ((1 - amount) + amount * (1 - np.exp(-2 * rho)))
        # exp's float error only; planted bug, exp(-rho): 0.30 off.
        np.testing.assert_allclose(got, want, atol=1e-5)


def test_powder_leaves_the_ambient_light_alone():
    from helpers.render import render

    ambient = [render(fast_values(powder=p, view="ambient", coverage=0.6)) for p in (0.0, 1.0)]
    single = [render(fast_values(powder=p, view="single", coverage=0.6)) for p in (0.0, 1.0)]
    np.testing.assert_array_equal(ambient[0], ambient[1])
    # The sun's light falls: measured mean 8-bit grey 9.90 -> 2.03 at powder 1 (with the
    # ambient view unchanged, bit for bit, above).
    assert single[1].mean() < single[0].mean() - 1.0, (single[0].mean(), single[1].mean())


@pytest.mark.parametrize("shape, anvil", [(0.9, 1.0), (0.9, 0.5), (0.3, 0.0)])
def test_shaped_coverage_bound_holds_over_every_height_interval(shape, anvil):
    """The path tracer's majorant takes shapedCoverageBound(c, lo, hi) as the most coverage over
    [lo, hi]. With the anvil the domes' threshold gives way above 0.6 h (it rises, falls and rises
    again), so the bound is checked against a dense scan of shapedCoverage over each interval."""
    rng = np.random.default_rng(7)
    n = 4000
    c = rng.uniform(0.0, 1.0, n)
    lo = rng.uniform(0.0, 1.0, n)
    hi = np.minimum(lo + rng.uniform(0.0, 0.5, n), 1.0)
    values = fast_values(coverage_shape=shape, anvil_bias=anvil)
    uniforms, defines = schema.uniforms(values), schema.defines(values)
    bound = evaluate("shapedCoverageBound(c, lo, hi)", includes=["model/shape.glsl"], uniforms=uniforms,
                     defines=defines, c=c, lo=lo, hi=hi)
    worst = np.full(n, -1.0)
    for t in np.linspace(0.0, 1.0, 33):  # 33 heights across each interval, its ends included
        h = lo + t * (hi - lo)
        worst = np.maximum(worst, evaluate("shapedCoverage(c, h)", includes=["model/shape.glsl"],
                                           uniforms=uniforms, defines=defines, c=c, h=h))
    # Measured: no violation (least margin 0 at the ends). Planted bug, the threshold's least value
    # taken at 0.9 h (its local minimum lies just below 0.9 when anvil_bias < 1): violations at
    # (0.9, 0.5); the threshold at lo alone (the bound before the anvil gave way): violations at both.
    assert np.all(bound >= worst - 1e-6), (int(np.sum(bound < worst - 1e-6)), float(np.max(worst - bound)))
