"""``playground bench`` (playground/bench/ladder.py): the ladder's rungs in the talk's order, the
printed table, the JSON rows and the images, at a size and distance that keep the
9 m reference quick."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from PIL import Image

from playground.bench import ladder as bench
from playground import cli, schema
from playground.render.renderer import Renderer
from playground.probe import context

from helpers.render import FAST

#: A short view, so that the 9 m reference's rays are a few hundred steps long.
QUICK = {**FAST, "max_distance": 3000.0}
SETS = [f"{k}={v}" for k, v in QUICK.items()]


RUNG_INDEX = {name: i for i, name in enumerate(bench.RUNG_NAMES)}


def test_the_rungs_are_the_talks_in_its_order():
    assert bench.RUNG_NAMES == ("reference", "early-exit", "skip-low-density", "temporal-aa",
                                "variable-step", "level-of-detail", "half-resolution", "quarter-resolution",
                                "space-skipping", "light-volume", "temporal-upscaling")


def test_each_rung_turns_on_one_more_optimisation():
    values = schema.defaults()
    rungs = bench.ladder(values)
    reference = rungs[0][1]
    assert {k: reference[k] for k in bench.REFERENCE} == {
        **bench.REFERENCE, "step_size": 9.0}
    distance, steps = bench.view_limits(values)
    for (rung, v), (_, before) in zip(rungs[1:], rungs[:-1]):
        changed = {k for k in v if v[k] != before[k]}
        assert changed <= set(rung.turns_on) | set(rung.sets), (rung.name, changed)
        assert v["max_distance"] == distance and v["max_steps"] == steps
    last = rungs[RUNG_INDEX["quarter-resolution"]][1]
    for name in ("early_exit_transmittance", "skip_empty", "taa_frames", "blue_noise", "step_size", "step_growth",
                 "lod"):
        assert last[name] == values[name]
    assert last["render_scale"] == "quarter"
    assert not last["ground_cull"]  # the talk's rungs march every texel, as the reference does
    # The rungs past the talk's at full resolution again, without the upscaling; the last has everything.
    optimised = rungs[RUNG_INDEX["light-volume"]][1]
    assert optimised["render_scale"] == "full" and not optimised["temporal_upscale"]
    assert optimised["space_skipping"] and optimised["ground_cull"] and optimised["light_volume"]
    upscaled = rungs[-1][1]
    assert upscaled["render_scale"] == "quarter" and upscaled["temporal_upscale"]
    assert upscaled["space_skipping"] and upscaled["light_volume"] and upscaled["lod"]


def test_psnr_and_rmse():
    a = np.zeros((4, 4, 3), np.uint8)
    b = a.copy()
    b[0, 0, 0] = 255
    assert bench.rmse(a, a) == 0.0 and math.isinf(bench.psnr(0.0))
    assert bench.rmse(a, b) == pytest.approx(math.sqrt(1 / 48))
    assert bench.psnr(0.1) == pytest.approx(20.0)


def test_run_ladder_measures_every_rung_against_the_reference():
    values = schema.override(schema.defaults(), QUICK, "test")
    calls = []
    # Every rung judged fast whatever this machine's load (the thresholds are the bench's clock, not the
    # test's): three frames of warm-up each, then each timed frame after one of its own.
    results = bench.run_ladder(context(), values, (32, 18), frames=1, progress=calls.append,
                               warm_up_again_ms=math.inf, fast_frame_ms=math.inf)
    assert [r.rung.name for r in results] == list(bench.RUNG_NAMES)
    assert set(calls) == set(bench.RUNG_NAMES)
    n = len(bench.RUNG_NAMES)
    assert calls[:3 * n] == [name for name in bench.RUNG_NAMES for _ in range(3)]
    assert calls[3 * n:5 * n] == [name for name in bench.RUNG_NAMES for _ in range(2)]
    ref = results[0]
    assert ref.speedup == 1.0 and math.isinf(ref.psnr_db) and ref.row()["psnr_db"] is None
    for r in results:
        assert r.ms > 0 and r.image.shape == (18, 32, 3)
        assert r.row().keys() == {"rung", "step_size", "ms", "speedup", "psnr_db", "truth_error"}
        assert r.row()["truth_error"] is None  # no truth asked for
    assert results[3].row()["step_size"] == values["step_size"] and ref.row()["step_size"] == 9.0
    # Measured at 32x18 (llvmpipe), with the atmosphere: 58.8, 58.7, 33.3, 33.3, 28.4 and 27.8 dB (the
    # clouds' edges against the darker physical sky; without it 57.6, 57.5, 43.1, 43.1, 36.8, 33.3); each
    # bound is about 3 dB below. With early exit at ten times its threshold, early-exit and
    # skip-low-density fall to 36.6 dB.
    # With the level of detail (rung 6): 56.9, 56.7, 35.0, 35.0, 33.0, 29.8 and 28.4 dB.
    # With the default domes and billows: 56.7, 53.2, 37.9, 37.9, 37.3, 31.1 and 29.2 dB (the billowed
    # detail leaves more cloud under skip_density, which skip-low-density leaves out).
    # Temporal upscaling, converged (16 N frames), is the quarter rung's image with the light volume.
    bounds = {"early-exit": 55.0, "skip-low-density": 50.0, "temporal-aa": 30.0, "variable-step": 30.0,
              "level-of-detail": 30.0, "half-resolution": 25.5, "quarter-resolution": 25.0,
              "temporal-upscaling": 25.0, "space-skipping": 30.0, "light-volume": 30.0}
    assert {r.rung.name: r.psnr_db > bounds[r.rung.name] for r in results[1:]} == dict.fromkeys(bounds, True), \
        {r.rung.name: round(r.psnr_db, 1) for r in results[1:]}
    # The reference image is the plain reference march, rendered on its own.
    plain = Renderer(context())
    try:
        plain.render(bench.ladder(values)[0][1], (32, 18))
        np.testing.assert_array_equal(plain.read(), ref.image)
    finally:
        plain.release()


def test_the_bench_command_prints_the_table_and_writes_json_and_images(tmp_path, capsys):
    """The command's plumbing, on two rungs (test_run_ladder_measures_every_rung_against_the_reference
    runs them all): the table, an image a rung, the JSON rows, each measured against a truth."""
    out = tmp_path / "images"
    path = tmp_path / "ladder.json"
    chosen = ["early-exit", "temporal-upscaling"]
    code = cli.main(["bench", "--size", "32x18", "--frames", "1", "--json", str(path), "--rungs", ",".join(chosen),
                     "--out-dir", str(out), "--truth-spp", "2", "--truth-cache", str(tmp_path / "truth"), "--set", *SETS])
    assert code == 0
    printed = capsys.readouterr().out
    assert "rung" in printed and "speed-up" in printed and "PSNR" in printed
    names = [bench.RUNG_NAMES[0], *chosen]
    for name in bench.RUNG_NAMES:
        assert (name in printed) == (name in names), name
        assert (out / f"{name}.png").exists() == (name in names), name
    for name in names:
        with Image.open(out / f"{name}.png") as img:
            assert img.size == (32, 18)
    rows = json.loads(path.read_text())
    assert [row["rung"] for row in rows] == names
    for row in rows:
        assert set(row) == {"rung", "step_size", "ms", "speedup", "psnr_db", "truth_error"}
        assert row["truth_error"] >= 0.0  # measured against the truth (null without one)
    assert rows[0]["speedup"] == 1.0 and rows[0]["psnr_db"] is None and rows[0]["step_size"] == 9.0


def test_the_bench_refuses_no_timed_frames(capsys):
    assert cli.main(["bench", "--size", "8x8", "--frames", "0"]) == 2
    assert "--frames 0" in capsys.readouterr().err


def test_a_rung_the_ladder_lacks_is_refused_in_one_line(capsys):
    assert cli.main(["bench", "--size", "8x8", "--rungs", "early-exit,warp-drive"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("playground: --rungs warp-drive: no such rung; the rungs are reference, ") and "\n" not in err


def test_the_truth_error_averages_each_rung_down_to_the_truths_size(monkeypatch):
    # measure_truth against a fake truth: a rung whose clouds' light is the truth repeated 4x4 (full
    # resolution) or 1x1 (quarter) measures 0; one 20 % brighter measures 20 %. Without the averaging
    # down (the nearest wrong code: the top-left pixel of each 4x4 tile) the full-resolution rung of a
    # noisy image measures 0.25 instead of 0.
    from playground.truth import compare

    rng = np.random.default_rng(3)
    truth = rng.uniform(0.2, 1.0, (18, 32, 3)).astype(np.float32)
    halves = {"final": (truth, truth)}
    monkeypatch.setattr(compare, "cached_truth_halves", lambda *a, **k: (halves, 0.0))
    fine = rng.uniform(0.0, 2.0, (72, 128, 3)).astype(np.float32)
    # Make the 4x4 means of `fine` the truth.
    fine += np.repeat(np.repeat(truth - compare.block_means(fine, 4), 4, 0), 4, 1)
    alpha = np.full((72, 128, 1), 0.5, np.float32)
    rung = bench.RUNGS[0]

    def result(light):
        a = alpha if light.shape[0] == 72 else alpha[:18, :32]
        return bench.RungResult(rung, {}, 1.0, 1.0, 1.0, np.zeros((1, 1, 3), np.uint8),
                                cloud_light=np.concatenate([light, a], axis=2))

    results = [result(fine), result(truth.copy()), result(truth * 1.2)]
    bench.measure_truth(None, results, (128, 72), 4, None)
    assert results[0].truth_error == pytest.approx(0.0, abs=1e-5)
    assert results[1].truth_error == pytest.approx(0.0, abs=1e-6)
    # 20 % brighter: the RMSE of 0.2 b over the mean of b, b the blocks' (3x3: a tenth of the width) mean luminance.
    y = truth @ np.array([0.2126, 0.7152, 0.0722], np.float32)
    b = y[:18, :30].reshape(6, 3, 10, 3).mean(axis=(1, 3))
    assert results[2].truth_error == pytest.approx(0.2 * np.sqrt(np.mean(b ** 2)) / b.mean(), rel=1e-4)


def test_a_killed_bench_resumes_to_the_uninterrupted_results(tmp_path):
    """SIGKILL once two timed rounds are logged, then ``--resume``: the rounds from before the kill are read
    back (not timed again), the converged images and the errors against the reference and the truth equal an
    uninterrupted run's, and no temporary is left. (Timings are not results a rerun can equal: the resumed
    run's are those its log holds plus those it timed itself.)

    Planted: the log written but never read (--resume ignored): the rounds are timed again, and the
    check that the first logged rounds are kept fails."""
    import signal
    import subprocess
    import sys
    import time

    common = ["bench", "--size", "48x27", "--frames", "20", "--rungs", "temporal-aa", "--truth-spp", "2",
              "--truth-cache", str(tmp_path / "truth"), "--set", *SETS]
    assert cli.main([*common, "--json", str(tmp_path / "whole.json"), "--out-dir", str(tmp_path / "whole")]) == 0
    out = tmp_path / "killed"
    log = out / "bench.log.jsonl"
    proc = subprocess.Popen([sys.executable, "-m", "playground", *common, "--json", str(tmp_path / "killed.json"),
                             "--out-dir", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline and (
            not log.exists() or len(log.read_text().splitlines()) < 3):
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = [json.loads(line) for line in log.read_text().splitlines()[1:] if line.endswith("}")]
    rounds = [item for item in before if "round" in item]
    assert 2 <= len(rounds) < 20 and not (tmp_path / "killed.json").exists(), len(rounds)  # killed midway
    (out / ".temporal-aa.png.abcd1234.tmp").write_bytes(b"\x89PNG cut short")  # a write the kill cut off
    assert cli.main([*common, "--json", str(tmp_path / "killed.json"), "--out-dir", str(out), "--resume"]) == 0
    after = [json.loads(line) for line in log.read_text().splitlines()[1:]]
    assert after[:len(rounds)] == rounds  # kept, not timed again
    assert sorted(item["round"] for item in after if "round" in item) == list(range(20))
    whole, resumed = json.loads((tmp_path / "whole.json").read_text()), json.loads((tmp_path / "killed.json").read_text())
    for a, b in zip(whole, resumed, strict=True):
        assert (a["rung"], a["psnr_db"], a["truth_error"]) == (b["rung"], b["psnr_db"], b["truth_error"])
    for name in ("reference", "temporal-aa"):
        np.testing.assert_array_equal(np.asarray(Image.open(out / f"{name}.png")),
                                      np.asarray(Image.open(tmp_path / "whole" / f"{name}.png")), name)
    assert [p for p in out.rglob("*") if p.name.endswith(".tmp")] == []
