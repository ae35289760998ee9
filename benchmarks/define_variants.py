"""A define change of the frame with each stage compiled with every schema define (the old way) against
only the defines it reads (``expand(only_read=True)``), interleaved in one process on one renderer.

    HOME=$(mktemp -d) python3 benchmarks/define_variants.py     # an empty Mesa shader cache

Each variant is a define set no frame before it compiled, so every program it needs compiles cold.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from helpers.render import fast_values  # noqa: E402
from playground.gpu import programs  # noqa: E402
from playground.probe import context  # noqa: E402
from playground.render.renderer import Renderer  # noqa: E402

#: distinct define sets, taken in pairs: one for the old way, one for the new
VARIANTS = [dict(ms_octaves=n, lod=lod, phase_function=phase)
            for n in (2, 3, 5, 6) for lod in (False, True) for phase in ("hg", "draine")]


def main() -> int:
    real = programs.expand
    r = Renderer(context())
    r.render(fast_values(), (48, 27))  # the first frame: everything it needs, whatever the way
    r.read()
    times: dict[bool, list[float]] = {False: [], True: []}
    for k, changes in enumerate(VARIANTS):
        only_read = k % 2 == 1
        programs.expand = lambda *a, only_read_=only_read, **kw: real(*a, **{**kw, "only_read": only_read_})
        start = time.perf_counter()
        r.render(fast_values(**changes), (48, 27))
        r.read()
        times[only_read].append(time.perf_counter() - start)
    programs.expand = real
    r.release()
    for way, label in ((False, "every define"), (True, "the defines read")):
        t = times[way]
        print(f"{label:>17}: median {statistics.median(t):.2f} s a variant ({', '.join(f'{x:.2f}' for x in t)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
