"""The window's Dear ImGui panel, generated from the schema.

Nothing here lists parameters: every widget comes from :data:`schema.PARAMS`,
grouped as :data:`schema.GROUPS` orders them, with the widget chosen by the
parameter's type (:func:`widget_kind`), its doc as the tooltip and a reset
button per parameter and per group. Every change goes through the app's
``set_param``, the one setter the tests call too.

The pure helpers (:func:`widget_kind`, :func:`matches`, :func:`grouped`,
:func:`phase_curves`, :func:`error_lines`) need no window; :class:`Panel`
draws with imgui and is only used inside the window's frame.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping

import numpy as np

from . import presets, schema, weather_panel
from .errors import PlaygroundError
from .shaders import display_path

if TYPE_CHECKING:  # pragma: no cover
    from .window import App

#: imgui widget per parameter type (the "log" variants use ImGuiSliderFlags_Logarithmic)
_WIDGETS = {"bool": "checkbox", "choice": "combo", "color": "color_edit3",
            "vec2": "drag_float2", "vec3": "drag_float3", "vec4": "drag_float4"}


def widget_kind(p: schema.Param) -> str:
    """The widget a parameter gets, by its type, range and scale.

    ``slider_float``/``slider_int`` (``_log`` when ``Param.log``) for a number
    with a range, ``drag_float``/``drag_int`` for one without, ``checkbox``,
    ``combo``, ``color_edit3`` or ``drag_floatN`` otherwise.
    """
    if p.type in _WIDGETS:
        return _WIDGETS[p.type]
    base = "int" if p.type == "int" else "float"
    if p.min is None or p.max is None:
        return f"drag_{base}"
    return f"slider_{base}" + ("_log" if p.log else "")


def matches(p: schema.Param, query: str) -> bool:
    """Whether a parameter's name matches the search box: every word of the query is in the name."""
    words = [w for w in re.split(r"[\s_]+", query.lower()) if w]
    return all(w in p.name.lower() for w in words)


def grouped(query: str = "", params: Iterable[schema.Param] | None = None) -> list[tuple[str, list[schema.Param]]]:
    """(group, parameters) in the schema's group order, filtered by ``query``; empty groups left out.

    A group that a new parameter brings and :data:`schema.GROUPS` does not list
    yet comes after the known ones, so that nothing is ever hidden.
    """
    params = list(schema.PARAMS if params is None else params)
    order = list(schema.GROUPS) + [g for g in dict.fromkeys(p.group for p in params) if g not in schema.GROUPS]
    out = []
    for group in order:
        members = [p for p in params if p.group == group and matches(p, query)]
        if members:
            out.append((group, members))
    return out


def tidy(x: float) -> float:
    """A slider's float32 value as the shortest decimal that rounds to it (0.45, not 0.449999988)."""
    return float(str(np.float32(x)))


def tooltip(p: schema.Param) -> str:
    """The tooltip of a parameter's widget: its doc, range, default and what a change costs."""
    unit = f" {p.unit}" if p.unit else ""
    lines = [f"{p.name}{f' [{p.unit}]' if p.unit else ''}", p.full_doc]
    rng = p.range_text()
    if rng:
        lines.append(f"range: {rng}{unit if p.min is not None else ''}")
    default = ", ".join(f"{v:g}" for v in p.default) if isinstance(p.default, tuple) else str(p.default).lower()
    lines.append(f"default: {default}{unit}")
    note = {"define": "changing it recompiles the shaders",
            "bake": "changing it rebakes the noise textures (cached on disk)",
            "host": "read by the frame pipeline on the CPU"}.get(p.kind)
    if note:
        lines.append(f"({note})")
    return "\n".join(lines)


# -- phase functions in numpy (docs/technique.md section 2.6), for the plot --------------------------------

def _hg(mu: np.ndarray, g: float) -> np.ndarray:
    return (1 - g * g) / (4 * math.pi * (1 + g * g - 2 * g * mu) ** 1.5)


def _draine(mu: np.ndarray, g: float, alpha: float) -> np.ndarray:
    return _hg(mu, g) * (1 + alpha * mu * mu) / (1 + alpha * (1 + 2 * g * g) / 3)


