"""The frame's passes, in order: :func:`default_passes`.

The weather, the coverage majorants, the atmosphere's look-up tables (cached), the cloud shadow map,
the light volume, the aerial-perspective volume, then the clouds into the temporal window and its
resolve (or the temporal upscaling), the path-traced truth where the render mode traces, the
background, and the present pass. Each pass is enabled by a function of the values; one left out
of the frame publishes nothing, and the passes that read it read zeros.

A new term is a GLSL file and one :class:`~playground.gpu.passes.Pass` in this list.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import moderngl

from ..gpu.passes import CLOUD_MODEL_INPUTS, Pass, Size
from ..schema import RENDER_SCALES
from ..world.weather import SimulationPass
from .cloud_passes import CloudsPass, ResolvePass
from .light_volume import light_volume_on, light_volume_pass
from .majorant import SKIP_MAJORANT, TRUTH_MAJORANT
from .path_tracer import path_traced, traces, truth_passes
from .present_pass import PresentPass, shows_background, upsampled
from .upscale import UpscalePass, upscaling

#: Full-resolution sizes of the view's atmosphere tables, divided by ``table_scale`` (RENDER_SCALES).
SKY_VIEW_SIZE = (192, 108)
AERIAL_PERSPECTIVE_SIZE = (1024, 32)  # 32 slices of 32x32 froxels; a smaller table keeps the 32 slices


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


def _separable_upsample(values: Mapping[str, Any]) -> bool:
    """A reduced clouds pass upsampled by Catmull-Rom (alone or guiding the edge-aware filter)."""
    return upsampled(values) and values["upsample_filter"] in ("catmull-rom", "edge-aware")


@dataclass
class BackgroundPass(Pass):
    """What lies behind the clouds, at the output's size or, with ``background_scale``, at half or a quarter
    of it, which the present pass stretches bilinear (glsl/render/present.frag's backgroundAt; at the
    output's size it reads each texel as it is)."""

    def target_size(self, frame) -> tuple[int, int]:
        scale = RENDER_SCALES[frame.values["background_scale"]]
        return tuple(-(-side // scale) for side in frame.size)


#: The uniforms of each cloud shadow map's frame (glsl/shadow/shadow_frame.glsl).
NEAR_SHADOW_FRAME = ("u_shadowOrigin", "u_shadowExtent", "u_shadowMapSize")
FAR_SHADOW_FRAME = ("u_farShadowOrigin", "u_farShadowExtent", "u_farShadowMapSize")


@dataclass
class ShadowMapPass(Pass):
    """A cloud shadow map's pass: the near map, or with ``far`` the far one (``u_farShadowPass``)."""

    far: bool = False

    def extra_uniforms(self, renderer, frame, first_unit: int) -> dict[str, Any]:
        return {"u_farShadowPass": self.far}

    def keyed(self, name: str) -> bool:
        """Not the other map's frame: the two passes share one program, which reads both, but each map's
        texels follow its own frame alone (a camera crossing a step of the near map's origin remade the far
        map too)."""
        return name not in (NEAR_SHADOW_FRAME if self.far else FAR_SHADOW_FRAME)


def default_passes() -> list[Pass]:
    """The frame, in order: the atmosphere's look-up tables (cached), the cloud shadow map, the
    aerial-perspective volume, clouds and resolve (real-time), truth and its mean (path-traced), or
    both (split, difference), the background (cached), present."""
    noise = CLOUD_MODEL_INPUTS
    transmittance = {"u_transmittanceLut": "transmittance_lut"}
    scattering = {**transmittance, "u_multiScatteringLut": "multiscattering_lut"}
    shadow = {"u_cloudShadowMap": "cloud_shadow", "u_cloudShadowMapFar": "cloud_shadow_far"}
    return [
        # The weather (docs/weather.md): the simulation steps only when the clock moves; the map it and the
        # painted layer give is rebuilt only when either changed (with weather = noise: the baked map).
        SimulationPass("weather_state", "weather/simulate.frag", size=lambda v: (v["weather_size"],) * 2,
                       components=4, enabled=_simulated, schema_defines=()),
        Pass("weather_map", "weather/weather_map.frag", cached=True, size=lambda v: (v["weather_size"],) * 2,
             inputs={"u_noiseWeather": "noise.weather", "u_simState": "weather_state", "u_paint": "weather.paint"},
             dtype="f1", repeat_x=True, repeat_y=True, schema_defines=("WEATHER",)),
        # Upper bounds of the coverage over coarse cells (playground/render/majorant.py), rebuilt with the map.
        TRUTH_MAJORANT.make_pass(traces),
        SKIP_MAJORANT.make_pass(_skipping_space),
        # Hillaire's atmosphere (docs/atmosphere.md): each table is rebuilt only when what it reads changes.
        Pass("transmittance_lut", "atmosphere/transmittance_lut.frag", size=(256, 64), cached=True,
             enabled=_atmosphere),
        Pass("multiscattering_lut", "atmosphere/multiscattering_lut.frag", inputs=transmittance, size=(32, 32),
             cached=True, enabled=_atmosphere),
        Pass("sky_view_lut", "atmosphere/sky_view_lut.frag", inputs=scattering, size=_table_size(SKY_VIEW_SIZE), cached=True,
             enabled=_atmosphere),
        # The clouds' Beer shadow map from the sun (docs/environment.md), and a coarser one beyond it for
        # the far air, ground and clouds: one program, the far pass telling it which (ShadowMapPass).
        ShadowMapPass("cloud_shadow", "shadow/cloud_shadow.frag", inputs=noise, cached=True,
                      size=lambda v: (v["shadow_map_size"],) * 2, enabled=lambda v: v["cloud_shadows"]),
        ShadowMapPass("cloud_shadow_far", "shadow/cloud_shadow.frag", inputs=noise, cached=True,
                      size=lambda v: (v["far_shadow_map_size"],) * 2,
                      enabled=lambda v: v["cloud_shadows"] and v["far_shadows"], far=True),
        # The optical depth toward the sun past the light march's first steps (playground/render/light_volume.py).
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
                           "u_coverageMajorant": SKIP_MAJORANT.name, "u_lightVolume": "light_volume",
                           "u_msTable": "ms_table"},
                   size=Size.RENDER, enabled=_real_time),
        ResolvePass("resolve", "render/resolve.frag", inputs={"u_currentFrame": "clouds", "u_depth": "depth"},
                    size=Size.RENDER,
                    enabled=_resolved),
        # Or, with temporal upscaling (playground/render/upscale.py), the image from a sixteenth of the pixels
        # and the reprojected history, in the resolve's place.
        UpscalePass("upscale", "render/upscale.frag", inputs={"u_clouds": "clouds", "u_depth": "depth"},
                    size=Size.RENDER, enabled=_upscaled),
        # Or the path-traced truth of the same clouds (playground/render/path_tracer.py): in the resolve's place, or
        # beside it (render_mode split or difference: both branches in one frame, composed by present).
        *truth_passes(),
        # What lies behind the clouds (the sky, the ground through the air) at the output's size or a share of it
        # (background_scale), cached: a still view evaluates it once. Float32: the sun's disc overflows a half float.
        BackgroundPass("background", "render/background.frag",
                       inputs={**shadow, **transmittance, "u_skyViewLut": "sky_view_lut",
                               "u_skyAmbientLut": "sky_ambient_lut", "u_aerialPerspectiveLut": "aerial_perspective_lut",
                               "u_landMap": "ground.land"},
                       cached=True, enabled=shows_background),
        # The first pass of the separable upsample of a reduced clouds pass (render/upsample.glsl).
        Pass("upsample_rows", "render/upsample_rows.frag", inputs={"u_clouds": "resolve"}, size=Size.ROWS,
             enabled=_separable_upsample, filter=moderngl.NEAREST),
        PresentPass("present", "render/present.frag",
                    inputs={"u_clouds": "resolve", "u_truth": "truth_mean", "u_background": "background",
                            "u_upsampleRows": "upsample_rows"},
                    size=Size.OUTPUT, dtype="f1"),
    ]
