"""The detail noise's terms (model/detail.glsl): wisps and billows by height, the curl field,
and the level of detail by distance (render/lod.glsl).

References are numpy's: the baked textures' texels read back on the host, the curl field's
own wrapped differences, and full-detail renders of the same frame."""

import numpy as np
import pytest

from playground import schema
from playground.render.noise import NoiseTextures, bake_arrays, detail_fbm
from playground.probe import context, evaluate

from helpers.render import fast_values, render


@pytest.fixture(scope="module")
def noise():
    tex = NoiseTextures.create(context(), fast_values())
    yield tex
    tex.release()


def probe_detail(noise, values, expression, includes=("model/density.glsl",), **inputs):
    uniforms = {**schema.uniforms(values), "u_time": 0.0, "u_detailMean": noise.detail_mean,
                "u_detailMinimum": noise.detail_minimum, "u_detailMaximum": noise.detail_maximum,
                "u_detailFrequency": int(values["detail_frequency"]), "u_renderScale": 1.0}
    uniforms.update(inputs.pop("extra_uniforms", {}))
    textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather,
                "u_curlNoise": noise.curl}
    return evaluate(expression, includes=list(includes), uniforms=uniforms, textures=textures,
                    defines=schema.defines(values), **inputs)


# -- the curl field ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def curl():
    """The baked curl field's two components in [-1, 1], (w, u, 2)."""
    return bake_arrays(context(), fast_values())["curl"][..., :2].astype(np.float64) / 127.5 - 1.0


def test_the_curl_field_tiles(curl):
    for axis in (0, 1):
        inside = np.abs(np.diff(curl, axis=axis))               # neighbours inside the tile
        across = np.abs(curl.take([0], axis) - curl.take([-1], axis))  # the last texel's wrapped neighbour
        # Measured: across the wrap at most 0.21 and 0.11 against 0.43 inside (means 0.049 and
        # 0.028 against 0.083 and 0.086). Planted bug, the stream function read at 1.1 uv (not
        # tiling): 1.18 across the wrap against 0.46 inside.
        assert across.max() <= 1.25 * inside.max(), (axis, across.max(), inside.max())
        assert across.mean() <= 1.5 * inside.mean(), (axis, across.mean(), inside.mean())


def test_the_curl_field_is_divergence_free_and_swirls(curl):
    vx, vz = curl[..., 0], curl[..., 1]  # along u (x, the texture's columns) and w (z, its rows)
    ddu = lambda f: (np.roll(f, -1, 1) - np.roll(f, 1, 1)) / 2  # noqa: E731  wrapped central differences
    ddw = lambda f: (np.roll(f, -1, 0) - np.roll(f, 1, 0)) / 2  # noqa: E731
    divergence = np.abs(ddu(vx) + ddw(vz)).mean()
    vorticity = np.abs(ddu(vz) - ddw(vx)).mean()
    # Measured: divergence 0.010 against vorticity 0.168 (0.06x). Planted bug, the field
    # the gradient instead of its rotation (v = (du, dw)): divergence 0.168, vorticity 0.010.
    assert divergence < 0.2 * vorticity, (divergence, vorticity)
    assert np.abs(curl).max() > 0.9  # stretched to fill the range (measured 1.0)


# -- wisps and billows --------------------------------------------------------------------------

def texel_centres(noise, values, altitude):
    """Points at detail texel centres (so that the trilinear fetch is the texel) at one altitude,
    with their texel indices (z, y, x)."""
    size = noise.detail.size[0]
    scale = values["detail_scale"]
    j = int(np.floor(altitude / scale * size))  # the texel row holding that altitude
    y = (j + 0.5) / size * scale
    i = np.arange(0, size, 3)
    ix, iz = np.meshgrid(i, i)
    x, z = (ix.ravel() + 0.5) / size * scale, (iz.ravel() + 0.5) / size * scale
    # On the sphere of radius R + y the altitude at x, z is y, as layerFraction reads it;
    # on the plane y it would be a few centimetres lower, which moves no texel.
    return dict(x=x, y=np.full_like(x, y), z=z), (iz.ravel(), j % size, ix.ravel())


