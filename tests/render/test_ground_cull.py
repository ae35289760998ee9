"""The clouds pass's cells (glsl/render/clouds_cells.vert, playground/render/cloud_passes.py): a cell whose
rays all meet the ground before the layer is left out, and the target, cleared first, holds there what
the march writes for such a ray. The reference is the same pass drawn as one full-screen triangle, every
texel marched."""

from __future__ import annotations

import numpy as np
import pytest

from playground.render import cloud_passes as clouds_pass
from playground import schema
from playground.gpu.passes import Pass
from playground.render.renderer import Renderer
from playground.probe import context

from helpers.render import fast_values

#: A camera 800 m up looking down: most of the frame is ground, and the horizon crosses a row of cells.
LEVEL = {"camera_target": (-2500.0, -1200.0, -15000.0), "taa_frames": 1}
SENTINEL = 7.0


def full_screen(r: Renderer) -> None:
    """Draw r's clouds pass as the full-screen triangle, every texel marched."""
    p = r.pass_named("clouds")
    p.vertex = None
    p.geometry = lambda size: Pass.geometry(p, size)
    p.execute = lambda renderer, frame, program, uniforms, fbo: renderer.draw_pass(p, program, uniforms, fbo)


def clouds_targets(values, size, cells: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The clouds pass's colour and depth targets, and which texels its draw left as they were: the slot
    holds a sentinel (alpha SENTINEL) before the frame is drawn again, and the pass's own clear is kept
    out of the second frame."""
    r = Renderer(context())
    try:
        if not cells:
            full_screen(r)
        r.render(values, size, frame=0)
        slot = r._last.slot.fbo
        slot.use()
        slot.clear(0.0, 0.0, 0.0, SENTINEL)
        p = r.pass_named("clouds")
        p.execute = lambda renderer, frame, program, uniforms, fbo: renderer.draw_pass(p, program, uniforms, fbo)
        r.render(values, size, frame=0)
        colour, depth = r.read_float("clouds"), r.read_float("depth")
        return colour, depth, colour[..., 3] == SENTINEL
    finally:
        r.release()


@pytest.mark.parametrize("size", [(64, 36), (61, 37)])
@pytest.mark.parametrize("changes", [{}, {"render_scale": "half"}, {"view": "aerial"}])
def test_the_cells_give_the_full_screen_march(size, changes):
    """With the cells left out (16 rows of 36), the clouds pass's targets are the full-screen
    march's exactly, at sizes that are not a whole number of cells too. Planted: a cell judged by its
    centre's ray alone, 73 texels of 64x36 differ (in the cells that the horizon crosses)."""
    values = fast_values(**LEVEL, **changes)
    colour, depth, culled = clouds_targets(values, size)
    ref_colour, ref_depth, untouched = clouds_targets(values, size, cells=False)
    assert not untouched.any()
    assert culled.mean() >= 0.4, culled.mean()  # 16 rows of 36 at 64x36
    # What the pass's clear (kept out of these frames) gives the left-out texels in a real frame.
    assert np.all(ref_colour[culled] == (0.0, 0.0, 0.0, 1.0))
    assert np.all(ref_depth[culled][:, 0] == values["max_distance"])
    drawn = ~culled
    assert np.array_equal(colour[drawn], ref_colour[drawn])
    assert np.array_equal(depth[drawn], ref_depth[drawn])


def test_the_target_is_cleared_to_the_march_of_a_ray_into_the_ground():
    """In a real frame (the pass's own clear), the whole target is the full-screen march's. Planted: the
    colour cleared to a transmittance of 0, every left-out texel differs."""
    values = fast_values(**LEVEL)
    r, ref = Renderer(context()), Renderer(context())
    try:
        full_screen(ref)
        for renderer in (r, ref):
            renderer.render(values, (64, 36), frame=0)
        assert np.array_equal(r.read_float("clouds"), ref.read_float("clouds"))
        assert np.array_equal(r.read_float("depth"), ref.read_float("depth"))
    finally:
        r.release()
        ref.release()


@pytest.mark.parametrize("changes", [
    {"camera_position": (-2500.0, 2500.0, 0.0)},   # inside the layer (1500-4000 m)
    {"camera_position": (-2500.0, 6000.0, 0.0)},   # above it, looking down onto its top
    {"view": "density"},                          # a view whose empty ray writes no transmittance of 1
    {"ground_cull": False},                       # the switch (the bench's reference and the talk's rungs)
])
def test_no_cell_is_left_out_where_rays_into_the_ground_can_meet_the_layer(changes):
    values = fast_values(**{**LEVEL, **changes})
    _, _, untouched = clouds_targets(values, (64, 36))
    assert not untouched.any(), untouched.mean()


def test_the_cell_size_is_the_shaders():
    """The pass's cell count and the vertex shader's grid are one constant (CLOUD_CELL, a define); the
    views whose empty ray is not the cleared value, and temporal upscaling (whose target's texels are
    blocks), leave no cell out."""
    r = Renderer(context())
    p = r.pass_named("clouds")
    r.release()
    values = fast_values()
    assert p.extra_defines(values)["CLOUD_CELL"] == clouds_pass.CLOUD_CELL
    assert p.geometry((61, 37))[1] == (-(-61 // clouds_pass.CLOUD_CELL)) * (-(-37 // clouds_pass.CLOUD_CELL))
    assert clouds_pass.CloudsPass.ground_cull(values)
    for changes in ({"view": "coverage"}, {"view": "transmittance"}, {"temporal_upscale": True}, {"ground_cull": False}):
        assert not clouds_pass.CloudsPass.ground_cull(schema.override(values, changes, "test")), changes
