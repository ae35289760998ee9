"""The models of the higher orders side by side against the path-traced truth on every shipped preset:
``playground compare``'s rows for each ``ms_model`` (the preset's own and those named), one truth a preset,
traced by this code into a fresh folder. Writes ``benchmarks/results/ms_models.json``.

    python3 benchmarks/ms_models.py [--models wrenninge,table] [--size 160x90] [--spp 16] [--preset NAME ...]

"preset" is the preset's own model (Wrenninge's octaves, or cumulus-fitted's escape octaves).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from truth_table import machine  # noqa: E402


def main() -> int:
    from playground import presets, schema
    from playground.gpu.context import headless_context
    from playground.options import parse_size
    from playground.render.renderer import Renderer
    from playground.truth.compare import compare

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--models", default="table")
    parser.add_argument("--size", default="160x90")
    parser.add_argument("--spp", default="16")
    parser.add_argument("--preset", action="append")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "ms_models.json"))
    args = parser.parse_args()
    names = args.preset or sorted(p.stem for p in (ROOT / "presets").glob("*.toml"))
    size, spp = parse_size(args.size), int(args.spp)
    models = ["preset", *args.models.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp, headless_context("egl") as ctx:
        renderer = Renderer(ctx)
        for name in names:
            values = presets.values_for(name)
            for model in models:
                v = values if model == "preset" else schema.override(values, {"ms_model": model}, "--models")
                start = time.perf_counter()
                table, images = compare(renderer, v, size, spp, cache_dir=Path(tmp))
                rows += [{"preset": name, "model": model, "ms_model": v["ms_model"], **asdict(r),
                          "seconds": round(time.perf_counter() - start, 1)} for r in table]
                final = next(r for r in table if r.term == "final")
                print(f"{name:>18} {model:>9}: final {final.rmse:6.1%} (bias {final.bias:+.1%}), "
                      f"{time.perf_counter() - start:.0f} s", flush=True)
        renderer.release()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    out = {"command": "python3 benchmarks/ms_models.py " + " ".join(sys.argv[1:]), "commit": commit,
           "date": time.strftime("%Y-%m-%d"), "size": list(size), "spp": spp, "machine": machine(), "rows": rows}
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
