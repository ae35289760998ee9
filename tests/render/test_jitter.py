"""The unified temporal anti-aliasing's jitter (glsl/render/jitter.glsl) as the clouds pass uses it.

The pixel jitter is checked through the image: the coverage view draws the coverage map
at each pixel's jittered sample point, so frame k of the window must equal the map probed
at the points numpy computes from the pixel centre, the k-th N-rooks offset
(``pipeline.pixel_offsets``) and, with blue noise on, the pixel's blue-noise values b1, b2
(``bluenoise.blue_noise_textures``, one texel per pixel, tiling). The segment jitter and b3
are probed: ``jitterNoise`` with the blue-noise texture bound, ``segmentFraction`` over the
window.
"""

from __future__ import annotations

import moderngl
import numpy as np
import pytest

from playground.render import bluenoise
from playground import schema
from playground.render.noise import NoiseTextures
from playground.render.renderer import Renderer
from playground.render.uniforms import pixel_offsets
from playground.render.scene_textures import BLUE_NOISE_SIZE
from playground.probe import context, evaluate

from helpers.render import fast_values

SIZE = (40, 24)
#: A steep coverage ramp, so that a fraction of a pixel's shift changes what a pixel shows.
SHARP = dict(view="coverage", coverage_softness=0.05, coverage=0.5)


@pytest.fixture(scope="module")
def r():
    renderer = Renderer(context())
    yield renderer
    renderer.release()


@pytest.fixture(scope="module")
def weather():
    noise = NoiseTextures.create(context(), fast_values())
    yield noise.weather
    noise.release()


def blue_noise() -> np.ndarray:
    """b1, b2, b3 as the renderer makes them: (3, side, side), row y, column x."""
    return bluenoise.blue_noise_textures(BLUE_NOISE_SIZE, 3)


def sample_points(values: dict, k: int) -> tuple[np.ndarray, np.ndarray]:
    """World (x, z) of each pixel's sample in frame k, top row first, from the documented jitter:
    o = fract(b12 + r_k) - 1/2 (b = 1/2 without blue noise), uv = (pixel centre + o) / size,
    and the coverage view's map position (one tile, centred under the camera, -z up)."""
    w, h = SIZE
    fx, fy = np.meshgrid(np.arange(w), np.arange(h)[::-1])  # gl_FragCoord - 1/2; top row is y = h - 1
    if values["blue_noise"]:
        b = blue_noise().astype(np.float64)
        b12 = np.stack([b[0][fy % BLUE_NOISE_SIZE, fx % BLUE_NOISE_SIZE], b[1][fy % BLUE_NOISE_SIZE, fx % BLUE_NOISE_SIZE]], -1)
    else:
        b12 = np.full((h, w, 2), 0.5)
    o = np.mod(b12 + pixel_offsets(int(values["taa_frames"]))[k].astype(np.float64), 1.0) - 0.5
    u, v = (fx + 0.5 + o[..., 0]) / w, (fy + 0.5 + o[..., 1]) / h
    scale = values["coverage_scale"]
    cam = values["camera_position"]
    return cam[0] + (u - 0.5) * (w / h) * scale, cam[2] - (v - 0.5) * scale


def map_at(values: dict, weather, x: np.ndarray, z: np.ndarray) -> np.ndarray:
    got = evaluate("coverageAt(vec2(x, z))", includes=["model/coverage.glsl"],
                   uniforms={**schema.uniforms(values), "u_time": 0.0}, textures={"u_weatherMap": weather},
                   x=x.ravel(), z=z.ravel())
    context().detect_framebuffer(0).use()
    return got.reshape(x.shape)


def frame_errors(r: Renderer, weather, values: dict, points=sample_points) -> list[float]:
    """Largest |coverage view - map at points(values, k)| in each frame k of the window."""
    r.reset_history()
    errors = []
    for k in range(int(values["taa_frames"])):
        r.render(values, SIZE, frame=k)
        shown = r.read_float("clouds")[..., 0]
        errors.append(float(np.abs(shown - map_at(values, weather, *points(values, k))).max()))
    return errors


