"""A scene: a preset and values checked by the schema, rendered headless through the one frame pipeline.

    scene = Scene("sunset", size=(640, 360), coverage=0.6)
    scene                      # shown inline as a PNG (``_repr_png_``)
    scene.image()              # the tone-mapped picture, (height, width, 3) uint8
    scene.linear("single")     # one term's linear radiance, (height, width, 3) float32
    scene.set(droplet_diameter=8.0)

A picture is what ``playground render --preset NAME --set ...`` writes for the same values and size: the
still view's whole temporal window (:func:`playground.render.still.render_still`), through a
:class:`~playground.render.renderer.Renderer` that every scene of the process shares, on its headless EGL context.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from .. import presets, schema
from ..errors import PlaygroundError
from ..files import png_bytes
from ..options import DEFAULT_SIZE
from .sizes import check_size

#: the truth's cache folder in a notebook: the playground's cache (``playground.cache``), not the notebook's folder
TRUTH_CACHE = "truth"
#: the process's one renderer, and the painted layer last set on it (by identity)
_shared = None
_painted = None


class Scene:
    """A view of the clouds: a preset (the default preset when None) with ``values`` over it, at ``size``.

    Every value is checked as ``--set`` checks it: an unknown name, a value out of range or a broken
    constraint is one :class:`~playground.errors.PlaygroundError` line naming it, and the scene keeps its
    last good values.
    """

    def __init__(self, preset: str | Path | None = None, size: Sequence[int] = DEFAULT_SIZE, *,
                 time: float = 0.0, **values: Any) -> None:
        chosen = presets.read(preset if preset is not None else presets.DEFAULT_PRESET)
        self._start(chosen.name, {**schema.defaults(), **chosen.params}, values, size, time,
                    lambda v: presets.paint_layer(chosen.path, v["weather_size"]))

    @classmethod
    def from_defaults(cls, size: Sequence[int] = DEFAULT_SIZE, *, time: float = 0.0, **values: Any) -> "Scene":
        """The schema's defaults with ``values`` over them, as a tour chapter builds its picture."""
        scene = cls.__new__(cls)
        scene._start("defaults", schema.defaults(), values, size, time, lambda v: None)
        return scene

    def _start(self, name: str, base: Mapping[str, Any], values: Mapping[str, Any], size: Sequence[int],
               time: float, layer) -> None:
        from ..options import TIME_RANGE, parse_seconds

        self.name = name
        self.size = check_size(tuple(size) if isinstance(size, (list, tuple)) else size)
        self.time = parse_seconds("time", str(time), TIME_RANGE)
        self._values = schema.override(base, values, "Scene")
        self._layer = layer(self._values)

    # -- values ----------------------------------------------------------------------------------
    @property
    def values(self) -> dict[str, Any]:
        """Every parameter's value (a copy)."""
        return dict(self._values)

    def changed(self) -> dict[str, Any]:
        """The values that differ from the schema's defaults."""
        return presets.changed(self._values)

    def set(self, **changes: Any) -> "Scene":
        """Change values (checked; nothing changes when one is refused); returns the scene."""
        self._values = schema.override(self._values, changes, "Scene.set")
        return self

    def with_values(self, **changes: Any) -> "Scene":
        """A new scene of the same preset, size and time with ``changes`` over these values."""
        other = Scene.__new__(Scene)
        other._start(self.name, self._values, changes, self.size, self.time, lambda v: self._layer)
        return other

    def __repr__(self) -> str:
        changed = ", ".join(f"{k}={v!r}" for k, v in self.changed().items())
        return f"Scene({self.name!r}, size={self.size}{', ' + changed if changed else ''})"

    # -- pictures --------------------------------------------------------------------------------
    @property
    def renderer(self):
        """The renderer every scene of this process shares, on the shared headless context (made on first
        use), with this scene's painted layer: one set of noise volumes, look-up tables and programs however
        many scenes a notebook makes, as ``playground tour --render`` renders every chapter with one."""
        global _shared, _painted
        from ..probe import context
        from ..render.renderer import Renderer

        ctx = context()  # current again: a window's context may be
        if _shared is None:
            _shared, _painted = Renderer(ctx), None
        if _painted is not self._layer:  # a change of layer marks the weather map for remaking: only on a change
            _shared.set_paint(self._layer)
            _painted = self._layer
        return _shared

    def _size(self, size: Sequence[int] | None) -> tuple[int, int]:
        return self.size if size is None else check_size(tuple(size), "size")

    def image(self, size: Sequence[int] | None = None, *, values: Mapping[str, Any] | None = None,
              time: float | None = None) -> np.ndarray:
        """The tone-mapped picture, (height, width, 3) uint8, top row first: ``playground render``'s PNG
        (of other ``values`` or at another ``time`` where given)."""
        from ..render.still import render_still

        renderer = self.renderer
        render_still(renderer, self._values if values is None else values, self._size(size),
                     time=self.time if time is None else time)
        return renderer.read()

    def linear(self, view: str = "final", size: Sequence[int] | None = None) -> np.ndarray:
        """The linear radiance of the final image or of one term (``view``: single, multiple, ambient, ...),
        (height, width, 3) float32, before exposure and tone mapping."""
        from ..render.still import render_radiance

        values = schema.override(self._values, {"view": view}, "Scene.linear")
        return render_radiance(self.renderer, values, self._size(size), time=self.time)

    def png(self, size: Sequence[int] | None = None) -> bytes:
        return png_bytes(self.image(size))

    def _repr_png_(self) -> bytes:
        return self.png()

    @staticmethod
    def release() -> None:
        """Free the shared renderer's GL objects (the next picture makes a new one)."""
        global _shared, _painted
        if _shared is not None:
            _shared.release()
            _shared, _painted = None, None

    # -- figures ---------------------------------------------------------------------------------
    def views(self, names: Sequence[str] = ("single", "multiple", "ambient", "final"),
              size: Sequence[int] | None = None):
        """The debug views side by side in one matplotlib figure, each titled with its name."""
        from .figures import views_figure

        size = self._size(size)
        pictures = [(name, self.image(size, values=schema.override(self._values, {"view": name}, "Scene.views")))
                    for name in names]
        return views_figure(pictures)

    def compare(self, spp: int = 16, size: Sequence[int] | None = None, *, block: int | None = None,
                march: str = "converged", cache: bool = True):
        """The real-time image against the path-traced truth, term by term: the table of
        ``playground compare`` and, per term, real-time | truth and their difference, shown as HTML.
        The truth is cached (keyed by the values, the size, the samples and the shaders' content)."""
        from ..cache import cache_dir
        from ..options import SPP_RANGE, parse_count
        from ..truth import compare as truth
        from .shown import Comparison

        spp = parse_count("spp", str(spp), SPP_RANGE)
        size = self._size(size)
        block = truth.BLOCK if block is None else block
        folder = cache_dir() / TRUTH_CACHE if cache else None
        rows, images = truth.compare(self.renderer, self._values, size, spp, march, folder, block)
        return Comparison(self.name, rows, truth.pictures(images), size, spp, block, march)

    def animate(self, frames: int = 30, fps: float = 15.0, *, size: Sequence[int] | None = None,
                video: str = "auto", **ramps: tuple[Any, Any]):
        """``frames`` pictures of the wind's drift (frame i at ``time + i / fps``), each ramp ``name=(from, to)``
        moved linearly over them, as ``playground render --frames 0:N --animate name=from:to`` renders them;
        shown as an inline HTML5 video (the ``video`` extra's ffmpeg) or, without it, an animated GIF."""
        from .shown import animation

        return animation(self, frames, fps, self._size(size), video, ramps)

    def phase_plot(self):
        """The phase functions of this scene's droplets (GLSL through the probe) against Mie."""
        return self.figure("phase")

    def figure(self, name: str, *, quick: bool = True):
        """One of ``playground figures`` (phase, height-gradients, noise, erosion, octaves, integration,
        blue-noise, ladder) for this scene's values, as a matplotlib figure."""
        from ..teach import figures

        figures.require_libraries()
        if name not in figures.BY_NAME:
            raise PlaygroundError(f"figure {schema.clip(str(name))!r}: no such figure (figures: {', '.join(figures.NAMES)})")
        chosen = figures.BY_NAME[name]
        opts = figures.options(self._values, quick=quick)
        return chosen.draw(chosen.compute(opts))

    def sliders(self, names: str | Sequence[str] | None = None, *, preview_scale: float = 0.25,
                rest_s: float = 0.4, size: Sequence[int] | None = None):
        """Widgets for parameters generated from the schema (a group's name, a list of names, or every
        parameter), grouped as the window's panel groups them, beside the picture: a change shows a
        preview at ``preview_scale`` of the size at once and the full picture once the sliders have
        rested ``rest_s`` seconds."""
        from .sliders import Sliders

        return Sliders(self, names, preview_scale=preview_scale, rest_s=rest_s, size=self._size(size))
