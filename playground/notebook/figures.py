"""Matplotlib figures of a scene's pictures (the ``figures`` extra), made with the object-oriented API and
no display: a notebook shows a returned figure inline."""

from __future__ import annotations

from typing import Sequence

import numpy as np


def views_figure(pictures: Sequence[tuple[str, np.ndarray]], inches_wide: float = 4.0):
    """The pictures side by side in one row, each titled with its view's name."""
    from matplotlib.figure import Figure

    from ..teach.figures import require_libraries

    require_libraries()
    h, w = pictures[0][1].shape[:2]
    fig = Figure(figsize=(inches_wide * len(pictures), inches_wide * h / w + 0.5), layout="constrained")
    for ax, (name, picture) in zip(fig.subplots(1, len(pictures), squeeze=False)[0], pictures):
        ax.imshow(picture)
        ax.set_title(name)
        ax.set_axis_off()
    return fig
