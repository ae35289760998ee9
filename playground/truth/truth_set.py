"""``playground truth-set``: scenes drawn from one documented distribution, each one's path-traced truth
traced once, on as many machines as there are.

The distribution (:func:`draw_scene`; scene ``i`` of seed ``S`` draws from ``numpy.random.default_rng([S, i])``,
so a scene is the same whatever else the set holds):

=====================  ==========================================================================
coverage               uniform in [0.25, 1]
cloud_type             uniform in [0, 1] (stratus to cumulonimbus)
cloud_bottom           uniform in [300, 3000] m; the layer's depth uniform in [600, 4000] m
sun_elevation          uniform in [2, 70] degrees; sun_azimuth uniform in [0, 360)
droplet_diameter       log-uniform in [5, 30] um
phase_function         one of hg, two-lobe-hg, draine, jendersie-deon, equally likely
camera                 below the layer (0.4), inside it (0.2) or above it (0.4), looking at it
weather                noise (0.8) or simulated (0.2), the simulation's clock uniform in [06:00, 20:00)
=====================  ==========================================================================

Everything else is the default preset's. A quarter of the scenes are held out (a draw of
``default_rng([S, i, 1])`` below 0.25): a model is fitted on the training scenes and judged on the
others, which it never saw.

Each scene's truth is the one ``playground compare`` traces (its terms, two independent halves each), kept
as a cache entry under ``DIR/truth`` with compare's key: the values, the size, the samples, the content of
every shader file the truth's frames read and the package version. A second run traces only what is missing
or was made by other shaders (``--resume`` is the default behaviour: a killed run loses the scenes in
flight). ``DIR/manifest.json`` lists every scene: its values, seed, split, spp, the truth's noise (block and
per pixel, from the two halves), the share of paths cut short, the code hash and the seconds it took.

The work runs on Dask distributed: a ``LocalCluster`` of one single-threaded worker process per core by
default, each with its own headless context and renderer, or the cluster at ``--scheduler ADDRESS``. The
workers return the arrays and this process writes them, so the workers need no shared folder, only the same
package and shaders (a worker whose shaders differ is refused by its code hash). ``--serial`` traces in this
process, without Dask.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from .. import GLSL_ROOT, schema
from ..errors import PlaygroundError
from ..files import atomic_write, display_path
from .compare import (CONVERGED_MARCH, TERMS, TRUTH_TERMS, block_means, cloud_blocks, entry_halves, luminance,
                      truth_arrays, truth_entry, truth_halves)

#: the share of scenes held out of training
HELD_OUT = 0.25
PHASES = ("hg", "two-lobe-hg", "draine", "jendersie-deon")
#: --size and --spp defaults: the size compare measures at, and the samples that bring most scenes' block
#: noise to a few per cent there
DEFAULT_SIZE, DEFAULT_SPP = "160x90", "256"
BLOCK = 16


@dataclass(frozen=True)
class Scene:
    name: str
    seed: int
    index: int
    split: str  # "training" or "held-out"
    #: the values that differ from the default preset's (JSON types)
    changes: dict

    def values(self) -> dict[str, Any]:
        return schema.override(schema.defaults(), self.changes, f"truth-set scene {self.name}")


def draw_scene(seed: int, index: int) -> Scene:
    """Scene ``index`` of the set of ``seed``: the distribution of the module's table."""
    rng = np.random.default_rng([seed, index])
    bottom = float(rng.uniform(300.0, 3000.0))
    top = bottom + float(rng.uniform(600.0, 4000.0))
    camera = rng.choice(["below", "inside", "above"], p=[0.4, 0.2, 0.4])
    azimuth = float(rng.uniform(0.0, 2 * math.pi))  # of the view, not of the sun
    distance = float(rng.uniform(4000.0, 15000.0))
    if camera == "below":
        height, target_height = float(rng.uniform(50.0, max(bottom - 100.0, 60.0))), top
    elif camera == "inside":
        height = float(rng.uniform(bottom + 0.2 * (top - bottom), top - 0.2 * (top - bottom)))
        target_height = height + float(rng.uniform(-300.0, 300.0))
    else:
        height, target_height = top + float(rng.uniform(300.0, 3000.0)), bottom
    forward = (math.sin(azimuth), math.cos(azimuth))
    changes = {
        "coverage": float(rng.uniform(0.25, 1.0)),
        "cloud_type": float(rng.uniform(0.0, 1.0)),
        "cloud_bottom": bottom,
        "cloud_top": top,
        "sun_elevation": float(rng.uniform(2.0, 70.0)),
        "sun_azimuth": float(rng.uniform(0.0, 360.0)),
        "droplet_diameter": float(math.exp(rng.uniform(math.log(5.0), math.log(30.0)))),
        "phase_function": str(rng.choice(PHASES)),
        "camera_position": [0.0, height, 0.0],
        "camera_target": [distance * forward[0], target_height, -distance * forward[1]],
    }
    if rng.random() < 0.2:
        changes.update(weather="simulated", time_of_day=float(rng.uniform(6.0, 20.0)))
    split = "held-out" if np.random.default_rng([seed, index, 1]).random() < HELD_OUT else "training"
    return Scene(f"scene-{seed}-{index:04d}", seed, index, split, changes)


