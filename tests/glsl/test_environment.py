"""The world around the clouds: the cloud shadow map, the ground, light shafts and aerial perspective,
the look-up tables' caching, extreme cameras and the environment's parameters.

References are independent of the passes under test: a fine direct march toward the sun
through the same density (tests/fixtures/glsl/direct_sun_march.glsl) for the shadow map and the
ground's shadows; the closed-form Lambertian ground with the air's transmittance and single
scattering integrated in numpy (tests/helpers/atmosphere.py) for the ground, its sky light
and aerial perspective.
"""

from __future__ import annotations


import numpy as np
import pytest

from helpers import FIXTURES
from playground import schema
from playground.cli import main
from playground.probe import evaluate
from helpers.atmosphere import Air
from helpers.render import fast_values, renderer

TESTS_GLSL = FIXTURES / "glsl"


def probe(r, expression: str, includes, **inputs) -> np.ndarray:
    uniforms, textures, defines = r.bindings()
    try:
        return evaluate(expression, includes=includes, include_dirs=[TESTS_GLSL], uniforms=uniforms,
                        textures=textures, defines=defines, **inputs)
    finally:
        r.ctx.detect_framebuffer(0).use()


#: The near map alone (its tests measure it against the direct march over its whole region, the outer tenth
#: where the far map would blend in too).
SHADOW = dict(coverage=0.6, shadow_map_size=32, shadow_extent=8000.0, shadow_steps=48, sun_elevation=40.0,
              far_shadows=False)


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


def test_beyond_the_near_map_the_far_map_shadows_the_ground_as_a_direct_march_does(shadowed):
    """Ground points of the far map's texel centres outside the near map's region (and its blend): exp(-tau)
    from the maps against the 1024-step direct march through the model's full density. The far map reads a
    coarse density (its base at mip level 3, the detail's mean: shadow/shadow_map.glsl). Measured: mean
    error 0.053, 31 % of the points shadowed (0.0017 when it read the full density). Planted: no shadow
    beyond the near map (as before the far map), or the far map read with the near map's frame: mean
    error 0.26 either way."""
    r, near_only = shadowed
    values = fast_values(**{**SHADOW, "far_shadows": True, "far_shadow_extent": 32000.0, "far_shadow_map_size": 32})
    r.render(values, (16, 16))
    i, j = np.meshgrid(np.arange(32.0), np.arange(32.0))
    outside = np.maximum(np.abs(2 * (i + 0.5) / 32 - 1), np.abs(2 * (j + 0.5) / 32 - 1)) > 8000.0 / 32000.0 + 0.1
    i, j = i[outside], j[outside]
    got = probe(r, "cloudShadow(farShadowTexelPoint(i, j, 0.0))", ["direct_sun_march.glsl", "shadow/cloud_shadow.glsl"],
                i=i, j=j)
    want = probe(r, "directSunTransmittance(farShadowTexelPoint(i, j, 0.0), 1024)", ["direct_sun_march.glsl"], i=i, j=j)
    assert 0.15 < np.mean(want < 0.95) < 0.9
    assert np.abs(got - want).mean() < 0.1, np.abs(got - want).mean()
    r.render(near_only, (16, 16))  # the module's other tests read the fixture's frame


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


def test_the_shadow_map_front_is_where_the_ray_meets_cloud_not_a_sample_of_its_grid(shadowed):
    """d_front of every texel whose ray meets cloud against a 4096-step march along the same ray:
    the map's 48 samples sit at the same altitudes on every ray, so a front rounded to them puts
    whole rows of the clouds' sides at one front (horizontal bands of shadow). Measured: median
    error 0.0097 of the map's step (bisected); planted, the front rounded to the first dense
    sample's start (t - dt/2, the old code) gives 0.295."""
    r, values = shadowed
    i, j = np.meshgrid(np.arange(32.0), np.arange(32.0))
    i, j = i.ravel(), j.ravel()
    want = probe(r, "directFront(i, j, 4096)", ["direct_sun_march.glsl"], i=i, j=j)
    got = probe(r, "shadowMapFront(i, j)", ["direct_sun_march.glsl"], i=i, j=j)
    step = probe(r, "shadowRayLength(i, j)", ["direct_sun_march.glsl"], i=i, j=j) / values["shadow_steps"]
    met = want > 0.0
    assert met.mean() > 0.15, met.mean()
    error = np.median(np.abs(got[met] - want[met]) / step[met])
    assert error < 0.05, error


#: A low sun and a short light march: most of the sun's path through the layer lies past the march.
BEYOND = dict(SHADOW, sun_elevation=10.0, light_march_length=500.0, light_beyond_march=True)


def marched(point: str) -> str:
    """The light march's optical depth toward the sun from `point` (64 steps, full detail)."""
    return f"marchOpticalDepth({point}, sunDirection(), false, 64, FULL_DETAIL)"


