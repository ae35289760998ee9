"""Wrenninge's octave sum (lighting/multiple_scattering.glsl) against numpy.

``tests/fixtures/glsl/octaves_hg.glsl`` supplies ``cloudPhase`` as Henyey-Greenstein with
eccentricity g * scale (g the uniform ``u_octaveTestG``), so octave i is
b^i p_HG(cosTheta; c^i g) exp(-a^i tau).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from numpy.testing import assert_allclose

from helpers import FIXTURES

TESTS_GLSL = FIXTURES / "glsl"
MAX_OCTAVES = 8  # MAX_SCATTERING_OCTAVES in the shader

COS_THETA = [-0.9, -0.3, 0.0, 0.499, 0.9, 0.999]
TAU = [0.0, 0.5, 2.0, 8.0]
ABC = [(0.25, 0.5, 0.5), (0.5, 0.75, 0.9), (0.1, 0.3, 1.0), (0.999, 0.999, 0.999), (1.0, 1.0, 1.0)]


def f32(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def hg(mu, g):
    return (1 - g * g) / (4 * np.pi * (1 + g * g - 2 * g * mu) ** 1.5)


def octaves_reference(mu, tau, first, n, abc, g) -> np.ndarray:
    """sum_{i=first}^{n-1} b^i p_HG(mu; c^i g) exp(-a^i tau), per row, in float64 (0^0 = 1)."""
    total = np.zeros(mu.size)
    for i in range(MAX_OCTAVES):
        on = (i >= first) & (i < n)
        a, b, c = (abc[:, j] ** i for j in range(3))
        total += np.where(on, b * hg(mu, c * g) * np.exp(-a * tau), 0.0)
    return total


def octaves(probe, mu, tau, first, n, abc, g: float) -> np.ndarray:
    """scatteringOctaves over [first, n) per row, with cloudPhase = HG(g * c^i); float64."""
    # the octave bounds travel as floats holding whole numbers
    return probe("scatteringOctaves(mu, tau, int(first + 0.5), int(n + 0.5), vec3(a, b, c))",
                 includes=["octaves_hg.glsl"], include_dirs=[TESTS_GLSL], uniforms={"u_octaveTestG": g},
                 mu=mu, tau=tau, first=first, n=n, a=abc[:, 0], b=abc[:, 1], c=abc[:, 2]).astype(np.float64)


def rows(firsts, counts, abc=ABC):
    """Every (cosTheta, tau, firstOctave, octaves, abc) with first < octaves, as per-pixel columns."""
    table = [(m, t, f, n, *p) for m, t, f, n, p in itertools.product(COS_THETA, TAU, firsts, counts, abc) if f < n]
    table = np.array(table, dtype=np.float64)
    return f32(table[:, 0]), f32(table[:, 1]), table[:, 2], table[:, 3], f32(table[:, 4:7])


@pytest.mark.parametrize("g", [0.8, -0.4, 0.0])
def test_octaves_match_the_sum(probe, g):
    """Every N = 1..8 and first octave 0..2, several (a, b, c): to 1e-5 relative."""
    mu, tau, first, n, abc = rows(range(3), range(1, MAX_OCTAVES + 1))
    got = octaves(probe, mu, tau, first, n, abc, g)
    assert_allclose(got, octaves_reference(mu, tau, first, n, abc, f32(g)), rtol=1e-5, atol=0)


def test_first_octave_is_single_scattering(probe):
    """Octaves (0, 1): p_HG(cosTheta; g) exp(-tau), whatever a, b and c are."""
    g = 0.8
    mu, tau, first, n, abc = rows([0], [1])
    got = octaves(probe, mu, tau, first, n, abc, g)
    assert_allclose(got, hg(mu, f32(g)) * np.exp(-tau), rtol=1e-5, atol=0)


def test_whole_sum_is_single_plus_multiple(probe):
    """(0, N) = (0, 1) + (1, N): the renderer may draw the two parts apart."""
    g = 0.8
    mu, tau, _, n, abc = rows([0], range(2, MAX_OCTAVES + 1))
    whole = octaves(probe, mu, tau, np.zeros(mu.size), n, abc, g)
    single = octaves(probe, mu, tau, np.zeros(mu.size), np.ones(mu.size), abc, g)
    multiple = octaves(probe, mu, tau, np.ones(mu.size), n, abc, g)
    assert_allclose(whole, single + multiple, rtol=1e-6, atol=0)
    assert np.all(multiple > 0)


def test_octaves_beyond_the_maximum_are_ignored(probe):
    """N above MAX_SCATTERING_OCTAVES sums the first 8 octaves only."""
    g = 0.8
    mu, tau, first, _, abc = rows([0], [MAX_OCTAVES])
    capped = octaves(probe, mu, tau, first, np.full(mu.size, MAX_OCTAVES), abc, g)
    beyond = octaves(probe, mu, tau, first, np.full(mu.size, 12.0), abc, g)
    assert_allclose(beyond, capped, rtol=0, atol=0)


def test_zero_attenuations_give_single_scattering_only(probe):
    """a = b = c = 0: octave 0 is 0^0 = 1 times single scattering, the rest vanish; no NaN."""
    g = 0.8
    mu, tau, first, n, _ = rows([0], range(1, MAX_OCTAVES + 1), abc=[(0.0, 0.0, 0.0)])
    got = octaves(probe, mu, tau, first, n, np.zeros((mu.size, 3)), g)
    assert np.all(np.isfinite(got))
    assert_allclose(got, hg(mu, f32(g)) * np.exp(-tau), rtol=1e-5, atol=0)


# -- The renderer's own cloudPhase (lighting/cloud_phase.glsl) through the octave sum ------------
#
# The clouds pass sums octavePhases + scatteringOctavesFromPhases over the cloudPhase that
# PHASE_FUNCTION selects, each of its asymmetries g scaled by c^i. The reference is that sum
# in float64 over the published phase functions (tests/glsl/test_phase.py's numpy formulas).

from helpers import FIXTURES
from playground import schema  # noqa: E402

from helpers.phase import draine, jde_parameters  # noqa: E402

PHASE_CHOICES = {"hg": {"hg_g": 0.7}, "two-lobe-hg": {"hg_g": 0.8, "hg_back_g": -0.4, "hg_back_weight": 0.3},
                 "draine": {"draine_g": 0.6, "draine_alpha": 5.0}, "jendersie-deon": {"droplet_diameter": 10.0}}


def renderer_phase(choice: str, values: dict):
    """The phase function the renderer uses for ``choice``, as a numpy p(mu, scale): every g times scale."""
    v = {k: float(f32(values[k])) for k in ("hg_g", "hg_back_g", "hg_back_weight", "draine_g", "draine_alpha",
                                             "droplet_diameter")}
    if choice == "hg":
        return lambda mu, s: hg(mu, v["hg_g"] * s)
    if choice == "two-lobe-hg":
        w = v["hg_back_weight"]
        return lambda mu, s: (1 - w) * hg(mu, v["hg_g"] * s) + w * hg(mu, v["hg_back_g"] * s)
    if choice == "draine":
        return lambda mu, s: draine(mu, v["draine_g"] * s, v["draine_alpha"])
    g_hg, g_d, alpha, w = jde_parameters(v["droplet_diameter"])
    return lambda mu, s: (1 - w) * hg(mu, g_hg * s) + w * draine(mu, g_d * s, alpha)


def renderer_octaves_reference(phase, mu, tau, n, abc) -> np.ndarray:
    """sum_{i<n} b^i p(mu; c^i g) exp(-a^i tau) in float64."""
    total = np.zeros(mu.size)
    for i in range(MAX_OCTAVES):
        a, b, c = (abc[:, j] ** i for j in range(3))
        total += np.where(i < n, b * phase(mu, c) * np.exp(-a * tau), 0.0)
    return total


@pytest.mark.parametrize("choice", list(PHASE_CHOICES))
def test_the_renderers_cloud_phase_scales_every_lobe_by_c_to_the_i(probe, tmp_path, choice):
    """scatteringOctaves with the renderer's cloudPhase, for each phase_function, N = 1..8."""
    values = schema.override(schema.defaults(), {"phase_function": choice, **PHASE_CHOICES[choice]}, "test")
    (tmp_path / "phase_choice.glsl").write_text(f"#define PHASE_FUNCTION {schema.defines(values)['PHASE_FUNCTION']}\n")
    mu, tau, _, n, abc = rows([0], range(1, MAX_OCTAVES + 1), abc=[(0.25, 0.5, 0.5), (0.5, 0.75, 0.8)])
    got = probe("scatteringOctaves(mu, tau, 0, int(n + 0.5), vec3(a, b, c))",
                includes=["phase_choice.glsl", "lighting/cloud_phase.glsl", "lighting/multiple_scattering.glsl"],
                include_dirs=[tmp_path], uniforms=schema.uniforms(values),
                mu=mu, tau=tau, n=n, a=abc[:, 0], b=abc[:, 1], c=abc[:, 2]).astype(np.float64)
    want = renderer_octaves_reference(renderer_phase(choice, values), mu, tau, n, abc)
    error = np.max(np.abs(got / want - 1))
    print(f"{choice}: largest relative error {error:.2e}")
    # Measured: at most 4.1e-6 (jendersie-deon; the others 4e-7). With the Draine lobe's g left
    # unscaled by c^i (the octaves' attenuation ignored), draine gives 3.6 and jendersie-deon 1.5.
    assert error < 1e-4


