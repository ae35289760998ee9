"""The simulated weather's cost against weather = noise, at 640x360, in one process, interleaved A/B.

Each round renders one frame of each of three: ``noise``; ``simulated`` with the clock advancing one step a
frame (time_speed 60, one second a frame: a simulation step and a weather-map rebuild every frame, more than
live play at that speed); and ``simulated`` with the clock still (no step: the same clouds, so the
difference of the two simulated columns is the simulation's own cost; the noise column has other clouds).
The still frame saves more than the simulation: a frame whose clouds moved also redraws the cloud shadow map
and the tables that read it, as a noise frame with the wind does. So the script also times each pass's draws
(with a finish on each side) in advancing simulated frames: the simulation's own share is its two passes.
Run: ``python3 benchmarks/weather_cost.py [rounds]``.
"""

from __future__ import annotations

import sys
import time

from playground import presets, schema
from playground.render.renderer import Renderer
from playground.probe import context


def main(rounds: int = 6) -> None:
    ctx = context()
    modes = {m: schema.override(presets.values_for(None), {"weather": m.split("-")[0]}, "bench")
             for m in ("noise", "simulated", "simulated-still")}
    renderers = {m: Renderer(ctx) for m in modes}
    for m, r in renderers.items():  # warm up: compile, bake, catch the simulation up to the clock
        r.render(modes[m], (640, 360), time=0.0, frame=0)
    times = {m: [] for m in modes}
    for i in range(1, rounds + 1):
        order = list(modes)
        for m in order[i % 3:] + order[:i % 3]:
            ctx.finish()
            start = time.perf_counter()
            renderers[m].render(modes[m], (640, 360), time=0.0 if m.endswith("still") else float(i), frame=i)
            renderers[m].read()
            times[m].append(time.perf_counter() - start)
    med = {m: sorted(t)[len(t) // 2] for m, t in times.items()}
    steps = renderers["simulated"].pass_named("weather_state").steps_run
    print(", ".join(f"{m} {t * 1e3:.1f} ms" for m, t in med.items()) + f" (medians of {rounds} frames at 640x360); "
          f"the simulation's step and map: {100 * (med['simulated'] / med['simulated-still'] - 1):+.1f} % of a frame; "
          f"simulated against noise {100 * (med['simulated'] / med['noise'] - 1):+.1f} %; simulation steps {steps}")


def per_pass(rounds: int = 6) -> None:
    """Milliseconds per pass in advancing simulated frames, each draw timed between two finishes."""
    import collections

    ctx = context()
    renderer = Renderer(ctx)
    values = schema.override(presets.values_for(None), {"weather": "simulated"}, "bench")
    spent = collections.defaultdict(float)
    draw = Renderer.draw_pass

    def timed(self, p, program, uniforms, fbo):
        ctx.finish()
        start = time.perf_counter()
        draw(self, p, program, uniforms, fbo)
        ctx.finish()
        spent[p.name] += time.perf_counter() - start

    renderer.render(values, (640, 360), time=0.0)
    Renderer.draw_pass = timed
    try:
        for i in range(1, rounds + 1):
            renderer.render(values, (640, 360), time=float(i), frame=i)
    finally:
        Renderer.draw_pass = draw
    total = sum(spent.values())
    own = spent["weather_state"] + spent["weather_map"]
    print(", ".join(f"{k} {1e3 * t / rounds:.1f}" for k, t in spent.items()) + " ms a frame; "
          f"the simulation's passes {1e3 * own / rounds:.1f} ms, {100 * own / total:.1f} % of the frame")


if __name__ == "__main__":
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    main(rounds)
    per_pass(rounds)
