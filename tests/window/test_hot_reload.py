"""Shader and preset hot reload: the watcher's rules, then edits of a live window's shaders.

The window tests edit a copy of the glsl tree (the renderer's passes are pointed
at it), never the repository's own shaders. Each edit of ``tone_mapping.glsl``
(included by the present pass) or of ``present.frag`` itself is seen by the
window's per-frame poll; the tests step the window until the frame or the
error overlay shows it.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest

from playground import GLSL_ROOT
from playground.watch import FileWatcher, Settler, stamp

from helpers.window import is_colour, same_image, step_until

# Appended to tone_mapping.glsl: every later encodeSrgb() call gives magenta, so the whole frame turns magenta.
MAGENTA = "\n#define encodeSrgb(c) vec3(1.0, 0.0, 1.0)\n"
GREEN = "\n#define encodeSrgb(c) vec3(0.0, 1.0, 0.0)\n"
BROKEN = "this is not glsl;\n"


# -- the watcher's rules, on a fake clock --------------------------------------------------------------

class Clock:
    def __init__(self) -> None:
        self.t = 1000.0

    def __call__(self) -> float:
        return self.t


def settler(clock: Clock, **kw) -> Settler:
    return Settler(clock=clock, **kw)


def test_a_file_still_being_written_is_not_final():
    clock = Clock()
    s = settler(clock, settle=0.05)
    fresh = (int(clock.t * 1e9), 10, 1)  # written just now
    assert not s.settled("a", fresh)
    clock.t += 0.01
    grown = (int(clock.t * 1e9), 20, 1)  # still growing
    assert not s.settled("a", grown)
    clock.t += 0.06
    assert s.settled("a", grown)  # its last write is 60 ms old


def test_an_unchanging_stamp_is_final_even_when_the_clocks_disagree():
    clock = Clock()
    s = settler(clock, settle=0.05)
    future = (int((clock.t + 3600) * 1e9), 10, 1)  # mtime an hour ahead (a network file system)
    assert not s.settled("a", future)
    clock.t += 0.06
    assert s.settled("a", future)


def test_a_missing_file_is_final_only_after_the_grace_time():
    clock = Clock()
    s = settler(clock, missing_grace=0.3)
    assert not s.settled("a", None)
    clock.t += 0.2
    assert not s.settled("a", None)
    clock.t += 0.11
    assert s.settled("a", None)


def test_the_file_watcher_sees_every_save_pattern(tmp_path):
    path = tmp_path / "a.glsl"
    path.write_text("one\n")
    watcher = FileWatcher(Settler(settle=0.0, missing_grace=0.0))
    watcher.watch([path])
    assert watcher.poll() == {}

    path.write_text("two, longer\n")  # in place
    changes = watcher.poll()
    assert set(changes) == {str(path)}
    watcher.accept(changes)
    assert watcher.poll() == {}

    tmp = tmp_path / ".a.glsl.tmp"  # temporary file, then rename: same size, new inode
    tmp.write_text("two, LONGER\n")
    os.replace(tmp, path)
    changes = watcher.poll()
    assert set(changes) == {str(path)} and changes[str(path)][2] == os.stat(path).st_ino
    watcher.accept(changes)

    path.unlink()  # delete, then create
    assert watcher.poll() == {str(path): None}
    path.write_text("three\n")
    assert set(watcher.poll()) == {str(path)}


def test_a_rewrite_that_keeps_the_stamp_restarts_the_quiet_period(tmp_path):
    """Same mtime, size and inode (a coarse clock), other bytes: the content decides too."""
    clock = Clock()
    s = settler(clock, settle=0.05)
    path = tmp_path / "a.glsl"
    path.write_text("first\n")
    before = stamp(path)
    assert not s.settled(str(path), before)
    clock.t += 0.03
    path.write_text("other\n")
    os.utime(path, ns=(before[0], before[0]))
    assert stamp(path) == before
    clock.t += 0.03
    # 60 ms since the stamp was first seen, 0 since these bytes (a stamp-only watcher says True here)
    assert not s.settled(str(path), stamp(path))
    clock.t += 0.06
    assert s.settled(str(path), stamp(path))


def test_a_save_in_place_is_never_compiled_between_its_truncation_and_its_write(tmp_path, ctx, monkeypatch):
    """An editor truncates, then writes 0.2 s later (frames of 16 ms between): the empty file is never compiled."""
    from playground.gpu import programs as shaders_module
    from playground.gpu.programs import ProgramCache

    lib = tmp_path / "lib.glsl"
    lib.write_text("vec4 colour() { return vec4(1.0); }\n")
    frag = tmp_path / "main.frag"
    frag.write_text('#version 330 core\n#include "lib.glsl"\nout vec4 o;\nvoid main() { o = colour(); }\n')
    compiled = []
    real = shaders_module.compile_program

    def recording(*args, **kwargs):
        compiled.append(lib.read_text())
        return real(*args, **kwargs)

    monkeypatch.setattr(shaders_module, "compile_program", recording)
    clock = Clock()
    cache = ProgramCache(ctx, settler=settler(clock))
    cache.get(GLSL_ROOT / "common/fullscreen.vert", frag)
    old = stamp(lib)

    def frames(seconds: float) -> None:
        for _ in range(round(seconds / 0.016)):
            clock.t += 0.016
            cache.poll()

    with open(lib, "r+") as f:
        f.truncate(0)
    os.utime(lib, ns=(old[0], old[0]))  # the truncation kept the old mtime
    frames(0.2)
    lib.write_text("vec4 colour() { return vec4(0.5); }\n")
    frames(0.2)
    # Measured: with an mtime 50 ms old (or a 50 ms quiet period) taken as settled, the empty file
    # was compiled after 4 frames (compiled == [old, "", new]) and its error shown.
    assert compiled == ["vec4 colour() { return vec4(1.0); }\n", "vec4 colour() { return vec4(0.5); }\n"]
    assert cache.errors == []


def test_stamp_of_a_missing_file_is_none(tmp_path):
    assert stamp(tmp_path / "nowhere.glsl") is None


# -- a live window on a copy of the shaders ------------------------------------------------------------

window = pytest.mark.window


def line_of(path: Path, text: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if text in line)


@window
def test_an_edit_shows_within_a_second_a_broken_one_keeps_the_last_frame_and_the_fix_clears_it(live, shaders):
    app = live
    tone = shaders / "common/tone_mapping.glsl"
    original = tone.read_text()
    assert not is_colour(app.last_scene, (255, 0, 255))

    written = time.perf_counter()
    tone.write_text(original + MAGENTA)
    step_until(app, lambda: is_colour(app.last_scene, (255, 0, 255)), 2.0)
    delay = time.perf_counter() - written
    assert delay < 1.0, f"the edit took {delay:.2f} s to show"
    good = app.last_scene

    # A broken edit in the included file: the overlay names it, at the right line; the frame stays.
    tone.write_text(original + MAGENTA + BROKEN)
    bad_line = len((original + MAGENTA).splitlines()) + 1
    step_until(app, lambda: app.overlay_lines(), 1.0)
    lines = app.overlay_lines()
    assert "common/tone_mapping.glsl:" + str(bad_line) + ":" in lines[0], lines
    assert any(line.strip() == f"{bad_line} | this is not glsl;" for line in lines), lines
    app.step()
    assert same_image(app.last_scene, good), "the last good program stopped drawing"
    # The overlay is drawn in the window (the frame differs from the clouds alone at the bottom).
    assert np.abs(app.last_frame[-20:].astype(int) - app.last_scene[-20:]).max() > 50

    # The fix: the overlay goes.
    tone.write_text(original + GREEN)
    step_until(app, lambda: not app.overlay_lines() and is_colour(app.last_scene, (0, 255, 0)), 1.0)

    # A broken edit of the root file itself.
    present = shaders / "render/present.frag"
    text = present.read_text()
    at = line_of(present, '#include "../common/tone_mapping.glsl"') + 1
    lines_ = text.splitlines(keepends=True)
    present.write_text("".join(lines_[:at - 1]) + BROKEN + "".join(lines_[at - 1:]))
    step_until(app, lambda: app.overlay_lines(), 1.0)
    assert f"render/present.frag:{at}:" in app.overlay_lines()[0], app.overlay_lines()
    present.write_text(text)
    step_until(app, lambda: not app.overlay_lines(), 1.0)


def _in_place(path: Path, text: str, app) -> None:
    with open(path, "w") as f:
        f.write(text)


def _rename(path: Path, text: str, app) -> None:
    tmp = path.with_name(f".{path.name}.swp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _delete_create(path: Path, text: str, app) -> None:
    path.unlink()
    app.step()  # a frame sees the file missing
    app.step()
    path.write_text(text)


@window
@pytest.mark.parametrize("save", [_in_place, _rename, _delete_create], ids=["in-place", "rename", "delete-create"])
def test_every_editor_save_pattern_reloads_without_a_spurious_error(live, shaders, save):
    app = live
    tone = shaders / "common/tone_mapping.glsl"
    seen = []
    original_step = app.step

    def step():
        ok = original_step()
        seen.extend(app.overlay_lines())
        return ok

    app.step = step
    save(tone, tone.read_text() + MAGENTA, app)
    written = time.perf_counter()
    step_until(app, lambda: is_colour(app.last_scene, (255, 0, 255)), 2.0)
    assert time.perf_counter() - written < 1.0
    assert seen == [], "an error was shown mid-save"


@window
def test_a_half_written_file_is_not_compiled(make_app, shaders):
    app = make_app(glsl_root=shaders, size=(128, 80), settler=Settler(settle=1.0))
    app.capture = True
    app.step()
    before = app.last_scene
    tone = shaders / "common/tone_mapping.glsl"
    full = tone.read_text() + MAGENTA
    started = time.perf_counter()
    tone.write_text(full[: len(full) // 2])  # the editor is still writing
    app.step()
    app.step()
    assert time.perf_counter() - started < 0.9, "too slow to catch the file half-written"
    assert app.overlay_lines() == [] and same_image(app.last_scene, before)
    tone.write_text(full)
    step_until(app, lambda: is_colour(app.last_scene, (255, 0, 255)), 3.0)
    assert app.overlay_lines() == []


@window
def test_a_deleted_include_is_reported_and_its_return_is_seen(live, shaders):
    app = live
    good = app.last_scene
    tone = shaders / "common/tone_mapping.glsl"
    text = tone.read_text()
    tone.unlink()
    step_until(app, lambda: app.overlay_lines(), 1.5)
    present = shaders / "render/present.frag"
    at = line_of(present, '#include "../common/tone_mapping.glsl"')
    lines = app.overlay_lines()
    assert f'render/present.frag:{at}: cannot find include "../common/tone_mapping.glsl"' in lines[0], lines
    assert any(line.strip() == f'{at} | #include "../common/tone_mapping.glsl"' for line in lines), lines
    assert same_image(app.last_scene, good)
    tone.write_text(text + MAGENTA)
    step_until(app, lambda: not app.overlay_lines() and is_colour(app.last_scene, (255, 0, 255)), 1.5)


@window
def test_a_file_that_is_not_utf8_or_empty_is_reported(live, shaders):
    app = live
    good = app.last_scene
    tone = shaders / "common/tone_mapping.glsl"
    text = tone.read_text()
    data = (text + "// caf\xe9\n").encode("latin-1")  # not UTF-8 on its last line
    tone.write_bytes(data)
    step_until(app, lambda: app.overlay_lines(), 1.0)
    lines = app.overlay_lines()
    n, byte = len(text.splitlines()) + 1, data.index(b"\xe9")
    assert f"common/tone_mapping.glsl:{n}: not UTF-8 text (byte {byte})" in lines[0], lines
    assert same_image(app.last_scene, good)

    tone.write_text("")  # empty: what it defined is missing where present.frag uses it
    step_until(app, lambda: app.overlay_lines() and "UTF-8" not in app.overlay_lines()[0], 1.0)
    assert "render/present.frag:" in app.overlay_lines()[0], app.overlay_lines()
    assert same_image(app.last_scene, good)

    present = shaders / "render/present.frag"
    present_text = present.read_text()
    tone.write_text(text)
    present.write_text("")  # an empty root shader
    step_until(app, lambda: app.overlay_lines() and "present.frag" in " ".join(app.overlay_lines()), 1.0)
    assert same_image(app.last_scene, good)
    present.write_text(present_text)
    step_until(app, lambda: not app.overlay_lines(), 1.0)


@window
def test_files_included_later_are_watched_too(live, shaders):
    app = live
    present = shaders / "render/present.frag"
    later = shaders / "common/later.glsl"
    text = present.read_text()
    at = line_of(present, '#include "../common/tone_mapping.glsl"')
    lines = text.splitlines(keepends=True)
    present.write_text("".join(lines[:at]) + '#include "../common/later.glsl"\n' + "".join(lines[at:]))
    step_until(app, lambda: app.overlay_lines(), 1.0)
    assert 'cannot find include "../common/later.glsl"' in app.overlay_lines()[0]

    later.write_text(MAGENTA)  # the missing file appears
    step_until(app, lambda: not app.overlay_lines() and is_colour(app.last_scene, (255, 0, 255)), 1.5)
    later.write_text(GREEN)  # and is watched from then on
    step_until(app, lambda: is_colour(app.last_scene, (0, 255, 0)), 1.0)


@window
def test_a_define_change_compiles_through_the_same_path(live, shaders):
    app = live
    aces = app.last_scene
    tone = shaders / "common/tone_mapping.glsl"
    # Broken only for tone_mapping = none: the define sets compile apart.
    tone.write_text(tone.read_text() + "\n#if TONE_MAPPING == TONE_MAPPING_NONE\n" + BROKEN + "#endif\n")
    reloads = len(app.reload_log)
    step_until(app, lambda: len(app.reload_log) > reloads, 1.0)
    assert app.set_param("tone_mapping", "reinhard")
    app.step()
    assert app.overlay_lines() == []
    reinhard = app.last_scene
    assert not same_image(reinhard, aces, tol=3.0)

    assert app.set_param("tone_mapping", "none")  # compiles on first use, and fails
    app.step()
    assert "common/tone_mapping.glsl:" in app.overlay_lines()[0]
    assert app.values["tone_mapping"] == "none"  # the user's choice is kept...
    assert same_image(app.last_scene, reinhard)  # ...while the last good define set keeps drawing

    tone.write_text(tone.read_text().replace(BROKEN, ""))  # the fix reaches that define set too
    # Two define sets recompile here (the one shown and the one kept), so this deadline is a
    # looser 3 s: it is a deadline for the reload to happen, not a latency measurement.
    step_until(app, lambda: not app.overlay_lines(), 3.0)
    assert not same_image(app.last_scene, reinhard, tol=3.0)
