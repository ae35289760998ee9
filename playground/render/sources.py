"""What the driver compiles for a shader of the library: its includes expanded, the generated
``params.glsl``, and the defines of the pass whose program it is a stage of (``playground shader --expand``).

The noise bakes (``noise/bake_*.frag``) belong to no pass of the frame: they compile with no defines.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path
from typing import Any, Iterable, Mapping

from .. import GLSL_ROOT, schema
from ..errors import PlaygroundError
from ..files import display_path
from ..gpu.passes import FULLSCREEN_VERTEX, Pass
from ..gpu.sources import Expanded, expand
from .passes import default_passes


def library_path(name: str | Path, glsl_root: Path = GLSL_ROOT) -> Path:
    """A shader named as the library names it (``render/clouds.frag``), with the leading ``glsl/`` a
    checkout shows (``glsl/render/clouds.frag``), or any file's path."""
    text = str(name)
    candidates = [glsl_root / text]
    if text.startswith("glsl/"):
        candidates.insert(0, glsl_root / text[len("glsl/"):])
    candidates.append(Path(text))
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    raise PlaygroundError(f"--expand {name}: no such shader file (in {display_path(glsl_root)} or here)")


def owner(shader: Path, passes: list[Pass], name: str | None = None, glsl_root: Path = GLSL_ROOT) -> Pass | None:
    """The pass named ``name``, or the first pass that compiles ``shader``; None for a shader no pass
    compiles (a noise bake, a file of one's own) when no name is given."""
    if name is not None:
        found = next((p for p in passes if p.name == name), None)
        if found is None:
            raise PlaygroundError(f"--pass {name}: no such pass; the frame's passes are "
                                  f"{', '.join(p.name for p in passes)}")
        return found
    try:
        relative = shader.resolve().relative_to(glsl_root.resolve()).as_posix()
    except ValueError:
        return None
    return next((p for p in passes if p.uses(relative)), None)


def driver_source(shader: str | Path, values: Mapping[str, Any], pass_name: str | None = None,
                  glsl_root: Path = GLSL_ROOT) -> tuple[Expanded, Pass | None]:
    """The source the driver compiles for ``shader`` under ``values``, and the pass it was compiled for."""
    path = library_path(shader, glsl_root)
    p = owner(path, default_passes(), pass_name, glsl_root)
    defines = p.program_defines(schema.defines(values), p.extra_defines(values)) if p is not None else {}
    # In the order the program cache hands them to the driver: sorted by name, as its key holds them.
    defines = dict(sorted(defines.items()))
    return expand(path, roots=(glsl_root,), virtual={"params.glsl": schema.params_glsl()}, defines=defines,
                  only_read=True), p


#: The noise bakes: every frame reads their textures.
NOISE_BAKES = ("noise/bake_base.frag", "noise/bake_detail.frag", "noise/bake_weather.frag", "noise/bake_curl.frag")


def sources_hash(passes: Iterable[Pass], frames: Iterable[Mapping[str, Any]], glsl_root: Path = GLSL_ROOT,
                 roots: Iterable[Path] = ()) -> str:
    """A hash of every shader file that the frames of ``frames`` (their values) read: the expanded
    sources of each pass enabled in any of them, from ``roots`` then ``glsl_root``, and of the noise
    bakes. What a cache of the frames' results is keyed by besides their values, so that an edit of
    any file they include makes the cache miss."""
    frames = list(frames)
    search = (*roots, glsl_root)
    virtual = {"params.glsl": schema.params_glsl()}
    stages: list[Path] = [GLSL_ROOT / bake for bake in NOISE_BAKES]
    for p in passes:
        if any(p.is_enabled(values) for values in frames):
            stages += [glsl_root / (p.vertex or FULLSCREEN_VERTEX), glsl_root / p.fragment]
    digest = hashlib.sha256()
    for stage in dict.fromkeys(stages):
        digest.update(expand(stage, roots=search, virtual=virtual).text.encode())
    return digest.hexdigest()[:16]


#: The packages whose Python makes a frame's inputs (uniforms, tables, textures) besides the shaders.
HOST_PACKAGES = ("gpu", "render", "schema", "world")


def package_hash(package: Path) -> str:
    """A hash of the Python source of HOST_PACKAGES under ``package``: their files' paths and bytes."""
    digest = hashlib.sha256()
    for name in HOST_PACKAGES:
        for path in sorted((package / name).rglob("*.py")):
            digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


@functools.lru_cache(maxsize=1)
def host_hash() -> str:
    """The installed package's :func:`package_hash`: with the shaders' content and the values, what a cache of
    rendered frames is keyed by in a checkout, where an edit of the host (a uniform computed anew) leaves the
    package version as it was. Read once a process."""
    return package_hash(Path(__file__).resolve().parent.parent)
