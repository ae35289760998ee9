"""The guided tour in the live window: which chapter is shown, its animation, its panel and its keys.

The chapters themselves (reading, checking, rendering them headless) are :mod:`playground.teach.tour`.
"""

from __future__ import annotations

from ..errors import PlaygroundError
from ..files import display_path
from ..teach.tour import Chapter
from .host import WindowHost


class TourController:
    """The tour in the live window: which chapter is shown, its animation and its panel.

    Moving to a chapter applies all its values (and time 0) through the app's
    checked setter; after that every slider stays live until the next move.
    """

    def __init__(self, app: WindowHost, chapters: list[Chapter]) -> None:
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
