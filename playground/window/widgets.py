"""The panel's widgets, chosen from the schema: which widget a parameter gets, the search, the groups
and the tooltips. Pure functions: they need no window."""

from __future__ import annotations

import re
from typing import Iterable

from .. import schema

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
