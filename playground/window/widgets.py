"""The panel's widgets, chosen from the schema: which widget a parameter gets. The search, the groups
and the tooltips are the schema's (:mod:`playground.schema.docs`), shared with the notebook's sliders.
Pure functions: they need no window."""

from __future__ import annotations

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
