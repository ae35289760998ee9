"""Temporal upscaling (playground/render/upscale.py, glsl/render/upscale.frag): one pixel of every 4x4
block per frame, the rest reprojected from the history and clamped.

The references are renders of every pixel (temporal_upscale off) by a renderer of their own.
Frames are 48x27 with short marches.
"""

from __future__ import annotations

import numpy as np
import pytest

from playground import schema
from playground.bench.ladder import rmse
from playground.render.renderer import Renderer
from playground.probe import context
from playground.probe import evaluate
from playground.render.upscale import CYCLE, RASTER_TILE, UPSCALE_BLOCK, UPSCALE_COLUMN_GROUPS, block_pixel, clouds_size, jitter_index, upscale_layout

from helpers.render import fast_values

SIZE = (48, 27)


def full_render(values: dict) -> np.ndarray:
    """The converged image of every pixel marched, by a renderer of its own."""
    r = Renderer(context())
    try:
        r.render_converged(schema.override(values, {"temporal_upscale": False}, "test"), SIZE)
        return r.read()
    finally:
        r.release()


@pytest.mark.parametrize("render", [(160, 90), (320, 180), (480, 270), (13, 7)])
def test_the_clouds_target_holds_every_block_once_its_column_groups_on_tiles_of_their_own(render):
    stride, across = upscale_layout(render)
    width, height = clouds_size({"temporal_upscale": True}, render)
    assert across == -(-render[0] // UPSCALE_BLOCK) and height == -(-render[1] // UPSCALE_BLOCK)
    assert stride % RASTER_TILE == 0 and UPSCALE_COLUMN_GROUPS > 1
    # Every texel of the target, through the shader's blockOfTexel, and back through texelOfBlock.
    x, y = np.meshgrid(np.arange(width, dtype=np.float64), np.arange(height, dtype=np.float64))
    args = dict(includes=["render/upscale_layout.glsl"], uniforms={"u_upscaleLayout": (stride, across)},
                defines={"UPSCALE_COLUMN_GROUPS": UPSCALE_COLUMN_GROUPS})
    block = evaluate("vec2(blockOfTexel(ivec2(x, y)))", x=x.ravel(), y=y.ravel(), **args).reshape(height, width, 2)
    real = block[..., 0] < across
    blocks = block[real].astype(int)
    # Each block of the grid is held by exactly one texel...
    assert len({tuple(b) for b in blocks}) == across * height == len(blocks)
    back = evaluate("vec2(texelOfBlock(ivec2(bx, by)))", bx=blocks[:, 0].astype(float), by=blocks[:, 1].astype(float),
                    **args)
    np.testing.assert_array_equal(back, np.stack([x[real], y[real]], 1))
    # ...and a group's blocks lie on tiles no other group's do (a 2-thread rasteriser runs them apart).
    group = blocks[:, 0] % UPSCALE_COLUMN_GROUPS
    tiles = [set(x[real][group == g].astype(int) // RASTER_TILE) for g in range(UPSCALE_COLUMN_GROUPS)]
    assert all(tiles[g].isdisjoint(tiles[h]) for g in range(len(tiles)) for h in range(g))
    # (The blocks side by side, the target before the groups: 40 blocks across at 640x360 in one tile.
    # Planted, a group's offset left out of blockOfTexel: the even block columns held twice, the odd ones by none.)


def test_the_order_covers_the_block_in_16_frames_and_the_window_advances_per_visit():
    pixels = {block_pixel(f) for f in range(CYCLE)}
    assert pixels == {(float(x), float(y)) for x in range(UPSCALE_BLOCK) for y in range(UPSCALE_BLOCK)}
    values = fast_values(taa_frames=3, temporal_upscale=True)
    # One pixel's visits, 16 frames apart, take the window's jitter indices 0, 1, 2 in turn.
    assert [jitter_index(values, 5 + CYCLE * v) for v in range(3)] == [0, 1, 2]


@pytest.mark.parametrize("n", [1, 3])
def test_a_still_view_converges_to_the_full_render(fresh, n):
    values = fast_values(taa_frames=n, temporal_upscale=True, blue_noise=True)
    fresh.render_converged(values, SIZE)
    # Every pixel marched n times at the window's n jitters: the window's own mean (measured 0.0 for
    # n = 1 and 3; the history clamped though nothing moved, the planted bug: 0.024 for n = 1).
    assert rmse(fresh.read(), full_render(values)) < 0.004


def _panned(values: dict, metres: float) -> dict:
    target = list(values["camera_target"])
    target[0] += metres
    return schema.override(values, {"camera_target": tuple(target)}, "test")


def test_a_camera_move_gives_the_full_render_of_the_new_view(fresh):
    a = fast_values(temporal_upscale=True, taa_frames=1)
    fresh.render_converged(a, SIZE)
    b = _panned(a, 1500.0)
    fresh.render(b, SIZE, frame=CYCLE)
    target = full_render(b)
    error = rmse(fresh.read(), target)
    # One frame after the move 1/16 of the pixels are new. Reprojected: measured 0.042; the history
    # read where it lies (the planted bug): 0.059.
    assert error < 0.05


def test_a_slider_jump_leaves_no_ghost(fresh):
    a = fast_values(temporal_upscale=True, taa_frames=1, coverage=0.35)
    fresh.render_converged(a, SIZE)
    b = schema.override(a, {"coverage": 0.7}, "test")
    target = full_render(b)
    errors = []
    for f in range(CYCLE):
        fresh.render(b, SIZE, frame=CYCLE + f)
        errors.append(rmse(fresh.read(), target))
    # Half-way the unmarched half is the old sky clamped to the new samples' range: measured 0.060
    # (without the clamp, the planted bug: 0.097).
    assert errors[CYCLE // 2 - 1] < 0.075
    # After 16 frames every pixel has been marched anew: measured 0.0.
    assert errors[-1] < 0.004
