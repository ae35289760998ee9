"""``playground render --frames``: numbered PNGs, PNGs on standard output and videos, read back
with independent decoders (Pillow, a PNG chunk walk written here, ffmpeg through imageio)."""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageSequence

from playground import schema
from playground.cli import main
from playground.render.sequence import frame_values, parse_animations

from helpers.render import FAST

SIZE = (32, 18)
# A 32x32 shadow map: the frames here are tiny, and the map is redrawn at every time.
FAST_SET = [f"{k}={v}" for k, v in {**FAST, "shadow_map_size": 32}.items()]
#: the exposure ramp the animated clips share: frames differ by it alone (no wind)
RAMP = ("--animate", "exposure=0.25:4", "--set", "wind_speed=0")


def render(*argv: str) -> int:
    return main(["render", "--size", "x".join(map(str, SIZE)), "--set", *FAST_SET, *argv])


def read_pngs(folder: Path, pattern: str = "f_*.png") -> tuple[list[str], list[np.ndarray]]:
    paths = sorted(folder.glob(pattern))
    return [p.name for p in paths], [np.asarray(Image.open(p).convert("RGB")) for p in paths]


def split_pngs(data: bytes) -> list[bytes]:
    """Concatenated PNG files cut apart by walking their chunks to each IEND (PNG spec, section 5)."""
    signature = b"\x89PNG\r\n\x1a\n"
    files, start = [], 0
    while start < len(data):
        assert data[start:start + 8] == signature, f"no PNG signature at byte {start}"
        at = start + 8
        while True:
            length, kind = struct.unpack(">I4s", data[at:at + 8])
            at += 12 + length  # length, type, data, CRC
            if kind == b"IEND":
                break
        files.append(data[start:at])
        start = at
    return files


@pytest.fixture(scope="module")
def ramp(tmp_path_factory) -> list[np.ndarray]:
    """Frames 0:30 of the exposure ramp as numbered PNGs: the reference the other outputs are read against."""
    folder = tmp_path_factory.mktemp("ramp")
    assert render("--frames", "0:30", "--fps", "30", *RAMP, "--out", str(folder / "f_%04d.png")) == 0
    names, frames = read_pngs(folder)
    assert names == [f"f_{i:04d}.png" for i in range(30)]
    return frames


def test_frames_0_30_write_30_frames_that_the_wind_moves(tmp_path, capsys):
    assert render("--frames", "0:30", "--fps", "30", "--out", str(tmp_path / "f_%04d.png")) == 0
    out, err = capsys.readouterr()
    assert out.startswith(f"wrote 30 PNG files {tmp_path / 'f_%04d.png'} (32x18, 30 fps")
    names, frames = read_pngs(tmp_path)
    assert names == [f"f_{i:04d}.png" for i in range(30)]
    assert all(f.shape == (18, 32, 3) for f in frames)
    # The default wind (15 m/s, 0.5 m a frame) changes every pair of consecutive frames: measured
    # 46 to 72 of the 576 pixels change (9 to 24 with the default domes and billows, smaller and
    # softer clouds); a time that does not advance with the frame number: 0.
    changed = [int((a != b).any(axis=2).sum()) for a, b in zip(frames, frames[1:])]
    assert min(changed) >= 5, changed
    # ... and the drift adds up: frame 29 is farther from frame 0 than frame 1 is (mean |difference|
    # measured 0.71 against 0.054 levels; every frame at one time: 0 and 0).
    far = np.abs(frames[29].astype(int) - frames[0]).mean()
    near = np.abs(frames[1].astype(int) - frames[0]).mean()
    assert far > 5 * near > 0, (far, near)


def test_without_wind_the_frames_are_the_same(tmp_path):
    """What changed above was the wind, not the temporal window's jitter or noise between renders."""
    assert render("--frames", "0:3", "--set", "wind_speed=0", "--out", str(tmp_path / "f_%04d.png")) == 0
    _, frames = read_pngs(tmp_path)
    assert len(frames) == 3 and all(np.array_equal(frames[0], f) for f in frames[1:])


def test_frame_i_is_the_one_frame_render_at_base_time_plus_i_over_fps(tmp_path):
    """Frames 5 and 8 (5:11:3) at --time 2 --fps 4 are the converged renders at t = 3.25 s and 4 s."""
    assert render("--frames", "5:11:3", "--fps", "4", "--time", "2", "--out", str(tmp_path / "f_%04d.png")) == 0
    names, frames = read_pngs(tmp_path)
    assert names == ["f_0005.png", "f_0008.png"]  # files named by frame number
    for frame, t in zip(frames, (3.25, 4.0)):
        assert render("--time", str(t), "--out", str(tmp_path / "one.png")) == 0
        one = np.asarray(Image.open(tmp_path / "one.png"))
        # Identical; counting time from START ((i - 5) / 4: 2 s and 2.75 s) measured 204 of 576
        # pixels different at frame 5, and one window frame instead of the converged window 220.
        assert np.array_equal(frame, one), int((frame != one).any(axis=2).sum())


