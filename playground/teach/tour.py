"""The guided tour: the technique as chapters, one term at a time, in the talk's order.

A tour is a folder of chapter files (``tours/technique/`` by default), read in the
order of their names. A chapter is a preset (its ``[params]`` table, checked by
:mod:`playground.presets`, holds the values, the ``view`` and the camera) with a
title, a caption, its equation, the paper it comes from and, optionally, one
parameter to animate::

    title = "The coverage map"
    caption = "Where clouds may form ..."
    equation = "coverage(x, z) = saturate((n(x, z) - (1 - c)) / softness)"
    source = "Schneider 2017; docs/technique.md section 1.1"
    animate = { name = "coverage", from = 0.0, to = 1.0, seconds = 4 }

    [params]
    view = "coverage"

A chapter's values are the schema's defaults with its ``[params]`` over them, so
each chapter shows the same picture however it was reached. The window's side (Page Down /
Page Up, the caption panel, the animation key) is :class:`playground.window.tour.TourController`;
:func:`render_chapters` writes each chapter's picture headless through the same
:class:`~playground.render.renderer.Renderer`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .. import TOURS_ROOT
from .. import presets, schema
from ..errors import PlaygroundError
from ..files import display_path


DEFAULT_TOUR = TOURS_ROOT / "technique"
#: the keys a chapter file may hold, and whether each must be there
_KEYS = {"title": True, "caption": True, "equation": False, "source": True, "animate": False, "params": True}
_TEXT_KEYS = ("title", "caption", "equation", "source")
#: the longest animation, in seconds (a longer one is a typo for a shorter one)
MAX_SECONDS = 600.0


@dataclass(frozen=True)
class Animation:
    """One parameter swept linearly from ``start`` to ``end`` over ``seconds``."""

    name: str
    start: float
    end: float
    seconds: float

    def value_at(self, elapsed: float) -> float | int:
        """The parameter's value ``elapsed`` seconds into the sweep (held at ``end`` afterwards)."""
        f = min(max(elapsed / self.seconds, 0.0), 1.0)
        value = self.start + (self.end - self.start) * f
        return round(value) if schema.BY_NAME[self.name].type == "int" else value


@dataclass(frozen=True)
class Chapter:
    path: Path
    number: int
    title: str
    caption: str
    equation: str
    source: str
    #: only the values the chapter sets (checked against the schema)
    params: dict[str, Any]
    animation: Animation | None = None

    @property
    def slug(self) -> str:
        """The file's name without its ordering number: ``03-height-gradients`` -> ``height-gradients``."""
        return re.sub(r"^\d+[-_ ]*", "", self.path.stem) or self.path.stem

    @property
    def file_stem(self) -> str:
        """The name of the chapter's picture: its number and slug."""
        return f"{self.number:02d}-{self.slug}"

    @property
    def values(self) -> dict[str, Any]:
        """Every parameter's value in this chapter: the defaults, then the chapter's own."""
        return {**schema.defaults(), **self.params}


def _animation(raw: Any, where: str) -> Animation:
    """The ``animate`` table, checked: a number parameter, its two ends in range, a positive duration."""
    at = f"{where}: animate"
    if not isinstance(raw, dict):
        raise PlaygroundError(f"{at} must be a table, e.g. {{name = \"coverage\", from = 0.0, to = 1.0, seconds = 4}}")
    extra = sorted(set(raw) - {"name", "from", "to", "seconds"})
    if extra:
        raise PlaygroundError(f"{at}: unknown key {schema.clip(str(extra[0]))!r}; it has name, from, to and seconds")
    for key in ("name", "from", "to", "seconds"):
        if key not in raw:
            raise PlaygroundError(f"{at}: missing key {key!r}")
    if not isinstance(raw["name"], str):
        raise PlaygroundError(f"{at}.name must be a parameter's name")
    param = schema.lookup(raw["name"], f"{at}.name")
    if param.type not in ("float", "int"):
        raise PlaygroundError(f"{at}.name={param.name}: only a float or int parameter can be animated (it is {param.type})")
    start = param.coerce(raw["from"], f"{at}.from")
    end = param.coerce(raw["to"], f"{at}.to")
    seconds = raw["seconds"]
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or not 0.0 < seconds <= MAX_SECONDS:
        raise PlaygroundError(f"{at}.seconds={schema.clip(str(seconds))}: expected a number of seconds, above 0 "
                              f"and at most {MAX_SECONDS:g}")
    return Animation(param.name, float(start), float(end), float(seconds))


def read_chapter(path: Path, number: int) -> Chapter:
    """Parse and check one chapter file; a fault is one line naming the file and the key."""
    where = display_path(path)
    data = presets.read_table(path, "chapter", "a title, a caption, a source and a [params] table")
    extra = sorted(set(data) - set(_KEYS))
    if extra:
        raise PlaygroundError(f"{where}: unknown key {schema.clip(str(extra[0]))!r}; a chapter has "
                              f"{', '.join(k for k in _KEYS if k != 'params')} and a [params] table")
    missing = [k for k, required in _KEYS.items() if required and k not in data]
    if missing:
        raise PlaygroundError(f"{where}: missing key {missing[0]!r}")
    for key in _TEXT_KEYS:
        if key in data and not (isinstance(data[key], str) and data[key].strip()):
            raise PlaygroundError(f"{where}: {key} must be a non-empty string")
    params, _ = presets.check_params(data["params"], where, strict=True)
    animation = _animation(data["animate"], where) if "animate" in data else None
    text = {k: " ".join(data.get(k, "").split()) if k != "equation" else data.get(k, "").strip() for k in _TEXT_KEYS}
    return Chapter(path, number, params=params, animation=animation, **text)


def load(folder: str | Path = DEFAULT_TOUR) -> list[Chapter]:
    """A tour's chapters, numbered from 1 in the order of their file names."""
    folder = Path(folder)
    if not folder.is_dir():
        raise PlaygroundError(f"{display_path(folder)}: no such tour folder (a tour is a folder of chapter .toml files)")
    files = sorted(folder.glob("*.toml"))
    if not files:
        raise PlaygroundError(f"{display_path(folder)}: no chapter files (*.toml) in the tour folder")
    return [read_chapter(path, i) for i, path in enumerate(files, start=1)]


def render_chapters(chapters: list[Chapter], out_dir: str | Path, size: tuple[int, int],
                    backend: str = "egl") -> list[Path]:
    """Each chapter's converged picture as ``out_dir/NN-slug.png``, headless, through one renderer."""
    from ..gpu.context import headless_context
    from ..render.renderer import Renderer
    from ..files import save_png
    from ..render.still import render_still

    out_dir = Path(out_dir)
    written = []
    with headless_context(backend) as ctx:
        renderer = Renderer(ctx)
        for chapter in chapters:
            render_still(renderer, chapter.values, size)  # as 'playground render' renders a still
            written.append(save_png(renderer.read(), out_dir / f"{chapter.file_stem}.png"))
        renderer.release()
    return written
