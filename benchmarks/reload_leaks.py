"""What a long session of hot reloads leaves behind: GL objects, per-program state and memory.

    python3 benchmarks/reload_leaks.py [--reloads 1000] [--alternating 200]

On a copy of glsl/, saves ``common/tone_mapping.glsl`` (included by the present pass)
``--warmup`` times, then ``--reloads`` times with a valid edit, then ``--alternating``
times alternately valid and broken, rebuilding and rendering a small frame after each save, as the window's
hot reload does. Prints the live GL objects (by kind), the renderer's per-program
states and the process's resident memory before, after the valid reloads and at the
end.
"""

from __future__ import annotations

import argparse
import resource
import shutil
import tempfile
from pathlib import Path

from playground import GLSL_ROOT
from playground import schema
from playground.gpu.context import live_objects
from playground.render.renderer import Renderer
from playground.probe import context

SMALL = {"base_noise_size": 32, "detail_noise_size": 16, "weather_size": 64}


def rss_mb() -> float:
    """The resident set size now, from /proc (Linux), in MiB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def report(label: str, renderer: Renderer) -> dict:
    row = {**live_objects(renderer.ctx), "states": len(renderer._states), "programs": len(renderer.programs.programs),
           "rss_mb": round(rss_mb(), 1)}
    print(f"{label:<28}" + "  ".join(f"{k} {v}" for k, v in row.items()), flush=True)
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reloads", type=int, default=1000)
    parser.add_argument("--alternating", type=int, default=200)
    parser.add_argument("--warmup", type=int, default=200,
                        help="valid reloads before the first figures, so that the allocators' and the "
                             "driver's one-time growth is not counted (default 200)")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="playground-leaks-"))
    try:
        root = tmp / "glsl"
        shutil.copytree(GLSL_ROOT, root)
        tone = root / "common/tone_mapping.glsl"
        original = tone.read_text()
        renderer = Renderer(context(), glsl_root=root)
        values = schema.override(schema.defaults(), SMALL, "reload_leaks")
        def reload(text: str) -> None:
            tone.write_text(text)
            renderer.programs.refresh()
            renderer.render(values, (16, 16))

        renderer.render(values, (16, 16))
        report("first frame", renderer)
        for i in range(args.warmup):
            reload(original + f"\n// warm-up {i}\n")
        report(f"after {args.warmup} warm-up reloads", renderer)
        for i in range(args.reloads):
            reload(original + f"\n// edit {i}\n")
        report(f"after {args.reloads} reloads", renderer)
        for i in range(args.alternating):
            reload(original + ("this is not glsl;\n" if i % 2 else f"\n// edit {-i}\n"))
        report(f"after {args.alternating} alternating", renderer)
        renderer.release()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
