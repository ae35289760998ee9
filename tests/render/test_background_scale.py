"""The background at a share of the output (background_scale): its pass draws the whole view into the smaller
target, and the present pass stretches it bilinear (render/present.frag's backgroundAt)."""

from __future__ import annotations

import numpy as np

from helpers.render import fast_values, renderer


def frame(**changes):
    r = renderer()
    r.render_converged(fast_values(taa_frames=1, **changes), (64, 36))
    return r, r.read().astype(float)


def test_a_half_background_draws_the_whole_view_and_comes_near_the_full_one():
    """Against the full background, mean absolute difference below 3/255 (measured 1.35, the horizon's and the
    ground's edges blurred; a quarter background 2.9); its target half the output's size. Planted: the
    background's rays from the output's size (u_resolution) rather than its target's -> the view's lower left
    quarter stretched over the frame, 34.8/255."""
    _, full = frame()
    r, half = frame(background_scale="half")
    assert r.read_float("background").shape[:2] == (18, 32)
    assert np.abs(half - full).mean() < 3.0, np.abs(half - full).mean()

