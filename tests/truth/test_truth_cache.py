"""The truth cache is keyed by what made the truth, the shaders' content among it, and trusts no entry.

Planted (each seen failing): the key without the shaders' hash (the edited density is served the old
truth, as compare served a 58 % single-scattering error where a fresh trace measured 10 %).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from helpers.render import fast_values
from playground import GLSL_ROOT, cache, cli
from playground.probe import context
from playground.render.renderer import Renderer
from playground.truth import compare

SIZE, SPP = (16, 9), 2


@pytest.fixture
def traces(monkeypatch):
    """The views traced, in order (each call of compare.truth_halves)."""
    done = []
    real = compare.truth_halves

    def counting(renderer, values, size, spp):
        done.append(renderer.glsl_root)
        return real(renderer, values, size, spp)

    monkeypatch.setattr(compare, "truth_halves", counting)
    return done


def test_an_edit_of_an_included_shader_makes_the_cached_truth_miss(tmp_path, traces):
    """model/density.glsl, which the tracer's shader includes, edited in a copy of the library: the
    next read traces anew, and its truth is the edited density's."""
    library = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, library)
    folder = tmp_path / "truth"
    values = fast_values()
    r = Renderer(context(), glsl_root=library)
    try:
        before, _ = compare.cached_truth_halves(r, values, SIZE, SPP, folder)
        again, _ = compare.cached_truth_halves(r, values, SIZE, SPP, folder)
        assert len(traces) == 1  # the second read is the cache's
        np.testing.assert_array_equal(again["single"][0], before["single"][0])
        density = library / "model" / "density.glsl"
        scaled = "* u_densityMultiplier;"
        assert density.read_text().count(scaled) == 1
        density.write_text(density.read_text().replace(scaled, "* u_densityMultiplier * 0.6;"))
        assert r.programs.refresh()  # what the live window's hot reload does; a new process compiles it anyway
        edited, _ = compare.cached_truth_halves(r, values, SIZE, SPP, folder)
        assert len(traces) == 2
        assert len(list(folder.glob("truth-*.npz"))) == 2
        # thinner cloud lets more of the sky through and scatters less of the sun
        assert not np.array_equal(edited["single"][0], before["single"][0])
    finally:
        r.release()


def test_a_cut_off_truth_entry_is_traced_again_with_one_line(tmp_path, traces, capsys):
    folder = tmp_path / "truth"
    values = fast_values()
    r = Renderer(context())
    try:
        first, cut = compare.cached_truth_halves(r, values, SIZE, SPP, folder)
        (entry,) = folder.glob("truth-*.npz")
        entry.write_bytes(entry.read_bytes()[:1000])  # a full disk, a copy interrupted
        cache._warned.clear()
        again, cut_again = compare.cached_truth_halves(r, values, SIZE, SPP, folder)
    finally:
        r.release()
    assert len(traces) == 2 and cut_again == cut
    for term in compare.TERMS:
        np.testing.assert_array_equal(again[term][0], first[term][0])
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "unreadable" in err and "computed again" in err, err


def test_compare_with_no_block_holding_cloud_stops_with_one_line(capsys, traces):
    code = cli.main(["compare", "--size", "32x18", "--block", "8", "--spp", "2", "--truth-cache", "",
                     "--set", "coverage=0", "base_noise_size=32", "detail_noise_size=16", "weather_size=64"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("playground: no 8x8 block of the 32x18 view holds cloud") and "\n" not in err, err
    assert "a larger --size, a smaller --block" in err
    assert traces == []  # found before any truth was traced
