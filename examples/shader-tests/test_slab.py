"""Tests of glsl/slab.glsl: values against numpy, the look against a golden image.

Run from this folder: ``python -m pytest``. After an intended change of the look,
``python -m pytest --update-goldens`` rewrites goldens/slab.png.
"""

import numpy as np

SIGMA_T = 0.05  # extinction [1/m] at density 1
SIDE = 32  # the golden's width and height [px]


def test_transmittance_is_beer_lambert(glsl_eval):
    rho = np.repeat(np.linspace(0.0, 1.0, 11), 11)
    depth = np.tile(np.linspace(0.0, 200.0, 11), 11)
    t = glsl_eval("slabTransmittance(rho, sigmaT, depth)", includes=["slab.glsl"],
                  rho=rho, depth=depth, sigmaT=SIGMA_T)
    np.testing.assert_allclose(t, np.exp(-SIGMA_T * rho * depth), rtol=1e-5, atol=1e-7)


def test_transmittance_stays_finite_through_deep_slabs(glsl_eval, assert_finite):
    depth = np.geomspace(1.0, 1e30, 31)
    t = glsl_eval("slabTransmittance(1.0, sigmaT, depth)", includes=["slab.glsl"], depth=depth, sigmaT=SIGMA_T)
    assert_finite(t, "slabTransmittance")
    assert t[-1] == 0.0


def slab_picture(glsl_eval) -> np.ndarray:
    """slabTint over density (left to right, 0 to 1) and depth (bottom to top, 0 to 80 m)."""
    row, column = np.mgrid[0:SIDE, 0:SIDE]
    rho = (column + 0.5) / SIDE
    depth = (SIDE - row - 0.5) / SIDE * 80.0
    rgb = glsl_eval("slabTint(slabTransmittance(rho, sigmaT, depth))", includes=["slab.glsl"],
                    rho=rho.ravel(), depth=depth.ravel(), sigmaT=SIGMA_T)
    return rgb.reshape(SIDE, SIDE, 3)


def test_slab_look(glsl_eval, assert_image_close):
    assert_image_close(slab_picture(glsl_eval), "slab", rmse=0.01)


def test_clear_sky_lets_all_light_through(playground_render, assert_finite):
    # playground_render: the playground's own frame; small noise keeps it fast on a software rasteriser.
    small = {"base_noise_size": 32, "detail_noise_size": 16, "weather_size": 64, "max_steps": 64}
    clear = playground_render(size=(32, 18), values={**small, "coverage": 0.0}, target="resolved")
    cloudy = playground_render(size=(32, 18), values={**small, "coverage": 0.9}, target="resolved")
    assert_finite(clear, "clear frame")
    assert_finite(cloudy, "cloudy frame")
    assert np.all(clear[..., 3] == 1.0)  # transmittance, channel 3 of the resolved frame
    assert cloudy[..., 3].min() < 0.5