def test_each_frame_samples_its_n_rooks_offset(r, weather):
    """Blue noise off: frame k's sample sits at the pixel centre plus the k-th N-rooks offset."""
    values = fast_values(**SHARP, taa_frames=4, blue_noise=False)  # N = 4: no offset is (0, 0)
    errors = frame_errors(r, weather, values)
    # Measured: 0 in every frame. With the jitter scaled by 0.01 (in pixelOffset or in
    # clouds.frag): 1.0 in every frame, pixels on the ramp show the other side of it.
    assert max(errors) < 5e-3, errors
    # and the offsets do move the samples: every frame is far from the pixel-centre map
    centre = lambda v, k: sample_points(schema.override(v, {"taa_frames": 1}, "test"), 0)  # noqa: E731
    assert min(frame_errors(r, weather, values, centre)) > 0.1


def test_each_pixel_starts_from_its_blue_noise_offset(r, weather):
    """Blue noise on: o = fract(b12 + r_k) - 1/2, with b1, b2 the pixel's texels of the renderer's textures."""
    values = fast_values(**SHARP, taa_frames=3, blue_noise=True)
    errors = frame_errors(r, weather, values)
    # Measured: 0 in every frame. With white hash noise in place of the texture, or the jitter
    # scaled by 0.01: 1.0 in every frame.
    assert max(errors) < 5e-3, errors


def probe_jitter(expression: str, values: dict, k: int, **inputs) -> np.ndarray:
    """Evaluate a jitter.glsl expression for frame k of the window, with the blue-noise texture bound."""
    b = blue_noise()
    tex = context().texture((BLUE_NOISE_SIZE, BLUE_NOISE_SIZE), 3,
                            np.ascontiguousarray(np.moveaxis(b, 0, -1)).tobytes(), dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    uniforms = {**schema.uniforms(values), "u_taaIndex": k, "u_taaFrames": int(values["taa_frames"])}
    try:
        return evaluate(expression, includes=["render/jitter.glsl"], uniforms=uniforms,
                        textures={"u_blueNoiseTexture": tex}, **inputs)
    finally:
        tex.release()
        context().detect_framebuffer(0).use()


def test_jitter_noise_is_the_pixels_blue_noise_texel():
    """jitterNoise() over a 1024x128 probe frame is (b1, b2, b3)[y mod 64, x mod 64]."""
    width, rows = 1024, 128  # the probe's frame: pixel i at (i mod 1024, i div 1024)
    got = probe_jitter("jitterNoise()", fast_values(), 0, unused=np.zeros(width * rows))
    y, x = np.divmod(np.arange(width * rows), width)
    want = blue_noise()[:, y % BLUE_NOISE_SIZE, x % BLUE_NOISE_SIZE].T
    # Measured: equal (the texels themselves). White hash noise: off by up to 0.998, RMS 0.41.
    np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("n", [1, 3, 8])
def test_the_window_samples_each_sub_segment_once(n):
    """segmentFraction over k = 0..N-1: with blue noise off the centres k/N + 1/(2N); with b3,
    one sample inside each sub-segment [k/N, (k+1)/N)."""
    values = fast_values(taa_frames=n, blue_noise=False)
    b3 = np.linspace(0.001, 0.999, 64)
    centres, strata = [], []
    for k in range(n):
        centres.append(probe_jitter("segmentFraction(jitterNoise().z)", values, k)[0])
        strata.append(probe_jitter("segmentFraction(b3)", values, k, b3=b3))
    # Measured: exact to 1e-7. With the frame index ignored (every frame in sub-segment 0):
    # off by up to (N - 1)/N, 0.667 at N = 3 and 0.875 at N = 8.
    np.testing.assert_allclose(centres, (np.arange(n) + 0.5) / n, atol=1e-6)
    for k, f in enumerate(strata):
        np.testing.assert_allclose(f, (k + b3) / n, atol=1e-6)
        assert np.all((f >= k / n) & (f < (k + 1) / n))
