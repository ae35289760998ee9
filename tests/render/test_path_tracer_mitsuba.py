"""The path tracer against an independent one: Mitsuba 3's volpath on the same density grids,
camera, sun, medium and Henyey-Greenstein phase (tests/helpers/truth_scenes.py; the reference images are
made by scripts/make-truth-fixtures)."""

import numpy as np
import pytest

from playground.truth.compare import block_means, luminance
from playground.render.renderer import Renderer
from playground.probe import context
from playground.render.path_tracer import Fixture

from helpers import truth_scenes as S
from helpers.render import fast_values

SPP = 1024


@pytest.fixture(scope="module")
def tracer():
    r = Renderer(context())
    yield r
    r.release()


def trace(tracer, density):
    values = fast_values(atmosphere=False, cloud_shadows=False, light_sources="sun", render_mode="path-traced",
                         phase_function="hg", hg_g=S.HG_G, sun_intensity=S.E_SUN, sigma_s=S.SIGMA_S,
                         sigma_a=S.SIGMA_A, **S.CAMERA, **S.SUN)
    truth = tracer.pass_named("truth")
    truth.fixture = Fixture(density, S.BOX_MIN, S.BOX_MAX)
    for k in range(SPP):
        tracer.render(values, S.SIZE, frame=k)
    assert truth.cut_fraction() == 0.0
    return tracer.read_float("resolved")[..., :3]


@pytest.mark.parametrize("name", sorted(S.grids()))
def test_tracer_matches_mitsuba_on_block_means(tracer, name):
    density = np.load(S.FIXTURES / f"{name}-density.npy")
    reference = np.load(S.FIXTURES / f"{name}-mitsuba.npy")
    got = block_means(luminance(trace(tracer, density)), 8)
    want = block_means(luminance(reference), 8)
    lit = want > 0.05 * want.max()
    rel = np.abs(got[lit] - want[lit]) / want[lit]
    # Measured (Mitsuba at 2048 spp, this tracer at 1024, seeds 0 .. 2), with the default 8 deg forward cone:
    # the lit blocks' sum at 1.0101, 0.9937, 1.0154 (ball), 0.9939, 0.9995, 0.9952 (blocks), 1.0050, 1.0001,
    # 1.0016 (cube) of Mitsuba's; at 256 paths the ball's seeds spread from 0.971 to 1.005. Earlier, at
    # 256 paths: the worst single block 4.3 %, 13 % and 7.2 % off (noise of 16 k paths per block and the
    # voxels' placement); with the exact phase (cone 0) the sums 0.9995, 0.983, 1.0065. Without the albedo
    # at each collision (the nearest wrong code) the sums are 1.150, 1.113 and 1.144.
    assert got[lit].sum() / want[lit].sum() == pytest.approx(1.0, abs=0.02)
    assert rel.max() < 0.2
