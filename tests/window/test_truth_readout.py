"""The ground truth in the live window (render_mode split and difference): both images come from the one
frame pipeline, and are checked against renders of each alone by a second renderer on the window's own
context; the truth's sample count while still and what restarts it; its convergence there."""

from __future__ import annotations

import numpy as np
import pytest

from playground.render.path_tracer import LUMINANCE
from playground.window.truth_readout import readout

from helpers.render import FAST

pytestmark = pytest.mark.window

SIZE = (48, 27)


def scene_frames(app, n: int) -> np.ndarray:
    app.capture = True
    for _ in range(n):
        assert app.step()
    return app.last_scene


def open_app(make_app, mode: str, size=SIZE):
    app = make_app(size=size)
    assert app.set_params({**FAST, "render_mode": mode})
    return app


def samples(app) -> int:
    return app.renderer.pass_named("truth").samples


def reference(app, mode: str, frames: int, *, seed: int = 0, read: str = "rgba8") -> np.ndarray:
    """The window's view rendered alone (``mode`` real-time or path-traced) by a fresh renderer on the
    window's context, ``frames`` frames from 0: the RGBA8 image, the final linear radiance ("radiance")
    or the truth's mean ("truth_mean")."""
    from playground.render.renderer import Renderer
    from playground.render.still import render_radiance

    size = app.framebuffer_size()
    ref = Renderer(app.ctx)
    ref.set_paint(app.renderer.paint)
    ref.pass_named("truth").seed = seed
    values = {**app.values, "render_mode": mode}
    try:
        if read == "radiance":
            return render_radiance(ref, values, size, time=app.time, spp=frames)
        for k in range(frames):
            ref.render(values, size, time=app.time, frame=k)
        return ref.read() if read == "rgba8" else ref.read_float(read)
    finally:
        ref.release()


def diverging(d: np.ndarray) -> np.ndarray:
    """The difference view's colour scale in numpy, as glsl/render/truth_display.glsl documents it:
    black at 0, (1, 0.35, 0.1) at +1, (0.15, 0.45, 1) at -1, linear between, clamped beyond."""
    d = np.clip(d, -1.0, 1.0)[..., None]
    return np.where(d >= 0, d * np.array([1.0, 0.35, 0.1]), -d * np.array([0.15, 0.45, 1.0]))


def test_split_shows_the_real_time_image_left_and_the_truth_right(make_app):
    app = open_app(make_app, "split")
    shown = scene_frames(app, 4).astype(int)
    n = samples(app)
    assert n == 4 and readout(app)[0] == "truth: 4 samples per pixel"
    split = SIZE[0] // 2  # the first column of the truth's half, under the divider
    real_time = reference(app, "real-time", app.values["taa_frames"]).astype(int)  # one converged window
    truth = reference(app, "path-traced", n).astype(int)
    # Measured: both halves 0 levels off their references (one pipeline, one context). Halves swapped
    # (the planted fault, inTruthHalf testing x < split): 145 and 141 levels; the two references differ
    # by 13.6 levels on average, so a half that showed the other image could not pass.
    assert np.abs(shown[:, :split] - real_time[:, :split]).max() <= 1
    assert np.abs(shown[:, split + 1:] - truth[:, split + 1:]).max() <= 1
    assert np.abs(real_time - truth).mean() > 5.0
    assert (shown[:, split] == 255).all()  # the divider, one column


def test_difference_maps_truth_minus_real_time_luminance_through_the_diverging_scale(make_app):
    app = open_app(make_app, "difference")
    assert app.set_param("truth_difference_scale", 0.2)
    shown = scene_frames(app, 4).astype(float)
    n = samples(app)
    real_time = reference(app, "real-time", app.values["taa_frames"], read="radiance")
    truth = reference(app, "path-traced", n, read="radiance")
    d = (truth - real_time) @ LUMINANCE / 0.2
    expected = diverging(d) * 255.0
    # Measured: 0.5 levels at most (RGBA8 rounding); 34 % of the pixels beyond a quarter of the scale.
    # Planted: the sign swapped (real-time minus truth) 229.5 levels; the scale ignored 204; the red
    # channel's difference instead of the luminance's 174.
    assert np.abs(shown - expected).max() <= 1.0
    assert (np.abs(d) > 0.25).mean() > 0.05 and (d > 0.1).any() and (d < -0.1).any()  # both signs shown
    # The scale is in the readout; a change of it keeps the truth's sums (one more sample; with
    # truth_difference_scale left out of NOT_TRACED, the planted fault, 1).
    assert readout(app)[-1].startswith("truth minus real-time luminance: full colour at +-0.2 ")
    assert app.set_param("truth_difference_scale", 0.05)
    scene_frames(app, 1)
    assert samples(app) == n + 1