# -- ms_model = slab: the octaves i >= 1 scaled by a two-stream slab's albedo -------------------

def slab_albedo_reference(transmittance, depth):
    """R = tau / (tau + D), tau = -ln Tr (two-stream conservative slab), 1 where D = 0; float64."""
    tau = -np.log(np.maximum(transmittance, 1e-30))
    return np.where(depth > 0, tau / np.maximum(tau + depth, 1e-300), 1.0)


def test_slab_albedo_matches_the_two_stream_form(probe):
    t, d = (f32(c) for c in zip(*itertools.product([1.0, 0.9, 0.5, 0.02, 1e-6, 0.0], [0.0, 0.5, 2.5, 13.0])))
    got = probe("slabAlbedo(t, d)", includes=["lighting/multiple_scattering.glsl", "octaves_hg.glsl"],
                include_dirs=[TESTS_GLSL], t=t, d=d).astype(np.float64)
    # Planted tau / (tau + 2 D) misses by 0.17 (measured); the bound is 1e-5 relative + 1e-6.
    assert_allclose(got, slab_albedo_reference(t, d), rtol=1e-5, atol=1e-6)


def _octave_view(model: str, **changes):
    from helpers.render import fast_values, renderer

    r = renderer()
    r.render(fast_values(view="multiple", ms_model=model, **changes), (32, 18))
    return r.read_float("resolved")


