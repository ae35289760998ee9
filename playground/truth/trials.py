"""The trials of a search, kept as they are made, so that a killed ``playground fit`` goes on with
``--resume`` from where it stopped.

A log is a JSON-lines file: a first line with the key of the search (what its scores are a function of:
the views' truths and values, the block, the real-time shaders, the package version), then one line a
trial, its point and its score, appended and flushed to disk before the search goes on. A resumed
search replays its deterministic steps, and a point already in the log takes its score from there, so
that the result equals an uninterrupted run's. A log of another key, or a line a kill cut short, is not
read (the first with one line on stderr).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Callable, Mapping, Sequence

from ..cache import key_text
from ..files import atomic_write, display_path


class TrialLog:
    """Trials of one search at ``path``; with ``resume``, the trials a matching log already holds."""

    def __init__(self, path: Path, key: Mapping, resume: bool = False) -> None:
        self.path, self.key = Path(path), key_text(key)
        self.known: dict[tuple[float, ...], float] = {}
        self.replayed = 0
        if resume and self._read():
            return
        atomic_write(self.path, (json.dumps({"key": self.key}) + "\n").encode(), what=f"the trial log {self.path}")

    def _read(self) -> bool:
        try:
            lines = self.path.read_text().splitlines()
            head = json.loads(lines[0])["key"] if lines else None
        except (OSError, ValueError, KeyError, TypeError):
            head = None
        if head != self.key:
            if self.path.exists():
                print(f"playground: --resume: {display_path(self.path)} holds the trials of another search; "
                      "starting afresh", file=sys.stderr)
            return False
        for line in lines[1:]:
            try:
                trial = json.loads(line)
                self.known[tuple(map(float, trial["x"]))] = float(trial["score"])
            except (ValueError, KeyError, TypeError):
                continue  # the last line of a killed run, cut short
        return True

    def score(self, x: Sequence[float], compute: Callable[[], float]) -> float:
        """The score of the point ``x``: from the log, or computed and appended to it."""
        point = tuple(map(float, x))
        if point in self.known:
            self.replayed += 1
            return self.known[point]
        value = float(compute())
        with open(self.path, "a") as f:
            f.write(json.dumps({"x": list(point), "score": value}) + "\n")
            f.flush()
            os.fsync(f.fileno())
        self.known[point] = value
        return value