def test_the_sun_past_the_light_march_is_the_shadow_maps_optical_depth_at_its_end():
    """Mid-layer points on the map's texel rays, sun 10 degrees up (a 7 km path through half the
    layer), a 500 m light march: exp(-(march + tau_shadow(p + L l))) against a 1024-step march
    across the whole layer. Measured: mean error 0.0112 (the map's mean extinction over a span);
    the march alone (light_beyond_march off) 0.0348; planted, the map read at p instead of the
    march's end (the march's cloud counted twice) 0.0250."""
    r = renderer()
    values = fast_values(**BEYOND)
    r.render(values, (16, 16))
    i, j = np.meshgrid(np.arange(32.0), np.arange(32.0))
    inputs = dict(i=i.ravel(), j=j.ravel(), h=0.5 * (values["cloud_bottom"] + values["cloud_top"]))
    p = "shadowTexelPoint(i, j, h)"
    includes = ["direct_sun_march.glsl", "lighting/light_march.glsl", "lighting/light_beyond_march.glsl"]
    want = probe(r, f"directSunTransmittance({p}, 1024)", includes, **inputs)
    got = probe(r, f"exp(-({marched(p)} + beyondMarchOpticalDepth({p}, sunDirection())))", includes, **inputs)
    alone = probe(r, f"exp(-{marched(p)})", includes, **inputs)
    assert 0.15 < np.mean(want < 0.9) < 0.95, np.mean(want < 0.9)  # shadow and light both
    error, error_alone = np.abs(got - want).mean(), np.abs(alone - want).mean()
    assert error < 0.017 and error_alone > 2 * error, (error, error_alone)  # 0.0112; planted 0.0250


# ---- numpy helpers -------------------------------------------------------------------------------------

def sun_direction(values) -> np.ndarray:
    """The unit vector toward the sun: elevation above the horizon, azimuth clockwise from -z."""
    el, az = np.radians(values["sun_elevation"]), np.radians(values["sun_azimuth"])
    return np.array([np.sin(az) * np.cos(el), np.sin(el), -np.cos(az) * np.cos(el)])


def ground_points(R: float, x, z) -> np.ndarray:
    """Points on the planet's surface (centre (0, -R, 0)) above the plane points (x, z)."""
    x, z = np.asarray(x, float), np.asarray(z, float)
    y = -(x * x + z * z) / (np.sqrt(R * R - x * x - z * z) + R)  # sqrt(R^2 - x^2 - z^2) - R without cancellation
    return np.stack([x, y, z], -1)


def sun_illuminance(values) -> np.ndarray:
    return np.array(values["sun_color"], float) * values["sun_intensity"]


def probe_ground(r, points: np.ndarray) -> np.ndarray:
    """groundRadiance at each point, for the frame's sun, as (n, 3) float64."""
    x, y, z = points.T
    got = probe(r, "groundRadiance(vec3(px, py, pz), sunDirection())", ["lighting/ground.glsl"], px=x, py=y, pz=z)
    return got[:, :3].astype(np.float64)


def sky_term(r) -> np.ndarray:
    """The sky-ambient LUT's ground texel (2): the sky's irradiance on the ground over pi, per unit E."""
    return r.read_float("sky_ambient_lut")[0, 2, :3].astype(np.float64)


# ---- the ground ----------------------------------------------------------------------------------------

#: Ground points from the camera's foot out to 600 km, where the local normal leans 5.4 degrees.
#: The last lies 800 km toward the default sun's azimuth: a sun 5 degrees below the camera's horizon is above its own.
GROUND_X = np.array([0.0, 20e3, -60e3, 150e3, 300e3, 0.0, -250e3, 400e3])
GROUND_Z = np.array([0.0, -40e3, 10e3, 80e3, -200e3, 600e3, -450e3, 693e3])


@pytest.mark.parametrize("elevation", [35.0, 6.0, -5.0])
def test_the_clear_ground_is_lambertian_sunlight_through_the_air_plus_the_sky(elevation):
    """With no clouds, L = albedo / pi E cos(theta) T_atm + albedo E L_sky: cos from the local
    normal, T_atm by a 2000-step numpy integral of the air along the sun ray, L_sky the sky-ambient
    LUT's ground texel (checked against numpy on its own below). Bound 1e-3; measured worst
    relative error 6.0e-5 at 35 degrees, 9.8e-5 at 6 (the LUT's bilinear T), 6e-8 at -5.
    Planted in ground.glsl: the flat normal (0, 1, 0) gives 0.13 at 35 and 0.79 at 6 degrees;
    the sky term from texel 0 (the sky at the layer) instead of 2 gives 0.062 / 0.22 / 0.040;
    T_atm left out gives 0.51 / 1.8."""
    r = renderer()
    values = fast_values(coverage=0.0, sun_elevation=elevation)
    r.render(values, (8, 8))
    air = Air(values)
    p = ground_points(air.R, GROUND_X, GROUND_Z)
    n = (p - [0.0, -air.R, 0.0]) / air.R
    sun = sun_direction(values)
    cos = np.maximum(n @ sun, 0.0)
    T = air.transmittance_to_sun(p + n, sun, n=2000)  # 1 m up: the ray's start is unambiguously above the ground
    albedo, E = np.array(values["ground_albedo"]), sun_illuminance(values)
    sky = albedo * E * sky_term(r) * np.array(values["sky_ambient_tint"])
    want = albedo / np.pi * E * cos[:, None] * T + sky
    got = probe_ground(r, p)
    assert np.abs(got / want - 1).max() < 1e-3, np.abs(got / want - 1).max()
    if elevation < 0:  # below the horizon at the camera's foot: the sky's light alone
        np.testing.assert_allclose(got[0], sky, rtol=1e-5)


