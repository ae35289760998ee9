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

from playground import presets  # noqa: E402
from playground.cli import main  # noqa: E402
from playground.errors import PlaygroundError  # noqa: E402
from playground.files import display_path  # noqa: E402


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


# -- float flags and the render's watchdog ---------------------------------------------------------

@pytest.mark.parametrize("flag, value, message", [
    ("--time", "nan", "--time nan: expected 0 to 1e+06 seconds"),
    ("--time", "inf", "--time inf: expected 0 to 1e+06 seconds"),
    ("--time", "-inf", "--time -inf: expected 0 to 1e+06 seconds"),
    ("--time", "1e30", "--time 1e30: expected 0 to 1e+06 seconds"),
    ("--time", "-0.5", "--time -0.5: expected 0 to 1e+06 seconds"),
    ("--timeout", "nan", "--timeout nan: expected 0.1 to 1e+06 seconds"),
    ("--timeout", "0", "--timeout 0: expected 0.1 to 1e+06 seconds"),
    ("--timeout", "soon", "--timeout soon: expected a number of seconds"),
])
def test_float_flags_refuse_non_finite_and_out_of_range_values(capsys, tmp_path, flag, value, message):
    out = tmp_path / "x.png"
    assert refused_line(capsys, "render", f"{flag}={value}", "--out", str(out)) == f"playground: {message}"
    assert not out.exists()


def test_the_help_states_the_ranges(capsys):
    with pytest.raises(SystemExit):
        main(["render", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "0 to 1e6 seconds" in text and "default: no limit" in text


def test_a_render_past_its_timeout_is_stopped_with_one_line(tmp_path):
    """A shader with a very long loop: the watchdog ends the process even while a GL call blocks."""
    import shutil

    from playground import GLSL_ROOT, ROOT

    glsl = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, glsl)
    sun = glsl / "lighting/sun.glsl"
    text = sun.read_text()
    slow = text.replace("    return u_sunColor * u_sunIntensity;",
                        "    float x = u_sunIntensity;\n"
                        "    for (int i = 0; i < 10000000; i++) x = fract(sin(x + float(i)) * 43758.5);\n"
                        "    return u_sunColor * (u_sunIntensity + 1e-9 * x);")
    assert slow != text
    sun.write_text(slow)
    env = {**os.environ, "CLOUD_PLAYGROUND_GLSL": str(glsl), "PYTHONPATH": str(ROOT)}  # this checkout's package
    started = time.perf_counter()
    # 64x64: measured 5.9 s to render with this loop (0.5 s without).
    result = subprocess.run([sys.executable, "-m", "playground", "render", "--size", "64x64", "--timeout", "2",
                             "--out", str(tmp_path / "x.png")], capture_output=True, text=True, env=env,
                            cwd=tmp_path, timeout=120)
    elapsed = time.perf_counter() - started
    assert result.returncode == 2, result
    assert result.stderr == ("playground: --timeout 2: the render took longer than 2 s "
                             "(a shader with a very long loop?)\n")
    # Measured: 2.2 s (start-up, 2 s, the kill); before --timeout existed, argparse refused it with usage.
    assert elapsed < 2 + 3, elapsed
    assert not (tmp_path / "x.png").exists()
    # The same watched path hands on a render that finishes in time: its output and exit code.
    sun.write_text(text)
    done = subprocess.run([sys.executable, "-m", "playground", "render", "--size", "16x16", "--timeout", "60",
                           "--out", str(tmp_path / "x.png")], capture_output=True, text=True, env=env,
                          cwd=tmp_path, timeout=120)
    assert done.returncode == 0 and done.stdout.startswith("wrote "), done
    assert (tmp_path / "x.png").exists()


# -- a save killed before its rename ------------------------------------------------------------------

def test_a_save_killed_before_its_rename_leaves_a_temporary_that_is_cleaned_up(tmp_path, monkeypatch, capsys):
    from playground import ROOT
    from playground import files

    folder = tmp_path / "presets"
    folder.mkdir()
    preset = folder / "mine.toml"
    original = b'description = "mine"\n[params]\ncoverage = 0.3\n'
    preset.write_bytes(original)
    child = subprocess.Popen([sys.executable, "-c", (
        "import os, sys, time\n"
        f"sys.path.insert(0, {str(ROOT)!r})\n"
        "from playground import files\n"
        "def stall(src, dst):\n"
        "    print('written', flush=True)\n"
        "    time.sleep(60)\n"
        "os.replace = stall  # the save is killed between writing its temporary and the rename\n"
        f"files.atomic_write({str(preset)!r}, b'x' * 20_000_000)\n")], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline() == "written\n"
    finally:
        child.kill()
        child.wait(timeout=30)
    temporaries = [p for p in folder.iterdir() if p.name != "mine.toml"]
    assert len(temporaries) == 1 and temporaries[0].name.startswith(".mine.toml.") and temporaries[0].suffix == ".tmp"
    assert temporaries[0].stat().st_size == 20_000_000
    others = [folder / ".mine.toml.swp", folder / "notes.tmp", folder / ".mine.toml.tmp"]  # not atomic_write's
    for p in others:
        p.write_text("keep")
        os.utime(p, (0, 0))

    assert files.remove_stale_temporaries(folder, max_age_s=0.0) == [temporaries[0]]
    assert not temporaries[0].exists() and all(p.exists() for p in others)
    assert preset.read_bytes() == original

    # The next CLI start removes a temporary over a minute old from presets/, and only that.
    stale = folder / ".mine.toml.zz99_x0q.tmp"
    stale.write_text("stale")
    fresh = folder / ".mine.toml.abcd1234.tmp"  # another process's save in progress: young, so kept
    fresh.write_text("in progress")
    os.utime(stale, (time.time() - 120, time.time() - 120))
    monkeypatch.setattr(presets, "PRESETS_ROOT", folder)
    assert main(["presets"]) == 0
    assert "mine" in capsys.readouterr().out
    # Planted: a clean-up that ignores the age removed the fresh one too (fresh.exists() False).
    assert not stale.exists() and fresh.exists() and all(p.exists() for p in others)
    assert preset.read_bytes() == original
