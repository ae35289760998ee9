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
each chapter shows the same picture however it was reached. :class:`TourController`
is the window's side (Page Down / Page Up, the caption panel, the animation key);
:func:`render_chapters` writes each chapter's picture headless through the same
:class:`~playground.pipeline.Renderer`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from . import TOURS_ROOT, presets, schema
from .errors import PlaygroundError
from .shaders import display_path

if TYPE_CHECKING:  # pragma: no cover
    from .window import App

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
    from .gl import headless_context
    from .pipeline import Renderer, save_png
    from .still import render_still

    out_dir = Path(out_dir)
    written = []
    with headless_context(backend) as ctx:
        renderer = Renderer(ctx)
        for chapter in chapters:
            render_still(renderer, chapter.values, size)  # as 'playground render' renders a still
            written.append(save_png(renderer.read(), out_dir / f"{chapter.file_stem}.png"))
        renderer.release()
    return written


class TourController:
    """The tour in the live window: which chapter is shown, its animation and its panel.

    Moving to a chapter applies all its values (and time 0) through the app's
    checked setter; after that every slider stays live until the next move.
    """

    def __init__(self, app: "App", chapters: list[Chapter]) -> None:
        if not chapters:
            raise PlaygroundError("a tour needs at least one chapter")
        self.app = app
        self.chapters = chapters
        self.index = 0
        #: seconds into the running animation (None: none runs)
        self.elapsed: float | None = None
        self.rect: tuple[float, float, float, float] | None = None  # the panel's (x, y, w, h) after a frame
        #: each button's (x, y, w, h) after a frame, by label ("previous", "next", "animate", "restore")
        self.buttons: dict[str, tuple[float, float, float, float]] = {}
        self._bind_keys()
        self.go(0)

    def _bind_keys(self) -> None:
        """Page Down / Page Up (what a presenter's clicker sends) move between chapters; P plays the
        animation (A is taken: it flies left)."""
        import glfw

        controls = self.app.controls
        controls.bind(glfw.KEY_PAGE_DOWN, self.next)
        controls.bind(glfw.KEY_PAGE_UP, self.previous)
        controls.bind(glfw.KEY_P, self.play)

    @property
    def chapter(self) -> Chapter:
        return self.chapters[self.index]

    def go(self, index: int) -> None:
        """Show chapter ``index`` (0-based, clamped to the tour)."""
        self.index = min(max(index, 0), len(self.chapters) - 1)
        self.elapsed = None
        chapter = self.chapter
        self.app.set_params(chapter.values, display_path(chapter.path))
        self.app.time = 0.0
        self.app.set_title(f"tour {chapter.number}/{len(self.chapters)}: {chapter.title}")

    def next(self) -> None:
        self.go(self.index + 1)

    def previous(self) -> None:
        self.go(self.index - 1)

    def play(self) -> None:
        """Start (or restart) the chapter's animation; a chapter without one says so."""
        if self.chapter.animation is None:
            self.app.message(f"chapter {self.chapter.number} has no animation")
            return
        self.elapsed = 0.0
        self.advance(0.0)

    def advance(self, dt: float) -> None:
        """Move the running animation on by ``dt`` seconds (called once per frame)."""
        anim = self.chapter.animation
        if self.elapsed is None or anim is None:
            return
        self.elapsed += dt
        self.app.set_param(anim.name, anim.value_at(self.elapsed))
        if self.elapsed >= anim.seconds:
            self.elapsed = None

    def _button(self, label: str, key: str, tooltip: str) -> bool:
        from imgui_bundle import imgui

        clicked = imgui.button(label)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.buttons[key] = (lo.x, lo.y, hi.x - lo.x, hi.y - lo.y)
        imgui.set_item_tooltip(tooltip)
        return clicked

    def draw(self) -> None:
        """The chapter's panel: number, title, caption, equation, source and the buttons."""
        from imgui_bundle import imgui

        chapter, n = self.chapter, len(self.chapters)
        w, h = self.app.window_size()
        imgui.set_next_window_pos((w / 2, h - 8), imgui.Cond_.first_use_ever, (0.5, 1.0))
        imgui.set_next_window_size((min(620, w - 16), 0), imgui.Cond_.first_use_ever)
        imgui.set_next_window_bg_alpha(0.85)
        if imgui.begin(f"Tour: chapter {chapter.number} of {n}###tour")[0]:
            imgui.text(chapter.title)
            imgui.separator()
            imgui.text_wrapped(chapter.caption)
            if chapter.equation:
                for line in chapter.equation.splitlines():
                    imgui.text_colored((0.75, 0.9, 1.0, 1.0), f"  {line}")
            imgui.text_disabled(chapter.source)
            self.buttons.clear()
            imgui.begin_disabled(self.index == 0)
            if self._button("< Previous", "previous", "The previous chapter (Page Up)."):
                self.previous()
            imgui.end_disabled()
            imgui.same_line()
            imgui.begin_disabled(self.index == n - 1)
            if self._button("Next >", "next", "The next chapter (Page Down)."):
                self.next()
            imgui.end_disabled()
            anim = chapter.animation
            if anim is not None:  # on a row of its own, so that the buttons fit a small window
                if self._button(f"Animate {anim.name} (P)", "animate",
                                f"{anim.name} from {anim.start:g} to {anim.end:g} in {anim.seconds:g} s."):
                    self.play()
                imgui.same_line()
            if self._button("Restore", "restore", "This chapter's values again (after playing with the sliders)."):
                self.go(self.index)
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        self.rect = (pos.x, pos.y, size.x, size.y)
        imgui.end()
