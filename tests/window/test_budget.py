"""The live window's frame budget (playground/window/budget.py), on a fake clock.

Each frame "costs" what a table of frame times says for its level (measured
orders of magnitude on llvmpipe at 1280x720, independent of the budget's own
predictor), plus a compile on a level's first frame; the clock advances by it.
"""

from __future__ import annotations

import pytest

from playground import schema
from playground.window.budget import FrameBudget, levels

#: (render_scale, divisor) -> ms per frame on the slow machine the tests pretend to be
COST_MS = {("full", 1): 1300.0, ("half", 1): 450.0, ("quarter", 1): 250.0, ("quarter", 2): 120.0, ("quarter", 4): 75.0}
COMPILE_MS = 600.0  # added to the first frame of each level


class SlowMachine:
    """A fake clock that a frame at a level advances by that level's cost."""

    def __init__(self) -> None:
        self.now = 0.0
        self.seen: set = set()

    def __call__(self) -> float:
        return self.now

    def render(self, level) -> float:
        ms = COST_MS[(level.render_scale, level.divisor)] + (0.0 if level in self.seen else COMPILE_MS)
        self.seen.add(level)
        self.now += ms / 1e3
        return ms


def run(budget: FrameBudget, machine: SlowMachine, values: dict, frames: int, move: bool, playing: bool = False):
    """``frames`` frames, the camera moved before each when ``move``, the clock playing when ``playing``;
    the (level, ms) of each."""
    out = []
    for _ in range(frames):
        if move:
            x, y, z = values["camera_position"]
            values["camera_position"] = (x + 10.0, y, z)
        level = budget.plan(values, changing=playing)
        out.append((level, machine.render(level)))
        budget.done(converged=False)
    return out


@pytest.mark.parametrize("target, finest", [(100.0, ("quarter", 4)), (130.0, ("quarter", 4)), (160.0, ("quarter", 2))])
def test_moving_drops_to_the_finest_level_that_holds_the_target(target, finest):
    machine = SlowMachine()
    budget = FrameBudget(clock=machine)
    values = {**schema.defaults(), "target_frame_ms": target}
    run(budget, machine, values, 3, move=False)  # still: full quality, timed
    moved = run(budget, machine, values, 20, move=True)
    # Past the first frames (each level's first frame also compiles), every frame holds the target, at
    # the finest level expected within FIT_SHARE (0.8) of it: quarter/2's 120 ms at 160 ms, not at 130
    # (where a budget that filled the target whole took it, leaving no room for the frames' spread). A
    # budget that recorded the compiling first frames kept quarter/2 out of reach for good (quarter/4 at
    # 160 ms); one that never lowered the scale took 1300 ms a frame.
    settled = moved[6:]
    assert all(ms <= target for _, ms in settled)
    assert {(level.render_scale, level.divisor) for level, _ in settled} == {finest}
    assert budget.mode == "moving" and budget.status().startswith("moving: clouds quarter, tables quarter")


class LoadedMachine(SlowMachine):
    """A quieter machine (a fixed 25 ms a frame for the panel and the blit) whose first timed frames at
    quarter/2 fall in a passing load."""

    COST_MS = {("full", 1): 2000.0, ("half", 1): 700.0, ("quarter", 1): 300.0, ("quarter", 2): 90.0,
               ("quarter", 4): 40.0}

    def render(self, level) -> float:
        key = (level.render_scale, level.divisor)
        ms = self.COST_MS[key] + (0.0 if level in self.seen else COMPILE_MS)
        self.seen.add(level)
        self.loaded = getattr(self, "loaded", 0) + (key == ("quarter", 2))
        ms += 200.0 if key == ("quarter", 2) and self.loaded <= 3 else 0.0
        self.now += ms / 1e3
        return ms


def test_a_level_timed_under_a_passing_load_is_tried_again():
    machine = LoadedMachine()
    budget = FrameBudget(clock=machine)
    values = {**schema.defaults(), "target_frame_ms": 120.0}  # quarter/2's 90 ms within FIT_SHARE of it
    run(budget, machine, values, 3, move=False)
    moved = run(budget, machine, values, 400, move=True)  # 16 s at 40 ms
    # quarter/2 timed at 290 ms (twice, EXPIRY_S apart), quarter/4 meanwhile; then quarter/2 again,
    # predicted on the line through full and quarter/4 (95 ms), and kept at its 90 ms. Without the
    # expiry: quarter/4 to the end; with a stale time averaged into the new one: back to quarter/4 after
    # each try (140 ms).
    assert [ms for _, ms in moved[-20:]] == [90.0] * 20
    assert sum(level.divisor == 4 for level, _ in moved) > 50


