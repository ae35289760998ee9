"""Sliders for a scene, generated from the schema (ipywidgets, the ``notebook`` extra).

Each parameter gets the widget its type asks for (a slider with the schema's range, logarithmic where the
schema says so, a checkbox, a drop-down, one slider per component of a vector), its doc, range and default
as the tooltip, in the groups and order of the window's panel (:func:`playground.schema.docs.grouped`).

Dragging stays fluid on a CPU server: a change renders a preview at a fraction of the size at once (shown
stretched to the full size), and the full picture once no change has come for ``rest_s`` seconds. The wait
runs on the kernel's event loop (the thread that owns the GL context), or on a scheduler given for tests.
A value the schema refuses (a constraint between two sliders) shows its one line under the picture and
leaves the picture and the scene as they were. A front end snaps each float to its slider's step when it
draws it and sends that back: a change within half a step of the scene's value is taken for that echo, so
a chapter's picture stays the one its exact values make.
"""

from __future__ import annotations

import asyncio
import base64
import math
from typing import Any, Callable, Protocol, Sequence

from .. import schema
from ..errors import PlaygroundError
from ..files import png_bytes
from ..schema.docs import grouped, tooltip
from .sizes import scaled


class Handle(Protocol):
    def cancel(self) -> None: ...


#: ``schedule(delay_s, callback) -> handle``: how the full picture waits for the sliders to rest
Scheduler = Callable[[float, Callable[[], None]], Handle]


class _Now:
    """Where no event loop runs (a plain script): the callback at once."""

    def __init__(self, callback: Callable[[], None]) -> None:
        callback()

    def cancel(self) -> None:
        pass


def event_loop_scheduler(delay_s: float, callback: Callable[[], None]) -> Handle:
    """``callback`` after ``delay_s`` on the running event loop of this thread (the kernel's), else at once."""
    try:
        loop = asyncio.get_running_loop()
    except RuntimeError:
        return _Now(callback)
    return loop.call_later(delay_s, callback)


def _selected(names: str | Sequence[str] | None) -> list[schema.Param]:
    if names is None:
        return list(schema.PARAMS)
    if isinstance(names, str):
        if names in schema.GROUPS:
            return [p for p in schema.PARAMS if p.group == names]
        if names not in schema.BY_NAME:
            raise PlaygroundError(f"sliders: {schema.clip(names)!r} is neither a group ({', '.join(schema.GROUPS)}) "
                                  "nor a parameter ('playground params' lists them)")
        names = [names]
    return [schema.lookup(n, "sliders") for n in names]


def _widget(p: schema.Param, value: Any):
    """The ipywidget of one parameter (a box of one per component for a vector)."""
    import ipywidgets as w

    tip = tooltip(p)
    style = {"description_width": "initial"}
    layout = w.Layout(width="auto")
    if p.type == "bool":
        return w.Checkbox(value=bool(value), description=p.name, tooltip=tip, indent=False)
    if p.type == "choice":
        return w.Dropdown(options=list(p.choices), value=value, description=p.name, tooltip=tip, style=style)
    if p.type == "int":
        if p.min is None or p.max is None:
            return w.IntText(value=int(value), description=p.name, tooltip=tip, style=style)
        return w.IntSlider(value=int(value), min=int(p.min), max=int(p.max), description=p.name, tooltip=tip,
                           style=style, layout=layout, continuous_update=True)
    if p.size > 1:
        parts = [_number(p, f"{p.name}[{i}]", v, tip, style, layout) for i, v in enumerate(value)]
        return w.HBox(parts, tooltip=tip)
    return _number(p, p.name, value, tip, style, layout)


def _number(p: schema.Param, label: str, value: float, tip: str, style, layout):
    import ipywidgets as w

    if p.min is None or p.max is None:
        return w.FloatText(value=float(value), description=label, tooltip=tip, style=style)
    if p.log and p.min > 0:
        return w.FloatLogSlider(value=float(value), base=10, min=math.log10(p.min), max=math.log10(p.max),
                                step=0.01, description=label, tooltip=tip, style=style, layout=layout)
    step = (p.max - p.min) / 1000.0
    return w.FloatSlider(value=float(value), min=float(p.min), max=float(p.max), step=step, description=label,
                         tooltip=tip, style=style, layout=layout, readout_format=".4g")


def _read(p: schema.Param, widget) -> Any:
    if p.size > 1:
        return tuple(float(c.value) for c in widget.children)
    return widget.value


