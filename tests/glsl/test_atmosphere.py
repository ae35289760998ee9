"""The physical atmosphere (glsl/atmosphere/) against the numpy references of tests/helpers/atmosphere.py.

Each LUT pass is rendered here by a small helper (``render_lut``) into a float
target of the LUT's size and read back, chained as the frame will chain them:
transmittance -> multiple scattering -> sky view, aerial perspective, sky ambient.
The lookups are probed through ``playground.probe.evaluate`` with the LUTs bound.
Every bound's comment gives the measured error and what a planted bug gave.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np
import pytest

from playground import GLSL_ROOT
from playground import schema
from playground.errors import PlaygroundError
from playground.gpu.context import unbind
from playground.probe import context
from playground.schema import params_glsl
from playground.gpu.programs import compile_program

from helpers.atmosphere import Air, transmittance_lut_params

SIZES = {"transmittance_lut": (256, 64), "multiscattering_lut": (32, 32), "sky_view_lut": (192, 108),
         "aerial_perspective_lut": (256, 16), "sky_ambient_lut": (3, 1)}
RESOLUTION = (64.0, 36.0)  # the frame whose camera rays the aerial-perspective LUT follows


def values_with(**changes):
    """The defaults without light shafts: the numpy references see the air alone, unshadowed by clouds."""
    return schema.override(schema.defaults(), {"light_shafts": False, **changes}, "test")


def render_lut(ctx, name, values, textures=None):
    """Render glsl/atmosphere/<name>.frag into an RGBA32F target of SIZES[name]; (texture, data[h, w, 4])."""
    size = SIZES[name]
    program, _ = compile_program(ctx, GLSL_ROOT / "common/fullscreen.vert", GLSL_ROOT / f"atmosphere/{name}.frag",
                                 virtual={"params.glsl": params_glsl()}, defines=schema.defines(values))
    for key, value in {**schema.uniforms(values), "u_targetSize": size, "u_resolution": RESOLUTION}.items():
        if key in program:
            program[key].value = value
    for unit, (key, tex) in enumerate((textures or {}).items()):
        tex.use(unit)
        if key in program:
            program[key].value = unit
    tex = ctx.texture(size, 4, dtype="f4")
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    fbo = ctx.framebuffer([tex])
    vao = ctx.vertex_array(program, [])
    fbo.use()
    fbo.viewport = (0, 0, *size)
    vao.render(moderngl.TRIANGLES, vertices=3)
    data = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(size[1], size[0], 4)
    unbind(ctx)  # releasing the bound framebuffer would leave a dangling binding
    for obj in (vao, fbo, program):
        obj.release()
    return tex, data.astype(np.float64)


class Luts:
    """Every LUT of one parameter set, rendered in order."""

    def __init__(self, ctx, values):
        self.values = values
        self.transmittance, self.t_data = render_lut(ctx, "transmittance_lut", values)
        t = {"u_transmittanceLut": self.transmittance}
        self.multi, self.ms_data = render_lut(ctx, "multiscattering_lut", values, t)
        t["u_multiScatteringLut"] = self.multi
        self.sky, _ = render_lut(ctx, "sky_view_lut", values, t)
        self.aerial, self.ap_data = render_lut(ctx, "aerial_perspective_lut", values, t)
        self.ambient, self.am_data = render_lut(ctx, "sky_ambient_lut", values, t)
        self.textures = {**t, "u_skyViewLut": self.sky, "u_aerialPerspectiveLut": self.aerial,
                         "u_skyAmbientLut": self.ambient}

    def probe(self, probe, expression, include, **inputs):
        return probe(expression, includes=[f"atmosphere/{include}"], uniforms=schema.uniforms(self.values),
                     textures=self.textures, **inputs).astype(np.float64)


@pytest.fixture(scope="module")
def single():
    """The LUTs with the multiple-scattering LUT off: single scattering, which the numpy integral computes."""
    return Luts(context(), values_with(multiple_scattering_lut=False))


def world_dir(azimuth_deg, elevation_deg):
    """A direction as glsl/lighting/sun.glsl builds the sun's: azimuth clockwise from -z."""
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    return np.array([math.sin(az) * math.cos(el), math.sin(el), -math.cos(az) * math.cos(el)])


