"""The live playground: a GLFW window, the clouds, and a Dear ImGui panel over them.

:class:`App` owns the window (OpenGL 3.3 core, forward-compatible, so that
macOS works), a moderngl context on it, one :class:`~playground.render.renderer.Renderer`
and the ImGui panel (:mod:`playground.window.panel`). It is stepped one frame at a time:
``app.step()`` polls input and files, builds the panel, renders the clouds and
draws the panel over them. The main loop is only ``while not app.should_close:
app.step()``, so that tests drive the very same frames.

Every slider calls :meth:`App.set_param` (the camera and the group resets
:meth:`App.set_params`, for several values at once), which checks the value
against the schema; the tests call the same setter. A define change needs no
special path: the next frame asks the renderer's
:class:`~playground.gpu.programs.ProgramCache` for the new define set, which
compiles it like any edited file.

The window's other jobs live beside it: the camera and sun moves
(:mod:`playground.window.camera`), mouse and keys (:mod:`playground.window.controls`), the
open preset (:mod:`playground.window.session`), painting the map
(:mod:`playground.window.painter`), screenshots and frame times
(:mod:`playground.window.capture`), clips recorded (:mod:`playground.window.recording`), the frame
budget that coarsens a moving view (:mod:`playground.window.budget`), and the ground truth's
readout (:mod:`playground.window.truth_readout`).

Faults never stop the window: a shader that does not compile keeps the last
good program running and shows an overlay with the mapped file, line and
source line; a define set that never compiled falls back to the last good one;
a preset with a bad value is reported and changes nothing; a minimised window
(a 0x0 framebuffer) renders nothing until it comes back.
"""

from __future__ import annotations

import logging
import time
from collections import deque
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .surface import Surface  # isort: skip  (imgui_bundle before glfw, see surface.py)
import glfw  # isort: skip
import moderngl

from .. import GLSL_ROOT, PRESETS_ROOT, presets, schema
from ..errors import PlaygroundError
from ..files import remove_stale_temporaries
from ..gpu.sources import ShaderError
from ..render.path_tracer import traces
from ..render.renderer import Renderer
from ..render.upscale import frames_to_converge
from ..teach.tour import Chapter
from ..watch import Settler
from .budget import FrameBudget
from .camera import CameraControl
from .capture import FrameTimes, Screenshots
from .controls import InputControls
from .overlay import error_lines, overlay
from .painter import Painter
from .panel import Panel
from .recording import Recording
from .session import PresetSession
from .tour import TourController
from .truth_readout import TruthReadout

log = logging.getLogger(__name__)

TITLE = "Cloud Playground"


