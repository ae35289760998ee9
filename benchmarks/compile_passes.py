"""llvmpipe with LLVM's optimisation passes (Mesa's default) against without them (``GALLIVM_PERF=nopt``, what
the test suite sets): the cold compile of the default frame's programs, the pixels, and the cost of a frame.

    python3 benchmarks/compile_passes.py [--rounds 3] [--size 640x360]

Each round runs one child process a setting, alternating, each with Mesa's shader cache disabled (the setting
is read once, when the driver loads, so it cannot change inside one process). A child times its first frame at
48x27 (almost all of it compiling), then the median of five frames at the size asked for, and writes its image.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SETTINGS = {"optimised": "", "nopt": "nopt"}


def child(size: tuple[int, int], out: str) -> None:
    sys.path.insert(0, str(ROOT / "tests"))
    from playground.probe import context
    from playground.render.renderer import Renderer
    from playground.schema import defaults

    values = defaults()
    r = Renderer(context())
    start = time.perf_counter()
    r.render(values, (48, 27))
    r.read()
    first = time.perf_counter() - start
    r.render(values, size)  # the targets of the size asked for
    r.read()
    frames = []
    for _ in range(5):
        start = time.perf_counter()
        r.render(values, size)
        image = r.read()
        frames.append(time.perf_counter() - start)
    np.save(out, image)
    print(json.dumps({"first_frame_s": first, "frame_s": statistics.median(frames)}))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))
    if args.child:
        child(size, args.child)
        return 0
    results: dict[str, list[dict]] = {name: [] for name in SETTINGS}
    images: dict[str, np.ndarray] = {}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(args.rounds):
            for name, flag in SETTINGS.items():
                out = os.path.join(folder, f"{name}.npy")
                env = {**os.environ, "GALLIVM_PERF": flag, "MESA_SHADER_CACHE_DISABLE": "true"}
                run = subprocess.run([sys.executable, __file__, "--size", args.size, "--child", out],
                                     env=env, capture_output=True, text=True, check=True)
                results[name].append(json.loads(run.stdout.strip().splitlines()[-1]))
                images[name] = np.load(out)
    for name, runs in results.items():
        first = ", ".join(f"{r['first_frame_s']:.2f}" for r in runs)
        frame = ", ".join(f"{r['frame_s'] * 1000:.0f}" for r in runs)
        print(f"{name:>9}: first frame (compiling) {first} s; a {args.size} frame {frame} ms")
    a, b = (images[n].astype(np.float64) for n in SETTINGS)
    print(f"largest pixel difference between the two: {np.abs(a - b).max():.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
