"""``playground compare``: the converged real-time image against the path-traced truth of the
same view, term by term.

The terms, each the clouds' in-scattered radiance (the air in front left out of both sides):

``single``   the real-time single scattering (``view = single``) against the truth with one
             scattering event, lit by the sun alone;
``sun``      single scattering, the octaves and the diffuse sunlight (``light_sources = sun``)
             against the truth's every order, sun alone;
``ambient``  the ambient term lit by the sky alone against the truth's every order, sky alone;
``final``    the sum of the two, against the sum of the truth's (light adds up linearly).

For each, the luminance's 16x16-pixel block means over the blocks with cloud (where the
real-time transmittance is below 0.95): the relative RMSE and the mean bias (both over the
truth's mean), the worst block's relative error, and the truth's own noise: the truth is the mean
of two independent halves (seeds 0 and 1, spp / 2 each), and half their relative RMSE estimates
the noise of that mean, the least error the term can show; over the blocks, and over the pixels
with cloud (what a fit or a picture of the truth sees of its fireflies).

The real-time side is marched to convergence by default (``march = converged``,
:data:`CONVERGED_MARCH`): a step of ``step_size`` everywhere (no growth with distance), 32 light
steps all with the detail, no early exit, no level of detail, nothing skipped. The preset's own
march is an approximation of its own: the variable step size (``step_growth``, steps of 300 m at
10 km) and six light steps of 300 m each move the cumulus view's single scattering by -12 % and
+12 % of the truth, which hid the lighting model's error (1.4 % RMSE converged, within the
truth's noise). ``march = as-set`` measures the preset's march as it is, discretisation and all.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .. import presets
from ..errors import PlaygroundError
from ..files import atomic_write, png_bytes
from ..render.path_tracer import LUMINANCE

BLOCK = 16
#: --block's bounds (pixels per side of a block)
BLOCK_RANGE = (1, 256)
#: a block has cloud where its mean real-time transmittance is below this
CLOUD_TRANSMITTANCE = 0.95
TERMS = ("single", "sun", "ambient", "final")
MARCHES = ("converged", "as-set")
#: The real-time march without its discretisation: what the lighting model gives converged.
CONVERGED_MARCH = {"step_growth": 0.0, "max_steps": 8192, "light_steps": 32, "light_detail_steps": 32,
                   "early_exit_transmittance": 0.0, "lod": False, "skip_density": 0.0}


@dataclass
class Row:
    term: str
    rmse: float
    bias: float
    worst_block: float
    #: the truth's own noise, relative RMSE of its block means (nan where not measured)
    noise: float = float("nan")
    #: the same per pixel: over the pixels with cloud, half the RMS difference of the halves over the mean
    pixel_noise: float = float("nan")


def block_means(image: np.ndarray, block: int = BLOCK) -> np.ndarray:
    """Means over block x block tiles (a partial tile at the edges is dropped)."""
    h, w = image.shape[0] // block * block, image.shape[1] // block * block
    if h == 0 or w == 0:
        raise PlaygroundError(f"--size: compare needs at least {block}x{block} pixels")
    tiles = image[:h, :w].reshape(h // block, block, w // block, block, *image.shape[2:])
    return tiles.mean(axis=(1, 3))


def luminance(rgb: np.ndarray) -> np.ndarray:
    return rgb[..., :3] @ LUMINANCE


def errors(term: str, real_time: np.ndarray, truth: np.ndarray, cloud: np.ndarray,
           halves: tuple[np.ndarray, np.ndarray] | None = None, block: int = BLOCK,
           cloud_pixels: np.ndarray | None = None) -> Row:
    """The term's row from the two images' luminance and the blocks with cloud (a boolean grid
    of ``block`` x ``block`` tiles); ``halves``, two independent truths whose mean is ``truth``,
    give its noise, over the blocks and (with ``cloud_pixels``, a boolean image) over the pixels."""
    rt, tr = block_means(luminance(real_time), block)[cloud], block_means(luminance(truth), block)[cloud]
    if rt.size == 0:
        return Row(term, float("nan"), float("nan"), float("nan"))
    scale = max(float(tr.mean()), 1e-12)
    diff = rt - tr
    noise = pixel_noise = float("nan")
    if halves is not None:
        d = block_means(luminance(halves[0]), block)[cloud] - block_means(luminance(halves[1]), block)[cloud]
        noise = float(0.5 * np.sqrt(np.mean(d ** 2)) / scale)
        if cloud_pixels is not None and cloud_pixels.any():
            a, b = luminance(halves[0])[cloud_pixels], luminance(halves[1])[cloud_pixels]
            pixel_noise = float(0.5 * np.sqrt(np.mean((a - b) ** 2)) / max(float(0.5 * (a + b).mean()), 1e-12))
    return Row(term, float(np.sqrt(np.mean(diff ** 2)) / scale), float(diff.mean() / scale),
               float(np.max(np.abs(diff) / np.maximum(tr, 1e-3 * scale))), noise, pixel_noise)


def march_values(values: Mapping[str, Any], march: str) -> dict[str, Any]:
    """The values the real-time side renders with: the preset's march, or converged."""
    if march not in MARCHES:
        raise PlaygroundError(f"--march: unknown march {march!r}; choose one of {', '.join(MARCHES)}")
    return dict(values) if march == "as-set" else {**values, **CONVERGED_MARCH}


