"""The generated textures: tiling 3D base and detail noise volumes, the 2D weather map and the curl field.

They are baked on the GPU by fragment passes (``glsl/noise/bake_*.frag``), read
back once, and cached on disk keyed by the bake parameters and the bake
shaders' source, so an edit of a noise shader or a noise parameter makes a new
entry and an unchanged one loads in milliseconds.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Mapping

import moderngl
import numpy as np

from .. import GLSL_ROOT
from ..cache import Expect, cached_array
from ..gpu.context import unbind
from ..gpu.programs import compile_program
from ..gpu.sources import expand

_VERT = GLSL_ROOT / "common/fullscreen.vert"
_MAX_ROWS = 8192  # rows of one bake pass: a slab of slices, well within any GL's texture limit
#: The curl field (noise/bake_curl.frag): texels per side, stream-function periods per tile, octaves.
#: Small: it swirls the detail at scales larger than the detail's cells.
CURL = dict(size=64, frequency=4, octaves=2)


def _run_pass(ctx: moderngl.Context, frag: str, size: tuple[int, int], uniforms: Mapping[str, object]) -> np.ndarray:
    program, _ = compile_program(ctx, _VERT, GLSL_ROOT / frag)
    target = ctx.texture(size, 4, dtype="f1")
    fbo = ctx.framebuffer([target])
    vao = ctx.vertex_array(program, [])
    try:
        for name, value in uniforms.items():
            if name in program:
                program[name] = value
        fbo.use()
        fbo.viewport = (0, 0, *size)
        vao.render(moderngl.TRIANGLES, vertices=3)
        data = np.frombuffer(fbo.read(components=4, dtype="f1"), np.uint8)
    finally:
        unbind(ctx)
        for obj in (vao, fbo, target, program):
            obj.release()
    return data.reshape(size[1], size[0], 4)


def _bake_volume(ctx, frag: str, size: int, frequency: int, octaves: int, seed: int) -> np.ndarray:
    per_pass = max(1, min(size, _MAX_ROWS // size))
    slabs = []
    for first in range(0, size, per_pass):
        count = min(per_pass, size - first)
        slab = _run_pass(ctx, frag, (size, size * count), dict(
            u_size=size, u_sliceOffset=first, u_frequency=frequency, u_octaves=octaves, u_seed=seed))
        slabs.append(slab.reshape(count, size, size, 4))
    return np.concatenate(slabs)  # (z, y, x, 4)


def _source_hash(*frags: str) -> str:
    text = "".join(expand(GLSL_ROOT / f).text for f in frags)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def bake_arrays(ctx: moderngl.Context, values: Mapping[str, object]) -> dict[str, np.ndarray]:
    """The four textures' texels as uint8 arrays, from the cache when possible."""
    seed = int(values["noise_seed"])
    base = dict(size=values["base_noise_size"], frequency=values["base_frequency"],
                octaves=values["base_octaves"], seed=seed)
    detail = dict(size=values["detail_noise_size"], frequency=values["detail_frequency"],
                  octaves=values["detail_octaves"], seed=seed)
    weather = dict(size=values["weather_size"], frequency=values["coverage_frequency"],
                   octaves=values["coverage_octaves"], clustering=values["coverage_clustering"], seed=seed)
    return {
        "base": cached_array("base-noise", {**base, "src": _source_hash("noise/bake_base.frag")},
                             lambda: _bake_volume(ctx, "noise/bake_base.frag", **base), _texels(base["size"], 3)),
        "detail": cached_array("detail-noise", {**detail, "src": _source_hash("noise/bake_detail.frag")},
                               lambda: _bake_volume(ctx, "noise/bake_detail.frag", **detail), _texels(detail["size"], 3)),
        "weather": cached_array("weather-map", {**weather, "src": _source_hash("noise/bake_weather.frag"), "eq": 1},
                                lambda: _equalized(_run_pass(ctx, "noise/bake_weather.frag", (weather["size"],) * 2, dict(
                                    u_size=weather["size"], u_frequency=weather["frequency"],
                                    u_octaves=weather["octaves"], u_clustering=float(weather["clustering"]),
                                    u_seed=seed))), _texels(weather["size"], 2)),
        "curl": cached_array("curl-field", {**CURL, "seed": seed, "src": _source_hash("noise/bake_curl.frag")},
                             lambda: _stretched(_run_pass(ctx, "noise/bake_curl.frag", (CURL["size"],) * 2, dict(
                                 u_size=CURL["size"], u_frequency=CURL["frequency"], u_octaves=CURL["octaves"],
                                 u_seed=seed))), _texels(CURL["size"], 2)),
    }


def _texels(size: int, dims: int) -> Expect:
    """What a baked texture's cache entry must hold: size texels along each of ``dims`` axes, RGBA8."""
    return Expect((int(size),) * dims + (4,), "uint8")


