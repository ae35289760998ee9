"""The GLSL expander with its per-process memo against without it (each call expanding every file anew),
interleaved in one process: the clouds pass's fragment shader with the schema's defines, as every renderer
of a process asks for it.

    python3 benchmarks/expand_memo.py [--rounds N]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from playground.gpu import sources  # noqa: E402
from playground.schema import defaults, defines as schema_defines, params_glsl  # noqa: E402

ENTRY = ROOT / "glsl" / "render" / "clouds.frag"
VIRTUAL = {"params.glsl": params_glsl()}


def _call(memo: bool, defines: dict) -> float:
    if not memo:
        sources._MADE.clear()
    start = time.perf_counter()
    sources.expand(ENTRY, roots=[ROOT / "glsl"], virtual=VIRTUAL, defines=defines, only_read=True)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=200)
    args = parser.parse_args()
    defines = schema_defines(defaults())
    _call(True, defines)
    times: dict[bool, list[float]] = {False: [], True: []}
    for k in range(2 * args.rounds):
        memo = k % 2 == 1
        times[memo].append(_call(memo, defines))
    for memo, label in ((False, "expanded anew"), (True, "held (files re-read)")):
        t = times[memo]
        print(f"{label:>21}: median {1e3 * statistics.median(t):.2f} ms a call over {len(t)} calls")
    return 0


if __name__ == "__main__":
    sys.exit(main())
