"""The window's weather section: what the air gives the layer, the clock, and (see :class:`Painter`) painting
coverage and type onto the map. Kept apart from :mod:`playground.window` and :mod:`playground.ui`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping

from . import air, clock

if TYPE_CHECKING:  # pragma: no cover
    from .window import App


def summary(values: Mapping[str, Any], time: float) -> list[str]:
    """The panel's lines under the weather group: the clock and the layer the air gives."""
    hour = clock.hour_of_day(values, time)
    lines = [f"clock {int(hour):02d}:{int(hour * 60) % 60:02d}"]
    base, top = air.layer(values)
    use = "used" if values["layer_from_air"] else "not used: layer_from_air is off"
    lines.append(f"from the air: base {base:.0f} m (LCL), top {top:.0f} m ({use})")
    return lines


def draw_summary(app: "App") -> None:
    from imgui_bundle import imgui

    for line in summary(app.values, app.time):
        imgui.text_disabled(line)
