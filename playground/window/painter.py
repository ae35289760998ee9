"""The window's weather section: what the air gives the layer, the clock, and (:class:`Painter`) painting
coverage and type onto the map with the mouse. Kept apart from :mod:`playground.window.app` and :mod:`playground.window.panel`."""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ..world import air, clock, paint
from .host import WindowHost



def summary(values: Mapping[str, Any], time: float) -> list[str]:
    """The panel's lines under the weather group: the clock and the layer the air gives."""
    hour = clock.hour_of_day(values, time)
    lines = [f"clock {int(hour):02d}:{int(hour * 60) % 60:02d}"]
    base, top = air.layer(values)
    use = "used" if values["layer_from_air"] else "not used: layer_from_air is off"
    lines.append(f"from the air: base {base:.0f} m (LCL), top {top:.0f} m ({use})")
    return lines


def draw_summary(app: WindowHost) -> None:
    from imgui_bundle import imgui

    for line in summary(app.values, app.time):
        imgui.text_disabled(line)


class Painter:
    """Painting coverage and type onto the weather map with the mouse, over either weather mode.

    While :attr:`active`, a left drag raises the chosen channel under the brush and a right drag lowers it;
    the camera's drags wait until painting is off. Each stroke changes a texel once, by ``strength``, however
    often the brush passes over it and however long the button is held (the stroke's texels are kept and
    applied to the layer as it was when the stroke began), so the result does not depend on the frame rate.

    The pointer goes to the map as the cloud model reads it: in the top-down map views (``coverage``,
    ``type``) the world point under it is the view's own (``mapPosition``); in every other view the view
    ray's first crossing of the layer's base (the sphere at ``cloud_bottom``, or the base from the air),
    where the clouds the map makes begin. That world point is then looked up as ``weatherAt`` does, wind
    offset included in ``weather = noise`` (:func:`playground.world.paint.map_texel`).
    """

    MAP_VIEWS = ("coverage", "type")

    def __init__(self, app: WindowHost) -> None:
        self.app = app
        self.active = False
        self.channel = "coverage"
        self.radius = 6.0     # texels of the map
        self.strength = 0.5   # of the channel's full range, per stroke
        #: the painted layer (playground/world/paint.py); None: nothing painted
        self.layer = None
        self._stroke: tuple | None = None  # (layer when it began, erase, texels so far, last texel or None)

    def set_layer(self, layer) -> None:
        """Show ``layer`` (None: nothing painted) on the map; what a loaded preset brings."""
        self.layer = None if layer is None else layer.copy()
        self._stroke = None
        self.app.renderer.set_paint(self.layer)

    def texel_under(self, x: float, y: float) -> tuple[float, float] | None:
        """The map's texel under window point (x, y), or None where the pointer is not over the layer."""
        values = self.app.values
        if values["view"] in self.MAP_VIEWS:
            xz = self.app.camera.map_point(x, y)
        else:
            point = self.app.camera.altitude_point(x, y, air.resolve(values)["cloud_bottom"])
            if point is None:
                return None
            xz = (point[0], point[2])
        return paint.map_texel(values, self.app.time, xz, values["weather_size"])

    def handle(self, x: float, y: float, left: bool, right: bool, captured: bool) -> None:
        """One frame of the mouse: a press away from the panel (``captured``: imgui wants the mouse) starts a
        stroke, a held button continues it to the pointer, a release ends it."""
        if not (left or right):
            self._stroke = None
            return
        if self._stroke is None:
            if captured:
                return
            size = self.app.values["weather_size"]
            base = paint.neutral(size) if self.layer is None else paint.resized(self.layer, size)
            self._stroke = (base, right and not left, np.zeros(base.shape[:2], bool), None)
        base, erase, mask, last = self._stroke
        texel = self.texel_under(x, y)
        if texel is None:
            self._stroke = (base, erase, mask, None)
            return
        mask = mask | paint.segment_mask(base.shape[0], last if last is not None else texel, texel, self.radius)
        self._stroke = (base, erase, mask, texel)
        self.layer = paint.apply(base, self.channel, mask, self.strength, erase)
        self.app.renderer.set_paint(self.layer)

    def draw(self) -> None:
        """The panel's painting controls."""
        from imgui_bundle import imgui

        if not imgui.collapsing_header("Paint the map"):
            return
        _, self.active = imgui.checkbox("paint with the mouse", self.active)
        imgui.set_item_tooltip("Left drag adds, right drag erases (the camera's drags wait until this is off). "
                               "Over the map views the map under the pointer, otherwise the cloud base under it.")
        for i, name in enumerate(paint.CHANNELS):
            if i:
                imgui.same_line()
            if imgui.radio_button(f"{name}##paint", self.channel == name):
                self.channel = name
        _, self.radius = imgui.slider_float("brush radius##paint", self.radius, 0.5, 64.0, "%.1f texels",
                                            imgui.SliderFlags_.logarithmic)
        metres = self.radius * self.app.values["coverage_scale"] / self.app.values["weather_size"]
        imgui.set_item_tooltip(f"{metres:.0f} m at this coverage_scale and weather_size")
        _, self.strength = imgui.slider_float("strength##paint", self.strength, 0.01, 1.0, "%.2f")
        imgui.set_item_tooltip("How far one stroke moves the channel, of its full range.")
        imgui.begin_disabled(self.layer is None)
        if imgui.small_button("clear the painting"):
            self.set_layer(None)
        imgui.end_disabled()