class App:
    """The live window, stepped frame by frame.

    Parameters
    ----------
    preset : a preset name or .toml file (default: the default preset). A
        preset that does not read is shown in the overlay and watched, so that
        fixing the file applies it; one that does not exist is refused.
    size : window size in screen coordinates.
    roots : extra shader roots for the renderer.
    measure : time each pass with GL timer queries (the cost plot).
    playing : start with the animation running.
    vsync : wait for the display's refresh in ``swap_buffers``.
    settler : when a changed shader or preset file counts as saved (see :mod:`playground.watch`).
    frame_limit_s : a rebuilt program whose frame would take longer than this is refused with a
        message, and the last good one keeps running (F5 or :meth:`force_slow_programs` runs it anyway).
    tour : the chapters of a guided tour (:func:`playground.teach.tour.load`); the window opens at the first.
    adaptive : hold ``target_frame_ms`` with coarser frames while the view moves (:mod:`playground.window.budget`);
        False: every frame at full quality, whatever the target.
    """

    def __init__(self, *, preset: str | Path | None = None, size: tuple[int, int] = (1280, 720),
                 title: str = TITLE, roots=(), glsl_root: Path = GLSL_ROOT, measure: bool = True, playing: bool = True,
                 vsync: bool = True, settler: Settler | None = None, frame_limit_s: float | None = 2.0,
                 tour: list[Chapter] | None = None, adaptive: bool = True) -> None:
        self.values: dict[str, Any] = schema.defaults()
        self.messages: deque = deque(maxlen=12)  # (level, text, time)
        self.times = FrameTimes()
        self.budget = FrameBudget(enabled=adaptive)
        self.time = 0.0
        self.frame = 0
        self.playing = playing
        self.speed = 1.0
        self.show_panel = True
        self.render_error: BaseException | None = None
        self.last_frame: np.ndarray | None = None   # the window as shown, panel included (when captured)
        self.last_scene: np.ndarray | None = None   # the clouds alone (when captured)
        self.capture = False  # read back every frame into last_frame / last_scene
        #: one entry per frame that rebuilt programs: perf_counter() when built and when first drawn
        self.reload_log: deque = deque(maxlen=100)
        self._settler = settler or Settler()
        self.session = PresetSession(self, self._settler)
        self.screenshots = Screenshots(self.message)
        self.recording = Recording(self.message)
        self.camera = CameraControl(lambda: self.values, self.set_params, self.window_size)
        self.controls = InputControls(self)
        self._good_defines: dict[str, Any] | None = None
        self._last_step = time.perf_counter()
        self._closed = False
        if preset is None:
            preset = presets.DEFAULT_PRESET
        preset_file = presets.resolve(preset)  # a preset that does not exist is refused here
        for folder in {PRESETS_ROOT.resolve(), preset_file.resolve().parent}:
            remove_stale_temporaries(folder)  # left by saves killed before their rename

        # The wheel zooms the camera; ImGui's backend chains to this callback.
        self.surface = Surface(size, title, vsync, on_scroll=self.controls.on_scroll)
        self.window, self.ctx = self.surface.window, self.surface.ctx
        self.renderer = Renderer(self.ctx, roots=tuple(roots), measure=measure, glsl_root=Path(glsl_root))
        self.renderer.programs.settler = self._settler  # one debounce for shaders and presets
        # A shader edit whose frame would take longer than this is refused (F5 runs it anyway).
        self.renderer.frame_limit_s = frame_limit_s
        self._scene: moderngl.Framebuffer | None = None
        #: what the scene was last rendered from (its values, size, time and painted layer), and how many
        #: frames in a row were rendered from the same: a converged still view is shown, not rendered again
        self._shown: tuple | None = None
        self._same_frames = 0
        self.panel = Panel(self)
        self.painter = Painter(self)  # before the preset, which brings its painted layer
        self.truth_readout = TruthReadout(self)
        self.load_preset(preset_file)
        self.tour = TourController(self, tour) if tour else None

    # -- the window ---------------------------------------------------------------------------------
    @property
    def should_close(self) -> bool:
        return self._closed or self.surface.should_close

    def framebuffer_size(self) -> tuple[int, int]:
        """The window's framebuffer in pixels; (0, 0) when minimised."""
        return self.surface.framebuffer_size()

    def window_size(self) -> tuple[int, int]:
        return self.surface.window_size()

    def close(self) -> None:
        """Release the window and everything on it (the app cannot step afterwards)."""
        if self._closed:
            return
        self._closed = True
        self.recording.stop()
        self.surface.close(self._release)

    def _release(self) -> None:
        try:
            self.renderer.release()
        except AttributeError:  # moderngl 5.13's Query has no release(); the context goes with the window
            pass
        if self._scene is not None:
            self._scene.release()

    def __enter__(self) -> "App":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- parameters ---------------------------------------------------------------------------------
    def message(self, text: str, level: str = "info") -> None:
        """A line in the panel's message list (and the log)."""
        self.messages.append((level, text, time.time()))
        getattr(log, {"error": "error", "warning": "warning"}.get(level, "info"))(text)

    def set_param(self, name: str, value: Any) -> bool:
        """Set one parameter, checked against the schema; what every slider calls.

        A value out of range or breaking a constraint (``cloud_top`` above
        ``cloud_bottom``) is refused with a message, and the old value stays.
        Returns whether the value was applied. An unknown name raises.
        """
        p = schema.lookup(name, "set_param")
        try:
            v = p.coerce(value, "ui")
            schema.check({**self.values, name: v}, "ui")
        except PlaygroundError as exc:
            self.message(str(exc), "warning")
            return False
        self.values[name] = v
        return True

    def set_params(self, changes: Mapping[str, Any], where: str = "ui") -> bool:
        """Several parameters at once, checked together (a preset, a group reset)."""
        try:
            self.values = schema.override(self.values, changes, where)
        except PlaygroundError as exc:
            self.message(str(exc), "warning")
            return False
        return True

    def reset_param(self, name: str) -> bool:
        return self.set_param(name, schema.lookup(name, "reset").default)

    def reset_group(self, group: str) -> bool:
        return self.set_params({p.name: p.default for p in schema.PARAMS if p.group == group}, "reset")

    # -- presets ------------------------------------------------------------------------------------
    def load_preset(self, ref: str | Path) -> bool:
        """Load a preset (name or file) and watch it; see :meth:`PresetSession.load`."""
        return self.session.load(ref)

    def save_preset(self, target: str | Path, description: str = "", *, overwrite: bool = False) -> Path:
        """Save the values as a preset (atomically); see :meth:`PresetSession.save`."""
        return self.session.save(target, description, overwrite=overwrite)

    def set_title(self, preset_name: str) -> None:
        self.surface.set_title(f"{TITLE}: {preset_name}")

    # -- errors -------------------------------------------------------------------------------------
    def overlay_lines(self) -> list[str]:
        """What the error overlay shows now (empty: no overlay)."""
        lines: list[str] = []
        seen: set[str] = set()
        errors = list(self.renderer.programs.errors)
        if self.render_error is not None and not isinstance(self.render_error, ShaderError):
            errors.append(self.render_error)
        for exc in errors:
            if str(exc) in seen:
                continue
            seen.add(str(exc))
            lines += error_lines(exc)
        if self.session.error:
            lines.append(f"preset: {self.session.error}")
        return lines

    # -- screenshots --------------------------------------------------------------------------------
    def screenshot(self, path: str | Path, *, panel: bool = True, frames: int = 1) -> Path:
        """Render ``frames`` frames and save the last one, with or without the panel, as a PNG."""
        for _ in range(max(frames - 1, 0)):
            self.step()
        self.screenshots.request(path, panel=panel)
        if not self.step():
            raise PlaygroundError("the window is minimised: nothing to take a screenshot of")
        if self.screenshots.error:
            raise PlaygroundError(self.screenshots.error)
        return Path(path)

    # -- the frame ----------------------------------------------------------------------------------
    def _scene_target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        if self._scene is not None and self._scene.size == size:
            return self._scene
        texture = self.ctx.texture(size, 4, dtype="f1")
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        texture.repeat_x = texture.repeat_y = False
        return self.ctx.framebuffer([texture])

    def _converged(self, size: tuple[int, int], values: Mapping[str, Any]) -> bool:
        """Whether the scene already shows ``values`` at ``size``, converged: the same values, size, time and
        painted layer for a whole temporal window of frames, no program rebuilt since, and no path tracer
        refining. Rendering it again would draw the same pixels (each slot of the window again with its own
        jitter), so a still view costs the panel alone."""
        shown = (dict(values), size, self.time, self.renderer.paint)
        same = (self._shown is not None and self._scene is not None and self.render_error is None
                and shown[1:3] == self._shown[1:3] and shown[3] is self._shown[3] and shown[0] == self._shown[0])
        self._same_frames = self._same_frames + 1 if same else 0
        self._shown = shown
        return same and self._same_frames >= frames_to_converge(values) and not traces(values)

    def _render_scene(self, size: tuple[int, int], values: Mapping[str, Any]) -> None:
        """Render ``values`` (the frame budget's level of them) into the scene target as the temporal
        window's next frame; on failure keep the last good scene. A converged still view is kept as it is
        (:meth:`_converged`), and the window's next frame stays the one after the last rendered."""
        if self._converged(size, values):
            return
        frame, self.frame = self.frame, self.frame + 1
        target = self._scene_target(size)
        attempts = [values]
        if self._good_defines is not None:
            attempts.append({**attempts[0], **self._good_defines})  # a define set that never compiled
        error = None
        for values in attempts:
            try:
                self.renderer.render(values, size, time=self.time, frame=frame, output=target)
            except (PlaygroundError, moderngl.Error) as exc:
                error = error or exc
                continue
            self._good_defines = {p.name: values[p.name] for p in schema.PARAMS if p.kind == "define"}
            if target is not self._scene:
                if self._scene is not None:
                    self._scene.color_attachments[0].release()
                    self._scene.release()
                self._scene = target
            break
        else:
            if target is not self._scene:
                target.color_attachments[0].release()
                target.release()
        self.render_error = error

    def read_screen(self) -> np.ndarray:
        """The window's framebuffer (back buffer, as drawn so far) as (h, w, 3) uint8, top row first."""
        return self.surface.read_screen()

    def read_scene(self) -> np.ndarray | None:
        """The last good clouds frame, without the panel, as (h, w, 3) uint8, top row first."""
        if self._scene is None:
            return None
        w, h = self._scene.size
        data = self._scene.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()

    def step(self) -> bool:
        """One frame: input, hot reload, panel, clouds, overlay. Returns False if nothing was drawn
        (minimised window); the window keeps running either way."""
        start = time.perf_counter()
        dt = min(start - self._last_step, 0.25)
        self._last_step = start
        self.surface.make_current()
        glfw.poll_events()
        if self.playing:
            self.time += dt * self.speed

        if self.renderer.programs.poll():
            self.reload_log.append({"built": time.perf_counter()})
            self._shown = None  # new programs: the next frame renders
        self.session.poll()

        size = self.framebuffer_size()
        if size[0] < 1 or size[1] < 1:
            return False  # minimised: nothing to draw into, and imgui needs a display size

        self.surface.new_frame()
        if self.tour is not None:
            self.tour.advance(dt)  # before the keys, so that an animation started now shows its start first
        self.controls.handle(dt)
        if self.show_panel:
            self.panel.draw()
            if self.tour is not None:
                self.tour.draw()
        else:
            self.panel.rects.clear()

        level = self.budget.plan(self.values, changing=self.playing and self.speed != 0.0)
        self._render_scene(level.size(size), level.apply(self.values))
        self.budget.done(self.renderer.history_length >= int(self.values["taa_frames"]))
        if self.show_panel:
            self.truth_readout.draw()  # after the frame: the truth's sample count of the image shown
        self.surface.blit(self._scene.color_attachments[0] if self._scene is not None else None, size)
        want_scene = self.capture or self.screenshots.want_scene or self.recording.want_scene
        scene = self.read_scene() if want_scene else None

        lines = self.overlay_lines()
        left = self.panel.rects["params"][0] + self.panel.rects["params"][2] if "params" in self.panel.rects else 0.0
        overlay(lines, self.window_size(), left if left < self.window_size()[0] - 300 else 0.0)
        self.surface.render_imgui()

        want_shown = self.capture or self.screenshots.want_shown or self.recording.want_shown
        shown = self.read_screen() if want_shown else None
        if self.capture:
            self.last_scene, self.last_frame = scene, shown
        if self.screenshots:
            self.screenshots.save(scene, shown)
        self.recording.add(scene, shown)
        self.surface.swap()

        if self.reload_log and "drawn" not in self.reload_log[-1]:
            self.reload_log[-1]["drawn"] = time.perf_counter()
        self.times.add(start, self.renderer.timings)
        return True

    @property
    def history(self):
        """The last frames' (time, cpu ms, gpu ms, {pass: ms}), oldest first."""
        return self.times.entries

    def force_slow_programs(self) -> None:
        """Run the shader edits refused as too slow anyway (F5): rebuild them without the frame limit."""
        limit, self.renderer.frame_limit_s = self.renderer.frame_limit_s, None
        try:
            if self.renderer.programs.retry():
                self.message("running the slow shader anyway (F5)", "warning")
        finally:
            self.renderer.frame_limit_s = limit


def run_window(preset: str | Path | None = None, size: tuple[int, int] = (1280, 720),
               tour: list[Chapter] | None = None) -> int:
    """``playground run`` (and ``playground tour``): open the window and step it until it is closed."""
    app = App(preset=preset, size=size, tour=tour)
    try:
        while not app.should_close:
            if not app.step():
                glfw.wait_events_timeout(0.1)  # minimised: sleep until something happens
    finally:
        app.close()
        glfw.terminate()
    return 0
