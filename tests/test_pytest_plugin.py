"""The pytest plugin (playground/pytest_plugin.py) and its assertions (playground/testing.py).

The assertions are checked against numpy directly; the fixtures, the ini option and
--update-goldens through pytest runs inside the test (pytester, in this process: the GL
context is shared). tests/test_example_project.py runs examples/shader-tests as a user would.
"""

from __future__ import annotations

import re
import textwrap

import numpy as np
import pytest
from PIL import Image

from playground.testing import Goldens, assert_finite, assert_image_close

#: "-p playground.pytest_plugin" is a no-op where the package's entry point is installed. Hypothesis's
#: plugin, where installed, imports hypothesis anew in each inner run (pytester forgets the modules a
#: run imported): 1.5 s a run, so it is left out.
PLUGIN = ("-p", "playground.pytest_plugin", "-p", "no:hypothesispytest")


def _png(path) -> np.ndarray:
    with Image.open(path) as picture:
        return np.asarray(picture).copy()


def _write_golden(folder, name: str, image: np.ndarray) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(folder / f"{name}.png")


# ---- playground.testing ---------------------------------------------------------------------------


def test_rmse_bound_and_the_pictures_of_a_failure(tmp_path):
    rng = np.random.default_rng(3)
    golden = rng.integers(40, 200, (16, 24, 3), dtype=np.uint8)
    offset = np.zeros((16, 24), np.int16)
    offset[4:8, 10:14] = 9  # 16 of 384 pixels, every channel, 9 levels brighter
    offset[12, 2] = 20  # and one pixel, 20 levels: the largest difference
    actual = (golden + offset[..., None]).astype(np.uint8)
    _write_golden(tmp_path, "g", golden)
    # numpy: sqrt(mean(d^2)) over all 16*24*3 values, d in units of 255
    expected = np.sqrt((16 * 9.0**2 + 20.0**2) / (16 * 24)) / 255.0  # 0.00824
    # Margin: the RMSE is 0.00824; the bounds sit 1 % on either side of it. Planted "never fail"
    # (`if error > bound` -> `if False`): the 0.99x call passed and this test failed.
    assert_image_close(actual, "g", rmse=expected * 1.01, goldens=tmp_path)
    with pytest.raises(AssertionError) as failure:
        assert_image_close(actual, "g", rmse=expected * 0.99, goldens=tmp_path)
    message = str(failure.value)
    assert re.search(r"RMSE (\S+) > ", message).group(1) == f"{expected:.4g}"
    assert "largest difference 0.0784 at row 12, column 2" in message  # 20/255
    named = re.search(r"actual: (\S+); difference: (\S+)$", message)
    assert named.group(1) == str(tmp_path / "g.actual.png") and named.group(2) == str(tmp_path / "g.diff.png")
    np.testing.assert_array_equal(_png(named.group(1)), actual)
    diff = np.zeros((16, 24), np.uint8)
    diff[4:8, 10:14] = round(9 * 255 / 20)  # scaled so that the largest, 20, is white
    diff[12, 2] = 255
    np.testing.assert_array_equal(_png(named.group(2)), diff)
    # A pass removes the pictures of the failure before it.
    assert_image_close(golden, "g", rmse=0.0, goldens=tmp_path)
    assert not (tmp_path / "g.actual.png").exists() and not (tmp_path / "g.diff.png").exists()


def test_a_float_image_is_compared_as_the_png_it_would_be(tmp_path):
    ramp = np.linspace(0.0, 1.0, 64, dtype=np.float32).reshape(8, 8)
    assert_image_close(ramp, "ramp", goldens=Goldens(tmp_path, update=True))
    stored = _png(tmp_path / "ramp.png")
    np.testing.assert_array_equal(stored, np.rint(np.linspace(0, 255, 64)).reshape(8, 8).astype(np.uint8))
    # The image that wrote it passes at rmse 0: it is rounded as the golden was, not compared in float.
    # Planted comparison in float (golden / 255 against the float image): RMSE 0.00112 > 0, it failed.
    assert_image_close(ramp, "ramp", rmse=0.0, goldens=tmp_path)
    with pytest.raises(AssertionError, match=r"must lie in \[0, 1\].*span \[-0\.5, 1\]"):
        assert_image_close(ramp * 1.5 - 0.5, "ramp", goldens=tmp_path)
    with pytest.raises(AssertionError, match=r"the image is 8x4 and the golden .*ramp\.png is 8x8"):
        assert_image_close(ramp[:4], "ramp", goldens=tmp_path)


