"""The window's right-hand panel: the CPU frame time and each pass's GPU time, and the current phase
function beside Henyey-Greenstein and Draine on a log axis."""

from __future__ import annotations

import numpy as np

from ..phase import phase_curves
from .host import WindowHost


#: Most points a line of the cost plot draws: the history's frames go into this many buckets of consecutive
#: frames, each drawn as its slowest, so that a spike still shows. The plot is about 360 pixels wide. With the
#: history full (600 frames, a dozen lines), ImGui's draw in a moving window at 1280x720 took 8.7 ms, and
#: 7.8 ms with the buckets (llvmpipe, one run each).
PLOT_POINTS = 120


def bucketed(xs: np.ndarray, ys: np.ndarray, n: int = PLOT_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """(xs, ys) in at most ``n`` buckets of consecutive points: each bucket's last x and its largest y (NaN
    where all of its ys are)."""
    if len(xs) <= n:
        return xs, ys
    edges = np.linspace(0, len(xs), n + 1).astype(int)
    return xs[edges[1:] - 1], np.fmax.reduceat(ys, edges[:-1])


class Plots:
    """The cost and phase-function window."""

    def __init__(self, app: WindowHost) -> None:
        self.app = app
        self._phase_key: tuple | None = None
        self._phase: tuple | None = None

    def draw(self, size: tuple[int, int]) -> tuple[float, float, float, float]:
        """Build the window for a window of ``size``; returns its (x, y, w, h) in pixels."""
        from imgui_bundle import imgui

        w, h = size
        cond = imgui.Cond_.first_use_ever
        imgui.set_next_window_pos((w - 8, 8), cond, (1.0, 0.0))
        imgui.set_next_window_size((min(380, max(160, 0.4 * w - 16)), min(500, max(100, h - 16))), cond)
        imgui.set_next_window_collapsed(w < 900, cond)  # small windows: the clouds first
        imgui.set_next_window_bg_alpha(0.82)
        if imgui.begin("Cost and phase function")[0]:
            self._draw_cost()
            self._draw_phase()
        pos, extent = imgui.get_window_pos(), imgui.get_window_size()
        imgui.end()
        return (pos.x, pos.y, extent.x, extent.y)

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
            implot.plot_line("CPU frame", *bucketed(xs, np.ascontiguousarray(hist[:, 1])))
            implot.plot_line("GPU total", *bucketed(xs, np.ascontiguousarray(hist[:, 2])))
            for name in timings:
                ys = np.asarray([p.get(name, np.nan) for *_, p in app.history], dtype=np.float64)
                implot.plot_line(f"GPU {name}", *bucketed(xs, ys))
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


