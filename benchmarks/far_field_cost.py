"""The far cloud shadow map and the far field beyond the march against neither, at 640x360, in one process,
interleaved: the default preset and the overcast one, each still (the cached passes kept: the frame's
steady state) and with the wind blowing (time one second further each frame: the clouds move, so both
shadow maps and the tables that read them are made again every frame).

    python3 benchmarks/far_field_cost.py [--rounds N]
"""

from __future__ import annotations

import argparse
import statistics
import time

from playground import presets, schema
from playground.probe import context
from playground.render.renderer import Renderer

SIZE = (640, 360)
OFF = {"far_shadows": False, "far_field": False}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    ctx = context()
    cases = {}
    for preset in ("cumulus", "overcast"):
        for moving in (False, True):
            for far in (False, True):
                values = presets.values_for(preset)
                cases[(preset, moving, far)] = (schema.override(values, {} if far else OFF, "bench"), Renderer(ctx))
    for (preset, moving, far), (values, r) in cases.items():  # compile, bake, build the tables
        r.render(values, SIZE, time=0.0, frame=0)
        r.read()
    times = {key: [] for key in cases}
    for i in range(1, args.rounds + 1):
        keys = list(cases)
        for key in keys[i % len(keys):] + keys[:i % len(keys)]:
            values, r = cases[key]
            ctx.finish()
            start = time.perf_counter()
            r.render(values, SIZE, time=float(i) if key[1] else 0.0, frame=i)
            r.read()
            times[key].append(time.perf_counter() - start)
    for preset in ("cumulus", "overcast"):
        for moving in (False, True):
            old = statistics.median(times[(preset, moving, False)]) * 1e3
            new = statistics.median(times[(preset, moving, True)]) * 1e3
            print(f"{preset:>9} {'moving' if moving else 'still':>6}: without {old:7.1f} ms, with {new:7.1f} ms "
                  f"({new / old:.3f}x; medians of {args.rounds})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
