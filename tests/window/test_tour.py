"""The guided tour in the live window (playground/window/tour.py): Page Down / Page Up and the buttons
walk the chapters, each frame renders the chapter's values read from its file with tomllib, and a
chapter's animation sweeps its parameter."""

from __future__ import annotations

import numpy as np
import pytest

from playground import cli, schema
from playground.teach import tour

from helpers.tour import expected_values, same_values, tiny_tour




# -- the window -----------------------------------------------------------------------------------

def press_keys(monkeypatch, held: set):
    """GLFW's key state as the test holds it (Xvfb has nobody to press keys)."""
    import glfw

    import playground.window.app as window

    monkeypatch.setattr(window.glfw, "get_key", lambda win, k: glfw.PRESS if k in held else glfw.RELEASE)


@pytest.mark.window
def test_playground_tour_opens_at_chapter_1_and_page_down_reaches_the_last_with_each_chapters_values(
        make_app, monkeypatch):
    """``playground tour`` through the CLI: Page Down on every other frame walks the technique tour to its end,
    and each frame renders exactly the chapter's values from its file."""
    import glfw

    import playground.window.app as window

    chapters = tour.load()
    n = len(chapters)
    held: set = set()
    press_keys(monkeypatch, held)
    seen = []  # (chapter index, the values the frame rendered, its uniforms)
    titles = []
    opened = []
    real_init, real_step = window.App.__init__, window.App.step

    def init(self, **kwargs):
        # adaptive=False: the frame budget renders a changed view coarser for a moment (tests/window/test_budget.py);
        # here every frame must show the chapter's values as the file gives them.
        real_init(self, **{**kwargs, "vsync": False, "playing": False, "adaptive": False})
        opened.append(self)

    def step(self):
        held.clear()
        if len(seen) % 2 == 1:  # odd steps: Page Down goes down (even steps: it is up again)
            held.add(glfw.KEY_PAGE_DOWN)
        drawn = real_step(self)
        seen.append((self.tour.index, self.renderer.last_values, self.renderer.bindings()[0]))
        titles.append(glfw.get_window_title(self.window))
        return drawn

    monkeypatch.setattr(window.App, "__init__", init)
    monkeypatch.setattr(window.App, "step", step)
    frames = 2 * n + 2  # two more presses past the last chapter
    monkeypatch.setattr(window.App, "should_close", property(lambda self: len(seen) >= frames))
    assert cli.main(["tour", "--size", "64x40"]) == 0
    (app,) = opened
    assert [index for index, _, _ in seen] == [min((f + 1) // 2, n - 1) for f in range(frames)]
    assert seen[0][0] == 0 and seen[-1][0] == n - 1
    for index, values, uniforms in seen:
        want = expected_values(chapters[index].path)
        # A planted bug (moving to a chapter without applying its values) failed here at chapter 1, whose view
        # 'coverage' the frame did not have ('final').
        assert same_values(values, want), chapters[index].path
        for p in schema.PARAMS:  # and the GPU saw them: every uniform parameter as the file gives it
            if p.kind == "uniform" and p.type != "choice":
                assert np.allclose(uniforms[p.glsl_name], want[p.name]), (chapters[index].path, p.name)
    assert titles[0] == f"Cloud Playground: tour 1/{n}: {chapters[0].title}"
    assert titles[-1] == f"Cloud Playground: tour {n}/{n}: {chapters[-1].title}"


def click(app, button: str) -> None:
    """A left click in the middle of one of the tour panel's buttons (the pointer moved there first, as in
    test_window), placed as the last frame drew it."""
    from imgui_bundle import imgui

    from helpers.window import frames, move_pointer

    frames(app)  # the panel as it is now: a click on the frame before may have changed its buttons
    x, y, w, h = app.tour.buttons[button]
    move_pointer(app, x + w / 2, y + h / 2)
    frames(app)
    imgui.get_io().add_mouse_button_event(0, True)
    frames(app)
    imgui.get_io().add_mouse_button_event(0, False)
    frames(app)


@pytest.mark.window
def test_page_up_the_buttons_live_sliders_and_the_animation(make_app, monkeypatch, tmp_path):
    import glfw
    from helpers.window import frames

    folder = tiny_tour(tmp_path / "tiny")
    chapters = tour.load(folder)
    want = [expected_values(c.path) for c in chapters]
    app = make_app(size=(320, 220), tour=chapters)
    held: set = set()
    press_keys(monkeypatch, held)

    def key(k):
        held.add(k)
        frames(app)
        held.clear()
        frames(app)

    frames(app)
    assert app.tour.index == 0 and same_values(app.renderer.last_values, want[0])
    key(glfw.KEY_PAGE_DOWN)
    key(glfw.KEY_PAGE_DOWN)
    assert app.tour.index == 2 and same_values(app.renderer.last_values, want[2])
    key(glfw.KEY_PAGE_DOWN)  # past the end: stays
    assert app.tour.index == 2
    key(glfw.KEY_PAGE_UP)  # a planted bug (Page Up bound to the next chapter) left it at 2
    assert app.tour.index == 1 and same_values(app.renderer.last_values, want[1])

    # Every slider stays live: a value moved by hand is rendered until the next chapter.
    assert app.set_param("erosion", 0.7)
    frames(app)
    assert app.renderer.last_values["erosion"] == 0.7

    # P sweeps the chapter's parameter from 0.1 to 0.9 over 0.6 s, frame by frame, and each frame renders it.
    held.add(glfw.KEY_P)
    swept = []
    for _ in range(200):
        frames(app)
        held.clear()
        swept.append(app.renderer.last_values["coverage"])
        if app.tour.elapsed is None:
            break
    assert swept[0] == pytest.approx(0.1, abs=0.15) and swept[-1] == pytest.approx(0.9)
    assert all(b >= a for a, b in zip(swept, swept[1:])), swept
    assert any(0.15 < v < 0.85 for v in swept), swept  # it passed through the middle, not jumped
    assert app.values["erosion"] == 0.7  # the animation moves its own parameter only

    # The buttons: Next, then Previous, then Restore (which undoes the hand-moved slider).
    click(app, "next")
    assert app.tour.index == 2 and same_values(app.renderer.last_values, want[2])
    click(app, "previous")
    assert app.tour.index == 1
    app.set_param("erosion", 0.7)
    click(app, "restore")
    assert same_values(app.values, want[1]), {k: (app.values[k], v) for k, v in want[1].items() if app.values[k] != v}
    # The panel shows the chapter: its rect is on screen.
    x, y, w, h = app.tour.rect
    assert 0 <= x and 0 <= y and x + w <= 320 and y + h <= 220 and w > 100
