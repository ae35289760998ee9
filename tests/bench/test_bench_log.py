"""The bench's log (playground/bench/log.py) trusts nothing it reads back: a round line cut short, a log of
another bench and a faulty image entry are each a miss, made again."""

from __future__ import annotations

import numpy as np

from playground import cache
from playground.bench.log import BenchLog
from playground.cache import write_entry

KEY = {"name": "bench", "size": [8, 4], "frames": 2}


def _image():
    return np.arange(8 * 4 * 4, dtype=np.uint8).reshape(4, 8, 4)


def test_a_resumed_log_gives_back_its_rounds_and_images(tmp_path):
    log = BenchLog(tmp_path, KEY)
    log.add_round(0, [(1.0, 0.5), (2.0, 1.5)])
    log.add_image("reference", _image(), np.ones((4, 8, 4), np.float32))
    again = BenchLog(tmp_path, KEY, resume=True)
    assert again.rounds == {0: [(1.0, 0.5), (2.0, 1.5)]}
    image, light = again.image("reference", with_light=True)
    np.testing.assert_array_equal(image, _image())
    assert light.shape == (4, 8, 4) and again.image("early-exit", with_light=False) is None
    # Without --resume the log starts afresh.
    assert BenchLog(tmp_path, KEY).rounds == {}


def test_a_line_cut_short_another_bench_or_a_faulty_image_is_made_again(tmp_path, capsys):
    log = BenchLog(tmp_path, KEY)
    log.add_round(0, [(1.0, 0.5)])
    log.add_image("reference", _image(), None)
    with open(log.path, "a") as f:
        f.write('{"round": 1, "times": [[1.0')  # the line a kill cut short
    again = BenchLog(tmp_path, KEY, resume=True)
    assert sorted(again.rounds) == [0]
    entry = tmp_path / "resume" / "reference.npz"
    for fault in ("truncated", "wrong-key", "nan"):
        if fault == "truncated":
            entry.write_bytes(entry.read_bytes()[:200])
        elif fault == "wrong-key":
            write_entry(entry, {**KEY, "rung": "reference", "frames": 3}, {"image": _image()})
        else:
            write_entry(entry, {**KEY, "rung": "reference"}, {"image": _image(), "cloud_light": np.full((4, 8, 4), np.nan, np.float32)})
        cache._warned.clear()
        assert again.image("reference", with_light=fault == "nan") is None, fault
        assert "computed again" in capsys.readouterr().err
    other = BenchLog(tmp_path, {**KEY, "frames": 5}, resume=True)
    assert other.rounds == {} and "the log of another bench" in capsys.readouterr().err