def test_still_returns_to_full_quality_within_the_hold_and_then_converges():
    machine = SlowMachine()
    budget = FrameBudget(clock=machine)
    values = {**schema.defaults(), "target_frame_ms": 100.0}  # the machines' times suit 100 ms
    run(budget, machine, values, 2, move=False)
    run(budget, machine, values, 10, move=True)
    after = run(budget, machine, values, 8, move=False)
    # 75 ms frames: the hold of 0.25 s has passed by the 4th still frame (0.30 s); a budget without the
    # hold returned at the first (a drag paused for one frame paid a 1.3 s frame), one that never
    # returned stayed at quarter/4.
    first_full = next(i for i, (level, _) in enumerate(after) if level == levels(values)[0])
    assert first_full == 3  # the 4th still frame
    assert all(level == levels(values)[0] for level, _ in after[first_full:])
    assert budget.mode == "refining"
    budget.done(converged=True)
    assert budget.mode == "full quality" and budget.status() == "full quality"


def test_target_zero_or_disabled_is_always_full_quality():
    for budget, target in ((FrameBudget(clock=SlowMachine()), 0.0), (FrameBudget(clock=SlowMachine(), enabled=False), 100.0)):
        values = {**schema.defaults(), "target_frame_ms": target}
        assert {level for level, _ in run(budget, budget.clock, values, 6, move=True)} == {levels(values)[0]}


def test_a_playing_clock_moves_the_picture_as_a_drag_does():
    """The wind moves the clouds though no value changes: the window holds its target while it plays, and
    returns to full quality once paused (a budget blind to the clock rendered 1.3 s frames while playing)."""
    machine = SlowMachine()
    budget = FrameBudget(clock=machine)
    values = {**schema.defaults(), "target_frame_ms": 100.0}
    run(budget, machine, values, 3, move=False)
    playing = run(budget, machine, values, 20, move=False, playing=True)
    assert all(level.divisor == 4 for level, _ in playing[-10:]) and budget.mode == "moving"
    paused = run(budget, machine, values, 8, move=False)
    assert paused[-1][0] == levels(values)[0]


def test_levels_never_finer_than_the_values_and_shrink_the_shadow_map_like_the_tables():
    values = {**schema.defaults(), "render_scale": "half", "table_scale": "full", "shadow_map_size": 256,
              "light_volume_size": 256}
    ladder = levels(values)
    assert [(lv.render_scale, lv.table_scale, lv.divisor) for lv in ladder] == [
        ("half", "full", 1), ("half", "half", 1), ("quarter", "quarter", 1), ("quarter", "quarter", 2),
        ("quarter", "quarter", 4)]
    assert ladder[0].apply(values) == values
    # below the values' own level the background at half (never finer than the values')
    assert [lv.apply(values)["background_scale"] for lv in ladder] == ["full", "half", "half", "half", "half"]
    assert {lv.apply({**values, "background_scale": "quarter"})["background_scale"] for lv in levels(
        {**values, "background_scale": "quarter"})} == {"quarter"}
    assert ladder[1].apply(values)["shadow_map_size"] == 128
    assert ladder[-1].apply(values)["shadow_map_size"] == 64
    # the far map alike (a moving sun makes it anew every frame), never below SHADOW_MAP_MIN
    assert [lv.apply({**values, "far_shadow_map_size": 64})["far_shadow_map_size"] for lv in ladder] == [64, 32, 16, 16, 16]
    assert ladder[-1].apply({**values, "far_shadow_map_size": 8})["far_shadow_map_size"] == 8
    # and its rays' samples alike, never below SHADOW_STEPS_MIN
    assert [lv.apply(values)["shadow_steps"] for lv in ladder] == [24, 12, 6, 6, 6]
    assert ladder[-1].apply({**values, "shadow_steps": 8})["shadow_steps"] == 6
    assert ladder[-1].apply({**values, "shadow_steps": 4})["shadow_steps"] == 4
    # the light volume follows the camera too: its slices shrink alike, never below 32 texels
    assert [lv.apply(values)["light_volume_size"] for lv in ladder] == [256, 128, 64, 64, 64]
    assert ladder[-1].apply({**values, "light_volume_size": 64})["light_volume_size"] == 32
    assert ladder[-1].size((1280, 720)) == (320, 180) and ladder[-1].size((257, 161)) == (65, 41)


