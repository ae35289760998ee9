"""What the window keeps of its frames: screenshots asked for, and the history of frame times."""

from __future__ import annotations

import time
from collections import deque
from pathlib import Path
from typing import Callable

import numpy as np

from ..errors import PlaygroundError
from ..files import save_png
from ..files import display_path


class Screenshots:
    """Screenshots requested for the next frame, with or without the panel.

    ``message`` reports each one saved (or why it was not).
    """

    def __init__(self, message: Callable[[str, str], None]) -> None:
        self._message = message
        self._pending: list[tuple[Path | None, bool]] = []
        #: why the last screenshot failed (None: it did not)
        self.error: str | None = None

    def request(self, path: str | Path | None = None, *, panel: bool = True) -> None:
        """Save the next frame as a PNG (default: out/screenshots/playground-<time>.png)."""
        self._pending.append((Path(path) if path else None, panel))

    @property
    def want_scene(self) -> bool:
        return any(not panel for _, panel in self._pending)

    @property
    def want_shown(self) -> bool:
        return any(panel for _, panel in self._pending)

    def __bool__(self) -> bool:
        return bool(self._pending)

    def save(self, scene: np.ndarray | None, shown: np.ndarray | None) -> None:
        self.error = None
        for path, panel in self._pending:
            if path is None:
                path = Path("out/screenshots") / time.strftime("playground-%Y%m%d-%H%M%S.png")
            try:
                save_png(shown if panel else scene, path)
                self._message(f"screenshot {display_path(path)}", "info")
            except PlaygroundError as exc:
                self.error = str(exc)
                self._message(str(exc), "error")
        self._pending.clear()


class FrameTimes:
    """The last frames' times: (wall time, cpu ms, gpu ms, {pass: ms}) each, oldest first."""

    def __init__(self, length: int = 600) -> None:
        self.entries: deque = deque(maxlen=length)

    def add(self, start: float, timings: dict[str, float]) -> None:
        passes = {k: v for k, v in timings.items() if k != "frame"}
        gpu_ms = timings.get("frame", sum(passes.values()))
        self.entries.append((time.perf_counter(), (time.perf_counter() - start) * 1e3, gpu_ms, passes))
