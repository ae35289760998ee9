"""The built-in per-frame uniforms (declared in the generated ``params.glsl``, :data:`playground.schema.BUILTINS`)
and the sizes and origins they are made of: the clouds pass's size, the snapped origins of the shadow map
and the light volume, the temporal window's sub-pixel offsets."""

from __future__ import annotations

import functools
import math
from typing import Any, Mapping

import numpy as np

from ..schema import RENDER_SCALES
from ..world.wind import wind_offset
from . import bluenoise
from .light_volume import light_volume_origin
from .upscale import block_pixel, jitter_index, upscale_layout


def render_size(values: Mapping[str, Any], size: tuple[int, int]) -> tuple[int, int]:
    """Size of the clouds pass for an output of ``size``: each side divided by the scale, rounded up."""
    scale = RENDER_SCALES[values["render_scale"]]
    return (-(-size[0] // scale), -(-size[1] // scale))


#: The shadow maps' origins move in steps of this many of their texels: a camera moving across a map makes
#: it anew once a step rather than at every texel (an orbit in the window at 1280x720 had made both maps
#: anew in one frame of four, 14 ms of a 33 ms budget each time), and sits at most this many texels off the
#: map's centre: 3 % of the near map's half-width, 12.5 % of the far one's at the defaults.
SHADOW_ORIGIN_STEP_TEXELS = 4


def shadow_origin(values: Mapping[str, Any], far: bool = False) -> tuple[float, float]:
    """The shadow map's origin o (glsl/shadow/shadow_frame.glsl): the camera's (x, z) snapped to a grid of
    SHADOW_ORIGIN_STEP_TEXELS of the map's texels, so that the map does not swim as the camera moves.
    Computed here rather than in the shader so that the map, a cached pass keyed on what it reads, is
    rebuilt only when o moves, not at every step of a moving camera. ``far``: the far map's
    (far_shadow_extent, far_shadow_map_size)."""
    prefix = "far_" if far else ""
    step = 2.0 * float(values[f"{prefix}shadow_extent"]) / int(values[f"{prefix}shadow_map_size"]) \
        * SHADOW_ORIGIN_STEP_TEXELS
    x, _, z = values["camera_position"]
    return (math.floor(x / step) * step, math.floor(z / step) * step)


@functools.lru_cache(maxsize=None)
def pixel_offsets(taa_frames: int) -> np.ndarray:
    """The (N, 2) sub-pixel offsets, in render pixels, that frames 0..N-1 of the window shift by (found
    once for each N: read-only)."""
    offsets = bluenoise.n_rooks(taa_frames)
    offsets.flags.writeable = False
    return offsets


def frame_builtins(values: Mapping[str, Any], size: tuple[int, int], time: float, frame: int,
                   noise) -> tuple[dict[str, Any], tuple[int, tuple[float, float]]]:
    """The built-in uniforms of frame ``frame`` of ``size`` at ``time`` with the baked ``noise``, and its
    (jitter index, sub-pixel offset) in the temporal window."""
    width, height = size
    n = int(values["taa_frames"])
    jitter = jitter_index(values, frame)
    offset = tuple(float(v) for v in pixel_offsets(n)[jitter])
    builtins = {"u_time": float(time), "u_windOffset": wind_offset(values, time), "u_frame": int(frame),
                "u_resolution": (float(width), float(height)),
                "u_renderScale": float(RENDER_SCALES[values["render_scale"]]), "u_taaFrames": n,
                "u_taaIndex": jitter, "u_pixelJitter": offset,
                "u_upscalePixel": block_pixel(frame), "u_upscaleLayout": upscale_layout(render_size(values, size)),
                "u_detailMinimum": noise.detail_minimum, "u_detailMean": noise.detail_mean,
                "u_detailMaximum": noise.detail_maximum, "u_detailFrequency": int(values["detail_frequency"]),
                "u_shadowOrigin": shadow_origin(values), "u_farShadowOrigin": shadow_origin(values, far=True), "u_lightVolumeOrigin": light_volume_origin(values)}
    return builtins, (jitter, offset)
