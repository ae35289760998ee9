"""The bench's work kept as it is made, so that a killed ``playground bench`` goes on with ``--resume``.

The log (``OUT_DIR/bench.log.jsonl``) is JSON lines: a first line with the key of the run (what its results
are a function of: the rungs' values, the size, the timed frames, the truth's samples, the shaders' content,
the GL renderer that timed it and the package version), then a line per timed round (every rung's frame
times of that round, appended and flushed before the next) and a line per rung whose converged image is
made; the image and its clouds' light are a cache entry of their own (``OUT_DIR/resume/RUNG.npz``, under the
same key), written before its line. A resumed run reads the rounds and images back, warms its rungs up again
(a warm-up is what makes the timed frames comparable, and it is not a result) and makes only the rest; the
truth is in the truth cache already. A log of another key, or a line a kill cut short, is not read.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from ..cache import Expect, key_text, read_entry, write_entry
from ..files import append_log, read_log, start_log


class BenchLog:
    def __init__(self, folder: Path, key: Mapping, resume: bool = False) -> None:
        self.folder = Path(folder)
        self.path = self.folder / "bench.log.jsonl"
        self.key = dict(key)
        self.text = key_text(key)
        #: round -> [(wall ms, query ms) per rung]
        self.rounds: dict[int, list[tuple[float, float]]] = {}
        #: rung names whose images the log holds
        self.images: set[str] = set()
        items = read_log(self.path, self.text, "is the log of another bench") if resume else None
        if items is None:
            start_log(self.path, self.text, f"the bench log {self.path}")
            return
        for item in items:
            try:
                if "round" in item:
                    self.rounds[int(item["round"])] = [(float(w), float(q)) for w, q in item["times"]]
                else:
                    self.images.add(str(item["image"]))
            except (ValueError, KeyError, TypeError):
                continue

    def _append(self, item: dict) -> None:
        append_log(self.path, item)

    def add_round(self, number: int, times: list[tuple[float, float]]) -> None:
        self._append({"round": number, "times": [list(t) for t in times]})
        self.rounds[number] = list(times)

    def _entry(self, rung: str) -> Path:
        return self.folder / "resume" / f"{rung}.npz"

    def add_image(self, rung: str, image: np.ndarray, cloud_light: np.ndarray | None) -> None:
        arrays = {"image": image} if cloud_light is None else {"image": image, "cloud_light": cloud_light}
        write_entry(self._entry(rung), {**self.key, "rung": rung}, arrays, required=True)
        self._append({"image": rung})
        self.images.add(rung)

    def image(self, rung: str, with_light: bool) -> tuple[np.ndarray, np.ndarray | None] | None:
        """A rung's image (and clouds' light) from the log, or None where it must be made again."""
        if rung not in self.images:
            return None
        expect = {"image": Expect(None, "uint8"), **({"cloud_light": Expect(None, "float32")} if with_light else {})}
        data = read_entry(self._entry(rung), {**self.key, "rung": rung}, expect)
        if data is None:
            return None
        return data["image"], data.get("cloud_light")