def test_the_ground_sky_term_is_the_cosine_weighted_sky_radiance_at_the_ground():
    """The sky-ambient LUT's texel 2 (E_sky / pi per unit E at the ground) against numpy: single
    scattering (the multiple-scattering LUT off) averaged over 200 cosine-weighted directions,
    each a 300-step integral with the sun's transmittance marched at every sample. Bound 2.5 %;
    measured 0.82 % worst (red: the Mie peak's share of the coarse hemisphere). Planted in
    sky_ambient_lut.frag: the texel taken at the middle of the layer gives 38 %; r = r2 instead
    of sqrt(r2) (directions no longer cosine-distributed) gives 16 %."""
    r = renderer()
    values = fast_values(coverage=0.0, sun_elevation=35.0, multiple_scattering_lut=False)
    r.render(values, (8, 8))
    air, sun = Air(values), sun_direction(values)
    k = 10
    sin2 = (np.arange(k) + 0.5) / k  # sin^2 of the angle to the zenith: cosine-weighted strata
    phi = 2 * np.pi * (np.arange(2 * k) + 0.5) / (2 * k)
    total = np.zeros(3)
    for s2 in sin2:
        for a in phi:
            d = np.array([np.sqrt(s2) * np.cos(a), np.sqrt(1 - s2), np.sqrt(s2) * np.sin(a)])
            total += air.single_scattering(np.array([0.0, 1.0, 0.0]), d, sun, n=300, n_sun=60)[0]
    want = total / (len(sin2) * len(phi))
    got = sky_term(r)
    assert np.abs(got / want - 1).max() < 0.025, got / want - 1


def shadow_texel_indices():
    """(i, j) of every texel of the 32x32 shadow map of SHADOW, flattened."""
    i, j = np.meshgrid(np.arange(32.0), np.arange(32.0))
    return i.ravel(), j.ravel()


def test_cloud_shadows_darken_the_ground_by_the_clouds_transmittance():
    """Ground points at the shadow map's 32x32 texel centres, coverage 0.6: where the 1024-step
    direct march toward the sun says T_clouds < 0.5 the mean ground radiance is below that where
    T_clouds > 0.95, by what docs/environment.md's ground predicts from the march's optical depth
    tau: the sunlight by max(exp(-tau), t_d) and the sky's by t_d, the two-stream transmittance
    t_d = 1 / (1 + 0.75 (1 - 0.85) tau cos(theta_s)) (Bohren 1987); with cloud_shadows off the
    shadowed points are as bright as the lit ones (the sun term is the same over 8 km).
    Measured (r, g, b): shadowed / lit = 0.675 against the prediction 0.675 (bound 0.03; 255
    shadowed and 716 lit points); with cloud_shadows off 0.9989 (bound 2e-3). Planted in
    ground.glsl: the direct beam alone, exp(-tau) (no diffuse light through the cloud), gives
    0.105, 0.151, 0.260; the cloud's shadow left out gives 0.999."""
    r = renderer()
    values = fast_values(**SHADOW)
    r.render(values, (16, 16))
    i, j = shadow_texel_indices()
    point = "shadowTexelPoint(i, j, 0.0)"
    march = probe(r, f"directSunTransmittance({point}, 1024)", ["direct_sun_march.glsl"], i=i, j=j).astype(np.float64)
    ground = probe(r, f"groundRadiance({point}, sunDirection())", ["direct_sun_march.glsl", "lighting/ground.glsl"],
                   i=i, j=j)[:, :3].astype(np.float64)
    dark, lit = march < 0.5, march > 0.95
    assert dark.sum() > 50 and lit.sum() > 50, (dark.sum(), lit.sum())
    sky = np.array(values["ground_albedo"]) * sun_illuminance(values) * sky_term(r)
    sun_lit = ground[lit].mean(0) - sky
    tau = -np.log(np.maximum(march[dark], 1e-30))
    diffuse = 1.0 / (1.0 + 0.75 * (1.0 - 0.85) * tau * np.sin(np.radians(values["sun_elevation"])))
    shade = np.maximum(march[dark], diffuse)
    predicted = (sky * diffuse.mean() + sun_lit * shade.mean()) / (sky + sun_lit)
    ratio = ground[dark].mean(0) / ground[lit].mean(0)
    assert np.all(ratio < 0.9) and np.abs(ratio - predicted).max() < 0.03, (ratio, predicted)

    r.render(fast_values(**{**SHADOW, "cloud_shadows": False}), (16, 16))
    free = probe(r, f"groundRadiance({point}, sunDirection())", ["direct_sun_march.glsl", "lighting/ground.glsl"],
                 i=i, j=j)[:, :3].astype(np.float64)
    np.testing.assert_allclose(free[dark].mean(0) / free[lit].mean(0), 1.0, atol=2e-3)


