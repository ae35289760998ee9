"""The split and difference views headless: the difference's colour scale on known offsets, its linear
output, and a real-time frame that runs none of the truth's passes."""

from __future__ import annotations

import numpy as np

from playground.render.still import render_radiance
from playground.render.path_tracer import LUMINANCE

from helpers.render import fast_values, renderer

DISPLAY = ["render/truth_display.glsl"]


def test_a_known_offset_gives_the_diverging_colour(probe):
    """delta = offset * tint, the tint's luminance 1 (Rec. 709): shown at offset / scale of the way from
    black to the red of +1 or the blue of -1, clamped beyond."""
    offsets = np.array([-1.0, -0.2, -0.05, 0.0, 0.05, 0.1, 0.2, 0.6], np.float32)
    scale = 0.2
    tint = np.array([2.0, 0.5, 3.0]) / float(np.dot(LUMINANCE, [2.0, 0.5, 3.0]))
    got = probe("differenceDisplayed(offset * vec3(tr, tg, tb))", includes=DISPLAY, defines={"LINEAR_OUTPUT": 0},
                uniforms={"u_truthDifferenceScale": scale, "u_luminanceWeights": tuple(map(float, LUMINANCE))},
                offset=offsets, tr=tint[0], tg=tint[1], tb=tint[2])
    t = np.clip(offsets / scale, -1.0, 1.0)[:, None]
    red, blue = np.array([1.0, 0.35, 0.1]), np.array([0.15, 0.45, 1.0])
    expected = np.where(t >= 0, t * red, -t * blue)
    # Measured: 1.2e-8 at most. Planted: the colours of the two signs swapped 0.9; the scale ignored
    # 0.8; the green channel's difference instead of the luminance's 0.50.
    np.testing.assert_allclose(got, expected, atol=1e-5)
    assert got[3].tolist() == [0.0, 0.0, 0.0]


def test_the_difference_view_writes_truth_minus_real_time_radiance_into_a_float_output():
    """With --out FILE.npy the view gives the signed difference per channel: the truth's radiance at
    n samples minus the converged real-time image's, each rendered alone."""
    r = renderer()
    size, n = (24, 14), 5
    truth_alone = r.pass_named("truth")
    diff = render_radiance(r, fast_values(render_mode="difference"), size, spp=n)
    assert truth_alone.samples == n  # max(spp, taa_frames) frames (n > taa_frames): the window full and n samples
    truth_alone.restart()  # the same view: the sums would otherwise go on to 2n
    truth = render_radiance(r, fast_values(render_mode="path-traced"), size, spp=n)
    real_time = render_radiance(r, fast_values(), size)
    # Measured: 0 (the same passes); with the sign swapped (the planted fault) twice the difference,
    # whose largest is 1.37 here.
    np.testing.assert_allclose(diff, truth - real_time, atol=1e-5)
    assert np.abs(diff).max() > 0.05


def test_a_real_time_frame_runs_none_of_the_truths_passes():
    """The truth's passes are disabled in real-time (they cost nothing), and run in every mode that
    shows the truth; the real-time passes run beside them in split and difference."""
    from playground.render.renderer import Renderer
    from playground.probe import context

    r = Renderer(context())
    try:
        runs = lambda: {name: r.pass_named(name).runs for name in ("clouds", "resolve", "truth", "truth_mean")}
        r.render(fast_values(), (16, 9))
        # Planted: the tracer enabled in every mode (enabled=None): truth 1.
        assert runs() == {"clouds": 1, "resolve": 1, "truth": 0, "truth_mean": 0}
        r.render(fast_values(render_mode="path-traced"), (16, 9))
        assert runs() == {"clouds": 1, "resolve": 1, "truth": 1, "truth_mean": 1}
        for k, mode in enumerate(("split", "difference")):
            r.render(fast_values(render_mode=mode), (16, 9), frame=k)
        assert runs() == {"clouds": 3, "resolve": 3, "truth": 3, "truth_mean": 3}
        assert r.pass_named("truth").samples == 3  # one view of one truth: the sums kept across the modes
    finally:
        r.release()