def test_a_frame_time_given_apart_from_the_clock_is_the_one_the_budget_judges():
    """playground motion's display waits for its refresh (its clock moves 50 ms a frame here) but hands the
    budget each frame's render time: frames of 1 ms climb back to full quality while moving, where the
    clock's 50 ms a frame keeps the coarsest level."""
    values = {**schema.defaults(), "target_frame_ms": 33.0}
    for given, finest in ((1.0, levels(values)[0]), (None, levels(values)[-1])):
        now = [0.0]
        budget = FrameBudget(clock=lambda: now[0])
        chosen = []
        for i in range(30):
            x, y, z = values["camera_position"]
            values["camera_position"] = (x + 10.0, y, z)
            chosen.append(budget.plan(values, last_ms=None if i == 0 else given))
            now[0] += 0.05
        assert chosen[-1] == finest and budget.mode == "moving", (given, chosen[-1])


class FixedCostMachine(SlowMachine):
    """A machine whose coarse levels cost mostly what does not grow with the frame (the tables, the maps,
    the window's own draw): quarter/2 1.3 times quarter/4, where the predictor's line through the full level
    puts it at about 2.5 times."""

    COST_MS = {("full", 1): 1300.0, ("half", 1): 450.0, ("quarter", 1): 250.0, ("quarter", 2): 26.0,
               ("quarter", 4): 20.0}

    def render(self, level) -> float:
        ms = self.COST_MS[(level.render_scale, level.divisor)] + (0.0 if level in self.seen else COMPILE_MS)
        self.seen.add(level)
        self.now += ms / 1e3
        return ms


def test_a_finer_level_that_its_prediction_overrates_is_tried_and_kept_where_it_fits():
    """Target 33 ms (fit 26.4): quarter/2 predicted at about 45 ms from full and quarter/4, within TRY_FACTOR
    of the fit, is tried and measured at 26 ms, and the budget stays there. At 30 ms (fit 24) the try measures
    over and the budget goes back to quarter/4 until EXPIRY_S has passed. Planted: no tries -> quarter/4
    to the end at 33 ms."""
    for target, finest in ((33.0, ("quarter", 2)), (30.0, ("quarter", 4))):
        machine = FixedCostMachine()
        budget = FrameBudget(clock=machine)
        values = {**schema.defaults(), "target_frame_ms": target}
        run(budget, machine, values, 3, move=False)
        moved = run(budget, machine, values, 150, move=True)
        levels_used = [(level.render_scale, level.divisor) for level, _ in moved[-40:]]
        assert max(set(levels_used), key=levels_used.count) == finest, (target, levels_used)


class SwitchingMachine(SlowMachine):
    """A machine whose first frame after any change of level also pays for the switch (the targets of the
    new size, the tables that follow the frame made anew): 100 ms more."""

    def render(self, level) -> float:
        switch = 100.0 if getattr(self, "last", None) not in (None, level) else 0.0
        self.last = level
        ms = super().render(level) + switch
        self.now += switch / 1e3
        return ms


def test_the_frame_after_a_change_of_level_is_not_what_the_level_costs():
    """At 160 ms, quarter/2 (120 ms) fits within FIT_SHARE; the first frame after each change of level pays
    for the switch as well. Both levels visited (compiled) first, the target lowered to 100 ms (quarter/4),
    then raised again: the budget leaves the switch's frame out of quarter/2's estimate and settles there.
    Planted: that frame recorded -> quarter/2 timed at 220 ms and turned away for EXPIRY_S (quarter/4 for
    the next 60 frames)."""
    machine = SwitchingMachine()
    budget = FrameBudget(clock=machine)
    values = {**schema.defaults(), "target_frame_ms": 160.0}
    run(budget, machine, values, 3, move=False)
    run(budget, machine, values, 10, move=True)
    values["target_frame_ms"] = 100.0
    lowered = [(level.render_scale, level.divisor) for level, _ in run(budget, machine, values, 30, move=True)[5:]]
    assert lowered.count(("quarter", 4)) >= 0.9 * len(lowered)
    values["target_frame_ms"] = 160.0
    raised = [(level.render_scale, level.divisor) for level, _ in run(budget, machine, values, 60, move=True)[2:]]
    assert raised.count(("quarter", 2)) >= 0.9 * len(raised), raised