# ---- light shafts --------------------------------------------------------------------------------------

def aerial_lut(values) -> np.ndarray:
    r = renderer()
    r.render(values, (16, 9))
    return r.read_float("aerial_perspective_lut").astype(np.float64)


def test_light_shafts_change_nothing_under_a_clear_sky():
    """Coverage 0: the shadow map's optical depth is 0, V = exp(0) = 1, so the aerial-perspective
    LUT with light shafts equals it without, bit for bit (measured: 0 difference). Planted: the
    visibility 1 - cloudShadow(p) in sun_visibility.glsl (the opacity) differs by 0.037."""
    on = aerial_lut(fast_values(coverage=0.0, light_shafts=True))
    off = aerial_lut(fast_values(coverage=0.0, light_shafts=False))
    assert off[..., :3].max() > 1e-3  # the air does scatter
    np.testing.assert_array_equal(on, off)


#: A camera under an overcast deck (the preset's layer and density).
DECK = dict(coverage=1.0, coverage_softness=0.05, cloud_type=0.55, cloud_bottom=900.0, cloud_top=4200.0,
            density_multiplier=1.6, sun_elevation=50.0, camera_position=(0.0, 200.0, 0.0),
            camera_target=(0.0, 1000.0, -10000.0), shadow_map_size=32, shadow_extent=20000.0, shadow_steps=24)


def test_under_a_deck_the_air_scatters_the_little_light_the_deck_lets_through():
    """Under a complete deck the air's in-scattering with light shafts against without (the clear sky's):
    the sun's share is shadowed and the multiple scattering takes the deck's diffuse transmittance, so the
    median froxel keeps a tenth of it. Measured: median ratio 0.098 (the froxels in and above the deck,
    lit from above, up to 0.73). Planted: the multiple scattering unshadowed (as before, the clear sky's
    light under the deck: the overcast horizon's blue strip): median 0.40."""
    on = aerial_lut(fast_values(**DECK, light_shafts=True))
    off = aerial_lut(fast_values(**DECK, light_shafts=False))
    ratio = on[..., :3].sum(-1) / off[..., :3].sum(-1)
    assert np.median(ratio) < 0.2 and ratio.max() <= 1.0 + 1e-6, (np.median(ratio), ratio.max())


#: A camera under broken clouds looking toward a sun 10 degrees up: the shadow map covers the
#: air to the aerial-perspective LUT's far slice (32 km).
SHAFTS = dict(coverage=0.6, sun_elevation=10.0, sun_azimuth=0.0, camera_position=(-2500.0, 800.0, 0.0),
              camera_target=(-2500.0, 1500.0, -10000.0), shadow_map_size=32, shadow_extent=30000.0, shadow_steps=24)


def test_light_shafts_darken_the_air_in_the_clouds_shadows_only():
    """Through broken clouds the in-scattering (green) with light shafts is the unshadowed one
    times a visibility in [0, 1]: lower by more than 20 % in some froxels (the air in a cloud's
    shadow), equal in others (rays through lit air), never higher. The transmittance (alpha) is
    the air's alone. Measured: 12.8 % of the froxels lower by > 20 % (least ratio 0.26), 81 %
    equal to 1e-5, none above 1 + 1e-6. Planted in sun_visibility.glsl: returning 1 (the shafts
    ignored) gives 0 % lowered; 1 - cloudShadow(p) gives 0 % equal. The visibility squared
    passes: this test checks where the shafts act; how much is the shadow map's (the first
    tests here)."""
    on = aerial_lut(fast_values(**SHAFTS, light_shafts=True))
    off = aerial_lut(fast_values(**SHAFTS, light_shafts=False))
    ratio = on[..., 1] / off[..., 1]
    lowered, equal = np.mean(ratio < 0.8), np.mean(np.abs(ratio - 1) < 1e-5)
    assert lowered > 0.05 and equal > 0.3 and ratio.max() < 1 + 1e-6, (lowered, equal, ratio.max())
    np.testing.assert_array_equal(on[..., 3], off[..., 3])


# ---- aerial perspective --------------------------------------------------------------------------------
# Its identity at zero distance, aerialPerspective(uv, 0) == (0, 0, 0, 1), is
# test_atmosphere.py::test_aerial_perspective_is_the_identity_at_zero_distance.

