"""The default light against the path-traced truth on every shipped preset: ``playground compare`` per
preset, gathered into ``benchmarks/results/truth.json`` (the README's table of the ground truth).

    python3 benchmarks/truth_table.py [--size 160x90] [--spp 16] [--out benchmarks/results/truth.json]

Each preset's compare runs in a process of its own with the truth cache in a fresh folder, so that
every truth is traced by this code; the machine, the commit and the command go into the file.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TERMS = ("single", "sun", "ambient", "final")


def machine() -> dict:
    import moderngl

    from playground.probe import context

    info = context().info
    cores = len(__import__("os").sched_getaffinity(0))
    mem = Path("/proc/meminfo").read_text().split()[1] if Path("/proc/meminfo").exists() else "0"
    return {"processor": f"{platform.machine()}, {cores} cores, no GPU" if "llvmpipe" in info["GL_RENDERER"]
            else f"{platform.machine()}, {cores} cores", "renderer": info["GL_RENDERER"],
            "memory": f"{int(mem) // 2**20} GiB", "moderngl": moderngl.__version__}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", default="160x90")
    parser.add_argument("--spp", default="16")
    parser.add_argument("--preset", action="append", help="only these presets (default: every shipped one)")
    parser.add_argument("--set", action="append", nargs="+", metavar="NAME=VALUE", help="passed to every compare")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "truth.json"))
    args = parser.parse_args()
    presets = args.preset or sorted(p.stem for p in (ROOT / "presets").glob("*.toml"))
    extra = [a for group in (args.set or []) for a in ["--set", *group]]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in presets:
            out = Path(tmp) / f"{name}.json"
            start = time.perf_counter()
            cmd = [sys.executable, "-m", "playground", "compare", "--preset", name, "--size", args.size,
                   "--spp", args.spp, "--json", str(out), "--truth-cache", str(Path(tmp) / "truth"),
                   "--out-dir", str(Path(tmp) / "pictures" / name), *extra]
            done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            if done.returncode != 0:
                print(done.stdout + done.stderr, file=sys.stderr)
                return done.returncode
            seconds = time.perf_counter() - start
            table = {r["term"]: {"rmse": round(100 * r["rmse"], 1), "bias": round(100 * r["bias"], 1),
                                 "worst_block": round(100 * r["worst_block"], 1), "noise": round(100 * r["noise"], 1),
                                 "pixel_noise": round(100 * r["pixel_noise"], 1)}
                     for r in json.loads(out.read_text())}
            rows.append({"preset": name, "spp": int(args.spp), **{t: table[t] for t in TERMS}, "seconds": round(seconds)})
            print(f"{name}: final {table['final']['rmse']} % ({seconds:.0f} s)", file=sys.stderr)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    load = Path("/proc/loadavg").read_text().split()[0] if Path("/proc/loadavg").exists() else "?"
    result = {
        "what": f"Relative RMSE and bias of {args.size} block means of luminance against the truth at {args.spp} spp, "
                "the real-time side marched to convergence (playground compare); noise: the truth's own, over the blocks "
                "and per pixel over the pixels with cloud.",
        "command": " ".join(["python3 benchmarks/truth_table.py", *sys.argv[1:]]),
        "machine": machine(), "load_average": load, "commit": commit, "date": time.strftime("%Y-%m-%d"),
        "terms": list(TERMS), "presets": rows,
    }
    Path(args.out).write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
