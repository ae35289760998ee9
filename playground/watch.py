"""Polling file watcher for hot reload: cheap per frame, and never fooled by a half-written save.

The live window polls once per frame. A file is compared by its *stamp*
(modification time in ns, size, inode) against the stamp it had when it was
last used, so a poll is one ``os.stat`` per watched file and no thread, no
inotify and no platform code are needed.

A changed file is handed on only once it has *settled*: the watcher has seen
the same stamp and the same content (a hash of its bytes, taken only for a
changed file) for a quiet period. The file's own mtime is never trusted to say
that a write is over: a truncation may keep the old mtime, and a coarse or
distant clock (a network file system) says nothing about the last write. This
covers every way editors save:

- written in place: the stamp or the content changes; it is final once both
  stay the same for ``settle`` seconds. A file still being written keeps
  changing and is re-checked on the next poll, never compiled half-written.
  An *empty* file, which is what a save caught between its truncation and its
  write looks like, must stay empty for ``empty_grace`` seconds;
- written to a temporary file, then renamed over the old one: the inode
  changes in one atomic step, and the file is final after ``settle``;
- deleted, then created: while it is missing nothing happens; a file missing
  for ``missing_grace`` seconds is final (deleted), and the error that follows
  is shown rather than swallowed.

(glslViewer's ``src/main.cpp`` watcher skips files whose stat fails for the
same reason: a spurious reload mid-save.)
"""

from __future__ import annotations

import hashlib
import os
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping, Optional, Tuple

#: (mtime_ns, size, inode), or None for a file that cannot be stat'ed (missing, mid-rename)
Stamp = Optional[Tuple[int, int, int]]


def stamp(path: str | os.PathLike) -> Stamp:
    """The file's (mtime_ns, size, inode), or None when it cannot be stat'ed."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size, st.st_ino)


def _digest(path: str | os.PathLike) -> bytes | None:
    """A hash of the file's bytes, or None when it cannot be read."""
    try:
        with open(path, "rb") as f:
            return hashlib.blake2b(f.read(), digest_size=16).digest()
    except OSError:
        return None


@dataclass
class Settler:
    """Decides when a changed file is final (see the module docstring).

    Parameters
    ----------
    settle : seconds the same stamp and content must be seen before a file counts as saved.
    missing_grace : seconds a file must stay missing before it counts as deleted.
    empty_grace : seconds a file must stay empty before it counts as saved empty.
    clock : monotonic time source (injectable for tests).
    """

    settle: float = 0.05
    missing_grace: float = 0.3
    empty_grace: float = 0.3
    clock: Callable[[], float] = time.monotonic
    _seen: dict = field(default_factory=dict)  # path -> ((stamp, digest), monotonic time first seen)

    def settled(self, path: str, current: Stamp) -> bool:
        """Whether ``path`` with stamp ``current`` (from :func:`stamp`) is final."""
        now = self.clock()
        mark = (current, None if current is None else _digest(path))
        seen = self._seen.get(path)
        if seen is None or seen[0] != mark:
            self._seen[path] = (mark, now)
            first = now
        else:
            first = seen[1]
        if current is None:
            wait = self.missing_grace
        elif current[1] == 0:
            wait = self.empty_grace
        else:
            wait = self.settle
        return now - first >= wait

    def forget(self, path: str) -> None:
        self._seen.pop(path, None)


@dataclass
class FileWatcher:
    """Watches a set of files against the stamps they had when they were last used.

    ``baseline`` holds, per path, the stamp of the version in use; :meth:`poll`
    returns the paths whose current stamp differs from it and has settled, and
    :meth:`accept` records a new version as in use.
    """

    settler: Settler = field(default_factory=Settler)
    baseline: dict[str, Stamp] = field(default_factory=dict)

    def watch(self, paths: Iterable[str]) -> None:
        """Add paths, taking their current stamps as the versions in use."""
        for p in paths:
            p = str(p)
            if p not in self.baseline:
                self.baseline[p] = stamp(p)

    def unwatch(self, path: str) -> None:
        self.baseline.pop(str(path), None)
        self.settler.forget(str(path))

    def poll(self) -> dict[str, Stamp]:
        """Changed, settled files: path -> current stamp (not yet accepted)."""
        out = {}
        for path, old in self.baseline.items():
            current = stamp(path)
            if current != old and self.settler.settled(path, current):
                out[path] = current
        return out

    def accept(self, changes: Mapping[str, Stamp]) -> None:
        """Take these versions as in use (after acting on them)."""
        for path, current in changes.items():
            self.baseline[path] = current
            self.settler.forget(path)
