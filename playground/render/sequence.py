"""``playground render --frames A:B[:STEP] --fps F``: an animation, headless.

Frame ``i`` (i = A, A + STEP, ... below B, as Python's ``range``) is the scene at
``time = --time + i / F``: the wind (``glsl/model/wind.glsl``) drifts the maps and noises by
``wind_speed * time``, so frames 30:60 carry on where 0:30 stopped. ``--animate NAME=FROM:TO``
(repeatable) moves a number or a vector linearly, FROM at frame START and TO at frame STOP - 1. The frames go to a :mod:`playground.render.clip` sink: numbered PNG files, PNG files on
standard output (``-``), or a video.

The temporal window: each frame is rendered converged, a whole window of ``taa_frames`` frames
at its own time (:meth:`~playground.render.renderer.Renderer.render_converged`), exactly as
``playground render --time`` renders it. A live sequence, one window frame per output frame,
would cost a third as much but make a wrong clip: the resolve reprojects the window's earlier
frames for a moving camera only, not for the wind, so every moving cloud edge would be the
mean of N places (a smear); and an animated parameter resets the history each frame, so each
frame would be one noisy sample.
"""

from __future__ import annotations

import argparse
import glob
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Mapping, Sequence

from .. import schema
from .clip import STDOUT, VIDEO_SUFFIXES, is_pattern, open_sink
from ..errors import PlaygroundError
from ..options import TIME_RANGE, parse_bounded, parse_seconds, parse_size, values_from_args

#: the frames per second --fps takes
FPS_RANGE = (0.001, 1000.0)
#: the default --out of a sequence
DEFAULT_PATTERN = "out/frames/frame_%04d.png"


def parse_frames(text: str) -> range:
    """``A:B[:STEP]`` as Python's ``range(A, B, STEP)``: A >= 0, B > A, STEP >= 1."""
    parts = text.split(":")
    try:
        if len(parts) not in (2, 3):
            raise ValueError
        start, stop, *step = (int(p) for p in parts)
    except ValueError:
        raise PlaygroundError(f"--frames {schema.clip(text)}: expected START:STOP[:STEP] in whole frames, "
                              "e.g. 0:30") from None
    step = step[0] if step else 1
    if start < 0 or stop <= start or step < 1:
        raise PlaygroundError(f"--frames {text}: expected 0 <= START < STOP and STEP >= 1")
    return range(start, stop, step)


def parse_fps(text: str) -> float:
    return parse_bounded("--fps", text, FPS_RANGE, float, "frames per second")


@dataclass(frozen=True)
class Animation:
    """One parameter moved linearly from ``start`` to ``end`` over the frames."""

    param: schema.Param
    start: Any
    end: Any

    def at(self, fraction: float) -> Any:
        """The value a fraction 0..1 of the way; integers rounded, vectors component by component."""
        lerp = lambda a, b: a + (b - a) * fraction  # noqa: E731
        if self.param.size > 1:
            return tuple(lerp(a, b) for a, b in zip(self.start, self.end))
        value = lerp(self.start, self.end)
        return round(value) if self.param.type == "int" else value


def animation(name: str, start: Any, end: Any, where: str = "--animate") -> Animation:
    """``name`` moved from ``start`` to ``end``, both checked against the schema: a number or a vector."""
    param = schema.lookup(name, where)
    if param.type in ("bool", "choice"):
        raise PlaygroundError(f"{where}: {param.name} is a {param.type}; only numbers and vectors move linearly")
    return Animation(param, param.coerce(start, where), param.coerce(end, where))


def parse_animation(item: str, where: str = "--animate") -> Animation:
    """``NAME=FROM:TO``, both ends checked against the schema (a vector's ends as ``x,y,z``)."""
    name, sep, span = item.partition("=")
    ends = span.split(":")
    if not sep or not name.strip() or len(ends) != 2:
        raise PlaygroundError(f"{where} {schema.clip(item)}: expected NAME=FROM:TO, e.g. coverage=0.2:0.8")
    return animation(name.strip(), ends[0].strip(), ends[1].strip(), where)


def parse_animations(items: Sequence[str], where: str = "--animate") -> list[Animation]:
    animations = [parse_animation(item, where) for item in items]
    names = [a.param.name for a in animations]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise PlaygroundError(f"{where}: {', '.join(twice)} animated twice")
    return animations


