"""``playground train-ms``: the table of ``ms_model = table`` (playground/render/ms_table.py) fitted to a
truth set's training scenes, and judged on its held-out scenes.

The table's light at a pixel is linear in the table's nodes: the march sums, over its samples,
``T sigma_s rho E M(tau_sun, tau_below; mu_sun, coverage, g)``, and M is multilinear between nodes. The two
depths vary along a ray, so each of their nodes' share of every pixel is an image of its own: the clouds
pass renders them three at a time, one a channel, with a table that holds a 1 at three nodes (in every
layer) and 0 elsewhere (``Renderer.set_ms_basis``), weighed by the sunlight's luminance. mu_sun, the
coverage and g are a scene's own, so a node of theirs weighs those images by its hat weight at the
scene's values: B_k. With those, the real-time terms the table does not touch (single scattering: S; the
sky's ambient term: A) and the truth's terms, the fit is

    min_{w >= 0}  sum_scenes  1/n_j sum_blocks ((S + sum_k w_k B_k - T_sun) / mean(T_final))^2
                  + lambda ||D w||^2,

the block means of luminance over the blocks with cloud (compare's measure: a scene's error relative to
its truth's final mean, each scene weighing alike), D the second differences along each axis of the
table (a smooth table where few samples fall), non-negative by ``scipy.optimize.nnls`` (Lawson and
Hanson's active set: a well-kept solver of exactly this problem). lambda is chosen by five-fold
cross-validation over the training scenes. The held-out scenes never enter the fit.

Each scene's images are kept in ``DIR/features/`` under a key of its values, the size, the content of the
real-time shaders and the table's axes (playground.cache), so a second fit renders nothing.

Reference: C. L. Lawson, R. J. Hanson, "Solving Least Squares Problems", Prentice-Hall 1974, chapter 23.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from .. import __version__, schema
from ..errors import PlaygroundError
from ..files import atomic_write, display_path
from ..phase import asymmetry
from ..render import ms_table
from ..render.sources import host_hash
from .compare import CLOUD_TRANSMITTANCE, CONVERGED_MARCH, _resolved, block_means, luminance

#: compare's 16x16 blocks at 160x90 are 8x8 at the truth set's 80x45: the block is the view's 1/10 in width
BLOCK_SHARE = 10
LAMBDAS = (1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0)
#: The basis renders' temporal window: one frame each, its jitter (per pixel, blue noise) left to average
#: over a block's pixels, where a converged window of four cost four times as much (43 renders a scene)
BASIS_FRAMES = 1
FOLDS = 5


def block_for(size: Sequence[int]) -> int:
    """The block side that splits the view's width as compare's 16 pixels split 160."""
    return max(int(size[0]) // BLOCK_SHARE // 2 * 2, 1) if int(size[0]) >= 2 * BLOCK_SHARE else 1


def _rt(renderer, values: Mapping[str, Any], size, **changes) -> np.ndarray:
    return _resolved(renderer, {**values, **CONVERGED_MARCH, "render_mode": "real-time", **changes}, size, 1)


def scene_features(renderer, values: Mapping[str, Any], size, shape=ms_table.SHAPE) -> dict[str, np.ndarray]:
    """The real-time images of a scene, luminance: "single", "sky" (the ambient term), "octaves" (the default
    model's higher orders and its diffuse sunlight, for comparison), "alpha" (the transmittance) and
    "basis" (K, h, w), the light of depth node k (below, sun) with M = 1 there and 0 elsewhere (BASIS_FRAMES)."""
    table = {**values, "ms_model": "table"}
    default = {**values, "ms_model": "wrenninge"}
    depths = shape[3:]
    count = int(np.prod(depths))
    basis = []
    try:
        # The library's own table is never read: a set can be fitted before there is one.
        renderer.set_ms_basis(np.zeros((*shape, 3), np.float32))
        single = _rt(renderer, table, size, view="single", light_sources="sun")
        sky = _rt(renderer, table, size, view="ambient", light_sources="sky")
        octaves = (luminance(_rt(renderer, default, size, view="multiple", light_sources="sun"))
                   + luminance(_rt(renderer, default, size, view="ambient", light_sources="sun")))
        for first in range(0, count, 3):
            onehot = np.zeros((count, 3), np.float32)
            for c in range(min(3, count - first)):
                onehot[first + c, c] = 1.0
            renderer.set_ms_basis(np.broadcast_to(onehot.reshape(1, 1, 1, *depths, 3), (*shape[:3], *depths, 3)))
            image = _rt(renderer, {**values, "ms_model": "table", "taa_frames": BASIS_FRAMES}, size, view="multiple",
                        light_sources="sun")
            basis += [image[..., c] for c in range(min(3, count - first))]
    finally:
        renderer.set_ms_basis(None)
    return {"single": luminance(single), "sky": luminance(sky), "octaves": octaves,
            "alpha": single[..., 3].copy(), "basis": np.stack(basis).astype(np.float32)}


def features_key(renderer, values: Mapping[str, Any], size, shape) -> dict:
    """What a scene's images are a function of: the values, the size, the table's axes, the content of the
    real-time shaders and the host's Python that makes their inputs (the version joins it in the cache)."""
    frames = [{**values, **CONVERGED_MARCH, "render_mode": "real-time", "view": v, "ms_model": m}
              for v, m in (("single", "table"), ("ambient", "table"), ("multiple", "wrenninge"), ("ambient", "wrenninge"),
                           ("multiple", "table"))]
    return {"name": "ms-features", "values": json.loads(json.dumps(dict(sorted(values.items())), default=str)),
            "size": list(size), "shape": list(shape), "axes": ms_table.table_defines(), "frames": BASIS_FRAMES,
            "shaders": renderer.sources_hash(*frames), "host": host_hash()}


def cached_features(renderer, values, size, folder: Path, shape=ms_table.SHAPE) -> dict[str, np.ndarray]:
    from ..cache import Expect, cache_key, cached_entry

    key = features_key(renderer, values, size, shape)
    h, w = int(size[1]), int(size[0])
    image = Expect((h, w), None)
    expect = {"single": image, "sky": image, "octaves": image, "alpha": image,
              "basis": Expect((int(np.prod(shape[3:])), h, w), "float32")}
    return cached_entry(folder / f"{cache_key('ms-features', key)}.npz", key, expect,
                        lambda: scene_features(renderer, values, size, shape))


@dataclass
class SceneData:
    """One scene's block means over its blocks with cloud: the design rows and what they are measured by."""

    name: str
    split: str
    basis: np.ndarray      # (n, K): B_k, the table's nodes in its order
    fixed: np.ndarray      # (n,) S
    sky: np.ndarray        # (n,) A
    octaves: np.ndarray    # (n,) the default model's higher orders
    truth_sun: np.ndarray  # (n,)
    truth_final: np.ndarray
    halves_final: tuple[np.ndarray, np.ndarray]
    values: dict | None = None
    cloud: np.ndarray | None = None  # the blocks with cloud, the rows' order

    @property
    def scale(self) -> float:
        return max(float(self.truth_final.mean()), 1e-12)


def ray_weights(values: Mapping[str, Any], shape=ms_table.SHAPE) -> np.ndarray:
    """(n_mu, n_coverage, n_g): the scene's hat weights on the table's scene-wide nodes, as the shader's
    msTableSlices finds them (mu_sun the sine of the sun's elevation, g the phase function's asymmetry)."""
    x = ms_table.coordinates(0.0, 0.0, np.sin(np.radians(float(values["sun_elevation"]))), float(values["coverage"]),
                             asymmetry(values))
    w = [ms_table.node_weights(x[k], shape[k]) for k in range(3)]
    return np.einsum("a,b,c->abc", *w)


def scene_data(name: str, split: str, values: Mapping[str, Any], features: Mapping[str, np.ndarray],
               truth: Mapping[str, np.ndarray], block: int, shape=ms_table.SHAPE) -> SceneData | None:
    """The scene's blocks with cloud (None: it has none)."""
    cloud = block_means(features["alpha"], block) < CLOUD_TRANSMITTANCE
    if not cloud.any():
        return None

    def means(image):
        return block_means(image, block)[cloud]

    halves = tuple(means(luminance(truth[f"sun{k}"]) + luminance(truth[f"ambient{k}"])) for k in (0, 1))
    depths = np.stack([means(b) for b in features["basis"]], axis=1)  # (n, n_below * n_sun)
    basis = (ray_weights(values, shape).ravel()[None, :, None] * depths[:, None, :]).reshape(len(depths), -1)
    sun = 0.5 * (means(luminance(truth["sun0"])) + means(luminance(truth["sun1"])))
    return SceneData(name, split, basis, means(features["single"]), means(features["sky"]), means(features["octaves"]),
                     sun, 0.5 * (halves[0] + halves[1]), halves, dict(values), cloud)


def smoothness(shape: Sequence[int]) -> np.ndarray:
    """Second differences along each axis of a table of ``shape`` (rows: one difference each)."""
    index = np.arange(int(np.prod(shape))).reshape(shape)
    rows = []
    for axis in range(len(shape)):
        moved = np.moveaxis(index, axis, 0)
        for i in range(1, shape[axis] - 1):
            for a, b, c in zip(moved[i - 1].ravel(), moved[i].ravel(), moved[i + 1].ravel()):
                row = np.zeros(index.size)
                row[[a, b, c]] = (1.0, -2.0, 1.0)
                rows.append(row)
    return np.array(rows)


def solve(scenes: Sequence[SceneData], shape, lam: float) -> np.ndarray:
    """The non-negative table values of least error over ``scenes`` (the module's objective)."""
    try:
        from scipy.optimize import nnls
    except ImportError:
        raise PlaygroundError("train-ms: scipy is not installed (pip install 'cloud-playground[train]')") from None

    rows, target = [], []
    for s in scenes:
        weight = 1.0 / (s.scale * np.sqrt(len(s.fixed)))
        rows.append(s.basis * weight)
        target.append((s.truth_sun - s.fixed) * weight)
    a, y = np.concatenate(rows), np.concatenate(target)
    d = smoothness(shape)
    scale = float(np.mean(np.sum(a * a, axis=0))) or 1.0  # lambda per the design's mean column energy
    a = np.concatenate([a, np.sqrt(lam * scale) * d])
    y = np.concatenate([y, np.zeros(len(d))])
    w, _ = nnls(a, y, maxiter=50 * a.shape[1])
    return w


def final_error(s: SceneData, light: np.ndarray) -> float:
    """compare's final RMSE over the truth's mean with the higher orders ``light`` (block means)."""
    return float(np.sqrt(np.mean((s.fixed + light + s.sky - s.truth_final) ** 2)) / s.scale)


def truth_noise(s: SceneData) -> float:
    d = s.halves_final[0] - s.halves_final[1]
    return float(0.5 * np.sqrt(np.mean(d ** 2)) / s.scale)


def cross_validated(scenes: Sequence[SceneData], shape, lambdas=LAMBDAS, folds: int = FOLDS) -> tuple[float, dict]:
    """The lambda of least mean final error (the figure a held-out set is judged by) over ``folds`` folds of
    ``scenes``, and each one's."""
    scores = {}
    for lam in lambdas:
        errors = []
        for f in range(folds):
            train = [s for i, s in enumerate(scenes) if i % folds != f]
            test = [s for i, s in enumerate(scenes) if i % folds == f]
            w = solve(train, shape, lam)
            errors += [final_error(s, s.basis @ w) for s in test]
        scores[lam] = float(np.mean(errors))
    return min(scores, key=scores.get), scores


def summary(scenes: Sequence[SceneData], errors: Sequence[float]) -> dict:
    e = np.asarray(errors)
    return {"scenes": len(e), "mean": float(e.mean()) if e.size else float("nan"),
            "worst": float(e.max()) if e.size else float("nan"),
            "truth_noise": float(np.mean([truth_noise(s) for s in scenes])) if scenes else float("nan")}


def load_set(renderer, folder: Path, progress=None) -> tuple[list[SceneData], dict]:
    """Every traced scene of the set at ``folder`` with cloud, its features rendered or read from the cache."""
    manifest_path = folder / "manifest.json"
    try:
        manifest = json.loads(manifest_path.read_text())
        options, records = manifest["options"], manifest["scenes"]
    except (OSError, ValueError, KeyError) as e:
        raise PlaygroundError(f"--set {display_path(folder)}: no truth set there ({type(e).__name__}: {e}); "
                              "playground truth-set writes one") from None
    size = tuple(options["size"])
    block = block_for(size)
    out = []
    for i, (name, record) in enumerate(sorted(records.items())):
        try:
            with np.load(folder / "truth" / record["file"]) as data:
                truth = {k: data[k] for k in data.files if k != "__key__"}
        except (OSError, ValueError, KeyError) as e:
            print(f"playground: {name}: its truth is unreadable ({type(e).__name__}), left out", file=sys.stderr)
            continue
        values = schema.override(schema.defaults(), record["values"], f"{display_path(manifest_path)}: {name}")
        features = cached_features(renderer, values, size, folder / "features")
        data = scene_data(name, record["split"], values, features, truth, block)
        if data is not None:
            out.append(data)
        if progress:
            progress(i + 1, len(records))
    return out, {"size": list(size), "spp": options["spp"], "block": block,
                 "code": sorted({r["code"] for r in records.values()})}


def train(scenes: Sequence[SceneData], shape=ms_table.SHAPE, lambdas=LAMBDAS) -> tuple[np.ndarray, dict]:
    """The table fitted on the training scenes, and its figures on both splits (and the default model's)."""
    training = [s for s in scenes if s.split == "training"]
    held = [s for s in scenes if s.split == "held-out"]
    if len(training) < FOLDS:
        raise PlaygroundError(f"train-ms: {len(training)} training scenes with cloud; at least {FOLDS} are needed")
    lam, scores = cross_validated(training, shape, lambdas)
    w = solve(training, shape, lam)
    report = {"lambda": lam, "cross_validation": {f"{k:g}": v for k, v in scores.items()}}
    for split, group in (("training", training), ("held-out", held)):
        report[split] = {"table": summary(group, [final_error(s, s.basis @ w) for s in group]),
                         "wrenninge": summary(group, [final_error(s, s.octaves) for s in group]),
                         "per_scene": {s.name: {"table": final_error(s, s.basis @ w),
                                                "wrenninge": final_error(s, s.octaves),
                                                "truth_noise": truth_noise(s)} for s in group}}
    return w.reshape(shape).astype(np.float32), report


def judge(renderer, scenes: Sequence[SceneData], size, block: int) -> dict:
    """The library's own table as the clouds pass renders it (ms_model = table, its temporal window
    converged), on every scene: per split, the final error's summary and each scene's. A check of the whole
    path, the shader's inputs among it, where the fit's figures are its basis images' algebra."""
    report: dict = {}
    for s in scenes:
        image = _resolved(renderer, {**s.values, **CONVERGED_MARCH, "render_mode": "real-time", "ms_model": "table",
                                     "view": "multiple", "light_sources": "sun"}, size, 1)
        report.setdefault(s.split, {})[s.name] = final_error(s, block_means(luminance(image), block)[s.cloud])
    return {split: {**summary([s for s in scenes if s.split == split], list(errors.values())), "per_scene": errors}
            for split, errors in report.items()}


def run_train_ms(args) -> int:
    from ..gpu.context import headless_context
    from ..render.renderer import Renderer

    folder = Path(args.set)
    start = time.perf_counter()
    from tqdm import tqdm

    bar = tqdm(unit="scene", desc="train-ms", file=sys.stderr, disable=None)

    def progress(done: int, total: int) -> None:
        bar.total, bar.n = total, done
        bar.refresh()

    with headless_context(args.backend) as ctx:
        renderer = Renderer(ctx)
        try:
            try:
                scenes, options = load_set(renderer, folder, progress)
            finally:
                bar.close()
            if args.judge:
                judged = judge(renderer, scenes, options["size"], options["block"])
        finally:
            renderer.release()
    if args.judge:
        library = display_path(renderer.glsl_root / ms_table.TABLE_FILE)
        for split in ("training", "held-out"):
            if split in judged:
                j = judged[split]
                print(f"{split:>9}: {j['scenes']} scenes, final error mean {j['mean']:.1%}, worst {j['worst']:.1%} "
                      f"({library}, rendered)")
        if args.json:
            atomic_write(Path(args.json), (json.dumps({"table": library, **judged}, indent=1) + "\n").encode(),
                         what=f"--json {args.json}")
        return 0
    if not args.out:
        raise PlaygroundError("train-ms: --out FILE names the table it writes (or --judge, to measure the library's)")
    table, report = train(scenes)
    manifest = {"set": display_path(folder), **options, "version": __version__,
                "axes": {"mu_sun": {"nodes": table.shape[0], "range": [0.0, 1.0]},
                         "coverage": {"nodes": table.shape[1], "range": [ms_table.COVERAGE_MIN, 1.0]},
                         "g": {"nodes": table.shape[2], "range": [ms_table.G_MIN, 1.0]},
                         "tau_below": {"nodes": table.shape[3], "scale": ms_table.SCALES[1]},
                         "tau_sun": {"nodes": table.shape[4], "scale": ms_table.SCALES[0]}},
                **{k: v for k, v in report.items() if k not in ("training", "held-out")},
                **{split: report[split]["table"] for split in ("training", "held-out")},
                "wrenninge": {split: report[split]["wrenninge"] for split in ("training", "held-out")}}
    out = Path(args.out)
    atomic_write(out, ms_table.Table(table, manifest).write_json(), what=f"--out {out}")
    if args.json:
        atomic_write(Path(args.json), (json.dumps({"manifest": manifest, **report}, indent=1) + "\n").encode(),
                     what=f"--json {args.json}")
    for split in ("training", "held-out"):
        t, o = report[split]["table"], report[split]["wrenninge"]
        print(f"{split:>9}: {t['scenes']} scenes, final error mean {t['mean']:.1%}, worst {t['worst']:.1%} "
              f"(Wrenninge's octaves: {o['mean']:.1%}, {o['worst']:.1%}; the truth's noise {t['truth_noise']:.1%})")
    print(f"wrote {display_path(out)} (lambda {report['lambda']:g}, {time.perf_counter() - start:.0f} s)")
    return 0
