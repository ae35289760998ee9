"""What a scene returns to show inline: the comparison with the truth (an HTML table and its pictures) and an
animation (an HTML5 video, or an animated GIF where ffmpeg is missing). Plain HTML with the pictures inline
as base64, so that a saved notebook shows them without a kernel, and no pandas."""

from __future__ import annotations

import base64
import html
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ..errors import PlaygroundError
from ..files import png_bytes


def _img(picture: np.ndarray, title: str) -> str:
    data = base64.b64encode(png_bytes(picture)).decode("ascii")
    h, w = picture.shape[:2]
    return (f'<figure style="display:inline-block;margin:0 8px 8px 0"><img src="data:image/png;base64,{data}" '
            f'width="{w}" height="{h}" alt="{html.escape(title)}"/><figcaption>{html.escape(title)}</figcaption></figure>')


@dataclass(frozen=True)
class Comparison:
    """``playground compare``'s table (``rows``) and pictures for one view; shown as HTML."""

    name: str
    rows: list  # of playground.truth.compare.Row
    pictures: Mapping[str, np.ndarray]
    size: tuple[int, int]
    spp: int
    block: int
    march: str

    def table(self) -> str:
        """The table as ``playground compare`` prints it."""
        from ..truth.compare import format_table

        return format_table(self.name, self.rows)

    def __repr__(self) -> str:
        return self.table()

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{h}</th>" for h in ("term", "rmse", "bias", "worst block", "truth noise (blocks)",
                                                  "truth noise (pixels)"))
        body = "".join(f"<tr><td>{html.escape(r.term)}</td><td>{r.rmse:.1%}</td><td>{r.bias:+.1%}</td>"
                       f"<td>{r.worst_block:.1%}</td><td>{r.noise:.1%}</td><td>{r.pixel_noise:.1%}</td></tr>"
                       for r in self.rows)
        w, h = self.size
        caption = (f"{html.escape(self.name)}: the real-time image against the path-traced truth, {w}x{h}, "
                   f"{self.block}x{self.block} blocks, {self.march} march, {self.spp} spp (relative RMSE of block-mean "
                   "luminance over the cloudy blocks)")
        parts = [f"<table><caption>{caption}</caption><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"]
        for r in self.rows:
            side, diff = self.pictures[f"{r.term}-side-by-side"], self.pictures[f"{r.term}-difference"]
            parts.append(f"<div>{_img(side, f'{r.term}: real-time | truth')}"
                         f"{_img(diff, f'{r.term}: difference (red brighter, blue darker)')}</div>")
        return "\n".join(parts)


@dataclass(frozen=True)
class Animation:
    """An encoded animation: ``data`` the file's bytes, ``mime`` video/mp4 or image/gif."""

    data: bytes
    mime: str
    size: tuple[int, int]
    frames: int
    fps: float

    def save(self, path: str | Path) -> Path:
        from ..files import atomic_write

        return atomic_write(Path(path), self.data, what=str(path))

    def _repr_html_(self) -> str:
        data = base64.b64encode(self.data).decode("ascii")
        w, h = self.size
        if self.mime == "image/gif":
            return f'<img src="data:image/gif;base64,{data}" width="{w}" height="{h}"/>'
        return (f'<video width="{w}" height="{h}" controls loop autoplay muted>'
                f'<source src="data:{self.mime};base64,{data}" type="{self.mime}"/></video>')


def animation(scene, frames: int, fps: float, size: tuple[int, int], video: str,
              ramps: Mapping[str, Sequence[Any]]) -> Animation:
    """Render and encode :meth:`Scene.animate`'s frames through the clip sinks of ``render --frames``."""
    from ..options import parse_count
    from ..render.clip import open_sink, video_available
    from ..render.sequence import animation as ramp
    from ..render.sequence import frame_times, frame_values, parse_fps
    from .. import schema

    frames = parse_count("frames", str(frames), (1, 10000))
    fps = parse_fps(str(fps))
    if video not in ("auto", "mp4", "gif"):
        raise PlaygroundError(f"video={schema.clip(str(video))}: expected auto, mp4 or gif")
    even = size[0] % 2 == 0 and size[1] % 2 == 0  # H.264's yuv420p halves the chroma
    kind = ("mp4" if video_available() and even else "gif") if video == "auto" else video
    moves = []
    for name, ends in ramps.items():
        if not (isinstance(ends, (tuple, list)) and len(ends) == 2):
            raise PlaygroundError(f"animate: {schema.clip(name)}={schema.clip(repr(ends))}: expected (from, to)")
        moves.append(ramp(name, *ends, "animate"))
    numbers = range(frames)
    values = frame_values(scene.values, moves, numbers, "animate")
    times = frame_times(scene.time, numbers, fps)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"animation.{kind}"
        sink = open_sink(str(path), fps, size, what="animate")
        try:
            for number, (at, t) in enumerate(zip(values, times)):
                sink.add(scene.image(size, values=at, time=t), number)
        except BaseException:
            sink.abort()
            raise
        sink.close()
        data = path.read_bytes()
    return Animation(data, "image/gif" if kind == "gif" else "video/mp4", size, frames, fps)
