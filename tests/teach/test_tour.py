"""The guided tour (playground.teach.tour): its chapters load and check, the window walks them with Page Down /
Page Up and the buttons, a chapter's animation sweeps its parameter, and ``tour --render`` writes one
picture per chapter. Each chapter's expected values are read here from its file with tomllib, apart
from the tour's own loader."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from playground import cli
from playground.teach import tour
from playground.errors import PlaygroundError
from playground.files import display_path

from helpers.tour import GOOD, expected_values, same_values, tiny_tour, write_chapter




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