def jendersie_deon_parameters(d_um: float) -> tuple[float, float, float, float]:
    """(g_HG, g_D, alpha, w) of Jendersie and d'Eon's Mie fit; d clamped to 5..50 um as in phase.glsl."""
    d = min(max(d_um, 5.0), 50.0)
    return (math.exp(-0.0990567 / (d - 1.67154)), math.exp(-2.20679 / (d + 3.91029) - 0.428934),
            math.exp(3.62489 - 8.29288 / (d + 5.52825)), math.exp(-0.599085 / (d - 0.641583) - 0.665888))


def phase_value(values: Mapping[str, Any], mu: np.ndarray) -> np.ndarray:
    """The phase function the renderer uses (``cloudPhase`` at octave 0) for these values."""
    choice = values["phase_function"]
    if choice == "hg":
        return _hg(mu, values["hg_g"])
    if choice == "two-lobe-hg":
        w = values["hg_back_weight"]
        return (1 - w) * _hg(mu, values["hg_g"]) + w * _hg(mu, values["hg_back_g"])
    if choice == "draine":
        return _draine(mu, values["draine_g"], values["draine_alpha"])
    g_hg, g_d, alpha, w = jendersie_deon_parameters(values["droplet_diameter"])
    return (1 - w) * _hg(mu, g_hg) + w * _draine(mu, g_d, alpha)