def srgb_to_linear(code: np.ndarray) -> np.ndarray:
    """The sRGB transfer function's inverse (IEC 61966-2-1) of 8-bit codes."""
    c = np.asarray(code, float) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def camera_ray(values, size, column: int, row: int) -> np.ndarray:
    """The pinhole camera's ray through the centre of pixel (column, row), row 0 at the top."""
    position, target = np.array(values["camera_position"], float), np.array(values["camera_target"], float)
    forward = (target - position) / np.linalg.norm(target - position)
    up_hint = np.array([0.0, 0.0, -1.0]) if abs(forward[1]) > 0.999 else np.array([0.0, 1.0, 0.0])
    right = np.cross(forward, up_hint)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    w, h = size
    half = np.tan(np.radians(values["fov"]) / 2)
    x = ((column + 0.5) / w * 2 - 1) * w / h * half
    y = ((h - row - 0.5) / h * 2 - 1) * half
    d = forward + x * right + y * up
    return d / np.linalg.norm(d)


AERIAL_SIZE = (15, 15)  # odd: the middle pixel's ray is the camera's axis


def aerial_view(**camera):
    """The linear radiance of the `aerial` view's middle pixel and the numpy single scattering
    (times E) along its ray to the ground; no clouds, no multiple scattering, no tone mapping."""
    values = fast_values(coverage=0.0, view="aerial", tone_mapping="none", multiple_scattering_lut=False,
                         exposure=camera.pop("exposure", 1.0), **camera)
    r = renderer()
    r.render(values, AERIAL_SIZE)
    got = srgb_to_linear(r.read()[7, 7]) / values["exposure"]
    air = Air(values)
    o, d = np.array(values["camera_position"], float), camera_ray(values, AERIAL_SIZE, 7, 7)
    distance, ground = air.ray_end(o, d)
    assert ground
    want = air.single_scattering(o, d, sun_direction(values), length=float(distance), n=600, n_sun=100)[0]
    return got, want * sun_illuminance(values), float(distance)


def test_aerial_perspective_adds_almost_nothing_over_a_short_distance():
    """The `aerial` view (what the air adds before the ground), each against numpy's single
    scattering along the middle pixel's ray: from 30 m up looking down (30 m of air) and from
    500 m up looking at ground 10 km away (fov 10, so that the froxels' rays above and below the
    pixel's also meet the ground near 10 km). Measured: down 5.7e-4 (numpy 5.8e-4, 4.8 % worst, the
    8-bit step at exposure 16; bound 10 %), far 0.105 green (numpy 0.106, 3.1 % worst; bound 6 %),
    down / far 0.003 (bound 0.02). Planted: the linear slices' lookup s = n d / D - 1 in
    aerial_perspective.glsl (the LUT keeps its quadratic slices) gives down 0 to 1.9e-5, far
    0.036 green (66 % low). Not tested: at grazing rays (30 m up, ground 10 km off) the view is
    36 % below numpy, the 32x32 froxels' bilinear mix with rays that meet the ground sooner."""
    down, down_want, d_down = aerial_view(camera_position=(0.0, 30.0, 0.0), camera_target=(0.0, 0.0, -5.0),
                                          fov=30.0, exposure=16.0)
    far, far_want, d_far = aerial_view(camera_position=(0.0, 500.0, 0.0), camera_target=(0.0, 0.0, -10000.0), fov=10.0)
    assert d_down < 40 and d_far > 9e3
    np.testing.assert_allclose(down, down_want, rtol=0.1)
    np.testing.assert_allclose(far, far_want, rtol=0.06)
    assert np.all(down < 0.02 * far)


# ---- extreme cameras -----------------------------------------------------------------------------------

INSIDE = dict(coverage=1.0, cloud_bottom=1500.0, cloud_top=4000.0, camera_position=(0.0, 2500.0, 0.0),
              camera_target=(300.0, 2600.0, -1000.0))


def finite_frame(values, size=(8, 8)):
    """Render and check the clouds pass and the resolved window are finite; the output image."""
    r = renderer()
    r.render(values, size)
    for name in ("clouds", "depth", "resolve"):
        data = r.read_float(name)
        assert np.isfinite(data).all(), (values["view"], name, np.argwhere(~np.isfinite(data))[:3])
    return r.read()


def test_a_camera_inside_a_dense_cloud_renders_finite_in_every_view():
    """Inside the layer at coverage 1 the march starts at t = 0 in cloud. Measured: all finite, the
    clouds pass's transmittance 0.07 (the cloud all around). Planted: the depth's 0 / 0 guard
    (opacity > 1e-4 in clouds.frag) removed passes here (every ray meets cloud) but gives NaN
    depths in both tests of cameras above the layer."""
    for view in schema.VIEWS:
        image = finite_frame(fast_values(**INSIDE, view=view))
        assert image.max() > 0 or view in ("shadow", "coverage"), view
    assert renderer().read_float("clouds")[..., 3].mean() < 0.5  # the last render ("ground") sees the cloud too


