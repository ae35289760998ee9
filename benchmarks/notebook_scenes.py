"""The tour's chapters as notebook scenes, one renderer shared by every scene (as now) against a renderer of
each scene's own (as before), interleaved in one process.

    python3 benchmarks/notebook_scenes.py [--rounds 3] [--size 48x27]

A round renders every chapter once each way; each way's first round also makes the programs the other way
then finds compiled (Mesa's cache), so the first round is left out of the medians.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from playground.notebook import Scene  # noqa: E402
from playground.teach import tour  # noqa: E402


def chapters_once(chapters, size, own: bool) -> float:
    start = time.perf_counter()
    for chapter in chapters:
        if own:
            Scene.release()  # the scene before this one leaves nothing behind: a renderer of its own
        Scene.from_defaults(size, **chapter.params).image()
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--size", default="48x27")
    args = parser.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))
    chapters = tour.load()
    times: dict[bool, list[float]] = {False: [], True: []}
    for _ in range(args.rounds + 1):
        for own in (True, False):
            times[own].append(chapters_once(chapters, size, own))
    for own, label in ((True, "a renderer a scene"), (False, "one shared renderer")):
        t = times[own][1:]
        print(f"{label:>20}: {len(chapters)} chapters at {args.size} in {', '.join(f'{x:.2f}' for x in t)} s "
              f"(median {statistics.median(t):.2f}; first round {times[own][0]:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
