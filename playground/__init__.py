"""Cloud Playground: real-time volumetric cloud shaders, headless or live.

The package compiles the GLSL library in ``glsl/`` through moderngl, drives it
from one parameter schema (:mod:`playground.schema`) and renders it through one
frame pipeline (:mod:`playground.render.renderer`) that serves the window, the
headless renderer, the benchmark and the tests.
"""

import os
from pathlib import Path

__version__ = "0.1.0"

_PACKAGE = Path(__file__).resolve().parent
#: The project root of a source checkout (or an editable install): ``glsl/`` and ``presets/``
#: live beside the package there.
ROOT = _PACKAGE.parent


def _data(name: str) -> Path:
    """The folder ``name`` inside the package (an installed wheel carries it there, see
    pyproject.toml), else beside it (a source checkout, an editable install)."""
    inside = _PACKAGE / name
    return inside if inside.is_dir() else ROOT / name


#: The shader library; $CLOUD_PLAYGROUND_GLSL points it at a copy to experiment on.
GLSL_ROOT = Path(os.environ.get("CLOUD_PLAYGROUND_GLSL") or _data("glsl")).resolve()
PRESETS_ROOT = _data("presets")
TOURS_ROOT = _data("tours")
