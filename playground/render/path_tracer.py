"""The path-traced truth: the passes of ``render_mode = path-traced`` (``glsl/truth/``).

:class:`TruthPass` adds one path per pixel per frame to float32 running sums held in a
ping-pong pair of targets, and restarts them whenever anything the tracer reads changes (a
parameter, the size, the time, the noise, the fixture); :class:`TruthMeanPass` divides them
into the image the present pass composes, in the place of the real-time resolve.

The majorant of delta tracking comes from the coverage majorant (playground/render/majorant.py), a small
texture baked from the weather map, and from the height profile in GLSL (``glsl/model/density_bound.glsl``).
A :class:`Fixture` replaces the clouds by a density grid in a box, for the analytic and the
Mitsuba tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import moderngl
import numpy as np

from .majorant import TRUTH_MAJORANT
from ..gpu.passes import CLOUD_MODEL_INPUTS, Pass, Size
from .frame import FrameHost
from ..schema import TRACED_MODES


#: What the tracer does not read: the display (the present pass's settings, and which image the frame
#: shows: switching between the split and the difference view keeps the sums), the real-time march's
#: resolution and host settings, the march toward the sun (the tracer's shadow rays cross the whole
#: layer), and the real-time lighting model's approximations (the truth is what
#: they approximate).
NOT_TRACED = ("exposure", "tone_mapping", "upsample_filter", "view", "render_scale", "taa_frames", "render_mode",
              "truth_difference_scale", "target_frame_ms",
              "ms_model", "ms_slab_depth", "ms_escape_depth", "ms_octaves", "ms_a", "ms_b", "ms_c", "powder",
              "space_skipping", "light_volume", "light_volume_size", "light_volume_near",
              "light_steps", "light_march_length", "light_detail_steps", "light_beyond_march")
#: Rec. 709 luminance weights: what compare's error measures and the difference view compare.
LUMINANCE = np.array([0.2126, 0.7152, 0.0722], np.float32)


@dataclass(frozen=True)
class Fixture:
    """A density grid in an axis-aligned box, traced instead of the clouds.

    ``density`` is indexed ``[z, y, x]`` (x fastest, as 3-D textures are laid out); voxel
    ``(i, j, k)`` holds rho over its cell of the box (nearest filtering).
    """

    density: np.ndarray
    box_min: tuple[float, float, float]
    box_max: tuple[float, float, float]

    def key(self) -> tuple:
        return (self.density.shape, hash(np.ascontiguousarray(self.density, np.float32).tobytes()),
                tuple(self.box_min), tuple(self.box_max))


def forward_peak(values: Mapping[str, Any], cone_deg: float, n: int = 4001) -> float:
    """f: the share of the phase function within ``cone_deg`` of forward (the tracer draws the phase
    itself, glsl/truth/phase_sampling.glsl, so its draws in the cone are f of them too).

    By the midpoint rule over the cone's angle (the peak of g = 0.988 is 0.1 deg wide, so a uniform
    grid in mu would miss it).
    """
    from ..phase import phase_value

    if cone_deg <= 0.0:
        return 0.0
    cone = math.radians(cone_deg)
    theta = (np.arange(n) + 0.5) * (cone / n)
    return float(np.sum(phase_value(values, np.cos(theta)) * np.sin(theta)) * 2.0 * math.pi * cone / n)


@dataclass
class _Buffers:
    """One side of the ping-pong pair: the sums (rgb, samples) and the extras (transmittance, cut)."""

    sum: moderngl.Texture
    extra: moderngl.Texture
    fbo: moderngl.Framebuffer

    def release(self) -> None:
        self.fbo.release()
        self.sum.release()
        self.extra.release()


@dataclass
class TruthPass(Pass):
    """One path per pixel added to the running sums; the sums restart when what they trace changes."""

    #: a density grid traced instead of the clouds (tests), or None
    fixture: Fixture | None = None
    #: another seed gives an independent truth (its own noise)
    seed: int = 0
    #: paths in the sums so far
    samples: int = field(default=0, init=False)
    _buffers: list = field(default_factory=list, init=False, repr=False)
    _write: int = field(default=0, init=False)
    _trace_key: Any = field(default=None, init=False, repr=False)
    _fixture_texture: moderngl.Texture | None = field(default=None, init=False, repr=False)
    _fixture_key: Any = field(default=None, init=False, repr=False)

    def extra_defines(self, values: Mapping[str, Any], frame=None) -> dict[str, int]:
        return {"TRUTH_FIXTURE": int(self.fixture is not None), **TRUTH_MAJORANT.defines()}

    def restart(self) -> None:
        """Forget the sums: the next frame is the first sample."""
        self.samples = 0

    def _key_of(self, renderer: FrameHost, frame) -> tuple:
        values = tuple((k, _hashable(v)) for k, v in sorted(frame.values.items()) if k not in NOT_TRACED)
        fixture = self.fixture.key() if self.fixture is not None else None
        # The tracer reads the time only through the wind's drift (glsl/model/wind.glsl): a playing
        # clock without wind keeps the sums.
        drift = float(frame.values["wind_speed"]) * frame.uniforms["u_time"]
        return (values, tuple(frame.size), drift, frame.versions.get("weather_map"), fixture, self.seed)

    def _sized(self, renderer: FrameHost, frame) -> list[_Buffers]:
        """The ping-pong pair at the frame's size (made anew, and so restarted, on a change)."""
        size = tuple(frame.size)
        if not self._buffers or self._buffers[0].sum.size != size:
            self.release()
            self._buffers = [self._make(renderer, size) for _ in range(2)]
        return self._buffers

    def output(self, renderer: FrameHost, frame) -> moderngl.Framebuffer:
        self._sized(renderer, frame)
        key = self._key_of(renderer, frame)
        if key != self._trace_key:
            self._trace_key = key
            self.restart()
        return self._buffers[self._write].fbo

    @staticmethod
    def _make(renderer: FrameHost, size) -> _Buffers:
        textures = []
        for _ in range(2):
            tex = renderer.ctx.texture(size, 4, dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            textures.append(tex)
        return _Buffers(textures[0], textures[1], renderer.ctx.framebuffer(textures))

    def extra_uniforms(self, renderer: FrameHost, frame, first_unit: int) -> dict[str, Any]:
        # Sized here too: the live window's trial draw of a new program binds it before output() ran.
        read = self._sized(renderer, frame)[1 - self._write]
        read.sum.use(first_unit)
        read.extra.use(first_unit + 1)
        out = {"u_previousSum": first_unit, "u_previousExtra": first_unit + 1,
               "u_truthSample": self.samples, "u_truthSeed": int(self.seed), **self._forward_uniforms(frame.values)}
        if self.fixture is None:
            out.update(u_truthChunk=TRUTH_MAJORANT.cell_width(frame.values))
        else:
            self._fixture_density(renderer).use(first_unit + 2)
            f = self.fixture
            diagonal = float(np.linalg.norm(np.subtract(f.box_max, f.box_min)))
            out.update(u_fixtureDensity=first_unit + 2, u_fixtureMin=tuple(map(float, f.box_min)),
                       u_fixtureMax=tuple(map(float, f.box_max)),
                       u_fixtureMajorant=float(np.max(f.density)), u_truthChunk=diagonal)
        return out

    def _forward_uniforms(self, values: Mapping[str, Any]) -> dict[str, float]:
        """The forward cone's cosine and the phase's share f in it; off (cos 2) for single scattering alone."""
        cone = float(values["truth_forward_cone"]) if int(values["truth_max_scattering"]) != 1 else 0.0
        key = (cone, values["phase_function"], values["hg_g"], values["hg_back_g"], values["hg_back_weight"],
               values["draine_g"], values["draine_alpha"], values["droplet_diameter"])
        if key != getattr(self, "_forward_key", None):
            self._forward_key = key
            self._forward = {"u_truthForwardCos": math.cos(math.radians(cone)) if cone > 0 else 2.0,
                             "u_truthForwardShare": forward_peak(values, cone)}
        return self._forward

    def _fixture_density(self, renderer: FrameHost) -> moderngl.Texture:
        key = self.fixture.key()
        if key != self._fixture_key:
            if self._fixture_texture is not None:
                self._fixture_texture.release()
            d = np.ascontiguousarray(self.fixture.density, np.float32)
            tex = renderer.ctx.texture3d(d.shape[::-1], 1, d.tobytes(), dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.repeat_x = tex.repeat_y = tex.repeat_z = False
            self._fixture_texture, self._fixture_key = tex, key
        return self._fixture_texture

    def cut_fraction(self) -> float:
        """The share of the paths in the sums that were cut short by ``truth_max_iterations``."""
        if not self._buffers or self.samples == 0:
            return 0.0
        extra = np.frombuffer(self._buffers[1 - self._write].extra.read(), np.float32).reshape(-1, 4)
        return float(extra[:, 1].sum() / (extra.shape[0] * self.samples))

    def publish(self, frame, fbo: moderngl.Framebuffer) -> None:
        frame.textures["truth"], frame.textures["truth.extra"] = fbo.color_attachments

    def ran(self, key) -> None:
        super().ran(key)
        self.samples += 1
        self._write = 1 - self._write

    def release(self) -> None:
        for b in self._buffers:
            b.release()
        self._buffers = []
        if self._fixture_texture is not None:
            self._fixture_texture.release()
        self._fixture_texture = None
        self._fixture_key = self._trace_key = None
        self.samples = 0


class TruthMeanPass(Pass):
    """The sums' mean, (radiance, transmittance): in ``path-traced`` alone published as what the present
    pass composes (in the real-time resolve's place); beside the real-time image (split, difference)
    under its own name, which the present pass reads as ``u_truth``."""

    def publish(self, frame, fbo: moderngl.Framebuffer) -> None:
        super().publish(frame, fbo)
        if path_traced(frame.values):
            frame.textures["resolve"] = fbo.color_attachments[0]


def path_traced(values: Mapping[str, Any]) -> bool:
    """The truth alone (no real-time passes)."""
    return values["render_mode"] == "path-traced"


def traces(values: Mapping[str, Any]) -> bool:
    """The truth runs: alone, or beside the real-time image (split, difference)."""
    return values["render_mode"] in TRACED_MODES


def truth_passes() -> list[Pass]:
    """The tracer and its mean, enabled where the render mode traces (path-traced, split, difference)."""
    noise = CLOUD_MODEL_INPUTS
    return [
        TruthPass("truth", "truth/path_trace.frag",
                  inputs={**noise, "u_transmittanceLut": "transmittance_lut", "u_skyAmbientLut": "sky_ambient_lut",
                          "u_coverageMajorant": TRUTH_MAJORANT.name},
                  size=Size.OUTPUT, enabled=traces),
        TruthMeanPass("truth_mean", "truth/mean.frag", inputs={"u_truthSum": "truth", "u_truthExtra": "truth.extra"},
                      size=Size.OUTPUT, enabled=traces, filter=moderngl.NEAREST),
    ]


def _hashable(value: Any) -> Any:
    return tuple(value) if isinstance(value, (list, tuple)) else value
