"""The on-disk caches: generated data (noise volumes, blue noise, weather states) and traced truths.

An entry is one ``.npz`` file holding its arrays and the key it was written under (``__key__``: the
JSON of the package version and every value that made it, the shaders' content among them). Reading
an entry checks everything it holds: that it opens, that its key is the one asked for, that it has
the arrays asked for with their shapes and types, and that no float is NaN or infinite. Anything else
is a miss: the entry is computed again and replaced, with one line on stderr the first time. Writes are
atomic (a temporary file, then a rename), so a crash never leaves a half-written entry.

Generated data lives under ``$CLOUD_PLAYGROUND_CACHE`` (default ``$XDG_CACHE_HOME/cloud-playground``
or ``~/.cache/cloud-playground``); a truth lives in the folder ``--truth-cache`` names.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import sys
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping

import numpy as np

from . import __version__
from .errors import PlaygroundError
from .files import atomic_write, display_path


def cache_dir() -> Path:
    env = os.environ.get("CLOUD_PLAYGROUND_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "cloud-playground"


def key_text(key: Mapping) -> str:
    """The text an entry stores as its key: the package version and ``key``, as sorted JSON."""
    return json.dumps({"version": __version__, **key}, sort_keys=True, default=str)


def cache_key(name: str, params: Mapping) -> str:
    """An entry's file name (without the suffix): ``name`` and a hash of its key."""
    return f"{name}-{hashlib.sha256(key_text({'name': name, **params}).encode()).hexdigest()[:16]}"


@dataclass(frozen=True)
class Expect:
    """What an array of an entry must be: its shape (None: any) and its dtype (None: any)."""

    shape: tuple[int, ...] | None = None
    dtype: str | None = None

    def fault(self, array: np.ndarray) -> str | None:
        if self.shape is not None and tuple(array.shape) != tuple(self.shape):
            return f"shape {tuple(array.shape)}, not {tuple(self.shape)}"
        if self.dtype is not None and array.dtype != np.dtype(self.dtype):
            return f"dtype {array.dtype}, not {np.dtype(self.dtype)}"
        if array.dtype.kind == "f" and not np.isfinite(array).all():
            return "NaN or infinite values"
        return None


_warned: set[str] = set()


def _miss(path: Path, reason: str) -> None:
    where = str(path)
    if where not in _warned:
        _warned.add(where)
        print(f"playground: cache entry {display_path(path)}: {reason}; computed again", file=sys.stderr)


def read_entry(path: Path, key: Mapping, expect: Mapping[str, Expect]) -> dict[str, np.ndarray] | None:
    """The arrays of the entry at ``path`` if it was written under ``key`` and holds what ``expect``
    names (name -> :class:`Expect`), else None: a missing file silently, any other fault with a line."""
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
    except FileNotFoundError:
        return None
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        _miss(path, f"unreadable ({type(exc).__name__}: {' '.join(str(exc).split())[:80]})")
        return None
    stored = arrays.pop("__key__", None)
    if stored is None or stored.shape != () or str(stored) != key_text(key):
        _miss(path, "written under another key")
        return None
    for name, want in expect.items():
        if name not in arrays:
            _miss(path, f"no array {name!r}")
            return None
        fault = want.fault(arrays[name])
        if fault:
            _miss(path, f"{name}: {fault}")
            return None
    return arrays


def write_entry(path: Path, key: Mapping, arrays: Mapping[str, np.ndarray], *, required: bool = False) -> None:
    """Write an entry atomically; a folder that cannot be written only costs time, unless ``required``."""
    buffer = io.BytesIO()
    np.savez(buffer, __key__=np.array(key_text(key)), **{n: np.asarray(a) for n, a in arrays.items()})
    try:
        atomic_write(path, buffer.getvalue(), what=f"the cache entry {path}")
    except PlaygroundError:
        if required:
            raise


def cached_entry(path: Path, key: Mapping, expect: Mapping[str, Expect],
                 compute: Callable[[], Mapping[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The entry at ``path`` (:func:`read_entry`), or ``compute()``'s arrays, written there."""
    found = read_entry(path, key, expect)
    if found is not None:
        return found
    arrays = {name: np.asarray(a) for name, a in compute().items()}
    if not any(want.fault(arrays[name]) for name, want in expect.items()):  # a faulty result is never kept
        write_entry(path, key, arrays)
    return arrays


def array_entry(name: str, params: Mapping) -> tuple[Path, dict]:
    """The path and the key of the generated-data entry of ``name`` made from ``params``."""
    return cache_dir() / f"{cache_key(name, params)}.npz", {"name": name, **params}


def read_array(name: str, params: Mapping, expect: Expect = Expect()) -> np.ndarray | None:
    """The array of the entry ``params`` made before, or None (a miss: :func:`read_entry`)."""
    found = read_entry(*array_entry(name, params), {"array": expect})
    return None if found is None else found["array"]


def cached_array(name: str, params: Mapping, compute: Callable[[], np.ndarray],
                 expect: Expect = Expect()) -> np.ndarray:
    """``compute()``, or the array the same ``params`` made before, from the generated-data cache."""
    return cached_entry(*array_entry(name, params), {"array": expect}, lambda: {"array": compute()})["array"]
