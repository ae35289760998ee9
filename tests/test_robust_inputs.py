"""Hostile inputs and interrupted work: each refused in one line, or survived, at its root."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from playground.cache import cache_dir


def test_the_tests_use_a_temporary_cache(tmp_path_factory):
    """The conftest fixture points the cache at this session's temporary folder, for subprocesses too."""
    base = tmp_path_factory.getbasetemp().resolve()
    here = cache_dir().resolve()
    assert base in here.parents, here
    assert Path.home().resolve() / ".cache" not in here.parents
    child = subprocess.run([sys.executable, "-c", "from playground.cache import cache_dir; print(cache_dir())"],
                           capture_output=True, text=True, env=dict(os.environ), check=True, timeout=60)
    assert Path(child.stdout.strip()).resolve() == here


# -- presets: size, empty files, and every message bounded ------------------------------------------

import time  # noqa: E402

from playground import presets, schema  # noqa: E402
from playground.cli import main  # noqa: E402
from playground.errors import PlaygroundError  # noqa: E402
from playground.shaders import display_path  # noqa: E402


def refused_line(capsys, *argv) -> str:
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == 2, (code, out, err)
    assert len(err.strip().splitlines()) == 1, err
    return err.strip()


def test_a_10_mb_preset_is_refused_at_once_before_it_is_parsed(tmp_path):
    path = tmp_path / "huge.toml"
    path.write_text('description = "x"\n[params]\ncoverage = 0.' + "9" * 10_000_000 + "\n")
    size = path.stat().st_size
    started = time.perf_counter()
    with pytest.raises(PlaygroundError) as err:
        presets.read(path)
    elapsed = time.perf_counter() - started
    # Measured: 0.1 ms and 68 characters; without the limit it was parsed for 3.9 s (and accepted: 0.999... is 1.0).
    assert elapsed < 0.5
    assert str(err.value) == f"{display_path(path)}: preset is {size} bytes; the limit is 1 MiB"
    assert len(str(err.value)) < 300


@pytest.mark.parametrize("text", [
    '[params]\ncoverage = "{long}"\n',                # a bad value
    '[params]\nphase_function = "{long}"\n',          # a bad choice
    '[params]\nsun_color = [{numbers}]\n',            # a vector of many numbers
    '[params]\n"{long}" = 1.0\n',                     # an unknown parameter
    '"{long}" = 1\n',                                 # an unknown top-level key
])
def test_a_long_bad_value_gives_a_short_message(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text.replace("{long}", "q" * 200).replace("{numbers}", ", ".join(["0.5"] * 200)))
    with pytest.raises(PlaygroundError) as err:
        presets.read(path)
    message = str(err.value)
    # Measured: 78 to 123 characters besides the path; unbounded, 230 to 847 (the whole value quoted).
    assert len(message) - len(display_path(path)) < 200, message
    assert "..." in message


def test_a_long_set_value_gives_a_short_message(capsys, tmp_path):
    line = refused_line(capsys, "render", "--set", "coverage=" + "7" * 200, "--out", str(tmp_path / "x.png"))
    assert line == f"playground: --set: coverage={'7' * 40}...: out of range; allowed 0 .. 1"


@pytest.mark.parametrize("text", ["", "\n  \n", "# only a comment\n\n# and another\n"])
def test_an_empty_preset_is_refused(capsys, tmp_path, text):
    path = tmp_path / "empty.toml"
    path.write_text(text)
    want = f"{display_path(path)}: empty preset (a preset has a description and a [params] table)"
    with pytest.raises(PlaygroundError) as err:
        presets.read(path)
    assert str(err.value) == want
    out = tmp_path / "x.png"
    assert refused_line(capsys, "render", "--preset", str(path), "--out", str(out)) == f"playground: {want}"
    assert not out.exists()
