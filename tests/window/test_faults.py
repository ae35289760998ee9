"""Faults a shader edit can bring to a live window, and what a long session leaves behind.

Each test edits a copy of glsl/ that the window's passes compile from
(the ``shaders`` and ``live`` fixtures of test_hot_reload.py).
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from helpers.window import is_colour, step_until

window = pytest.mark.window

# present.frag's final colour made magenta, and the same through a loop of 10^7 iterations:
# measured at 128x80 on llvmpipe, about 3 s a frame (a trial at 16x10 predicts 6 s).
MAGENTA = "\n#define encodeSrgb(c) vec3(1.0, 0.0, 1.0)\n"
SLOW = """
vec3 slowMagenta(vec3 c) {
    float x = c.r;
    for (int i = 0; i < 10000000; ++i) x = sin(x + float(i));
    return vec3(1.0, 0.0, 1.0) + 1e-30 * x;
}
#define encodeSrgb(c) slowMagenta(c)
"""


def append(path, text: str) -> None:
    path.write_text(path.read_text() + text)


@window
def test_a_uniform_whose_type_changes_keeps_the_last_good_program_with_one_message(live, shaders):
    """An edit turning ``uniform int u_valid[]`` into ``ivec2`` compiles, but the host sends ints:
    the program is refused (before, moderngl's TypeError killed the window)."""
    resolve = shaders / "render/resolve.frag"
    good = live.last_scene.copy()
    text = resolve.read_text().replace("uniform int u_valid[", "uniform ivec2 u_valid[")
    resolve.write_text(text.replace("u_valid[slot]", "u_valid[slot].x"))
    step_until(live, lambda: any("u_valid is ivec2" in line for line in live.overlay_lines()), 10)
    (line,) = [line for line in live.overlay_lines() if "u_valid" in line]
    assert "resolve.frag" in line and "the host sets int" in line
    live.step()
    assert np.abs(live.last_scene.astype(float) - good).mean() < 2.0  # the last good program still draws
    assert live.render_error is None


@window
def test_a_slow_shader_edit_gives_control_back_within_3_s_and_f5_runs_it(live, shaders):
    """A frame limit of 2 s (the window's default): the edit is refused after a trial draw at 1/64
    of the pixels, and the window goes on with the last good program; F5 runs the slow one."""
    tone = shaders / "common/tone_mapping.glsl"
    good = live.last_scene.copy()
    append(tone, SLOW)
    start = time.perf_counter()
    step_until(live, lambda: any("would take about" in line for line in live.overlay_lines()), 10)
    frame_s = []
    for _ in range(2):
        t = time.perf_counter()
        live.step()
        frame_s.append(time.perf_counter() - t)
    assert time.perf_counter() - start < 3.0  # measured 0.3-0.6 s; without the guard the first frame alone is ~3 s
    assert max(frame_s) < 0.5
    (line,) = [line for line in live.overlay_lines() if "would take" in line]
    assert "tone_mapping.glsl" in line or "present.frag" in line, line
    assert "limit is 2 s" in line
    assert np.abs(live.last_scene.astype(float) - good).mean() < 2.0

    live.force_slow_programs()  # F5
    live.step()
    assert is_colour(live.last_scene, (255, 0, 255))
    assert not any("would take" in line for line in live.overlay_lines())


def test_reloads_leave_no_gl_object_and_no_cache_entry_behind(tmp_path):
    """200 saves of a shader the present pass includes, alternating valid and broken, each followed by a
    frame: the GL objects and the renderer's per-program state stay flat. Before the fix, every valid
    reload left one vertex array and one program state behind (+100 here), and every broken one a
    GL program and its shaders (moderngl's error path)."""
    import shutil

    from playground import GLSL_ROOT
    from playground.gpu.context import live_objects
    from playground.render.renderer import Renderer
    from playground.probe import context
    from helpers.render import fast_values

    root = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, root)
    tone = root / "common/tone_mapping.glsl"
    original = tone.read_text()
    renderer = Renderer(context(), glsl_root=root)
    values = fast_values()
    try:
        renderer.render(values, (16, 16))
        before, states = live_objects(renderer.ctx), len(renderer._states)
        for i in range(200):
            broken = i % 2 == 1
            tone.write_text(original + ("this is not glsl;\n" if broken else f"\n// edit {i}\n"))
            renderer.programs.refresh()
            renderer.render(values, (16, 16))
            assert (len(renderer.programs.errors) == 1) == broken
        after = live_objects(renderer.ctx)
        assert after == before, {k: after[k] - before[k] for k in before}
        assert len(renderer._states) == states
    finally:
        renderer.release()


@window
def test_a_new_program_at_a_new_render_scale_is_tried_on_this_frames_targets(make_app):
    """Quarter resolution, then full resolution and another view in one change (as a tour chapter makes
    it): the new clouds program's trial draw bound the last frame's quarter-size targets, which this
    frame had just released, and the window died with AttributeError ('InvalidObject' has no 'use')."""
    app = make_app(size=(64, 40))
    assert app.set_params({"render_scale": "quarter"})
    assert app.step()
    assert app.set_params({"render_scale": "full", "view": "atmosphere"})
    assert app.step()
    assert app.renderer.last_values["view"] == "atmosphere" and app.overlay_lines() == []


def test_a_program_first_built_after_a_size_change_is_trial_drawn_with_the_new_frame(ctx):
    """The live window's frame budget switches render scale and size between frames; the present
    program of the new scale (UPSAMPLE=1) is built, and trial-drawn, in the frame that switches. The
    trial bound the frame before's textures, released by the switch (AttributeError: InvalidObject)."""
    from playground.render.renderer import Renderer
    from helpers.render import fast_values

    renderer = Renderer(ctx, frame_limit_s=60.0)  # every rebuilt program is trial-drawn, none refused
    renderer.render(fast_values(), (32, 18))
    renderer.render(fast_values(render_scale="quarter"), (48, 27))
    assert renderer.history_length == 1
