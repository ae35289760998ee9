"""The window's Dear ImGui panel, generated from the schema.

Nothing here lists parameters: every widget comes from :data:`schema.PARAMS`,
grouped as :data:`schema.GROUPS` orders them, with the widget chosen by the
parameter's type (:func:`~playground.window.widgets.widget_kind`), its doc as the
tooltip and a reset button per parameter and per group. Every change goes through
the app's ``set_param``, the one setter the tests call too. The cost and phase plots
beside it are :mod:`playground.window.plots`.
"""

from __future__ import annotations

from pathlib import Path

from .. import presets, schema
from ..errors import PlaygroundError
from ..files import display_path
from ..schema import tidy
from .host import WindowHost
from .painter import draw_summary
from .plots import Plots
from ..schema.docs import grouped, tooltip
from .widgets import widget_kind


class Panel:
    """The ImGui windows over the clouds: parameters, presets and screenshot on the left; cost and
    phase-function plots on the right. ``rects`` holds each window's (x, y, w, h) in pixels after a
    frame, and ``item_rects`` each parameter widget's, for tests and for the screenshot."""

    WIDTH = 390

    def __init__(self, app: WindowHost) -> None:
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
        self.plots = Plots(app)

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

        self.rects["cost"] = self.plots.draw((w, h))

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
                draw_summary(app)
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
