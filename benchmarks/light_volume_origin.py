"""The light volume's centre moved in steps of one central texel (as before) against steps of
``ORIGIN_STEP_TEXELS`` (playground/render/light_volume.py), in one process, interleaved: a frame of the
default preset at 640x360 while the camera orbits (the window's drag: a quarter of a degree a frame), and
the still frame's PSNR between the two (the camera off the volume's centre by up to a step).

    python3 benchmarks/light_volume_origin.py [--rounds N]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from playground import presets
from playground.bench.ladder import psnr, rmse
from playground.probe import context
from playground.render import light_volume
from playground.render.renderer import Renderer
from playground.window.camera import orbit_vector

SIZE = (640, 360)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=12)
    args = parser.parse_args()
    ctx = context()
    values = presets.values_for(None)
    steps = {"one texel": 1, f"{light_volume.ORIGIN_STEP_TEXELS} texels": light_volume.ORIGIN_STEP_TEXELS}
    renderers = {name: Renderer(ctx) for name in steps}
    pos, target = (np.array(values[k], dtype=np.float64) for k in ("camera_position", "camera_target"))

    def posed(i: int) -> dict:
        moved = target + orbit_vector(pos - target, 0.25 * i, 0.0)
        return {**values, "camera_position": tuple(float(c) for c in moved)}

    stills = {}
    for name, step in steps.items():
        light_volume.ORIGIN_STEP_TEXELS = step
        renderers[name].render_converged(values, SIZE)
        stills[name] = renderers[name].read()
    times = {name: [] for name in steps}
    for i in range(1, args.rounds + 1):
        for name, step in steps.items():
            light_volume.ORIGIN_STEP_TEXELS = step
            ctx.finish()
            start = time.perf_counter()
            renderers[name].render(posed(i), SIZE, frame=i)
            ctx.finish()
            times[name].append(time.perf_counter() - start)
    for name in steps:
        t = times[name]
        print(f"{name:>10}: moving frame {statistics.median(t) * 1e3:6.1f} ms median, {max(t) * 1e3:6.1f} slowest "
              f"({args.rounds} rounds)")
    a, b = stills.values()
    print(f"still frame, one texel against {light_volume.ORIGIN_STEP_TEXELS}: {psnr(rmse(a, b)):.1f} dB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
