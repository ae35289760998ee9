"""The light march's samples take the frame's fraction of each of their steps, as the primary ones do
(lighting/light_march.glsl, render/jitter.glsl): over the temporal window a few light steps then stand for
several times as many."""

from __future__ import annotations

from helpers.render import fast_values, renderer
from playground.bench.ladder import rmse


def converged(**changes):
    r = renderer()
    r.render_converged(fast_values(light_volume=False, taa_frames=4, **changes), (64, 36))
    return r.read()


def test_over_the_window_two_jittered_light_steps_come_near_thirty_two():
    """The converged frame with 2 light steps against the one with 32 (the march's own, no light volume):
    RMSE below 0.013 (measured 0.0114). Planted: the light's samples at their steps' midpoints in every
    frame (the clouds pass handing 1/2 for the frame's fraction) -> 0.0149."""
    assert rmse(converged(light_steps=2), converged(light_steps=32)) < 0.013
