"""The frame pipeline: clouds, then resolve, then present.

One :class:`Renderer` serves the window, the headless render, the benchmark and
the tests. Each frame runs three fragment passes:

``clouds``
    the ray march (``glsl/render/clouds.frag``) at the render resolution (the
    output's, or half or quarter of each side, rounded up: ``render_scale``)
    into one slot of the temporal window: in-scattered radiance, transmittance
    and the cloud's depth, for frame k = ``frame`` mod N of the window, which
    samples N-rooks cell k of each pixel and sub-segment k of each step;
``resolve``
    the unified temporal anti-aliasing (``glsl/render/resolve.frag``): the mean
    of the window's last N frames, each weighted 1/N, with earlier frames
    reprojected when the camera moved;
``present``
    the upsample to the output resolution, the sky behind the clouds, exposure,
    tone mapping and sRGB encoding (``glsl/render/present.frag``), into the
    output (an RGBA8 target headless, the window's framebuffer live).

The history (the window's frames) resets when a parameter that the clouds pass
reads changes and when the size changes. When the camera moves the earlier frames
are reprojected (:attr:`Renderer.reprojection`; off, a camera change resets it too). Parameters that only the present pass reads
(exposure, tone mapping, the sky's colours) keep it.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import moderngl
import numpy as np

from . import GLSL_ROOT, bluenoise, schema
from .errors import PlaygroundError
from .files import atomic_write
from .noise import NoiseTextures
from .shaders import ProgramCache

log = logging.getLogger(__name__)

PASSES = ("clouds", "resolve", "present")
VERTEX = "common/fullscreen.vert"
FRAGMENTS = {name: f"render/{name}.frag" for name in PASSES}  # relative to the renderer's glsl_root

#: Output pixels per clouds-pass pixel, along each side, for each ``render_scale``.
RENDER_SCALES = {"full": 1, "half": 2, "quarter": 4}
#: Most frames of the temporal window (``taa_frames``); resolve.frag holds as many slots.
MAX_TAA_FRAMES = 8
#: Side of the tiling blue-noise textures b1, b2, b3 (one texel per render pixel).
BLUE_NOISE_SIZE = 64
#: Define parameters that only the present pass reads: changing them keeps the history.
_PRESENT_DEFINES = ("tone_mapping", "upsample_filter")
_CAMERA = ("camera_position", "camera_target", "fov")
_GLSL_NAMES = {p.name: p.glsl_name for p in schema.PARAMS}
_CLOUDS_DEFINES = tuple(p.name for p in schema.PARAMS if p.kind == "define" and p.name not in _PRESENT_DEFINES)
_BAKE = tuple(p.name for p in schema.PARAMS if p.kind == "bake")
_UNSET = object()

#: Built-in per-frame uniforms, declared beside the schema's in the generated params.glsl.
BUILTINS = """
// ---- built-in, per frame ----
uniform float u_time;        // seconds since the start [s]
uniform vec2 u_resolution;   // size of the output frame [px]
uniform int u_frame;         // frame counter
uniform float u_renderScale; // output pixels per clouds-pass pixel along each side (1, 2 or 4)
uniform int u_taaFrames;     // N, frames of the temporal window
uniform int u_taaIndex;      // k = frame mod N, this frame's place in the window
uniform vec2 u_pixelJitter;  // the k-th N-rooks offset inside the pixel [render px]
uniform float u_detailMinimum; // least value of the detail noise's FBM (bounds its erosion)
uniform float u_detailMean;    // its mean (erodes the light march's cheap samples)
"""


def params_glsl() -> str:
    return schema.glsl_declarations() + BUILTINS


def render_size(values: Mapping[str, Any], size: tuple[int, int]) -> tuple[int, int]:
    """Size of the clouds pass for an output of ``size``: each side divided by the scale, rounded up."""
    scale = RENDER_SCALES[values["render_scale"]]
    return (-(-size[0] // scale), -(-size[1] // scale))


def pixel_offsets(taa_frames: int) -> np.ndarray:
    """The (N, 2) sub-pixel offsets, in render pixels, that frames 0..N-1 of the window shift by."""
    return bluenoise.n_rooks(taa_frames)


@dataclass
class _Target:
    texture: moderngl.Texture
    fbo: moderngl.Framebuffer

    def release(self) -> None:
        self.fbo.release()
        self.texture.release()


@dataclass
class _Slot:
    """One frame of the temporal window: its clouds target and the camera it saw."""

    texture: moderngl.Texture
    fbo: moderngl.Framebuffer  # attachments: the slot's texture, the shared depth texture
    camera: tuple | None = None
    call: int | None = None  # the render call that wrote it

    def release(self) -> None:
        self.fbo.release()
        self.texture.release()


@dataclass
class Renderer:
    """Renders frames from parameter values through the three passes.

    Parameters
    ----------
    ctx : the moderngl context (headless or the window's).
    roots : extra shader roots searched before ``glsl/`` (user shaders).
    glsl_root : the shader library the passes compile from (default ``glsl/``, or
        ``$CLOUD_PLAYGROUND_GLSL``); a copy of it to experiment on.
    measure : time each pass with GL timer queries; see :attr:`timings`.

    Successive calls of :meth:`render` with ``frame`` 0, 1, 2, ... fill the
    temporal window; :meth:`render_converged` renders a whole window at once.
    """

    ctx: moderngl.Context
    roots: tuple[Path, ...] = ()
    measure: bool = False
    glsl_root: Path = GLSL_ROOT
    programs: ProgramCache = field(init=False)
    #: pass -> GPU ms of the last frame by timer query, and "frame": their sum. On Mesa's
    #: llvmpipe a TIME_ELAPSED query restarts at each 64x64 tile it rasterises, so there
    #: it times about the last tile of a pass (playground/bench.py uses the wall clock).
    timings: dict[str, float] = field(default_factory=dict)
    #: (k, (x, y)) of the last frame: its place in the window and its N-rooks pixel offset
    jitter: tuple[int, tuple[float, float]] | None = None
    #: frames the last resolve averaged (1 after a reset, up to ``taa_frames``)
    history_length: int = 0
    #: how often the history has been reset (a changed parameter, size or camera)
    history_resets: int = 0
    #: reproject the window's earlier frames when the camera moves, so that a moving
    #: camera keeps its history (False: the history resets on any camera change)
    reprojection: bool = True
    _noise: NoiseTextures | None = None
    _noise_key: dict | None = None
    _blue_noise: moderngl.Texture | None = None
    _targets: dict[str, _Target] = field(default_factory=dict)
    _slots: list[_Slot] = field(default_factory=list)
    _depth: moderngl.Texture | None = None
    _current: int = 0
    _history_key: tuple | None = None
    _camera: tuple | None = None
    _calls: int = 0
    _vaos: dict[int, moderngl.VertexArray] = field(default_factory=dict)  # id(program) -> its VAO
    _queries: dict[str, moderngl.Query] = field(default_factory=dict)
    _reported: set = field(default_factory=set)
    _sent: dict[int, tuple] = field(default_factory=dict)  # id(program) -> (program, uniform values last sent)
    _clouds_uniforms: dict[int, tuple] = field(default_factory=dict)  # id(program) -> (program, names)

    def __post_init__(self) -> None:
        self.glsl_root = Path(self.glsl_root)
        self.programs = ProgramCache(self.ctx, tuple(Path(r) for r in self.roots) + (self.glsl_root,),
                                     virtual={"params.glsl": params_glsl()})

    # -- resources ------------------------------------------------------------------------------
    def _prepare_noise(self, values: Mapping[str, Any]) -> None:
        key = schema.bake_key(values)
        if key != self._noise_key:
            if self._noise is not None:
                self._noise.release()
            self._noise = NoiseTextures.create(self.ctx, values)
            self._noise_key = key
        if self._blue_noise is None:
            b = bluenoise.blue_noise_textures(BLUE_NOISE_SIZE, 3)  # b1, b2, b3
            tex = self.ctx.texture((BLUE_NOISE_SIZE, BLUE_NOISE_SIZE), 3,
                                   np.ascontiguousarray(np.moveaxis(b, 0, -1)).tobytes(), dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.repeat_x = tex.repeat_y = True
            self._blue_noise = tex

    def _texture(self, size: tuple[int, int], components: int, dtype: str) -> moderngl.Texture:
        tex = self.ctx.texture(size, components, dtype=dtype)
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        tex.repeat_x = tex.repeat_y = False
        return tex

    def _target(self, name: str, size: tuple[int, int], components: int, dtype: str) -> _Target:
        target = self._targets.get(name)
        if target is None or target.texture.size != size:
            if target is not None:
                self._unbind()
                target.release()
            tex = self._texture(size, components, dtype)
            target = self._targets[name] = _Target(tex, self.ctx.framebuffer([tex]))
        return target

    def _window(self, count: int, size: tuple[int, int]) -> list[_Slot]:
        """The window's slots, ``count`` of them at ``size`` (made anew, and so empty, on a change)."""
        if len(self._slots) != count or self._slots[0].texture.size != size:
            self._release_window()
            self._depth = self._texture(size, 1, "f4")
            for _ in range(count):
                tex = self._texture(size, 4, "f4")
                self._slots.append(_Slot(tex, self.ctx.framebuffer([tex, self._depth])))
        return self._slots

    def _unbind(self) -> None:
        # Bind framebuffer 0 before releasing one: moderngl would otherwise rebind the
        # released framebuffer on the next ctx.framebuffer() call (GL_INVALID_OPERATION).
        self.ctx.detect_framebuffer(0).use()

    def _release_window(self) -> None:
        if self._slots:
            self._unbind()
        for slot in self._slots:
            slot.release()
        self._slots.clear()
        if self._depth is not None:
            self._depth.release()
            self._depth = None

    def program(self, name: str, values: Mapping[str, Any], extra: Mapping[str, int] | None = None) -> moderngl.Program:
        """The linked program of a pass for these values' define set (compiled once, then cached).

        ``extra``: the pipeline's own defines (the resolve and present passes' variants).
        """
        return self.programs.get(self.glsl_root / VERTEX, self.glsl_root / FRAGMENTS[name],
                                 {**schema.defines(values), **(extra or {})})

    def _draw(self, program: moderngl.Program, uniforms: Mapping[str, Any]) -> None:
        # Only the uniforms the linked program has, and only those whose value changed
        # since this program last drew: most of a frame's uniforms never change.
        # Keyed by the program object: a recompiled program may reuse a released one's GL name.
        entry = self._sent.get(id(program))
        if entry is None or entry[0] is not program:
            entry = self._sent[id(program)] = (program, {})
        sent = entry[1]
        for name, value in uniforms.items():
            if sent.get(name, _UNSET) == value:
                continue
            member = program.get(name, None)
            if member is not None:
                if isinstance(value, list):
                    # The linker keeps only the part of a uniform array the shader reads.
                    member.value = value[0] if member.array_length == 1 else value[:member.array_length]
                else:
                    member.value = value
            sent[name] = value
        vao = self._vaos.get(id(program))
        if vao is None or vao.program is not program:
            if vao is not None:
                vao.release()
            vao = self._vaos[id(program)] = self.ctx.vertex_array(program, [])
        vao.render(moderngl.TRIANGLES, vertices=3)

    def _report_ignored(self, values: Mapping[str, Any], programs: list[moderngl.Program]) -> None:
        key = tuple(sorted(schema.defines(values).items()))
        if key in self._reported:
            return
        self._reported.add(key)
        used = {name for prog in programs for name in prog}
        ignored = [p.name for p in schema.PARAMS if p.kind == "uniform" and p.glsl_name not in used]
        if ignored:
            log.info("the shaders ignore these parameters with %s: %s",
                     ", ".join(f"{k}={v}" for k, v in key), ", ".join(ignored))

    # -- the temporal window -----------------------------------------------------------------------
    def _key(self, values: Mapping[str, Any], clouds: moderngl.Program, size, rsize) -> tuple:
        """What the window's frames depend on, apart from the camera and the frame's place in it."""
        cached = self._clouds_uniforms.get(id(clouds))
        if cached is not None and cached[0] is clouds:
            names = cached[1]
        else:
            used = set(clouds)
            names = tuple(
                name for name, glsl in _GLSL_NAMES.items()
                if schema.BY_NAME[name].kind == "uniform" and glsl in used and name not in _CAMERA)
            self._clouds_uniforms[id(clouds)] = (clouds, names)
        uniforms = tuple(_hashable(values[name]) for name in names)
        defines = tuple(_hashable(values[name]) for name in _CLOUDS_DEFINES)
        bake = tuple(_hashable(values[name]) for name in _BAKE)
        return (names, uniforms, defines, bake, values["taa_frames"], tuple(size), tuple(rsize))

    def reset_history(self) -> None:
        """Forget the window's frames: the next frame is averaged alone."""
        for slot in self._slots:
            slot.call = None
            slot.camera = None
        self.history_resets += 1

    # -- the frame -------------------------------------------------------------------------------
    def render(
        self,
        values: Mapping[str, Any],
        size: tuple[int, int],
        *,
        time: float = 0.0,
        frame: int = 0,
        output: moderngl.Framebuffer | None = None,
    ) -> moderngl.Framebuffer:
        """Render one frame of ``size`` (width, height) into ``output`` (default: an RGBA8 target).

        ``frame`` places the frame in the temporal window (k = frame mod
        ``taa_frames``): a live caller counts it up by one per frame.

        Raises :class:`~playground.shaders.ShaderError` when a pass has no good program.
        """
        width, height = size
        if width < 1 or height < 1:
            raise PlaygroundError(f"--size {width}x{height}: width and height must be at least 1")
        self._prepare_noise(values)
        scale = RENDER_SCALES[values["render_scale"]]
        programs = {"clouds": self.program("clouds", values),
                    "present": self.program("present", values, {"UPSAMPLE": int(scale > 1)})}
        uniforms = schema.uniforms(values)

        n = int(values["taa_frames"])
        k = int(frame) % n
        offset = tuple(float(v) for v in pixel_offsets(n)[k])
        rsize = render_size(values, size)
        builtins = {"u_time": float(time), "u_frame": int(frame), "u_resolution": (float(width), float(height)),
                    "u_renderScale": float(scale), "u_taaFrames": n, "u_taaIndex": k, "u_pixelJitter": offset,
                    "u_detailMinimum": self._noise.detail_minimum, "u_detailMean": self._noise.detail_mean}

        # The history: reset on a change of what the frames hold, or of the camera without reprojection.
        slots = self._window(n, rsize)
        camera = tuple(_hashable(values[name]) for name in _CAMERA)
        key = self._key(values, programs["clouds"], size, rsize)
        reproject = self.reprojection and n > 1
        if key != self._history_key or (camera != self._camera and not reproject):
            self.reset_history()
        self._history_key, self._camera = key, camera
        self._calls += 1
        slot = slots[k]
        slot.camera, slot.call = camera, self._calls
        self._current = k
        valid = [s.call is not None and self._calls - s.call < n for s in slots]
        moved = [v and s.camera != camera for v, s in zip(valid, slots)]
        programs["resolve"] = self.program("resolve", values, {"TAA_FRAMES": n, "REPROJECT": int(any(moved))})
        self._report_ignored(values, list(programs.values()))
        self.history_length = sum(valid)
        self.jitter = (k, offset)

        resolved = self._target("resolved", rsize, 4, "f4")
        if output is None:
            output = self._target("output", size, 4, "f1").fbo

        ctx = self.ctx
        ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        # Each pass binds its target before its timer query begins: a tiling rasteriser
        # (llvmpipe) bins the query's begin into the scene of the bound framebuffer, so a
        # query begun earlier would also time the tail of the previous pass.
        slot.fbo.use()
        slot.fbo.viewport = (0, 0, *rsize)
        with self._timed("clouds"):
            samplers = self._noise.use(0)
            self._blue_noise.use(3)
            self._draw(programs["clouds"], {**uniforms, **builtins, **samplers, "u_blueNoiseTexture": 3})

        resolved.fbo.use()
        resolved.fbo.viewport = (0, 0, *rsize)
        with self._timed("resolve"):
            units = []
            for i in range(MAX_TAA_FRAMES):
                (slots[i] if i < n else slot).texture.use(i)
                units.append(i)
            self._depth.use(MAX_TAA_FRAMES)
            pad = MAX_TAA_FRAMES - n
            cams = [s.camera or camera for s in slots] + [camera] * pad
            self._draw(programs["resolve"], {
                **uniforms, **builtins,
                "u_frames": units, "u_depth": MAX_TAA_FRAMES, "u_current": k,
                "u_valid": [int(v) for v in valid] + [0] * pad,
                "u_moved": [int(m) for m in moved] + [0] * pad,
                "u_anyMoved": any(moved),
                "u_slotPosition": [c[0] for c in cams],
                "u_slotTarget": [c[1] for c in cams],
                "u_slotFov": [float(c[2]) for c in cams],
            })

        output.use()
        output.viewport = (0, 0, width, height)
        with self._timed("present"):
            resolved.texture.use(0)
            self._draw(programs["present"], {**uniforms, **builtins, "u_clouds": 0})
        self._collect_timings()
        return output

    def render_converged(
        self,
        values: Mapping[str, Any],
        size: tuple[int, int],
        *,
        time: float = 0.0,
        output: moderngl.Framebuffer | None = None,
    ) -> moderngl.Framebuffer:
        """Render a whole window (frames 0..N-1 of ``taa_frames``): the converged image of a still view."""
        for k in range(int(values["taa_frames"])):
            output = self.render(values, size, time=time, frame=k, output=output)
        return output

    def _timed(self, name: str):
        if not self.measure:
            return _NoTimer
        query = self._queries.get(name)
        if query is None:
            query = self._queries[name] = self.ctx.query(time=True)
        return query

    def _collect_timings(self) -> None:
        if self.measure:
            self.timings = {name: self._queries[name].elapsed / 1e6 for name in PASSES}
            self.timings["frame"] = sum(self.timings[name] for name in PASSES)

    def read(self, fbo: moderngl.Framebuffer | None = None) -> np.ndarray:
        """The last frame as an (height, width, 3) uint8 array, top row first."""
        fbo = fbo or self._targets["output"].fbo
        width, height = fbo.size
        data = np.frombuffer(fbo.read(components=3, alignment=1), np.uint8)
        return data.reshape(height, width, 3)[::-1].copy()

    def read_float(self, name: str = "resolved") -> np.ndarray:
        """A float target as (height, width, 4), top row first.

        ``"clouds"``: the last frame's clouds pass; ``"resolved"``: the window's
        mean; ``"depth"``: the last frame's cloud depth (in channel 0).
        """
        if name == "clouds":
            texture = self._slots[self._current].texture
        elif name == "depth":
            texture = self._depth
        else:
            texture = self._targets[name].texture
        width, height = texture.size
        data = np.frombuffer(texture.read(), np.float32).reshape(height, width, texture.components)
        if texture.components < 4:
            data = np.concatenate([data, np.zeros((height, width, 4 - texture.components), np.float32)], axis=2)
        return data[::-1].copy()

    def release(self) -> None:
        self._unbind()
        for obj in list(self._targets.values()) + list(self._vaos.values()):
            obj.release()
        # moderngl's Query has no release(); its GL object goes with the context.
        self._targets.clear()
        self._vaos.clear()
        self._queries.clear()
        self._sent.clear()
        self._clouds_uniforms.clear()
        self._release_window()
        self._history_key = self._camera = None
        if self._blue_noise is not None:
            self._blue_noise.release()
            self._blue_noise = None
        if self._noise is not None:
            self._noise.release()
            self._noise = None
            self._noise_key = None
        self.programs.clear()


def _hashable(value: Any) -> Any:
    return tuple(value) if isinstance(value, (list, tuple)) else value


class _NullTimer:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


_NoTimer = _NullTimer()


def save_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an image as PNG atomically, creating missing folders."""
    import io

    from PIL import Image

    path = Path(path)
    if path.suffix.lower() != ".png":
        raise PlaygroundError(f"--out {path}: the output must be a .png file")
    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    return atomic_write(path, buffer.getvalue(), what=f"--out {path}")
