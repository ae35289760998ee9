"""What the sky and the ground behind the clouds cost a frame, against another revision, A/B in one process.

The background pass (render/background.frag) is cached: a still view evaluates the sky, the ground and the
air to it once, and the present pass fetches it. This script times, per frame, the present pass and the
background pass (when it runs) of this tree against the present pass of a baseline tree (another revision's
``playground/render/frame.py`` and ``glsl/``, e.g. ``git archive main | tar -x -C /tmp/main``), each draw between
two glFinish calls, two renderers interleaved frame by frame (their order swapped each round), so that
other work on the machine slows both alike. At a still view (the window's frames, camera fixed) and with the
camera moving (a pan of 20 m a frame), for render_scale full and quarter and temporal upscaling, at
640x360 and 1280x720, on the default preset (cumulus).

Run: ``python3 benchmarks/background_cost.py BASELINE_DIR [rounds] [modes]`` (modes: a comma list of
full, quarter, upscale; default all); prints one row per case: the median
over the rounds of the baseline's present, this tree's present + background, and of the whole frames.
"""

from __future__ import annotations

import collections
import importlib.util
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # this tree's package, not an installed one
from playground import presets, schema  # noqa: E402
from playground.render.renderer import Renderer  # noqa: E402
from playground.probe import context  # noqa: E402

SIZES = ((640, 360), (1280, 720))
MODES = {"full": {"render_scale": "full"}, "quarter": {"render_scale": "quarter"},
         "upscale": {"temporal_upscale": True}}
PAN = 20.0  # metres a frame along x, the camera and its target together


def baseline_passes(root: Path):
    """The baseline's default_passes(), its frame.py loaded beside this package (the other modules are ours)."""
    spec = importlib.util.spec_from_file_location("playground._baseline_frame", root / "playground" / "frame.py")
    module = sys.modules[spec.name] = importlib.util.module_from_spec(spec)  # its dataclasses look it up
    spec.loader.exec_module(module)
    return module.default_passes


class PassClock:
    """Milliseconds per pass of the renderer's last frame, each draw between two glFinish calls."""

    def __init__(self, renderer: Renderer) -> None:
        self.spent: dict[str, float] = collections.defaultdict(float)
        draw = renderer.draw_pass
        ctx = renderer.ctx

        def timed(p, program, uniforms, fbo):
            ctx.finish()
            start = time.perf_counter()
            draw(p, program, uniforms, fbo)
            ctx.finish()
            self.spent[p.name] += (time.perf_counter() - start) * 1e3

        renderer.draw_pass = timed

    def frame(self, renderer: Renderer, values, size, frame: int) -> dict[str, float]:
        self.spent.clear()
        renderer.ctx.finish()
        start = time.perf_counter()
        renderer.render(values, size, frame=frame)
        renderer.ctx.finish()
        return {**self.spent, "frame": (time.perf_counter() - start) * 1e3}


def panned(values, frame: int):
    (x, y, z), (tx, ty, tz) = values["camera_position"], values["camera_target"]
    d = PAN * frame
    return schema.override(values, {"camera_position": (x + d, y, z), "camera_target": (tx + d, ty, tz)}, "bench")


def case(renderers, clocks, values, size, moving: bool, rounds: int) -> dict[str, list[dict[str, float]]]:
    """Per renderer, the timings of ``rounds`` frames after two of warm-up (compiles, tables, the window)."""
    times = {name: [] for name in renderers}
    for i in range(rounds + 2):
        names = list(renderers) if i % 2 else list(renderers)[::-1]
        for name in names:
            v = panned(values, i) if moving else values
            t = clocks[name].frame(renderers[name], v, size, i)
            if i >= 2:
                times[name].append(t)
    return times


def median(times, *passes) -> float:
    return statistics.median(sum(t.get(p, 0.0) for p in passes) for t in times)


def main(baseline: Path, rounds: int = 5, modes: tuple[str, ...] = tuple(MODES)) -> None:
    import playground

    ctx = context()
    print(f"this tree: {Path(playground.__file__).parent.parent}")
    renderers = {"baseline": Renderer(ctx, glsl_root=baseline / "glsl", passes=baseline_passes(baseline)()),
                 "this": Renderer(ctx)}
    clocks = {name: PassClock(r) for name, r in renderers.items()}
    print(f"medians of {rounds} frames, ms; baseline {baseline}")
    print(f"{'size':>9} {'mode':>8} {'camera':>7} | {'present (baseline)':>18} | {'present + background':>20} "
          f"{'(background)':>12} | {'frame (baseline)':>16} {'frame':>8}")
    for size in SIZES:
        for mode in modes:
            values = schema.override(presets.values_for(None), MODES[mode], "bench")
            for moving in (False, True):
                times = case(renderers, clocks, values, size, moving, rounds)
                old, new = times["baseline"], times["this"]
                print(f"{size[0]}x{size[1]:<4} {mode:>8} {'moving' if moving else 'still':>7} | "
                      f"{median(old, 'present'):18.1f} | {median(new, 'present', 'background'):20.1f} "
                      f"{median(new, 'background'):12.1f} | {median(old, 'frame'):16.1f} {median(new, 'frame'):8.1f}",
                      flush=True)
    for r in renderers.values():
        r.release()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python3 benchmarks/background_cost.py BASELINE_DIR [rounds]")
    main(Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 5,
         tuple(sys.argv[3].split(",")) if len(sys.argv) > 3 else tuple(MODES))
