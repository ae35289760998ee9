"""Empty space in one step (``space_skipping``): the coverage majorants the frame bakes against their
numpy statement, the march's bound of the density against the density itself at random points of the
layer, the cells a walk jumps against the density along them, and the skipping frame against the
frame without it."""

from __future__ import annotations

import numpy as np
import moderngl

from playground import schema
from playground.render.majorant import SKIP_MAJORANT, TRUTH_MAJORANT, coverage_majorant
from playground.render.noise import NoiseTextures
from playground.probe import context, evaluate
from helpers.render import fast_values, render, renderer


def _weather_r(texture) -> np.ndarray:
    w, h = texture.size
    return np.frombuffer(texture.read(), np.uint8).reshape(h, w, 4)[..., 0] / np.float32(255.0)


def _cells_texture(ctx, cells: np.ndarray):
    tex = ctx.texture(cells.shape[::-1], 1, np.ascontiguousarray(cells, np.float32).tobytes(), dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.repeat_x = tex.repeat_y = True
    return tex


def test_the_frame_bakes_both_majorants_as_numpy_does():
    r = renderer()
    render(fast_values(space_skipping=True), (16, 16))
    weather = r.weather_map()[..., 0] / np.float32(255.0)
    got = r.read_float(SKIP_MAJORANT.name)[::-1, :, 0]
    np.testing.assert_allclose(got, coverage_majorant(weather, cell=SKIP_MAJORANT.cell, reach=0), atol=1e-6)
    render(fast_values(render_mode="path-traced"), (16, 16))
    got = r.read_float(TRUTH_MAJORANT.name)[::-1, :, 0]
    np.testing.assert_allclose(got, coverage_majorant(weather, cell=TRUTH_MAJORANT.cell, reach=1), atol=1e-6)
    # With the shader's reach starting one texel late (its one-texel dilation dropped on the low side,
    # the nearest wrong code) 80 of the 256 space cells are below numpy's, by up to 0.388.


def _layer_points(rng, n: int) -> np.ndarray:
    return np.stack([rng.uniform(-40000, 40000, n), rng.uniform(1400, 4100, n), rng.uniform(-40000, 40000, n)], 1)


def test_the_space_bound_is_above_the_density_at_random_points_of_the_layer():
    """profileDensityBound on a point's own space cell >= cloudDensity there, at 4096 random points."""
    values = fast_values(coverage=0.7, coverage_shape=0.5, anvil_bias=0.6, space_skipping=True)
    ctx = context()
    noise = NoiseTextures.create(ctx, values)
    tex = _cells_texture(ctx, coverage_majorant(_weather_r(noise.weather), cell=SKIP_MAJORANT.cell, reach=0))
    try:
        p = _layer_points(np.random.default_rng(11), 4096)
        uniforms = {**schema.uniforms(values), "u_time": 0.0, "u_detailMinimum": noise.detail_minimum}
        textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather,
                    "u_coverageMajorant": tex}
        defines = {**schema.defines(values), **SKIP_MAJORANT.defines()}
        args = dict(includes=["render/space_skipping.glsl"], uniforms=uniforms, textures=textures,
                    defines=defines, x=p[:, 0], y=p[:, 1], z=p[:, 2])
        bound = evaluate("profileDensityBound(majorantCell(ivec2(floor(weatherTexel(vec2(x, z)) / float(MAJORANT_CELL)))),"
                         " vec3(x, y, z), vec3(x, y, z), 0.0)", **args)
        rho = evaluate("cloudDensity(vec3(x, y, z))", **args)
        assert (rho > 0).sum() > 500  # the points meet cloud
        assert (bound <= 0).sum() > 300  # and the bound proves empty places
        margin = bound - rho
        assert margin.min() >= -1e-6, f"{(margin < -1e-6).sum()} points above the bound"
        # Measured: no violation (511 points in cloud, 1152 proven empty; where rho > 0 the least
        # margin is 0.142 and the bound a median 4.6x rho). With each cell's centre texel in place of
        # the largest of its texels (no neighbourhood max, the nearest wrong code) 52 points exceed
        # it, by up to 0.413. (Dropping only the one-texel dilation of the filtering moves no point
        # of 4096, nor of 8192 within a texel of a cell's edge, over the bound: the bound's slack,
        # the base noise, hides it; the bake test above pins it.)
    finally:
        tex.release()
        noise.release()


def test_a_walk_jumps_only_cells_without_cloud():
    """Along 2048 random rays of the layer, the stretch walkEmptyCells jumps (at skip_density 0)
    holds no density at any of 48 points along it."""
    values = fast_values(coverage=0.5, coverage_shape=0.5, anvil_bias=0.6, space_skipping=True, skip_density=0.0)
    ctx = context()
    noise = NoiseTextures.create(ctx, values)
    tex = _cells_texture(ctx, coverage_majorant(_weather_r(noise.weather), cell=SKIP_MAJORANT.cell, reach=0))
    try:
        rng = np.random.default_rng(7)
        n, k = 2048, 48
        o = _layer_points(rng, n)
        d = rng.normal(size=(n, 3))
        d[:, 1] *= 0.2  # mostly along the layer, as the march's long rays are
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        common = dict(includes=["render/space_skipping.glsl"],
                      uniforms={**schema.uniforms(values), "u_time": 0.0, "u_detailMinimum": noise.detail_minimum},
                      textures={"u_baseNoise": noise.base, "u_detailNoise": noise.detail,
                                "u_weatherMap": noise.weather, "u_coverageMajorant": tex},
                      defines={**schema.defines(values), **SKIP_MAJORANT.defines()})
        stop = evaluate("walkEmptyCells(vec3(ox, oy, oz), vec3(dx, dy, dz), 0.0, 20000.0).x", **common,
                        ox=o[:, 0], oy=o[:, 1], oz=o[:, 2], dx=d[:, 0], dy=d[:, 1], dz=d[:, 2])
        walked = stop > 0
        assert walked.sum() > 500 and stop[walked].mean() > 3000  # the walks cross several cells
        s = (np.arange(k) + 0.5) / k
        p = (o[:, None, :] + d[:, None, :] * (stop[:, None] * s[None, :])[..., None]).reshape(-1, 3)
        rho = evaluate("cloudDensity(vec3(x, y, z))", **common, x=p[:, 0], y=p[:, 1], z=p[:, 2]).reshape(n, k)
        assert rho[walked].max() == 0.0, f"{(rho[walked].max(axis=1) > 0).sum()} walks jumped cloud"
        # Measured: 707 rays walk, 7.0 km on average, none over cloud. With each cell's centre texel
        # in place of the largest of its texels (the nearest wrong code) 1463 walk and 23 jump cloud
        # (up to rho 0.271).
    finally:
        tex.release()
        noise.release()


def test_the_skipping_frame_matches_the_frame_without_it():
    """The jumps move where the long steps after them sample (their phase starts at a cell's edge),
    and nothing else: the converged frame (the whole temporal window, which averages the phase's
    and the jitter's per-frame noise) stays within a measured RMSE of the frame without them."""
    from playground.bench.ladder import rmse

    r = renderer()
    frames = []
    for skipping in (False, True):
        r.render_converged(fast_values(space_skipping=skipping), (64, 36))
        frames.append(r.read())
    assert rmse(frames[1], frames[0]) < 0.01
    # Measured: RMSE 0.0024 (0.0026 before the light's samples were jittered too; one frame alone
    # 0.0085 and 0.0075, too near the nearest wrong codes for a bound). With the height bound at a cell's
    # entry alone 0.062. (The walk reading the cell next to the ray's along x, 0.0024, is caught by
    # the test above: its walks jump cloud.)
