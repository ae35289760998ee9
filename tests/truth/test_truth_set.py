"""``playground truth-set``: the documented distribution, the same truths on a Dask LocalCluster as in one
process, a second run that traces only what is missing, and a run killed midway that resumes to the
uninterrupted run's entries."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time

from dataclasses import replace

import numpy as np

from playground.truth import truth_set
from playground.truth.truth_set import draw_scene, run_set

from helpers.render import FAST

SIZE, SPP = (32, 18), 2
#: seed 1's first scenes draw the baked noise, not the simulated weather (cheaper to trace)
SEED = 1


def _scenes(n: int):
    """The set's first n scenes with the suite's fast settings (small noise volumes, a short march) over them."""
    return [replace(s, changes={**FAST, **s.changes}) for s in (draw_scene(SEED, i) for i in range(n))]


def _entries(out) -> dict[str, dict[str, np.ndarray]]:
    manifest = json.loads((out / "manifest.json").read_text())
    entries = {}
    for name, record in manifest["scenes"].items():
        with np.load(out / "truth" / record["file"], allow_pickle=False) as data:
            entries[name] = {k: data[k] for k in data.files}
    return entries


def test_the_scenes_follow_the_documented_distribution():
    scenes = [draw_scene(7, i) for i in range(400)]
    c = [s.changes for s in scenes]
    assert all(2.0 <= x["sun_elevation"] <= 70.0 for x in c)
    assert all(5.0 <= x["droplet_diameter"] <= 30.0 for x in c)
    assert all(0.25 <= x["coverage"] <= 1.0 and 600.0 <= x["cloud_top"] - x["cloud_bottom"] <= 4000.0 for x in c)
    # Log-uniform droplets: the median near the geometric mean of the bounds (sqrt(150) = 12.2 um),
    # where a uniform draw's median would be 17.5.
    assert abs(np.median([x["droplet_diameter"] for x in c]) - math.sqrt(150.0)) < 1.5
    heights = [(x["camera_position"][1], x["cloud_bottom"], x["cloud_top"]) for x in c]
    below = np.mean([y < b for y, b, t in heights])
    above = np.mean([y > t for y, b, t in heights])
    assert abs(below - 0.4) < 0.07 and abs(above - 0.4) < 0.07 and abs(1 - below - above - 0.2) < 0.06
    assert abs(np.mean([x.get("weather") == "simulated" for x in c]) - 0.2) < 0.06
    assert {x["phase_function"] for x in c} == set(truth_set.PHASES)
    assert abs(np.mean([s.split == "held-out" for s in scenes]) - truth_set.HELD_OUT) < 0.06
    # A scene is the same whatever else the set holds, and every one is valid values.
    assert draw_scene(7, 123) == scenes[123] and draw_scene(8, 123) != scenes[123]
    for s in scenes[:40]:
        s.values()


def test_a_local_cluster_of_two_workers_traces_what_one_process_traces(tmp_path):
    """Two worker processes of a Dask LocalCluster, each with its own context, give the serial run's
    entries bit for bit; and a second run over more scenes traces only the new one.

    Planted: the worker tracing the default view whatever the scene's changes: the serial and the
    cluster runs agree, and the test fails where it checks that the scenes' truths differ."""
    scenes = _scenes(3)
    serial = run_set(scenes, tmp_path / "serial", SIZE, SPP, serial=True)
    assert sorted(serial.scenes) == [s.name for s in scenes]
    run_set(scenes, tmp_path / "cluster", SIZE, SPP, workers=2)
    a, b = _entries(tmp_path / "serial"), _entries(tmp_path / "cluster")
    assert sorted(a) == sorted(b)
    for name in a:
        for k in a[name]:
            np.testing.assert_array_equal(a[name][k], b[name][k], f"{name} {k}")
    # The three scenes differ from one another (a set of one view repeated would pass the above).
    assert not np.array_equal(a[scenes[0].name]["final0"], a[scenes[1].name]["final0"])
    for record in serial.scenes.values():
        assert set(record["noise"]) == {"single", "sun", "ambient", "final"}
        assert record["code"] and record["split"] in ("training", "held-out")


def test_a_second_run_traces_only_the_scenes_it_lacks(tmp_path, monkeypatch):
    scenes = _scenes(2)
    run_set(scenes[:1], tmp_path, SIZE, SPP, serial=True)
    traced = []
    real = truth_set.trace_scene

    def counted(changes, *args, **kwargs):
        traced.append(changes)
        return real(changes, *args, **kwargs)

    monkeypatch.setattr(truth_set, "trace_scene", counted)
    manifest = run_set(scenes, tmp_path, SIZE, SPP, serial=True)
    assert traced == [scenes[1].changes] and sorted(manifest.scenes) == [s.name for s in scenes]
    # An entry cut short (a kill while it was written by hand, a full disk) is traced again.
    path = tmp_path / "truth" / manifest.scenes[scenes[0].name]["file"]
    path.write_bytes(path.read_bytes()[:1000])
    traced.clear()
    run_set(scenes, tmp_path, SIZE, SPP, serial=True)
    assert traced == [scenes[0].changes]


def test_a_killed_truth_set_resumes_to_the_uninterrupted_entries(tmp_path):
    """SIGKILL once the first scene is in the manifest, then the same command: the entries equal an
    uninterrupted run's, the scenes done before the kill are not traced again, no temporary is left."""
    command = [sys.executable, "-m", "playground", "truth-set", "--scenes", "3", "--seed", str(SEED),
               "--size", "x".join(map(str, SIZE)), "--spp", str(SPP), "--serial"]
    whole = tmp_path / "whole"
    run_set([draw_scene(SEED, i) for i in range(3)], whole, SIZE, SPP, serial=True)  # as the command does
    killed = tmp_path / "killed"
    proc = subprocess.Popen([*command, "--out", str(killed)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    manifest = killed / "manifest.json"
    while proc.poll() is None and not manifest.exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = json.loads(manifest.read_text())["scenes"]
    assert 1 <= len(before) < 3, sorted(before)  # killed midway
    first = {name: (killed / "truth" / r["file"]).stat().st_mtime_ns for name, r in before.items()}
    subprocess.run([*command, "--out", str(killed)], check=True, capture_output=True, timeout=240)
    a, b = _entries(whole), _entries(killed)
    assert sorted(a) == sorted(b) and len(a) == 3
    for name in a:
        for k in a[name]:
            np.testing.assert_array_equal(a[name][k], b[name][k], f"{name} {k}")
    after = json.loads(manifest.read_text())["scenes"]
    assert all((killed / "truth" / after[n]["file"]).stat().st_mtime_ns == t for n, t in first.items())
    leftovers = [p for p in killed.rglob("*") if p.name.endswith(".tmp")]
    assert leftovers == []
