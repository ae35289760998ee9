"""Where a run of frames goes: numbered PNG files, PNG files one after another on standard output,
or a video. ``playground render --frames`` (:mod:`playground.render.sequence`) and the window's recording
(:mod:`playground.window.recording`) write through the same sinks.

``out`` chooses the sink:

``DIR/frame_%04d.png``
    one PNG per frame, the frame's number put in by printf's ``%d`` (with a width, ``%04d``);
``-``
    each frame's PNG written to standard output as it is rendered, for a pipe
    (``| ffmpeg -f png_pipe -i - ...``); PNG files delimit themselves, so nothing separates them;
``clip.mp4``, ``clip.webm``
    H.264 or VP9 through the ffmpeg binary that the imageio-ffmpeg wheel ships (the ``video``
    extra), written into a temporary beside the file and renamed on success;
``clip.gif``
    an animated GIF through Pillow (a dependency already), which keeps the frames until the end.
"""

from __future__ import annotations

import io
import os
import re
import sys
from pathlib import Path
from typing import BinaryIO, Protocol

import numpy as np

from ..errors import PlaygroundError
from ..files import atomic_write, commit, temporary_beside
from ..files import png_bytes, save_png

#: the video containers written through ffmpeg: suffix -> (ffmpeg's muxer, encoder)
FFMPEG_FORMATS = {".mp4": ("mp4", "libx264"), ".webm": ("webm", "libvpx-vp9")}
VIDEO_SUFFIXES = (*FFMPEG_FORMATS, ".gif")
INSTALL_VIDEO = "pip install 'cloud-playground[video]' (imageio-ffmpeg)"
STDOUT = "-"
#: printf's integer conversion with an optional zero flag and width: %d, %4d, %04d
_NUMBER = re.compile(r"%0?\d*d")


class Sink(Protocol):
    """What every output does with the frames it is given."""

    def add(self, image: np.ndarray, number: int) -> None:
        """Write one (h, w, 3) uint8 frame; ``number`` is its frame number (the PNG file names use it)."""

    def close(self) -> str:
        """Finish the output; return what was written, for a message."""

    def abort(self) -> None:
        """Give up: leave no half-written video behind."""


def is_pattern(out: str) -> bool:
    return bool(_NUMBER.search(out))


def describe(out: str) -> str:
    """The kinds of output, for the message that refuses one."""
    return (f"--out {out}: a sequence goes to numbered PNG files (out/frame_%04d.png), "
            f"to standard output (-) or to a video ({', '.join(VIDEO_SUFFIXES)})")


def open_sink(out: str, fps: float, size: tuple[int, int], *, what: str | None = None,
              stream: BinaryIO | None = None) -> Sink:
    """The sink for ``out``, checked before any frame is rendered (nothing is written on bad input).

    ``what`` prefixes its errors (default ``--out OUT``); ``stream`` replaces standard output for ``-``.
    """
    what = what or f"--out {out}"
    suffix = Path(out).suffix.lower()
    if out == STDOUT:
        return PngStream(stream, what)
    if suffix in FFMPEG_FORMATS:
        return FfmpegVideo(Path(out), fps, size, what)
    if suffix == ".gif":
        return Gif(Path(out), fps, what)
    if suffix == ".png" and is_pattern(out):
        return PngFiles(out, what)
    raise PlaygroundError(describe(out))


class PngFiles:
    """One PNG per frame, named by the pattern with the frame's number."""

    def __init__(self, pattern: str, what: str) -> None:
        if len(_NUMBER.findall(pattern)) != 1 or "%" in _NUMBER.sub("", pattern):
            raise PlaygroundError(f"{what}: the pattern needs exactly one %d (e.g. frame_%04d.png) and no other %")
        self.pattern = pattern
        self.count = 0

    def add(self, image: np.ndarray, number: int) -> None:
        save_png(image, self.pattern % number)
        self.count += 1

    def close(self) -> str:
        return f"{self.count} PNG files {self.pattern}"

    def abort(self) -> None:
        pass  # every file written is whole (save_png is atomic)


class PngStream:
    """Each frame's PNG bytes to standard output (or ``stream``), flushed at once so a pipe sees it."""

    def __init__(self, stream: BinaryIO | None, what: str) -> None:
        if stream is None:
            if sys.stdout.isatty():
                raise PlaygroundError(f"{what}: standard output is a terminal; pipe it into a program or a file")
            sys.stdout.flush()
            stream = sys.stdout.buffer
        self.stream = stream
        self.count = 0

    def add(self, image: np.ndarray, number: int) -> None:
        try:
            self.stream.write(png_bytes(image))
            self.stream.flush()
        except BrokenPipeError:
            # The reader stopped (``| head``): point stdout at /dev/null so that Python's exit
            # flush does not fail again, and let the CLI end quietly.
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            raise
        self.count += 1

    def close(self) -> str:
        return f"{self.count} PNG files to standard output"

    def abort(self) -> None:
        pass


