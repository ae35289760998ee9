"""playground fit's search against a known minimum, and compare's block size."""

import numpy as np
import pytest

from playground.truth.compare import block_means
from playground.truth.fit import nelder_mead


def test_nelder_mead_finds_a_quadratic_minimum_inside_its_box():
    centre = np.array([0.3, 0.7, 0.2])
    weights = np.array([1.0, 4.0, 0.5])
    f = lambda x: float(np.sum(weights * (x - centre) ** 2))  # noqa: E731
    x, fx = nelder_mead(f, [0.45, 0.55, 0.5], [0, 0, 0], [1, 1, 1], trials=200)
    # Measured: within 5e-9 of the minimum; with the worst point reflected back onto itself
    # (centre - (centre - worst), the nearest wrong code) 0.30 off, f = 0.068.
    np.testing.assert_allclose(x, centre, atol=0.01)
    assert fx < 1e-4


def test_nelder_mead_stays_in_its_box():
    f = lambda x: float(np.sum((x - 2.0) ** 2))  # noqa: E731  (the minimum outside, at 2)
    x, _ = nelder_mead(f, [0.5, 0.5], [0, 0], [1, 1], trials=80)
    np.testing.assert_allclose(x, [1.0, 1.0], atol=0.01)  # the box's nearest corner


def test_block_means_of_another_block_size_against_loops():
    a = np.random.default_rng(3).uniform(size=(20, 28))
    got = block_means(a, 8)
    want = np.array([[a[8 * i:8 * i + 8, 8 * j:8 * j + 8].mean() for j in range(3)] for i in range(2)])
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert got.shape == (2, 3)  # the partial tiles at the edges are dropped


def test_the_fit_writes_the_fitted_values_with_the_model_they_were_fitted_for(tmp_path, capsys):
    # The preset written must reproduce the fitted view: its --set values (here ms_model = escape, which
    # the fitted ms_escape_depth belongs to) as well as the fitted ones. Written from the preset alone
    # (the nearest wrong code, what the command did), the file had no ms_model: read back, its octaves
    # were Wrenninge's, and cumulus's final error measured 29.7 % instead of the fit's 10.0 %.
    import tomllib

    from playground import cli
    from helpers.render import FAST

    out = tmp_path / "fitted.toml"
    sets = [f"{k}={v}" for k, v in FAST.items()] + ["ms_model=escape", "coverage=0.7"]
    assert cli.main(["fit", "--size", "16x9", "--spp", "2", "--block", "4", "--trials", "3",
                     "--truth-cache", str(tmp_path / "truth"), "--out", str(out), "--set", *sets]) == 0
    params = tomllib.loads(out.read_text())["params"]
    assert params["ms_model"] == "escape" and params["coverage"] == 0.7
    # And the fitted values as printed (a value the fit left at its default is not written).
    import re

    from playground import schema

    printed = dict(re.findall(r"(ms_\w+) = ([0-9.]+)", capsys.readouterr().out.split("fitted: ")[-1]))
    assert set(printed) == {"ms_a", "ms_b", "ms_c", "ms_escape_depth"}
    for name, value in printed.items():
        assert params.get(name, schema.BY_NAME[name].default) == pytest.approx(float(value), abs=6e-4)


def test_a_fit_stopped_midway_resumes_to_the_uninterrupted_result(tmp_path, monkeypatch, capsys):
    """Stopped while its third trial ran (two were logged), then ``--resume``: the two are read back, not
    run again, and the fitted preset equals an uninterrupted fit's.

    Planted: the log written but never consulted (every trial run again): no "resumed: 2 trials" line, and
    the resumed log holds the two trials twice."""
    from playground import cli
    from playground.truth import fit as fit_module
    from helpers.render import FAST

    sets = [f"{k}={v}" for k, v in FAST.items()] + ["ms_model=escape", "coverage=0.7"]
    common = ["fit", "--size", "16x9", "--spp", "2", "--block", "4", "--trials", "6",
              "--truth-cache", str(tmp_path / "truth"), "--set", *sets]
    assert cli.main([*common, "--out", str(tmp_path / "whole.toml"), "--log", str(tmp_path / "whole.jsonl")]) == 0
    capsys.readouterr()

    trials = []

    def interrupted(line: str = "", *args, **kwargs) -> None:
        if str(line).startswith("  ms_"):
            trials.append(line)
            if len(trials) == 3:
                raise KeyboardInterrupt  # what a kill does: the trial in flight is lost
    monkeypatch.setattr(fit_module, "print", interrupted, raising=False)
    log = tmp_path / "stopped.jsonl"
    with pytest.raises(KeyboardInterrupt):
        cli.main([*common, "--out", str(tmp_path / "stopped.toml"), "--log", str(log)])
    assert len(log.read_text().splitlines()) == 1 + 2
    monkeypatch.undo()

    assert cli.main([*common, "--out", str(tmp_path / "stopped.toml"), "--log", str(log), "--resume"]) == 0
    assert f"resumed: 2 trials read back from {log}" in capsys.readouterr().out
    assert (tmp_path / "stopped.toml").read_text() == (tmp_path / "whole.toml").read_text()
    assert len(log.read_text().splitlines()) == len((tmp_path / "whole.jsonl").read_text().splitlines())


def test_a_trial_log_of_another_search_or_cut_short_is_not_trusted(tmp_path, capsys):
    from playground.truth.trials import TrialLog

    path = tmp_path / "t.jsonl"
    log = TrialLog(path, {"name": "fit", "views": ["a"]})
    assert log.score([0.1, 0.2], lambda: 3.0) == 3.0
    assert log.score([0.3, 0.4], lambda: 5.0) == 5.0
    path.write_text(path.read_text() + '{"x": [0.5, 0.6], "sco')  # the line a kill cut short
    again = TrialLog(path, {"name": "fit", "views": ["a"]}, resume=True)
    assert again.known == {(0.1, 0.2): 3.0, (0.3, 0.4): 5.0}
    assert again.score([0.1, 0.2], lambda: 99.0) == 3.0 and again.replayed == 1
    assert capsys.readouterr().err == ""
    other = TrialLog(path, {"name": "fit", "views": ["b"]}, resume=True)
    assert other.known == {} and path.read_text().count("\n") == 1  # started afresh
    assert "holds the trials of another search; starting afresh" in capsys.readouterr().err
    fresh = TrialLog(path, {"name": "fit", "views": ["b"]})  # without --resume: always afresh
    assert fresh.known == {}