def test_animate_moves_exposure_linearly(tmp_path, ramp):
    # Every pixel brightens from frame to frame (tone mapping is monotonic in the exposure):
    # measured mean levels rise from 89.5 to 233.1, each step at least 0.81; with --animate
    # ignored every step is 0.
    means = [float(f.mean()) for f in ramp]
    assert all(np.all(b.astype(int) >= a) for a, b in zip(ramp, ramp[1:]))
    assert all(b > a for a, b in zip(means, means[1:])), means
    # Frame 10 is the one-frame render at exposure 0.25 + 10/29 * 3.75 (numpy's linspace), exactly;
    # the fraction 10/30 (TO never reached) measured 574 of 576 pixels different.
    exposure = float(np.linspace(0.25, 4.0, 30)[10])
    assert render("--set", "wind_speed=0", f"exposure={exposure!r}", "--out", str(tmp_path / "one.png")) == 0
    one = np.asarray(Image.open(tmp_path / "one.png"))
    assert np.array_equal(ramp[10], one), int((ramp[10] != one).any(axis=2).sum())


def test_animate_interpolates_vectors_and_rounds_integers():
    base = schema.defaults()
    animations = parse_animations(["sun_color=1,1,1:0,0.5,1", "max_steps=8:20", "coverage=0.2:0.8"])
    frames = list(frame_values(base, animations, range(4)))
    np.testing.assert_allclose([f["sun_color"] for f in frames],
                               np.linspace([1, 1, 1], [0, 0.5, 1], 4), rtol=0, atol=1e-12)
    assert [f["max_steps"] for f in frames] == [8, 12, 16, 20]
    np.testing.assert_allclose([f["coverage"] for f in frames], np.linspace(0.2, 0.8, 4), rtol=0, atol=1e-12)
    assert all(isinstance(f["max_steps"], int) for f in frames)
    assert [f["fov"] for f in frames] == [base["fov"]] * 4  # what is not animated stays
    assert [f["coverage"] for f in frame_values(base, animations, range(1))] == [0.2]  # one frame: FROM
    # By frame number: frames 10:17:3 are 0, 1/2 and 1 of the way, whatever the STEP.
    np.testing.assert_allclose([f["coverage"] for f in frame_values(base, animations, range(10, 17, 3))],
                               [0.2, 0.5, 0.8], rtol=0, atol=1e-12)
    np.testing.assert_allclose([f["coverage"] for f in frame_values(base, animations, range(10, 17, 2))],
                               np.linspace(0.2, 0.8, 7)[::2], rtol=0, atol=1e-12)


def test_out_mp4_reads_back_with_30_frames_of_the_size(tmp_path, capsys, ramp):
    imageio = pytest.importorskip("imageio.v2", reason="the video tests need the test extra (imageio)")
    clip = tmp_path / "clip.mp4"
    assert render("--frames", "0:30", "--fps", "30", *RAMP, "--out", str(clip)) == 0
    assert capsys.readouterr().out.startswith(f"wrote 30 frames to {clip} (32x18, 30 fps")
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]  # no temporary left
    reader = imageio.get_reader(clip, format="FFMPEG")
    assert reader.get_meta_data()["fps"] == 30
    decoded = [frame for frame in reader]
    reader.close()
    # 30 frames of 32x18 (imageio-ffmpeg's default macro block of 16 measured 32x32; a dropped frame 29).
    assert len(decoded) == 30 and all(f.shape == (18, 32, 3) for f in decoded)
    # H.264 is lossy: each decoded frame is within 5 levels of its PNG (mean |difference|; measured
    # 2.2 to 3.4), and its mean level within 2 of the PNG's (measured at most 1.15; the frames
    # decoded one late: 24.9; reversed: 144.5).
    own = [np.abs(d.astype(float) - r).mean() for d, r in zip(decoded, ramp)]
    assert max(own) < 5, own
    means = np.array([[d.mean(), r.mean()] for d, r in zip(decoded, ramp)])
    assert np.abs(means[:, 0] - means[:, 1]).max() < 2, means