def _resolved(renderer, values: Mapping[str, Any], size, spp: int) -> np.ndarray:
    from ..render.still import render_still

    render_still(renderer, values, size, spp=spp)
    return renderer.read_float("resolved")


def truth_halves(renderer, values: Mapping[str, Any], size, spp: int) -> tuple[dict[str, tuple], float]:
    """The truth's terms, each as two independent halves (seeds 0 and 1, ``spp // 2`` samples
    each, at least 1), and the largest share of its paths cut short."""
    tracer = renderer.pass_named("truth")
    cut = []

    def truth(seed, **changes):
        tracer.seed = seed
        try:
            image = _resolved(renderer, {**values, "render_mode": "path-traced", **changes}, size, max(spp // 2, 1))
        finally:
            tracer.seed = 0
        cut.append(tracer.cut_fraction())
        return image[..., :3]

    halves = {term: tuple(truth(seed, **changes) for seed in (0, 1)) for term, changes in TRUTH_TERMS.items()}
    halves["final"] = tuple(halves["sun"][k] + halves["ambient"][k] for k in (0, 1))
    return halves, max(cut)


#: The truth's terms as compare traces them: the changes to the view of each (truth_halves)
TRUTH_TERMS = {"single": dict(truth_max_scattering=1, light_sources="sun"),
               "sun": dict(truth_max_scattering=0, light_sources="sun"),
               "ambient": dict(truth_max_scattering=0, light_sources="sky")}


def truth_key(renderer, values: Mapping[str, Any], size, spp: int) -> dict:
    """What a view's truth is a function of: the values the tracer reads, the size, the samples, and
    the content of every shader file its frames read (from the renderer's library, a copy or the
    installed one); the package version joins it in the cache (playground.cache)."""
    from ..render.path_tracer import NOT_TRACED

    traced = {k: v for k, v in sorted(values.items()) if k not in NOT_TRACED}
    frames = [{**values, "render_mode": "path-traced", **changes} for changes in TRUTH_TERMS.values()]
    return {"name": "truth", "values": json.loads(json.dumps(traced, default=str)), "size": list(size),
            "spp": int(spp), "shaders": renderer.sources_hash(*frames)}


def truth_cache_dir(text: str) -> Path | None:
    """The folder of ``--truth-cache`` ('' for none: the truth is traced every time)."""
    return Path(text) if text else None


def truth_entry(renderer, values: Mapping[str, Any], size, spp: int, cache_dir: Path):
    """Where a view's truth is kept in ``cache_dir`` (``truth-HASH.npz``), the key it is kept under
    (:func:`truth_key`) and what its arrays must be: the two halves of each term and the share cut short."""
    from ..cache import Expect, cache_key

    key = truth_key(renderer, values, size, spp)
    image = Expect((int(size[1]), int(size[0]), 3), "float32")
    expect = {"cut": Expect((), None), **{f"{term}{k}": image for term in TERMS for k in (0, 1)}}
    return Path(cache_dir) / f"{cache_key('truth', key)}.npz", key, expect


def truth_arrays(halves: Mapping[str, tuple], cut: float) -> dict[str, np.ndarray]:
    """truth_halves' result as the arrays of its cache entry."""
    return {"cut": np.float64(cut), **{f"{term}{k}": np.asarray(halves[term][k], np.float32)
                                       for term in TERMS for k in (0, 1)}}


def entry_halves(data: Mapping[str, np.ndarray]) -> tuple[dict[str, tuple], float]:
    """A cache entry's arrays as truth_halves' result."""
    return {term: (data[f"{term}0"], data[f"{term}1"]) for term in TERMS}, float(data["cut"])


def cached_truth_halves(renderer, values: Mapping[str, Any], size, spp: int, cache_dir: Path | None):
    """truth_halves, read from ``cache_dir/truth-KEY.npz`` where an earlier run left it under the same
    key (:func:`truth_key`), or written there: the fit's trials and a second march then trace nothing.
    An entry that is cut short, of another key or shape, or not finite is traced again (playground.cache)."""
    from ..cache import cached_entry

    if cache_dir is None:
        return truth_halves(renderer, values, size, spp)
    path, key, expect = truth_entry(renderer, values, size, spp, cache_dir)
    return entry_halves(cached_entry(path, key, expect, lambda: truth_arrays(*truth_halves(renderer, values, size, spp))))


def real_time_terms(renderer, values: Mapping[str, Any], size) -> dict[str, np.ndarray]:
    """term -> the real-time in-scattered radiance (h, w, 3), and "alpha": its transmittance;
    "octaves" and "diffuse sun" are the sun term's parts beyond single scattering."""
    def rt(**changes):
        return _resolved(renderer, {**values, "render_mode": "real-time", **changes}, size, 1)

    single = rt(view="single", light_sources="sun")
    octaves = rt(view="multiple", light_sources="sun")[..., :3]
    diffuse = rt(view="ambient", light_sources="sun")[..., :3]
    sky = rt(view="ambient", light_sources="sky")[..., :3]
    sun = single[..., :3] + octaves + diffuse
    return {"single": single[..., :3], "octaves": octaves, "diffuse sun": diffuse, "sun": sun, "ambient": sky,
            "final": sun + sky, "alpha": single[..., 3]}


def cloud_blocks(alpha: np.ndarray, block: int = BLOCK) -> np.ndarray:
    """The blocks with cloud: the real-time transmittance's block mean below CLOUD_TRANSMITTANCE."""
    return block_means(alpha, block) < CLOUD_TRANSMITTANCE


def require_cloud(alpha: np.ndarray, block: int = BLOCK) -> np.ndarray:
    """The blocks with cloud; a view with none stops with one line, since no error can be measured there."""
    cloud = cloud_blocks(alpha, block)
    if not cloud.any():
        h, w = alpha.shape[:2]
        raise PlaygroundError(f"no {block}x{block} block of the {w}x{h} view holds cloud (a block mean of the "
                              f"transmittance below {CLOUD_TRANSMITTANCE}), so there is no error to measure: "
                              "use a larger --size, a smaller --block or a cloudier view")
    return cloud


def rows(real_time: Mapping[str, np.ndarray], halves: Mapping[str, tuple], block: int = BLOCK) -> list[Row]:
    cloud = require_cloud(real_time["alpha"], block)
    pixels = real_time["alpha"] < CLOUD_TRANSMITTANCE
    return [errors(term, real_time[term], 0.5 * (halves[term][0] + halves[term][1]), cloud, halves[term], block,
                   pixels) for term in TERMS]


def compare(renderer, values: Mapping[str, Any], size, spp: int, march: str = "converged",
            cache_dir: Path | None = None, block: int = BLOCK) -> tuple[list[Row], dict]:
    """The rows, and per term (real-time, truth) images, "alpha" and "cut"."""
    real_time = real_time_terms(renderer, march_values(values, march), size)
    require_cloud(real_time["alpha"], block)  # before the truth is traced for nothing
    halves, cut = cached_truth_halves(renderer, values, size, spp, cache_dir)
    images = {term: (real_time[term], 0.5 * (halves[term][0] + halves[term][1])) for term in TERMS}
    return rows(real_time, halves, block), {**images, "alpha": real_time["alpha"], "cut": cut}


def _display(radiance: np.ndarray, scale: float) -> np.ndarray:
    return (np.clip(radiance / scale, 0.0, 1.0) ** (1 / 2.2) * 255).astype(np.uint8)


def pictures(images: dict) -> dict[str, np.ndarray]:
    """Per term, two uint8 pictures: ``TERM-side-by-side`` (real-time | truth, on the truth's scale) and
    ``TERM-difference``, their signed luminance difference (red: the real-time image brighter, blue:
    darker, full colour at the largest difference)."""
    out = {}
    for term in TERMS:
        rt, tr = images[term]
        scale = max(float(np.percentile(luminance(tr), 99.5)), 1e-6)
        out[f"{term}-side-by-side"] = np.concatenate([_display(rt, scale), _display(tr, scale)], axis=1)
        d = luminance(rt) - luminance(tr)
        span = max(float(np.abs(d).max()), 1e-9)
        diff = np.zeros(d.shape + (3,), np.uint8)
        diff[..., 0] = (np.clip(d / span, 0, 1) * 255).astype(np.uint8)
        diff[..., 2] = (np.clip(-d / span, 0, 1) * 255).astype(np.uint8)
        out[f"{term}-difference"] = diff
    return out


def save_pictures(images: dict, out_dir: Path, name: str) -> list[Path]:
    """:func:`pictures` as ``out_dir/NAME-TERM-side-by-side.png`` and ``NAME-TERM-difference.png``."""
    return [atomic_write(out_dir / f"{name}-{suffix}.png", png_bytes(picture), what=f"--out-dir {out_dir}")
            for suffix, picture in pictures(images).items()]


def format_table(name: str, rows: list[Row]) -> str:
    lines = [f"{name}: term      rmse     bias    worst block   truth noise: blocks  pixels"]
    lines += [f"  {r.term:<10} {r.rmse:7.1%} {r.bias:+8.1%} {r.worst_block:9.1%} {r.noise:18.1%} {r.pixel_noise:7.1%}"
              for r in rows]
    return "\n".join(lines)


def run_compare(args) -> int:
    from ..gpu.context import headless_context
    from ..options import SPP_RANGE, parse_count, parse_size, values_from_args
    from ..render.renderer import Renderer

    size = parse_size(args.size)
    spp = parse_count("--spp", args.spp, SPP_RANGE)
    block = parse_count("--block", args.block, BLOCK_RANGE)
    values = values_from_args(args)
    name = presets.read(args.preset or presets.DEFAULT_PRESET).name
    out_dir = Path(args.out_dir)
    start = time.perf_counter()
    with headless_context(args.backend) as ctx:
        renderer = Renderer(ctx)
        table, images = compare(renderer, values, size, spp, args.march,
                                truth_cache_dir(args.truth_cache), block)
        renderer.release()
    print(format_table(name, table))
    print(f"({size[0]}x{size[1]}, {block}x{block} blocks, {args.march} march, {spp} spp, {images['cut']:.2%} of the truth's paths cut short, "
          f"{time.perf_counter() - start:.0f} s)")
    save_pictures(images, out_dir, name)
    if args.json:
        payload = [{"preset": name, "march": args.march, **asdict(r)} for r in table]
        atomic_write(Path(args.json), (json.dumps(payload, indent=2) + "\n").encode(), what=f"--json {args.json}")
    return 0
