"""Files: atomic writes, the outputs (PNG images, .npy arrays) written through them, and paths as
messages show them.

An atomic write is a temporary file beside the target, then a rename over it.

A crash or a full disk half-way leaves the old file as it was. A process killed
before its rename leaves its temporary (``.NAME.XXXXXXXX.tmp``) behind;
:func:`remove_stale_temporaries` removes those once they are old enough that no
save can still be writing them.
"""

from __future__ import annotations

import io
import json
import os
import re
import stat
import sys
import tempfile
import time
from pathlib import Path
from typing import Mapping

import numpy as np

from .errors import PlaygroundError


#: the temporary of a write to NAME: mkstemp's ".NAME." + 8 characters of [a-z0-9_] + ".tmp"
_TEMP_SUFFIX = ".tmp"
_TEMPORARY = re.compile(r"^\..+\.[a-z0-9_]{8}" + re.escape(_TEMP_SUFFIX) + "$")


def _temp_prefix(path: Path) -> str:
    return f".{path.name}."


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def temporary_beside(path: str | Path, what: str | None = None) -> tuple[int, Path]:
    """An open file descriptor and the path of a new temporary beside ``path`` (folders created),
    named as :func:`remove_stale_temporaries` knows it; :func:`commit` renames it over ``path``.

    ``what`` prefixes the one-line error (for example ``--out``); it defaults to the path.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=_temp_prefix(path), suffix=_TEMP_SUFFIX)
    except OSError as exc:
        raise PlaygroundError(f"{what or path}: cannot write there ({exc.strerror})") from None
    return fd, Path(tmp)


def commit(tmp: Path, path: str | Path, what: str | None = None) -> Path:
    """Rename the finished temporary ``tmp`` over ``path``; on failure remove it."""
    path = Path(path)
    try:
        # mkstemp makes the file 0600; give it the mode a plain open() would have.
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise PlaygroundError(f"{what or path}: cannot write there ({exc.strerror})") from None
    return path


def atomic_write(path: str | Path, data: bytes, *, what: str | None = None) -> Path:
    """Write ``data`` to ``path`` atomically, creating missing folders.

    ``what`` prefixes the one-line error (for example ``--out``); it defaults to the path.
    """
    fd, tmp = temporary_beside(path, what)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise PlaygroundError(f"{what or path}: cannot write there ({exc.strerror})") from None
    return commit(tmp, path, what)


def remove_stale_temporaries(folder: str | Path, max_age_s: float = 60.0) -> list[Path]:
    """Remove the temporaries :func:`atomic_write` left in ``folder`` (a save killed before its
    rename) that are older than ``max_age_s``; return the paths removed.

    Only regular files named as atomic_write names its own are touched, and only old ones, so
    a save still in progress in another process keeps its file. Errors are ignored: a folder
    that cannot be listed or a file that cannot be removed only stays as it was.
    """
    now = time.time()
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in sorted(entries, key=lambda e: e.name):
        if not _TEMPORARY.match(entry.name):
            continue
        try:
            info = entry.stat(follow_symlinks=False)
            if not stat.S_ISREG(info.st_mode) or now - info.st_mtime < max_age_s:
                continue
            os.unlink(entry.path)
        except OSError:
            continue
        removed.append(Path(entry.path))
    return removed


def display_path(path: Path | str) -> str:
    """A path as a message shows it: relative to the working directory when inside it."""
    text = str(path)
    if text.startswith("<"):
        return text
    try:
        return os.path.relpath(path)
    except ValueError:
        return text


# -- the outputs: PNG images and .npy arrays, written atomically --------------------------------------

def png_bytes(image: np.ndarray) -> bytes:
    """An (h, w, 3) uint8 image encoded as one PNG file's bytes."""
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    return buffer.getvalue()


def save_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an image as PNG atomically, creating missing folders."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise PlaygroundError(f"--out {path}: the output must be a .png file")
    return atomic_write(path, png_bytes(image), what=f"--out {path}")


def save_npy(array: np.ndarray, path: str | Path) -> Path:
    """Write an array as .npy atomically, creating missing folders."""
    path = Path(path)
    if path.suffix.lower() != ".npy":
        raise PlaygroundError(f"--out {path}: expected a .npy file")
    buffer = io.BytesIO()
    np.save(buffer, array)
    return atomic_write(path, buffer.getvalue(), what=f"--out {path}")


def read_image(path: str | Path, most: tuple[int, int], what: str):
    """A PNG (or any image PIL reads) decoded, once its header says it is at most ``most`` (width,
    height), as a ``PIL.Image.Image``: a picture the size of a decompression bomb is refused in one line
    that names the file, its size and the size expected, before a pixel of it is decoded. ``what`` names
    the picture."""
    from PIL import Image, UnidentifiedImageError

    where = display_path(path)
    try:
        with Image.open(path) as image:  # reads the header only
            width, height = image.size
            if width > most[0] or height > most[1]:
                raise PlaygroundError(f"{where}: {what} is {width}x{height}; at most {most[0]}x{most[1]} is read")
            image.load()
            return image.copy()
    except Image.DecompressionBombError as exc:  # PIL's own limit, met before ours at its header
        found = re.search(r"\((\d+) pixels\)", str(exc))
        size = f"{int(found.group(1)):,} pixels" if found else "too large"
        raise PlaygroundError(f"{where}: {what} is {size}; at most {most[0]}x{most[1]} is read") from None
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as exc:
        raise PlaygroundError(f"{where}: not a readable image for {what} ({' '.join(str(exc).split())[:120]})") from None


# -- logs kept as they are made: JSON lines under a key ------------------------------------------------

def start_log(path: str | Path, key: str, what: str) -> None:
    """A new log at ``path`` (atomically): one line holding ``key``, the text of what its lines depend on."""
    atomic_write(path, (json.dumps({"key": key}) + "\n").encode(), what=what)


def read_log(path: str | Path, key: str, other: str) -> list[dict] | None:
    """The items of the log at ``path`` written under ``key``, each line parsed (a line a kill cut short is
    dropped), or None where there is none or it was written under another key (then one line on stderr:
    "--resume: PATH <other>; starting afresh")."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
        head = json.loads(lines[0])["key"] if lines else None
    except (OSError, ValueError, KeyError, TypeError):
        head = None
    if head != key:
        if path.exists():
            print(f"playground: --resume: {display_path(path)} {other}; starting afresh", file=sys.stderr)
        return None
    items = []
    for line in lines[1:]:
        try:
            item = json.loads(line)
        except ValueError:
            continue  # the last line of a killed run, cut short
        if isinstance(item, dict):
            items.append(item)
    return items


def append_log(path: str | Path, item: Mapping) -> None:
    """One item more at the end of the log, on disk before this returns."""
    with open(path, "a") as f:
        f.write(json.dumps(item) + "\n")
        f.flush()
        os.fsync(f.fileno())

