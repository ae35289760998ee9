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

from pathlib import Path
from typing import Callable, Mapping, Sequence

from ..cache import key_text
from ..files import append_log, read_log, start_log


class TrialLog:
    """Trials of one search at ``path``; with ``resume``, the trials a matching log already holds."""

    def __init__(self, path: Path, key: Mapping, resume: bool = False) -> None:
        self.path, self.key = Path(path), key_text(key)
        self.known: dict[tuple[float, ...], float] = {}
        self.replayed = 0
        items = read_log(self.path, self.key, "holds the trials of another search") if resume else None
        if items is None:
            start_log(self.path, self.key, f"the trial log {self.path}")
            return
        for trial in items:
            try:
                self.known[tuple(map(float, trial["x"]))] = float(trial["score"])
            except (ValueError, KeyError, TypeError):
                continue

    def score(self, x: Sequence[float], compute: Callable[[], float]) -> float:
        """The score of the point ``x``: from the log, or computed and appended to it."""
        point = tuple(map(float, x))
        if point in self.known:
            self.replayed += 1
            return self.known[point]
        value = float(compute())
        append_log(self.path, {"x": list(point), "score": value})
        self.known[point] = value
        return value