def test_a_missing_golden_says_how_to_make_it(tmp_path):
    with pytest.raises(AssertionError, match=r"no golden image .*missing\.png; run pytest --update-goldens"):
        assert_image_close(np.zeros((4, 4), np.uint8), "missing", goldens=tmp_path)
    assert (tmp_path / "missing.actual.png").is_file()
    with pytest.raises(ValueError, match="golden name 'sub/x'"):
        assert_image_close(np.zeros((4, 4), np.uint8), "sub/x", goldens=tmp_path)


def test_assert_finite_counts_each_kind_and_says_where():
    values = np.zeros((4, 5), np.float32)
    values[0, 3] = values[2, 1] = np.nan
    values[1, 0] = np.inf
    values[3, 4] = values[3, 0] = values[1, 2] = -np.inf
    with pytest.raises(AssertionError) as failure:
        assert_finite(values, "frame")
    # np.argwhere order is row-major; only the first 5 of the 6 are listed.
    assert str(failure.value) == ("frame: 6 of 20 values are not finite (2 NaN, 1 +Inf, 3 -Inf); "
                                  "at index (0, 3), (1, 0), (1, 2), (2, 1), (3, 0), ...")
    # Planted +Inf counted with np.isinf (4 instead of 1, -Inf -> 0): the string differed.
    assert_finite(np.array([0.0, 1e38, -1e38], np.float32))
    assert_finite(np.arange(3))


# ---- the plugin, through pytest runs inside the test -------------------------------------------------

GOLDEN_TEST = """
    import numpy as np
    from playground.testing import assert_image_close as imported

    LEVEL = {level}

    def test_fixture(assert_image_close):
        assert_image_close(np.full((8, 8), LEVEL, np.uint8), "flat", rmse=0.01)

    def test_imported():
        imported(np.full((8, 8, 3), LEVEL, np.uint8), "flat_rgb", rmse=0.01)
"""


def test_golden_workflow_through_the_fixture_and_the_import(pytester):
    pytester.makepyfile(test_look=GOLDEN_TEST.format(level=100))
    goldens = pytester.path / "goldens"

    missing = pytester.runpytest(*PLUGIN)
    missing.assert_outcomes(failed=2)
    missing.stdout.fnmatch_lines(["*flat: no golden image *goldens/flat.png; run pytest --update-goldens*"])

    written = pytester.runpytest(*PLUGIN, "--update-goldens")
    written.assert_outcomes(passed=2)
    written.stdout.fnmatch_lines(["*playground: wrote 2 golden image(s)*", f"{goldens / 'flat.png'}"])
    assert (_png(goldens / "flat.png") == 100).all() and _png(goldens / "flat_rgb.png").shape == (8, 8, 3)
    assert not (goldens / "flat.actual.png").exists()

    pytester.runpytest(*PLUGIN).assert_outcomes(passed=2)

    # 100 -> 103: RMSE 3/255 = 0.0118 > 0.01, and 102 (0.0078) passes: the bound is applied, not ignored.
    # Planted "never fail": the 103 run passed, 2 passed instead of 2 failed.
    pytester.makepyfile(test_look=GOLDEN_TEST.format(level=102))
    pytester.runpytest(*PLUGIN).assert_outcomes(passed=2)
    pytester.makepyfile(test_look=GOLDEN_TEST.format(level=103))
    changed = pytester.runpytest(*PLUGIN)
    changed.assert_outcomes(failed=2)
    for name in ("flat", "flat_rgb"):
        changed.stdout.fnmatch_lines([f"*{name}: RMSE 0.01176 > 0.01 against {goldens / name}.png*actual: "
                                      f"{goldens / name}.actual.png; difference: {goldens / name}.diff.png"])
        assert (_png(goldens / f"{name}.actual.png") == 103).all()
        assert (_png(goldens / f"{name}.diff.png") == 255).all()


