"""The textures a frame starts from that no pass draws: the baked noise volumes and weather map
(:mod:`playground.render.noise`, rebaked when their parameters change), the jitter's blue noise, the
painted layer (:mod:`playground.world.paint`) and the multiple-scattering table
(:mod:`playground.render.ms_table`, read again when its file is saved). The renderer publishes them under fixed names with a
version each, so that a cached pass that reads one runs again when it changes."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import moderngl
import numpy as np

from . import bluenoise, ms_table
from .. import GLSL_ROOT, schema
from ..errors import PlaygroundError
from .noise import NoiseTextures
from ..world.land import land_map

#: Side of the tiling blue-noise textures b1, b2, b3 the jitter reads (one texel per render pixel)
BLUE_NOISE_SIZE = 64


def _tiling(tex: moderngl.Texture) -> moderngl.Texture:
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.repeat_x = tex.repeat_y = True
    return tex


@dataclass
class SceneTextures:
    ctx: moderngl.Context
    noise: NoiseTextures | None = None
    _noise_key: dict | None = None
    _noise_version: int = 0
    _blue_noise: moderngl.Texture | None = None
    #: the painted layer: a (size, size, 4) uint8 array, None: nothing painted
    paint: np.ndarray | None = None
    _paint_texture: moderngl.Texture | None = None
    _paint_version: int = 0
    _land_texture: moderngl.Texture | None = None
    _land_key: tuple | None = None
    _land_version: int = 0
    #: the shader library whose ms_table.json the table is read from
    glsl_root: Path = GLSL_ROOT
    #: the table's file in place of the library's (None: the library's)
    ms_table_file: Path | None = None
    #: a table the host set in place of the file's (the fit's basis: three channels), or None
    ms_override: np.ndarray | None = None
    _ms_texture: moderngl.Texture | None = None
    _ms_key: tuple | None = None
    _ms_version: int = 0
    _ms_override_count: int = 0

    def prepare(self, values: Mapping[str, Any]) -> None:
        """Bake the noise for ``values`` where its parameters changed, the land map where the ground or its
        seed did, and the blue noise once."""
        self._prepare_land(values)
        self._prepare_ms_table(values)
        key = schema.bake_key(values)
        if key != self._noise_key:
            if self.noise is not None:
                self.noise.release()
            self.noise = NoiseTextures.create(self.ctx, values)
            self._noise_key = key
            self._noise_version += 1
        if self._blue_noise is None:
            b = bluenoise.blue_noise_textures(BLUE_NOISE_SIZE, 3)  # b1, b2, b3
            self._blue_noise = _tiling(self.ctx.texture((BLUE_NOISE_SIZE, BLUE_NOISE_SIZE), 3,
                                                        np.ascontiguousarray(np.moveaxis(b, 0, -1)).tobytes(),
                                                        dtype="f4"))

    def _prepare_land(self, values: Mapping[str, Any]) -> None:
        """The land map of ``ground = land`` (:func:`playground.world.land.land_map`), mipmapped and
        tiling; for a uniform ground or the sea, which read none, one texel."""
        land = values["ground"] == "land"
        key = (land, values["noise_seed"] if land else None)
        if key == self._land_key:
            return
        if self._land_texture is not None:
            self._land_texture.release()
        shares = land_map(values["noise_seed"]) if land else np.zeros((1, 1, 4), np.uint8)
        tex = self._land_texture = self.ctx.texture(shares.shape[1::-1], 4, shares.tobytes())
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        tex.repeat_x = tex.repeat_y = True
        self._land_key = key
        self._land_version += 1

    def _prepare_ms_table(self, values: Mapping[str, Any]) -> None:
        """The table of ``ms_model = table``: the override, else the library's file, read again when it
        changes on disk (a broken save keeps the last good table, with one line on stderr); for the other
        models, which read none, one zero texel a corner."""
        path = Path(self.ms_table_file) if self.ms_table_file is not None else self.glsl_root / ms_table.TABLE_FILE
        if self.ms_override is not None:
            key: tuple = ("override", self._ms_override_count)
        elif values["ms_model"] == "table":
            try:
                stat = path.stat()
            except OSError:
                raise PlaygroundError(f"ms_model = table: no table at {path} (playground train-ms writes one)") from None
            key = ("file", str(path), stat.st_mtime_ns, stat.st_size)
        else:
            key = ("none",)
        if key == self._ms_key:
            return
        if key[0] == "override":
            data, channels = self.ms_override, self.ms_override.shape[-1]
        elif key[0] == "file":
            try:
                data, channels = ms_table.Table.read(path).values, 1
            except PlaygroundError as e:
                if self._ms_texture is None or self._ms_key[0] != "file":
                    raise
                print(f"{e}; keeping the last good table", file=sys.stderr)
                self._ms_key = key
                return
        else:
            data, channels = np.zeros((*ms_table.SHAPE[:3], 2, 2), np.float32), 1
        if self._ms_texture is not None:
            self._ms_texture.release()
        self._ms_texture = ms_table.texture(self.ctx, data, channels)
        self._ms_key = key
        self._ms_version += 1

    def set_ms_override(self, table: np.ndarray | None) -> None:
        """Read ``table`` ((n_mu, n_coverage, n_g, n_below, n_sun, 3) float) in place of the file's; None: the file again."""
        self.ms_override = None if table is None else np.ascontiguousarray(table, np.float32).copy()
        self._ms_override_count += 1

    def set_paint(self, layer: np.ndarray | None) -> None:
        """The painted layer (None: none). The array is copied: a later change of it needs another call."""
        self.paint = None if layer is None else np.ascontiguousarray(layer, np.uint8).copy()
        if self._paint_texture is not None:
            self._paint_texture.release()
            self._paint_texture = None
        self._paint_version += 1

    def _paint_layer(self) -> moderngl.Texture:
        if self._paint_texture is None:
            from ..world.paint import neutral

            layer = self.paint if self.paint is not None else neutral(1)
            self._paint_texture = _tiling(self.ctx.texture(layer.shape[1::-1], 4, layer.tobytes()))
        return self._paint_texture

    def published(self) -> tuple[dict[str, Any], dict[str, int]]:
        """(name -> texture, name -> version) for the frame, after :meth:`prepare`."""
        n = self.noise
        textures = {"noise.base": n.base, "noise.base_nearest": n.base_nearest, "noise.detail": n.detail,
                    "noise.weather": n.weather, "noise.curl": n.curl, "blue_noise": self._blue_noise}
        versions = {name: self._noise_version for name in textures}
        textures["weather.paint"], versions["weather.paint"] = self._paint_layer(), self._paint_version
        textures["ground.land"], versions["ground.land"] = self._land_texture, self._land_version
        textures["ms_table"], versions["ms_table"] = self._ms_texture, self._ms_version
        return textures, versions

    def release(self) -> None:
        for tex in (self._blue_noise, self._paint_texture, self._land_texture, self._ms_texture):
            if tex is not None:
                tex.release()
        self._blue_noise = self._paint_texture = self._land_texture = self._ms_texture = None
        self._land_key = self._ms_key = None
        if self.noise is not None:
            self.noise.release()
        self.noise = self._noise_key = None
