"""The unified temporal anti-aliasing (glsl/render/jitter.glsl, glsl/render/resolve.frag,
playground/render/renderer.py): the per-frame N-rooks pixel offsets, the window's convergence
toward a many-sample render, and the history's reset and reprojection.

Frames are small (48x27 or less) with short marches, so the whole file runs in a few
seconds on llvmpipe.
"""

from __future__ import annotations

import numpy as np
import pytest

from playground.render import bluenoise
from playground import schema
from playground.bench.ladder import rmse
from playground.render.renderer import Renderer
from playground.render.uniforms import pixel_offsets
from playground.probe import context

from helpers.render import fast_values

SIZE = (48, 27)


@pytest.mark.parametrize("n", range(1, 9))
def test_per_frame_pixel_offsets_are_the_n_rooks_offsets(fresh, n):
    values = fast_values(taa_frames=n, max_steps=16)
    sent = []
    for frame in range(n):
        fresh.render(values, (8, 8), frame=frame)
        k, offset = fresh.jitter
        assert k == frame
        # What the clouds program was given, not only what the host meant to give it.
        uniform = fresh.program("clouds", values)["u_pixelJitter"].value
        assert uniform == pytest.approx(offset, abs=0)
        sent.append(offset)
    sent = np.array(sent, dtype=np.float32)
    np.testing.assert_array_equal(sent, bluenoise.n_rooks(n))
    np.testing.assert_array_equal(sent, pixel_offsets(n))
    # One sample in each row and each column of the N x N grid over the pixel.
    cells = np.floor((sent + 0.5) * n).astype(int)
    assert sorted(cells[:, 0]) == list(range(n))
    assert sorted(cells[:, 1]) == list(range(n))


def test_frame_k_of_the_window_is_frame_number_mod_n(fresh):
    values = fast_values(taa_frames=3, max_steps=16)
    for frame in (0, 1, 2, 3, 4, 7):
        fresh.render(values, (8, 8), frame=frame)
        assert fresh.jitter[0] == frame % 3


def _window(r: Renderer, values: dict, frames: int) -> list[np.ndarray]:
    """The resolved image after each of the first ``frames`` frames."""
    out = []
    for k in range(frames):
        r.render(values, SIZE, frame=k)
        out.append(r.read())
    return out


def test_n_jittered_frames_of_a_still_view_converge_toward_a_many_sample_render(fresh):
    view = dict(max_distance=25000.0, max_steps=1200)
    # The many-sample render: 8-frame window of steps a sixteenth as long.
    truth_values = fast_values(**view, step_size=25.0, taa_frames=8)
    truth = _window(fresh, truth_values, 8)[-1]
    values = fast_values(**view, step_size=400.0, taa_frames=4)
    errors = [rmse(image, truth) for image in _window(fresh, values, 4)]
    # Each frame of the window adds one N-rooks cell and one sub-segment: the mean
    # of the window comes closer to the many-sample render as it fills.
    assert errors[3] < 0.7 * errors[0], errors
    assert errors[3] <= errors[1] <= errors[0] + 1e-3, errors
    # And a full window of long steps beats a single frame of steps N times shorter
    # only in sampling, not in cost: the window took one long-step frame per frame.
    assert fresh.history_length == 4


def test_the_window_is_the_mean_of_its_frames(fresh):
    values = fast_values(taa_frames=3, max_steps=64)
    frames = []
    for k in range(3):
        fresh.render(values, (16, 9), frame=k)
        frames.append(fresh.read_float("clouds"))
    np.testing.assert_allclose(fresh.read_float("resolved"), np.mean(frames, axis=0), rtol=1e-5, atol=1e-6)


def test_the_history_resets_when_a_parameter_changes(fresh):
    a = fast_values(taa_frames=3)
    b = schema.override(a, {"coverage": 0.62}, "test")
    for k in range(3):
        fresh.render(a, SIZE, frame=k)
    assert fresh.history_length == 3
    resets = fresh.history_resets
    fresh.render(b, SIZE, frame=3)
    assert fresh.history_length == 1 and fresh.history_resets == resets + 1
    alone = Renderer(context())
    try:
        alone.render(b, SIZE, frame=3)
        # Nothing of the old frames is left in the image: it is frame 3 of b on its own.
        np.testing.assert_array_equal(fresh.read(), alone.read())
    finally:
        alone.release()


def test_a_parameter_only_the_present_pass_reads_keeps_the_history(fresh):
    a = fast_values(taa_frames=3)
    for k in range(3):
        fresh.render(a, SIZE, frame=k)
    fresh.render(schema.override(a, {"exposure": 1.7}, "test"), SIZE, frame=3)
    assert fresh.history_length == 3


def test_the_history_resets_when_the_size_or_the_window_changes(fresh):
    a = fast_values(taa_frames=3)
    for k in range(3):
        fresh.render(a, SIZE, frame=k)
    fresh.render(a, (40, 22), frame=3)
    assert fresh.history_length == 1
    fresh.render(schema.override(a, {"taa_frames": 4}, "test"), (40, 22), frame=4)
    assert fresh.history_length == 1


def _moved(values: dict) -> dict:
    target = list(values["camera_target"])
    target[0] += 150.0
    return schema.override(values, {"camera_target": tuple(target)}, "test")


def test_without_reprojection_the_history_resets_when_the_camera_moves(fresh):
    fresh.reprojection = False
    a = fast_values(taa_frames=3)
    for k in range(3):
        fresh.render(a, SIZE, frame=k)
    fresh.render(_moved(a), SIZE, frame=3)
    assert fresh.history_length == 1


def test_with_reprojection_a_moving_camera_keeps_its_history(fresh):
    a = fast_values(taa_frames=3, step_size=300.0)
    for k in range(3):
        fresh.render(a, SIZE, frame=k)
    b = _moved(a)
    fresh.render(b, SIZE, frame=3)
    assert fresh.history_length == 3
    kept = fresh.read()
    converged = Renderer(context())
    try:
        converged.render_converged(b, SIZE)
        target = converged.read()
        converged.reset_history()
        converged.render(b, SIZE, frame=3)
        alone = converged.read()
    finally:
        converged.release()
    # The reprojected window is closer to the converged view than the one new frame is.
    assert rmse(kept, target) < rmse(alone, target)
