"""The window's recording: a clip of what it shows, started and stopped with F9 or the panel's button.

Frames are taken where the screenshots are (:mod:`playground.window.capture`): the clouds as the present
pass drew them, or the window as shown with the panel. They go, as they come, to a
:mod:`playground.render.clip` sink (an .mp4 where the video extra is installed, else numbered PNGs), so a
long recording never sits in memory; stopping finishes the file.

The window's frame rate is whatever the machine manages (a software rasteriser: a few frames a
second), so each frame is written as many times as the wall clock says, at :data:`FPS`: the clip
plays at the speed the window was watched at, whatever the frame rate.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Callable

import numpy as np

from ..render import clip
from ..errors import PlaygroundError
from ..files import display_path

#: frames per second of a recorded clip
FPS = 30
FOLDER = Path("out/recordings")


def default_path(stamp: str | None = None) -> str:
    """out/recordings/playground-<time>.mp4, or a folder of numbered PNGs without the video extra."""
    stamp = stamp or time.strftime("playground-%Y%m%d-%H%M%S")
    if clip.video_available():
        return str(FOLDER / f"{stamp}.mp4")
    return str(FOLDER / stamp / "frame_%04d.png")


class Recording:
    """One clip at a time; ``message`` reports it started, stopped or failed.

    ``clock`` gives the wall time in seconds (tests pass their own).
    """

    def __init__(self, message: Callable[[str, str], None], clock: Callable[[], float] = time.perf_counter,
                 fps: float = FPS) -> None:
        self._message = message
        self.clock = clock
        self.fps = fps
        self.path: str | None = None
        self.panel = True
        self.frames = 0  # frames written to the clip
        self._sink: clip.Sink | None = None
        self._start = 0.0

    @property
    def active(self) -> bool:
        return self.path is not None

    @property
    def want_scene(self) -> bool:
        return self.active and not self.panel

    @property
    def want_shown(self) -> bool:
        return self.active and self.panel

    def start(self, path: str | Path | None = None, *, panel: bool = True) -> None:
        """Record from the next frame: the window as shown (``panel``) or the clouds alone."""
        self.stop()
        self.path, self.panel, self.frames, self._sink = str(path or default_path()), panel, 0, None
        self._message(f"recording {display_path(Path(self.path))} (F9 stops)", "info")

    def toggle(self, path: str | Path | None = None, *, panel: bool = True) -> None:
        if self.active:
            self.stop()
        else:
            self.start(path, panel=panel)

    def add(self, scene: np.ndarray | None, shown: np.ndarray | None) -> None:
        """This frame, written as often as the clock has moved on by 1/fps since the clip began."""
        image = shown if self.panel else scene
        if not self.active or image is None:
            return
        image = self._fit(image)
        try:
            if self._sink is None:
                self._sink = clip.open_sink(self.path, self.fps, image.shape[1::-1], what=f"recording {self.path}")
                self._start = self.clock()
            # Frame k is due at k / fps; the millionth of a frame absorbs the clock's rounding
            # (100.1 - 100.0 is 0.0999999..., which would put frame 3 off by one frame).
            due = math.floor((self.clock() - self._start) * self.fps + 1e-6) + 1
            while self.frames < due:
                self._sink.add(image, self.frames)
                self.frames += 1
        except PlaygroundError as exc:  # a size change for a video, a folder that cannot be written
            self._message(str(exc), "error")
            self.stop()

    def _fit(self, image: np.ndarray) -> np.ndarray:
        """A video's sides must be even (yuv420p): an odd window loses its last row or column."""
        if Path(self.path).suffix.lower() in clip.FFMPEG_FORMATS:
            h, w = image.shape[:2]
            return image[:h - h % 2, :w - w % 2]
        return image

    def stop(self) -> None:
        """Finish the clip (nothing happens when none is recording)."""
        if not self.active:
            return
        path, sink, self.path, self._sink = self.path, self._sink, None, None
        if sink is None:
            self._message(f"recording {path}: stopped before any frame", "warning")
            return
        try:
            sink.close()
        except PlaygroundError as exc:
            self._message(str(exc), "error")
            return
        self._message(f"recorded {self.frames} frames to {display_path(Path(path))}", "info")
