"""Shared helpers for tests that render whole frames: small, fast settings."""

from __future__ import annotations

from playground import schema
from playground.render.renderer import Renderer
from playground.probe import context

#: Small noise textures and a short march keep a 48x27 frame well under a second on llvmpipe.
FAST = {
    "base_noise_size": 32,
    "detail_noise_size": 16,
    "weather_size": 64,
    "max_steps": 96,
    "step_size": 250.0,
    "light_steps": 3,
    # The world beyond the near shadow map and the march (docs/environment.md): a second shadow pass and a
    # larger clouds program to compile for every variant; tests/render/test_far_field.py and
    # tests/glsl/test_environment.py turn them on where they are measured.
    "far_shadows": False,
    "far_field": False,
}

_renderer: Renderer | None = None


def renderer() -> Renderer:
    """One renderer on the shared probe context, reused across tests."""
    global _renderer
    ctx = context()  # made current, whatever a test in between made current
    if _renderer is None:
        _renderer = Renderer(ctx)
    return _renderer


def fast_values(**changes) -> dict:
    return schema.override(schema.defaults(), {**FAST, **changes}, "test")


def render(values: dict, size=(48, 27), time: float = 0.0):
    r = renderer()
    r.render(values, size, time=time)
    return r.read()
