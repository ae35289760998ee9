"""One steady-state frame of a preset at 640x360 under the defaults before and after the fast rungs became
defaults, in one process, interleaved, each case a renderer of its own with its window filled first.

    taskset -c 0 env LP_NUM_THREADS=1 python3 benchmarks/default_cost.py [--preset NAME] [--rounds N]
    python3 benchmarks/default_cost.py --moving --size 1280x720 --level -1   # the window's coarsest level, moving
    python3 benchmarks/default_cost.py --set ms_model=table   # "old" the preset as it is, "new" with the values

"old" is the preset with ``light_volume`` off (the default before it was on: CHANGELOG.md), "+space" with
``space_skipping`` on besides (which measured no gain here and stays off), "new" the preset as it is;
"+upscale" adds ``temporal_upscale``, which the motion measure keeps off
(docs/performance.md, "The picture in motion"). Prints the median of each and the ratio to "old".
``--moving`` orbits the camera by a quarter of a degree a frame, as a drag does (the window reprojects,
and whatever follows the camera is made again); ``--level I`` renders the frame budget's level I of the
values (playground/window/budget.py: 0 the values' own, -1 the coarsest) at its share of ``--size``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from playground import presets, schema
from playground.options import parse_size
from playground.window.budget import levels
from playground.window.camera import orbit_vector
from playground.probe import context
from playground.render.renderer import Renderer
from playground.render.upscale import frames_to_converge

CASES = {
    "old": {"light_volume": False},
    "+space": {"light_volume": False, "space_skipping": True},
    "new": {},
    "new+space": {"space_skipping": True},
    "+upscale": {"temporal_upscale": True},
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default=presets.DEFAULT_PRESET)
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--moving", action="store_true", help="orbit the camera a quarter of a degree a frame")
    parser.add_argument("--level", type=int, default=0, help="the frame budget's level (0: the values' own)")
    parser.add_argument("--set", nargs="+", metavar="NAME=VALUE",
                        help="measure the preset as it is (old) against it with these values (new)")
    args = parser.parse_args()
    if args.set:
        CASES.clear()
        CASES.update({"old": {}, "new": schema.parse_assignments(args.set)})
    window = parse_size(args.size)
    ctx = context()
    base = presets.values_for(args.preset)
    cases = {}
    for name, changes in CASES.items():
        values = schema.override(base, changes, "bench")
        level = levels(values)[args.level]
        cases[name] = (level.apply(values), Renderer(ctx))
    size = level.size(window)

    def posed(values, i):
        if not args.moving:
            return values
        pos, target = (np.array(values[k], dtype=np.float64) for k in ("camera_position", "camera_target"))
        moved = target + orbit_vector(pos - target, 0.25 * i, 0.0)
        return {**values, "camera_position": tuple(float(c) for c in moved)}

    frame = {}
    for name, (values, r) in cases.items():  # compile, bake, fill the window
        for k in range(frames_to_converge(values)):
            r.render(posed(values, k), size, frame=k)
        r.read()
        frame[name] = frames_to_converge(values)
    times = {name: [] for name in cases}
    for i in range(args.rounds):
        names = list(cases)
        for name in names[i % len(names):] + names[:i % len(names)]:
            values, r = cases[name]
            ctx.finish()
            start = time.perf_counter()
            r.render(posed(values, frame[name]), size, frame=frame[name])
            r.read()
            times[name].append(time.perf_counter() - start)
            frame[name] += 1
    old = statistics.median(times["old"])
    renderer = ctx.info.get("GL_RENDERER", "")
    what = f"level {args.level}: {level.label()}, " + ("moving" if args.moving else "still")
    print(f"{args.preset}, {size[0]}x{size[1]} ({what}), {renderer}, medians of {args.rounds} interleaved rounds:")
    for name, t in times.items():
        ms = statistics.median(t) * 1e3
        print(f"  {name:>9}: {ms:7.1f} ms  ({ms / (old * 1e3):.3f}x old; {min(t) * 1e3:.1f}-{max(t) * 1e3:.1f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