@pytest.mark.parametrize("where, expected", [("base", "inverse"), ("top", "itself"), ("halfway", "half")])
def test_the_detail_blends_from_its_inverse_at_the_base_to_itself_at_the_billow_height(noise, where, expected):
    values = fast_values(detail_billow_height=0.4, cloud_bottom=1500.0, cloud_top=4000.0, detail_scale=900.0)
    # Height fractions -0.12, 0.6 and 0.2 (half of each), at the nearest texel row.
    altitude = {"base": 1200.0, "top": 1500.0 + 0.6 * 2500.0, "halfway": 1500.0 + 0.2 * 2500.0}[where]
    pts, idx = texel_centres(noise, values, altitude)
    h = (pts["y"][0] - 1500.0) / 2500.0
    got = probe_detail(noise, values, "detailErosion(vec3(x, y, z))", **pts)
    d = detail_fbm(bake_arrays(context(), values)["detail"])[idx]
    w = np.clip(h / 0.4, 0.0, 1.0)
    reference = {"inverse": 1.0 - d, "itself": d, "half": (1 - w) * (1 - d) + w * d}[expected]
    if expected == "half":
        assert 0.3 < w < 0.7  # the texel row sits near the halfway height
    # Measured: at most 7e-8 off at the base and the top, 1.3e-5 halfway (weight 0.497).
    # Planted bug, the blend's ends swapped (mix(d, 1 - d, ..)): 0.25 off at the base and top.
    np.testing.assert_allclose(got, reference, atol=2e-3)
    assert np.ptp(d) > 0.15  # the texels differ (measured 0.24)


def test_billows_off_is_the_plain_detail(noise):
    values = fast_values(detail_billow_height=0.0, curl_strength=0.0)
    pts, idx = texel_centres(noise, values, 1200.0)
    got = probe_detail(noise, values, "detailErosion(vec3(x, y, z))", **pts)
    d = detail_fbm(bake_arrays(context(), values)["detail"])[idx]
    # Measured: at most 7e-8 off. Planted bug, DETAIL_BILLOWS derived on at 0 too (h / 0 below the
    # base gives the inverse): 0.25 off.
    np.testing.assert_allclose(got, d, atol=2e-3)


def test_the_cheap_bound_holds_with_billows_and_curl(noise):
    """The skipped samples' bound (detailMinimumAt) stays below every detail value at its height."""
    values = fast_values(detail_billow_height=0.5, curl_strength=0.6)
    rng = np.random.default_rng(3)
    n = 4000
    x, z = rng.uniform(-3000, 3000, n), rng.uniform(-3000, 3000, n)
    y = rng.uniform(values["cloud_bottom"] - 100, values["cloud_top"], n)
    both = probe_detail(noise, values, "vec2(detailErosion(vec3(x, y, z)), detailMinimumAt(layerFraction(vec3(x, y, z))))",
                        x=x, y=y, z=z)
    # Measured: the detail at least 0.00024 above its bound (4000 samples). Planted bug, the
    # bound the blended least value alone (billowed(u_detailMinimum, h)): the detail 0.45 below it.
    assert np.all(both[:, 0] >= both[:, 1] - 1e-6), float((both[:, 0] - both[:, 1]).min())


# -- level of detail by distance ----------------------------------------------------------------

def far_ray_densities(noise, lod):
    """cloudDensity at 40000 points along far rays (20 to 60 km, 1 to 3.5 degrees up) of a
    640x360 frame, at the level of detail the march gives each point's distance."""
    values = fast_values(lod=lod)
    rng = np.random.default_rng(5)
    n = 40000
    t, az, el = rng.uniform(20000, 60000, n), rng.uniform(-0.6, 0.6, n), rng.uniform(0.02, 0.06, n)
    d = np.stack([np.sin(az) * np.cos(el), np.sin(el), -np.cos(az) * np.cos(el)], 1)
    p = np.asarray(values["camera_position"]) + d * t[:, None]
    return probe_detail(noise, values, "cloudDensity(vec3(x, y, z), noiseLod(t))", includes=("render/lod.glsl",),
                        x=p[:, 0], y=p[:, 1], z=p[:, 2], t=t, extra_uniforms={"u_resolution": (640.0, 360.0)})


def test_the_level_of_detail_keeps_the_mean_density_of_far_rays(noise):
    on, off = far_ray_densities(noise, True), far_ray_densities(noise, False)
    # Measured: 0.00495 against 0.00515 (-3.8 %). Planted bug, the detail faded to 1 instead of
    # its mean (mix(d, 1, fade)): 0.00396 (-23 %).
    assert abs(on.mean() / off.mean() - 1.0) < 0.1, (on.mean(), off.mean())
    assert np.mean(off > 0) > 0.02  # the rays cross cloud (measured 4.7 % of the points)


def transmittance_grain(lod):
    """Variance of the transmittance's differences between horizontal neighbours, summed over
    rows 10-19 of a 64x36 density view (the clouds 5 to 15 km away, where at this size a pixel
    spans the detail's cells)."""
    values = fast_values(lod=lod, view="density", camera_position=(-2500.0, 800.0, 0.0),
                         camera_target=(-2500.0, 4500.0, -15000.0))
    transmittance = 1.0 - render(values, size=(64, 36)).astype(np.float64)[..., 0] / 255.0
    return sum(float(np.var(np.diff(transmittance[row]))) for row in range(10, 20))


def test_the_level_of_detail_smooths_the_far_band():
    on, off = transmittance_grain(True), transmittance_grain(False)
    # Measured: 0.305 against 0.465 (0.66x). Planted bug, noiseLod giving full detail at every
    # distance: 1.0x.
    assert on < 0.8 * off, (on, off)