# ---- transmittance -------------------------------------------------------------------------------------

def test_transmittance_lut_vertical_column_is_the_closed_form_optical_depth(single):
    air = Air(single.values)
    h, mu = transmittance_lut_params(air, SIZES["transmittance_lut"])
    rows = [0, 4, 16, 40, 63]
    assert np.allclose(mu[rows, 0], 1.0)  # column 0 looks straight up
    got = -np.log(single.t_data[rows, 0, :3])
    want = np.array([air.vertical_optical_depth(h[r, 0]) for r in rows])
    # Measured: worst relative error 7.6e-4 (256 midpoint steps; the top row has depth 0).
    # Planted bug (Rayleigh and Mie scale heights swapped in medium.glsl): 0.75.
    np.testing.assert_allclose(got[:4], want[:4], rtol=3e-3)
    assert np.all(got[4] < 1e-6)


@pytest.mark.parametrize("h0", [0.0, 1000.0, 5000.0, 22000.0])
def test_transmittance_lookup_straight_up(probe, single, h0):
    air = Air(single.values)
    got = single.probe(probe, "atmosphereTransmittance(h, 1.0)", "transmittance.glsl", h=np.array([h0]))[0]
    # Measured: relative error of the optical depth 0, 6.2e-4, 7.6e-5, 3.1e-3 (the last between
    # rows: bilinear in rho). Planted bug (scale heights swapped in medium.glsl): 0.61 at h = 0.
    np.testing.assert_allclose(-np.log(got), air.vertical_optical_depth(h0), rtol=1e-2)


def test_transmittance_lookup_along_a_grazing_ray(probe, single):
    air = Air(single.values)
    h0, zenith = 1000.0, math.radians(89.5)
    got = single.probe(probe, "atmosphereTransmittance(h, mu)", "transmittance.glsl",
                       h=np.array([h0]), mu=np.array([math.cos(zenith)]))[0]
    o = np.array([0.0, h0, 0.0])
    d = np.array([math.sin(zenith), math.cos(zenith), 0.0])
    end, ground = air.ray_end(o, d)
    assert not ground
    want = air.optical_depth(o, d, end, n=200000)
    # Measured: relative error 6.8e-4 (optical depth 1.57, 3.40, 7.13). Planted bug (scale heights
    # swapped): 0.61.
    np.testing.assert_allclose(-np.log(got), want, rtol=5e-3)


def test_transmittance_to_the_sun_is_zero_below_the_horizon(probe, single):
    got = single.probe(probe, "transmittanceToSun(vec3(0.0, 1000.0, 0.0), vec3(sqrt(1.0 - c * c), c, 0.0))",
                       "transmittance.glsl", c=np.array([-0.05, 0.5]))
    assert np.all(got[0] == 0.0) and np.all(got[1] > 0.5)


# ---- sky view --------------------------------------------------------------------------------------------

SKY_DIRECTIONS = {  # name: (azimuth, elevation) with the default sun at azimuth 150, elevation 30
    "zenith": (0.0, 90.0),
    "toward the sun, 45 deg up": (150.0, 45.0),
    "away from the sun, 45 deg up": (330.0, 45.0),
    "near the horizon, 2 deg up": (240.0, 2.0),
}


@pytest.mark.parametrize("name", SKY_DIRECTIONS)
def test_sky_view_is_the_single_scattering_integral(probe, single, name):
    air = Air(single.values)
    d = world_dir(*SKY_DIRECTIONS[name])
    sun = world_dir(single.values["sun_azimuth"], single.values["sun_elevation"])
    got = single.probe(probe, "skyViewRadiance(vec3(x, y, z))", "sky_view.glsl",
                       x=np.array([d[0]]), y=np.array([d[1]]), z=np.array([d[2]]))[0]
    want, _ = air.single_scattering(np.array(single.values["camera_position"], float), d, sun)
    # Measured: relative error 0.13 %, 0.16 %, 0.02 %, 0.05 % (in the order above). Planted bugs:
    # Mie g of the wrong sign 35 % toward the sun (0.6 % away, 1.7 % at the zenith); Rayleigh's
    # phase isotropic (1/4pi) 6.6 % at the zenith.
    np.testing.assert_allclose(got, want, rtol=0.01)