def ground_mask(values, size) -> np.ndarray:
    """Which pixels' rays meet the ground (numpy's sphere intersection), rows top first."""
    air = Air(values)
    o = np.array(values["camera_position"], float)
    return np.array([[air.ray_end(o, camera_ray(values, size, c, r))[1] for c in range(size[0])]
                     for r in range(size[1])])


@pytest.mark.parametrize("position, target, sky_least", [
    ((0.0, 6000.0, 0.0), (0.0, 2000.0, -12000.0), 0.3),      # above the layer, looking down past the horizon
    ((0.0, 100000.0, 0.0), (0.0, 60000.0, -200000.0), 0.0),  # 100 km up: the planet's curve, the horizon 10 deg down
])
def test_cameras_above_the_layer_see_ground_and_sky(position, target, sky_least):
    """The ground view is non-zero exactly where numpy's ray meets the sphere; the final view shows
    the ground and a lit sky (from 100 km: black space over a lit limb). Measured: from 6 km 48 of
    64 pixels ground, ground mean 0.84, sky mean 0.76 of full scale; from 100 km 32 ground, mean
    0.79, the limb row's brightest 0.16, space 0; groundDistance against numpy 1.2e-7 relative
    (bound 1e-4). Planted: groundDistance returning hit.y (the planet's far side) instead of
    hit.x passes the masks and the brightness bounds (ground mean 0.70 and 0.35) and fails the
    distance by 1148 and 52 times."""
    size = (8, 8)
    values = fast_values(camera_position=position, camera_target=target)
    image = finite_frame(values, size).astype(float) / 255
    ground = ground_mask(values, size)
    assert 8 <= ground.sum() <= 56
    assert image[ground].mean() > 0.2 and image[~ground].max() > 0.05 and image[~ground].mean() >= sky_least
    shown = finite_frame(fast_values(camera_position=position, camera_target=target, view="ground"), size).max(-1)
    assert shown[ground].min() > 2 and shown[~ground].max() == 0
    # The distance to the ground along each pixel's ray: numpy's sphere intersection in float64.
    air, o = Air(values), np.array(position, float)
    rays = np.array([camera_ray(values, size, c, r) for r in range(size[1]) for c in range(size[0])])
    end, hit = air.ray_end(np.broadcast_to(o, rays.shape), rays)
    got = probe(renderer(), "groundDistance(vec3(ox, oy, oz), vec3(dx, dy, dz))", ["lighting/ground.glsl"],
                ox=np.full(len(rays), o[0]), oy=np.full(len(rays), o[1]), oz=np.full(len(rays), o[2]),
                dx=rays[:, 0], dy=rays[:, 1], dz=rays[:, 2])
    np.testing.assert_allclose(got[hit], end[hit], rtol=1e-4)
    assert np.all(got[~hit] == -1.0)


def test_the_ground_seen_from_space_is_seen_through_the_air():
    """From 100 km up the ground is behind the whole atmosphere: the final view's ground pixels
    are the ground view's dimmed by the air and lit by its in-scattering, as the atmosphere
    view shows it (140 to 209 of 255 there). Measured with the aerial-perspective volume alone
    (it ends 32 km from the camera): they were the ground view's exactly (difference 0)."""
    size = (8, 8)
    position, target = (0.0, 100000.0, 0.0), (0.0, 60000.0, -200000.0)
    final = finite_frame(fast_values(camera_position=position, camera_target=target), size).astype(float)
    alone = finite_frame(fast_values(camera_position=position, camera_target=target, view="ground"), size).astype(float)
    ground = ground_mask(fast_values(camera_position=position, camera_target=target), size)
    assert np.abs(final[ground] - alone[ground]).mean() > 5


# ---- the look-up tables' caching -----------------------------------------------------------------------

LUTS = ("transmittance_lut", "multiscattering_lut", "sky_view_lut", "sky_ambient_lut", "aerial_perspective_lut",
        "cloud_shadow")


def runs_after(r, values, time: float = 0.0) -> dict:
    """How many times each cached pass ran for one more frame of ``values``."""
    before = {name: r.pass_named(name).runs for name in LUTS}
    r.render(values, (8, 8), time=time)
    return {name: r.pass_named(name).runs - before[name] for name in LUTS}


def ran(counts: dict) -> set:
    assert set(counts.values()) <= {0, 1}, counts
    return {name for name, n in counts.items() if n}


