"""The guided tour (playground.tour): its chapters load and check, the window walks them with Page Down /
Page Up and the buttons, a chapter's animation sweeps its parameter, and ``tour --render`` writes one
picture per chapter. Each chapter's expected values are read here from its file with tomllib, apart
from the tour's own loader."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from playground import cli, schema, tour
from playground.errors import PlaygroundError
from playground.shaders import display_path


def expected_values(path: Path) -> dict:
    """A chapter's values from its file alone: the schema's defaults with its [params] over them."""
    params = tomllib.loads(path.read_text())["params"]
    return {**schema.defaults(), **{k: tuple(v) if isinstance(v, list) else v for k, v in params.items()}}


def same_values(got: dict, want: dict) -> bool:
    return all(got[k] == pytest.approx(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else got[k] == v
               for k, v in want.items()) and set(got) == set(want)


# -- the chapters ---------------------------------------------------------------------------------

#: the talk's order, then the world around the clouds (each chapter's file slug)
TALK_ORDER = ["coverage-map", "type-map", "height-gradients", "base-noise", "erosion", "density", "beer-lambert",
              "single-scattering", "multiple-scattering", "ambient", "phase-functions", "naive-integration",
              "hillaire-integration", "blue-noise-temporal", "optimisation-ladder", "atmosphere", "cloud-shadows",
              "ground"]


def test_every_chapter_of_the_technique_tour_loads_and_checks():
    chapters = tour.load()
    assert [c.slug for c in chapters] == TALK_ORDER
    assert [c.number for c in chapters] == list(range(1, len(TALK_ORDER) + 1))
    for chapter in chapters:
        assert same_values(chapter.values, expected_values(chapter.path)), chapter.path
        assert chapter.title and chapter.caption and chapter.equation
        assert "docs/" in chapter.source, f"{chapter.path}: cite docs/technique.md or the docs beside it"
        if chapter.animation is not None:  # an animation that would move nothing is a typo
            anim = chapter.animation
            assert anim.start != anim.end and anim.seconds > 0
    # No two chapters show the same picture.
    keys = [tuple(sorted((k, str(v)) for k, v in c.values.items())) for c in chapters]
    assert len(set(keys)) == len(keys)
    # Each debug view of a term appears in its chapter.
    views = {c.slug: c.values["view"] for c in chapters}
    assert (views["coverage-map"], views["type-map"], views["height-gradients"], views["beer-lambert"],
            views["single-scattering"], views["multiple-scattering"], views["ambient"], views["atmosphere"],
            views["cloud-shadows"], views["ground"]) == ("coverage", "type", "profile", "transmittance", "single",
                                                         "multiple", "ambient", "atmosphere", "shadow", "ground")
    assert not chapters[11].values["hillaire"] and chapters[12].values["hillaire"]


def test_an_animation_is_linear_from_its_start_to_its_end_and_then_holds():
    anim = tour.Animation("coverage", 0.2, 1.0, 4.0)
    for elapsed, want in [(-1.0, 0.2), (0.0, 0.2), (1.0, 0.4), (3.0, 0.8), (4.0, 1.0), (9.0, 1.0)]:
        assert anim.value_at(elapsed) == pytest.approx(want, abs=1e-12)
    octaves = tour.Animation("ms_octaves", 1, 8, 4.0)  # an int parameter: rounded
    assert [octaves.value_at(t) for t in (0.0, 1.0, 2.0, 4.0)] == [1, 3, 4, 8]  # 1 + 7 t/4: 2.75 -> 3, 4.5 -> 4
    # A planted bug (no clamp to 0..1) failed at elapsed -1: 0.0 against 0.2.


def write_chapter(folder: Path, name: str, text: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(text)
    return path


GOOD = 'title = "T"\ncaption = "C"\nsource = "docs/technique.md"\n'


@pytest.mark.parametrize("text, tail", [
    (GOOD + 'titel = "x"\n[params]\n', "unknown key 'titel'; a chapter has title, caption, equation, source, animate and a [params] table"),
    ('caption = "C"\nsource = "s"\n[params]\n', "missing key 'title'"),
    (GOOD.replace('"T"', '""') + "[params]\n", "title must be a non-empty string"),
    (GOOD + "[params]\ncoverag = 0.5\n", "unknown parameter 'coverag' (did you mean 'coverage'?)"),
    (GOOD + "[params]\ncoverage = 1.5\n", "coverage=1.5: out of range; allowed 0 .. 1"),
    (GOOD + 'params = 3\n', "'params' must be a table ([params])"),
    (GOOD + 'animate = { name = "coverag", from = 0, to = 1, seconds = 1 }\n[params]\n',
     "animate.name: unknown parameter 'coverag'"),
    (GOOD + 'animate = { name = "view", from = 0, to = 1, seconds = 1 }\n[params]\n',
     "animate.name=view: only a float or int parameter can be animated (it is choice)"),
    (GOOD + 'animate = { name = "coverage", from = 0, to = 2, seconds = 1 }\n[params]\n',
     "animate.to: coverage=2: out of range; allowed 0 .. 1"),
    (GOOD + 'animate = { name = "coverage", from = 0, to = 1, seconds = 0 }\n[params]\n',
     "animate.seconds=0: expected a number of seconds, above 0 and at most 600"),
    (GOOD + 'animate = { name = "coverage", from = 0, to = 1 }\n[params]\n', "animate: missing key 'seconds'"),
    (GOOD + 'animate = { name = "coverage", form = 0, to = 1, seconds = 1 }\n[params]\n', "animate: unknown key 'form'"),
    ("", "empty chapter (a chapter has a title, a caption, a source and a [params] table)"),
    ("title = \n", "not valid TOML: Invalid value (at line 1, column 9)"),
])
def test_a_broken_chapter_is_refused_in_one_line_naming_its_file_and_key(tmp_path, text, tail):
    folder = tmp_path / "mine"
    write_chapter(folder, "01-fine.toml", GOOD + "[params]\n")
    bad = write_chapter(folder, "02-bad.toml", text)
    with pytest.raises(PlaygroundError) as err:
        tour.load(folder)
    message = str(err.value)
    assert message.startswith(f"{display_path(bad)}: {tail}") and "\n" not in message, message


def test_a_tour_folder_that_is_missing_or_empty_is_refused(tmp_path, capsys):
    assert cli.main(["tour", str(tmp_path / "nowhere"), "--render", str(tmp_path / "out")]) == 2
    assert "no such tour folder" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert cli.main(["tour", str(tmp_path / "empty"), "--render", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.strip().endswith("no chapter files (*.toml) in the tour folder")
    assert not (tmp_path / "out").exists()


# -- a tiny tour of three chapters ----------------------------------------------------------------

def tiny_tour(folder: Path) -> Path:
    """Three chapters whose pictures differ: a clear sky, clouds, and clouds in the coverage view."""
    write_chapter(folder, "1-clear.toml", GOOD + "[params]\ncoverage = 0.0\nsun_elevation = 20.0\n")
    write_chapter(folder, "2-clouds.toml", GOOD + 'animate = { name = "coverage", from = 0.1, to = 0.9, seconds = 0.6 }\n'
                                                  "[params]\ncoverage = 0.8\nerosion = 0.2\n")
    write_chapter(folder, "3-map.toml", GOOD + '[params]\nview = "coverage"\ncoverage = 0.6\n')
    return folder


def test_tour_render_writes_one_png_per_chapter_as_render_would(tmp_path, capsys):
    folder = tiny_tour(tmp_path / "tiny")
    out = tmp_path / "pictures"
    assert cli.main(["tour", str(folder), "--render", str(out), "--size", "32x18"]) == 0
    names = ["01-clear.png", "02-clouds.png", "03-map.png"]
    assert sorted(p.name for p in out.iterdir()) == names
    assert capsys.readouterr().out.count("wrote ") == 3
    pictures = [np.asarray(Image.open(out / n)) for n in names]
    assert all(p.shape == (18, 32, 3) for p in pictures)
    # Each picture is the one 'playground render' makes from the chapter's values (given here as --set).
    sets = [["coverage=0", "sun_elevation=20"], ["coverage=0.8", "erosion=0.2"], ["view=coverage", "coverage=0.6"]]
    for name, picture, assignments in zip(names, pictures, sets):
        single = tmp_path / f"render-{name}"
        assert cli.main(["render", "--size", "32x18", "--out", str(single), "--set", *assignments]) == 0
        # Exact: one pipeline. A planted bug (every chapter rendered with chapter 1's values) failed at 02-clouds.
        assert np.array_equal(picture, np.asarray(Image.open(single))), name
    # A chapter applied on the defaults, not on the chapter before: the clear sky differs from the clouds.
    # (Measured: a mean difference of 33.0 of 255 between the clear and the cloudy chapter.)
    assert np.abs(pictures[0].astype(int) - pictures[1]).mean() > 5


# -- the window -----------------------------------------------------------------------------------

def press_keys(monkeypatch, held: set):
    """GLFW's key state as the test holds it (Xvfb has nobody to press keys)."""
    import glfw

    import playground.window as window

    monkeypatch.setattr(window.glfw, "get_key", lambda win, k: glfw.PRESS if k in held else glfw.RELEASE)


