"""``python -m playground.window``: the window; ``--screenshot FILE`` saves one frame of it and exits (how
the README's picture of the window is made)."""

from __future__ import annotations

import argparse
import sys

from ..errors import PlaygroundError
from ..options import parse_size
from .app import App, run_window


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m playground.window", description=__doc__)
    parser.add_argument("--preset", metavar="NAME|FILE")
    parser.add_argument("--size", default="1280x720", help="window size WxH (default 1280x720)")
    parser.add_argument("--screenshot", metavar="FILE.png", help="save a frame with the panel and exit")
    parser.add_argument("--no-panel", action="store_true", help="the screenshot without the panel")
    parser.add_argument("--frames", type=int, default=3, help="frames before the screenshot (default 3)")
    args = parser.parse_args(argv)
    try:
        size = parse_size(args.size)
        if not args.screenshot:
            return run_window(args.preset, size)
        with App(preset=args.preset, size=size, playing=False, vsync=False) as app:
            path = app.screenshot(args.screenshot, panel=not args.no_panel, frames=args.frames)
        print(f"wrote {path}")
        return 0
    except PlaygroundError as exc:
        print(f"playground: {exc}", file=sys.stderr)
        return exc.exit_code


if __name__ == "__main__":
    sys.exit(main())
