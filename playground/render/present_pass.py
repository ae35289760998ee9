"""The present pass: the upsample of a reduced clouds pass, the clouds over what lies behind them,
exposure, tone mapping and sRGB, into the caller's output (``glsl/render/present.frag``).
"""

from __future__ import annotations

from typing import Any, Mapping

import moderngl

from ..gpu.passes import Pass
from ..schema import RENDER_SCALES
from .frame import Frame, FrameHost
from .path_tracer import LUMINANCE, path_traced

#: The views that show what lies behind the clouds, or a term of it: the background pass runs in them.
BACKGROUND_VIEWS = ("final", "atmosphere", "aerial", "ground", "shadow")


def shows_background(values: Mapping[str, Any]) -> bool:
    """The view shows what lies behind the clouds (the background pass runs)."""
    return values["view"] in BACKGROUND_VIEWS


def upsampled(values: Mapping[str, Any]) -> bool:
    """The present pass upsamples a reduced clouds pass (the real-time one: the truth is at full size)."""
    return not path_traced(values) and RENDER_SCALES[values["render_scale"]] > 1


class PresentPass(Pass):
    """Into the caller's output: the upsample, the clouds over the background, exposure, tone mapping, sRGB;
    in the split and difference views, the truth beside the real-time image (glsl/render/truth_display.glsl)."""

    def extra_defines(self, values: Mapping[str, Any], frame: Frame | None = None) -> dict[str, int]:
        upsample = upsampled(values)
        # A float output (--out FILE.npy) receives linear radiance: no exposure, tone mapping or sRGB.
        linear = frame is not None and frame.output.color_attachments[0].dtype == "f4"
        mode = values["render_mode"]
        separable = frame is not None and "upsample_rows" in frame.textures
        return {"UPSAMPLE": int(upsample), "SEPARABLE_UPSAMPLE": int(upsample and separable),
                "LINEAR_OUTPUT": int(linear), "BACKGROUND": int(shows_background(values)),
                "SPLIT_VIEW": int(mode == "split"), "DIFFERENCE_VIEW": int(mode == "difference")}

    def extra_uniforms(self, renderer: FrameHost, frame: Frame, first_unit: int) -> dict[str, Any]:
        return {"u_luminanceWeights": tuple(float(w) for w in LUMINANCE)}

    def output(self, renderer: FrameHost, frame: Frame) -> moderngl.Framebuffer:
        return frame.output
