"""The path-traced truth against closed forms: a homogeneous slab's transmittance, its single
scattering, the optically thin limit of every order; the majorant of delta tracking against
the density it must bound."""

import math

import moderngl
import numpy as np
import pytest

from helpers import FIXTURES
from playground import schema
from playground.render.noise import NoiseTextures
from playground.render.renderer import Renderer
from playground.probe import context, evaluate
from playground.render.majorant import TRUTH_MAJORANT, coverage_majorant
from playground.render.path_tracer import Fixture

from helpers.march import camera_rays
from helpers.render import fast_values

TESTS_GLSL = FIXTURES / "glsl"

#: A slab 20 km wide (the camera sees only its middle), its top at y = H.
SLAB_HALF_WIDTH = 20000.0
E_SUN = 3.0


def slab_values(**changes):
    """A slab lit by the sun alone (no air, no sky), Henyey-Greenstein g = 0.6, seen from above."""
    base = dict(atmosphere=False, cloud_shadows=False, light_sources="sun", render_mode="path-traced",
                phase_function="hg", hg_g=0.6, sun_intensity=E_SUN, sun_elevation=40.0, sun_azimuth=150.0,
                camera_position=(0.0, 1500.0, 0.0), camera_target=(0.0, 0.0, -300.0), fov=20.0)
    return fast_values(**{**base, **changes})


@pytest.fixture(scope="module")
def tracer():
    r = Renderer(context())
    yield r
    r.release()


def trace_slab(tracer, values, thickness, rho=1.0, size=(16, 16), spp=64):
    """The slab's mean (in-scattered radiance, transmittance) per pixel after ``spp`` paths."""
    truth = tracer.pass_named("truth")
    truth.fixture = Fixture(np.full((1, 1, 1), rho, np.float32), (-SLAB_HALF_WIDTH, 0.0, -SLAB_HALF_WIDTH),
                            (SLAB_HALF_WIDTH, thickness, SLAB_HALF_WIDTH))
    for k in range(spp):
        tracer.render(values, size, frame=k)
    assert truth.samples == spp
    return tracer.read_float("resolved")


def view_directions(values, size):
    """The pinhole camera's unit ray through each pixel's centre, (h, w, 3), top row first."""
    return camera_rays(values, size)[::-1]


def sun_direction(values):
    el, az = math.radians(values["sun_elevation"]), math.radians(values["sun_azimuth"])
    return np.array([math.sin(az) * math.cos(el), math.sin(el), -math.cos(az) * math.cos(el)])


def hg(mu, g):
    return (1 - g * g) / (4 * math.pi * (1 + g * g - 2 * g * mu) ** 1.5)


def jendersie_deon(d):
    """Jendersie and d'Eon's phase at droplet diameter d [um], written out from their paper's fit:
    HG(g_HG) and Draine(g_D, alpha) mixed by w."""
    g_hg = math.exp(-0.0990567 / (d - 1.67154))
    g_d = math.exp(-2.20679 / (d + 3.91029) - 0.428934)
    alpha = math.exp(3.62489 - 8.29288 / (d + 5.52825))
    w = math.exp(-0.599085 / (d - 0.641583) - 0.665888)
    return lambda mu: (1 - w) * hg(mu, g_hg) + w * hg(mu, g_d) * (1 + alpha * mu * mu) / (1 + alpha * (1 + 2 * g_d * g_d) / 3)


def test_slab_transmittance_is_beer_lambert(tracer):
    values = slab_values(sigma_s=0.009, sigma_a=0.001)
    thickness = 100.0  # tau = 1 straight down
    got = trace_slab(tracer, values, thickness)[..., 3]
    mu_v = -view_directions(values, (16, 16))[..., 1]
    want = np.exp(-0.01 * thickness / mu_v)
    # Binomial noise of 64 x 256 paths: 0.3 % of the mean. Measured: 0.9994 of the closed form;
    # with sigma_a left out of sigma_t and the majorant (the nearest wrong code) 1.109.
    assert got.mean() == pytest.approx(want.mean(), rel=0.02)