@pytest.mark.parametrize("suffix", [".webm", ".gif"])
def test_other_videos_read_back_frame_for_frame(tmp_path, ramp, suffix):
    clip = tmp_path / f"clip{suffix}"
    assert render("--frames", "0:30:6", "--fps", "30", *RAMP, "--out", str(clip)) == 0
    if suffix == ".gif":
        with Image.open(clip) as gif:
            decoded = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(gif)]
            assert gif.info["duration"] == 200  # 30 fps with a STEP of 6: 5 frames a second
    else:
        imageio = pytest.importorskip("imageio.v2", reason="the video tests need the test extra (imageio)")
        with imageio.get_reader(clip, format="FFMPEG") as reader:
            decoded = [frame for frame in reader]
    # Frames 0, 6, ..., 24 of the ramp (a STEP renders the same frames), each nearest its own PNG
    # of the 5 (lossy: mean |difference| to its own measured at most 0.51 for GIF's palettes and
    # 6.0 for VP9, to the nearest other at least 8.1 for both).
    assert len(decoded) == 5 and all(f.shape == (18, 32, 3) for f in decoded)
    reference = ramp[::6]
    error = np.array([[np.abs(d.astype(float) - r).mean() for r in reference] for d in decoded])
    assert list(error.argmin(axis=1)) == list(range(5)), error


def test_out_dash_streams_30_pngs_and_nothing_else(capsysbinary, ramp):
    assert render("--frames", "0:30", "--fps", "30", *RAMP, "--out", "-") == 0
    out, err = capsysbinary.readouterr()
    files = split_pngs(out)  # every byte of standard output belongs to a PNG file (a newline after each: refused)
    assert len(files) == 30
    import io

    for data, reference in zip(files, ramp):
        image = np.asarray(Image.open(io.BytesIO(data)))
        assert image.shape == (18, 32, 3) and np.array_equal(image, reference)
    assert b"wrote 30 PNG files to standard output" in err  # the message goes to stderr


