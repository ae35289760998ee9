"""``playground tour --notebook FILE``: the tour as a Jupyter notebook (nbformat 4.5, written as plain JSON).

For each chapter a markdown cell (its title, caption, equation and source) and a code cell that builds the
chapter's :class:`playground.notebook.Scene` from the schema's defaults and the chapter's values, as
``playground tour --render`` does, and shows it with sliders for what the chapter is about: its animated
parameter and the values it sets. The first code cell (tagged ``parameters``) holds the pictures' size.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Sequence

from .. import schema
from ..files import atomic_write
from .tour import Chapter

#: values a chapter sets that get no slider: the view it shows and where the camera stands
_NO_SLIDER = ("view", "camera_position", "camera_target")


def _lines(text: str) -> list[str]:
    lines = text.split("\n")
    return [line + "\n" for line in lines[:-1]] + [lines[-1]]


def _cell(kind: str, cell_id: str, text: str, tags: Sequence[str] = ()) -> dict[str, Any]:
    cell: dict[str, Any] = {"cell_type": kind, "id": cell_id, "metadata": {"tags": list(tags)} if tags else {},
                            "source": _lines(text)}
    if kind == "code":
        cell.update(execution_count=None, outputs=[])
    return cell


def _literal(value: Any) -> str:
    if isinstance(value, float):
        return repr(schema.tidy(value))
    if isinstance(value, tuple):
        return "(" + ", ".join(_literal(v) for v in value) + ")"
    return repr(value)


def slider_names(chapter: Chapter) -> list[str]:
    """The parameters a chapter's cell gets sliders for: the animated one first, then those it sets."""
    names = [chapter.animation.name] if chapter.animation else []
    names += [n for n in chapter.params if n not in _NO_SLIDER and n not in names]
    return names


def chapter_code(chapter: Chapter) -> str:
    args = "".join(f", {name}={_literal(value)}" for name, value in chapter.params.items())
    lines = [f"# {chapter.number}. {chapter.title}", f"scene = Scene.from_defaults(SIZE{args})"]
    names = slider_names(chapter)
    lines.append(f"scene.sliders({names!r})" if names else "scene")
    return "\n".join(lines)


def chapter_text(chapter: Chapter) -> str:
    parts = [f"## {chapter.number}. {chapter.title}", "", chapter.caption]
    if chapter.equation:
        parts += ["", "```text", chapter.equation, "```"]
    parts += ["", f"*Source: {chapter.source}*"]
    return "\n".join(parts)


def notebook(chapters: Sequence[Chapter], size: tuple[int, int]) -> dict[str, Any]:
    """The notebook of a tour as a JSON-ready dict."""
    cells = [
        _cell("markdown", "tour", "# The technique, term by term\n\n"
              "One chapter a term of the technique, in the talk's order: each cell renders its chapter headless "
              "(EGL, no display needed) and shows it with sliders for what the chapter is about. Drag one: a "
              "preview at a quarter of the size follows at once, the full picture when the slider rests. "
              "Written by `playground tour --notebook`; the window's tour is `playground tour`."),
        _cell("code", "parameters", f"SIZE = {tuple(size)!r}  # each picture's width and height", ["parameters"]),
        _cell("code", "imports", "from playground.notebook import Scene"),
    ]
    for chapter in chapters:
        stem = chapter.file_stem
        cells.append(_cell("markdown", f"{stem}-text", chapter_text(chapter)))
        cells.append(_cell("code", f"{stem}-scene", chapter_code(chapter), ["picture"]))
    return {"cells": cells,
            "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
                         "language_info": {"name": "python"}},
            "nbformat": 4, "nbformat_minor": 5}


def write_notebook(chapters: Sequence[Chapter], path: str | Path, size: tuple[int, int]) -> Path:
    """The tour's notebook, written atomically to ``path``."""
    text = json.dumps(notebook(chapters, size), indent=1, ensure_ascii=False) + "\n"
    return atomic_write(Path(path), text.encode("utf-8"), what=f"--notebook {path}")
