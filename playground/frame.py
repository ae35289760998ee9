"""The frame: the passes of :class:`~playground.pipeline.Renderer`, in order, and what they share.

:func:`default_passes` lists them: the atmosphere's look-up tables and the cloud
shadow map (cached), the clouds into the temporal window, the window's resolve,
and the final image. Three passes need more than :class:`~playground.passes.Pass`
gives: the clouds write into this frame's slot of the window (colour and depth),
the resolve reads every slot, and the present pass draws into the caller's output.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Mapping

import moderngl

from .light_volume import light_volume_defines, light_volume_on, light_volume_pass
from .majorant import SKIP_MAJORANT, TRUTH_MAJORANT
from .passes import CLOUD_MODEL_INPUTS, Pass, Size
from .weather import SimulationPass
from .truth import LUMINANCE, path_traced, traces, truth_passes
from .upscale import UpscalePass, upscale_defines, upscaling

if TYPE_CHECKING:  # pragma: no cover
    from .pipeline import Renderer

#: Output pixels per clouds-pass pixel, along each side, for each ``render_scale``.
RENDER_SCALES = {"full": 1, "half": 2, "quarter": 4}
#: Full-resolution sizes of the view's atmosphere tables, divided by ``table_scale`` (RENDER_SCALES).
SKY_VIEW_SIZE = (192, 108)
AERIAL_PERSPECTIVE_SIZE = (1024, 32)  # 32 slices of 32x32 froxels; a smaller table keeps the 32 slices
#: The views that show what lies behind the clouds, or a term of it: the background pass runs in them.
BACKGROUND_VIEWS = ("final", "atmosphere", "aerial", "ground", "shadow")
#: Most frames of the temporal window (``taa_frames``); resolve.frag holds as many slots.
MAX_TAA_FRAMES = 8


@dataclass
class Slot:
    """One frame of the temporal window: its clouds target and the camera it saw."""

    texture: moderngl.Texture
    fbo: moderngl.Framebuffer  # attachments: the slot's texture, the shared depth texture
    camera: tuple | None = None
    call: int | None = None  # the render call that wrote it

    def release(self) -> None:
        self.fbo.release()
        self.texture.release()


@dataclass
class Frame:
    """What the passes of one frame share: the values, sizes, uniforms and the textures published so far."""

    values: Mapping[str, Any]
    size: tuple[int, int]
    render_size: tuple[int, int]
    uniforms: dict[str, Any]
    output: moderngl.Framebuffer
    #: name -> texture, as published by the resources and the passes run so far
    textures: dict[str, Any] = field(default_factory=dict)
    #: name -> version of that texture (cached passes key on it)
    versions: dict[str, int] = field(default_factory=dict)
    #: the temporal window: this frame's slot, and per slot whether it is valid and whether it moved
    slot: Slot | None = None
    slots: list[Slot] = field(default_factory=list)
    valid: list[bool] = field(default_factory=list)
    moved: list[bool] = field(default_factory=list)
    camera: tuple = ()


#: Texels a side of a cell of the clouds pass's geometry (render/clouds_cells.vert).
CLOUD_CELL = 8
#: The views in which the clouds pass writes, for a ray that meets no layer, (0, 0, 0, 1) and the depth
#: max_distance, what its target is cleared to where it leaves cells out (CloudsPass.ground_cull).
GROUND_CULL_VIEWS = ("final", "single", "multiple", "ambient", "cloud-light", "aerial")


class CloudsPass(Pass):
    """The ray march, into this frame's slot of the temporal window (colour and depth). It draws its
    target as cells (render/clouds_cells.vert) and leaves out those whose rays all meet the ground before
    the layer, clearing the target first to what the march writes there."""

    def extra_defines(self, values: Mapping[str, Any], frame: Frame | None = None) -> dict[str, int]:
        return {"TEMPORAL_UPSCALE": int(upscaling(values)), **upscale_defines(), **SKIP_MAJORANT.defines(),
                **light_volume_defines(), "CLOUD_CELL": CLOUD_CELL, "GROUND_CULL": int(self.ground_cull(values)),
                **super().extra_defines(values, frame)}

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

    def execute(self, renderer, frame: Frame, program: moderngl.Program, uniforms: Mapping[str, Any],
                fbo: moderngl.Framebuffer) -> None:
        if self.ground_cull(frame.values):
            fbo.use()
            fbo.color_mask = [(True,) * 4, (False,) * 4]
            fbo.clear(0.0, 0.0, 0.0, 1.0)
            fbo.color_mask = [(False,) * 4, (True,) * 4]
            fbo.clear(float(frame.values["max_distance"]), 0.0, 0.0, 0.0)
            fbo.color_mask = [(True,) * 4, (True,) * 4]
        renderer.draw_pass(self, program, uniforms, fbo)

    def output(self, renderer: "Renderer", frame: Frame) -> moderngl.Framebuffer:
        return frame.slot.fbo

    def publish(self, frame: Frame, fbo: moderngl.Framebuffer) -> None:
        frame.textures["clouds"], frame.textures["depth"] = fbo.color_attachments


class ResolvePass(Pass):
    """The unified temporal anti-aliasing: the window's frames, reprojected where the camera moved."""

    def extra_defines(self, values: Mapping[str, Any], frame: Frame | None = None) -> dict[str, int]:
        moved = frame is not None and any(frame.moved)
        return {"TAA_FRAMES": int(values["taa_frames"]), "REPROJECT": int(moved)}

    def extra_uniforms(self, renderer: "Renderer", frame: Frame, first_unit: int) -> dict[str, Any]:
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


