"""The renderer: one frame is an ordered list of passes (:mod:`playground.gpu.passes`).

One :class:`Renderer` serves the window, the headless render, the benchmark and
the tests. The default frame (:func:`playground.render.passes.default_passes`) is the
atmosphere's look-up tables and the cloud shadow map (``docs/environment.md``),
then:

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
``background``
    what lies behind the clouds, the sky or the ground through the air, at the
    output resolution (``glsl/render/background.frag``; cached: a still view
    evaluates it once);
``present``
    the upsample to the output resolution, the clouds over the background,
    exposure, tone mapping and sRGB encoding (``glsl/render/present.frag``), into
    the output (an RGBA8 target headless, the window's framebuffer live).

Look-up tables are passes declared ``cached``: they run again only when what
they read changed. A new term is a GLSL file and one :class:`~playground.gpu.passes.Pass`
in the list.

The history (the window's frames) resets when a parameter that the clouds pass
reads changes and when the size changes. When the camera moves the earlier frames
are reprojected (:attr:`Renderer.reprojection`; off, a camera change resets it too). Parameters that only the present pass reads
(exposure, tone mapping, the sky's colours) keep it.

The renderer's parts live beside it: the named render targets (:mod:`playground.render.targets`), the
temporal window's slots (:mod:`playground.render.history`), the per-frame built-in uniforms
(:mod:`playground.render.uniforms`) and the textures no pass draws (:mod:`playground.render.scene_textures`).

A rebuilt program is checked before it replaces the last good one
(:meth:`Renderer.validate`): its uniforms must have the types the host sends,
and, with :attr:`Renderer.frame_limit_s` set (the live window), a trial draw at
a small size must not predict a frame slower than the limit.
"""

from __future__ import annotations

import logging
import math
import time as clock
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import moderngl
import numpy as np

from .. import GLSL_ROOT, schema
from ..errors import PlaygroundError
from ..gpu.passes import FULLSCREEN_VERTEX, SAMPLERS, Pass, ProgramStates, check_program, draw
from ..gpu.programs import ProgramCache
from ..gpu.sources import ShaderError
from ..world import clock as sky_clock
from .frame import Frame
from .history import TemporalWindow
from .passes import default_passes
from .scene_textures import SceneTextures
from .sources import sources_hash
from .targets import Targets
from .uniforms import frame_builtins, render_size
from .upscale import clouds_size, frames_to_converge, upscaling

log = logging.getLogger(__name__)

#: Define parameters that only the present pass reads: changing them keeps the history.
_PRESENT_DEFINES = ("tone_mapping", "upsample_filter")
_CAMERA = ("camera_position", "camera_target", "fov")
_GLSL_NAMES = {p.name: p.glsl_name for p in schema.PARAMS}
_CLOUDS_DEFINES = tuple(p.name for p in schema.PARAMS if p.kind == "define" and p.name not in _PRESENT_DEFINES)
_BAKE = tuple(p.name for p in schema.PARAMS if p.kind == "bake")