# ---- aerial perspective --------------------------------------------------------------------------------

def test_aerial_perspective_is_the_identity_at_zero_distance(probe, single):
    uv = np.array([0.1, 0.5, 0.93])
    got = single.probe(probe, "aerialPerspective(vec2(u, v), 0.0)", "aerial_perspective.glsl", u=uv, v=uv[::-1])
    # Exact by construction (slice "-1" is the identity, weight 0 on slice 0). Planted bug (slice 0
    # used below the first slice): fails, got = slice 0's (L > 0, T < 1).
    assert np.array_equal(got, np.tile([0.0, 0.0, 0.0, 1.0], (3, 1)))


def test_aerial_perspective_matches_the_integral_at_a_slice(probe, single):
    air = Air(single.values)
    side = SIZES["aerial_perspective_lut"][1]
    n = SIZES["aerial_perspective_lut"][0] // side
    k, texel = n - 4, (11, 5)
    distance = single.values["aerial_perspective_distance"] * ((k + 1) / n) ** 2  # the slice's, quadratic
    uv = (np.array(texel) + 0.5) / side
    got = single.probe(probe, "aerialPerspective(vec2(u, v), dist)", "aerial_perspective.glsl",
                       u=np.array([uv[0]]), v=np.array([uv[1]]), dist=distance)[0]
    cam, target = (np.array(single.values[k_], float) for k_ in ("camera_position", "camera_target"))
    d = _camera_ray(cam, target, single.values["fov"], uv)
    sun = world_dir(single.values["sun_azimuth"], single.values["sun_elevation"])
    radiance, T = air.single_scattering(cam, d, sun, length=distance)
    # Measured: radiance 0.025 %, transmittance 7e-6. Planted bug (slices spaced linearly):
    # radiance 20 %, transmittance 0.046.
    np.testing.assert_allclose(got[:3], radiance, rtol=0.01)
    np.testing.assert_allclose(got[3], T.mean(), atol=1e-3)


def _camera_ray(cam, target, fov, uv):
    """glsl/render/camera.glsl's pinhole ray, for RESOLUTION's aspect."""
    forward = (target - cam) / np.linalg.norm(target - cam)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    ndc = (2 * uv - 1) * np.array([RESOLUTION[0] / RESOLUTION[1], 1.0]) * math.tan(math.radians(fov) / 2)
    d = forward + ndc[0] * right + ndc[1] * up
    return d / np.linalg.norm(d)


# ---- multiple scattering --------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def multiple():
    """The multiple-scattering LUT with the ground black and white."""
    ctx = context()  # current again: a window or a CLI render in an earlier test file makes its own current
    return {albedo: render_lut(ctx, "multiscattering_lut", values := values_with(ground_albedo=(albedo,) * 3),
                               {"u_transmittanceLut": render_lut(ctx, "transmittance_lut", values)[0]})[1]
            for albedo in (0.0, 1.0)}


def test_multiple_scattering_lut_is_positive_bounded_and_grows_with_the_ground_albedo(multiple):
    black, white = multiple[0.0][..., :3], multiple[1.0][..., :3]
    lit = slice(17, None)  # columns with the sun above the horizon (u > 1/2)
    assert np.all(black[:, lit] > 0) and np.all(white < 0.5)  # measured max 0.18 (white ground)
    # A white ground adds its reflection: measured at least 1.05x, at the ground with a high sun
    # (6.7..23)x. Planted bug (the ground term dropped): 1.0x, and this fails.
    assert np.all(white[:, lit] > black[:, lit])