def test_slab_scales_each_rays_octaves_by_the_albedo_of_its_cloud():
    """The clouds pass's slab octaves are Wrenninge's of the same ray times R(Tr of the ray)."""
    plain = _octave_view("wrenninge")
    slab = _octave_view("slab", ms_slab_depth=2.5)
    assert plain[..., :3].max() > 0 and (plain[..., 3] < 0.5).any()
    np.testing.assert_array_equal(slab[..., 3], plain[..., 3])  # the transmittance is the model's input
    expected = plain[..., :3] * slab_albedo_reference(plain[..., 3].astype(np.float64), 2.5)[..., None]
    # Planted (measured): R(1) (no cloud) at the ray's end misses by 0.66 of the octaves' largest pixel,
    # tau / (tau + 2 D) by 0.17 of it: the bound is 1e-4 of it.
    np.testing.assert_allclose(slab[..., :3], expected, rtol=0, atol=1e-4 * plain[..., :3].max())


def test_slab_with_no_depth_is_wrenninges_sum():
    """At D = 0 the slab's octaves, gathered apart, add up to Wrenninge's (float32 rounding)."""
    plain = _octave_view("wrenninge")[..., :3]
    # Planted: rayOctaves left out at the end of the march misses by the largest pixel itself (1.0 of it).
    np.testing.assert_allclose(_octave_view("slab", ms_slab_depth=0.0)[..., :3], plain, rtol=0,
                               atol=1e-5 * plain.max())


# -- ms_model = escape: octave i weighed by the chance P^i of meeting the ray's cloud again ------

def rescatter_chance_reference(transmittance, depth):
    """P = 1 - exp(-tau / D), tau = -ln Tr, 1 where D = 0; float64."""
    tau = -np.log(np.maximum(transmittance, 1e-30))
    return np.where(depth > 0, 1.0 - np.exp(-tau / np.where(depth > 0, depth, 1.0)), 1.0)


