"""The live window's ground-truth readout: which image the frame shows (``render_mode``), the truth's
sample count, what restarts it, and the difference view's scale. Kept apart from :mod:`playground.window.app`
and :mod:`playground.window.panel`.

The readout is drawn after the frame is rendered (:meth:`TruthReadout.draw`), so that the count it
shows is the count of the image on the screen: the panel itself is built before the frame, since its
sliders must apply to it.
"""

from __future__ import annotations


from .. import schema
from ..render.path_tracer import traces
from .host import WindowHost



def readout(app: WindowHost) -> list[str]:
    """The readout's lines for the app's values and its renderer's truth (empty: the mode traces nothing)."""
    values = app.values
    if not traces(values):
        return []
    n = app.renderer.pass_named("truth").samples
    lines = [f"truth: {n} sample{'' if n == 1 else 's'} per pixel",
             "any change of what it traces (a slider, the camera) restarts it; exposure and tone mapping keep it"]
    if app.playing and values["wind_speed"] > 0.0:
        lines.append("the clock plays with wind, so the clouds move and the truth restarts every frame: "
                     "pause (Space) to let it refine")
    mode = values["render_mode"]
    if mode == "split":
        lines.append("left: real-time, right: truth")
    elif mode == "difference":
        scale = values["truth_difference_scale"]
        lines.append(f"truth minus real-time luminance: full colour at +-{scale:.3g} "
                     "(red: the truth brighter, blue: darker, black: equal)")
    return lines


class TruthReadout:
    """A small window at the bottom right with the render modes and :func:`readout`'s lines, shown while
    the render mode traces; its rectangle goes to ``app.panel.rects["truth"]``."""

    def __init__(self, app: WindowHost) -> None:
        self.app = app

    def draw(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        lines = readout(app)
        if not lines:
            return
        w, h = app.window_size()
        imgui.set_next_window_pos((w - 8, h - 8), imgui.Cond_.always, (1.0, 1.0))
        imgui.set_next_window_size_constraints((min(220, w), 0), (max(220, 0.5 * w), h * 0.5))
        imgui.set_next_window_bg_alpha(0.82)
        flags = imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_focus_on_appearing
        if imgui.begin("Ground truth###truth", None, flags)[0]:
            self._draw_modes()
            for line in lines:
                imgui.text_wrapped(line)
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        app.panel.rects["truth"] = (pos.x, pos.y, size.x, size.y)
        imgui.end()

    def _draw_modes(self) -> None:
        from imgui_bundle import imgui

        app = self.app
        mode = schema.BY_NAME["render_mode"]
        for i, choice in enumerate(mode.choices):
            if i:
                imgui.same_line()
            if imgui.radio_button(f"{choice}##render_mode", app.values["render_mode"] == choice):
                app.set_param("render_mode", choice)
            imgui.set_item_tooltip(mode.full_doc)
        if app.values["render_mode"] == "difference":
            app.panel.draw_param(schema.BY_NAME["truth_difference_scale"])  # the panel's own widget for it
