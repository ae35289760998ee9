"""``playground fit``: the multiple-scattering octaves' a, b, c (and the model's depth) fitted to the
path-traced truth.

The truth of each view is traced once (and kept in the truth cache, as ``playground compare``
keeps it); the real-time terms that a, b, c do not touch (single scattering, the diffuse
sunlight, the sky-lit ambient term and the transmittance) are rendered once too, so a trial
renders only the octaves (``view = multiple``, sun alone) and adds them up. The objective is the
final term's relative block-mean RMSE, its squares averaged over the views. The search is a
small Nelder-Mead simplex kept inside the schema's bounds (a handful of parameters and a few
dozen trials: no optimisation library is needed).

The ambient term is not fitted: the parameters that scale it (``sky_ambient_tint``, and without
the atmosphere ``ambient_color`` and ``ambient_strength``) light the truth's sky as well, so they
are the scene, not the approximation.

Reference: J. A. Nelder, R. Mead, "A simplex method for function minimization", The Computer
Journal 7, 1965.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .. import presets, schema
from .trials import TrialLog
from .compare import (BLOCK, Row, _resolved, cached_truth_halves, format_table, march_values, real_time_terms,
                      require_cloud, rows, truth_cache_dir)

#: The parameters fitted: Wrenninge's octaves. Schneider's powder is not: it darkens single
#: scattering as well, which is right against the truth (and which a trial does not render again).
FITTED = ("ms_a", "ms_b", "ms_c")
#: The parameters each ``ms_model`` adds to FITTED.
MODEL_FITTED = {"wrenninge": (), "slab": ("ms_slab_depth",), "escape": ("ms_escape_depth",)}


def fitted_names(values: Mapping[str, Any]) -> tuple[str, ...]:
    """The parameters fitted for the view's multiple-scattering model."""
    return FITTED + MODEL_FITTED[values["ms_model"]]


@dataclass
class View:
    """One view's truth and the real-time terms that the fitted parameters leave alone."""

    name: str
    values: dict
    size: tuple
    halves: dict
    fixed: dict
    block: int = BLOCK

    def rows(self, renderer, params: Mapping[str, float]) -> list[Row]:
        """compare's rows with ``params`` for the octaves: one real-time render."""
        octaves = _resolved(renderer, {**self.values, "render_mode": "real-time", "view": "multiple",
                                       "light_sources": "sun", **params}, self.size, 1)[..., :3]
        f = self.fixed
        sun = f["single"] + octaves + f["diffuse sun"]
        terms = {**f, "octaves": octaves, "sun": sun, "final": sun + f["ambient"]}
        return rows(terms, self.halves, self.block)


def prepare_view(renderer, name: str, values: Mapping[str, Any], size, spp: int, cache_dir: Path | None,
                 block: int = BLOCK) -> View:
    """The view's truth (traced or read from the cache) and its fixed real-time terms, converged."""
    marched = march_values(values, "converged")
    fixed = real_time_terms(renderer, marched, size)
    require_cloud(fixed["alpha"], block)  # before the truth is traced for nothing
    halves, _ = cached_truth_halves(renderer, values, size, spp, cache_dir)
    return View(name, marched, tuple(size), halves, fixed, block)


def final_error(table: Sequence[Row]) -> float:
    return next(r.rmse for r in table if r.term == "final")


