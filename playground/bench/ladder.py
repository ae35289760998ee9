"""The optimisation ladder, timed: ``playground bench``.

Renders one view once per rung of the talk's optimisation ladder (docs/technique.md,
section 4), in the talk's order, each rung adding one optimisation to the last:

``reference``
    short fixed steps (9 m), no optimisations: every noise, the light march and
    the lighting at every step through the layer, one frame, full resolution;
``early-exit``
    the march stops once the transmittance falls below ``early_exit_transmittance``;
``skip-low-density``
    cheap density first, long steps through empty space, a step back on entering
    cloud, and cheap samples in the light march beyond its first steps
    (``skip_empty``, ``skip_density``, ``empty_step_factor``, ``light_detail_steps``);
``temporal-aa``
    the unified temporal anti-aliasing (``taa_frames``, ``blue_noise``), which
    allows long steps (``step_size``);
``variable-step``
    steps that grow with distance (``step_growth``);
``half-resolution``, ``quarter-resolution``
    the clouds pass at half or a quarter of each side (``render_scale``);
``space-skipping``
    past the talk's ladder, back at full resolution: the march crosses the cells of a coarse map of
    upper bounds of the density in one step where they hold no cloud (``space_skipping``,
    playground/render/majorant.py), and the clouds pass leaves out the cells of its target whose rays all meet
    the ground before the layer (``ground_cull``, glsl/render/clouds_cells.vert);
``light-volume``
    the optical depth toward the sun past the light march's first steps read from a few slices
    through the layer, built once per change of the clouds or the sun (``light_volume``,
    playground/render/light_volume.py): the optimised full-resolution rung;
``temporal-upscaling``
    at a quarter of each side again, with everything above: one pixel of every 4x4 block marched
    per frame, the others reprojected from the history (``temporal_upscale``, playground/render/upscale.py).

A rung turns on its parameters at the values of the preset (and ``--set``); the
reference turns them all off. Every rung shares the preset's view, with
``max_distance`` capped where needed so that the reference's 9 m steps reach the
end of every ray within ``max_steps``, and ``max_steps`` set to that many.

For each rung the table gives the time of one frame of a still view (the median of the
timed frames after warm-up; with the N-frame window, the cost of one frame), the error of
its converged image (the window after N frames) against the reference's image (RMSE and
PSNR of the tone-mapped 8-bit image, in [0, 1]), and with ``--truth-spp`` the error of its
clouds' light against the path-traced truth of the same view (below). The timed frames go
round the rungs, one frame of each at a time, so that other work on the machine slows all
rungs alike (a fast rung's timed frame after an untimed one of its own: FAST_FRAME_MS); each
rung has a renderer of its own, so its cached passes (the atmosphere's tables, the cloud shadow
map) are built in its warm-up and kept, as in a window whose view
is still. One renderer for all rungs rebuilt them at every frame, since their programs
differ by the rungs' defines: at quarter resolution that timed 218 ms a frame, of which the
clouds, resolve and present passes took 40 (see run_ladder).

The error against the truth (``truth`` column, playground/truth/compare.py): the truth is traced
once at a quarter of each side (160x90 for 640x360) with ``--truth-spp`` samples and kept
in the truth cache; each rung's clouds' light before the air (``view = cloud-light``, the
window's mean in linear radiance) is averaged down to that size, and the column gives the
relative RMSE of the luminance's block means over the blocks with cloud (blocks a tenth
of the width: 16x16 at 160x90), as compare's ``final`` term. The reference's own error
is that of the lighting model, which no rung can go below.

The time of a frame is the GPU's. Where the driver's timer queries measure whole
passes it is theirs. Mesa's llvmpipe (a software rasteriser: its "GPU" is the
CPU) restarts a TIME_ELAPSED query's clock at every 64x64 tile it rasterises (the
begin is a command in every tile's bin), so a query there can read far less than
the pass took (a 256x256 pass: 1.0 s by query, 7.1 s by the clock); on llvmpipe
the time of a frame is the wall-clock time from one glFinish to the next around
it, the time the rasteriser works on it. Both are measured and printed.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .. import schema
from ..errors import PlaygroundError
from ..files import atomic_write
from ..render.upscale import frames_to_converge

#: The reference's step, the talk's 9 m.
REFERENCE_STEP = 9.0

#: A rung whose second frame takes less than this [ms] is fast: it warms up with a third, and each of
#: its timed frames follows one of its own, as in a window at a still view. The first frame
#: after another rung's pays for the caches that rung emptied: at 640x360 a temporal-upscaling frame
#: after a light-volume frame took 9.9 ms, the next 8.7 (medians of 12).
FAST_FRAME_MS = 500.0
#: A rung whose first frame, which compiles its programs, takes less than this [ms] renders a second
#: before it is judged fast or not.
WARM_UP_AGAIN_MS = 5000.0

#: What the reference turns off (and so what the rungs turn on).
REFERENCE = {
    "step_size": REFERENCE_STEP,
    "early_exit_transmittance": 0.0,
    "skip_empty": False,
    "taa_frames": 1,
    "blue_noise": False,
    "step_growth": 0.0,
    "lod": False,
    "render_scale": "full",
    "temporal_upscale": False,
    "space_skipping": False,
    "ground_cull": False,
    "light_volume": False,
}


@dataclass(frozen=True)
class Rung:
    """One rung: its name, what it adds, and the parameters it turns on (at the preset's values)."""

    name: str
    adds: str
    turns_on: tuple[str, ...] = ()
    #: values it sets itself rather than taking them from the preset
    sets: Mapping[str, Any] = field(default_factory=dict)


RUNGS: tuple[Rung, ...] = (
    Rung("reference", "short fixed steps, no optimisations"),
    Rung("early-exit", "stop below a transmittance", ("early_exit_transmittance",)),
    Rung("skip-low-density", "cheap density first, long steps through empty space",
         ("skip_empty", "skip_density", "empty_step_factor", "light_detail_steps")),
    Rung("temporal-aa", "N-frame window with blue-noise jitter, long steps", ("taa_frames", "blue_noise", "step_size")),
    Rung("variable-step", "steps grow with distance", ("step_growth",)),
    Rung("level-of-detail", "noise levels, detail and light steps by the pixel's footprint", ("lod",)),
    Rung("half-resolution", "clouds pass at half of each side", sets={"render_scale": "half"}),
    Rung("quarter-resolution", "clouds pass at a quarter of each side", sets={"render_scale": "quarter"}),
    Rung("space-skipping", "full resolution again; empty cells of a bound map crossed in one step, and the "
         "target's cells whose rays meet the ground left out", ("ground_cull",),
         sets={"render_scale": "full", "space_skipping": True}),
    Rung("light-volume", "the sun's optical depth past the first light steps from slices through the layer",
         sets={"light_volume": True}),
    Rung("temporal-upscaling", "a quarter of each side again; one pixel of every 4x4 block per frame, the rest "
         "reprojected", sets={"render_scale": "quarter", "temporal_upscale": True}),
)
RUNG_NAMES = tuple(r.name for r in RUNGS)


def view_limits(values: Mapping[str, Any]) -> tuple[float, int]:
    """(max_distance, max_steps) that let the reference's steps reach the end of every ray."""
    most = int(schema.BY_NAME["max_steps"].max)
    distance = min(float(values["max_distance"]), (most - 1) * REFERENCE_STEP)
    return distance, min(most, math.ceil(distance / REFERENCE_STEP) + 1)


def ladder(values: Mapping[str, Any], only: Sequence[str] | None = None) -> list[tuple[Rung, dict[str, Any]]]:
    """Each rung with its full parameter values: the reference, then one optimisation more per rung.

    ``only``: the rungs to keep besides the reference (each still holds every optimisation before it).
    """
    unknown = [name for name in only or () if name not in RUNG_NAMES]
    if unknown:
        raise PlaygroundError(f"--rungs {','.join(unknown)}: no such rung; the rungs are {', '.join(RUNG_NAMES)}")
    distance, steps = view_limits(values)
    current = schema.override(values, {**REFERENCE, "max_distance": distance, "max_steps": steps}, "bench")
    out = []
    for i, rung in enumerate(RUNGS):
        changes = {name: values[name] for name in rung.turns_on}
        current = schema.override(current, {**changes, **rung.sets}, "bench")
        if i == 0 or only is None or rung.name in only:
            out.append((rung, current))
    return out


def rmse(image: np.ndarray, reference: np.ndarray) -> float:
    """Root-mean-square error of two 8-bit images, on [0, 1]."""
    d = image.astype(np.float64) / 255.0 - reference.astype(np.float64) / 255.0
    return float(np.sqrt(np.mean(d * d)))


def psnr(error: float) -> float:
    """Peak signal-to-noise ratio in dB of an RMSE on [0, 1] (inf for identical images)."""
    return math.inf if error == 0.0 else -20.0 * math.log10(error)


def queries_time_whole_passes(ctx) -> bool:
    """False for Mesa's software rasterisers, whose timer queries time about one tile."""
    renderer = str(ctx.info.get("GL_RENDERER", "")).lower()
    return not any(name in renderer for name in ("llvmpipe", "softpipe", "swrast"))


@dataclass
class RungResult:
    rung: Rung
    values: dict[str, Any]
    ms: float          # the time of one frame, from the chosen clock
    wall_ms: float     # median wall-clock time between glFinish calls
    query_ms: float    # median sum of the passes' timer queries
    image: np.ndarray
    rmse: float = 0.0
    psnr_db: float = math.inf
    speedup: float = 1.0
    #: the clouds' light before the air, linear (h, w, 4) at the render size (with a truth only)
    cloud_light: np.ndarray | None = None
    #: relative RMSE of block-mean luminance against the path-traced truth (nan: not measured)
    truth_error: float = math.nan
    #: the truth's own noise over this rung's cloud blocks, the least error it can show (nan: not measured)
    truth_noise: float = math.nan

    def row(self) -> dict[str, Any]:
        """The JSON row: rung, step_size [m], ms, speedup, psnr_db (null for the reference),
        truth_error (null where not measured)."""
        return {
            "rung": self.rung.name,
            "step_size": float(self.values["step_size"]),
            "ms": round(self.ms, 4),
            "speedup": round(self.speedup, 2),
            "psnr_db": None if math.isinf(self.psnr_db) else round(self.psnr_db, 2),
            "truth_error": None if math.isnan(self.truth_error) else round(self.truth_error, 4),
        }


#: The terms added to the talk's model, at their neutral values: the talk's plain model
#: (scripts/term-cost prices the terms against it).
PLAIN_MODEL = {
    "coverage_shape": 0.0,
    "anvil_bias": 0.0,
    "detail_billow_height": 0.0,
    "curl_strength": 0.0,
    "powder": 0.0,
    "lod": False,
}


def time_frame(renderer, values: Mapping[str, Any], size: tuple[int, int], frame: int) -> tuple[float, float]:
    """One frame: (wall-clock ms from one glFinish to the next, the passes' timer queries in ms)."""
    ctx = renderer.ctx
    ctx.finish()
    start = time.perf_counter()
    renderer.render(values, size, frame=frame)
    ctx.finish()
    return (time.perf_counter() - start) * 1e3, renderer.timings.get("frame", math.nan)


def run_ladder(ctx, values: Mapping[str, Any], size: tuple[int, int], frames: int = 5,
               progress: Callable[[str], None] | None = None, truth_spp: int = 0,
               truth_cache: Path | None = None, warm_up_again_ms: float | None = None,
               fast_frame_ms: float | None = None, only: Sequence[str] | None = None,
               log=None) -> list[RungResult]:
    """Time every rung and measure its converged image against the reference's (and, with
    ``truth_spp``, its clouds' light against the path-traced truth).

    Each rung has a renderer of its own: its cached passes are built in its warm-up and
    kept, as at a still view. Each rung is warmed up first: its first frame compiles its
    programs and builds its tables; one under WARM_UP_AGAIN_MS takes a second, and a fast rung
    (FAST_FRAME_MS, judged by its last frame) a third. The timed frames then go round the rungs, one frame of each per round, so that a machine whose speed
    varies (other work on its cores) slows every rung alike; a fast rung's timed frame follows an
    untimed one of its own, so that it finds the caches as the frame before it left them, not as
    the rung before it did. Last, each rung renders a whole window (N frames): its converged image.
    ``warm_up_again_ms`` and ``fast_frame_ms`` default to WARM_UP_AGAIN_MS and FAST_FRAME_MS; ``only``
    keeps those rungs and the reference (:func:`ladder`). ``log`` (a :class:`playground.bench.log.BenchLog`)
    keeps each timed round and each converged image as they are made, and gives back those it holds.
    """
    from ..render.renderer import Renderer

    warm_up_again_ms = WARM_UP_AGAIN_MS if warm_up_again_ms is None else warm_up_again_ms
    fast_frame_ms = FAST_FRAME_MS if fast_frame_ms is None else fast_frame_ms

    if frames < 1:
        raise PlaygroundError(f"--frames {frames}: at least 1 timed frame per rung")
    use_queries = queries_time_whole_passes(ctx)
    tick = progress or (lambda name: None)
    rungs = ladder(values, only)
    renderers: list = []
    counts = [0] * len(rungs)
    timed: list[list[tuple[float, float]]] = [[] for _ in rungs]

    def one(i: int, changes: Mapping[str, Any] | None = None) -> tuple[float, float]:
        result = time_frame(renderers[i], {**rungs[i][1], **(changes or {})}, size, counts[i])
        counts[i] += 1
        tick(rungs[i][0].name)
        return result

    done = {k: t for k, t in (log.rounds if log is not None else {}).items() if k < frames and len(t) == len(rungs)}
    try:
        renderers.extend(Renderer(ctx, measure=True) for _ in rungs)
        fast = []
        for i in range(len(rungs) if len(done) < frames else 0):  # a warm-up only for rounds still to time
            wall, _ = one(i)  # it compiles the rung's programs (llvmpipe: at their first draw)
            if wall < warm_up_again_ms:
                wall, _ = one(i)
            fast.append(wall < fast_frame_ms)
            if fast[i]:
                one(i)
        for number in range(frames):
            if number in done:
                for i in range(len(rungs)):
                    timed[i].append(done[number][i])
                continue
            for i in range(len(rungs)):
                if fast[i]:
                    one(i)  # untimed: the caches back from the rung before
                timed[i].append(one(i))
            if log is not None:
                log.add_round(number, [timed[i][-1] for i in range(len(rungs))])
        results = []
        for i, (rung, rung_values) in enumerate(rungs):
            wall_ms = statistics.median(w for w, _ in timed[i])
            query_ms = statistics.median(q for _, q in timed[i])
            kept = log.image(rung.name, bool(truth_spp)) if log is not None else None
            if kept is None:
                # A window from frame 0: the image is the same however many frames the warm-up took.
                renderers[i].reset_history()
                counts[i] = 0
                for _ in range(frames_to_converge(rung_values)):
                    one(i)
                image, light = renderers[i].read(), None
                if truth_spp:
                    renderers[i].reset_history()
                    counts[i] = 0
                    for _ in range(frames_to_converge(rung_values)):
                        one(i, {"view": "cloud-light"})
                    light = renderers[i].read_float("resolved")
                if log is not None:
                    log.add_image(rung.name, image, light)
            else:
                image, light = kept
            results.append(RungResult(rung, rung_values, query_ms if use_queries else wall_ms, wall_ms, query_ms,
                                      image, cloud_light=light))
        if truth_spp:
            measure_truth(renderers[0], results, size, truth_spp, truth_cache)
    finally:
        for r in renderers:
            r.release()
    reference = results[0]
    for r in results:
        r.rmse = rmse(r.image, reference.image)
        r.psnr_db = psnr(r.rmse)
        r.speedup = reference.ms / r.ms if r.ms > 0 else math.inf
    return results


#: The truth is traced at the bench's size divided by this along each side.
TRUTH_DIVISOR = 4
#: Blocks of the truth's error: its width divided by this (16x16 pixels at 160x90).
TRUTH_BLOCKS_ACROSS = 10


def truth_size(size: tuple[int, int]) -> tuple[int, int]:
    return (max(size[0] // TRUTH_DIVISOR, 1), max(size[1] // TRUTH_DIVISOR, 1))


def measure_truth(renderer, results: list[RungResult], size: tuple[int, int], spp: int,
                  cache_dir: Path | None) -> None:
    """Each rung's ``truth_error``: its clouds' light, averaged down to the truth's size, against
    the truth traced there (compare's ``final`` term)."""
    from ..truth.compare import block_means, cached_truth_halves, cloud_blocks, errors

    tsize = truth_size(size)
    block = max(tsize[0] // TRUTH_BLOCKS_ACROSS, 1)
    halves, _ = cached_truth_halves(renderer, results[0].values, tsize, spp, cache_dir)
    halves = halves["final"]
    truth = 0.5 * (halves[0] + halves[1])
    for r in results:
        factor = max(r.cloud_light.shape[1] // tsize[0], 1)
        light = block_means(r.cloud_light, factor) if factor > 1 else r.cloud_light
        h, w = min(light.shape[0], truth.shape[0]), min(light.shape[1], truth.shape[1])
        light = light[:h, :w]
        cloud = cloud_blocks(light[..., 3], block)
        row = errors("final", light[..., :3], truth[:h, :w], cloud, (halves[0][:h, :w], halves[1][:h, :w]), block)
        r.truth_error, r.truth_noise = row.rmse, row.noise


def table(results: list[RungResult]) -> str:
    """The ladder as a plain-text table; the last two columns are the other clock's."""
    head = ("rung", "step size", "ms/frame", "speed-up", "PSNR dB", "RMSE", "truth", "wall ms", "query ms")
    rows = [head]
    for r in results:
        rows.append((
            r.rung.name,
            f"{r.values['step_size']:g} m",
            f"{r.ms:.2f}",
            f"{r.speedup:.1f}x",
            "-" if math.isinf(r.psnr_db) else f"{r.psnr_db:.2f}",
            f"{r.rmse:.4f}",
            "-" if math.isnan(r.truth_error) else f"{r.truth_error:.1%}",
            f"{r.wall_ms:.2f}",
            f"{r.query_ms:.2f}",
        ))
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths)))
             for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"


def describe(ctx, values: Mapping[str, Any], size: tuple[int, int], preset: str) -> str:
    distance, steps = view_limits(values)
    capped = "" if distance == float(values["max_distance"]) else (
        f" (the preset's {values['max_distance']:g} m, capped so that {REFERENCE_STEP:g} m steps reach the end of every ray)")
    clock = ("timer queries" if queries_time_whole_passes(ctx) else
             "wall clock between glFinish calls (this driver's timer queries restart at every tile they time)")
    return (f"playground bench: preset {preset}, {size[0]}x{size[1]}, {ctx.info.get('GL_RENDERER', '?')}, "
            f"{os.cpu_count()} CPUs\n"
            f"view: max_distance {distance:g} m{capped}, max_steps {steps}; time per frame: {clock}\n")


def bench_log(ctx, values: Mapping[str, Any], size: tuple[int, int], frames: int, truth_spp: int,
              only: Sequence[str] | None, out_dir: Path, resume: bool):
    """The run's log in ``out_dir`` (playground/bench/log.py), keyed by everything its results depend on;
    with ``resume``, what a killed run of the same bench left there (its temporaries removed)."""
    from ..files import remove_stale_temporaries
    from ..render.passes import default_passes
    from ..render.sources import sources_hash
    from .log import BenchLog

    rungs = ladder(values, only)
    key = {"name": "bench", "rungs": [[r.name, v] for r, v in rungs], "size": list(size), "frames": frames,
           "truth_spp": truth_spp, "shaders": sources_hash(default_passes(), [v for _, v in rungs]),
           "renderer": str(ctx.info.get("GL_RENDERER", ""))}
    if resume:
        for folder in (out_dir, out_dir / "resume"):
            remove_stale_temporaries(folder, max_age_s=0.0)  # a write the kill cut short
    return BenchLog(out_dir, json.loads(json.dumps(key, default=str)), resume)


def run_bench(args) -> int:
    """``playground bench``: print the ladder's table; write the JSON and each rung's image."""
    from tqdm import tqdm

    from ..truth.compare import truth_cache_dir
    from ..options import SPP_RANGE, parse_count, parse_size, values_from_args
    from ..gpu.context import headless_context
    from ..files import save_png

    values = values_from_args(args)
    size = parse_size(args.size)
    frames = int(args.frames)
    if frames < 1:
        raise PlaygroundError(f"--frames {frames}: at least 1 timed frame per rung")
    truth_spp = parse_count("--truth-spp", args.truth_spp, (0, SPP_RANGE[1]))
    out_dir = Path(args.out_dir)
    with headless_context(args.backend) as ctx:
        preset = args.preset or "cumulus"
        sys.stdout.write(describe(ctx, values, size, preset))
        sys.stdout.flush()

        # Frames per rung: a warm-up of 1 to 3, the timed ones, and a window for the image (and one
        # for its clouds' light, with a truth).
        # (a fast rung renders an untimed frame before each timed one)
        only = [name.strip() for name in args.rungs.split(",") if name.strip()] if args.rungs else None
        total = sum(3 + 2 * frames + (2 if truth_spp else 1) * frames_to_converge(v) for _, v in ladder(values, only))
        with tqdm(total=total, desc="bench", unit="frame", file=sys.stderr, leave=False) as bar:
            def progress(name: str) -> None:
                bar.set_description(name)
                bar.update(1)

            log = bench_log(ctx, values, size, frames, truth_spp, only, out_dir, args.resume)
            results = run_ladder(ctx, values, size, frames, progress, truth_spp, truth_cache_dir(args.truth_cache),
                                 only=only, log=log)

    sys.stdout.write(table(results))
    if truth_spp:
        tw, th = truth_size(size)
        sys.stdout.write(f"truth: {tw}x{th}, {truth_spp} spp; its own noise {results[0].truth_noise:.1%}, the least "
                         "error a rung can show\n")
    for r in results:
        save_png(r.image, out_dir / f"{r.rung.name}.png")
    sys.stdout.write(f"images: {out_dir}/<rung>.png\n")
    if args.json:
        path = Path(args.json)
        atomic_write(path, (json.dumps([r.row() for r in results], indent=2) + "\n").encode(), what=f"--json {path}")
        sys.stdout.write(f"wrote {path}\n")
    return 0
