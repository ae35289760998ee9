"""The ground as land or sea against the uniform ground, at 640x360, in one process, interleaved: the
background pass alone (GL timer queries), which draws the ground, and the whole frame, with the camera
moving a little every frame (the background and the view's tables are made again each frame, as in the
window while the view moves). Views: the default preset, and the sea seen from 300 m toward the sun.

    python3 benchmarks/ground_cost.py [--rounds N]
    python3 benchmarks/ground_cost.py --size 1280x720 --level -1   # the window's coarsest level, moving

``--level I`` renders the frame budget's level I of the values (playground/window/budget.py: 0 the values'
own, -1 the coarsest) at its share of ``--size``.
"""

from __future__ import annotations

import argparse
import statistics
import time

from playground import presets, schema
from playground.options import parse_size
from playground.probe import context
from playground.render.renderer import Renderer
from playground.window.budget import levels

VIEWS = {"cumulus": {}, "sea-view": {"camera_position": (-2500.0, 300.0, 0.0), "camera_target": (-2500.0, 200.0, -3000.0),
                                     "sun_azimuth": 0.0, "sun_elevation": 15.0}}
GROUNDS = ("uniform", "land", "sea")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--size", type=parse_size, default=(640, 360))
    parser.add_argument("--level", type=int, default=0, help="the frame budget's level (0: the values' own)")
    args = parser.parse_args()
    ctx = context()
    cases = {}
    for view, change in VIEWS.items():
        for ground in GROUNDS:
            values = schema.override(presets.values_for("cumulus"), {**change, "ground": ground}, "bench")
            level = levels(values)[args.level]
            cases[(view, ground)] = (level.apply(values), Renderer(ctx, measure=True))
    size = level.size(args.size)
    print(f"{size[0]}x{size[1]} (level {args.level}: {level.label()}), moving, medians of {args.rounds}:")
    for values, r in cases.values():  # compile, bake, build the tables
        r.render(values, size, time=0.0, frame=0)
        r.read()
    frame = {key: [] for key in cases}
    background = {key: [] for key in cases}
    for i in range(1, args.rounds + 1):
        keys = list(cases)
        for key in keys[i % len(keys):] + keys[:i % len(keys)]:
            values, r = cases[key]
            x, y, z = values["camera_position"]
            moved = schema.override(values, {"camera_position": (x + 5.0 * i, y, z)}, "bench")
            ctx.finish()
            start = time.perf_counter()
            r.render(moved, size, time=0.0, frame=i)
            r.read()
            frame[key].append(time.perf_counter() - start)
            background[key].append(r.timings.get("background", float("nan")))
    for view in VIEWS:
        base = statistics.median(frame[(view, "uniform")]) * 1e3
        for ground in GROUNDS:
            f = statistics.median(frame[(view, ground)]) * 1e3
            b = statistics.median(background[(view, ground)])
            print(f"{view:>9} {ground:>8}: frame {f:7.1f} ms ({f / base:.3f}x), background pass {b:6.2f} ms "
                  "")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