def refused(capsys, *argv: str) -> str:
    code = render(*argv)
    out, err = capsys.readouterr()
    assert code == 2, (code, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("playground: "), err
    return lines[0].removeprefix("playground: ")


@pytest.mark.parametrize("argv, message", [
    (["--frames", "30:0"], "--frames 30:0: expected 0 <= START < STOP and STEP >= 1"),
    (["--frames", "0:30:0"], "--frames 0:30:0: expected 0 <= START < STOP and STEP >= 1"),
    (["--frames=-2:3"], "--frames -2:3: expected 0 <= START < STOP and STEP >= 1"),
    (["--frames", "30"], "--frames 30: expected START:STOP[:STEP] in whole frames, e.g. 0:30"),
    (["--frames", "0:1.5"], "--frames 0:1.5: expected START:STOP[:STEP] in whole frames, e.g. 0:30"),
    (["--frames", "0:3", "--fps", "0"], "--fps 0: expected 0.001 to 1000 frames per second"),
    (["--frames", "0:3", "--fps", "nan"], "--fps nan: expected 0.001 to 1000 frames per second"),
    (["--frames", "0:3", "--fps", "fast"], "--fps fast: expected a number of frames per second"),
    (["--frames", "0:1000", "--fps", "0.001", "--time", "999999"],
     "--frames 0:1000: the last frame's time 1.999e+06 s is past 1e+06 s"),
    (["--frames", "0:3", "--animate", "coverage=0:2"], "--animate: coverage=2: out of range; allowed 0 .. 1"),
    (["--frames", "0:3", "--animate", "coverge=0:1"],
     "--animate: unknown parameter 'coverge' (did you mean 'coverage'?); 'playground params' lists them"),
    (["--frames", "0:3", "--animate", "coverage=0.5"], "--animate coverage=0.5: expected NAME=FROM:TO, e.g. coverage=0.2:0.8"),
    (["--frames", "0:3", "--animate", "view=final:density"],
     "--animate: view is a choice; only numbers and vectors move linearly"),
    (["--frames", "0:3", "--animate", "sun_color=1,1,1:0,0"], "--animate: sun_color=0,0: expected 3 comma-separated numbers"),
    (["--frames", "0:3", "--animate", "cloud_bottom=1000:5000"],
     "--animate: cloud_top=4000 must be above cloud_bottom=5000"),
    (["--frames", "0:3", "--animate", "fov=60:70", "--animate", "fov=60:80"], "--animate: fov animated twice"),
    (["--animate", "fov=60:70"], "--animate needs --frames START:STOP"),
])
def test_bad_frames_and_animate_are_one_line(capsys, tmp_path, argv, message):
    assert refused(capsys, *argv, "--out", str(tmp_path / "f_%04d.png")) == message
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("out, message", [
    ("x.png", "--out {}: a sequence goes to numbered PNG files (out/frame_%04d.png), to standard output (-) "
              "or to a video (.mp4, .webm, .gif)"),
    ("f_%04d_%d.png", "--out {}: the pattern needs exactly one %d (e.g. frame_%04d.png) and no other %"),
    ("f_%s_%04d.png", "--out {}: the pattern needs exactly one %d (e.g. frame_%04d.png) and no other %"),
])
def test_bad_sequence_outputs_are_one_line(capsys, tmp_path, out, message):
    path = str(tmp_path / out)
    assert refused(capsys, "--frames", "0:2", "--out", path) == message.format(path)
    assert list(tmp_path.iterdir()) == []


def test_a_video_needs_frames_an_even_size_and_the_extra(capsys, tmp_path, monkeypatch):
    clip = tmp_path / "clip.mp4"
    assert refused(capsys, "--out", str(clip)) == \
        f"--out {clip}: a sequence; give --frames START:STOP (e.g. --frames 0:30 --fps 30)"
    assert refused(capsys, "--frames", "0:2", "--size", "33x18", "--out", str(clip)) == \
        f"--out {clip}: a video needs an even width and height (yuv420p); got 33x18"
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # as if the extra were not installed
    assert refused(capsys, "--frames", "0:2", "--out", str(clip)) == \
        f"--out {clip}: writing video needs the video extra: pip install 'cloud-playground[video]' (imageio-ffmpeg)"
    assert list(tmp_path.iterdir()) == []


def test_a_failed_render_leaves_no_video(capsys, tmp_path, monkeypatch):
    """A frame that fails after the video was opened and fed: its temporary goes, nothing is left."""
    from playground.render.renderer import Renderer
    from playground.gpu.sources import ShaderError

    converged = Renderer.render_converged
    calls = []

    def fail_second(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise ShaderError("glsl/render/clouds.frag:1: planted failure")
        return converged(self, *args, **kwargs)

    monkeypatch.setattr(Renderer, "render_converged", fail_second)
    out = tmp_path / "out"
    assert render("--frames", "0:3", "--out", str(out / "clip.mp4")) == 2
    # The progress bar was drawn (on stderr, rewritten in place with carriage returns) and cleared.
    assert capsys.readouterr().err.split("\r")[-1].strip() == "playground: glsl/render/clouds.frag:1: planted failure"
    assert len(calls) == 2 and list(out.iterdir()) == []


def test_a_killed_render_resumes_to_the_frames_of_an_uninterrupted_one(tmp_path, capsys):
    """SIGKILL once the first frames are on disk, then ``--resume``: every frame equals the uninterrupted
    run's bit for bit, the frames written before the kill are kept, and no temporary is left behind."""
    import signal
    import subprocess
    import time

    frames = ["--frames", "0:10", "--fps", "2"]
    assert render(*frames, "--out", str(tmp_path / "whole" / "f_%02d.png")) == 0
    out = tmp_path / "killed" / "f_%02d.png"
    command = [sys.executable, "-m", "playground", "render", "--size", "x".join(map(str, SIZE)), "--set", *FAST_SET,
               *frames, "--out", str(out)]
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while proc.poll() is None and len(list(out.parent.glob("f_*.png"))) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = {p.name: p.stat().st_mtime_ns for p in out.parent.glob("f_*.png")}
    assert 2 <= len(before) < 10, sorted(before)  # killed midway
    (out.parent / ".f_09.png.abcd1234.tmp").write_bytes(b"\x89PNG cut short")  # a write the kill cut off
    capsys.readouterr()
    assert render(*frames, "--out", str(out), "--resume") == 0
    assert f"; {len(before)} kept from before" in capsys.readouterr().out
    for number in range(10):
        whole = np.asarray(Image.open(tmp_path / "whole" / f"f_{number:02d}.png"))
        np.testing.assert_array_equal(np.asarray(Image.open(out.parent / f"f_{number:02d}.png")), whole, str(number))
    assert all((out.parent / name).stat().st_mtime_ns == t for name, t in before.items())  # kept, not rendered again
    assert sorted(p.name for p in out.parent.iterdir()) == [f"f_{n:02d}.png" for n in range(10)]


def test_resume_refuses_a_video_in_one_line(tmp_path, capsys):
    assert render("--frames", "0:2", "--out", str(tmp_path / "clip.gif"), "--resume") == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("playground: --resume: --out ") and "numbered PNG files" in err and "\n" not in err
