"""The live window: real GLFW windows on Xvfb, stepped frame by frame and read back.

Each test opens a small window (software rendering is slow), steps it with
``app.step()`` and reads the framebuffer: the clouds alone (``last_scene``) and
the window as shown, panel included (``last_frame``).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from playground import presets, schema
from playground.errors import PlaygroundError

from helpers.window import frames, move_pointer

pytestmark = pytest.mark.window


def cloud_fraction(image: np.ndarray, sky: np.ndarray, threshold: float = 12.0) -> float:
    """Fraction of pixels that differ from the clear-sky frame by more than ``threshold`` (0..255)."""
    return float((np.abs(image.astype(np.float64) - sky.astype(np.float64)).max(axis=2) > threshold).mean())


def clear_sky(app) -> np.ndarray:
    values = dict(app.values)
    app.set_param("coverage", 0.0)
    sky, _ = frames(app)
    app.values = values
    return sky


def test_the_window_draws_clouds_with_the_panel_over_them(make_app):
    import glfw

    app = make_app(size=(320, 200))
    scene, shown = frames(app, 2)
    # OpenGL 3.3 core, forward-compatible: the context macOS needs.
    assert glfw.get_window_attrib(app.window, glfw.OPENGL_PROFILE) == glfw.OPENGL_CORE_PROFILE
    assert glfw.get_window_attrib(app.window, glfw.OPENGL_FORWARD_COMPAT)
    assert app.ctx.version_code >= 330
    assert shown.shape == scene.shape == (200, 320, 3)

    sky = clear_sky(app)
    assert cloud_fraction(scene, sky) > 0.05, "no clouds drawn"

    # Outside the panel's windows the window shows the clouds exactly; inside, the panel.
    mask = np.zeros(scene.shape[:2], bool)
    for x, y, w, h in app.panel.rects.values():
        mask[int(y):int(np.ceil(y + h)), int(x):int(np.ceil(x + w))] = True
    assert mask.mean() > 0.2 and (~mask).mean() > 0.1
    assert np.array_equal(shown[~mask], scene[~mask])
    px, py, pw, ph = (int(v) for v in app.panel.rects["params"])
    inside = np.abs(shown[py:py + ph, px:px + pw].astype(int) - scene[py:py + ph, px:px + pw]).max(axis=2) > 8
    assert inside.mean() > 0.5, "the panel is not drawn over the clouds"
    assert app.overlay_lines() == []


def test_the_coverage_slider_empties_the_sky(make_app):
    """The slider's own path: a click at the slider's left end, then the setter it calls."""
    from imgui_bundle import imgui

    app = make_app(size=(400, 300))
    app.panel.query = "coverage"  # what the search box holds once "coverage" is typed into it
    scene, _ = frames(app, 1)
    sky = clear_sky(app)
    assert cloud_fraction(scene, sky) > 0.05
    assert set(app.panel.item_rects) == {p.name for p in schema.PARAMS if "coverage" in p.name}

    # A real click on the ImGui slider, at its left end: coverage goes to (about) 0. The button goes
    # to imgui directly, since Xvfb has no one to press it.
    x, y, w, h = app.panel.item_rects["coverage"]
    assert y + h < 290, "the coverage slider is off screen"
    move_pointer(app, x + 1, y + h / 2)
    frames(app)
    io = imgui.get_io()
    io.add_mouse_button_event(0, True)
    frames(app)
    io.add_mouse_button_event(0, False)
    empty, _ = frames(app)
    assert app.values["coverage"] < 0.02
    assert cloud_fraction(empty, sky) < 0.01

    # The setter every slider calls, directly: back to clouds, then an empty sky again.
    assert app.set_param("coverage", 0.6)
    assert cloud_fraction(frames(app)[0], sky) > 0.05
    assert app.set_param("coverage", 0.0)
    assert cloud_fraction(frames(app)[0], sky) < 0.01


def test_set_param_refuses_bad_values_and_keeps_the_old_one(make_app):
    app = make_app()
    before = dict(app.values)
    assert not app.set_param("coverage", 1.5)
    assert not app.set_param("cloud_top", 1000.0)  # below cloud_bottom
    assert app.values == before
    assert "cloud_top=1000 must be above cloud_bottom=1500" in app.messages[-1][1]
    with pytest.raises(PlaygroundError, match="unknown parameter 'coverag'"):
        app.set_param("coverag", 0.1)


def test_reset_per_parameter_and_per_group(make_app):
    app = make_app()
    app.set_param("coverage", 0.2)
    app.set_param("erosion", 0.9)
    app.set_param("sun_elevation", 5.0)
    app.reset_param("coverage")
    assert app.values["coverage"] == schema.BY_NAME["coverage"].default and app.values["erosion"] == 0.9
    app.reset_group("model")
    assert app.values["erosion"] == schema.BY_NAME["erosion"].default
    assert app.values["sun_elevation"] == 5.0  # another group


def test_camera_and_sun_controls(make_app):
    app = make_app()
    pos0, target0 = np.array(app.values["camera_position"]), np.array(app.values["camera_target"])
    app.camera.orbit(30.0, 0.0)
    pos1 = np.array(app.values["camera_position"])
    assert np.allclose(app.values["camera_target"], target0)
    assert np.linalg.norm(pos1 - target0) == pytest.approx(np.linalg.norm(pos0 - target0), rel=1e-4)
    assert not np.allclose(pos1, pos0)

    app.camera.zoom(2.0)  # toward the target
    assert np.linalg.norm(np.array(app.values["camera_position"]) - target0) < np.linalg.norm(pos1 - target0)

    pos2 = np.array(app.values["camera_position"])
    app.camera.fly(1.0, 0.0, 0.0, 1.0)  # W for a second: camera and target move together
    moved = np.array(app.values["camera_position"]) - pos2
    assert np.linalg.norm(moved) > 100.0
    assert np.allclose(np.array(app.values["camera_target"]) - target0, moved, atol=0.5)

    # Dragging the sun: it goes where the cursor points; the centre of the window is the view direction.
    w, h = app.window_size()
    app.camera.point_sun(w / 2, h / 2)
    pos, target = np.array(app.values["camera_position"]), np.array(app.values["camera_target"])
    d = (target - pos) / np.linalg.norm(target - pos)
    assert app.values["sun_elevation"] == pytest.approx(np.degrees(np.arcsin(d[1])), abs=0.05)
    assert app.values["sun_azimuth"] == pytest.approx(np.degrees(np.arctan2(d[0], -d[2])) % 360, abs=0.05)


def test_mouse_wheel_and_keys_reach_the_camera(make_app, monkeypatch):
    """The input path of a frame: the wheel through imgui's chained GLFW callback, drags and keys
    as GLFW reports them (Xvfb has nobody to press them, so GLFW's answers are stubbed)."""
    import ctypes

    import glfw
    from imgui_bundle import imgui

    import playground.window.app as window

    app = make_app(size=(400, 200))
    app.step()
    w, h = app.window_size()
    move_pointer(app, w - 20, h - 20)  # over the clouds, not the panel
    app.step()
    target = np.array(app.values["camera_target"])
    distance = lambda: np.linalg.norm(np.array(app.values["camera_position"]) - target)  # noqa: E731

    d0 = distance()
    imgui.backends.glfw_scroll_callback(ctypes.cast(app.window, ctypes.c_void_p).value, 0.0, 2.0)
    app.step()
    assert distance() == pytest.approx(d0 * 0.85 ** 2, rel=1e-3)

    held = {glfw.MOUSE_BUTTON_LEFT}
    monkeypatch.setattr(window.glfw, "get_mouse_button", lambda win, b: glfw.PRESS if b in held else glfw.RELEASE)
    pos0 = np.array(app.values["camera_position"])
    app.step()  # the press starts an orbit
    move_pointer(app, w - 60, h - 20)
    app.step()  # the drag turns it
    assert not np.allclose(app.values["camera_position"], pos0)
    assert np.allclose(app.values["camera_target"], target)
    held.clear()
    app.step()

    keys = {glfw.KEY_W}
    monkeypatch.setattr(window.glfw, "get_key", lambda win, k: glfw.PRESS if k in keys else glfw.RELEASE)
    before = np.array(app.values["camera_position"])
    app.step()
    assert np.linalg.norm(np.array(app.values["camera_position"]) - before) > 1.0  # flew forward
    keys = {glfw.KEY_SPACE}
    app.step()
    assert app.playing  # Space: play


def test_time_plays_pauses_and_drives_the_wind(make_app):
    app = make_app(size=(160, 100))
    app.set_param("wind_speed", 200.0)
    still, _ = frames(app, 2)
    assert app.time == 0.0  # paused
    app.playing, app.speed = True, 1000.0
    frames(app, 2)
    assert app.time > 1.0
    app.playing = False
    t = app.time
    moved, _ = frames(app)
    assert app.time == t
    assert np.abs(moved.astype(int) - still).max() > 20, "the wind did not move the clouds"


def test_debug_views_one_click_each(make_app):
    app = make_app(size=(160, 100))
    final, _ = frames(app)
    for view in ("coverage", "density"):
        assert app.set_param("view", view)
        image, _ = frames(app)
        assert np.abs(image.astype(int) - final).mean() > 10, view
    assert app.overlay_lines() == []


def test_minimise_and_resize_keep_running_and_keep_the_sliders(make_app, monkeypatch):
    import glfw

    app = make_app(size=(200, 120))
    frames(app)
    app.set_param("coverage", 0.35)
    values = dict(app.values)

    # Minimised: a 0x0 framebuffer. Nothing is drawn, nothing fails, nothing is lost.
    glfw.iconify_window(app.window)
    with monkeypatch.context() as m:
        m.setattr(app, "framebuffer_size", lambda: (0, 0))  # no window manager under Xvfb to iconify it
        for _ in range(3):
            assert app.step() is False
    glfw.restore_window(app.window)
    assert app.values == values

    # Resized: the clouds fill the new size.
    glfw.set_window_size(app.window, 240, 150)
    for _ in range(20):
        scene, shown = frames(app)
        if scene.shape == (150, 240, 3):
            break
    assert scene.shape == shown.shape == (150, 240, 3)
    assert scene.std() > 5  # a picture, not a cleared buffer
    assert app.values == values and app.overlay_lines() == []


def test_screenshot_with_and_without_the_panel(make_app, tmp_path):
    app = make_app(size=(240, 150))
    with_panel = app.screenshot(tmp_path / "with.png", panel=True)
    without = app.screenshot(tmp_path / "shots/without.png", panel=False)
    a, b = np.asarray(Image.open(with_panel)), np.asarray(Image.open(without))
    assert a.shape == b.shape == (150, 240, 3)
    x, y, w, h = (int(v) for v in app.panel.rects["params"])
    assert np.abs(a[y:y + h, x:x + w].astype(int) - b[y:y + h, x:x + w]).mean() > 10
    with pytest.raises(PlaygroundError, match="must be a .png file"):
        app.screenshot(tmp_path / "x.jpg")


def test_the_cost_is_measured_per_pass(make_app):
    app = make_app(size=(160, 100), measure=True)
    frames(app, 3)
    t, cpu_ms, gpu_ms, passes = app.history[-1]
    assert cpu_ms > 0 and gpu_ms > 0
    assert {"clouds", "present"} <= set(passes)
    assert all(v >= 0 for v in passes.values())


# -- presets ------------------------------------------------------------------------------------------

def test_a_saved_preset_loads_back_to_the_same_image(make_app, tmp_path):
    app = make_app(size=(160, 100))
    app.set_param("coverage", 0.3)
    app.set_param("sun_elevation", 12.0)
    app.set_param("sun_color", (1.0, 0.8, 0.6))
    app.frame = 0
    before, _ = frames(app)
    values = dict(app.values)
    path = app.save_preset(tmp_path / "mine", "my clouds")
    assert path == tmp_path / "mine.toml"
    saved = presets.read(path)
    assert saved.description == "my clouds"
    assert saved.params == {k: tuple(v) if isinstance(v, list) else v  # only what differs
                            for k, v in presets.changed(values).items()}
    assert {"coverage", "sun_elevation", "sun_color"} <= set(saved.params)

    app.load_preset("overcast")
    assert app.values != values
    frames(app)
    assert app.load_preset(path)
    assert app.values == values
    app.frame = 0
    after, _ = frames(app)
    assert np.array_equal(before, after)


def test_save_never_overwrites_unasked_and_a_failed_save_leaves_the_old_file(make_app, tmp_path, monkeypatch):
    app = make_app()
    path = tmp_path / "keep.toml"
    path.write_text('description = "old"\n[params]\ncoverage = 0.2\n')
    old = path.read_bytes()
    with pytest.raises(PlaygroundError, match="already exists; not overwritten"):
        app.save_preset(path)
    assert path.read_bytes() == old

    # Asked to overwrite, the write fails half-way (a full disk at fsync): the old file stays whole.
    def full_disk(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("playground.files.os.fsync", full_disk)
    with pytest.raises(PlaygroundError, match="No space left on device"):
        app.save_preset(path, overwrite=True)
    assert path.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.toml"]  # no temporary file left
    monkeypatch.undo()
    app.save_preset(path, "new", overwrite=True)
    assert presets.read(path).description == "new"


def test_unknown_keys_in_a_preset_are_reported(make_app, tmp_path):
    app = make_app()
    path = tmp_path / "typo.toml"
    path.write_text('description = "typo"\n[params]\ncoverag = 0.2\nerosion = 0.8\n')
    assert app.load_preset(path)
    assert app.session.unknown == ["coverag"]
    level, text, _ = app.messages[-1]
    assert level == "warning" and "unknown parameter 'coverag' (did you mean 'coverage'?)" in text
    assert app.values["erosion"] == 0.8


def frames_until(app, done, seconds: float = 5.0) -> None:
    """Frames until done() holds, for at most ``seconds`` of wall time."""
    end = time.perf_counter() + seconds
    while not done() and time.perf_counter() < end:
        frames(app)


def test_a_preset_with_a_wrong_value_changes_nothing_and_its_fix_applies_live(make_app, tmp_path):
    app = make_app(size=(160, 100))
    app.set_param("erosion", 0.9)  # a slider moved by hand
    values = dict(app.values)
    path = tmp_path / "bad.toml"
    path.write_text('description = "bad"\n[params]\ncoverage = 7.0\n')
    assert not app.load_preset(path)
    frames(app)
    assert app.values == values
    lines = app.overlay_lines()
    assert any(line.startswith("preset: ") and "bad.toml: coverage=7.0: out of range; allowed 0 .. 1" in line
               for line in lines), lines

    # The file is watched: the fix applies, the hand-moved slider keeps its value.
    path.write_text('description = "fixed"\n[params]\ncoverage = 0.25\n')
    # Frames for up to 5 s, not a count: a converged still view's frames are not rendered again and can
    # pass within the watcher's settle time.
    frames_until(app, lambda: not app.overlay_lines())
    assert app.overlay_lines() == []
    assert app.values["coverage"] == 0.25 and app.values["erosion"] == 0.9

    # An edit of one value applies that value only.
    app.set_param("sun_elevation", 20.0)
    path.write_text('description = "fixed"\n[params]\ncoverage = 0.25\nsigma_s = 0.08\n')
    frames_until(app, lambda: app.values["sigma_s"] == 0.08)
    assert app.values["sigma_s"] == 0.08 and app.values["sun_elevation"] == 20.0 and app.values["erosion"] == 0.9


def test_playground_run_opens_the_window_and_loops_until_it_is_closed(make_app, monkeypatch):
    """``playground run --preset NAME`` through the CLI: the main loop is ``while not should_close: step()``."""
    import playground.window.app as window
    from playground import cli

    opened = []
    real_init = window.App.__init__

    def init(self, **kwargs):
        real_init(self, **{**kwargs, "vsync": False})
        opened.append(self)

    monkeypatch.setattr(window.App, "__init__", init)
    monkeypatch.setattr(window.App, "should_close", property(lambda self: self.frame >= 2))
    assert cli.main(["run", "--preset", "overcast", "--size", "160x100"]) == 0
    (app,) = opened
    assert app.frame == 2 and app.session.path.name == "overcast.toml"
    assert app.values == presets.values_for("overcast")
    assert cli.main(["run", "--preset", "no-such-preset"]) == 2  # refused in one line, no window


def test_the_window_module_screenshot_command(display, tmp_path, monkeypatch):
    """``python -m playground.window --screenshot``: how docs/window.png is made."""
    import subprocess
    import sys

    out = tmp_path / "window.png"
    env = {**os.environ, "DISPLAY": display}
    result = subprocess.run([sys.executable, "-m", "playground.window", "--screenshot", str(out), "--size", "200x120",
                             "--frames", "1"], env=env, capture_output=True, text=True, timeout=120,
                            cwd=Path(__file__).resolve().parent.parent)
    assert result.returncode == 0, result.stdout + result.stderr
    assert np.asarray(Image.open(out)).shape == (120, 200, 3)


def test_the_frame_budget_coarsens_a_moving_view_and_refines_a_still_one(make_app):
    """A fake clock on which every frame takes 1 s (far over the 100 ms target): while the camera
    orbits the window renders the coarsest level (a quarter clouds pass into a quarter of the window,
    stretched); once still for the hold it renders at full quality again, and after taa_frames frames
    its image is the one the window showed at that view before the move."""
    app = make_app(size=(256, 160), adaptive=True)
    clock = [0.0]
    app.budget.clock = lambda: clock[0]
    n = app.values["taa_frames"]
    view = {name: app.values[name] for name in ("camera_position", "camera_target")}

    def frame(move=None):
        if move is not None:
            move()
        clock[0] += 1.0
        return frames(app)[0]

    before = [frame() for _ in range(n + 1)][-1]
    assert before.shape == (160, 256, 3) and app.budget.mode == "full quality"
    moving = [frame(lambda: app.camera.orbit(1.0, 0.0)) for _ in range(3)]
    # The first moving frame is at the predicted level (quarter, half of the window), the later ones at
    # the coarsest; without the budget they stay (160, 256).
    assert moving[-1].shape == (40, 64, 3)
    assert app.renderer._last.render_size == (16, 10)
    assert app.budget.status().startswith("moving: clouds quarter, tables quarter, background half, 1/4 of the window")
    frame(lambda: app.set_params(view))  # back where it started: the last move

    still = [frame() for _ in range(n)]  # each frame 1 s: the 0.25 s hold is past at the first
    assert still[0].shape == (160, 256, 3)
    assert app.budget.mode == "full quality" and app.renderer.history_length == n
    # Measured 0.0 (the same values and frames); the first still frame (one of the N) 1.2, the
    # coarsest level stretched 8.8.
    assert np.abs(still[-1].astype(float) - before).mean() < 0.5


def test_a_converged_still_view_is_shown_without_rendering_it_again(make_app):
    """Once a whole temporal window was rendered from the same values, size, time and painted layer, the
    window shows that scene and renders nothing (the pixels a new frame would draw are the same); any
    change, the clock playing or a path tracer refining renders again."""
    app = make_app(size=(96, 60))
    calls = []
    render = app.renderer.render
    app.renderer.render = lambda *a, **k: calls.append(a[1]) or render(*a, **k)
    n = app.values["taa_frames"]

    def converge() -> np.ndarray:
        image = [frames(app)[0] for _ in range(n + 1)][-1]
        count = len(calls)
        shown = [frames(app)[0] for _ in range(3)]
        assert len(calls) == count and all(np.array_equal(s, image) for s in shown)
        return image

    converge()
    count = len(calls)
    app.set_param("coverage", 0.3)
    frames(app)
    assert len(calls) == count + 1
    converged = converge()
    count = len(calls)
    # what a new frame would draw is the same: rendered again by force, the pixels do not change
    app._shown = None
    assert np.array_equal(frames(app)[0], converged) and len(calls) == count + 1
    app.playing, app.speed = True, 1.0
    frames(app, 2)
    assert len(calls) == count + 3
    app.playing = False
    app.set_param("render_mode", "path-traced")
    frames(app, n + 3)
    assert len(calls) == count + 3 + n + 3
