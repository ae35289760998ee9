"""The cloud model (Schneider's Nubis): coverage, type, height gradients, dimensional
profile and density, probed in GLSL against numpy, and whole frames for the invariants."""

import numpy as np
import pytest

from playground import schema
from playground.render.noise import NoiseTextures
from playground.probe import context, evaluate

from helpers.model import trapezoid
from helpers.render import fast_values, render, renderer


@pytest.fixture(scope="module")
def model():
    """Uniform and texture bindings for probing model functions as the renderer sets them."""
    values = fast_values()
    noise = NoiseTextures.create(context(), values)
    yield values, noise
    noise.release()


def probe_model(expression, values, noise, **inputs):
    uniforms = {**schema.uniforms(values), "u_time": 0.0}
    textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather}
    return evaluate(expression, includes=["model/density.glsl"], uniforms=uniforms, textures=textures, **inputs)


@pytest.mark.parametrize("cloud_type, name", [(0.0, "stratus_gradient"), (1.0, "cumulus_gradient")])
def test_type_selects_its_height_profile(model, cloud_type, name):
    values, noise = model
    h = np.linspace(0.0013, 0.9987, 257)
    got = probe_model("heightGradient(t, h)", values, noise, h=h, t=cloud_type)
    np.testing.assert_allclose(got, trapezoid(values[name], h.astype(np.float32)), atol=2e-6)


def test_height_gradients_interpolate_by_type(model):
    values, noise = model
    h = np.linspace(0.01, 0.99, 99)
    got = probe_model("heightGradient(0.3, h)", values, noise, h=h)
    want = 0.7 * trapezoid(values["stratus_gradient"], h) + 0.3 * trapezoid(values["cumulus_gradient"], h)
    np.testing.assert_allclose(got, want, atol=3e-6)


def test_dimensional_profile_is_coverage_times_gradient(model):
    values, noise = model
    bottom, top = values["cloud_bottom"], values["cloud_top"]
    n = 200
    rng = np.random.default_rng(3)
    x, z = rng.uniform(-20000, 20000, n), rng.uniform(-20000, 20000, n)
    y = rng.uniform(bottom - 300, top + 300, n)
    dp = probe_model("dimensionalProfile(vec3(x, y, z))", values, noise, x=x, y=y, z=z)
    cov = probe_model("coverageAt(vec2(x, z))", values, noise, x=x, z=z)
    typ = probe_model("cloudTypeAt(vec2(x, z))", values, noise, x=x, z=z)
    h = probe_model("layerFraction(vec3(x, y, z))", values, noise, x=x, y=y, z=z)
    grad = (1 - typ) * trapezoid(values["stratus_gradient"], h) + typ * trapezoid(values["cumulus_gradient"], h)
    grad[(h < 0) | (h > 1)] = 0
    np.testing.assert_allclose(dp, cov * grad, atol=1e-5)


def test_altitude_is_distance_above_the_sphere(model):
    values, noise = model
    R = values["planet_radius"]
    x = np.array([0.0, 1000.0, 50000.0, -80000.0, 123.0])
    y = np.array([0.0, 1500.0, 2000.0, 3999.0, 7000.0])
    z = np.array([0.0, -2000.0, 10000.0, 30000.0, -5.0])
    got = probe_model("altitude(vec3(x, y, z))", values, noise, x=x, y=y, z=z)
    want = np.sqrt(x**2 + (y + R) ** 2 + z**2) - R
    np.testing.assert_allclose(got, want, atol=0.05)


def test_density_is_zero_outside_the_layer(model):
    values, noise = model
    rng = np.random.default_rng(1)
    n = 400
    x, z = rng.uniform(-30000, 30000, n), rng.uniform(-30000, 30000, n)
    below = rng.uniform(0, values["cloud_bottom"] - 1, n)
    above = rng.uniform(values["cloud_top"] + 1, 20000, n)
    inside = rng.uniform(values["cloud_bottom"], values["cloud_top"], n)
    for y in (below, above):
        assert np.all(probe_model("cloudDensity(vec3(x, y, z))", values, noise, x=x, y=y, z=z) == 0.0)
    # ... and not everywhere zero inside it, or the test above proves nothing.
    assert np.count_nonzero(probe_model("cloudDensity(vec3(x, y, z))", values, noise, x=x, y=inside, z=z)) >= 10


def test_erosion_follows_the_talks_formula(model):
    """density = saturate(N - (1 - dp)) before detail erosion (erosion = 0, multiplier 1)."""
    values, noise = model
    values = schema.override(values, {"erosion": 0.0, "density_multiplier": 1.0}, "test")
    rng = np.random.default_rng(2)
    n = 300
    x, z = rng.uniform(-20000, 20000, n), rng.uniform(-20000, 20000, n)
    y = rng.uniform(values["cloud_bottom"], values["cloud_top"], n)
    dens = probe_model("cloudDensity(vec3(x, y, z))", values, noise, x=x, y=y, z=z)
    base = probe_model("baseShape(vec3(x, y, z))", values, noise, x=x, y=y, z=z)
    dp = probe_model("dimensionalProfile(vec3(x, y, z))", values, noise, x=x, y=y, z=z)
    np.testing.assert_allclose(dens, np.clip(base - (1 - dp), 0, 1), atol=1e-6)


