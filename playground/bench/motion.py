"""``playground motion``: the picture in motion, frame by frame, against the converged picture of each pose.

A scripted path moves the camera or the sun at a fixed simulated frame rate (``--fps``). Each
frame is rendered as the live window renders it: one :class:`~playground.render.renderer.Renderer`
whose temporal window carries over from frame to frame (reprojected where the camera moved), the
frame budget of :mod:`playground.window.budget` choosing each frame's level from this machine's
frame times (``--no-budget``: every frame at the values' own level, as on a GPU), and a frame at a
coarser level stretched to the output size as the window's blit stretches it (bilinear).

Each compared frame is measured against the converged image of its own pose (the values of that
frame rendered still, a whole temporal window in a renderer of its own), as 8-bit sRGB:

- **PSNR** per frame: the mean, the 5th percentile and the worst over the path;
- **ghosting**: the share of the previous compared pose's converged picture still in the frame
  (:func:`ghosting`, in percent): a history that outlives the move leaves the old picture behind
  (trails, doubled edges, a lagging sun), and that is the part of the frame's error that points
  from the current pose's picture toward the old one. A history never clamped to the current
  neighbourhood raises it (tests/bench/test_motion.py);
- **settled**: the PSNR of the frame :data:`SETTLE_S` seconds after the last move (the pose held);
- the frame times (wall clock between ``glFinish`` calls) and the budget's levels.

The converged images are cached (:mod:`playground.cache`) under the values, the size, the time, the
shaders' content, the host's Python (:func:`~playground.render.sources.host_hash`), the GL renderer and the
package version, so a second run of a path renders only
the moving frames; an edit of any shader the frames read misses.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from .. import schema
from ..cache import Expect, cached_array
from ..errors import PlaygroundError
from ..schema import tidy
from ..files import atomic_write
from ..window.budget import FrameBudget
from ..window.camera import orbit_vector
from ..render.sources import host_hash
from .ladder import psnr, rmse

#: Seconds the last pose is held after the path: the "settled" frame is the last of them.
SETTLE_S = 0.5
#: Mean squared luminance change [8-bit levels^2] between two poses below which the ghost is not measured.
MIN_CHANGE = 0.25
#: The PSNR written for a frame identical to its converged image.
IDENTICAL_DB = 99.0
#: The --fps range.
FPS_RANGE = (1.0, 240.0)
#: Rec. 709 luminance weights.
LUMA = np.array([0.2126, 0.7152, 0.0722])


@dataclass(frozen=True)
class MotionPath:
    """A scripted move: ``at(values, s)`` gives the changed values at fraction s (0..1) of the path."""

    name: str
    doc: str
    seconds: float
    at: Callable[[Mapping[str, Any], float], dict[str, Any]]


def _vec(values: Mapping[str, Any], name: str) -> np.ndarray:
    return np.array(values[name], dtype=np.float64)


def _camera(position: np.ndarray, target: np.ndarray) -> dict[str, Any]:
    return {"camera_position": tuple(tidy(float(c)) for c in position),
            "camera_target": tuple(tidy(float(c)) for c in target)}


def _orbit(values: Mapping[str, Any], s: float) -> dict[str, Any]:
    pos, target = _vec(values, "camera_position"), _vec(values, "camera_target")
    return _camera(target + orbit_vector(pos - target, 20.0 * s, 0.0), target)


def _fly_through(values: Mapping[str, Any], s: float) -> dict[str, Any]:
    pos, target = _vec(values, "camera_position"), _vec(values, "camera_target")
    low = min(float(pos[1]), float(values["cloud_bottom"]) - 300.0)
    high = float(values["cloud_top"]) + 300.0
    height = max(low + (high - low) * s, 1.0)
    moved = np.array([pos[0], height, pos[2]])
    return _camera(moved, moved + (target - pos))


def _sun_sweep(values: Mapping[str, Any], s: float) -> dict[str, Any]:
    start = float(values["sun_elevation"])
    return {"sun_elevation": start + (5.0 - start) * s, "sun_azimuth": (float(values["sun_azimuth"]) + 30.0 * s) % 360.0}


def _fast_pan(values: Mapping[str, Any], s: float) -> dict[str, Any]:
    pos, target = _vec(values, "camera_position"), _vec(values, "camera_target")
    return _camera(pos, pos + orbit_vector(target - pos, 90.0 * s, 0.0))


PATHS: dict[str, MotionPath] = {p.name: p for p in (
    MotionPath("orbit", "the camera circles its target by 20 degrees", 2.0, _orbit),
    MotionPath("fly-through", "the camera climbs through the layer, from its own height (or 300 m under the base) to 300 m over its top", 4.0,
          _fly_through),
    MotionPath("sun-sweep", "the sun sinks to 5 degrees and swings 30 degrees round", 2.0, _sun_sweep),
    MotionPath("fast-pan", "the camera turns 90 degrees in a second", 1.0, _fast_pan),
)}


def path_named(name: str) -> MotionPath:
    if name not in PATHS:
        raise PlaygroundError(f"--path {schema.clip(name)}: expected one of {', '.join(PATHS)}")
    return PATHS[name]


def poses(path: MotionPath, values: Mapping[str, Any], fps: float) -> Iterator[tuple[int, dict[str, Any], bool]]:
    """(frame, values, moving) of every frame: the path's frames, then SETTLE_S seconds holding its end.
    Every pose's values are checked against the schema (a path that leaves a range stops with one line)."""
    moving = max(2, round(path.seconds * fps) + 1)
    held = max(1, round(SETTLE_S * fps))
    for i in range(moving + held):
        s = min(i / (moving - 1), 1.0)
        changes = path.at(values, s) if s > 0.0 else {}  # the path starts at the values themselves
        yield i, schema.override(values, changes, f"--path {path.name}"), i < moving