class PresentPass(Pass):
    """Into the caller's output: the upsample, the clouds over the background, exposure, tone mapping, sRGB;
    in the split and difference views, the truth beside the real-time image (glsl/render/truth_display.glsl)."""

    def extra_defines(self, values: Mapping[str, Any], frame: Frame | None = None) -> dict[str, int]:
        upsample = _upsampled(values)
        # A float output (--out FILE.npy) receives linear radiance: no exposure, tone mapping or sRGB.
        linear = frame is not None and frame.output.color_attachments[0].dtype == "f4"
        mode = values["render_mode"]
        separable = frame is not None and "upsample_rows" in frame.textures
        return {"UPSAMPLE": int(upsample), "SEPARABLE_UPSAMPLE": int(upsample and separable),
                "LINEAR_OUTPUT": int(linear), "BACKGROUND": int(_background(values)),
                "SPLIT_VIEW": int(mode == "split"), "DIFFERENCE_VIEW": int(mode == "difference")}

    def extra_uniforms(self, renderer: "Renderer", frame: Frame, first_unit: int) -> dict[str, Any]:
        return {"u_luminanceWeights": tuple(float(w) for w in LUMINANCE)}

    def output(self, renderer: "Renderer", frame: Frame) -> moderngl.Framebuffer:
        return frame.output


def _background(values: Mapping[str, Any]) -> bool:
    return values["view"] in BACKGROUND_VIEWS


def _simulated(values: Mapping[str, Any]) -> bool:
    return values["weather"] == "simulated"