def test_the_look_up_tables_are_rebuilt_only_when_what_they_read_changes():
    """What each table depends on, from its equation: the transmittance and multiple-scattering
    LUTs on the air alone (not the sun: psi_ms is tabulated over the sun's zenith), the sky view,
    sky ambient and aerial perspective also on the sun, the aerial volume and the sky ambient on
    the camera (the ambient's column stands under it), the shadow map on the clouds (the wind's
    drift with time) and the sun. Planted: Pass.needs_run always True makes every table rerun on
    the second, identical frame (the first check fails)."""
    r = renderer()
    base = fast_values(coverage=0.5, wind_speed=20.0, shadow_map_size=16)
    runs_after(r, base)
    assert ran(runs_after(r, base)) == set()
    sun = fast_values(coverage=0.5, wind_speed=20.0, shadow_map_size=16, sun_elevation=20.0)
    assert ran(runs_after(r, sun)) == {"sky_view_lut", "sky_ambient_lut", "aerial_perspective_lut", "cloud_shadow"}
    air = schema.override(sun, {"rayleigh_scattering": (6.0, 13.0, 30.0)}, "test")
    assert ran(runs_after(r, air)) == set(LUTS) - {"cloud_shadow"}
    assert ran(runs_after(r, schema.override(air, {"exposure": 2.0}, "test"))) == set()
    moved = schema.override(air, {"exposure": 2.0, "camera_position": (-2500.0, 900.0, 300.0)}, "test")
    # Within one of the shadow map's 2.5 km texels (extent 20 km, 16 texels): the map keeps, since it keys
    # on the snapped origin. Planted: shadow_frame.glsl snapping u_cameraPosition again makes it rerun here.
    after_move = ran(runs_after(r, moved))
    assert "aerial_perspective_lut" in after_move and not after_move & {"transmittance_lut", "multiscattering_lut",
                                                                        "cloud_shadow"}
    across = schema.override(moved, {"camera_position": (-2500.0, 900.0, 10100.0)}, "test")
    assert "cloud_shadow" in ran(runs_after(r, across))  # into the next step of the origin (4 texels: 10 km)
    # The wind moves the clouds: a new shadow map, and the tables that read it (the light shafts'
    # aerial volume, the sky's ambient light with its shadowed ground).
    assert ran(runs_after(r, across, time=5.0)) == {"cloud_shadow", "aerial_perspective_lut", "sky_ambient_lut"}


def _background(r, values, time: float = 0.0, frame: int = 0) -> tuple[int, np.ndarray]:
    """(times the background pass ran for one more frame, its L0 after it)."""
    before = r.pass_named("background").runs
    r.render(values, (16, 16), time=time, frame=frame)
    return r.pass_named("background").runs - before, r.read_float("background")[..., :3]


def test_the_background_is_rendered_again_when_what_it_reads_changes_and_only_then(fresh):
    """The cached background (the sky, the ground through the air) against the same pass evaluated
    afresh every frame by a renderer of its own: after each change of the camera, the sun, its
    intensity, a ground parameter, the air or the time (the wind moves the clouds' shadow), the cached L0 must
    be the fresh one and differ from the last (so the change shows); a still view's later frames must
    not run it. Measured: cached against fresh 0 every time, the changes 0.07 to 0.32.
    Planted: the background's key without its uniforms leaves L0 stale after the sun's
    intensity changed by 0.29 (the whole change; the camera, the sun and the ground still rerun it
    through the tables they change); without its inputs' versions, stale after the wind by 0.069
    (the whole change); Pass.needs_run always True runs it on the still frames."""
    reference = fresh
    reference.pass_named("background").cached = False
    r = renderer()
    base = fast_values(coverage=0.6, wind_speed=40.0, shadow_map_size=16, sun_elevation=35.0,
                       camera_position=(0.0, 1500.0, 0.0), camera_target=(0.0, 900.0, -3000.0))
    _background(r, base)
    runs, last = _background(r, base)
    assert runs == 0
    assert [_background(r, base, frame=k)[0] for k in (1, 2, 3)] == [0, 0, 0]  # a still view's next frames
    # Each change on top of the last; the sun's intensity is read by no table the background reads.
    changes = [("camera", {"camera_position": (300.0, 1400.0, 0.0)}, 0.0), ("sun", {"sun_elevation": 15.0}, 0.0),
               ("sun intensity", {"sun_intensity": 8.0}, 0.0), ("ground", {"ground_albedo": (0.3, 0.2, 0.1)}, 0.0),
               ("land", {"forest_albedo": (0.3, 0.2, 0.1)}, 0.0), ("sea", {"ground": "sea"}, 0.0),
               ("air", {"rayleigh_scattering": (6.0, 13.0, 30.0)}, 0.0), ("wind", {}, 60.0)]
    values = base
    for what, change, time in changes:
        values = schema.override(values, change, "test")
        runs, got = _background(r, values, time)
        _, want = _background(reference, values, time)
        scale = np.abs(want).max()
        assert runs == 1, what
        assert np.abs(want - last).max() > 1e-3 * scale, what  # the change shows in L0
        assert np.abs(got - want).max() <= 1e-6 * scale, (what, np.abs(got - want).max(), np.abs(want - last).max())
        last = got


# ---- the environment's parameters on the command line --------------------------------------------------