def _snapped(widget, value: float, held: float) -> bool:
    """Whether a float slider's ``value`` is only ``held`` rounded to the slider's step: a front end snaps a
    value it is given to the step when it draws the slider, and sends the snapped value back."""
    import ipywidgets as w

    if isinstance(widget, w.FloatLogSlider):
        if value <= 0 or held <= 0:
            return False
        return abs(math.log(value, widget.base) - math.log(held, widget.base)) <= 0.5001 * widget.step
    if isinstance(widget, w.FloatSlider) and widget.step:
        return abs(value - held) <= 0.5001 * widget.step
    return False


def _echo(p: schema.Param, widget, held: Any) -> bool:
    """Whether a change only echoes the value the scene holds (every component of a vector snapped)."""
    if p.size > 1:
        return all(_snapped(c, float(c.value), float(h)) for c, h in zip(widget.children, held))
    return p.type == "float" and _snapped(widget, float(widget.value), float(held))


def _make_box():
    import ipywidgets as w

    class Box(w.VBox):
        """The picture and the sliders; a saved notebook (or a viewer with no widgets) shows the picture."""

        png: bytes = b""

        def _repr_mimebundle_(self, **kwargs):
            bundle = super()._repr_mimebundle_(**kwargs)
            data = bundle[0] if isinstance(bundle, tuple) else bundle
            if data is not None and self.png:
                data["image/png"] = base64.b64encode(self.png).decode("ascii")
            return bundle

    return Box


class Sliders:
    """The widget box of a scene (``.box``), shown inline; ``.controls[name]`` is each parameter's widget.

    ``history`` lists the size of every picture shown, in order, for the tests and for a teacher's curiosity.
    """

    def __init__(self, scene, names: str | Sequence[str] | None = None, *, preview_scale: float = 0.25,
                 rest_s: float = 0.4, size: tuple[int, int] | None = None,
                 schedule: Scheduler = event_loop_scheduler) -> None:
        try:
            import ipywidgets as w
        except ImportError:
            raise PlaygroundError("sliders need ipywidgets (the 'notebook' extra): "
                                  "pip install 'cloud-playground[notebook]'") from None
        if not 0.0 < preview_scale <= 1.0:
            raise PlaygroundError(f"preview_scale={preview_scale!r}: expected above 0 and at most 1")
        if not 0.0 <= rest_s <= 60.0:
            raise PlaygroundError(f"rest_s={rest_s!r}: expected 0 to 60 seconds")
        self.scene, self.size = scene, size or scene.size
        self.preview_size = scaled(self.size, preview_scale)
        self.rest_s, self.schedule = rest_s, schedule
        self.history: list[tuple[int, int]] = []
        self._pending: Handle | None = None
        self.picture = w.Image(format="png", layout=w.Layout(width=f"{self.size[0]}px", height=f"{self.size[1]}px"))
        self.message = w.HTML()
        self.controls: dict[str, Any] = {}
        sections = []
        for group, members in grouped(params=_selected(names)):
            rows = []
            for p in members:
                widget = self.controls[p.name] = _widget(p, scene.values[p.name])
                for part in (widget.children if p.size > 1 else (widget,)):
                    part.observe(lambda change, p=p: self._changed(p), names="value")
                rows.append(widget)
            sections.append(w.VBox([w.HTML(f"<b>{group}</b>"), *rows]))
        self.box = _make_box()([self.picture, self.message, *sections])
        self._show(self.size)

    def _ipython_display_(self) -> None:
        from IPython.display import display

        display(self.box)

    def _repr_mimebundle_(self, **kwargs):
        return self.box._repr_mimebundle_(**kwargs)

    def _show(self, size: tuple[int, int]) -> None:
        png = png_bytes(self.scene.image(size))
        self.picture.value = png
        if size == self.size:
            self.box.png = png
        self.history.append(size)

    def _changed(self, p: schema.Param) -> None:
        widget = self.controls[p.name]
        if _echo(p, widget, self.scene.values[p.name]):
            return  # the front end drawing the slider, not a move: the scene keeps its exact value
        try:
            self.scene.set(**{p.name: _read(p, widget)})
        except PlaygroundError as exc:
            self.message.value = f'<span style="color:#b00">{exc}</span>'
            return
        self.message.value = ""
        self._show(self.preview_size)
        if self._pending is not None:
            self._pending.cancel()
        self._pending = self.schedule(self.rest_s, self._rested)

    def _rested(self) -> None:
        self._pending = None
        self._show(self.size)
