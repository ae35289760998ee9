"""Presets: partial parameter overrides in TOML, checked against the schema.

A preset file holds a one-line ``description`` and a ``[params]`` table of only
the values that differ from the schema's defaults::

    description = "Fair-weather cumulus: scattered heaps with flat bases"
    [params]
    coverage = 0.45
    cloud_type = 1.0

A preset that does not parse, names an unknown parameter or holds a bad value
is refused with its path and the key or parser line at fault. Saving writes
only the changed values, atomically, and never replaces another file unasked.
"""

from __future__ import annotations

import difflib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

import tomli_w

from . import PRESETS_ROOT
from . import schema
from .errors import PlaygroundError
from .files import atomic_write
from .files import display_path

DEFAULT_PRESET = "cumulus"
#: the largest preset file read (a preset is a few hundred bytes)
MAX_BYTES = 2**20


@dataclass
class Preset:
    path: Path
    description: str
    params: dict[str, Any]
    #: parameters in the file that the schema does not know (reported, never dropped silently)
    unknown: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.path.stem


def available() -> list[Path]:
    return sorted(PRESETS_ROOT.glob("*.toml"))


def resolve(ref: str | Path) -> Path:
    """A preset's file: a path to a .toml file, or a name in ``presets/``."""
    path = Path(ref)
    if path.suffix == ".toml" or os.sep in str(ref) or "/" in str(ref):
        if not path.is_file():
            raise PlaygroundError(f"--preset {ref}: no such preset file")
        return path
    candidate = PRESETS_ROOT / f"{ref}.toml"
    if candidate.is_file():
        return candidate
    names = [p.stem for p in available()]
    close = difflib.get_close_matches(str(ref), names, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise PlaygroundError(f"--preset {ref}: unknown preset{hint}; choose one of {', '.join(names)} or give a .toml file")


def read_table(path: Path, what: str = "preset", holds: str = "a description and a [params] table") -> dict[str, Any]:
    """A TOML file's top-level table, with its size, encoding and syntax checked.

    Shared by presets and the tour's chapters (:mod:`playground.teach.tour`): each refusal
    names the file, and the parser's line where there is one. An empty file is
    refused, since it would silently reset every value to its default.
    """
    where = display_path(path)
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:  # before reading: parsing a huge file takes seconds, and its values fill messages
            raise PlaygroundError(f"{where}: {what} is {size} bytes; the limit is {MAX_BYTES // 2**20} MiB")
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise PlaygroundError(f"{where}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise PlaygroundError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise PlaygroundError(f"{where}: cannot read ({exc.strerror})") from None
    if not data:
        raise PlaygroundError(f"{where}: empty {what} (a {what} has {holds})")
    return data


def check_params(params: Any, where: str, *, strict: bool = True) -> tuple[dict[str, Any], list[str]]:
    """A ``[params]`` table checked against the schema: (the known values, coerced; the unknown names).

    With ``strict`` an unknown parameter is an error (with a close match); a bad
    value or a broken constraint always is.
    """
    if not isinstance(params, dict):
        raise PlaygroundError(f"{where}: 'params' must be a table ([params])")
    unknown = [k for k in params if k not in schema.BY_NAME]
    if unknown and strict:
        schema.lookup(unknown[0], where)  # raises, with a close match
    known = {k: v for k, v in params.items() if k in schema.BY_NAME}
    checked = schema.override(schema.defaults(), known, where)  # values and constraints
    return {k: checked[k] for k in known}, unknown


def read(ref: str | Path, *, strict: bool = True) -> Preset:
    """Parse and check a preset file.

    With ``strict`` an unknown parameter is an error; otherwise it is listed in
    :attr:`Preset.unknown` and the known values are kept.
    """
    path = resolve(ref)
    where = display_path(path)
    data = read_table(path)
    extra = sorted(set(data) - {"description", "params"})
    if extra:
        raise PlaygroundError(f"{where}: unknown top-level key {schema.clip(extra[0])!r}; a preset has 'description' and a [params] table")
    params, unknown = check_params(data.get("params", {}), where, strict=strict)
    return Preset(path, str(data.get("description", "")), params, unknown)


def values_for(ref: str | Path | None, *, strict: bool = True) -> dict[str, Any]:
    """The full parameter values of a preset (the default preset when ``ref`` is None)."""
    preset = read(ref if ref is not None else DEFAULT_PRESET, strict=strict)
    return {**schema.defaults(), **preset.params}


def paint_layer(ref: str | Path | None, size: int | None = None):
    """The preset's painted layer (``NAME.paint.png`` beside it, :mod:`playground.world.paint`), None if it has none.
    A broken PNG is refused with one line naming it."""
    from .world import paint

    path = paint.path_for(resolve(ref if ref is not None else DEFAULT_PRESET))
    return paint.load(path, size) if path.is_file() else None


def changed(values: Mapping[str, Any]) -> dict[str, Any]:
    """Only the values that differ from the schema's defaults, as TOML-ready types."""
    out = {}
    for p in schema.PARAMS:
        v = values[p.name]
        if v != p.default and not (isinstance(v, tuple) and tuple(v) == tuple(p.default)):
            out[p.name] = list(v) if isinstance(v, tuple) else v
    return out


def save(path: str | Path, values: Mapping[str, Any], description: str = "", *, overwrite: bool = False,
         paint=None) -> Path:
    """Write a preset of the values that differ from the defaults, atomically, and its painted layer
    ``paint`` (an array of :mod:`playground.world.paint`) beside it as ``NAME.paint.png`` when given.

    Raises :class:`PlaygroundError` if ``path`` exists and ``overwrite`` is False,
    or if it cannot be written; the old file is then untouched.
    """
    path = Path(path)
    if path.suffix != ".toml":
        path = path.with_suffix(".toml")
    if path.exists() and not overwrite:
        raise PlaygroundError(f"{display_path(path)}: already exists; not overwritten")
    text = tomli_w.dumps({"description": description, "params": changed(values)})
    if paint is not None:
        from .world import paint as painted

        painted.save(paint, painted.path_for(path))
    atomic_write(path, text.encode(), what=display_path(path))
    return path