class _Library:
    """The shader library this process reads, for the truth's keys without a GL context."""

    def __init__(self, glsl_root: Path = GLSL_ROOT) -> None:
        self.glsl_root = Path(glsl_root)

    def sources_hash(self, *frames: Mapping[str, Any]) -> str:
        from ..render.passes import default_passes
        from ..render.sources import sources_hash

        return sources_hash(default_passes(), frames, self.glsl_root)


def code_hash(values: Mapping[str, Any], library) -> str:
    """The hash of the shader files a scene's truth reads (compare.truth_key's "shaders"), from a renderer's
    library or this process's (_Library)."""
    return library.sources_hash(*[{**values, "render_mode": "path-traced", **c} for c in TRUTH_TERMS.values()])


# The worker's side: one context and renderer a process, made at its first scene.
_WORKER: dict[str, Any] = {}


def _renderer(backend: str):
    if "renderer" not in _WORKER:
        from ..gpu.context import create_context
        from ..render.renderer import Renderer

        _WORKER["renderer"] = Renderer(create_context(backend))
    return _WORKER["renderer"]


def trace_scene(changes: Mapping[str, Any], size: tuple[int, int], spp: int, backend: str = "egl") -> dict:
    """One scene's truth (a worker's task): the entry's arrays, the real-time transmittance that says
    which blocks hold cloud, the code hash of the shaders that traced it and the seconds it took."""
    from ..render.still import render_still

    start = time.perf_counter()
    renderer = _renderer(backend)
    values = schema.override(schema.defaults(), changes, "truth-set")
    halves, cut = truth_halves(renderer, values, size, spp)
    render_still(renderer, {**values, **CONVERGED_MARCH, "render_mode": "real-time", "view": "single",
                            "light_sources": "sun"}, size, spp=1)
    alpha = renderer.read_float("resolved")[..., 3].copy()
    return {"arrays": truth_arrays(halves, cut), "alpha": alpha, "shaders": code_hash(values, renderer),
            "seconds": time.perf_counter() - start}


def noise(halves: Mapping[str, tuple], alpha: np.ndarray, block: int = BLOCK) -> dict[str, dict[str, float]]:
    """Per term, the truth's relative noise from its two halves: half the RMS of their difference over
    the mean of the truth, over the blocks with cloud (``block``) and over the pixels with cloud."""
    out = {}
    blocks = cloud_blocks(alpha, block) if min(alpha.shape[:2]) >= block else np.zeros((0, 0), bool)
    pixels = alpha < 0.95
    for term in TERMS:
        a, b = (luminance(h) for h in halves[term])
        row = {}
        for name, (x, y, where) in {"block": (block_means(a, block) if blocks.size else a[:0],
                                              block_means(b, block) if blocks.size else b[:0], blocks),
                                    "pixel": (a, b, pixels)}.items():
            if where.size == 0 or not where.any():
                row[name] = float("nan")
                continue
            mean = float(0.5 * (x[where] + y[where]).mean())
            row[name] = float(0.5 * np.sqrt(np.mean((x[where] - y[where]) ** 2)) / max(mean, 1e-12))
        out[term] = row
    return out


@dataclass
class Manifest:
    """``DIR/manifest.json``: the set's options and a record per traced scene, written atomically as
    each scene is done."""

    path: Path
    options: dict
    scenes: dict

    @classmethod
    def open(cls, out: Path, options: dict) -> "Manifest":
        path = out / "manifest.json"
        scenes = {}
        try:
            data = json.loads(path.read_text())
            if isinstance(data, dict) and isinstance(data.get("scenes"), dict):
                scenes = data["scenes"]
        except FileNotFoundError:
            pass
        except (OSError, ValueError) as exc:
            print(f"playground: {display_path(path)}: unreadable ({type(exc).__name__}); made anew from the "
                  "entries in the folder", file=sys.stderr)
        for stale in out.glob(f".{path.name}.*.tmp"):
            stale.unlink(missing_ok=True)
        return cls(path, options, scenes)

    def record(self, name: str, record: dict) -> None:
        self.scenes[name] = record
        self.save()

    def save(self) -> None:
        data = {"options": self.options, "scenes": dict(sorted(self.scenes.items()))}
        atomic_write(self.path, (json.dumps(data, indent=1) + "\n").encode(), what=f"the manifest {self.path}")


