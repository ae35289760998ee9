"""The playground in a Jupyter notebook: a :class:`Scene` with inline pictures, sliders generated from the
schema, the debug views, the truth beside the real-time image, animations and the talk's figures.

    from playground.notebook import Scene
    scene = Scene("sunset", size=(640, 360))
    scene                               # the picture
    scene.sliders("lighting")           # the lighting group's sliders beside it
    scene.compare(spp=16)               # real-time | truth | difference, and compare's table

Headless through EGL: a teaching server needs no display and no GPU. A refused value shows as its one
line in IPython (``PlaygroundError: Scene: coverage=2: out of range; allowed 0 .. 1``), as the command line
shows it, not as a traceback (:meth:`PlaygroundError._render_traceback_`); imported inside IPython, it
shows a returned matplotlib figure inline whichever backend is active.
"""

from __future__ import annotations

from ..errors import PlaygroundError
from .scene import Scene

__all__ = ["Scene", "PlaygroundError"]


def _figure_png(figure) -> bytes:
    import io

    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return buffer.getvalue()


def _setup_ipython() -> None:
    try:
        from IPython import get_ipython
    except ImportError:
        return
    shell = get_ipython()
    if shell is None:
        return
    try:
        from matplotlib.figure import Figure
    except ImportError:
        return
    shell.display_formatter.formatters["image/png"].for_type(Figure, _figure_png)


_setup_ipython()