def _stretched(curl: np.ndarray) -> np.ndarray:
    """The curl field's two channels scaled about their zero (128 of 255) so that the largest
    component fills the range: the bake's bound of |v| is loose, and curl_strength then means
    the same swirl whatever the stream function's amplitude."""
    out = curl.copy()
    v = curl[..., :2].astype(np.float64) - 127.5
    peak = max(float(np.abs(v).max()), 1.0)
    out[..., :2] = np.clip(np.round(127.5 + v * (127.5 / peak)), 0, 255).astype(np.uint8)
    return out


def _equalized(weather: np.ndarray) -> np.ndarray:
    """Histogram-equalise the coverage channel, so that the coverage parameter is the
    fraction of the map that admits cloud (coverage 0.3: 30 % of the sky)."""
    out = weather.copy()
    flat = weather[..., 0].ravel()
    ranks = np.empty(flat.size, np.float64)
    ranks[np.argsort(flat, kind="stable")] = (np.arange(flat.size) + 0.5) / flat.size
    out[..., 0] = np.round(ranks * 255).astype(np.uint8).reshape(weather.shape[:2])
    return out


#: Weights of the detail texture's channels in its FBM (model/density.glsl's detailErosion).
DETAIL_FBM_WEIGHTS = (0.625, 0.25, 0.125)


def detail_fbm(detail: np.ndarray) -> np.ndarray:
    """The detail noise's FBM at every texel of the baked (z, y, x, 4) uint8 volume, as the shader reads it."""
    return detail[..., :3].astype(np.float64) / 255.0 @ np.array(DETAIL_FBM_WEIGHTS)


def detail_minimum(detail: np.ndarray) -> float:
    """The least value the detail noise's FBM takes: trilinear filtering only mixes texels.

    ``detail`` is the baked (z, y, x, 4) uint8 volume. The result is rounded down a
    little so that float rounding in the shader never makes the bound too tight.
    """
    return max(0.0, float(detail_fbm(detail).min()) - 1e-4)


def detail_maximum(detail: np.ndarray) -> float:
    """The greatest value the detail noise's FBM takes (bounds the inverted detail at the base),
    rounded up a little as detail_minimum rounds down."""
    return min(1.0, float(detail_fbm(detail).max()) + 1e-4)


def detail_mean(detail: np.ndarray) -> float:
    """The mean of the detail noise's FBM over its volume (the erosion of a cheap light sample)."""
    return float(detail_fbm(detail).mean())


@dataclass
class NoiseTextures:
    """The GPU textures the cloud shader samples, all tiling (REPEAT) and linear.

    The two volumes carry mipmaps, the pre-filtered levels that the level of detail
    reads (render/lod.glsl); the shader always names the level (textureLod), and the
    minification filter takes the nearest level, so a fetch filters one level, never two.
    """

    base: moderngl.Texture3D
    detail: moderngl.Texture3D
    weather: moderngl.Texture
    curl: moderngl.Texture
    detail_minimum: float  # the detail FBM's least value (see detail_minimum)
    detail_maximum: float  # its greatest (see detail_maximum)
    detail_mean: float     # its mean (see detail_mean)
    #: the base volume read through a sampler of its nearest texel at the nearest level: the long steps'
    #: probe (NEAREST_PROBE, render/clouds.frag). textureLod, not texelFetch: llvmpipe takes a texelFetch's
    #: level from the first pixel of each 2x2 quad, so that a fetch read the wrong texels where a quad's
    #: levels differed (59 % of them, with levels 0-2 at random).
    base_nearest: moderngl.Sampler

    @classmethod
    def create(cls, ctx: moderngl.Context, values: Mapping[str, object]) -> "NoiseTextures":
        arrays = bake_arrays(ctx, values)

        def volume(a: np.ndarray) -> moderngl.Texture3D:
            tex = ctx.texture3d(a.shape[2::-1], 4, a.tobytes())
            tex.build_mipmaps()
            tex.filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = tex.repeat_z = True
            return tex

        def plane(a: np.ndarray) -> moderngl.Texture:
            tex = ctx.texture(a.shape[1::-1], 4, a.tobytes())
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = True
            return tex

        detail = arrays["detail"]
        base = volume(arrays["base"])
        nearest = ctx.sampler(filter=(moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST), texture=base)
        return cls(base, volume(detail), plane(arrays["weather"]), plane(arrays["curl"]),
                   detail_minimum(detail), detail_maximum(detail), detail_mean(detail), nearest)

    def use(self, first_unit: int) -> dict[str, int]:
        """Bind to consecutive texture units; return sampler uniform name -> unit."""
        names = {}
        for i, (name, tex) in enumerate((("u_baseNoise", self.base), ("u_detailNoise", self.detail),
                                         ("u_weatherMap", self.weather), ("u_curlNoise", self.curl))):
            tex.use(first_unit + i)
            names[name] = first_unit + i
        return names

    def release(self) -> None:
        for tex in (self.base, self.detail, self.weather, self.curl):
            tex.release()
        self.base_nearest.release()