@pytest.mark.parametrize("texel", [(28, 0), (20, 6)])  # (u, v): high sun at the ground; lower sun at 19 km
def test_multiple_scattering_lut_matches_hillaires_equations(multiple, texel):
    values = values_with(ground_albedo=(1.0,) * 3)
    air = Air(values)
    size = SIZES["multiscattering_lut"]
    coords = (np.array(texel) + 0.5 - 0.5) / (np.array(size) - 1)
    h, mu_s = coords[1] * air.top, coords[0] * 2 - 1
    want = air.multiple_scattering_psi(h, mu_s)
    got = multiple[1.0][texel[1], texel[0], :3]
    # Measured: relative error 8.5e-4 and 8.4e-4. Planted bugs: the ground term dropped 96 % and
    # 84 %; the series 1 / (1 - f_ms) dropped 24 % and 28 %.
    np.testing.assert_allclose(got, want, rtol=0.01)


# ---- sun disc ---------------------------------------------------------------------------------------------

def test_sun_disc_is_limb_darkened_normalised_and_zero_outside(probe, single):
    radius = math.radians(single.values["sun_angular_radius"])
    sun = world_dir(single.values["sun_azimuth"], single.values["sun_elevation"])
    side = np.cross(sun, [0.0, 1.0, 0.0])
    side /= np.linalg.norm(side)
    x = np.array([0.0, 0.9, 1.02])  # fractions of the radius off the centre
    dirs = np.cos(x * radius)[:, None] * sun + np.sin(x * radius)[:, None] * side
    got = single.probe(probe, "sunDisc(vec3(dx, dy, dz))", "sky_view.glsl", dx=dirs[:, 0], dy=dirs[:, 1], dz=dirs[:, 2])
    a = np.array([0.397, 0.503, 0.652])  # Hestroffer and Magnan's exponents (R, G, B)
    # Centre / 0.9 radius = 1 / sqrt(1 - 0.81)^a = (1.39, 1.52, 1.72): measured to 1.6e-4.
    # Planted bug (limb darkening off): ratio 1, 42 % off.
    np.testing.assert_allclose(got[0] / got[1], np.sqrt(1 - 0.81) ** -a, rtol=2e-3)
    assert np.all(got[2] == 0.0)
    air = Air(single.values)
    T = air.transmittance_to_sun(np.array(single.values["camera_position"], float), sun, n=20000)
    omega = 2 * np.pi * (1 - math.cos(radius))
    # The disc integrates to E T: its centre is T (1 + a/2) / Omega. Measured 4.2e-4; without the
    # normalisation's (1 + a/2) it is 17..25 % off.
    np.testing.assert_allclose(got[0], T * (1 + a / 2) / omega, rtol=3e-3)


# ---- sky ambient -------------------------------------------------------------------------------------------

def test_sky_ambient_lookups_read_their_hemispheres(probe, single):
    """Texel 0: the sky above the layer's middle, 1: what lies below it, 2: the sky above the ground."""
    texels = single.am_data[0, :3, :3]
    assert texels[0, 2] > texels[0, 0] > 0 and texels[2, 2] > texels[2, 0] > 0  # the open sky is blue
    got = single.probe(probe, "mat3(skyAboveRadiance(), skyBelowRadiance(), skyGroundRadiance())[int(i)]",
                       "sky_ambient.glsl", i=np.array([0.0, 1.0, 2.0]))
    # Planted bug (texels 0 and 1 swapped in sky_ambient.glsl): off by 90 %.
    np.testing.assert_allclose(got, texels, rtol=1e-6)


# ---- schema --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, value", [("mie_g", 1.0), ("ozone_width", 0.0), ("rayleigh_scattering", "1,2"),
                                         ("rayleigh_scale_height", -8000.0), ("sun_angular_radius", 20.0),
                                         ("ground_albedo", "0.3,0.3,1.5")])
def test_schema_refuses_bad_atmosphere_values(name, value):
    with pytest.raises(PlaygroundError, match=f"test: {name}="):
        values_with(**{name: value})