def test_the_truth_refines_while_still_and_restarts_on_a_change(make_app):
    app = open_app(make_app, "split")
    counts = []
    for _ in range(3):
        scene_frames(app, 1)
        counts.append(samples(app))
    assert counts == [1, 2, 3]
    # What only the present pass reads, and the view of the same truth, keep the sums.
    for name, value in (("exposure", 2.0), ("tone_mapping", "reinhard"), ("render_mode", "difference"),
                        ("truth_difference_scale", 0.5), ("render_mode", "split")):
        assert app.set_param(name, value)
        scene_frames(app, 1)
    assert samples(app) == 8  # 3 + 5; exposure traced (planted): 5, restarted by it
    # A slider of the clouds restarts it, and a camera move.
    assert app.set_param("coverage", 0.45)
    scene_frames(app, 1)
    assert samples(app) == 1
    scene_frames(app, 1)
    assert samples(app) == 2
    app.camera.orbit(1.0, 0.0)
    scene_frames(app, 1)
    assert samples(app) == 1
    # A playing clock moves the clouds with the wind: every frame restarts, and the readout says why;
    # without wind the clock changes nothing the tracer reads, and the sums grow.
    app.playing = True
    scene_frames(app, 2)
    assert samples(app) == 1 and "pause (Space)" in readout(app)[-2]
    assert app.set_param("wind_speed", 0.0)
    scene_frames(app, 3)
    assert samples(app) == 3  # keyed on u_time itself (planted), not the wind's drift: 1
    assert "truth" in app.panel.rects  # the readout window, drawn while the mode traces
    assert app.set_param("render_mode", "real-time")
    scene_frames(app, 1)
    assert "truth" not in app.panel.rects and readout(app) == []


def successive(app, counts=(1, 2, 4, 8, 16, 32)) -> dict[int, np.ndarray]:
    """The truth's luminance after each of ``counts`` still frames (the first restarting it)."""
    images, done = {}, 0
    for n in counts:
        scene_frames(app, n - done)
        done = n
        assert samples(app) == n
        images[n] = app.renderer.read_float("truth_mean")[..., :3] @ LUMINANCE
    return images


def test_the_truth_converges_in_the_window(make_app):
    """The truth's mean after N and after 2N still frames: their difference is half that of two
    independent means of N samples, so it falls as 1/sqrt(2N): half from N = 1 to 4, and again to 16,
    whatever the noise's size, with no reference to trust; for single scattering and for every order."""
    app = open_app(make_app, "split", size=(32, 18))
    assert app.set_param("truth_max_scattering", 1)  # single scattering: a noise of finite variance
    images = successive(app)
    rmse = {n: float(np.sqrt(np.mean((images[2 * n] - images[n]) ** 2))) for n in (1, 4, 16)}
    # Measured: 0.0206, 0.0109, 0.0055 (ratios 0.53 and 0.27; 0.5 and 0.25 expected), the mean at 32
    # samples 0.991x that at 4 (with the phase's earlier weighted proposal: 0.0238, 0.0121, 0.0056).
    # Planted (with that proposal): the random numbers not advancing with the sample (u_truthSample
    # left out of the seed): 0 each (no ratio); the previous sum dropped (each frame a fresh 1-sample
    # mean, while the count still grows): 0.048, 0.040, 0.043, ratios 0.84 and 0.91.
    assert 0.35 < rmse[4] / rmse[1] < 0.7
    assert 0.12 < rmse[16] / rmse[1] < 0.4
    assert images[32].mean() == pytest.approx(images[4].mean(), rel=0.1)

    # Every order, in the window's default settings (the phase drawn exactly, the forward peak within
    # truth_forward_cone counted as no scattering): a finite variance too, the same fall.
    assert app.set_param("truth_max_scattering", 0)
    images = successive(app, (2, 4, 8, 16, 32, 64))
    rmse = {n: float(np.sqrt(np.mean((images[2 * n] - images[n]) ** 2))) for n in (2, 8, 32)}
    # From N = 2: a single path's radiance is skewed (a sunlit event toward the sun's side weighs 25x a
    # typical one), so over 576 pixels the first sample's RMSE alone swings 0.13 .. 0.57 between seeds.
    # Measured: 0.189, 0.104, 0.062 (ratios 0.55 and 0.60; headless seeds 1 .. 3: 0.33 .. 0.58 and
    # 0.36 .. 0.55). Planted, the old behaviour (no cone, the Draine lobe drawn from HG(g_D) and
    # weighted): 0.178, 0.071, 0.635 (0.40, then 8.9: a bright sample at N = 33 .. 64); the old
    # sampler with a 4 deg cone: 0.70 and 0.85; the old sampler alone with the 8 deg cone
    # (DRAINE_TRIES 0, every Draine draw weighted): 0.96 and 0.53.
    assert rmse[8] / rmse[2] < 0.75
    assert rmse[32] / rmse[8] < 0.75