def test_coverage_is_the_fraction_of_the_map_with_cloud(model):
    values, noise = model
    g = np.linspace(0, values["coverage_scale"], 64, endpoint=False)
    x, z = (a.ravel() for a in np.meshgrid(g, g))
    for coverage in (0.2, 0.5, 0.8):
        v = schema.override(values, {"coverage": coverage}, "test")
        frac = np.mean(probe_model("coverageAt(vec2(x, z))", v, noise, x=x, z=z) > 0)
        assert abs(frac - coverage) < 0.06, (coverage, frac)


def test_coverage_zero_gives_an_empty_sky():
    values = fast_values(coverage=0.0)
    r = renderer()
    r.render(values, (48, 27))
    clouds = r.read_float("clouds")
    assert np.all(clouds[..., 3] == 1.0)  # transmittance 1 everywhere
    assert np.all(clouds[..., :3] == 0.0)  # nothing scattered
    sky_only = r.read()
    cloudy = render(fast_values())
    assert np.abs(cloudy.astype(int) - sky_only).max() > 40  # the default sky does have clouds


def test_wind_moves_the_clouds_with_time():
    values = fast_values()
    assert not np.array_equal(render(values, time=0.0), render(values, time=120.0))
    calm = fast_values(wind_speed=0.0)
    np.testing.assert_array_equal(render(calm, time=0.0), render(calm, time=120.0))


# -- Every parameter changes the image, unless its doc says when it does not -------------------------

def _changed_value(p: schema.Param):
    if p.type == "choice":
        return next(c for c in p.choices if c != p.default)
    if p.type == "bool":
        return not p.default
    if p.size > 1:
        v = list(p.default)
        if p.name == "camera_position":
            v[1] += 700.0
        elif p.name == "camera_target":
            v[0] += 3000.0
        elif p.type == "color":
            v = [1.0 - c * 0.5 for c in v]
        elif p.size == 3:  # coefficients per colour channel
            v = [c * 1.5 for c in v]
        else:  # a gradient: move its two middle fractions
            v[1], v[2] = (v[1] + v[0]) / 2, (v[2] + v[3]) / 2
        return tuple(v)
    lo, hi = p.min, p.max
    if p.log:
        target = p.default * (2.0 if p.default * 2.0 <= hi else 0.5)
    else:
        target = p.default + 0.15 * ((hi - p.default) if hi - p.default > p.default - lo else (lo - p.default))
    if p.type == "int":
        step = int(round(target)) - p.default
        return p.default + (step or (1 if p.default < hi else -1))
    return float(target)


#: what a parameter needs in view to show: the sun's disc needs the sun in front of the camera
_SCENE = {"sun_angular_radius": {"sun_azimuth": 0.0, "sun_elevation": 13.86, "fov": 10.0, "coverage": 0.0}}  # the sun mid-frame
_SCENE["anvil_bias"] = {"cumulus_gradient": (0.0, 0.05, 0.95, 1.0)}  # clouds that reach the top, where anvils spread
# The step limit shows only where it cuts paths: from the least limit, which cuts the long ones in cloud.
_SCENE["truth_max_iterations"] = {"truth_max_iterations": 256}
# Full detail at every distance: at 48x27 a pixel spans the detail's cells from 5 km on, where the
# level of detail reads the detail's mean in every light sample.
_SCENE["light_detail_steps"] = {"lod": False}
# The fast settings turn the far shadow map off (tests/helpers/render.py): on in its base.
_SCENE["far_shadows"] = {"far_shadows": True}


def _requirements(p: schema.Param) -> dict:
    needs = {name: allowed[-1] if name == "ms_octaves" else allowed[0] for name, allowed in p.requires.items()}
    return {**needs, **_SCENE.get(p.name, {})}


#: Parameters the image does not show: the live window's frame budget, which renders ignore
#: (tests/window/test_budget.py checks it), and
#: the bounded height, which leaves out only steps that find no cloud (tests/render/test_height_bound.py), and the
#: ground cull, which leaves out only rays that meet no layer (tests/render/test_ground_cull.py).
_IMAGE_UNCHANGED = ("target_frame_ms", "height_bound", "ground_cull", "history_clip")


#: the unchanged image of each base view, rendered once: most parameters share one (a frame is a function
#: of its values and time alone, which test_wind_moves_the_clouds_with_time relies on too)
_BASE_IMAGES: dict = {}


@pytest.mark.parametrize("param", [p for p in schema.PARAMS if p.name != "view" and p.name not in _IMAGE_UNCHANGED],
                         ids=lambda p: p.name)
def test_every_parameter_changes_the_image(param):
    base = fast_values(**{**_requirements(param), "max_steps": 160, "step_size": 180.0})
    changed = schema.override(base, {param.name: _changed_value(param)}, "test")
    key = repr(sorted(base.items()))
    a = _BASE_IMAGES.get(key)
    if a is None:
        a = _BASE_IMAGES[key] = render(base, time=40.0)
    b = render(changed, time=40.0)
    assert not np.array_equal(a, b), f"{param.name}: {base[param.name]} -> {changed[param.name]} left the image unchanged"