def compared(frames: list[tuple[int, dict[str, Any], bool]], every: int) -> set[int]:
    """The frames measured against their pose's converged image: every ``every``-th moving one, and the last."""
    return {i for i, _, moving in frames if moving and i % every == 0} | {frames[-1][0]}


def luminance(image: np.ndarray) -> np.ndarray:
    """8-bit sRGB (h, w, 3) to luminance in 8-bit levels (the encoded values, as a viewer sees them)."""
    return image.astype(np.float64) @ LUMA


def ghosting(image: np.ndarray, reference: np.ndarray, before: np.ndarray) -> float:
    """The share of the earlier pose's converged picture ``before`` still in ``image`` whose own pose's is
    ``reference``: the least-squares coefficient a of the frame's error on the change between the poses,

        a = sum (L(image) - L(reference)) (L(before) - L(reference)) / sum (L(before) - L(reference))^2

    in luminance L. 0: the frame follows the move; 1: it still shows the picture before it. The window's
    noise is uncorrelated with the change and falls out of the sum. nan where the poses look alike."""
    now = luminance(reference)
    change = luminance(before) - now
    power = float(np.sum(change * change))
    if power < MIN_CHANGE * change.size:
        return math.nan
    return float(np.sum((luminance(image) - now) * change) / power)


