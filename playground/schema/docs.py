"""What the schema says of its parameters to a reader: the parameter table (``playground params`` and
docs/params.md), the groups in the panel's order with the search, and a parameter's tooltip (the window's
panel and the notebook's sliders)."""

from __future__ import annotations

import re
from typing import Iterable

from .catalog import GROUPS, PARAMS
from .param import Param
from .param import _show


def table(markdown: bool = False) -> str:
    """Every parameter: name, type, default, range, kind, group and doc."""
    rows = [("name", "type", "default", "range", "kind", "group", "doc")]
    for p in PARAMS:
        unit = f" {p.unit}" if p.unit else ""
        rows.append((p.name, p.type, _show(p.default), p.range_text() + (unit if p.min is not None else ""),
                     p.kind, p.group, p.full_doc))
    if markdown:
        out = ["| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
        out += ["| " + " | ".join(f"`{c}`" if i == 0 else c.replace("|", "\\|") for i, c in enumerate(r)) + " |" for r in rows[1:]]
        return "\n".join(out) + "\n"
    widths = [max(len(r[i]) for r in rows) for i in range(6)]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r[:6], widths)) + "  " + r[6] for r in rows) + "\n"


def matches(p: Param, query: str) -> bool:
    """Whether a parameter's name matches the search box: every word of the query is in the name."""
    words = [w for w in re.split(r"[\s_]+", query.lower()) if w]
    return all(w in p.name.lower() for w in words)


def grouped(query: str = "", params: Iterable[Param] | None = None) -> list[tuple[str, list[Param]]]:
    """(group, parameters) in the schema's group order, filtered by ``query``; empty groups left out.

    A group that a new parameter brings and :data:`GROUPS` does not list
    yet comes after the known ones, so that nothing is ever hidden.
    """
    params = list(PARAMS if params is None else params)
    order = list(GROUPS) + [g for g in dict.fromkeys(p.group for p in params) if g not in GROUPS]
    out = []
    for group in order:
        members = [p for p in params if p.group == group and matches(p, query)]
        if members:
            out.append((group, members))
    return out


def tooltip(p: Param) -> str:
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