def test_slab_single_scattering_closed_form(tracer):
    """L1 = E w p(theta) mu_s / (mu_s + mu_v) (1 - exp(-tau (1/mu_v + 1/mu_s))), tau = sigma_t rho H."""
    values = slab_values(sigma_s=0.018, sigma_a=0.002, truth_max_scattering=1)
    thickness, sigma_t, albedo = 100.0, 0.02, 0.9
    got = trace_slab(tracer, values, thickness)[..., :3]
    d = view_directions(values, (16, 16))
    l = sun_direction(values)
    mu_v, mu_s, tau = -d[..., 1], l[1], sigma_t * thickness
    want = E_SUN * albedo * hg(d @ l, 0.6) * mu_s / (mu_s + mu_v) * (1 - np.exp(-tau * (1 / mu_v + 1 / mu_s)))
    # A mean over 256 pixels of 64 paths each. Measured: 1.005 of the closed form; with the phase
    # function of the reversed direction (p(-cos), the nearest wrong code) 11.8.
    assert got[..., 0].mean() == pytest.approx(want.mean(), rel=0.04)
    np.testing.assert_allclose(got[..., 0], got[..., 2], rtol=1e-5)  # a grey medium in white light


def test_optically_thin_limit_of_every_order(tracer):
    """Every order at tau = 0.02: L -> E w p(theta) tau / mu_v, the first order in tau."""
    values = slab_values(sigma_s=0.001, sigma_a=0.001)  # albedo 0.5, so a lost albedo doubles it
    thickness = 10.0
    got = trace_slab(tracer, values, thickness, size=(32, 32), spp=96)[..., 0]
    d = view_directions(values, (32, 32))
    mu_v = -d[..., 1]
    tau = 0.002 * thickness
    want = E_SUN * 0.5 * hg(d @ sun_direction(values), 0.6) * tau / mu_v
    # 2 % of paths collide: the mean of 98304 paths has about 2.4 % noise, and the second order in
    # tau adds about 1 %. Measured: 1.020 of the limit; without the albedo at each collision (the
    # nearest wrong code) 2.12.
    assert got.mean() == pytest.approx(want.mean(), rel=0.08)


def test_thin_slab_toward_the_sun_with_the_forward_cone(tracer):
    """Looking at the sun through a thin J&dE slab from below, every pixel within the 8 deg cone (the
    view 10 deg wide): every order with the peak truncated still gives the single scattering of the
    exact phase, L1 = E w p(theta) (1 - exp(-2 tau / mu)) / 2 (mu_v = mu_s = mu), where the truncated
    phase is 0 and the peak's own light is all there is."""
    values = slab_values(sigma_s=0.001, sigma_a=0.001, phase_function="jendersie-deon", droplet_diameter=10.0,
                         truth_forward_cone=8.0, fov=10.0)
    l = sun_direction(values)
    camera = np.array([0.0, -1500.0, 0.0])
    values = {**values, "camera_position": tuple(camera), "camera_target": tuple(camera + 1000.0 * l)}
    thickness, size = 10.0, (16, 16)
    got = trace_slab(tracer, values, thickness, size=size, spp=2048)[..., 0]
    # L1 averaged over each pixel (the tracer's box filter) on 8 x 8 rays a pixel, over the pixels
    # 2 .. 7 deg from the sun: the peak (0.7 deg wide) is narrower than a pixel (0.6 deg), and its
    # core's few pixels, sampled at random points in them, would be most of the noise.
    d = view_directions(values, (8 * size[0], 8 * size[1]))
    want = E_SUN * 0.5 * np.vectorize(jendersie_deon(10.0))(d @ l) * 0.5 * (1 - np.exp(-2 * 0.002 * thickness / d[..., 1]))
    want = want.reshape(size[1], 8, size[0], 8).mean(axis=(1, 3))
    centres = view_directions(values, size) @ l
    assert (centres > math.cos(math.radians(8.0))).all()
    ring = centres < math.cos(math.radians(2.0))
    # Measured: 1.013 of L1 (seeds 1 .. 3: 0.973, 0.978, 0.979; single scattering alone with the exact
    # phase, truth_max_scattering 1: 0.990). Without the cone's own sun estimate on the camera ray
    # (the truncated phase alone, as before): 0.0003 (the peak's light lost, the order tau^2 alone).
    assert got[ring].mean() == pytest.approx(want[ring].mean(), rel=0.06)


