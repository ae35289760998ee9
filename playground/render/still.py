"""A still view rendered to convergence, in either render mode: the real-time image's whole
temporal window, or the path tracer's samples; and its linear radiance as a float array.

The CLI's ``render``, ``compare`` and the tests share these, so that "converged" means one thing.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np



def render_still(renderer, values: Mapping[str, Any], size: tuple[int, int], *, time: float = 0.0,
                 spp: int = 64, output=None):
    """The converged image of a still view: ``spp`` frames path-traced, one temporal window real-time,
    and both beside each other (split, difference): ``spp`` frames, or the window if it is longer."""
    from .path_tracer import path_traced, traces

    if traces(values):
        frames = spp if path_traced(values) else max(spp, int(values["taa_frames"]))
        for k in range(frames):
            output = renderer.render(values, size, time=time, frame=k, output=output)
        return output
    return renderer.render_converged(values, size, time=time, output=output)


def render_radiance(renderer, values: Mapping[str, Any], size: tuple[int, int], *, time: float = 0.0,
                    spp: int = 64) -> np.ndarray:
    """The final image's linear radiance (height, width, 3) float32, top row first: the present pass
    into a float target, which skips exposure, tone mapping and sRGB."""
    fbo = renderer.target("radiance", tuple(size), 4, "f4")
    render_still(renderer, values, size, time=time, spp=spp, output=fbo)
    width, height = fbo.size
    data = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(height, width, 4)
    return np.ascontiguousarray(data[::-1, :, :3])


