"""Hot reload, timed: from a shader file's save to the first window frame that shows it.

    xvfb-run -s "-screen 0 1280x1024x24" python3 benchmarks/hot_reload.py [--size 256x160]

Prints one JSON object: the delays from each save to the first frame that shows it, and the clouds
shader's bare compile.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from playground import GLSL_ROOT
from playground.errors import PlaygroundError
from playground.options import parse_size
from playground.window.app import App


def measure_reload(size: tuple[int, int] = (256, 160), repeats: int = 6) -> dict[str, Any]:
    """Time hot reload on this machine: file write to the first frame drawn with the new shader.

    Works on a temporary copy of glsl/ (the passes are pointed at it). An
    "editor" thread saves ``lighting/sun.glsl`` (included by the clouds pass,
    the costly shader) at a random moment of a frame, making the sun 4x
    brighter or back, with a constant no compiler has seen before, while the
    window steps as it does live; the delay ends when the frame showing the
    edit has been drawn. Also times the clouds shader's bare compile on a new
    source: compile and link, plus the extra time of its first draw (where
    llvmpipe and some drivers compile for real).
    """
    import random
    import shutil
    import tempfile
    import threading


    # Mesa keeps compiled shaders on disk across runs: a rerun would time cache hits, not compiles.
    os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
    tmp = Path(tempfile.mkdtemp(prefix="playground-reload-"))
    edit = "u_sunColor * u_sunIntensity"
    try:
        root = tmp / "glsl"
        shutil.copytree(GLSL_ROOT, root)
        sun = root / "lighting/sun.glsl"
        original = sun.read_text()
        if edit not in original:
            raise PlaygroundError(f"{sun}: sunRadiance() changed; measure_reload edits {edit!r}")
        unique = iter(range(1, 1_000_000))

        def version(bright: bool) -> str:  # a new constant each time, so that no shader cache helps
            return original.replace(edit, f"{edit} * {(4.0 if bright else 1.0) + next(unique) * 1e-6:.6f}")

        with App(size=size, glsl_root=root, playing=False, vsync=False) as app:
            app.capture = True
            frame_s = []
            for _ in range(4):
                t = time.perf_counter()
                app.step()
                frame_s.append(time.perf_counter() - t)
            frame = float(np.median(frame_s[1:]))
            delays: list[float] = []
            for i in range(repeats):
                before = app.read_scene().astype(np.float64).mean()
                written: list[float] = []
                text = version(i % 2 == 0)

                def save() -> None:
                    time.sleep(random.uniform(0.0, frame))
                    written.append(time.perf_counter())
                    sun.write_text(text)

                editor = threading.Thread(target=save)
                editor.start()
                while True:
                    app.step()
                    # The first frame drawn with the rebuilt program, checked by what it shows.
                    rebuilt = [r for r in app.reload_log if written and r["built"] > written[0] and "drawn" in r]
                    if rebuilt:
                        change = app.last_scene.astype(np.float64).mean() - before
                        if (change > 5.0) if i % 2 == 0 else (change < -5.0):
                            delays.append(rebuilt[0]["drawn"] - written[0])
                            break
                    if written and time.perf_counter() - written[0] > 30:
                        raise PlaygroundError("the edit never showed")
                editor.join()
                for _ in range(2):  # let the temporal window settle before the next edit
                    app.step()

            # The bare compile of the clouds shader, on a source no cache has seen: compile and link
            # now, then what its first frame takes beyond a steady one (the driver's deferred compile).
            sun.write_text(version(False))
            t = time.perf_counter()
            assert app.renderer.programs.refresh()
            link_s = time.perf_counter() - t
            t = time.perf_counter()
            app.step()
            first_draw_s = time.perf_counter() - t - frame
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return {"size": f"{size[0]}x{size[1]}", "frame_s": round(frame, 4),
            "reload_s_median": round(float(np.median(delays)), 4), "reload_s_max": round(float(np.max(delays)), 4),
            "reload_s": [round(d, 3) for d in delays],
            "clouds_compile_link_s": round(link_s, 4), "clouds_first_draw_extra_s": round(first_draw_s, 4),
            "clouds_compile_total_s": round(link_s + first_draw_s, 4)}


if __name__ == "__main__":
    import argparse
    import json

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", default="256x160", help="window size WxH (default 256x160)")
    parser.add_argument("--repeats", type=int, default=6, help="edits timed (default 6)")
    args = parser.parse_args()
    print(json.dumps(measure_reload(parse_size(args.size), args.repeats), indent=2))
