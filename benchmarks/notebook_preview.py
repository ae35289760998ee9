"""The notebook's slider loop on this machine: the preview a change renders at once (320x180, a quarter of a
1280x720 scene) and the full picture once the slider rests, through :class:`playground.notebook.Scene` with
the default preset; and what that means for a teaching server.

    python3 benchmarks/notebook_preview.py [--rounds 3] [--json benchmarks/results/notebook.json]

Each round moves the coverage slider to new values (every picture a view no frame before it rendered; a coverage
change also remakes the cloud shadow map, the dearest change a slider makes) and times each preview, then the
full picture; a round's preview figure is its median.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground.notebook import Scene  # noqa: E402
from playground.notebook.sizes import scaled  # noqa: E402

SIZE = (1280, 720)
PREVIEW_SCALE = 0.25


def timed(scene: Scene, size) -> float:
    start = time.perf_counter()
    scene.image(size)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--changes", type=int, default=5)
    parser.add_argument("--json", help="write the results here")
    args = parser.parse_args()
    scene = Scene(size=SIZE)
    preview = scaled(SIZE, PREVIEW_SCALE)
    timed(scene, preview), timed(scene, SIZE)  # compile, bake the noise and make the targets once
    rounds = []
    for r in range(args.rounds):
        previews, fulls = [], []
        for k in range(args.changes):
            scene.set(coverage=0.3 + 0.05 * k + 0.01 * r)
            previews.append(timed(scene, preview))
        fulls.append(timed(scene, SIZE))
        rounds.append({"preview_ms": round(1000 * statistics.median(previews), 1), "full_s": round(fulls[0], 2)})
        print(f"round {r + 1}: preview {rounds[-1]['preview_ms']} ms at {preview[0]}x{preview[1]}, "
              f"full picture {rounds[-1]['full_s']} s at {SIZE[0]}x{SIZE[1]}")
    slowest = max(r["preview_ms"] for r in rounds) / 1000
    result = {
        "what": (f"the notebook's slider: a preview at {preview[0]}x{preview[1]} (a quarter of a {SIZE[0]}x{SIZE[1]} "
                 "scene, the default preset, its whole temporal window) rendered at once on each change, and the "
                 "full picture when the slider rests"),
        "command": "python3 benchmarks/notebook_preview.py --rounds 3 --json benchmarks/results/notebook.json",
        "machine": {"processor": f"{platform.machine()}, {os.cpu_count()} cores, no GPU",
                    "renderer": _renderer(scene), "memory": "24 GiB"},
        "load_average": f"{os.getloadavg()[0]:.1f}",
        "commit": subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                 text=True).stdout.strip(),
        "date": time.strftime("%Y-%m-%d"),
        "preview_size": f"{preview[0]}x{preview[1]}",
        "size": f"{SIZE[0]}x{SIZE[1]}",
        "changed": "coverage (it also remakes the cloud shadow map, the dearest change of a slider)",
        "rounds": rounds,
        "previews_per_s": round(1.0 / slowest, 1),
    }
    print(f"{result['previews_per_s']} previews a second (the slowest round), shared by the students dragging at once")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1) + "\n")
    return 0


def _renderer(scene: Scene) -> str:
    info = scene.renderer.ctx.info
    return f"Mesa {info['GL_RENDERER'].split(' (')[0]} ({info['GL_RENDERER'].split(' (', 1)[1]}"


if __name__ == "__main__":
    sys.exit(main())