def frame_values(values: Mapping[str, Any], animations: Sequence[Animation], numbers: range,
                 where: str = "--animate") -> Iterator[dict]:
    """Each frame's values, made as the frames are rendered (a long range never sits in memory).

    Frame i is ``(i - START) / (STOP - 1 - START)`` of the way from FROM to TO: a function of the
    frame's number, as its time is, so that a STEP renders the very frames the whole range has.

    Both ends are checked against the schema and its constraints here, before any frame, so
    that bad input writes nothing. The frames between need no check beyond the one each gets:
    every range and constraint of the schema (a bound, cloud_top above cloud_bottom, a gradient
    that does not decrease) that holds at two values holds on the segment between them.
    """
    at = lambda fraction: schema.override(values, {a.param.name: a.at(fraction) for a in animations}, where)  # noqa: E731
    at(0.0), at(1.0)
    span = max(numbers.stop - 1 - numbers.start, 1)
    return (at((i - numbers.start) / span) for i in numbers)


def frame_times(base: float, numbers: range, fps: float) -> list[float]:
    """``base + i / fps`` for each frame number i; the last must stay within --time's range."""
    times = [base + i / fps for i in numbers]
    if not math.isfinite(times[-1]) or times[-1] > TIME_RANGE[1]:
        raise PlaygroundError(f"--frames {numbers.start}:{numbers.stop}: the last frame's time "
                              f"{times[-1]:g} s is past {TIME_RANGE[1]:g} s")
    return times


def render_sequence(args: argparse.Namespace) -> int:
    """``playground render --frames``: check everything, then render each frame into the sink."""
    from tqdm import tqdm

    from ..gpu.context import headless_context
    from .renderer import Renderer
    from .still import render_still

    numbers = parse_frames(args.frames)
    fps = parse_fps(args.fps)
    size = parse_size(args.size)
    times = frame_times(parse_seconds("--time", args.time, TIME_RANGE), numbers, fps)
    base = values_from_args(args)
    values = frame_values(base, parse_animations(args.animate or []), numbers)
    out = args.out or DEFAULT_PATTERN
    # A video plays at the wind's own speed: with a STEP, F / STEP of its frames per second.
    sink = open_sink(out, fps / numbers.step, size)
    try:
        kept = written_frames(out, numbers, size) if getattr(args, "resume", False) else set()
        with headless_context(args.backend) as ctx:
            renderer = Renderer(ctx)
            try:
                with tqdm(total=len(numbers), initial=len(kept), desc="render", unit="frame", file=sys.stderr,
                          leave=False) as bar:
                    for number, time, frame in zip(numbers, times, values):
                        if number in kept:
                            continue
                        render_still(renderer, frame, size, time=time)  # converged: see the module's doc
                        sink.add(renderer.read(), number)
                        bar.update(1)
            finally:
                renderer.release()
        written = sink.close()
    except BaseException:
        sink.abort()
        raise
    also = f"; {len(kept)} kept from before" if kept else ""
    print(f"wrote {written} ({size[0]}x{size[1]}, {fps:g} fps, view {base['view']}{also})",
          file=sys.stderr if out == STDOUT else sys.stdout)
    return 0


def written_frames(out: str, numbers: range, size: tuple[int, int]) -> set[int]:
    """``--resume``: the frames of ``numbers`` already at ``out`` (a pattern of numbered PNGs), each a whole
    PNG of ``size`` (a write is atomic, so a file there is whole; one of another size is rendered again).
    The temporaries a killed write left beside them are removed."""
    from PIL import Image

    if not is_pattern(out) or out == STDOUT:
        raise PlaygroundError(f"--resume: --out {out} is written whole in one go; resume works on numbered PNG files "
                              "(e.g. out/frames/frame_%04d.png)")
    kept = set()
    for number in numbers:
        path = Path(out % number)
        for stale in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
            stale.unlink(missing_ok=True)
        try:
            with Image.open(path) as image:
                if image.size == tuple(size):
                    kept.add(number)
        except (OSError, ValueError, SyntaxError):
            continue  # missing or not a PNG: rendered again
    return kept


def needs_frames(args: argparse.Namespace) -> str | None:
    """Why a render without --frames cannot go where it was asked (None: it can)."""
    if args.animate:
        return "--animate needs --frames START:STOP"
    out = args.out or ""
    if out == STDOUT or out.lower().endswith(VIDEO_SUFFIXES):
        return f"--out {out}: a sequence; give --frames START:STOP (e.g. --frames 0:30 --fps 30)"
    return None
