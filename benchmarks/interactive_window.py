"""The live window while the camera moves and after it stops, with the frame budget off and on.

    xvfb-run -s "-screen 0 1280x1024x24" python3 benchmarks/interactive_window.py [--size 1280x720]
        [--preset NAME|FILE ...]

Opens the window (no vsync, animation paused) on the default preset and turns the
camera by ``--degrees`` per frame, as a drag does: first ``--off-frames`` frames
with the frame budget off (every frame at full quality, what the window did
before :mod:`playground.window.budget`), then ``--seconds`` with it on, its first
``--warmup`` seconds left out (the first frame of each level compiles its
programs). Then it stops moving and steps until the panel says "full quality"
(the values' own render scale, the temporal window full), and then ``--still-frames``
more steps of the converged view (shown, not rendered again), and ``--seconds`` with
the wind playing and the camera still (the budget counts that as motion). Both runs
share the process, so that other work on the machine slows them alike; ``--rounds``
repeats the set. Prints one JSON object: frames per second moving with the budget off
and on, the levels it used, the seconds from the last move to full quality, frames per
second still and playing, and for each the slowest tenth and the share of frames over
33 ms.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import Counter

from playground.options import parse_size


def move(app) -> float:
    """One frame with the camera turned: the frame's wall time [s]."""
    start = time.perf_counter()
    app.camera.orbit(ARGS.degrees, 0.0)
    app.step()
    app.ctx.finish()
    return time.perf_counter() - start


def moving(app, seconds: float, warmup: float) -> tuple[list[float], Counter]:
    """Frame times and levels while moving for ``seconds``, the first ``warmup`` seconds left out."""
    times, used = [], Counter()
    begin = time.perf_counter()
    while time.perf_counter() - begin < seconds:
        dt = move(app)
        if time.perf_counter() - begin > warmup:
            times.append(dt)
            used[app.budget.level.label()] += 1
    return times, used


def settle(app, limit_s: float = 30.0) -> float:
    """Seconds from the last move until a frame at full quality has been shown."""
    stopped = time.perf_counter()
    while time.perf_counter() - stopped < limit_s:
        app.step()
        app.ctx.finish()
        if app.budget.mode == "full quality":
            return time.perf_counter() - stopped
    return float("inf")


def stepped(app, frames: int) -> list[float]:
    """The wall times [s] of ``frames`` steps of the window as it is."""
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        app.step()
        app.ctx.finish()
        times.append(time.perf_counter() - start)
    return times


def playing(app, seconds: float, warmup: float) -> list[float]:
    """Frame times while the wind plays for ``seconds``, the first ``warmup`` left out."""
    app.playing = True
    times = []
    begin = time.perf_counter()
    while time.perf_counter() - begin < seconds:
        dt = stepped(app, 1)[0]
        if time.perf_counter() - begin > warmup:
            times.append(dt)
    app.playing = False
    return times


def rates(times: list[float]) -> dict:
    """Frames a second at the median and at the slowest tenth, and the share of frames over 33 ms."""
    return {"fps": round(1.0 / statistics.median(times), 2),
            "slowest_tenth_fps": round(1.0 / sorted(times)[int(0.9 * (len(times) - 1))], 2),
            "over_33ms": round(sum(t > 0.033 for t in times) / len(times), 3)}


def measured_round(app) -> dict:
    """One round of the measures above on an open window."""
    app.budget.enabled = False
    off = [move(app) for _ in range(ARGS.off_frames)]
    app.budget.enabled = True
    on, used = moving(app, ARGS.seconds, ARGS.warmup)
    return {
        "off_fps": round(1.0 / statistics.median(off), 2),
        "on_fps": round(1.0 / statistics.median(on), 2),
        "on_fps_slowest_decile": round(1.0 / sorted(on)[int(0.9 * (len(on) - 1))], 2),
        "on_frames": len(on),
        "levels": dict(used),
        "seconds_to_full_quality": round(settle(app), 2),
        "on_over_33ms": rates(on)["over_33ms"],
        "still": rates(stepped(app, ARGS.still_frames)),
        "playing": rates(playing(app, ARGS.seconds, ARGS.warmup)),
    }


def main() -> None:
    from playground.window.app import App

    presets = ARGS.preset or [None]
    if len(presets) == 1:  # one window for every round
        with App(preset=presets[0], size=ARGS.size, playing=False, vsync=False) as app:
            for _ in range(3):  # the programs of the full-quality frame
                app.step()
            rounds = [measured_round(app) for _ in range(ARGS.rounds)]
    else:  # each round opens each preset's window in turn, so that the machine's drift falls on all alike
        rounds = []
        for _ in range(ARGS.rounds):
            for preset in presets:
                with App(preset=preset, size=ARGS.size, playing=False, vsync=False) as app:
                    for _ in range(3):
                        app.step()
                    rounds.append({"preset": str(preset), **measured_round(app)})
    print(json.dumps({"size": "x".join(map(str, ARGS.size)), "degrees_per_frame": ARGS.degrees,
                      "target_frame_ms": app.values["target_frame_ms"], "rounds": rounds}, indent=2))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=parse_size, default=(1280, 720))
    parser.add_argument("--degrees", type=float, default=0.5, help="camera turn per frame (default 0.5)")
    parser.add_argument("--off-frames", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=12.0)
    parser.add_argument("--warmup", type=float, default=4.0)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--still-frames", type=int, default=60)
    parser.add_argument("--preset", action="append", help="a preset (name or .toml) to open instead of the default; "
                        "given more than once, each round measures each in turn")
    ARGS = parser.parse_args()
    main()
