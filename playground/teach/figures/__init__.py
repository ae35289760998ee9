"""``playground figures``: the talk's figures, made by the project's own code.

Every figure is one entry of :data:`FIGURES`: a function that computes its data
(``playground/teach/figures/data.py``: the GLSL through the probe, the renderer's noise, the
blue noise, the bench's JSON) and one that draws it (``playground/teach/figures/plots.py``,
matplotlib). The data functions need no matplotlib, so the tests check the numbers
behind a figure against numpy without making an image.

matplotlib (and miepython, for the Mie reference) are the optional extra ``figures``:
the figures are a tool for talks and documents, not something the renderer needs.
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping

from ... import schema
from ...errors import PlaygroundError
from . import data

#: The bench JSON the ladder figure reads by default: the file ``playground bench`` writes by default.
DEFAULT_BENCH = Path("out/bench.json")
DEFAULT_OUT = Path("out/figures")
INSTALL_HINT = "pip install 'cloud-playground[figures]' (in a checkout: pip install -e '.[figures]')"

#: Small noise and one droplet size: the whole set in seconds (the tests' sizes).
QUICK = {"base_noise_size": 32, "detail_noise_size": 16, "weather_size": 64}


@dataclass(frozen=True)
class Options:
    """What the figures are made from: parameter values, the bench JSON, and whether to use small sizes."""

    values: Mapping[str, Any]
    bench: Path = DEFAULT_BENCH
    quick: bool = False


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str
    compute: Callable[[Options], dict]
    draw: Callable[[dict], Any]  # -> matplotlib.figure.Figure


def _plots():
    from . import plots

    return plots


FIGURES: tuple[Figure, ...] = (
    Figure("phase", "HG, Draine and Jendersie-d'Eon (GLSL) against Mie (miepython) at a few droplet sizes",
           lambda o: data.phase_functions((5.0,) if o.quick else (5.0, 10.0, 20.0)),
           lambda d: _plots().phase_functions(d)),
    Figure("height-gradients", "stratus and cumulus height gradients and the blends between (GLSL)",
           lambda o: data.height_gradients(o.values), lambda d: _plots().height_gradients(d)),
    Figure("noise", "base and detail noise sampled by the shader over 2x2 tiles",
           lambda o: data.noise_slices(o.values), lambda d: _plots().noise_slices(d)),
    Figure("erosion", "density after erosion against the base noise, by profile and by detail (GLSL)",
           lambda o: data.erosion_curves(o.values), lambda d: _plots().erosion_curves(d)),
    Figure("octaves", "each multiple-scattering octave against the optical depth (GLSL)",
           lambda o: data.octave_contributions(o.values), lambda d: _plots().octave_contributions(d)),
    Figure("integration", "naive sum and Hillaire's step converging with the step (GLSL)",
           lambda o: data.step_convergence(), lambda d: _plots().step_convergence(d)),
    Figure("blue-noise", "blue-noise and white-noise textures and their spectra",
           lambda o: data.noise_spectra(32 if o.quick else 64), lambda d: _plots().noise_spectra(d)),
    Figure("ladder", "time and PSNR per rung of the optimisation ladder, from the bench's JSON",
           lambda o: data.ladder(o.bench), lambda d: _plots().ladder(d)),
)
BY_NAME = {f.name: f for f in FIGURES}
NAMES = tuple(BY_NAME)


def require_libraries() -> None:
    """A one-line refusal, with the install command, where the extra is not installed."""
    missing = [m for m in ("matplotlib", "miepython") if importlib.util.find_spec(m) is None]
    if missing:
        raise PlaygroundError(f"figures need {' and '.join(missing)} (the 'figures' extra): {INSTALL_HINT}")


def options(values: Mapping[str, Any] | None = None, bench: Path = DEFAULT_BENCH, quick: bool = False) -> Options:
    values = schema.defaults() if values is None else values
    if quick:
        values = schema.override(values, QUICK, "figures --quick")
    return Options(values, Path(bench), quick)


def selected(only: list[str] | None, opts: Options, say: Callable[[str], None]) -> list[Figure]:
    """The figures to make: those named (each must exist), or all; the ladder left out, with one
    line, when its JSON is missing and it was not asked for by name."""
    if not only:
        if opts.bench.is_file():
            return list(FIGURES)
        say(f"no bench JSON at {opts.bench} (write one with 'playground bench', or name one with --bench): "
            "the ladder figure is skipped")
        return [f for f in FIGURES if f.name != "ladder"]
    for name in only:
        if name not in BY_NAME:
            raise PlaygroundError(f"--only {name}: no such figure (figures: {', '.join(NAMES)})")
    return [BY_NAME[name] for name in dict.fromkeys(only)]


def write(figure: Figure, opts: Options, out_dir: Path) -> tuple[Path, dict]:
    """Compute, draw and save one figure as out_dir/NAME.png; return the path and its data."""
    numbers = figure.compute(opts)
    drawing = figure.draw(numbers)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{figure.name}.png"
    drawing.savefig(path)
    return path, numbers