def _table_size(full: tuple[int, int]):
    """The size of a view table at the values' ``table_scale``: each side divided, rounded up."""
    return lambda values: tuple(-(-side // RENDER_SCALES[values["table_scale"]]) for side in full)


def _atmosphere(values: Mapping[str, Any]) -> bool:
    return bool(values["atmosphere"])


def _real_time(values: Mapping[str, Any]) -> bool:
    return not path_traced(values)


def _skipping_space(values: Mapping[str, Any]) -> bool:
    return _real_time(values) and bool(values["space_skipping"] and values["skip_empty"])


def _resolved(values: Mapping[str, Any]) -> bool:
    return _real_time(values) and not upscaling(values)


def _upscaled(values: Mapping[str, Any]) -> bool:
    return _real_time(values) and upscaling(values)


def _upsampled(values: Mapping[str, Any]) -> bool:
    """The present pass upsamples a reduced clouds pass (the real-time one: the truth is at full size)."""
    return _real_time(values) and RENDER_SCALES[values["render_scale"]] > 1


def _separable_upsample(values: Mapping[str, Any]) -> bool:
    """A reduced clouds pass upsampled by Catmull-Rom (alone or guiding the edge-aware filter)."""
    return _upsampled(values) and values["upsample_filter"] in ("catmull-rom", "edge-aware")


def default_passes() -> list[Pass]:
    """The frame, in order: the atmosphere's look-up tables (cached), the cloud shadow map, the
    aerial-perspective volume, clouds and resolve (real-time), truth and its mean (path-traced), or
    both (split, difference), the background (cached), present."""
    noise = CLOUD_MODEL_INPUTS
    transmittance = {"u_transmittanceLut": "transmittance_lut"}
    scattering = {**transmittance, "u_multiScatteringLut": "multiscattering_lut"}
    shadow = {"u_cloudShadowMap": "cloud_shadow"}
    return [
        # The weather (docs/weather.md): the simulation steps only when the clock moves; the map it and the
        # painted layer give is rebuilt only when either changed (with weather = noise: the baked map).
        SimulationPass("weather_state", "weather/simulate.frag", size=lambda v: (v["weather_size"],) * 2,
                       components=4, enabled=_simulated, schema_defines=()),
        Pass("weather_map", "weather/weather_map.frag", cached=True, size=lambda v: (v["weather_size"],) * 2,
             inputs={"u_noiseWeather": "noise.weather", "u_simState": "weather_state", "u_paint": "weather.paint"},
             dtype="f1", repeat_x=True, repeat_y=True, schema_defines=("WEATHER",)),
        # Upper bounds of the coverage over coarse cells (playground/majorant.py), rebuilt with the map.
        TRUTH_MAJORANT.make_pass(traces),
        SKIP_MAJORANT.make_pass(_skipping_space),
        # Hillaire's atmosphere (docs/atmosphere.md): each table is rebuilt only when what it reads changes.
        Pass("transmittance_lut", "atmosphere/transmittance_lut.frag", size=(256, 64), cached=True,
             enabled=_atmosphere),
        Pass("multiscattering_lut", "atmosphere/multiscattering_lut.frag", inputs=transmittance, size=(32, 32),
             cached=True, enabled=_atmosphere),
        Pass("sky_view_lut", "atmosphere/sky_view_lut.frag", inputs=scattering, size=_table_size(SKY_VIEW_SIZE), cached=True,
             enabled=_atmosphere),
        # The clouds' Beer shadow map from the sun (docs/environment.md).
        Pass("cloud_shadow", "shadow/cloud_shadow.frag", inputs=noise, cached=True,
             size=lambda v: (v["shadow_map_size"],) * 2, enabled=lambda v: v["cloud_shadows"]),
        # The optical depth toward the sun past the light march's first steps (playground/light_volume.py).
        light_volume_pass(lambda v: _real_time(v) and light_volume_on(v)),
        # The sky's light on the clouds and the ground, the ground's share under the clouds' shadow.
        Pass("sky_ambient_lut", "atmosphere/sky_ambient_lut.frag", inputs={**scattering, **shadow}, size=(3, 1), cached=True,
             enabled=_atmosphere, filter=moderngl.NEAREST),
        # The air between the camera and what it sees, 32 slices of 32x32 froxels, masked by the shadow map.
        Pass("aerial_perspective_lut", "atmosphere/aerial_perspective_lut.frag", inputs={**scattering, **shadow},
             size=_table_size(AERIAL_PERSPECTIVE_SIZE), cached=True, enabled=_atmosphere),
        CloudsPass("clouds", "render/clouds.frag", vertex="render/clouds_cells.vert",
                   inputs={**noise, "u_baseNoiseNearest": "noise.base_nearest", "u_blueNoiseTexture": "blue_noise",
                           **transmittance, **shadow,
                           "u_skyAmbientLut": "sky_ambient_lut", "u_aerialPerspectiveLut": "aerial_perspective_lut",
                           "u_coverageMajorant": SKIP_MAJORANT.name, "u_lightVolume": "light_volume"},
                   size=Size.RENDER, enabled=_real_time),
        ResolvePass("resolve", "render/resolve.frag", inputs={"u_currentFrame": "clouds", "u_depth": "depth"},
                    size=Size.RENDER,
                    enabled=_resolved),
        # Or, with temporal upscaling (playground/upscale.py), the image from a sixteenth of the pixels
        # and the reprojected history, in the resolve's place.
        UpscalePass("upscale", "render/upscale.frag", inputs={"u_clouds": "clouds", "u_depth": "depth"},
                    size=Size.RENDER, enabled=_upscaled),
        # Or the path-traced truth of the same clouds (playground/truth.py): in the resolve's place, or
        # beside it (render_mode split or difference: both branches in one frame, composed by present).
        *truth_passes(),
        # What lies behind the clouds (the sky, the ground through the air) at the output's size, cached:
        # a still view evaluates it once. Float32: the sun's disc overflows a half float.
        Pass("background", "render/background.frag",
             inputs={**shadow, **transmittance, "u_skyViewLut": "sky_view_lut", "u_skyAmbientLut": "sky_ambient_lut",
                     "u_aerialPerspectiveLut": "aerial_perspective_lut"},
             size=Size.OUTPUT, cached=True, enabled=_background, filter=moderngl.NEAREST),
        # The first pass of the separable upsample of a reduced clouds pass (render/upsample.glsl).
        Pass("upsample_rows", "render/upsample_rows.frag", inputs={"u_clouds": "resolve"}, size=Size.ROWS,
             enabled=_separable_upsample, filter=moderngl.NEAREST),
        PresentPass("present", "render/present.frag",
                    inputs={"u_clouds": "resolve", "u_truth": "truth_mean", "u_background": "background",
                            "u_upsampleRows": "upsample_rows"},
                    size=Size.OUTPUT, dtype="f1"),
    ]