def phase_curves(values: Mapping[str, Any], n: int = 361) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Angle in degrees and, by label, the current phase function beside Henyey-Greenstein and Draine.

    The comparisons use the schema's ``hg_g`` and ``draine_g``/``draine_alpha``.
    """
    theta = np.linspace(0.0, 180.0, n)
    mu = np.cos(np.radians(theta))
    g, dg, da = values["hg_g"], values["draine_g"], values["draine_alpha"]
    curves = {
        f"current: {values['phase_function']}": phase_value(values, mu),
        f"Henyey-Greenstein g={g:.2f}": _hg(mu, g),
        f"Draine g={dg:.2f} alpha={da:.2f}": _draine(mu, dg, da),
    }
    return theta, curves


# -- error reports ----------------------------------------------------------------------------------

def _source_line(path: str, line: int) -> str | None:
    try:
        lines = Path(path).read_bytes().decode("utf-8", errors="replace").splitlines()
    except OSError:
        return None
    return lines[line - 1] if 0 < line <= len(lines) else None


_WHERE = re.compile(r"^(?P<path>[^:]+):(?P<line>\d+): (?P<msg>.*)$")
_NOT_UTF8 = re.compile(r"^(?P<path>[^:]+): not UTF-8 text \(byte (?P<byte>\d+)\)")


def error_lines(exc: BaseException, max_diagnostics: int = 3) -> list[str]:
    """An error as the overlay shows it: ``file:line: message`` and the offending source line.

    Compiler diagnostics are already mapped through the includes; include errors
    and undecodable files carry their place in the message.
    """
    out: list[str] = []

    def source(path: str, line: int, column: int | None = None) -> None:
        text = _source_line(path, line)
        if text is None:
            return
        text = text.expandtabs(4).rstrip()
        out.append(f"  {line:>5} | {text}")
        if column:
            out.append(f"  {'':>5} | {' ' * (column - 1)}^")

    diagnostics = list(getattr(exc, "diagnostics", []) or [])
    for d in diagnostics[:max_diagnostics]:
        out.append(str(d))
        source(d.path, d.line, d.column)
    if len(diagnostics) > max_diagnostics:
        out.append(f"... and {len(diagnostics) - max_diagnostics} more")
    if diagnostics:
        return out
    text = str(exc)
    m = _NOT_UTF8.match(text)
    if m and Path(m["path"]).is_file():
        data = Path(m["path"]).read_bytes()
        line = data.count(b"\n", 0, int(m["byte"])) + 1
        out.append(f"{m['path']}:{line}: {text[len(m['path']) + 2:]}")
        source(m["path"], line)
        return out
    out.append(text)
    m = _WHERE.match(text)
    if m and Path(m["path"]).is_file():
        source(m["path"], int(m["line"]))
    return out


# -- the panel ----------------------------------------------------------------------------------------

class Panel:
    """The ImGui windows over the clouds: parameters, presets and screenshot on the left; cost and
    phase-function plots on the right. ``rects`` holds each window's (x, y, w, h) in pixels after a
    frame, and ``item_rects`` each parameter widget's, for tests and for the screenshot."""

    WIDTH = 390

    def __init__(self, app: "App") -> None:
        self.app = app
        self.query = ""
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self.item_rects: dict[str, tuple[float, float, float, float]] = {}
        self.preset_index = 0
        self.open_path = ""
        self.save_name = ""
        self.save_description = ""
        self.screenshot_path = ""
        self.screenshot_panel = True
        self.clip_path = ""
        self._pending_save: Path | None = None
        self._phase_key: tuple | None = None
        self._phase: tuple | None = None

    # -- helpers -------------------------------------------------------------------------------
    def _window_rect(self, name: str) -> None:
        from imgui_bundle import imgui

        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        self.rects[name] = (pos.x, pos.y, size.x, size.y)

    def draw(self) -> None:
        """Build this frame's panel (call between ``imgui.new_frame`` and ``imgui.render``)."""
        from imgui_bundle import imgui

        app = self.app
        w, h = app.window_size()
        self.rects.clear()
        cond = imgui.Cond_.first_use_ever
        imgui.set_next_window_pos((8, 8), cond)
        imgui.set_next_window_size((min(self.WIDTH, max(160, 0.6 * w)), max(100, h - 16)), cond)
        imgui.set_next_window_bg_alpha(0.82)
        if imgui.begin("Cloud Playground")[0]:
            self._window_rect("params")
            self._draw_time()
            self._draw_views()
            app.painter.draw()
            self._draw_params()
            self._draw_presets()
            self._draw_screenshot()
            self._draw_messages()
        else:
            self._window_rect("params")
        imgui.end()

        cost_w = min(380, max(160, 0.4 * w - 16))
        imgui.set_next_window_pos((w - 8, 8), cond, (1.0, 0.0))
        imgui.set_next_window_size((cost_w, min(500, max(100, h - 16))), cond)
        imgui.set_next_window_collapsed(w < 900, cond)  # small windows: the clouds first
        imgui.set_next_window_bg_alpha(0.82)
        if imgui.begin("Cost and phase function")[0]:
            self._window_rect("cost")
            self._draw_cost()
            self._draw_phase()
        else:
            self._window_rect("cost")
        imgui.end()

    # -- sections ----------------------------------------------------------------------------
    def _draw_time(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        w, h = app.framebuffer_size()
        cpu = app.history[-1][1] if app.history else 0.0
        imgui.text(f"{w}x{h}  frame {app.frame}  {cpu:.1f} ms")
        imgui.text(app.budget.status())
        imgui.set_item_tooltip("While the view moves the window renders coarser frames to hold target_frame_ms; "
                               "still, it refines to full quality (the temporal window converging).")
        if imgui.button("Pause" if app.playing else "Play"):
            app.playing = not app.playing
        imgui.set_item_tooltip("Play or pause the wind animation (Space).")
        imgui.same_line()
        imgui.text(f"t = {app.time:.1f} s")
        imgui.same_line()
        if imgui.small_button("reset##time"):
            app.time = 0.0
        imgui.set_item_tooltip("Back to time 0 (no wind offset).")
        imgui.push_item_width(-150)
        changed, speed = imgui.slider_float("time speed##time", app.speed, 0.1, 1000.0, "%.3gx",
                                            imgui.SliderFlags_.logarithmic)
        imgui.pop_item_width()
        if changed:
            app.speed = tidy(speed)
        imgui.set_item_tooltip("Seconds of wind per second of wall clock.")

    def _draw_views(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        view = schema.BY_NAME.get("view")
        if view is None:
            return
        # Open at first on a large window; a small one keeps the room for the sliders.
        imgui.set_next_item_open(app.window_size()[0] >= 900, imgui.Cond_.once)
        if not imgui.collapsing_header("Debug view"):
            return
        style = imgui.get_style()
        right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
        for i, choice in enumerate(view.choices):
            # Flow layout: as many radio buttons per row as fit.
            width = imgui.get_frame_height() + style.item_inner_spacing.x + imgui.calc_text_size(choice).x
            if i and imgui.get_item_rect_max().x + style.item_spacing.x + width < right:
                imgui.same_line()
            if imgui.radio_button(f"{choice}##view", app.values["view"] == choice):
                app.set_param("view", choice)
            imgui.set_item_tooltip(f"{view.full_doc}\n(one click; recompiles on first use)")

    def _draw_params(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        imgui.separator_text("Parameters")
        imgui.push_item_width(-40)
        _, self.query = imgui.input_text_with_hint("##search", "search parameters by name", self.query)
        imgui.pop_item_width()
        imgui.same_line()
        if imgui.small_button("x##search"):
            self.query = ""
        imgui.set_item_tooltip("Clear the search.")
        self.item_rects.clear()
        for group, members in grouped(self.query):
            if self.query:
                imgui.set_next_item_open(True, imgui.Cond_.always)
            flags = imgui.TreeNodeFlags_.default_open if group == schema.GROUPS[0] else 0
            changed = sum(app.values[p.name] != p.default for p in members)
            label = f"{group} ({changed} changed)###group-{group}" if changed else f"{group}###group-{group}"
            if not imgui.collapsing_header(label, flags):
                continue
            imgui.push_id(group)
            imgui.begin_disabled(not changed)
            if imgui.small_button(f"reset {group}"):
                app.reset_group(group)
            imgui.end_disabled()
            imgui.set_item_tooltip(f"Every {group} parameter back to its default.")
            for p in members:
                self.draw_param(p)
            if group == "weather":
                weather_panel.draw_summary(app)
            imgui.pop_id()

    def draw_param(self, p: schema.Param) -> None:
        from imgui_bundle import imgui

        app = self.app
        value = app.values[p.name]
        at_default = value == p.default or (isinstance(value, tuple) and tuple(value) == tuple(p.default))
        imgui.begin_disabled(at_default)
        if imgui.small_button(f"R##{p.name}"):
            app.reset_param(p.name)
        imgui.end_disabled()
        imgui.set_item_tooltip(f"Reset {p.name} to its default.")
        imgui.same_line()
        imgui.push_item_width(-150)
        kind = widget_kind(p)
        label = f"{p.name}##{p.name}"
        unit = f" {p.unit}" if p.unit else ""
        changed, new = False, value
        if kind == "checkbox":
            changed, new = imgui.checkbox(label, bool(value))
        elif kind == "combo":
            changed, index = imgui.combo(label, p.choices.index(value), list(p.choices))
            new = p.choices[index]
        elif kind == "color_edit3":
            changed, col = imgui.color_edit3(label, list(value), imgui.ColorEditFlags_.float)
            new = tuple(tidy(min(max(c, 0.0), 1.0)) for c in col)
        elif kind.startswith("drag_float") and p.size > 1:
            fn = getattr(imgui, kind)
            lo, hi = (p.min, p.max) if p.min is not None else (0.0, 0.0)
            speed = (hi - lo) / 2000 if hi > lo else 0.01
            changed, vec = fn(label, list(value), speed, lo, hi, "%.4g", imgui.SliderFlags_.always_clamp)
            new = tuple(tidy(v) for v in vec)
        elif kind.startswith("slider_float"):
            flags = imgui.SliderFlags_.always_clamp | (imgui.SliderFlags_.logarithmic if p.log else 0)
            changed, new = imgui.slider_float(label, float(value), p.min, p.max, f"%.4g{unit}", flags)
            new = tidy(new)
        elif kind.startswith("slider_int"):
            flags = imgui.SliderFlags_.always_clamp | (imgui.SliderFlags_.logarithmic if p.log else 0)
            changed, new = imgui.slider_int(label, int(value), int(p.min), int(p.max), f"%d{unit}", flags)
        elif kind == "drag_int":
            changed, new = imgui.drag_int(label, int(value))
        else:
            changed, new = imgui.drag_float(label, float(value), 0.01, 0.0, 0.0, f"%.4g{unit}")
            new = tidy(new)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.item_rects[p.name] = (lo.x, lo.y, hi.x - lo.x, hi.y - lo.y)
        imgui.set_item_tooltip(tooltip(p))
        imgui.pop_item_width()
        if changed and new != value:
            app.set_param(p.name, new)

    def _draw_presets(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        if not imgui.collapsing_header("Presets"):
            return
        names = [p.stem for p in presets.available()]
        if names:
            self.preset_index = min(self.preset_index, len(names) - 1)
            imgui.push_item_width(-80)
            _, self.preset_index = imgui.combo("##preset", self.preset_index, names)
            imgui.pop_item_width()
            imgui.same_line()
            if imgui.button("Load##preset"):
                app.load_preset(names[self.preset_index])
        imgui.push_item_width(-80)
        _, self.open_path = imgui.input_text_with_hint("##open", "or a preset .toml file", self.open_path)
        imgui.pop_item_width()
        imgui.same_line()
        if imgui.button("Open##preset") and self.open_path.strip():
            app.load_preset(self.open_path.strip())
        if app.session.path is not None:
            imgui.text_wrapped(f"open: {display_path(app.session.path)} (watched; edits apply live)")
        if app.session.unknown:
            imgui.text_colored((1.0, 0.8, 0.3, 1.0), f"unknown keys ignored: {', '.join(app.session.unknown)}")

        imgui.spacing()
        imgui.push_item_width(-80)
        _, self.save_name = imgui.input_text_with_hint("##savename", "name or path.toml", self.save_name)
        _, self.save_description = imgui.input_text_with_hint("##savedesc", "one-line description", self.save_description)
        imgui.pop_item_width()
        imgui.same_line()
        if imgui.button("Save as") and self.save_name.strip():
            target = app.session.target(self.save_name.strip())
            if target.exists():
                self._pending_save = target
                imgui.open_popup("Overwrite preset?")
            else:
                self._save(target, overwrite=False)
        imgui.set_item_tooltip("Writes only the values that differ from the defaults (atomically).")
        if imgui.begin_popup_modal("Overwrite preset?", None, imgui.WindowFlags_.always_auto_resize)[0]:
            imgui.text(f"{display_path(self._pending_save)} exists. Replace it?")
            if imgui.button("Replace"):
                self._save(self._pending_save, overwrite=True)
                imgui.close_current_popup()
            imgui.same_line()
            if imgui.button("Cancel"):
                self._pending_save = None
                imgui.close_current_popup()
            imgui.end_popup()

    def _save(self, target: Path, overwrite: bool) -> None:
        try:
            self.app.save_preset(target, self.save_description, overwrite=overwrite)
        except PlaygroundError as exc:
            self.app.message(str(exc), "error")
        self._pending_save = None

    def _draw_screenshot(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        if not imgui.collapsing_header("Screenshot and clip"):
            return
        imgui.push_item_width(-110)
        _, self.screenshot_path = imgui.input_text_with_hint("##shot", "out/screenshot-<time>.png", self.screenshot_path)
        imgui.pop_item_width()
        imgui.same_line()
        _, self.screenshot_panel = imgui.checkbox("panel", self.screenshot_panel)
        if imgui.button("Save PNG (F12)"):
            app.screenshots.request(self.screenshot_path.strip() or None, panel=self.screenshot_panel)
        imgui.push_item_width(-110)
        _, self.clip_path = imgui.input_text_with_hint("##clip", "out/recordings/<time>.mp4", self.clip_path)
        imgui.pop_item_width()
        imgui.same_line()
        recording = app.recording
        if imgui.button("Stop (F9)" if recording.active else "Record (F9)"):
            recording.toggle(self.clip_path.strip() or None, panel=self.screenshot_panel)
        if recording.active:
            imgui.text(f"recording: {recording.frames} frames")

    def _draw_messages(self) -> None:
        from imgui_bundle import imgui

        colours = {"error": (1.0, 0.45, 0.4, 1.0), "warning": (1.0, 0.8, 0.3, 1.0), "info": (0.7, 0.9, 0.7, 1.0)}
        if self.app.messages:
            imgui.separator()
        for level, text, _ in list(self.app.messages)[-5:]:
            imgui.push_style_color(imgui.Col_.text, colours.get(level, colours["info"]))
            imgui.text_wrapped(text)
            imgui.pop_style_color()

    def _draw_cost(self) -> None:
        from imgui_bundle import imgui, implot

        app = self.app
        timings = app.history[-1][3] if app.history else {}
        gpu = app.history[-1][2] if app.history else 0.0
        cpu = app.history[-1][1] if app.history else 0.0
        imgui.text(f"CPU frame {cpu:.2f} ms   GPU {gpu:.2f} ms")
        if timings:
            imgui.text("  ".join(f"{k} {v:.2f}" for k, v in timings.items()))
        else:
            imgui.text_disabled("GPU timer queries off")
        if not app.history:
            return
        hist = np.asarray([(t, c, g) for t, c, g, _ in app.history], dtype=np.float64)
        xs = hist[:, 0] - hist[-1, 0]
        if implot.begin_plot("##cost", (-1, 170)):
            implot.setup_axes("seconds ago", "ms", 0, implot.AxisFlags_.auto_fit)
            implot.setup_axis_limits(implot.ImAxis_.x1, min(-10.0, float(xs[0])), 0.0, implot.Cond_.always)
            implot.plot_line("CPU frame", xs, np.ascontiguousarray(hist[:, 1]))
            implot.plot_line("GPU total", xs, np.ascontiguousarray(hist[:, 2]))
            for name in timings:
                ys = np.asarray([p.get(name, np.nan) for *_, p in app.history], dtype=np.float64)
                implot.plot_line(f"GPU {name}", xs, ys)
            implot.end_plot()

    def _draw_phase(self) -> None:
        from imgui_bundle import imgui, implot

        values = self.app.values
        key = tuple(values.get(k) for k in ("phase_function", "hg_g", "hg_back_g", "hg_back_weight",
                                            "draine_g", "draine_alpha", "droplet_diameter"))
        if key != self._phase_key:
            self._phase_key, self._phase = key, phase_curves(values)
        theta, curves = self._phase
        imgui.separator_text("Phase function p(theta) [1/sr]")
        if implot.begin_plot("##phase", (-1, 230)):
            implot.setup_axes("theta [deg]", "p", 0, 0)
            implot.setup_axis_scale(implot.ImAxis_.y1, implot.Scale_.log10)
            implot.setup_axis_limits(implot.ImAxis_.x1, 0.0, 180.0, implot.Cond_.always)
            implot.setup_axis_limits(implot.ImAxis_.y1, 1e-3, 1e3, implot.Cond_.once)
            for label, ys in curves.items():
                implot.plot_line(label, theta, np.ascontiguousarray(ys))
            implot.end_plot()


def overlay(lines: list[str], size: tuple[int, int], left: float = 0.0) -> None:
    """The error overlay: a red box along the bottom of the window with the error lines."""
    from imgui_bundle import imgui

    if not lines:
        return
    w, h = size
    imgui.set_next_window_pos((left + 8, h - 8), imgui.Cond_.always, (0.0, 1.0))
    imgui.set_next_window_size_constraints((min(300, w), 0), (max(300, w - left - 16), h * 0.6))
    imgui.push_style_color(imgui.Col_.window_bg, (0.35, 0.02, 0.02, 0.92))
    flags = (imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.always_auto_resize
             | imgui.WindowFlags_.no_focus_on_appearing | imgui.WindowFlags_.no_saved_settings)
    imgui.begin("Error: the last good frame keeps running###overlay", None, flags)
    for line in lines:
        if line.startswith("  "):
            imgui.text_colored((1.0, 0.9, 0.6, 1.0), line)
        else:
            imgui.text(line)
    imgui.end()
    imgui.pop_style_color()
