"""``playground motion`` (playground/bench/motion.py): the ghosting figure against synthetic frames with a
known share of the old picture, a history never clamped caught by it on a real path, the cache of each
pose's converged image keyed by the shaders, and the command's output."""

from __future__ import annotations

import json
import math
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from playground import GLSL_ROOT, cli, schema
from playground.bench import motion
from playground.render.renderer import Renderer

from helpers.render import FAST

RESOLVE_CLAMP = "sum += clamp(value, neighbourhoodMin, neighbourhoodMax);"


def smooth_image(rng: np.random.Generator, shape=(36, 64)) -> np.ndarray:
    """A cloudy 8-bit picture: low-frequency noise with edges."""
    coarse = rng.uniform(0.0, 255.0, (shape[0] // 6 + 2, shape[1] // 6 + 2))
    picture = np.kron(coarse, np.ones((6, 6)))[: shape[0], : shape[1]]
    return np.repeat(picture[..., None], 3, axis=2)


def test_the_ghosting_figure_is_the_share_of_the_old_picture_left():
    rng = np.random.default_rng(3)
    now = smooth_image(rng)
    before = np.roll(now, 3, axis=1)  # the picture a pan ago
    noise = rng.normal(0.0, 6.0, now.shape)
    frame = lambda share: np.clip(now + share * (before - now) + noise, 0, 255).astype(np.uint8)  # noqa: E731
    ref, old = now.astype(np.uint8), before.astype(np.uint8)
    for share in (0.0, 0.3, 0.8):
        assert motion.ghosting(frame(share), ref, old) == pytest.approx(share, abs=0.03)
    # noise alone is no ghost, and two poses that look alike give no figure
    assert abs(motion.ghosting(np.clip(now + noise, 0, 255).astype(np.uint8), ref, old)) < 0.03
    assert math.isnan(motion.ghosting(ref, ref, ref))


def test_each_path_moves_what_it_names_and_then_holds_still():
    values = schema.defaults()
    for path in motion.PATHS.values():
        frames = list(motion.poses(path, values, 10.0))
        moving = [v for _, v, m in frames if m]
        held = [v for _, v, m in frames if not m]
        assert len(moving) == round(path.seconds * 10.0) + 1 and len(held) == round(motion.SETTLE_S * 10.0)
        assert moving[0] == values and all(v == moving[-1] for v in held)
        changed = {k for k in values if moving[-1][k] != values[k]}
        assert changed == ({"sun_elevation", "sun_azimuth"} if path.name == "sun-sweep"
                           else {"camera_position"} if path.name == "orbit"
                           else {"camera_target"} if path.name == "fast-pan"
                           else {"camera_position", "camera_target"})
    climb = [v["camera_position"][1] for _, v, _ in motion.poses(motion.PATHS["fly-through"], values, 10.0)]
    assert climb[0] == values["camera_position"][1] < values["cloud_bottom"] - 300.0
    assert climb[-1] == values["cloud_top"] + 300.0 and sorted(climb) == climb


def unclamped_library(tmp_path: Path) -> Path:
    root = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, root)
    resolve = root / "render" / "resolve.frag"
    text = resolve.read_text()
    assert text.count(RESOLVE_CLAMP) == 1
    resolve.write_text(text.replace(RESOLVE_CLAMP, "sum += value;"))
    return root


def cached_poses() -> set[Path]:
    return set(Path(os.environ["CLOUD_PLAYGROUND_CACHE"]).glob("motion-converged-*.npz"))


def test_a_history_never_clamped_leaves_more_of_the_old_picture(ctx, tmp_path):
    """The orbit's parallax uncovers what the history cannot hold. At 10 frames a second, every second one
    compared: clipped to the current neighbourhood's variance the frames keep 15.3 % of the picture of two
    frames before, clamped to its min-max box 19.4 %, never clamped 37.6 %. The copy's poses get converged
    images of their own (its shaders differ): an edit of a shader misses the cache."""
    values = schema.override(schema.defaults(), FAST, "test")
    size, path = (64, 36), motion.PATHS["orbit"]
    before = cached_poses()
    run = lambda v, **kw: motion.run_motion(ctx, path, v, size, fps=10.0, every=2, budget=False, **kw).summary()  # noqa: E731
    variance = run(values)
    made = cached_poses() - before
    box = run({**values, "history_clip": "min-max"})
    root = unclamped_library(tmp_path)
    unclamped = run(values, renderer_factory=lambda c: Renderer(c, glsl_root=root))
    # one converged image a compared pose (the settled one is the path's end), for each library and clip
    assert len(made) == variance["compared"] and len(cached_poses() - before) == 3 * len(made)
    assert variance["ghost"] < 17.3 < box["ghost"] < 28.0 < unclamped["ghost"], (variance, box, unclamped)
    assert variance["psnr_mean_db"] > box["psnr_mean_db"] > unclamped["psnr_mean_db"]
    # held still, the window converges to the pose's own image
    assert min(r["settled_psnr_db"] for r in (variance, box, unclamped)) > 60.0


def test_the_command_prints_each_path_and_writes_its_frames(tmp_path, capsys):
    out = tmp_path / "motion.json"
    sets = [f"{k}={v}" for k, v in FAST.items()] + ["taa_frames=2"]
    assert cli.main(["motion", "--path", "fast-pan,sun-sweep", "--size", "32x18", "--fps", "6", "--every", "3",
                     "--json", str(out), "--set", *sets]) == 0
    printed = capsys.readouterr().out
    assert "fast-pan" in printed and "sun-sweep" in printed and "PSNR" in printed
    rows = json.loads(out.read_text())
    assert [r["path"] for r in rows] == ["fast-pan", "sun-sweep"]
    for row in rows:
        seconds = motion.PATHS[row["path"]].seconds
        assert row["frames"] == len(row["per_frame"]) == round(seconds * 6) + 1 + round(motion.SETTLE_S * 6)
        measured = [f for f in row["per_frame"] if f["psnr_db"] is not None]
        assert [f["frame"] for f in measured][:-1] == list(range(0, round(seconds * 6) + 1, 3))
        assert row["psnr_worst_db"] <= row["psnr_p5_db"] <= row["psnr_mean_db"]
        assert all(f["ms"] > 0.0 for f in row["per_frame"])


def test_an_unknown_path_is_refused_in_one_line(capsys):
    assert cli.main(["motion", "--path", "orbit,spiral"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "spiral" in err and "fast-pan" in err


def test_the_converged_images_are_keyed_by_the_hosts_python_too(tmp_path):
    """An edit of the host's Python (a uniform computed anew) changes the key; a file elsewhere does not."""
    from playground.render.sources import HOST_PACKAGES, package_hash

    package = tmp_path / "playground"
    for name in HOST_PACKAGES:
        shutil.copytree(Path(motion.__file__).parent.parent / name, package / name)
    (package / "cli.py").write_text("# not the host\n")
    before = package_hash(package)
    (package / "cli.py").write_text("# still not the host\n")
    assert package_hash(package) == before
    light = package / "render" / "light_volume.py"
    light.write_text(light.read_text().replace("ORIGIN_STEP_TEXELS = 8", "ORIGIN_STEP_TEXELS = 4"))
    assert package_hash(package) != before