def _ffmpeg(what: str):
    """imageio-ffmpeg (its ffmpeg binary and frame writer), or a one-line error saying how to install it."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise PlaygroundError(f"{what}: writing video needs the video extra: {INSTALL_VIDEO}") from None
    return imageio_ffmpeg


def video_available() -> bool:
    try:
        _ffmpeg("video")
    except PlaygroundError:
        return False
    return True


class FfmpegVideo:
    """H.264 (.mp4) or VP9 (.webm) through imageio-ffmpeg, into a temporary renamed on :meth:`close`.

    imageio-ffmpeg's own frame writer (the one imageio's FFMPEG plugin drives): imageio's
    writer picks the container from the file's suffix and refuses the temporary's ``.tmp``,
    where this one names the muxer. The frames are encoded as they come (a long recording never
    sits in memory) in yuv420p, which every player reads; it halves the chroma, so both sides
    must be even.
    """

    def __init__(self, path: Path, fps: float, size: tuple[int, int], what: str) -> None:
        ffmpeg = _ffmpeg(what)
        if size[0] % 2 or size[1] % 2:
            raise PlaygroundError(f"{what}: a video needs an even width and height (yuv420p); got {size[0]}x{size[1]}")
        muxer, codec = FFMPEG_FORMATS[path.suffix.lower()]
        self.path, self.what, self.size, self.count = path, what, tuple(size), 0
        fd, self.tmp = temporary_beside(path, what)
        os.close(fd)
        # macro_block_size=1: keep the size as it is (the default scales it up to a multiple of 16).
        # Quality 8 of 10: a tenth of the error of the default 5 at 1.5 times the bytes.
        self.writer = ffmpeg.write_frames(str(self.tmp), self.size, fps=fps, codec=codec, macro_block_size=1,
                                          quality=8, pix_fmt_out="yuv420p", output_params=["-f", muxer],
                                          ffmpeg_log_level="error")
        try:
            self.writer.send(None)  # starts ffmpeg
        except (OSError, RuntimeError) as exc:
            self.tmp.unlink(missing_ok=True)
            raise PlaygroundError(f"{what}: cannot start ffmpeg ({exc})") from None

    def add(self, image: np.ndarray, number: int) -> None:
        if image.shape[1::-1] != self.size:
            raise PlaygroundError(f"{self.what}: frame {number} is {image.shape[1]}x{image.shape[0]}, "
                                  f"the video {self.size[0]}x{self.size[1]}")
        self.writer.send(np.ascontiguousarray(image, np.uint8))
        self.count += 1

    def close(self) -> str:
        try:
            self.writer.close()
        except (OSError, RuntimeError) as exc:
            self.abort()
            raise PlaygroundError(f"{self.what}: ffmpeg failed ({exc})") from None
        commit(self.tmp, self.path, self.what)
        return f"{self.count} frames to {self.path}"

    def abort(self) -> None:
        try:
            self.writer.close()
        except (OSError, RuntimeError):
            pass
        self.tmp.unlink(missing_ok=True)


class Gif:
    """An animated GIF through Pillow, looping; written whole on :meth:`close` (GIF keeps one
    palette per frame, which Pillow chooses from the frame, so frames wait in memory until then).
    Pillow merges a frame identical to the one before into it, a longer frame: a still stretch
    reads back as fewer frames, at the same times."""

    def __init__(self, path: Path, fps: float, what: str) -> None:
        self.path, self.what, self.frames = path, what, []
        self.duration_ms = max(10, round(1000.0 / fps))  # GIF counts in hundredths of a second

    def add(self, image: np.ndarray, number: int) -> None:
        from PIL import Image

        self.frames.append(Image.fromarray(image))

    def close(self) -> str:
        if not self.frames:
            raise PlaygroundError(f"{self.what}: no frames to write")
        buffer = io.BytesIO()
        first, *rest = self.frames
        first.save(buffer, format="GIF", save_all=True, append_images=rest, duration=self.duration_ms, loop=0)
        atomic_write(self.path, buffer.getvalue(), what=self.what)
        return f"{len(self.frames)} frames to {self.path}"

    def abort(self) -> None:
        self.frames.clear()
