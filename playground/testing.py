"""Assertions for tests of one's own GLSL: golden images, and values that must be finite.

The pytest plugin (:mod:`playground.pytest_plugin`) hands these out as fixtures; inside a test run
with the plugin they can also be imported::

    from playground.testing import assert_finite, assert_image_close

    def test_softstep_picture(glsl_eval):
        image = glsl_eval("softStep(x, 0.5)", includes=["softstep.glsl"], x=...).reshape(32, 32)
        assert_finite(image, "softstep")
        assert_image_close(image, "softstep", rmse=0.01)

A golden is an 8-bit PNG in ``goldens/`` beside the test file. An image is compared with it as
8-bit (a float image, which must lie in [0, 1], is scaled by 255 and rounded, as a golden is
written), by the root-mean-square difference of all its values in units of full scale. On a
failure the image is written beside the golden as ``NAME.actual.png``, with ``NAME.diff.png``
(the largest difference over the channels, scaled so that the largest in the image is white),
and the message names both; a pass or an update removes them. ``pytest --update-goldens``
writes the goldens from the images instead of comparing.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: the folder, beside a test file, that holds its golden images
GOLDENS_FOLDER = "goldens"
#: a golden's name: a file stem, no folders
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
#: how many non-finite positions a message lists
_SHOWN = 5


@dataclass
class Goldens:
    """Where a test's golden images live, and whether this run rewrites them."""

    folder: Path
    update: bool = False
    #: every golden this run wrote (the plugin reports them at the end)
    written: list[Path] = field(default_factory=list)

    def paths(self, name: str) -> tuple[Path, Path, Path]:
        """The golden, actual and difference images of ``name``."""
        if not isinstance(name, str) or not _NAME.match(name) or name.endswith(".png"):
            raise ValueError(f"golden name {name!r}: expected a file stem of letters, digits, '_', '-' and '.', "
                             "e.g. 'softstep'")
        return (self.folder / f"{name}.png", self.folder / f"{name}.actual.png", self.folder / f"{name}.diff.png")


#: the running test's goldens, set by the plugin around each test (a stack: a pytest run
#: inside a test, as pytester makes, pushes its own)
_running: list[Goldens] = []


def assert_finite(values, what: str = "values") -> None:
    """Fail when any value is NaN or infinite, saying how many of each and where the first are."""
    __tracebackhide__ = True
    array = np.asarray(values)
    if not np.issubdtype(array.dtype, np.inexact):
        return  # integers and booleans are always finite
    bad = ~np.isfinite(array)
    count = int(bad.sum())
    if count == 0:
        return
    nan = int(np.isnan(array).sum())
    positive = int(np.isposinf(array).sum()) if not np.iscomplexobj(array) else 0
    where = ", ".join(str(tuple(int(i) for i in index)) for index in np.argwhere(bad)[:_SHOWN])
    more = ", ..." if count > _SHOWN else ""
    raise AssertionError(f"{what}: {count} of {array.size} values are not finite ({nan} NaN, {positive} +Inf, "
                         f"{count - nan - positive} -Inf); at index {where}{more}")


def to_uint8(image, what: str = "image") -> np.ndarray:
    """The image as a golden stores it: uint8, (H, W) or (H, W, 3 or 4).

    uint8 is kept; a float image must be finite and lie in [0, 1] and is scaled by 255 and
    rounded. A trailing channel axis of 1 is dropped.
    """
    __tracebackhide__ = True
    array = np.asarray(image)
    if array.ndim == 3 and array.shape[2] == 1:
        array = array[:, :, 0]
    if array.ndim not in (2, 3) or (array.ndim == 3 and array.shape[2] not in (3, 4)) or 0 in array.shape:
        raise AssertionError(f"{what}: an image is (height, width) or (height, width, 1, 3 or 4), got shape {array.shape}")
    if array.dtype == np.uint8:
        return array
    if not np.issubdtype(array.dtype, np.floating):
        raise AssertionError(f"{what}: an image is uint8 or float in [0, 1], got {array.dtype}")
    assert_finite(array, what)
    low, high = float(array.min()), float(array.max())
    if low < 0.0 or high > 1.0:
        raise AssertionError(f"{what}: a float image must lie in [0, 1] to be stored as an 8-bit PNG; its values "
                             f"span [{low:.4g}, {high:.4g}] (scale or tone-map it first)")
    return np.rint(array * 255.0).astype(np.uint8)


def image_rmse(a: np.ndarray, b: np.ndarray) -> float:
    """Root-mean-square difference of two uint8 images of one shape, in units of full scale (255)."""
    d = (a.astype(np.float64) - b.astype(np.float64)) / 255.0
    return float(np.sqrt(np.mean(d * d)))


