"""The window's recording (F9): real GLFW windows on Xvfb, as in tests/window/test_app.py, with the
wall clock the recording reads replaced, so that how often each frame is written is known."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

pytestmark = pytest.mark.window


class Clock:
    """A wall clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_a_recording_writes_each_frame_as_often_as_the_clock_says(make_app, tmp_path):
    app = make_app(size=(96, 60))
    app.capture = True  # last_scene: the clouds of each frame, to compare with what was recorded
    clock = app.recording.clock = Clock()
    app.recording.start(tmp_path / "clip/f_%04d.png", panel=False)
    scenes = []
    # At 30 fps: the first frame at 0 s; 1/30 s later one more; 0.1 s (3/30) in, frames 2 and 3
    # (the window was slow: its frame is held for two); 0.11 s in, nothing new is due.
    for now in (0.0, 1 / 30, 0.1, 0.11):
        clock.now = 100.0 + now
        app.set_param("exposure", 1.0 + 2 * len(scenes))  # every window frame different
        assert app.step()
        scenes.append(app.last_scene)
    app.recording.stop()
    assert not app.recording.active and app.messages[-1][1].startswith("recorded 4 frames to ")
    files = sorted((tmp_path / "clip").iterdir())
    assert [f.name for f in files] == ["f_0000.png", "f_0001.png", "f_0002.png", "f_0003.png"]
    recorded = [np.asarray(Image.open(f)) for f in files]
    # The clip's frames are the window's clouds, exactly: frames 0, 1, 2, 2 (every window frame once,
    # the clock ignored: f_0003 was the 0.11 s frame; the window with its panel: f_0000 differed).
    for image, scene in zip(recorded, [scenes[0], scenes[1], scenes[2], scenes[2]]):
        assert image.shape == (60, 96, 3) and np.array_equal(image, scene)
    assert not np.array_equal(scenes[2], scenes[3])


def test_f9_records_the_window_with_its_panel_to_an_mp4(make_app, tmp_path, monkeypatch):
    """F9 as GLFW reports it (stubbed, as Xvfb has nobody to press it), an odd window cropped to
    even sides for H.264, and the clip read back by ffmpeg with the frame count the clock gave."""
    imageio = pytest.importorskip("imageio.v2", reason="the video tests need the test extra (imageio)")
    import glfw

    import playground.window.app as window
    from playground.window import recording
    from playground.files import display_path

    monkeypatch.setattr(recording, "FOLDER", tmp_path / "recordings")
    keys = set()
    monkeypatch.setattr(window.glfw, "get_key", lambda win, k: glfw.PRESS if k in keys else glfw.RELEASE)
    app = make_app(size=(97, 61))
    app.capture = True
    clock = app.recording.clock = Clock()
    keys.add(glfw.KEY_F9)
    assert app.step() and app.recording.active and app.recording.panel  # F9 pressed: recording starts
    keys.clear()
    shown = [app.last_frame]  # that frame is the clip's first, at 0 s
    for now in (0.05, 0.1):  # frames due: 2 (floor of 1.5 + 1), then 4
        clock.now = 100.0 + now
        assert app.step()
        shown.append(app.last_frame)
    keys.add(glfw.KEY_F9)
    assert app.step() and not app.recording.active  # pressed again: stopped
    (clip,) = (tmp_path / "recordings").iterdir()
    assert clip.suffix == ".mp4" and app.messages[-1][1] == f"recorded 4 frames to {display_path(clip)}"
    with imageio.get_reader(clip, format="FFMPEG") as reader:
        decoded = [frame for frame in reader]
    assert len(decoded) == 4 and all(f.shape == (60, 96, 3) for f in decoded)
    # Lossy, but each frame near the window as shown, panel included (mean |difference| measured
    # 2.0 to 2.5 levels; from the clouds alone, without the panel: 91 to 99).
    for image, reference in zip(decoded, [shown[0], shown[1], shown[2], shown[2]]):
        error = np.abs(image.astype(float) - reference[:60, :96]).mean()
        assert error < 8, error