def nelder_mead(f: Callable[[np.ndarray], float], x0: Sequence[float], lo: Sequence[float], hi: Sequence[float],
                step: float = 0.15, trials: int = 60) -> tuple[np.ndarray, float]:
    """The minimum of f found by a Nelder-Mead simplex in the box [lo, hi] (points clipped into it),
    after at most ``trials`` evaluations of f."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    clip = lambda x: np.clip(x, lo, hi)  # noqa: E731
    count = [0]

    def cost(x):
        count[0] += 1
        return f(clip(x))

    x0 = clip(np.asarray(x0, float))
    simplex = [x0] + [clip(x0 + step * (hi - lo) * e * (1 if x0[i] + step * (hi - lo)[i] <= hi[i] else -1))
                      for i, e in enumerate(np.eye(len(x0)))]
    scores = [cost(x) for x in simplex]
    while count[0] < trials:
        order = np.argsort(scores)
        simplex, scores = [simplex[i] for i in order], [scores[i] for i in order]
        centre = np.mean(simplex[:-1], axis=0)
        worst = simplex[-1]
        reflected = clip(centre + (centre - worst))
        fr = cost(reflected)
        if fr < scores[0]:
            expanded = clip(centre + 2.0 * (centre - worst))
            fe = cost(expanded)
            simplex[-1], scores[-1] = (expanded, fe) if fe < fr else (reflected, fr)
        elif fr < scores[-2]:
            simplex[-1], scores[-1] = reflected, fr
        else:
            contracted = clip(centre + 0.5 * (worst - centre))
            fc = cost(contracted)
            if fc < scores[-1]:
                simplex[-1], scores[-1] = contracted, fc
            else:  # shrink toward the best
                simplex = [simplex[0]] + [clip(simplex[0] + 0.5 * (x - simplex[0])) for x in simplex[1:]]
                scores = [scores[0]] + [cost(x) for x in simplex[1:]]
    best = int(np.argmin(scores))
    return clip(simplex[best]), float(scores[best])


def fit(renderer, views: Sequence[View], start: Mapping[str, float], trials: int = 60,
        report: Callable[[str], None] = lambda line: None, log: TrialLog | None = None) -> tuple[dict[str, float], float]:
    """The fitted parameters (fitted_names) and their objective: the mean square of the final RMSE over
    the views. With ``log``, each trial is kept as it is made, and a trial the log holds is not run again."""
    names = fitted_names(views[0].values)
    bounds = [(schema.BY_NAME[n].min, schema.BY_NAME[n].max) for n in names]

    def objective(x: np.ndarray) -> float:
        params = dict(zip(names, map(float, x)))

        def run() -> float:
            score = float(np.mean([final_error(v.rows(renderer, params)) ** 2 for v in views]))
            report("  " + " ".join(f"{k}={v:.3f}" for k, v in params.items()) + f"  final {np.sqrt(score):.1%}")
            return score

        return run() if log is None else log.score(x, run)

    x, score = nelder_mead(objective, [start[n] for n in names], [b[0] for b in bounds], [b[1] for b in bounds],
                           trials=trials)
    return dict(zip(names, map(float, x))), score


def search_key(renderer, views: Sequence[View], spp: int) -> dict:
    """What a fit's trials are a function of: each view's truth (its key) and block, and the real-time
    shaders that score a trial (not the number of trials: a longer search replays a shorter one's first)."""
    from .compare import truth_key

    return {"name": "fit", "views": [[v.name, truth_key(renderer, v.values, v.size, spp), v.block] for v in views],
            "real_time": renderer.sources_hash(*(v.values for v in views))}


def run_fit(args) -> int:
    from ..gpu.context import headless_context
    from ..options import SPP_RANGE, parse_count, parse_size, values_from_args
    from ..render.renderer import Renderer
    from .compare import BLOCK_RANGE

    size = parse_size(args.size)
    spp = parse_count("--spp", args.spp, SPP_RANGE)
    block = parse_count("--block", args.block, BLOCK_RANGE)
    trials = parse_count("--trials", args.trials, (1, 10000))
    names = args.preset or [presets.DEFAULT_PRESET]
    cache = truth_cache_dir(args.truth_cache)
    start = time.perf_counter()
    with headless_context(args.backend) as ctx:
        renderer = Renderer(ctx)
        views = []
        for ref in names:
            args.preset = ref
            views.append(prepare_view(renderer, presets.read(ref).name, values_from_args(args), size, spp, cache, block))
        before = {v.name: v.rows(renderer, {}) for v in views}
        initial = {n: float(views[0].values[n]) for n in fitted_names(views[0].values)}
        log = TrialLog(Path(args.log) if args.log else Path("out/fit") / f"{Path(args.out).stem}.trials.jsonl",
                       search_key(renderer, views, spp), resume=args.resume)
        fitted, _ = fit(renderer, views, initial, trials, report=print, log=log)
        if log.replayed:
            print(f"resumed: {log.replayed} trials read back from {log.path}")
        after = {v.name: v.rows(renderer, fitted) for v in views}
        renderer.release()
    for v in views:
        print(format_table(f"{v.name} before", before[v.name]))
        print(format_table(f"{v.name} after ", after[v.name]))
    print("fitted: " + ", ".join(f"{k} = {val:.3f}" for k, val in fitted.items()) +
          f"  ({size[0]}x{size[1]}, {block}x{block} blocks, {spp} spp, {time.perf_counter() - start:.0f} s)")
    args.preset = names[0]
    base = values_from_args(args)  # the first view's values with --set: the model fitted (ms_model) among them
    path = presets.save(args.out, {**base, **fitted}, f"{presets.read(names[0]).description} (octaves fitted to the "
                        f"path-traced truth: playground fit)", overwrite=True)
    print(f"wrote {path}")
    return 0