def test_coverage_majorant_bounds_every_reachable_texel():
    rng = np.random.default_rng(3)
    weather = rng.random((32, 32)).astype(np.float32)
    cells = coverage_majorant(weather, cell=8)
    assert cells.shape == (4, 4)
    # Independent: for each cell, the largest texel within 8 + 1 texels of it, wrapping.
    for cy in range(4):
        for cx in range(4):
            ys = np.arange(cy * 8 - 9, cy * 8 + 17) % 32
            xs = np.arange(cx * 8 - 9, cx * 8 + 17) % 32
            assert cells[cy, cx] == weather[np.ix_(ys, xs)].max()
    # Without the texel dilation (the nearest wrong code) cell (0, 0) holds 0.99709 for 0.99910.


def test_chunk_majorant_bounds_the_density_along_its_chunk():
    """chunkMajorant(a, b) >= sigma_t rho at every point of the chunk, for the clouds themselves."""
    values = fast_values(coverage=0.8, coverage_shape=0.5, anvil_bias=0.6)
    ctx = context()
    noise = NoiseTextures.create(ctx, values)
    w, h = noise.weather.size
    r = np.frombuffer(noise.weather.read(), np.uint8).reshape(h, w, 4)[..., 0] / np.float32(255.0)
    cells = coverage_majorant(r)
    tex = ctx.texture(cells.shape[::-1], 1, cells.astype(np.float32).tobytes(), dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.repeat_x = tex.repeat_y = True
    chunk = values["coverage_scale"] / cells.shape[0]
    try:
        rng = np.random.default_rng(5)
        n, k = 2048, 12
        a = np.stack([rng.uniform(-40000, 40000, n), rng.uniform(1000, 4500, n), rng.uniform(-40000, 40000, n)], 1)
        d = rng.normal(size=(n, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        b = a + d * chunk * rng.uniform(0.2, 1.0, (n, 1))
        uniforms = {**schema.uniforms(values), "u_time": 0.0, "u_truthChunk": chunk,
                    "u_detailMinimum": noise.detail_minimum}
        textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather,
                    "u_coverageMajorant": tex}
        defines = {**schema.defines(values), **TRUTH_MAJORANT.defines()}
        bound = evaluate("chunkMajorant(vec3(ax, ay, az), vec3(bx, by, bz))", includes=["truth/medium.glsl"],
                         uniforms=uniforms, textures=textures, defines=defines,
                         ax=a[:, 0], ay=a[:, 1], az=a[:, 2], bx=b[:, 0], by=b[:, 1], bz=b[:, 2])
        s = np.linspace(0, 1, k)
        p = (a[:, None, :] + (b - a)[:, None, :] * s[None, :, None]).reshape(-1, 3)
        rho = evaluate("(u_sigmaS + u_sigmaA) * cloudDensity(vec3(x, y, z))", includes=["truth/medium.glsl"],
                       uniforms=uniforms, textures=textures, defines=defines, x=p[:, 0], y=p[:, 1], z=p[:, 2])
        densest = rho.reshape(n, k).max(axis=1)
        assert (densest > 0).sum() > 200  # the chunks meet cloud
        assert np.all(densest <= bound * (1 + 1e-5) + 1e-9)
        # Measured: no violation in 602 clouded chunks (the bound is a median 3.2x the densest point
        # met); with the height profile's bound taken at the chunk's upper end only (the nearest
        # wrong code) 165 chunks exceed it.
    finally:
        tex.release()
        noise.release()


def test_forward_peak_shares_against_quadrature():
    """The phase's share within the forward cone, against scipy's quadrature of the phase written
    out here (J&dE at 10 um: HG(g_HG) and Draine(g_D, alpha) mixed by w)."""
    import math

    from scipy.integrate import quad

    from playground.render.path_tracer import forward_peak

    values = {**schema.defaults(), "phase_function": "jendersie-deon", "droplet_diameter": 10.0}
    phase = jendersie_deon(10.0)

    cone = math.radians(4.0)
    f_ref = quad(lambda t: 2 * math.pi * phase(math.cos(t)) * math.sin(t), 0.0, cone, points=[0.002, 0.02], limit=200)[0]
    f = forward_peak(values, 4.0)
    # Measured: f = 0.441770, within 1e-6 of f_ref. Planted: Draine's norm without its 2 g^2 term
    # (1 + alpha / 3, in playground/window/panel.py): 0.44621, 1.0e-2 off, a hundred times the bound.
    assert f == pytest.approx(f_ref, rel=1e-4)
    assert forward_peak(values, 0.0) == 0.0


def test_phase_sampling_draws_the_phase_itself():
    """The tracer's draws of a new direction (glsl/truth/phase_sampling.glsl) against the phase
    written out here: J&dE at 10 um, whose Draine lobe is drawn by rejection. Each draw's weight is 1,
    and the share of draws in each band of angle is the phase's integral over it (scipy's quadrature),
    from the narrow forward peak (0.5 deg) to backward."""
    from scipy.integrate import quad

    values = {**schema.defaults(), "phase_function": "jendersie-deon", "droplet_diameter": 10.0}
    n = 1 << 18
    out = evaluate("sampledPhase(seed)", includes=["phase_sample.glsl"], include_dirs=[TESTS_GLSL],
                   uniforms=schema.uniforms(values), defines=schema.defines(values), seed=np.arange(n, dtype=np.float32))
    phase = jendersie_deon(10.0)
    edges = np.radians([0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0])
    p = np.array([quad(lambda t: 2 * math.pi * phase(math.cos(t)) * math.sin(t), a, b, limit=200)[0]
                  for a, b in zip(edges[:-1], edges[1:])])
    counts = np.histogram(np.arccos(np.clip(out[:, 0], -1.0, 1.0)), edges)[0]
    z = (counts - n * p) / np.sqrt(n * p * (1 - p))
    # Measured: |z| at most 1.31 over the 12 bands, weights all 1. Planted: the Draine lobe drawn as
    # HG(g_D) without the rejection (the proposal drawn before, then weighted 0.08 .. 1.79): |z| up to
    # 212 (30..60 deg), and 55 and 72 in the bands 8..30 deg.
    assert p.sum() == pytest.approx(1.0, abs=1e-4)
    assert np.abs(z).max() < 5.0
    assert (out[:, 1] == 1.0).all()


def test_forward_cone_keeps_a_conservative_slab_under_a_uniform_sky_exact(tracer):
    """A non-absorbing medium in a uniform radiance field leaves it uniform, whatever its phase:
    in-scattered L = L_sky (1 - T), T = exp(-sigma_t tau / mu_v) of the exact medium. With the
    forward peak truncated (delta-M) the light that only scattered within the cone is still
    in-scattered light, not transmittance."""
    values = slab_values(sigma_s=0.01, sigma_a=0.0, hg_g=0.9, light_sources="sky", truth_forward_cone=10.0,
                         ambient_color=(0.5, 0.5, 0.5), ambient_strength=2.0)
    thickness = 100.0  # tau = 1 straight down
    got = trace_slab(tracer, values, thickness, spp=96)
    mu_v = -view_directions(values, (16, 16))[..., 1]
    t_exact = np.exp(-0.01 * thickness / mu_v)
    want = 1.0 * (1.0 - t_exact)  # L_sky = 0.5 * 2
    # 96 x 256 paths; f = 0.51 of HG 0.9 lies within 10 deg. Measured: in-scattered 1.0003 of the
    # closed form, transmittance 0.9993; with the cone's light counted as transmittance (the
    # nearest wrong code, as the tracer first did) 0.614 and 1.695.
    assert got[..., 0].mean() == pytest.approx(want.mean(), rel=0.03)
    assert got[..., 3].mean() == pytest.approx(t_exact.mean(), rel=0.03)


def sun_pixels_through_thin_slab(tracer, spp, seed=0):
    """The single scattering of a thin J&dE slab seen from below toward the sun, 16x16 pixels of 0.6 deg
    (the phase's peak, 0.7 deg wide, within one or two of them): the traced image, the pixels' integral of
    L1 on 32 x 32 rays a pixel, and each pixel's angle to the sun."""
    values = slab_values(sigma_s=0.001, sigma_a=0.001, phase_function="jendersie-deon", droplet_diameter=10.0,
                         truth_max_scattering=1, fov=10.0)
    l = sun_direction(values)
    camera = np.array([0.0, -1500.0, 0.0])
    # The sun off the pixels' corners: a quarter pixel right and up of the view's centre.
    target = camera + 1000.0 * l + np.array([30.0, 20.0, 0.0])
    values = {**values, "camera_position": tuple(camera), "camera_target": tuple(target)}
    thickness, size = 10.0, (16, 16)
    truth = tracer.pass_named("truth")
    truth.seed = seed
    try:
        got = trace_slab(tracer, values, thickness, size=size, spp=spp)[..., 0]
    finally:
        truth.seed = 0
    # L1 = E w p(theta) / mu_v exp(-tau / mu_v) (1 - exp(-a tau)) / a, a = 1 / mu_s - 1 / mu_v: the light
    # scattered at optical depth x below the top, exp(-x / mu_s) of the sun's, leaves by the bottom
    # through exp(-(tau - x) / mu_v).
    d = view_directions(values, (32 * size[0], 32 * size[1]))
    tau, mu_v = 0.002 * thickness, d[..., 1]
    a = 1 / l[1] - 1 / mu_v
    depth = np.where(np.abs(a * tau) > 1e-9, -np.expm1(-a * tau) / np.where(a == 0, 1, a), tau)
    want = E_SUN * 0.5 * np.vectorize(jendersie_deon(10.0))(d @ l) / mu_v * np.exp(-tau / mu_v) * depth
    want = want.reshape(size[1], 32, size[0], 32).mean(axis=(1, 3))
    return got, want, np.degrees(np.arccos(np.clip(view_directions(values, size) @ l, -1, 1)))


def test_sun_pixels_through_a_thin_slab_by_the_phase_peak(tracer):
    """The pixels around the sun, where the peak's light changes a hundredfold within a pixel: each
    within 2 deg of the sun against its integral over the pixel (single scattering at each collision of
    a camera ray near the sun, truth/path_trace.frag; the pixel's points stratified,
    truth/pixel_sampling.glsl)."""
    got, want, angle = sun_pixels_through_thin_slab(tracer, spp=128)
    core = angle < 2.0
    assert core.sum() >= 9
    rel = np.abs(got[core] - want[core]) / want[core]
    # Measured at 128 paths a pixel, seeds 0 .. 3: the 34 pixels' sum 0.9835, 0.9857, 0.9849, 0.9868 of the
    # integral (at 512 paths 0.9851, 0.9915), the worst pixel 10, 17, 11 and 12 % off; the pixels 2 .. 5 deg
    # out 1.0012 .. 0.9998. With single scattering scored at the real collisions alone (NEAR_SUN_DEG 0, or
    # no least number of collisions a chunk: the same in this slab): 0.991, 0.925, 0.896, 1.055, the worst
    # pixel 100 .. 150 % off (the tracer before: 1.32, 1.10, 1.00, 1.16, 100 .. 183 %).
    assert got[core].sum() / want[core].sum() == pytest.approx(1.0, abs=0.03)
    assert rel.max() < 0.5