@dataclass
class Renderer:
    """Renders frames from parameter values through the passes of :attr:`passes`.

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
    #: the frame: its passes, in order (default_passes())
    passes: list[Pass] = field(default_factory=default_passes)
    #: pass -> GPU ms of the last frame by timer query, and "frame": their sum. On Mesa's
    #: llvmpipe a TIME_ELAPSED query restarts at each 64x64 tile it rasterises, so there
    #: it times about the last tile of a pass (playground/bench/ladder.py uses the wall clock).
    timings: dict[str, float] = field(default_factory=dict)
    #: (k, (x, y)) of the last frame: its place in the window and its N-rooks pixel offset
    jitter: tuple[int, tuple[float, float]] | None = None
    #: reproject the window's earlier frames when the camera moves, so that a moving
    #: camera keeps its history (False: the history resets on any camera change)
    reprojection: bool = True
    #: refuse a rebuilt program whose trial draw predicts a frame slower than this (seconds;
    #: None: no trial). The live window sets it, so that a shader edit cannot freeze it.
    frame_limit_s: float | None = None
    _scene: SceneTextures = field(init=False)
    _targets: Targets = field(init=False)
    _window: TemporalWindow = field(init=False)
    _states: ProgramStates = field(init=False)
    _queries: dict[str, moderngl.Query] = field(default_factory=dict)
    _reported: set = field(default_factory=set)
    _last: Frame | None = None  # the last frame, for trial draws of rebuilt programs
    #: the frame being rendered: a program built during it is tried on its inputs, since the last
    #: frame's may have been released by this one (a target made anew at another render scale)
    _rendering: Frame | None = None
    #: (the frame's resolved values, their defines)
    _defines: tuple[Mapping[str, Any] | None, dict[str, int]] = (None, {})
    #: each pass's fragment shader's path and where its messages name it, found once
    _paths: dict[str, tuple[Path, str]] = field(default_factory=dict)
    #: the texture units a pass bound sampler objects to (noise.base_nearest), unbound after it
    _sampler_units: list[int] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.glsl_root = Path(self.glsl_root)
        self.programs = ProgramCache(self.ctx, tuple(Path(r) for r in self.roots) + (self.glsl_root,),
                                     virtual={"params.glsl": schema.params_glsl()}, validate=self.validate)
        self._states = ProgramStates(self.ctx)
        self._scene = SceneTextures(self.ctx, glsl_root=self.glsl_root)
        self._targets = Targets(self.ctx)
        self._window = TemporalWindow(self._targets)

    def pass_named(self, name: str) -> Pass:
        return next(p for p in self.passes if p.name == name)

    # -- resources ------------------------------------------------------------------------------
    def set_paint(self, layer: np.ndarray | None) -> None:
        """Paint coverage and type onto the weather map (a layer of :mod:`playground.world.paint`; None: none).
        The array is copied: a later change of it needs another call."""
        self._scene.set_paint(layer)

    def set_ms_basis(self, table: np.ndarray | None) -> None:
        """Render ``ms_model = table`` with ``table`` ((n_mu, n_coverage, n_g, n_below, n_sun, 3)) as three basis functions,
        one a channel weighed by the sunlight's luminance (playground train-ms); None: the model's own table."""
        self._scene.set_ms_override(table)
        self.pass_named("clouds").ms_basis = table is not None

    def set_ms_table_file(self, path: Path | None) -> None:
        """Read ``ms_model = table``'s table from ``path`` (a fit of one's own, ``playground train-ms --out``);
        None: the shader library's ``lighting/ms_table.json``. Read again whenever the file changes."""
        self._scene.ms_table_file = None if path is None else Path(path)

    @property
    def paint(self) -> np.ndarray | None:
        """The painted layer the frames use (None: nothing painted)."""
        return self._scene.paint

    @property
    def history_length(self) -> int:
        """Frames the last resolve averaged (1 after a reset, up to ``taa_frames``)."""
        return self._window.length

    @property
    def history_resets(self) -> int:
        """How often the history has been reset (a changed parameter, size or camera)."""
        return self._window.resets

    def target(self, name: str, size: tuple[int, int], components: int, dtype: str,
               filter: int = moderngl.LINEAR, repeat_x: bool = False, repeat_y: bool = False) -> moderngl.Framebuffer:
        """The framebuffer of the named target, made anew when its size or format changes (a cached pass
        that draws into it then runs again)."""
        return self._targets.get(name, size, components, dtype, filter, repeat_x, repeat_y, remade=self._forget_pass)

    def _forget_pass(self, name: str) -> None:
        for p in self.passes:
            if p.name == name:
                p.forget()

    # -- programs ---------------------------------------------------------------------------------
    def program(self, name: str, values: Mapping[str, Any], extra: Mapping[str, int] | None = None) -> moderngl.Program:
        """The linked program of the named pass for these values' define set (compiled once, then cached).

        ``extra``: the pass's own defines (default: those it gives for ``values``).
        """
        p = self.pass_named(name)
        return self._program_of(p, values, p.extra_defines(values) if extra is None else extra)

    def _defines_of(self, values: Mapping[str, Any]) -> dict[str, int]:
        """schema.defines(values): for the frame being rendered, its defines found once (its resolved values
        are its own, made for it), not once a pass."""
        return self._defines[1] if values is self._defines[0] else schema.defines(values)

    def _path(self, p: Pass) -> tuple[Path, str]:
        """The pass's fragment shader's path, and where a message names it."""
        found = self._paths.get(p.fragment)
        if found is None:
            found = self._paths[p.fragment] = (self.glsl_root / p.fragment, p.where(self.glsl_root))
        return found

    def _program_of(self, p: Pass, values: Mapping[str, Any], extra: Mapping[str, int]) -> moderngl.Program:
        vertex = self.glsl_root / (p.vertex or FULLSCREEN_VERTEX)
        return self.programs.get(vertex, self._path(p)[0], p.program_defines(self._defines_of(values), extra))

    def sources_hash(self, *frames: Mapping[str, Any]) -> str:
        """A hash of every shader file the frames of these values read (:func:`sources.sources_hash`)."""
        return sources_hash(self.passes, frames, self.glsl_root, tuple(Path(r) for r in self.roots))

    def validate(self, key: tuple, program: moderngl.Program) -> None:
        """Check a rebuilt program before it replaces the last good one (the ProgramCache calls it).

        Raises :class:`ShaderError` when its uniforms do not have the types the last
        frame sent, or when a trial draw at a small size predicts a frame slower than
        :attr:`frame_limit_s`.
        """
        frame = self._rendering or self._last
        if frame is None:
            return
        fragment = Path(key[1])
        owner = next((p for p in self.passes if self.glsl_root / p.fragment == fragment), None)
        if owner is None:
            return
        where = owner.where(self.glsl_root)
        check_program(program, frame.uniforms, where)
        if self.frame_limit_s is not None and owner.is_enabled(frame.values):
            self._trial_draw(owner, program, frame, where)

    def _trial_draw(self, owner: Pass, program: moderngl.Program, frame: Frame, where: str) -> None:
        """Time one draw of ``program`` at 1/64 of its target's pixels (at least 8x8) and extrapolate."""

        width, height = owner.target_size(frame)
        trial = (max(8, width // 8), max(8, height // 8))
        fbo = self.target("trial", trial, 4, "f4")
        uniforms = self._bind_inputs(owner, frame)
        try:
            fbo.use()
            fbo.viewport = (0, 0, *trial)
            # Twice: the first draw also pays the driver's deferred compile (llvmpipe compiles there).
            for _ in range(2):
                self.ctx.finish()
                start = clock.perf_counter()
                draw(self._states, program, {**frame.uniforms, **uniforms, "u_targetSize": tuple(map(float, trial))},
                     where, owner.geometry(trial))
                self.ctx.finish()
        finally:
            self._unbind_samplers()
        seconds = (clock.perf_counter() - start) * (width * height) / (trial[0] * trial[1])
        self._states.prune(self.programs.programs)
        if seconds > self.frame_limit_s:
            raise ShaderError(f"{where}: a frame would take about {seconds:.1f} s at {width}x{height} "
                              f"(the limit is {self.frame_limit_s:g} s); kept the last good program")

    def _report_ignored(self, values: Mapping[str, Any], programs: list[moderngl.Program]) -> None:
        key = tuple(sorted(self._defines_of(values).items()))
        if key in self._reported:
            return
        self._reported.add(key)
        used = {name for prog in programs for name in prog}
        ignored = [p.name for p in schema.PARAMS if p.kind == "uniform" and p.glsl_name not in used]
        if ignored:
            log.info("the shaders ignore these parameters with %s: %s",
                     ", ".join(f"{k}={v}" for k, v in key), ", ".join(ignored))

    # -- the temporal window -----------------------------------------------------------------------
    def _uses(self, program: moderngl.Program) -> tuple[str, ...]:
        """The schema's uniform parameters the program reads (once per program)."""
        state = self._states.get(program)
        if state.uses is None:
            used = set(program)
            state.uses = tuple(name for name, glsl in _GLSL_NAMES.items()
                               if schema.BY_NAME[name].kind == "uniform" and glsl in used)
        return state.uses

    def _key(self, values: Mapping[str, Any], clouds: moderngl.Program, size, rsize) -> tuple:
        """What the window's frames depend on, apart from the camera and the frame's place in it."""
        names = tuple(name for name in self._uses(clouds) if name not in _CAMERA)
        uniforms = tuple(_hashable(values[name]) for name in names)
        defines = tuple(_hashable(values[name]) for name in _CLOUDS_DEFINES)
        bake = tuple(_hashable(values[name]) for name in _BAKE)
        return (names, uniforms, defines, bake, values["taa_frames"], upscaling(values), tuple(size), tuple(rsize))

    def reset_history(self) -> None:
        """Forget the window's frames: the next frame is averaged alone."""
        self._window.reset()

    def _advance_window(self, values: Mapping[str, Any], frame: Frame, k: int) -> None:
        """Put this frame in slot k of the window, resetting the history where what it holds changed."""
        n = int(values["taa_frames"])
        camera = tuple(_hashable(values[name]) for name in _CAMERA)
        key = self._key(values, self.program("clouds", values), frame.size, frame.render_size)
        self._window.advance(frame, k, n, clouds_size(values, frame.render_size), key, camera,
                             reproject=self.reprojection and n > 1)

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

        Raises :class:`~playground.gpu.sources.ShaderError` when a pass has no good program.
        """
        width, height = size
        if width < 1 or height < 1:
            raise PlaygroundError(f"--size {width}x{height}: width and height must be at least 1")
        if not math.isfinite(time):
            raise PlaygroundError(f"time {time}: expected a finite number of seconds")
        values = sky_clock.resolve(values, time)  # the layer from the air, the sun from the clock
        self._defines = (values, schema.defines(values))
        self._scene.prepare(values)
        k = int(frame) % int(values["taa_frames"])  # the slot of the window
        builtins, jitter = frame_builtins(values, size, time, frame, self._scene.noise)
        rsize = render_size(values, size)
        if output is None:
            output = self.target("output", size, 4, "f1")
        textures, versions = self._scene.published()
        state = Frame(values, tuple(size), rsize, {**schema.uniforms(values), **builtins}, output, textures, versions)
        self._advance_window(values, state, k)
        self.jitter = jitter

        self.ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.ctx.enable(moderngl.PROGRAM_POINT_SIZE)  # a pass's points take their vertex shader's size
        ran: list[moderngl.Program] = []
        self.timings = {}
        self._rendering = state
        try:
            for p in self.passes:
                if p.is_enabled(values):
                    ran.append(self._run(p, state))
        finally:
            self._rendering = None
        self._report_ignored(values, ran)
        self._last = state
        self._states.prune(self.programs.programs)
        self._collect_timings()
        return output

    def _bind_inputs(self, p: Pass, frame: Frame) -> dict[str, Any]:
        """Bind the pass's inputs to texture units 0, 1, ...; return its sampler and extra uniforms."""
        uniforms = {}
        for unit, (sampler, source) in enumerate(p.inputs.items()):
            texture = frame.textures.get(source)
            if texture is None:
                known = any(q.name == source and not q.is_enabled(frame.values) for q in self.passes)
                if not known:
                    raise PlaygroundError(f"pass {p.name}: its input {sampler} reads {source!r}, "
                                          "which no pass before it publishes")
                texture = self._targets.empty()  # a pass left out of the frame reads as zero
            texture.use(unit)
            uniforms[sampler] = unit
            if isinstance(texture, moderngl.Sampler):
                self._sampler_units.append(unit)
        return {**uniforms, **p.extra_uniforms(self, frame, len(p.inputs))}

    def _unbind_samplers(self) -> None:
        """Unbind the sampler objects a pass bound: a unit's sampler overrides the filtering of every
        texture bound to it after, whatever pass binds it."""
        if self._sampler_units:
            self.ctx.clear_samplers(min(self._sampler_units), max(self._sampler_units) + 1)
            self._sampler_units.clear()

    def _check_samplers(self, p: Pass, program: moderngl.Program, uniforms: Mapping[str, Any]) -> None:
        """Every sampler the program reads must be bound by the pass: an unbound one reads unit 0,
        and a 2-D and a 3-D sampler on one unit make every draw fail (GL_INVALID_OPERATION)."""
        state = self._states.get(program)
        if state.samplers is None:
            state.samplers = tuple(name for name in program
                                   if isinstance(program[name], moderngl.Uniform) and program[name].gl_type in SAMPLERS)
        missing = [name for name in state.samplers if name not in uniforms]
        if missing:
            raise ShaderError(f"{self._path(p)[1]}: the shader reads {', '.join(missing)}, which pass "
                              f"{p.name!r} does not bind (add it to the pass's inputs)")

    def _run(self, p: Pass, frame: Frame) -> moderngl.Program:
        program = self._program_of(p, frame.values, p.extra_defines(frame.values, frame))
        fbo = p.output(self, frame)
        if p.cached:
            state = self._states.get(program)
            if state.reads is None:
                state.reads = tuple(name for name in frame.uniforms if name in set(program))
            # The program's sources, not the object: a define the shader does not read keeps the result.
            key = (program.extra or id(program), tuple(_hashable(frame.uniforms[n]) for n in state.reads if p.keyed(n)),
                   tuple(frame.versions.get(s) for s in p.inputs.values()), fbo.size)
            if not p.needs_run(key):
                p.publish(frame, fbo)
                frame.versions[p.name] = p.version
                return program
        uniforms = self._bind_inputs(p, frame)
        self._check_samplers(p, program, uniforms)
        # Each pass binds its target before its timer query begins: a tiling rasteriser
        # (llvmpipe) bins the query's begin into the scene of the bound framebuffer, so a
        # query begun earlier would also time the tail of the previous pass.
        try:
            p.execute(self, frame, program, {**frame.uniforms, **uniforms}, fbo)
        finally:
            self._unbind_samplers()
        p.ran(key if p.cached else None)
        p.publish(frame, fbo)
        frame.versions[p.name] = p.version
        return program

    @property
    def last_values(self) -> dict[str, Any]:
        """The parameter values the last frame was rendered with (what a window test checks it drew)."""
        if self._last is None:
            raise PlaygroundError("no frame rendered yet")
        return dict(self._last.values)

    def draw_pass(self, p: Pass, program: moderngl.Program, uniforms: Mapping[str, Any],
                  fbo: moderngl.Framebuffer) -> None:
        """One draw of pass ``p``'s program into ``fbo``, timed under the pass's name."""
        fbo.use()
        fbo.viewport = (0, 0, *fbo.size)
        with self._timed(p.name):
            draw(self._states, program, {**uniforms, "u_targetSize": tuple(map(float, fbo.size))},
                 self._path(p)[1], p.geometry(fbo.size))

    def bindings(self) -> tuple[dict[str, Any], dict[str, Any], dict[str, int]]:
        """The last frame's uniforms, its sampler uniforms' textures (every pass's inputs) and
        the schema's defines: what a probe of a shader function needs to see what the frame
        saw (:func:`playground.probe.evaluate`)."""
        frame = self._last
        if frame is None:
            raise PlaygroundError("no frame rendered yet")
        textures = {}
        for p in self.passes:
            for sampler, source in p.inputs.items():
                texture = frame.textures.get(source)
                textures[sampler] = texture if texture is not None else self._targets.empty()
        return dict(frame.uniforms), textures, schema.defines(frame.values)

    def render_converged(
        self,
        values: Mapping[str, Any],
        size: tuple[int, int],
        *,
        time: float = 0.0,
        output: moderngl.Framebuffer | None = None,
    ) -> moderngl.Framebuffer:
        """Render a whole window (frames 0..N-1 of ``taa_frames``, 16 times as many when upscaling): the
        converged image of a still view."""
        for k in range(frames_to_converge(values)):
            output = self.render(values, size, time=time, frame=k, output=output)
        return output

    def _timed(self, name: str):
        if not self.measure:
            return _NoTimer
        query = self._queries.get(name)
        if query is None:
            query = self._queries[name] = self.ctx.query(time=True)
        self.timings[name] = math.nan  # collected after the frame
        return query

    def _collect_timings(self) -> None:
        if self.measure:
            self.timings = {name: self._queries[name].elapsed / 1e6 for name in self.timings}
            self.timings["frame"] = sum(self.timings.values())

    def read(self, fbo: moderngl.Framebuffer | None = None) -> np.ndarray:
        """The last frame as an (height, width, 3) uint8 array, top row first."""
        fbo = fbo or self._targets["output"].fbo
        width, height = fbo.size
        data = np.frombuffer(fbo.read(components=3, alignment=1), np.uint8)
        return data.reshape(height, width, 3)[::-1].copy()

    def read_float(self, name: str = "resolved") -> np.ndarray:
        """A float target as (height, width, 4), top row first.

        ``"clouds"``: the last frame's clouds pass; ``"resolved"``: the window's
        mean; ``"depth"``: the last frame's cloud depth (in channel 0); or the
        name of any other pass.
        """
        if name == "clouds":
            texture = self._window.slots[self._window.current].texture
        elif name == "depth":
            texture = self._window.depth
        else:
            if name == "resolved":  # the window's mean, the upscaled image or the path tracer's mean
                if self._last is None:
                    raise PlaygroundError("no frame rendered yet")
                texture = self._last.textures["resolve"]
            else:
                texture = self._targets[name].texture
        width, height = texture.size
        data = np.frombuffer(texture.read(), np.float32).reshape(height, width, texture.components)
        if texture.components < 4:
            data = np.concatenate([data, np.zeros((height, width, 4 - texture.components), np.float32)], axis=2)
        return data[::-1].copy()

    def weather_map(self) -> np.ndarray:
        """The last frame's weather map as the model reads it, (size, size, 4) uint8, row j at v = (j + 0.5) / size."""
        texture = self._targets["weather_map"].texture
        width, height = texture.size
        return np.frombuffer(texture.read(), np.uint8).reshape(height, width, 4).copy()

    def release(self) -> None:
        self._targets.release()
        # moderngl's Query has no release(); its GL object goes with the context.
        self._states.clear()
        self._queries.clear()
        for p in self.passes:
            p.forget()
            p.release()
        self._window.release()
        self._window.forget()
        self._last = None
        self._scene.release()
        self.programs.clear()


def _hashable(value: Any) -> Any:
    return tuple(value) if isinstance(value, (list, tuple)) else value


class _NullTimer:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


_NoTimer = _NullTimer()