@pytest.mark.window
def test_playground_tour_opens_at_chapter_1_and_page_down_reaches_the_last_with_each_chapters_values(
        make_app, monkeypatch):
    """``playground tour`` through the CLI: Page Down on every other frame walks the technique tour to its end,
    and each frame renders exactly the chapter's values from its file."""
    import glfw

    import playground.window as window

    chapters = tour.load()
    n = len(chapters)
    held: set = set()
    press_keys(monkeypatch, held)
    seen = []  # (chapter index, the values the frame rendered, its uniforms)
    titles = []
    opened = []
    real_init, real_step = window.App.__init__, window.App.step

    def init(self, **kwargs):
        # adaptive=False: the frame budget renders a changed view coarser for a moment (tests/test_interactive.py);
        # here every frame must show the chapter's values as the file gives them.
        real_init(self, **{**kwargs, "vsync": False, "playing": False, "adaptive": False})
        opened.append(self)

    def step(self):
        held.clear()
        if self.frame % 2 == 1:  # odd frames: Page Down goes down (even frames: it is up again)
            held.add(glfw.KEY_PAGE_DOWN)
        drawn = real_step(self)
        seen.append((self.tour.index, self.renderer.last_values, self.renderer.bindings()[0]))
        titles.append(glfw.get_window_title(self.window))
        return drawn

    monkeypatch.setattr(window.App, "__init__", init)
    monkeypatch.setattr(window.App, "step", step)
    frames = 2 * n + 2  # two more presses past the last chapter
    monkeypatch.setattr(window.App, "should_close", property(lambda self: self.frame >= frames))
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

    from test_window import frames, move_pointer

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
    from test_window import frames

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
