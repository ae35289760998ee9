"""Command-line values that the CLI, the bench and the window share: sizes, seconds, and the
parameter values from ``--preset``, ``--view`` and ``--set``. It imports none of them, so
that none sits above another."""

from __future__ import annotations

import argparse

from . import presets, schema
from .errors import PlaygroundError

DEFAULT_SIZE = (640, 360)


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise PlaygroundError(f"--size {text}: expected WIDTHxHEIGHT, e.g. 640x360") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise PlaygroundError(f"--size {text}: width and height must be 1 to 16384")
    return w, h


#: the range of --time and of --timeout, in seconds
TIME_RANGE = (0.0, 1e6)
TIMEOUT_RANGE = (0.1, 1e6)


def parse_bounded(flag: str, text: str, bounds: tuple[float, float], convert=float, unit: str = ""):
    """A number flag's value (``convert``: float or int); anything else, NaN, infinities and values
    outside ``bounds`` are refused in one line naming the flag."""
    what = f"a number of {unit}" if unit else ("an integer" if convert is int else "a number")
    try:
        value = convert(text)
    except ValueError:
        raise PlaygroundError(f"{flag} {schema.clip(text)}: expected {what}") from None
    lo, hi = bounds
    if not lo <= value <= hi:  # false for NaN too
        raise PlaygroundError(f"{flag} {schema.clip(text)}: expected {lo:g} to {hi:g}" + (f" {unit}" if unit else ""))
    return value


def parse_seconds(flag: str, text: str, bounds: tuple[float, float]) -> float:
    """A float flag's value in seconds."""
    return parse_bounded(flag, text, bounds, float, "seconds")


#: the range of --spp, path-traced samples per pixel
SPP_RANGE = (1, 100000)


def parse_count(flag: str, text: str, bounds: tuple[int, int]) -> int:
    """An integer flag's value."""
    return parse_bounded(flag, text, bounds, int)


def values_from_args(args: argparse.Namespace) -> dict:
    """Preset, then ``--view``, then every ``--set``, all checked against the schema."""
    values = presets.values_for(args.preset)
    if getattr(args, "view", None) is not None:
        values = schema.override(values, {"view": args.view}, "--view")
    assignments = [item for group in (args.set or []) for item in group]
    return schema.override(values, schema.parse_assignments(assignments), "--set")
