"""The caches trust nothing they read back: every fault of an entry is a miss, computed again with one line.

Planted (each seen failing): the key left out of the comparison (a wrong-key entry is served), the shape
check left out (the weather state of the wrong shape reaches the texture upload), the finiteness check
left out (a NaN-filled entry is served).
"""

from __future__ import annotations

import io
import zipfile

import numpy as np
import pytest

from helpers.render import fast_values
from playground import cache
from playground.cache import Expect, cached_array, cached_entry, read_entry, write_entry
from playground.files import display_path
from playground.probe import context


def _entry(tmp_path):
    return tmp_path / "thing-0123.npz", {"name": "thing", "size": 4}, {"array": Expect((4, 4), "float32")}


def _good():
    return np.arange(16, dtype=np.float32).reshape(4, 4)


def _corrupt(kind: str, path, key):
    """Plant one fault in the entry at ``path``."""
    if kind == "truncated":
        data = path.read_bytes()
        path.write_bytes(data[:len(data) // 2])
    elif kind == "not-a-zip":
        path.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 64)
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "wrong-key":
        write_entry(path, {**key, "size": 5}, {"array": _good()})
    elif kind == "no-key":
        buffer = io.BytesIO()
        np.savez(buffer, array=_good())
        path.write_bytes(buffer.getvalue())
    elif kind == "wrong-shape":
        write_entry(path, key, {"array": np.zeros((3, 3), np.float32)})
    elif kind == "wrong-dtype":
        write_entry(path, key, {"array": _good().astype(np.float64)})
    elif kind == "nan":
        write_entry(path, key, {"array": np.full((4, 4), np.nan, np.float32)})
    elif kind == "missing-array":
        write_entry(path, key, {"other": _good()})
    elif kind == "pickled-object":
        buffer = io.BytesIO()
        np.savez(buffer, __key__=np.array(cache.key_text(key)), array=np.array([{"a": 1}], dtype=object))
        path.write_bytes(buffer.getvalue())
    else:
        raise AssertionError(kind)


FAULTS = ["truncated", "not-a-zip", "empty", "wrong-key", "no-key", "wrong-shape", "wrong-dtype", "nan",
          "missing-array", "pickled-object"]


@pytest.mark.parametrize("kind", FAULTS)
def test_a_faulty_entry_is_computed_again_with_one_line_and_replaced(tmp_path, capsys, kind):
    path, key, expect = _entry(tmp_path)
    calls = []

    def compute():
        calls.append(1)
        return {"array": _good()}

    np.testing.assert_array_equal(cached_entry(path, key, expect, compute)["array"], _good())
    assert len(calls) == 1 and capsys.readouterr().err == ""  # a first miss is silent
    _corrupt(kind, path, key)
    cache._warned.clear()
    np.testing.assert_array_equal(cached_entry(path, key, expect, compute)["array"], _good())
    assert len(calls) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"playground: cache entry {display_path(path)}: ") and "computed again" in err, err
    # replaced: the next read is a hit
    np.testing.assert_array_equal(cached_entry(path, key, expect, compute)["array"], _good())
    assert len(calls) == 2 and zipfile.is_zipfile(path)


def test_a_good_entry_is_read_back_as_written(tmp_path):
    path, key, expect = _entry(tmp_path)
    write_entry(path, key, {"array": _good()})
    found = read_entry(path, key, expect)
    assert found is not None and found["array"].dtype == np.float32
    np.testing.assert_array_equal(found["array"], _good())
    assert read_entry(path, {**key, "size": 5}, expect) is None  # another key never sees it


def test_a_computed_result_that_is_not_finite_is_returned_but_never_kept(tmp_path):
    path, key, expect = _entry(tmp_path)
    bad = np.full((4, 4), np.inf, np.float32)
    assert np.isinf(cached_entry(path, key, expect, lambda: {"array": bad})["array"]).all()
    assert not path.exists()


def test_the_key_holds_the_package_version(tmp_path, monkeypatch):
    path, key, expect = _entry(tmp_path)
    write_entry(path, key, {"array": _good()})
    monkeypatch.setattr(cache, "__version__", "99.0")
    assert read_entry(path, key, expect) is None


def test_every_baked_texture_entry_recovers_from_a_cut_off_file(tmp_path, monkeypatch, capsys):
    """The noise volumes, the weather map, the curl field and the blue noise, each cut to its first 1000
    bytes (a full disk, a copy interrupted): the next bake gives the same texels with a line for each."""
    from playground.render.bluenoise import blue_noise_textures
    from playground.render.noise import bake_arrays

    monkeypatch.setenv("CLOUD_PLAYGROUND_CACHE", str(tmp_path))
    values = fast_values()
    first = bake_arrays(context(), values)
    noise = blue_noise_textures(16, 2)
    entries = sorted(tmp_path.glob("*.npz"))
    assert {p.name.rsplit("-", 1)[0] for p in entries} == {"base-noise", "detail-noise", "weather-map", "curl-field",
                                                            "bluenoise"}
    for p in entries:
        p.write_bytes(p.read_bytes()[:1000])
    cache._warned.clear()
    again = bake_arrays(context(), values)
    for name in first:
        np.testing.assert_array_equal(again[name], first[name])
    np.testing.assert_array_equal(blue_noise_textures(16, 2), noise)
    err = capsys.readouterr().err.splitlines()
    assert len(err) == len(entries) and all("computed again" in line for line in err), err


def test_a_weather_state_of_the_wrong_shape_is_a_miss(tmp_path, monkeypatch, capsys):
    """A valid array of the wrong shape in place of a cached hourly state (which the texture upload
    refused with a traceback) is not loaded: the day is stepped again from the state before."""
    from playground.cache import cache_key
    from playground.world.weather import SimulationPass

    monkeypatch.setenv("CLOUD_PLAYGROUND_CACHE", str(tmp_path))
    sim = SimulationPass("weather_state", "weather/simulate.frag")
    sim._disk_key = "a day"
    values = fast_values(weather="simulated")
    params = sim._cache_params(1)
    path = tmp_path / f"{cache_key('weather-state', params)}.npz"
    write_entry(path, {"name": "weather-state", **params}, {"array": np.zeros((6, 6, 4), np.float32)})
    assert sim._load(values, 1) is None
    assert "array: shape (6, 6, 4), not (64, 64, 4)" in capsys.readouterr().err
    size = values["weather_size"]
    write_entry(path, {"name": "weather-state", **params}, {"array": np.ones((size, size, 4), np.float32)})
    np.testing.assert_array_equal(sim._load(values, 1), 1.0)


def test_cached_array_is_an_entry_of_one_array(tmp_path, monkeypatch):
    monkeypatch.setenv("CLOUD_PLAYGROUND_CACHE", str(tmp_path))
    calls = []
    a = cached_array("thing", {"n": 3}, lambda: calls.append(1) or np.arange(3), Expect((3,)))
    b = cached_array("thing", {"n": 3}, lambda: calls.append(1) or np.arange(3), Expect((3,)))
    assert calls == [1] and a.tolist() == b.tolist() == [0, 1, 2]
