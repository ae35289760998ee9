"""The ``playground`` command line.

``playground``               the live window where there is a display; a headless render where there is none
``playground run``           the live window (GLFW + Dear ImGui)
``playground render``        one frame, headless, to a PNG; with ``--frames``, an animation
                             (numbered PNGs, PNGs on standard output, or a video: playground/render/sequence.py)
``playground tour``          the guided tour of the technique in the window; ``--render DIR`` writes its pictures,
                             ``--notebook FILE`` writes it as a Jupyter notebook
``playground bench``         the optimisation ladder, timed
``playground motion``        the picture in motion along scripted camera and sun paths, against each pose's
                             converged image (playground/bench/motion.py)
``playground figures``       the talk's figures as PNG (the optional extra ``figures``)
``playground compare``       the real-time image against the path-traced truth, term by term
``playground fit``           the octaves' a, b, c fitted to the truth; writes a preset
``playground truth-set``     the truth of scenes drawn from a distribution, on a Dask cluster (playground/truth/truth_set.py)
``playground train-ms``      the table of ms_model = table fitted to a truth set (playground/truth/train_ms.py)
``playground presets``       the presets, one line each
``playground params``        every parameter of the schema
``playground shader --expand FILE``  the source the driver compiles for a shader: includes, params.glsl, defines

Bad input is refused with one line naming the key, value or file, and exit code 2.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
import traceback
from pathlib import Path

from . import presets, schema
from .errors import PlaygroundError
from .files import remove_stale_temporaries
from .options import DEFAULT_SIZE, SPP_RANGE, TIME_RANGE, TIMEOUT_RANGE, parse_count, parse_seconds as _seconds, parse_size as _size, values_from_args
from .render.still import render_radiance, render_still
from .files import save_npy

def _add_truth_cache(p: argparse.ArgumentParser) -> None:
    """--truth-cache, of every command that traces the truth (compare.truth_cache_dir reads it)."""
    p.add_argument("--truth-cache", default="out/truth", metavar="DIR",
                   help="folder where the truth of each view is kept as .npz and read back (default out/truth; "
                        "'' traces every time)")


def _add_scene_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--preset", metavar="NAME|FILE", help=f"a preset name from presets/ or a .toml file (default: {presets.DEFAULT_PRESET})")
    p.add_argument("--set", action="append", nargs="+", metavar="NAME=VALUE", help="override parameters ('playground params' lists them)")
    p.add_argument("--backend", default="egl", help="headless OpenGL backend: egl (default) or osmesa")


def build_parser() -> argparse.ArgumentParser:
    from .teach.figures import DEFAULT_BENCH, DEFAULT_OUT, NAMES

    parser = argparse.ArgumentParser(prog="playground", description="Real-time volumetric cloud shaders: render, tweak and test.")
    sub = parser.add_subparsers(dest="command")

    run = sub.add_parser("run", help="open the live window with sliders for every term")
    run.add_argument("--preset", metavar="NAME|FILE")
    run.add_argument("--size", default="1280x720", help="window size WxH (default 1280x720)")

    render = sub.add_parser("render", help="render one frame headless to a PNG, or an animation (--frames)")
    _add_scene_options(render)
    render.add_argument("--size", default="x".join(map(str, DEFAULT_SIZE)), help="output size WxH (default 640x360)")
    render.add_argument("--time", default="0", help="seconds of time: the wind's drift and the clock (time_of_day + time * time_speed) that the "
                             "simulated weather and the sun follow, 0 to 1e6 seconds (default 0)")
    render.add_argument("--timeout", metavar="SECONDS",
                        help="stop with exit code 2 if the render takes longer than this, 0.1 to 1e6 seconds "
                             "(default: no limit)")
    render.add_argument("--view", help=f"the final image or one term alone: {', '.join(schema.VIEWS)}")
    render.add_argument("--out", help="output PNG, or .npy for the linear radiance as HxWx3 float32 (default "
                                      "out/render.png; folders are created); with --frames, "
                                      "numbered PNGs (DIR/frame_%%04d.png, the default out/frames/frame_%%04d.png), "
                                      "- for PNGs on standard output, or a video (.mp4, .webm, .gif)")
    render.add_argument("--frames", metavar="START:STOP[:STEP]",
                        help="render frames START to STOP-1 (as Python's range) of the wind's animation, "
                             "frame i at --time + i / --fps")
    render.add_argument("--fps", default="30", help="frames per second of the animation (default 30)")
    render.add_argument("--resume", action="store_true",
                        help="with --frames into numbered PNGs: keep the frames a killed run already wrote (each "
                             "file is whole: written atomically) and render the rest")
    render.add_argument("--animate", action="append", metavar="NAME=FROM:TO",
                        help="move a number or vector parameter linearly over the frames (repeatable; "
                             "a vector's ends as x,y,z)")
    render.add_argument("--truth", action="store_true", help="the path-traced truth (render_mode=path-traced)")
    render.add_argument("--spp", default="64", help="path-traced samples per pixel, 1 to 100000 (default 64)")

    tour = sub.add_parser("tour", help="the guided tour of the technique: one chapter per term, Page Down for the next")
    tour.add_argument("path", nargs="?", metavar="FOLDER", help="a folder of chapter .toml files (default: tours/technique)")
    tour.add_argument("--render", metavar="DIR", help="write each chapter's picture headless to DIR/NN-slug.png and exit")
    tour.add_argument("--notebook", metavar="FILE", help="write the tour as a Jupyter notebook (.ipynb): a markdown "
                      "cell and a code cell with its scene and sliders a chapter (playground.notebook), and exit")
    tour.add_argument("--size", help="window size (default 1280x720), or with --render or --notebook the picture size "
                      "(default 640x360)")
    tour.add_argument("--backend", default="egl", help="headless OpenGL backend for --render: egl (default) or osmesa")

    bench = sub.add_parser("bench", help="time each rung of the optimisation ladder")
    _add_scene_options(bench)
    bench.add_argument("--size", default="640x360", help="render size WxH (default 640x360)")
    bench.add_argument("--json", metavar="FILE", default=str(DEFAULT_BENCH),
                       help=f"write the table as JSON (default {DEFAULT_BENCH}, which 'playground figures' reads)")
    bench.add_argument("--out-dir", default="out/bench", help="folder for each rung's image (default out/bench)")
    bench.add_argument("--frames", type=int, default=5, help="timed frames per rung after warm-up (default 5)")
    bench.add_argument("--rungs", metavar="NAME,...", help="only these rungs, and the reference they are measured "
                       "against (default: every rung); each still holds every optimisation before it")
    bench.add_argument("--truth-spp", default="64", metavar="N",
                       help="samples per pixel of the path-traced truth each rung is measured against, traced at a "
                            "quarter of each side (default 64; 0: no truth column)")
    _add_truth_cache(bench)
    bench.add_argument("--resume", action="store_true", help="go on from what a killed run of the same bench left in "
                       "--out-dir (its timed rounds and converged images, in bench.log.jsonl and resume/)")

    motion = sub.add_parser("motion", help="the picture in motion along a scripted path, frame by frame against "
                            "the converged image of each pose")
    _add_scene_options(motion)
    motion.add_argument("--path", default="all", metavar="NAME[,NAME...]",
                        help="orbit, fly-through, sun-sweep, fast-pan, or all (default all)")
    motion.add_argument("--size", default="1280x720", help="render size WxH (default 1280x720)")
    motion.add_argument("--fps", default="30", help="the simulated frame rate (default 30)")
    motion.add_argument("--every", default="1", metavar="K", help="compare every K-th moving frame (default 1)")
    motion.add_argument("--no-budget", action="store_true",
                        help="every frame at the values' own level, as a GPU renders it (default: the window's budget)")
    motion.add_argument("--json", metavar="FILE", help="write each path's figures and its frames as JSON")

    figures = sub.add_parser("figures", help="draw the talk's figures from the project's own code, as PNG")
    figures.add_argument("--out", default=str(DEFAULT_OUT), metavar="DIR", help=f"folder for NAME.png (default {DEFAULT_OUT})")
    figures.add_argument("--only", action="append", metavar="NAME",
                         help=f"make only this figure (repeatable): {', '.join(NAMES)}")
    figures.add_argument("--bench", default=str(DEFAULT_BENCH), metavar="FILE",
                         help=f"the 'playground bench --json' file the ladder figure reads (default {DEFAULT_BENCH}; "
                              "without it, the ladder is skipped)")
    figures.add_argument("--quick", action="store_true", help="small noise and one droplet size: seconds, not a minute")

    compare = sub.add_parser("compare", help="the real-time image against the path-traced truth, term by term")
    _add_scene_options(compare)
    compare.add_argument("--size", default="160x90", help="render size WxH (default 160x90)")
    compare.add_argument("--spp", default="16", help="the truth's samples per pixel, 1 to 100000 (default 16)")
    compare.add_argument("--block", default="16", help="pixels per side of the blocks whose mean luminance is "
                                                       "compared, 1 to 256 (default 16; 8 at 80x45 keeps 50 blocks)")
    compare.add_argument("--march", default="converged", choices=("converged", "as-set"),
                         help="the real-time side's march: converged (default: every step step_size, 32 light steps, "
                              "nothing skipped) or as-set (the preset's own, its discretisation included)")
    compare.add_argument("--json", metavar="FILE", help="write the rows (term, rmse, bias, worst_block, noise) as JSON")
    _add_truth_cache(compare)
    compare.add_argument("--out-dir", default="out/compare", help="folder for the side-by-side and difference PNGs "
                                                                  "(default out/compare)")

    fit = sub.add_parser("fit", help="fit the multiple-scattering octaves (ms_a, ms_b, ms_c, and the model's depth) to the path-traced truth")
    fit.add_argument("--preset", action="append", metavar="NAME|FILE",
                     help=f"a view to fit over (repeatable; default: {presets.DEFAULT_PRESET})")
    fit.add_argument("--set", action="append", nargs="+", metavar="NAME=VALUE", help="override parameters of every view")
    fit.add_argument("--backend", default="egl", help="headless OpenGL backend: egl (default) or osmesa")
    fit.add_argument("--size", default="80x45", help="render size WxH (default 80x45)")
    fit.add_argument("--spp", default="512", help="the truth's samples per pixel (default 512)")
    fit.add_argument("--block", default="8", help="pixels per side of the compared blocks (default 8)")
    fit.add_argument("--trials", default="60", help="most real-time trials of the search (default 60)")
    _add_truth_cache(fit)
    fit.add_argument("--out", default="presets/fitted.toml", metavar="FILE",
                     help="the preset written: the first view's with the fitted values (default presets/fitted.toml)")
    fit.add_argument("--log", metavar="FILE", help="the trials, one JSON line each as they are made (default "
                     "out/fit/<the --out file's stem>.trials.jsonl)")
    fit.add_argument("--resume", action="store_true", help="go on from the trials of a killed run of the same fit in "
                     "--log: they are read back, not run again, and the result is the uninterrupted run's")

    from .truth.truth_set import DEFAULT_SIZE as DEFAULT_TRUTH_SET_SIZE, DEFAULT_SPP as DEFAULT_TRUTH_SET_SPP

    tset = sub.add_parser("truth-set", help="trace the truth of scenes drawn from a distribution, on a Dask cluster")
    tset.add_argument("--scenes", required=True, metavar="N", help="how many scenes to draw")
    tset.add_argument("--seed", default="0", metavar="S", help="the set's seed (default 0)")
    tset.add_argument("--out", required=True, metavar="DIR", help="the set's folder: manifest.json and truth/")
    tset.add_argument("--size", default=DEFAULT_TRUTH_SET_SIZE, help=f"render size WxH (default {DEFAULT_TRUTH_SET_SIZE})")
    tset.add_argument("--spp", default=DEFAULT_TRUTH_SET_SPP, help=f"the truth's samples per pixel (default {DEFAULT_TRUTH_SET_SPP})")
    tset.add_argument("--workers", metavar="N", help="worker processes of the local cluster (default: one a core)")
    tset.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler (tcp://HOST:8786) instead of a local cluster")
    tset.add_argument("--serial", action="store_true", help="trace in this process, without Dask")
    tset.add_argument("--backend", default="egl", help="headless OpenGL backend: egl (default) or osmesa")

    train = sub.add_parser("train-ms", help="fit the table of ms_model = table to a truth set's training scenes")
    train.add_argument("--set", required=True, metavar="DIR", help="the truth set's folder (playground truth-set --out)")
    train.add_argument("--out", metavar="FILE", help="the table written (the model's own: glsl/lighting/ms_table.json)")
    train.add_argument("--judge", action="store_true", help="fit nothing: render the shader library's own table on "
                       "every scene of the set and give its errors")
    train.add_argument("--json", metavar="FILE", help="also write the figures, scene by scene")
    train.add_argument("--backend", default="egl", help="headless OpenGL backend: egl (default) or osmesa")

    sub.add_parser("presets", help="list the presets")
    params = sub.add_parser("params", help="list every parameter")
    params.add_argument("--markdown", action="store_true", help="as a Markdown table")

    shader = sub.add_parser("shader", help="inspect a shader")
    shader.add_argument("--expand", metavar="FILE", required=True,
                        help="print the source the driver compiles for FILE (render/clouds.frag or glsl/render/clouds.frag): "
                             "its includes, params.glsl and its pass's defines")
    shader.add_argument("--pass", dest="pass_name", metavar="NAME",
                        help="the pass whose defines to take (default: the pass that compiles FILE)")
    shader.add_argument("--preset", metavar="NAME|FILE", help="take the defines from this preset")
    return parser


def cmd_render(args) -> int:
    from .gpu.context import headless_context
    from .render.renderer import Renderer
    from .files import save_png
    from .render.path_tracer import traces

    from .render.sequence import needs_frames, render_sequence

    if args.frames is not None:
        return render_sequence(args)
    refusal = needs_frames(args)
    if refusal:
        raise PlaygroundError(refusal)
    values = values_from_args(args)
    if args.truth:
        values = schema.override(values, {"render_mode": "path-traced"}, "--truth")
    size, time = _size(args.size), _seconds("--time", args.time, TIME_RANGE)
    spp = parse_count("--spp", args.spp, SPP_RANGE)
    out = Path(args.out or "out/render.png")
    if out.suffix.lower() not in (".png", ".npy"):
        raise PlaygroundError(f"--out {out}: the output must be a .png or .npy file")
    layer = presets.paint_layer(args.preset, values["weather_size"])
    with headless_context(args.backend) as ctx:
        renderer = Renderer(ctx)
        renderer.set_paint(layer)
        if out.suffix.lower() == ".npy":
            path = save_npy(render_radiance(renderer, values, size, time=time, spp=spp), out)
        else:
            render_still(renderer, values, size, time=time, spp=spp)  # a still view's whole temporal window
            path = save_png(renderer.read(), out)
        renderer.release()
    print(f"wrote {path} ({size[0]}x{size[1]}, view {values['view']}, {values['render_mode']}"
          + (f", {spp} spp)" if traces(values) else ")"))
    return 0


def cmd_presets(args) -> int:
    for path in presets.available():
        p = presets.read(path)
        print(f"{p.name:<22} {p.description}")
    return 0


def cmd_params(args) -> int:
    sys.stdout.write(schema.table(markdown=args.markdown))
    return 0


def cmd_shader(args) -> int:
    from .render.sources import driver_source

    values = presets.values_for(args.preset)
    expanded, p = driver_source(args.expand, values, args.pass_name)
    sys.stdout.write(expanded.text)
    if p is None and args.pass_name is None:
        print(f"playground: {args.expand} is a stage of no pass of the frame: expanded with no defines",
              file=sys.stderr)
    return 0


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) or sys.platform in ("darwin", "win32")


def cmd_run(args) -> int:
    if not has_display():
        raise PlaygroundError("no display to open a window on (DISPLAY is not set); use 'playground render' to render headless to a PNG")
    from .window.app import run_window

    return run_window(preset=args.preset, size=_size(args.size))


def cmd_tour(args) -> int:
    from .teach import tour

    chapters = tour.load(args.path or tour.DEFAULT_TOUR)  # every chapter checked before a window or a file
    if args.render and args.notebook:
        raise PlaygroundError("--render and --notebook: choose one")
    if args.notebook:
        from .teach.tour_notebook import write_notebook

        if Path(args.notebook).suffix.lower() != ".ipynb":
            raise PlaygroundError(f"--notebook {args.notebook}: the notebook must be an .ipynb file")
        path = write_notebook(chapters, args.notebook, _size(args.size or "x".join(map(str, DEFAULT_SIZE))))
        print(f"wrote {path} ({len(chapters)} chapters)")
        return 0
    if args.render:
        size = _size(args.size or "x".join(map(str, DEFAULT_SIZE)))
        for path in tour.render_chapters(chapters, args.render, size, args.backend):
            print(f"wrote {path}")
        return 0
    if not has_display():
        raise PlaygroundError("no display to open the tour's window on (DISPLAY is not set); "
                              "'playground tour --render DIR' writes its pictures headless")
    from .window.app import run_window

    return run_window(size=_size(args.size or "1280x720"), tour=chapters)


def cmd_compare(args) -> int:
    from .truth.compare import run_compare

    return run_compare(args)


def cmd_fit(args) -> int:
    from .truth.fit import run_fit

    return run_fit(args)


def cmd_truth_set(args) -> int:
    from .truth.truth_set import run_truth_set

    return run_truth_set(args)


def cmd_train_ms(args) -> int:
    from .truth.train_ms import run_train_ms

    return run_train_ms(args)


def cmd_bench(args) -> int:
    from .bench.ladder import run_bench

    return run_bench(args)


def cmd_motion(args) -> int:
    from .bench.motion import run_motion_command

    return run_motion_command(args)


def cmd_figures(args) -> int:
    from .teach import figures

    figures.require_libraries()
    opts = figures.options(bench=Path(args.bench), quick=args.quick)
    out = Path(args.out)
    for figure in figures.selected(args.only, opts, lambda line: print(f"playground: {line}", file=sys.stderr)):
        path, _ = figures.write(figure, opts, out)
        print(f"wrote {path} ({figure.caption})")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    remove_stale_temporaries(presets.PRESETS_ROOT)  # left by a save that was killed before its rename
    if getattr(args, "timeout", None) is not None:
        return _watched(parser, args)
    return _dispatch(parser, args)


def _dispatch(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    try:
        if args.command is None:
            if has_display():
                return cmd_run(parser.parse_args(["run"]))
            args = parser.parse_args(["render", "--out", "out/playground.png"])
            print("playground: no display, so rendering headless instead (see 'playground render --help')", file=sys.stderr)
            return cmd_render(args)
        return globals()[f"cmd_{args.command.replace('-', '_')}"](args)
    except PlaygroundError as exc:
        return _refuse(exc)
    except BrokenPipeError:
        return 0


def _refuse(exc: PlaygroundError) -> int:
    print(f"playground: {exc}", file=sys.stderr)
    return exc.exit_code


def _watched(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    """``render --timeout SECONDS``: the render runs in a forked child that this process
    kills, with one line and exit code 2, once SECONDS have passed.

    A watchdog thread cannot do it: moderngl holds the GIL inside a GL call, so a
    ``threading.Timer`` fired only when a 7.6 s ``glReadPixels`` had returned. The
    fork happens before any GL context exists, and the child never returns into the caller.
    """
    try:
        seconds = _seconds("--timeout", args.timeout, TIMEOUT_RANGE)
        if not hasattr(os, "fork"):
            raise PlaygroundError(f"--timeout {args.timeout}: needs os.fork, which this platform lacks")
    except PlaygroundError as exc:
        return _refuse(exc)
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            code = _dispatch(parser, args)
        except BaseException:
            traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return os.waitstatus_to_exitcode(status)
        time.sleep(0.01)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    return _refuse(PlaygroundError(f"--timeout {args.timeout}: the render took longer than {args.timeout} s "
                                   "(a shader with a very long loop?)"))