ESCAPE_INCLUDES = dict(includes=["lighting/multiple_scattering.glsl", "octaves_hg.glsl"], include_dirs=[TESTS_GLSL])


def test_rescatter_chance_matches_the_free_path_form(probe):
    t, d = (f32(c) for c in zip(*itertools.product([1.0, 0.9, 0.5, 0.02, 1e-6, 0.0], [0.0, 0.5, 1.9, 13.0])))
    got = probe("rescatterChance(t, d)", t=t, d=d, **ESCAPE_INCLUDES).astype(np.float64)
    # Planted (measured): exp(-tau D) in place of exp(-tau / D) misses by 0.95, tau / (tau + D) (the slab's
    # albedo) by 0.20; the bound is 1e-5 relative + 1e-6 (float32's exp and log).
    assert_allclose(got, rescatter_chance_reference(t, d), rtol=1e-5, atol=1e-6)


def test_rescattered_octaves_weigh_order_i_by_the_chance_to_the_i(probe):
    """sum_{1 <= i < N} P^i orders[i]; orders[0] (single scattering) is never counted."""
    rng = np.random.default_rng(3)
    n = np.repeat(np.arange(1, MAX_OCTAVES + 1), 6).astype(np.float64)
    t = f32(rng.uniform(0.0, 1.0, n.size))
    d = f32(rng.choice([0.0, 0.7, 2.0, 6.0], n.size))
    orders = f32(rng.uniform(0.1, 2.0, (MAX_OCTAVES, n.size)))
    names = {f"o{i}": orders[i] for i in range(MAX_OCTAVES)}
    array = ", ".join(f"vec3(o{i})" for i in range(MAX_OCTAVES))
    got = probe(f"rescatteredOctaves(vec3[MAX_SCATTERING_OCTAVES]({array}), int(n + 0.5), t, d).x",
                n=n, t=t, d=d, **names, **ESCAPE_INCLUDES).astype(np.float64)
    p = rescatter_chance_reference(t, d)
    expected = sum(np.where(i < n, p ** i * orders[i], 0.0) for i in range(1, MAX_OCTAVES))
    # Planted (measured): P^(i+1) misses by 0.83 (99 % of that sum), P for every order by 2.0, orders[0]
    # counted by 1.7 (sums of 0.1 to 14); the bound is 1e-5 relative + 1e-6.
    assert_allclose(got, expected, rtol=1e-5, atol=1e-6)


def test_escape_weighs_each_octave_of_a_ray_by_the_chance_of_its_cloud():
    """The clouds pass's escape octaves are Wrenninge's octaves of the same ray, each order i (the
    difference of N = i + 2 and N = i + 1) times P(Tr of the ray)^i."""
    n = 4
    plain = [_octave_view("wrenninge", ms_octaves=k) for k in range(2, n + 1)]
    orders = [plain[0][..., :3]] + [plain[k][..., :3] - plain[k - 1][..., :3] for k in range(1, len(plain))]
    escape = _octave_view("escape", ms_octaves=n, ms_escape_depth=1.5)
    assert plain[-1][..., :3].max() > 0 and (plain[-1][..., 3] < 0.5).any()
    np.testing.assert_array_equal(escape[..., 3], plain[-1][..., 3])  # the transmittance is the model's input
    p = rescatter_chance_reference(plain[-1][..., 3].astype(np.float64), 1.5)[..., None]
    expected = sum(p ** (i + 1) * o for i, o in enumerate(orders))
    # Planted (measured): P^(i+1) in place of P^i misses by 0.077 (0.12 of the octaves' largest pixel,
    # 0.63), P for every order by 0.081 (0.13 of it): the bound is 1e-4 of it.
    np.testing.assert_allclose(escape[..., :3], expected, rtol=0, atol=1e-4 * plain[-1][..., :3].max())


def test_escape_with_no_depth_is_wrenninges_sum():
    """At D = 0 (P = 1) the escape octaves, gathered order by order, add up to Wrenninge's (float32 rounding)."""
    plain = _octave_view("wrenninge")[..., :3]
    # Planted (measured): the last order dropped (i < N - 1) misses by 0.16 (0.26 of the largest pixel).
    np.testing.assert_allclose(_octave_view("escape", ms_escape_depth=0.0)[..., :3], plain, rtol=0,
                               atol=1e-5 * plain.max())