def stretch(image: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """A coarser level's frame at the window's ``size``, bilinear, as the window's blit stretches it."""
    if image.shape[1::-1] == tuple(size):
        return image
    from PIL import Image

    return np.asarray(Image.fromarray(image).resize(tuple(size), Image.BILINEAR))


@dataclass
class DisplayClock:
    """The budget's clock: the time a window showing frames at ``fps`` would read. A frame lasts as long as
    it took to render, and no less than a display interval, so that the budget's hold (``hold_s``) passes as
    in the window at that rate, whatever the speed of the frames here; the budget times each frame by its
    render alone (``FrameBudget.plan(last_ms=...)``), which the display's wait would hide."""

    fps: float
    now: float = 0.0

    def read(self) -> float:
        return self.now

    def shown(self, ms: float) -> None:
        self.now += max(ms / 1e3, 1.0 / self.fps)


@dataclass
class FrameResult:
    frame: int
    moving: bool
    ms: float
    level: str
    psnr_db: float = math.nan
    ghost: float = math.nan


@dataclass
class MotionResult:
    path: str
    size: tuple[int, int]
    fps: float
    budget: bool
    frames: list[FrameResult] = field(default_factory=list)

    def measured(self) -> list[FrameResult]:
        """The moving frames compared with their pose's converged image."""
        return [f for f in self.frames if f.moving and not math.isnan(f.psnr_db)]

    def summary(self) -> dict[str, Any]:
        moving = self.measured()
        db = np.array([f.psnr_db for f in moving])
        ghosts = np.array([f.ghost for f in moving if not math.isnan(f.ghost)])
        ms = np.array([f.ms for f in self.frames[1:]])  # the first frame compiles the programs
        settled = self.frames[-1]
        levels: dict[str, int] = {}
        for f in self.frames:
            levels[f.level] = levels.get(f.level, 0) + 1
        r = lambda x: None if x is None or not math.isfinite(x) else round(float(x), 2)  # noqa: E731
        return {
            "path": self.path, "size": f"{self.size[0]}x{self.size[1]}", "fps": self.fps, "budget": self.budget,
            "frames": len(self.frames), "compared": len(moving),
            "psnr_mean_db": r(db.mean()) if db.size else None,
            "psnr_p5_db": r(np.percentile(db, 5)) if db.size else None,
            "psnr_worst_db": r(db.min()) if db.size else None,
            "ghost": r(ghosts.mean()) if ghosts.size else None,
            "settled_psnr_db": r(settled.psnr_db),
            "settled_after_s": SETTLE_S,
            "frame_ms_median": r(np.median(ms)) if ms.size else None,
            "frame_ms_p90": r(np.percentile(ms, 90)) if ms.size else None,
            "levels": levels,
        }


def converged_image(renderer, values: Mapping[str, Any], size: tuple[int, int], when: float) -> np.ndarray:
    """The converged image of one pose, rendered still in ``renderer`` (its window reset first), cached under
    the values, the size, the time, the shaders' content, the host's Python, the GL renderer and the version."""
    key = {"values": json.loads(json.dumps(dict(sorted(values.items())), default=str)), "size": list(size), "time": when,
           "shaders": renderer.sources_hash(values), "host": host_hash(),
           "gl": str(renderer.ctx.info.get("GL_RENDERER", ""))}

    def render() -> np.ndarray:
        renderer.reset_history()
        renderer.render_converged(values, size, time=when)
        return renderer.read()

    return cached_array("motion-converged", key, render, Expect((size[1], size[0], 3), "uint8"))


def run_motion(ctx, path: MotionPath, values: Mapping[str, Any], size: tuple[int, int], *, fps: float = 30.0,
               every: int = 1, budget: bool = True, when: float = 0.0,
               progress: Callable[[], None] | None = None, renderer_factory=None) -> MotionResult:
    """Render ``path`` frame by frame as the window does and compare every ``every``-th moving frame, and the
    settled one, with the converged image of its pose. The converged images are made first (or read from the
    cache), so that they never fall inside a timed frame or the budget's clock."""
    from ..render.renderer import Renderer

    make = renderer_factory or Renderer
    frames = list(poses(path, values, fps))
    wanted = compared(frames, every)
    still = make(ctx)
    try:
        references = {}
        for i, v, _ in frames:
            if i in wanted:
                references[i] = converged_image(still, v, size, when)
                if progress:
                    progress()
    finally:
        still.release()

    result = MotionResult(path.name, tuple(size), fps, budget)
    live = make(ctx)
    clock = DisplayClock(fps)
    plan = FrameBudget(clock=clock.read, enabled=budget)
    before = None
    try:
        ms = None
        for i, v, moving in frames:
            level = plan.plan(v, last_ms=ms)
            ctx.finish()
            start = time.perf_counter()
            live.render(level.apply(v), level.size(size), time=when, frame=i)
            ctx.finish()
            ms = (time.perf_counter() - start) * 1e3
            clock.shown(ms)
            plan.done(live.history_length >= int(v["taa_frames"]))
            row = FrameResult(i, moving, ms, level.label())
            if i in references:
                image = stretch(live.read(), size)
                row.psnr_db = min(psnr(rmse(image, references[i])), IDENTICAL_DB)
                if moving and before is not None:
                    row.ghost = 100.0 * ghosting(image, references[i], before)
                before = references[i]
            result.frames.append(row)
            if progress:
                progress()
    finally:
        live.release()
    return result


def table(results: list[MotionResult]) -> str:
    head = (f"{'path':<12} {'frames':>6} {'mean dB':>8} {'p5 dB':>7} {'worst':>7} {'ghost':>6} "
            f"{'settled':>8} {'ms med':>7} {'ms p90':>7}\n")
    lines = [head]
    for r in results:
        s = r.summary()
        f = lambda x, spec: "-" if x is None else format(x, spec)  # noqa: E731
        lines.append(f"{s['path']:<12} {s['frames']:>6} {f(s['psnr_mean_db'], '8.2f')} {f(s['psnr_p5_db'], '7.2f')} "
                     f"{f(s['psnr_worst_db'], '7.2f')} {f(s['ghost'], '6.2f')} {f(s['settled_psnr_db'], '8.2f')} "
                     f"{f(s['frame_ms_median'], '7.1f')} {f(s['frame_ms_p90'], '7.1f')}\n")
    return "".join(lines)


def run_motion_command(args) -> int:
    """``playground motion``: each path's table row; ``--json`` writes every path's summary and frames."""
    from tqdm import tqdm

    from ..gpu.context import headless_context
    from ..options import parse_bounded, parse_count, parse_size, values_from_args

    names = list(PATHS) if args.path == "all" else [n.strip() for n in args.path.split(",") if n.strip()]
    paths = [path_named(n) for n in names]
    values = values_from_args(args)
    size = parse_size(args.size)
    fps = parse_bounded("--fps", args.fps, FPS_RANGE, float, "frames per second")
    every = parse_count("--every", args.every, (1, 10000))
    total = 0
    for p in paths:
        frames = list(poses(p, values, fps))
        total += len(frames) + len(compared(frames, every))
    results = []
    with headless_context(args.backend) as ctx, \
            tqdm(total=total, desc="motion", unit="frame", file=sys.stderr, leave=False) as bar:
        for p in paths:
            bar.set_description(p.name)
            results.append(run_motion(ctx, p, values, size, fps=fps, every=every, budget=not args.no_budget,
                                      progress=lambda: bar.update(1)))
    sys.stdout.write(table(results))
    sys.stdout.write(f"{size[0]}x{size[1]} at {fps:g} simulated fps, budget {'off' if args.no_budget else 'on'}; "
                     f"PSNR against each pose's converged image, ghost = % of the previous pose's picture left in the frame, "
                     f"settled = {SETTLE_S:g} s after the last move\n")
    if args.json:
        out = Path(args.json)
        finite = lambda x: x if not isinstance(x, float) or math.isfinite(x) else None  # noqa: E731
        rows = [{**r.summary(), "per_frame": [{k: finite(x) for k, x in vars(f).items()} for f in r.frames]}
                for r in results]
        atomic_write(out, (json.dumps(rows, indent=2) + "\n").encode(), what=f"--json {out}")
        sys.stdout.write(f"wrote {out}\n")
    return 0
