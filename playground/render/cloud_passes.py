"""The clouds pass, the ray march into this frame's slot of the temporal window (colour and depth), and
the resolve, the window's mean (``glsl/render/clouds.frag``, ``glsl/render/resolve.frag``).

The clouds pass draws its target as cells (``glsl/render/clouds_cells.vert``) and leaves out those whose rays all
meet the ground before the layer; the resolve reads every slot of the window and reprojects the
frames whose camera moved.
"""

from __future__ import annotations

from typing import Any, Mapping

import moderngl

from ..gpu.passes import Pass
from ..phase import asymmetry
from ..schema import CLOUD_CELL, MAX_TAA_FRAMES
from .frame import Frame, FrameHost
from .light_volume import light_volume_defines
from .majorant import SKIP_MAJORANT
from .ms_table import table_defines
from .path_tracer import LUMINANCE
from .upscale import upscale_defines, upscaling

#: The views in which the clouds pass writes, for a ray that meets no layer, (0, 0, 0, 1) and the depth
#: max_distance, what its target is cleared to where it leaves cells out (CloudsPass.ground_cull).
GROUND_CULL_VIEWS = ("final", "single", "multiple", "ambient", "cloud-light", "aerial")


class CloudsPass(Pass):
    """The ray march, into this frame's slot of the temporal window (colour and depth). It draws its
    target as cells (render/clouds_cells.vert) and leaves out those whose rays all meet the ground before
    the layer, clearing the target first to what the march writes there.

    With :attr:`ms_basis` (``playground train-ms``'s renders) ``ms_model = table`` writes three of the
    table's basis functions, one a channel, in place of the table's light (render/ms_table.py)."""

    ms_basis = False

    def extra_defines(self, values: Mapping[str, Any], frame: Frame | None = None) -> dict[str, int]:
        return {"TEMPORAL_UPSCALE": int(upscaling(values)), **upscale_defines(), **SKIP_MAJORANT.defines(),
                **light_volume_defines(), "CLOUD_CELL": CLOUD_CELL, "GROUND_CULL": int(self.ground_cull(values)),
                **table_defines(), "MS_TABLE_BASIS": int(self.ms_basis), **super().extra_defines(values, frame)}

    def extra_uniforms(self, renderer: FrameHost, frame: Frame, first_unit: int) -> dict[str, Any]:
        table = {"u_msPhaseAsymmetry": asymmetry(frame.values)} if frame.values["ms_model"] == "table" else {}
        return {**table, "u_luminanceWeights": tuple(float(w) for w in LUMINANCE)} if self.ms_basis else table

    @staticmethod
    def ground_cull(values: Mapping[str, Any]) -> bool:
        """Whether the pass leaves out the cells whose rays meet the ground first (``ground_cull``): in the
        views whose empty ray it clears the target to, and not with temporal upscaling (whose target's texels
        are blocks)."""
        return values["ground_cull"] and values["view"] in GROUND_CULL_VIEWS and not upscaling(values)

    def geometry(self, size: tuple[int, int]) -> tuple[int, int]:
        # A point a cell: squares, which a tiling rasteriser shades block by block, where two triangles
        # a cell shaded the blocks on their shared edge twice (8x8 cells of triangles: the clouds pass
        # slower than with no cell left out, 152.5 against 139.0 ms).
        return moderngl.POINTS, (-(-size[0] // CLOUD_CELL)) * (-(-size[1] // CLOUD_CELL))

    def execute(self, renderer: FrameHost, frame: Frame, program: moderngl.Program, uniforms: Mapping[str, Any],
                fbo: moderngl.Framebuffer) -> None:
        if self.ground_cull(frame.values):
            fbo.use()
            fbo.color_mask = [(True,) * 4, (False,) * 4]
            fbo.clear(0.0, 0.0, 0.0, 1.0)
            fbo.color_mask = [(False,) * 4, (True,) * 4]
            fbo.clear(float(frame.values["max_distance"]), 0.0, 0.0, 0.0)
            fbo.color_mask = [(True,) * 4, (True,) * 4]
        renderer.draw_pass(self, program, uniforms, fbo)

    def output(self, renderer: FrameHost, frame: Frame) -> moderngl.Framebuffer:
        return frame.slot.fbo

    def publish(self, frame: Frame, fbo: moderngl.Framebuffer) -> None:
        frame.textures["clouds"], frame.textures["depth"] = fbo.color_attachments


class ResolvePass(Pass):
    """The unified temporal anti-aliasing: the window's frames, reprojected where the camera moved."""

    def extra_defines(self, values: Mapping[str, Any], frame: Frame | None = None) -> dict[str, int]:
        moved = frame is not None and any(frame.moved)
        return {"TAA_FRAMES": int(values["taa_frames"]), "REPROJECT": int(moved)}

    def extra_uniforms(self, renderer: FrameHost, frame: Frame, first_unit: int) -> dict[str, Any]:
        n = len(frame.slots)
        units = []
        for i in range(MAX_TAA_FRAMES):
            (frame.slots[i] if i < n else frame.slot).texture.use(first_unit + i)
            units.append(first_unit + i)
        pad = MAX_TAA_FRAMES - n
        cams = [s.camera or frame.camera for s in frame.slots] + [frame.camera] * pad
        return {
            "u_frames": units,
            "u_valid": [int(v) for v in frame.valid] + [0] * pad,
            "u_moved": [int(m) for m in frame.moved] + [0] * pad,
            "u_anyMoved": any(frame.moved),
            "u_slotPosition": [c[0] for c in cams],
            "u_slotTarget": [c[1] for c in cams],
            "u_slotFov": [float(c[2]) for c in cams],
        }
