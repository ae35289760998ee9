"""The live window's frame budget: a coarser frame while the view moves, full quality once it is still.

On a software rasteriser a 1280x720 frame of the default preset takes over a
second, so a dragged camera or sun would move in jumps a second apart.
:class:`FrameBudget` compares the values of each frame with the last: while they
change (a drag, a slider, a key) the window renders at a coarser :class:`Level`,
the finest one whose measured (or, before it was measured, predicted) frame time
fits ``target_frame_ms``; once nothing has changed for :attr:`FrameBudget.hold_s`
it renders the values as they are again, and the temporal window converges at
full quality. The levels lower the clouds pass's ``render_scale`` first, then the
resolution of the whole frame, which the window stretches to its size: the
present pass alone costs more than 100 ms at 1280x720 there. With them go the
view's atmosphere tables (``table_scale``), the shadow map and the light volume,
which a moving camera rebuilds every frame (the shadow map 200 ms at full size there; the light
volume's 256-texel slices 45 ms of a quarter-level frame, `benchmarks/default_cost.py --moving`). Where every frame
fits the target (a GPU) the first level is always chosen and nothing changes.

The clock is injectable (:attr:`FrameBudget.clock`), so that tests give frame
times of their own.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable, Mapping

from ..schema import RENDER_SCALES

#: Window pixels per rendered pixel along each side, after the render scale has reached a quarter.
OUTPUT_DIVISORS = (1, 2, 4)
#: A clouds-pass pixel costs about this many output pixels (llvmpipe, default preset at 1280x720:
#: 1.4 us per clouds pixel at half scale, 0.14 us per pixel of the present pass); only predicts the
#: time of a level not measured yet.
CLOUDS_PIXEL_WEIGHT = 10.0
#: Fewest texels per side of the shadow map at a coarse level.
SHADOW_MAP_MIN = 16
#: Fewest texels per side of the light volume's slices at a coarse level.
LIGHT_VOLUME_MIN = 32
#: Fewest density samples of a shadow-map ray at a coarse level.
SHADOW_STEPS_MIN = 6
#: The background's scale below the values' own level: at the coarsest (a quarter of the window) its pass took
#: 7-9 ms of an 18 ms scene at the window's share of the output, 3.1 at half of it; a quarter, four times
#: coarser than the frame, blurs the horizon across 16 window pixels.
BACKGROUND_SCALE = "half"
#: A level fits when its expected frame time is at most this share of the target: frame times spread about
#: their running estimate (in the moving window at 1280x720 the slowest tenth of frames took about 1.25 times
#: the median), and the target is for each frame, not for their mean.
FIT_SHARE = 0.8
#: A level not timed lately whose predicted time is within this factor of fitting is tried, at most once in
#: EXPIRY_S: the prediction, a line through levels of other sizes, counts the finer levels' tables and maps as
#: if they grew with the frame, and at the coarse levels they do not (a quarter clouds pass into half the
#: window predicted at 42 ms from the full level and the quarter window's 15, measured 19-25).
TRY_FACTOR = 2.0
#: Weight of the newest frame time in a level's running estimate.
SMOOTHING = 0.5
#: Seconds after which a level's own measurement gives way to the prediction from the other levels, so
#: that a level timed during a passing load (another program, a compile) is tried again.
EXPIRY_S = 5.0


@dataclass(frozen=True)
class Level:
    """One step of the ladder: the clouds pass's render scale, the view tables' scale (and the shadow
    map's, alike), and the frame's divisor of the window."""

    render_scale: str
    table_scale: str = "full"
    divisor: int = 1
    background_scale: str = "full"

    def size(self, window: tuple[int, int]) -> tuple[int, int]:
        """The frame's size for a window of ``window`` pixels (each side divided, rounded up)."""
        return (-(-window[0] // self.divisor), -(-window[1] // self.divisor))

    def apply(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The values this level renders: the scales replaced, the shadow maps' sides, their rays' samples and
        the light volume's side divided like the tables'. They follow the camera, so a moving view makes them
        anew once it has moved a step of their origins, and a moving sun every frame: a map of a quarter of the
        texels, with all its rays' samples, took 10-15 ms of a 33 ms frame in the window at 1280x720; the far
        map's 64 texels a side took 2.7 ms of a 27.5 ms frame of a sun sweep at half the window, which took 25.0
        with 16. Divided by the frame's share of the window as well, the near map and the light volume cost
        1.2 dB of a sun sweep's frames at half the window (32.48 -> 31.30)."""
        shrink = RENDER_SCALES[self.table_scale] // RENDER_SCALES[values["table_scale"]]
        side = lambda name, least: min(max(least, values[name] // shrink), values[name])  # noqa: E731
        return {**values, "render_scale": self.render_scale, "table_scale": self.table_scale,
                "background_scale": self.background_scale,
                "shadow_map_size": side("shadow_map_size", SHADOW_MAP_MIN),
                "far_shadow_map_size": side("far_shadow_map_size", SHADOW_MAP_MIN),
                "shadow_steps": side("shadow_steps", SHADOW_STEPS_MIN),
                "light_volume_size": side("light_volume_size", LIGHT_VOLUME_MIN)}

    def relative_cost(self) -> float:
        """Cost of a frame relative to a full-resolution frame's present pass (the predictor's model)."""
        pixels = 1.0 / self.divisor ** 2
        return pixels * (1.0 + CLOUDS_PIXEL_WEIGHT / RENDER_SCALES[self.render_scale] ** 2)

    def label(self) -> str:
        frame = f", 1/{self.divisor} of the window" if self.divisor > 1 else ""
        return f"clouds {self.render_scale}, tables {self.table_scale}, background {self.background_scale}{frame}"


def _coarser(a: str, b: str) -> str:
    return a if RENDER_SCALES[a] >= RENDER_SCALES[b] else b


def levels(values: Mapping[str, Any]) -> tuple[Level, ...]:
    """Finest first: the values' own scales, then half and quarter clouds and tables (never finer than the
    values'), then the quarter at smaller frames; below the values' own level the background at half
    (BACKGROUND_SCALE), where a moving view makes all of it anew every frame."""
    own = Level(values["render_scale"], values["table_scale"], background_scale=values["background_scale"])
    ladder = [own]
    for scale, divisor in [("half", 1), ("quarter", 1)] + [("quarter", d) for d in OUTPUT_DIVISORS[1:]]:
        level = Level(_coarser(own.render_scale, scale), _coarser(own.table_scale, scale), divisor,
                      _coarser(own.background_scale, BACKGROUND_SCALE))
        if level not in ladder:
            ladder.append(level)
    return tuple(ladder)


class FrameBudget:
    """Chooses each frame's level from whether the values moved and how long the last frames took.

    Call :meth:`plan` at the start of a frame (it also times the frame before) and
    :meth:`done` after it; :attr:`mode` and :meth:`status` say what it is doing.
    """

    #: seconds without a change before the window renders at full quality again
    hold_s = 0.25

    def __init__(self, clock: Callable[[], float] = time.perf_counter, enabled: bool = True) -> None:
        self.clock = clock
        self.enabled = enabled
        #: "full quality", "refining" (still, the temporal window converging) or "moving"
        self.mode = "full quality"
        self.level = Level("full")  # the level of the frame being rendered
        self._estimates: dict[Level, float] = {}  # ms per frame, smoothed
        self._timed: dict[Level, float] = {}  # when each level was last timed
        self._now = 0.0
        self._visited: set[Level] = set()  # levels whose first frame (which compiles their programs) is past
        self._recorded: Level | None = None  # the level of the last frame timed
        self._tried = -math.inf  # when a level was last tried on its prediction alone
        self._previous: dict[str, Any] | None = None
        self._last_change = -math.inf
        self._started: float | None = None  # when the frame being timed began
        self._target = 0.0

    def plan(self, values: Mapping[str, Any], changing: bool = False, last_ms: float | None = None) -> Level:
        """The level of the frame about to be rendered from ``values``; ``changing``: the picture changes
        though the values do not (the clock plays: the wind moves the clouds); ``last_ms``: the last frame's
        time where the caller measured it apart from the clock (a simulated display, whose clock also waits
        for its refresh), else the clock's time since the last plan."""
        now = self._now = self.clock()
        if self._started is not None:
            self._record(self.level, (now - self._started) * 1e3 if last_ms is None else last_ms)
        self._started = now
        if changing or (self._previous is not None and values != self._previous):
            self._last_change = now
        self._previous = dict(values)
        ladder = levels(values)
        self._target = float(values["target_frame_ms"])
        moving = self.enabled and self._target > 0.0 and now - self._last_change < self.hold_s
        self.level = self._fitting(ladder, self._target) if moving else ladder[0]
        self.mode = "moving" if moving else "refining"
        return self.level

    def done(self, converged: bool) -> None:
        """After the frame: ``converged`` when the temporal window held all its frames."""
        if self.mode == "refining" and converged:
            self.mode = "full quality"

    def estimate(self, level: Level) -> float | None:
        """The frame time expected at ``level`` [ms]: its own measurements for EXPIRY_S; else a line
        t = a + b c in the level's :meth:`Level.relative_cost` c through the two other measured levels
        nearest in cost (a: what a frame costs whatever its size, the panel and the window's blit;
        a, b >= 0), or c scaled from the one other measured level; None before any frame was timed."""
        if level in self._estimates and self._now - self._timed[level] < EXPIRY_S:
            return self._estimates[level]
        cost = level.relative_cost()
        others = [m for m in self._estimates if m != level]
        known = sorted(others, key=lambda m: abs(math.log(m.relative_cost() / cost)))[:2]
        if not known:
            return self._estimates.get(level)
        if len(known) == 1:
            return self._estimates[known[0]] * cost / known[0].relative_cost()
        (c0, t0), (c1, t1) = sorted((m.relative_cost(), self._estimates[m]) for m in known)
        slope = max(0.0, (t1 - t0) / (c1 - c0))
        fixed = max(0.0, t0 - slope * c0)
        return fixed + slope * cost

    def status(self) -> str:
        """The panel's line: the mode, and the level while moving."""
        if self.mode == "moving":
            return f"moving: {self.level.label()} (target {self._target:g} ms)"
        return self.mode

    def _record(self, level: Level, ms: float) -> None:
        """Fold a frame time into the level's estimate; a level's first frame is left out, since it also
        compiles the level's programs and would keep the level out of reach for good, and so is the first
        frame after a change of level, which makes the targets of the new size and the tables that follow
        the frame anew: a try of a level would measure that."""
        switched, self._recorded = self._recorded is not None and level != self._recorded, level
        if level not in self._visited:
            self._visited.add(level)
            return
        if switched:
            return
        old = self._estimates.get(level)
        if old is None or self._now - self._timed[level] >= EXPIRY_S:
            self._estimates[level] = ms  # the old measurement is stale: start afresh
        else:
            self._estimates[level] = (1.0 - SMOOTHING) * old + SMOOTHING * ms
        self._timed[level] = self._now

    def _fitting(self, ladder: tuple[Level, ...], target: float) -> Level:
        """The finest level expected to fit FIT_SHARE of ``target``, or one not timed lately that its prediction
        puts within TRY_FACTOR of that (a try, at most once in EXPIRY_S, kept while it fits); the coarsest when
        none is, or nothing was timed."""
        fit = FIT_SHARE * target
        for level in ladder:
            expected = self.estimate(level)
            if expected is None:
                continue
            if expected <= fit:
                return level
            timed = level in self._estimates and self._now - self._timed[level] < EXPIRY_S
            if level == self.level and not timed:
                return level  # the try goes on until the level is timed
            if not timed and expected <= TRY_FACTOR * fit and self._now - self._tried >= EXPIRY_S:
                self._tried = self._now
                return level
        return ladder[-1]
