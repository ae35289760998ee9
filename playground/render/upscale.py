"""Temporal upscaling (``temporal_upscale``): Nubis's one pixel in 16 per frame.

Each frame the clouds pass marches one render pixel of every 4x4 block
(:data:`UPSCALE_ORDER`: the 16 frames of a cycle cover the block, each pixel as far
as can be from the last few), into a target of a sixteenth of the render pixels.
The upscale pass (``glsl/render/upscale.frag``) builds the render-resolution image
from it and its own history: the pixel marched this frame takes its new sample,
every other pixel the history reprojected by the camera's motion, clamped to the
range of the new samples around it so that history the motion or a change of the
clouds made stale does not ghost. The temporal-AA window still works: a pixel's
successive samples (one every 16 frames, at the window's successive jitter
indices) are averaged over the last ``taa_frames`` of them.

Reference: A. Schneider, "The Real-time Volumetric Cloudscapes of Horizon Zero
Dawn", SIGGRAPH 2015 (one pixel in 16 per frame, reprojection); B. Karis, "High
Quality Temporal Supersampling", SIGGRAPH 2014 (neighbourhood clamping).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

import moderngl

from ..gpu.passes import Pass
from ..schema import UPSCALE_BLOCK, UPSCALE_COLUMN_GROUPS
from .frame import FrameHost

#: The block's pixel (index x + 4 y) marched in each frame of the 16-frame cycle: the 4x4 Bayer
#: order, so that every 2, 4 and 8 consecutive frames spread their pixels evenly over the block.
UPSCALE_ORDER = (0, 10, 8, 2, 5, 15, 13, 7, 1, 11, 9, 3, 4, 14, 12, 6)
CYCLE = UPSCALE_BLOCK * UPSCALE_BLOCK
#: The side of the tiles a software rasteriser (Mesa's llvmpipe) bins a pass into and hands its threads:
#: a pass within one tile runs on one thread.
RASTER_TILE = 64


def upscale_defines() -> dict[str, int]:
    """The defines of every shader that writes or reads the clouds target when upscaling."""
    return {"UPSCALE_BLOCK": UPSCALE_BLOCK, "UPSCALE_COLUMN_GROUPS": UPSCALE_COLUMN_GROUPS}


def upscaling(values: Mapping[str, Any]) -> bool:
    return bool(values.get("temporal_upscale", False))


def block_pixel(frame: int) -> tuple[float, float]:
    """The pixel of its block, (x, y) in render pixels, that every block marches in frame ``frame``."""
    i = UPSCALE_ORDER[int(frame) % CYCLE]
    return (float(i % UPSCALE_BLOCK), float(i // UPSCALE_BLOCK))


def jitter_index(values: Mapping[str, Any], frame: int) -> int:
    """The temporal-AA window's index k of this frame's samples. Upscaling, a pixel is marched every
    16th frame, so k counts its visits: its successive samples take the window's successive jitters."""
    n = int(values["taa_frames"])
    return (int(frame) // CYCLE) % n if upscaling(values) else int(frame) % n


def frames_to_converge(values: Mapping[str, Any]) -> int:
    """Frames that fill the window of a still view: ``taa_frames``, times 16 when upscaling."""
    return int(values["taa_frames"]) * (CYCLE if upscaling(values) else 1)



def upscale_blocks(render_size: tuple[int, int]) -> tuple[int, int]:
    """Blocks across and down the render pixels: one marched pixel each per frame."""
    return tuple(-(-side // UPSCALE_BLOCK) for side in render_size)


def upscale_layout(render_size: tuple[int, int]) -> tuple[int, int]:
    """(stride, blocks across) of the clouds target when upscaling. Block column b lies in group
    g = b mod UPSCALE_COLUMN_GROUPS, at x = g stride + b div UPSCALE_COLUMN_GROUPS, and each group starts on
    a tile of its own: the sixteenth of the pixels at 640x360 (40x23 blocks) fitted one 64x64 tile, which
    llvmpipe ran on one of its threads. The texels between groups stand for no block (the pass discards
    them; render/upscale_layout.glsl)."""
    across = upscale_blocks(render_size)[0]
    return (RASTER_TILE * -(-_columns_per_group(across) // RASTER_TILE), across)


def _columns_per_group(across: int) -> int:
    return -(-across // UPSCALE_COLUMN_GROUPS)


def clouds_size(values: Mapping[str, Any], render_size: tuple[int, int]) -> tuple[int, int]:
    """The clouds pass's target: the render size, or when upscaling one texel per block, its columns in
    groups (upscale_layout)."""
    if not upscaling(values):
        return tuple(render_size)
    stride, across = upscale_layout(render_size)
    return ((UPSCALE_COLUMN_GROUPS - 1) * stride + _columns_per_group(across), upscale_blocks(render_size)[1])


@dataclass
class _History:
    colour: moderngl.Texture   # rgb premultiplied radiance, a transmittance
    count: moderngl.Texture    # r: samples of the pixel in its running mean, g: 1 if marched since the last change
    fbo: moderngl.Framebuffer

    def release(self) -> None:
        self.fbo.release()
        self.colour.release()
        self.count.release()


@dataclass
class UpscalePass(Pass):
    """The render-resolution image from this frame's sixteenth of the pixels and the reprojected history."""

    #: reproject the history by the camera's motion (False reads it where it lies: tests plant that)
    reproject: bool = True
    #: clamp the history to the new samples' neighbourhood (False: tests plant that)
    clamp: bool = True
    _buffers: list = field(default_factory=list, init=False, repr=False)
    _write: int = field(default=0, init=False)
    _camera: tuple | None = field(default=None, init=False, repr=False)
    _filled: bool = field(default=False, init=False)
    _time: float | None = field(default=None, init=False, repr=False)
    _resets: int | None = field(default=None, init=False, repr=False)  # the renderer's count of history resets

    def extra_defines(self, values: Mapping[str, Any], frame=None) -> dict[str, int]:
        return {**upscale_defines(), "REPROJECT": int(self.reproject)}

    def output(self, renderer: FrameHost, frame) -> moderngl.Framebuffer:
        size = tuple(frame.render_size)
        if not self._buffers or self._buffers[0].colour.size != size:
            self.release()
            self._buffers = [self._make(renderer, size) for _ in range(2)]
        return self._buffers[self._write].fbo

    @staticmethod
    def _make(renderer: FrameHost, size) -> _History:
        colour = renderer.ctx.texture(size, 4, dtype="f4")
        count = renderer.ctx.texture(size, 2, dtype="f4")
        for tex in (colour, count):
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        count.filter = (moderngl.NEAREST, moderngl.NEAREST)
        return _History(colour, count, renderer.ctx.framebuffer([colour, count]))

    def extra_uniforms(self, renderer: FrameHost, frame, first_unit: int) -> dict[str, Any]:
        read = self._buffers[1 - self._write]
        read.colour.use(first_unit)
        read.count.use(first_unit + 1)
        camera = self._camera if self._filled else frame.camera
        # The window restarted (a changed parameter, size or a reset): every pixel's mean restarts.
        restart = renderer.history_resets != self._resets
        self._resets = renderer.history_resets
        time = frame.uniforms["u_time"]
        changed = not self._filled or restart or camera != frame.camera or time != self._time
        return {"u_history": first_unit, "u_historyCount": first_unit + 1,
                "u_historyValid": int(self._filled), "u_restart": int(restart),
                # The camera, the clock or the window changed: every pixel not marched now may be stale.
                "u_changed": int(changed), "u_clampHistory": int(self.clamp),
                "u_historyMoved": int(camera != frame.camera),
                "u_historyPosition": camera[0], "u_historyTarget": camera[1], "u_historyFov": float(camera[2])}

    def ran(self, key) -> None:
        super().ran(key)
        self._write = 1 - self._write

    def publish(self, frame, fbo: moderngl.Framebuffer) -> None:
        # In the resolve's place: the present pass composes it.
        frame.textures[self.name] = frame.textures["resolve"] = fbo.color_attachments[0]
        self._camera, self._filled, self._time = frame.camera, True, frame.uniforms["u_time"]

    def release(self) -> None:
        for b in self._buffers:
            b.release()
        self._buffers = []
        self._camera, self._filled, self._time, self._resets = None, False, None, None