#: A value each parameter of the two groups must refuse, written from its physical sense rather
#: than read from the schema's ranges (so that a range lost from the schema shows).
BAD = {
    "cloud_shadows": "maybe", "shadow_extent": "-1", "shadow_map_size": "0", "shadow_steps": "0",
    "far_shadows": "maybe", "far_shadow_extent": "5000", "far_shadow_map_size": "8",
    "light_shafts": "maybe", "atmosphere": "maybe", "rayleigh_scattering": "-1,13,33",
    "rayleigh_scale_height": "0", "mie_scattering": "-4", "mie_absorption": "-1", "mie_scale_height": "0",
    "mie_g": "1.5", "ozone_absorption": "0.6,-1,0.08", "ozone_center": "-5000", "ozone_width": "0",
    "ground_albedo": "0.3,0.3,1.5", "atmosphere_height": "0", "sun_angular_radius": "0", "table_scale": "eighth",
    "multiple_scattering_lut": "maybe", "aerial_perspective_distance": "0",
    "ground": "snow", "land_scale": "-1", "water_albedo": "0.1,0.1,2", "forest_albedo": "-0.1,0.1,0.1",
    "fields_albedo": "0.1,1.5,0.1", "bare_albedo": "0.2,0.2",
}


def test_the_refusal_table_names_every_parameter_of_the_groups():
    assert set(BAD) == {p.name for p in schema.PARAMS if p.group in ("atmosphere", "environment")}


@pytest.mark.parametrize("name, value, message", [
    ("shadow_map_size", "0", "out of range; allowed 16 .. 2048"),
    ("shadow_extent", "-1", "out of range; allowed 2000 .. 200000 m"),
    ("light_shafts", "maybe", "expected true or false"),
] + [(name, value, None) for name, value in BAD.items()])
def test_every_atmosphere_and_environment_parameter_is_refused_out_of_range(capsys, tmp_path, name, value, message):
    """`playground render --set NAME=BAD`: one line naming the key, exit 2, no image (test_atmosphere.py
    checks six of these through the schema alone). Planted: shadow_steps without its range
    (min, max = None) renders and exits 0 for shadow_steps=0."""
    out = tmp_path / "x.png"
    code = main(["render", "--size", "8x8", "--set", f"{name}={value}", "--out", str(out)])
    _, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and not out.exists(), (code, err)
    assert lines[0].startswith(f"playground: --set: {name}={value}: "), lines[0]
    if message is not None:
        assert lines[0].endswith(message), lines[0]


def test_each_shadow_map_is_made_anew_only_when_its_own_origin_moves_a_step():
    """The origins move in whole steps of SHADOW_ORIGIN_STEP_TEXELS texels (render/uniforms.py), the camera
    within a step of them; and the near and far maps, one program reading both frames, each rerun only
    for its own (ShadowMapPass.keyed). Planted: keyed always True -> the far map reruns at the near map's
    step (the second check fails); the origin snapped to single texels -> the map reruns at the first move."""
    from playground.render.uniforms import SHADOW_ORIGIN_STEP_TEXELS, shadow_origin

    r = renderer()
    sizes = dict(coverage=0.5, far_shadows=True, shadow_map_size=16, far_shadow_map_size=16)
    texel, far_texel = 2 * 20000.0 / 16, 2 * 160000.0 / 16
    step, far_step = SHADOW_ORIGIN_STEP_TEXELS * texel, SHADOW_ORIGIN_STEP_TEXELS * far_texel
    base = fast_values(camera_position=(0.3 * step, 900.0, 0.2 * step), **sizes)
    assert shadow_origin(base) == (0.0, 0.0) and shadow_origin(base, far=True) == (0.0, 0.0)

    def counts(values):
        before = {n: r.pass_named(n).runs for n in ("cloud_shadow", "cloud_shadow_far")}
        r.render(values, (8, 8))
        return {n: r.pass_named(n).runs - before[n] for n in before}

    counts(base)
    # Two texels on: the same step, neither map anew.
    nudged = fast_values(camera_position=(0.3 * step + 2 * texel, 900.0, 0.2 * step), **sizes)
    assert counts(nudged) == {"cloud_shadow": 0, "cloud_shadow_far": 0}
    # The near map's next step, inside the far map's: the near map alone.
    near_step = fast_values(camera_position=(1.3 * step, 900.0, 0.2 * step), **sizes)
    assert shadow_origin(near_step) == (step, 0.0) and shadow_origin(near_step, far=True) == (0.0, 0.0)
    assert counts(near_step) == {"cloud_shadow": 1, "cloud_shadow_far": 0}
    # The far map's next step: both.
    far = fast_values(camera_position=(1.1 * far_step, 900.0, 0.2 * step), **sizes)
    assert shadow_origin(far, far=True) == (far_step, 0.0)
    assert counts(far) == {"cloud_shadow": 1, "cloud_shadow_far": 1}