def test_include_dirs_are_relative_to_the_ini_file(pytester, monkeypatch):
    pytester.makeini("[pytest]\nplayground_include_dirs =\n    shaders\n    more\n")
    pytester.mkdir("shaders")
    pytester.mkdir("more")
    (pytester.path / "shaders/mine.glsl").write_text(
        '#include "lighting/transmittance.glsl"\n#include "halve.glsl"\n'
        "float mine(float x) { return beerLambert(x) + halve(x); }\n")
    (pytester.path / "more/halve.glsl").write_text("float halve(float x) { return 0.5 * x; }\n")
    tests = pytester.mkdir("tests")
    (tests / "test_mine.py").write_text(textwrap.dedent("""
        import numpy as np

        def test_mine(glsl_eval, playground_include_dirs):
            x = np.linspace(0.0, 4.0, 9)
            np.testing.assert_allclose(glsl_eval("mine(x)", includes=["mine.glsl"], x=x),
                                       np.exp(-x) + 0.5 * x, rtol=1e-6)
            assert [p.name for p in playground_include_dirs] == ["shaders", "more"]
    """))
    monkeypatch.chdir(tests)  # the folders are found from the ini file, not from where pytest starts
    # Planted: glsl_eval without the ini's folders -> "mine.glsl" not found, the run failed.
    pytester.runpytest(*PLUGIN).assert_outcomes(passed=1)


def test_a_missing_include_dir_is_a_usage_error_naming_the_ini_file(pytester):
    ini = pytester.makeini("[pytest]\nplayground_include_dirs = glsl\n")
    pytester.makepyfile("def test_nothing(): pass")
    result = pytester.runpytest(*PLUGIN)
    # Planted: no check -> the run went on and passed (exit 0), the folder silently ignored.
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    result.stderr.fnmatch_lines([f"*{ini}: playground_include_dirs: {pytester.path / 'glsl'} is not a folder"])


def test_playground_render_gives_the_frame_its_arguments_ask_for(pytester):
    pytester.makepyfile(textwrap.dedent("""
        import numpy as np

        SMALL = {"base_noise_size": 32, "detail_noise_size": 16, "weather_size": 64, "max_steps": 64}

        def test_render(playground_render):
            clear = playground_render(size=(24, 12), values={**SMALL, "coverage": 0.0}, target="resolved")
            one = playground_render("cumulus", size=(24, 12), values=SMALL)
            playground_render("cumulus", size=(24, 12), values=SMALL, converged=True)
            again = playground_render("cumulus", size=(24, 12), values=SMALL)
            assert clear.shape == (12, 24, 4) and clear.dtype == np.float32
            assert np.all(clear[..., 3] == 1.0)  # no cloud: transmittance 1 everywhere
            assert one.shape == (12, 24, 3) and one.dtype == np.uint8
            # A frame depends on its arguments alone: the converged window before it does not leak in.
            # Planted: no history reset -> the third frame averaged the window, differing by up to 59 levels.
            np.testing.assert_array_equal(again, one)
    """))
    pytester.runpytest(*PLUGIN).assert_outcomes(passed=1)


def test_a_golden_the_size_of_a_bomb_is_refused_before_it_is_decoded(tmp_path):
    from playground.testing import _read_png

    from helpers.images import png_header_only

    path = tmp_path / "big.png"
    path.write_bytes(png_header_only(30000, 30000))
    with pytest.raises(AssertionError) as info:
        _read_png(path)
    text = str(info.value)
    assert "\n" not in text and "big.png: a golden is 900,000,000 pixels; at most 8192x8192 is read" in text, text
