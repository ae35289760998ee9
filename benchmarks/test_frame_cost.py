"""The per-frame cost of the default preset, as a pytest-benchmark benchmark.

Not part of the test run (pyproject's testpaths is ``tests``, and its addopts
disable benchmarks); run it with::

    python -m pytest benchmarks --benchmark-enable

Each round renders one frame of the temporal window (the window filled first, so
that every round is a steady-state frame) and waits for the GL to finish it, so
the time is the frame's, not only its submission's. ``render_scale`` is measured
at each of its values; the size is the CLI bench's default.
"""

from __future__ import annotations

import itertools

import pytest

from playground import presets, schema
from playground.gpu.context import create_context
from playground.render.renderer import Renderer
from playground.schema import RENDER_SCALES

SIZE = (640, 360)


@pytest.fixture(scope="module")
def renderer():
    r = Renderer(create_context("egl"))
    yield r
    r.release()


@pytest.mark.parametrize("scale", list(RENDER_SCALES))
def test_frame_cost_of_the_default_preset(benchmark, renderer, scale):
    values = schema.override(presets.values_for(None), {"render_scale": scale}, "benchmark")
    renderer.render_converged(values, SIZE)  # compile, bake, fill the window
    frames = itertools.count(int(values["taa_frames"]))
    ctx = renderer.ctx

    def frame():
        renderer.render(values, SIZE, frame=next(frames))
        ctx.finish()

    benchmark.extra_info.update(size=f"{SIZE[0]}x{SIZE[1]}", renderer=ctx.info.get("GL_RENDERER", "?"),
                                taa_frames=values["taa_frames"], step_size=values["step_size"])
    benchmark.pedantic(frame, rounds=10, warmup_rounds=2, iterations=1)
    assert renderer.history_length == values["taa_frames"]