def _client(scheduler: str | None, workers: int):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise PlaygroundError("truth-set: Dask distributed is not installed (pip install 'cloud-playground[truthset]'); "
                              "--serial traces in this process without it") from None
    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise PlaygroundError(f"--scheduler {scheduler}: cannot reach the scheduler ({exc})") from None
    import logging

    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def run_set(scenes: Iterable[Scene], out: Path, size: tuple[int, int], spp: int, *, serial: bool = False,
            scheduler: str | None = None, workers: int | None = None, backend: str = "egl",
            progress: Callable[[int, int], None] | None = None) -> Manifest:
    """Trace every scene whose entry is missing (or was made by other shaders) and record them all."""
    from ..cache import read_entry, write_entry

    out = Path(out)
    library = _Library()
    scenes = list(scenes)
    manifest = Manifest.open(out, {"size": list(size), "spp": spp})
    todo = []
    for scene in scenes:
        values = scene.values()
        path, key, expect = truth_entry(library, values, size, spp, out / "truth")
        known = manifest.scenes.get(scene.name)
        if known and known.get("file") == path.name and read_entry(path, key, expect) is not None:
            continue
        for stale in path.parent.glob(f".{path.name}.*.tmp"):  # a write a kill cut short
            stale.unlink(missing_ok=True)
        todo.append((scene, path, key, expect))
    done, total = len(scenes) - len(todo), len(scenes)
    if progress:
        progress(done, total)

    def finish(scene: Scene, path: Path, key: dict, result: dict) -> None:
        nonlocal done
        if result["shaders"] != key["shaders"]:
            raise PlaygroundError(f"truth-set: scene {scene.name} was traced with other shaders (code {result['shaders']}, "
                                  f"here {key['shaders']}): every worker needs this package and shader library")
        write_entry(path, key, result["arrays"], required=True)
        halves, cut = entry_halves(result["arrays"])
        manifest.record(scene.name, {"seed": scene.seed, "index": scene.index, "split": scene.split,
                                     "values": scene.changes, "spp": spp, "size": list(size), "file": path.name,
                                     "code": key["shaders"], "noise": noise(halves, result["alpha"]),
                                     "cut": cut, "seconds": round(result["seconds"], 2)})
        done += 1
        if progress:
            progress(done, total)

    if serial or not todo:
        for scene, path, key, _ in todo:
            finish(scene, path, key, trace_scene(scene.changes, size, spp, backend))
        return manifest
    from distributed import as_completed

    client, cluster = _client(scheduler, workers or os.cpu_count() or 1)
    try:
        futures = {client.submit(trace_scene, scene.changes, size, spp, backend, pure=False, retries=2,
                                 key=f"truth-set-{scene.name}-{key['shaders']}"): (scene, path, key)
                   for scene, path, key, _ in todo}
        for future in as_completed(futures):
            finish(*futures[future], future.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return manifest


def run_truth_set(args) -> int:
    from ..options import SPP_RANGE, parse_count, parse_size

    size = parse_size(args.size)
    spp = parse_count("--spp", args.spp, SPP_RANGE)
    count = parse_count("--scenes", args.scenes, (1, 100000))
    seed = parse_count("--seed", args.seed, (0, 2 ** 31 - 1))
    workers = parse_count("--workers", args.workers, (1, 1024)) if args.workers else None
    if args.serial and args.scheduler:
        raise PlaygroundError("--serial and --scheduler: choose one")
    scenes = [draw_scene(seed, i) for i in range(count)]
    start = time.perf_counter()
    from tqdm import tqdm

    bar = tqdm(total=count, unit="scene", desc="truth-set", file=sys.stderr, disable=None)

    def progress(done: int, total: int) -> None:
        bar.n = done
        bar.refresh()

    try:
        manifest = run_set(scenes, Path(args.out), size, spp, serial=args.serial, scheduler=args.scheduler,
                           workers=workers, backend=args.backend, progress=progress)
    finally:
        bar.close()
    held = sum(manifest.scenes[s.name]["split"] == "held-out" for s in scenes)
    worst = max((manifest.scenes[s.name]["noise"]["final"]["block"] for s in scenes), key=lambda x: -1 if x != x else x)
    print(f"wrote {display_path(manifest.path)}: {count} scenes ({count - held} training, {held} held out), "
          f"{size[0]}x{size[1]}, {spp} spp, worst final block noise {worst:.1%}, {time.perf_counter() - start:.0f} s")
    return 0