def difference_image(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b|, the largest over the channels, scaled so that the largest difference is 255."""
    d = np.abs(a.astype(np.int16) - b.astype(np.int16))
    if d.ndim == 3:
        d = d.max(axis=2)
    top = int(d.max())
    return np.zeros(d.shape, np.uint8) if top == 0 else np.rint(d * (255.0 / top)).astype(np.uint8)


#: The largest golden read (width, height): a picture past it is refused before it is decoded.
MAX_GOLDEN = (8192, 8192)


def _read_png(path: Path) -> np.ndarray:
    from .errors import PlaygroundError
    from .files import read_image

    try:
        picture = read_image(path, MAX_GOLDEN, "a golden")
    except PlaygroundError as exc:
        raise AssertionError(f"{exc} (rewrite it with pytest --update-goldens)") from None
    if picture.mode not in ("L", "RGB", "RGBA"):
        raise AssertionError(f"{path}: a golden is an 8-bit L, RGB or RGBA PNG, this one is {picture.mode} "
                             "(rewrite it with pytest --update-goldens)")
    return np.asarray(picture).copy()


def _write_png(path: Path, image: np.ndarray) -> Path:
    from .files import save_png

    return save_png(image, path)


def _shape(image: np.ndarray) -> str:
    return "x".join(str(n) for n in (image.shape[1], image.shape[0], *image.shape[2:]))


def _current(goldens: Goldens | str | Path | None) -> Goldens:
    if isinstance(goldens, Goldens):
        return goldens
    if goldens is not None:
        return Goldens(Path(goldens))
    if not _running:
        raise RuntimeError("assert_image_close: no running test to take the goldens folder from; pass goldens=FOLDER "
                           "or run under pytest with the playground plugin")
    return _running[-1]


def assert_image_close(image, name: str, *, rmse: float = 0.01, goldens: Goldens | str | Path | None = None) -> Path:
    """Compare ``image`` with the golden ``name`` (``goldens/NAME.png`` beside the test); return the golden's path.

    ``rmse``: the largest root-mean-square difference allowed, in units of full scale.
    ``goldens``: the folder (or :class:`Goldens`); by default the running test's.
    Fails when the golden is missing, when the shapes differ, or when the difference exceeds
    ``rmse``; then the image (and, when the shapes agree, the difference) is written beside
    the golden and the message names the files.
    """
    __tracebackhide__ = True
    bound = float(rmse)
    if not 0.0 <= bound < float("inf"):
        raise ValueError(f"assert_image_close: rmse={rmse!r}: expected a finite number >= 0")
    where = _current(goldens)
    golden, actual, diff = where.paths(name)
    image8 = to_uint8(image, name)
    if where.update:
        _write_png(golden, image8)
        where.written.append(golden)
        _remove(actual, diff)
        return golden
    if not golden.is_file():
        _write_png(actual, image8)
        raise AssertionError(f"{name}: no golden image {golden}; run pytest --update-goldens to write it "
                             f"(this image: {actual})")
    expected = _read_png(golden)
    if expected.shape != image8.shape:
        _write_png(actual, image8)
        raise AssertionError(f"{name}: the image is {_shape(image8)} and the golden {golden} is {_shape(expected)}; "
                             f"actual: {actual} (run pytest --update-goldens if the new size is right)")
    error = image_rmse(image8, expected)
    if error > bound:
        _write_png(actual, image8)
        _write_png(diff, difference_image(image8, expected))
        worst = np.abs(image8.astype(np.int16) - expected.astype(np.int16))
        worst = worst.max(axis=2) if worst.ndim == 3 else worst
        row, column = np.unravel_index(int(np.argmax(worst)), worst.shape)
        raise AssertionError(f"{name}: RMSE {error:.4g} > {bound:g} against {golden} (largest difference "
                             f"{worst[row, column] / 255:.3g} at row {row}, column {column}); actual: {actual}; "
                             f"difference: {diff}")
    _remove(actual, diff)
    return golden


def _remove(*paths: Path) -> None:
    """Forget the failure pictures of an earlier run, so that none outlives the failure it showed."""
    for path in paths:
        path.unlink(missing_ok=True)


def render_image(renderer, preset: str | Path | None = None, *, size: tuple[int, int] = (32, 32),
                 values=None, time: float = 0.0, converged: bool = False, target: str | None = None) -> np.ndarray:
    """One frame of the frame pipeline through ``renderer`` (a :class:`playground.render.renderer.Renderer`).

    ``preset``: a preset name or .toml file (the default preset when None); ``values``: parameter
    values over it, checked against the schema. ``converged``: the whole temporal window rather
    than its first frame. ``target``: None for the presented frame, (H, W, 3) uint8 sRGB; or a
    float target of :meth:`~playground.render.renderer.Renderer.read_float` (``"resolved"``: the clouds'
    in-scattered radiance and transmittance), (H, W, 4) float32. The history is reset first, so
    that a frame depends on its arguments alone, not on the frames rendered before it.
    """
    from . import presets, schema
    from .probe import context

    context()  # current again: a render or a window since may have changed the current context
    chosen = schema.override(presets.values_for(preset), dict(values or {}), "playground_render")
    renderer.reset_history()
    if converged:
        from .render.still import render_still

        render_still(renderer, chosen, size, time=time)
    else:
        renderer.render(chosen, size, time=time)
    return renderer.read() if target is None else renderer.read_float(target)
