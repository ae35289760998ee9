"""The parameter table: ``playground params`` and docs/params.md."""

from __future__ import annotations

from .catalog import PARAMS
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
