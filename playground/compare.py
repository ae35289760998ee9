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
truth's mean) and the worst block's relative error.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from . import presets, schema
from .errors import PlaygroundError
from .files import atomic_write

BLOCK = 16
#: a block has cloud where its mean real-time transmittance is below this
CLOUD_TRANSMITTANCE = 0.95
LUMINANCE = np.array([0.2126, 0.7152, 0.0722], np.float32)
TERMS = ("single", "sun", "ambient", "final")


@dataclass
class Row:
    term: str
    rmse: float
    bias: float
    worst_block: float


def block_means(image: np.ndarray, block: int = BLOCK) -> np.ndarray:
    """Means over block x block tiles (a partial tile at the edges is dropped)."""
    h, w = image.shape[0] // block * block, image.shape[1] // block * block
    if h == 0 or w == 0:
        raise PlaygroundError(f"--size: compare needs at least {block}x{block} pixels")
    tiles = image[:h, :w].reshape(h // block, block, w // block, block, *image.shape[2:])
    return tiles.mean(axis=(1, 3))


def luminance(rgb: np.ndarray) -> np.ndarray:
    return rgb[..., :3] @ LUMINANCE


def errors(term: str, real_time: np.ndarray, truth: np.ndarray, cloud: np.ndarray) -> Row:
    """The term's row from the two images' luminance and the blocks with cloud (a boolean grid)."""
    rt, tr = block_means(luminance(real_time))[cloud], block_means(luminance(truth))[cloud]
    if rt.size == 0:
        return Row(term, float("nan"), float("nan"), float("nan"))
    scale = max(float(tr.mean()), 1e-12)
    diff = rt - tr
    return Row(term, float(np.sqrt(np.mean(diff ** 2)) / scale), float(diff.mean() / scale),
               float(np.max(np.abs(diff) / np.maximum(tr, 1e-3 * scale))))


def _resolved(renderer, values: Mapping[str, Any], size, spp: int) -> np.ndarray:
    from .still import render_still

    render_still(renderer, values, size, spp=spp)
    return renderer.read_float("resolved")


def term_images(renderer, values: Mapping[str, Any], size, spp: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """term -> (real-time, truth) in-scattered radiance (h, w, 3), and "alpha": the real-time transmittance."""
    def rt(**changes):
        return _resolved(renderer, {**values, "render_mode": "real-time", **changes}, size, spp)

    cut = []

    def truth(**changes):
        image = _resolved(renderer, {**values, "render_mode": "path-traced", **changes}, size, spp)[..., :3]
        cut.append(renderer.pass_named("truth").cut_fraction())
        return image

    single = rt(view="single", light_sources="sun")
    sun = single[..., :3] + rt(view="multiple", light_sources="sun")[..., :3] \
        + rt(view="ambient", light_sources="sun")[..., :3]
    sky = rt(view="ambient", light_sources="sky")[..., :3]
    t_single = truth(truth_max_scattering=1, light_sources="sun")
    t_sun = truth(truth_max_scattering=0, light_sources="sun")
    t_sky = truth(truth_max_scattering=0, light_sources="sky")
    return {"single": (single[..., :3], t_single), "sun": (sun, t_sun), "ambient": (sky, t_sky),
            "final": (sun + sky, t_sun + t_sky), "alpha": single[..., 3], "cut": max(cut)}


def compare(renderer, values: Mapping[str, Any], size, spp: int) -> tuple[list[Row], dict]:
    images = term_images(renderer, values, size, spp)
    cloud = block_means(images["alpha"]) < CLOUD_TRANSMITTANCE
    return [errors(term, *images[term], cloud) for term in TERMS], images


def _display(radiance: np.ndarray, scale: float) -> np.ndarray:
    return (np.clip(radiance / scale, 0.0, 1.0) ** (1 / 2.2) * 255).astype(np.uint8)


def save_pictures(images: dict, out_dir: Path, name: str) -> list[Path]:
    """Per term: real-time | truth side by side, and their signed luminance difference (red: the
    real-time image brighter, blue: darker, full colour at the largest difference, printed in the name)."""
    import io

    from PIL import Image

    written = []
    for term in TERMS:
        rt, tr = images[term]
        scale = max(float(np.percentile(luminance(tr), 99.5)), 1e-6)
        side = np.concatenate([_display(rt, scale), _display(tr, scale)], axis=1)
        d = luminance(rt) - luminance(tr)
        span = max(float(np.abs(d).max()), 1e-9)
        diff = np.zeros(d.shape + (3,), np.uint8)
        diff[..., 0] = (np.clip(d / span, 0, 1) * 255).astype(np.uint8)
        diff[..., 2] = (np.clip(-d / span, 0, 1) * 255).astype(np.uint8)
        for suffix, picture in ((f"{term}-side-by-side", side), (f"{term}-difference", diff)):
            buffer = io.BytesIO()
            Image.fromarray(picture).save(buffer, format="PNG")
            written.append(atomic_write(out_dir / f"{name}-{suffix}.png", buffer.getvalue(), what=f"--out-dir {out_dir}"))
    return written


def format_table(name: str, rows: list[Row]) -> str:
    lines = [f"{name}: term      rmse     bias    worst block"]
    lines += [f"  {r.term:<10} {r.rmse:7.1%} {r.bias:+8.1%} {r.worst_block:9.1%}" for r in rows]
    return "\n".join(lines)


def run_compare(args) -> int:
    from .gl import headless_context
    from .options import SPP_RANGE, parse_count, parse_size, values_from_args
    from .pipeline import Renderer

    size = parse_size(args.size)
    spp = parse_count("--spp", args.spp, SPP_RANGE)
    values = values_from_args(args)
    name = presets.read(args.preset or presets.DEFAULT_PRESET).name
    out_dir = Path(args.out_dir)
    start = time.perf_counter()
    with headless_context(args.backend) as ctx:
        renderer = Renderer(ctx)
        rows, images = compare(renderer, values, size, spp)
        renderer.release()
    print(format_table(name, rows))
    print(f"({size[0]}x{size[1]}, {spp} spp, {images['cut']:.2%} of the truth's paths cut short, "
          f"{time.perf_counter() - start:.0f} s)")
    save_pictures(images, out_dir, name)
    if args.json:
        payload = [{"preset": name, **asdict(r)} for r in rows]
        atomic_write(Path(args.json), (json.dumps(payload, indent=2) + "\n").encode(), what=f"--json {args.json}")
    return 0
