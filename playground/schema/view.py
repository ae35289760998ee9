"""The camera's parameters and the output's: exposure, tone mapping, the debug views, the render scale and temporal upscaling."""

from __future__ import annotations

from .param import Param, param

#: ``cloud-light``: the final term's light from the clouds alone, before the air in front of them and
#: with no sky behind: what the path tracer computes (the bench's error against the truth reads it).
VIEWS = ("final", "coverage", "type", "profile", "density", "transmittance", "single", "multiple", "ambient",
         "cloud-light", "atmosphere", "aerial", "shadow", "ground")
#: Render pixels per side of the block of which temporal upscaling marches one pixel a frame (render/upscale.frag).
UPSCALE_BLOCK = 4
#: Groups of block columns of the upscaling's clouds target, each starting on a raster tile of its own
#: (playground/render/upscale.py, render/upscale_layout.glsl).
UPSCALE_COLUMN_GROUPS = 2
#: Output pixels per clouds-pass pixel, along each side, for each ``render_scale`` (and ``table_scale``).
RENDER_SCALES = {"full": 1, "half": 2, "quarter": 4}

PARAMS: tuple[Param, ...] = (
    # -- Camera ----------------------------------------------------------------------------------
    param("camera_position", "vec3", (-2500.0, 800.0, 0.0), "camera", "Camera position (y is altitude).", -200000.0, 200000.0, unit="m"),
    param("camera_target", "vec3", (-2500.0, 4500.0, -15000.0), "camera", "Point the camera looks at.", -200000.0, 200000.0, unit="m"),
    param("fov", "float", 65.0, "camera", "Vertical field of view.", 10.0, 150.0, unit="deg"),
    # -- Output ----------------------------------------------------------------------------------
    param("exposure", "float", 1.0, "output", "Exposure: radiance multiplier before tone mapping.", 0.01, 64.0, log=True),
    param("tone_mapping", "choice", "aces", "output", "Tone mapping operator.", kind="define", choices=("none", "reinhard", "aces")),
    param("view", "choice", "final", "output", "What the frame shows: the final image or one term alone (a debug view).", kind="define", choices=VIEWS),
    param("render_scale", "choice", "full", "output",
       "Resolution of the clouds pass: each side of the output, half or quarter of it (rounded up), upsampled to the output.",
       kind="host", choices=("full", "half", "quarter")),
    param("background_scale", "choice", "full", "output",
       "Resolution of what lies behind the clouds (the sky, the ground through the air): each side of the output, "
       "half or quarter of it (rounded up), stretched bilinear to the output. The live window lowers it while the "
       "view moves, where the whole background is made anew at every move.",
       kind="host", choices=("full", "half", "quarter")),
    param("temporal_upscale", "bool", False, "output",
       "Temporal upscaling (Nubis): each frame marches one render pixel of every 4x4 block, in an order that "
       "covers the block in 16 frames, and the others are the history reprojected by the camera's motion and "
       "clamped to the new samples around them (the window's N samples of a pixel then take 16 N frames).",
       kind="host"),
    param("upsample_filter", "choice", "bilinear", "output",
       "How a reduced clouds pass is upsampled: bilinear (the nearest to the full-resolution image, and the "
       "cheapest), Catmull-Rom, or edge-aware (a joint bilateral on transmittance that keeps cloud edges sharpest).",
       kind="define", choices=("bilinear", "catmull-rom", "edge-aware"), requires={"render_scale": ("half", "quarter")}),
    param("target_frame_ms", "float", 33.0, "output",
       "The live window's frame time to hold while the picture moves (a drag, a slider, the wind playing): it "
       "lowers the render scale, then its own resolution, until a frame fits, and goes back to full quality "
       "once nothing moves (33 ms: 30 frames a second; 0: always full quality; renders and the bench ignore "
       "it).", 0.0, 2000.0, unit="ms", kind="host"),
)
