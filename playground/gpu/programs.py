"""Programs: compile and link expanded sources (:mod:`playground.gpu.sources`), mapping a failure back
to its file and line, and :class:`ProgramCache`, one program per (shader files, define set) that for
hot reload keeps the last good program when an edit breaks it.
"""

from __future__ import annotations

import ctypes
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Mapping

import moderngl

from ..files import display_path
from ..watch import Settler, stamp
from .sources import Diagnostic, IncludeError, ShaderError, expand, map_log


class _LeakGuard:
    """Deletes the GL objects a failing ``ctx.program()`` leaves behind.

    moderngl (5.x) returns from its error path without deleting the program it
    created nor the stages it had compiled, so every failed edit in the live
    window used to cost a program and a shader. Programs and shaders share one
    GL namespace, and a driver hands out new names either in increasing order
    or as the lowest free ones (Mesa), so the objects ``ctx.program()`` creates
    land on the first free names from the lowest free one. The guard notes
    those names before the call; after a failure it deletes whatever lives on
    them. The functions come from the loader moderngl itself uses (EGL,
    GLX/GLFW or OSMesa); without one the guard does nothing.
    """

    #: free names noted: more than one program and its stages can take
    SPARE = 8

    def __init__(self, ctx: moderngl.Context) -> None:
        self._gl = _gl_functions(ctx)
        self._names: list[int] = []
        if self._gl is None:
            return
        gl = self._gl
        name = gl.create_shader(0x8B31)  # GL_VERTEX_SHADER: the lowest free name
        if not name:
            return
        gl.delete_shader(name)
        for candidate in range(name, name + 4096):
            if not (gl.is_program(candidate) or gl.is_shader(candidate)):
                self._names.append(candidate)
                if len(self._names) == self.SPARE:
                    break

    def clean(self) -> None:
        gl = self._gl
        for name in self._names:
            if gl.is_program(name):
                gl.delete_program(name)  # detaches its shaders
        for name in self._names:
            if gl.is_shader(name):
                gl.delete_shader(name)


@dataclass(frozen=True)
class _GL:
    create_shader: object
    delete_shader: object
    delete_program: object
    is_shader: object
    is_program: object


def _gl_functions(ctx: moderngl.Context) -> _GL | None:
    """The few GL functions :class:`_LeakGuard` needs, through moderngl's own loader."""
    loader = getattr(getattr(ctx, "mglo", None), "_context", None)
    load = getattr(loader, "load_opengl_function", None)
    if load is None:
        return None
    uint, boolean = ctypes.c_uint, ctypes.c_ubyte
    kinds = {"glCreateShader": ctypes.CFUNCTYPE(uint, uint), "glDeleteShader": ctypes.CFUNCTYPE(None, uint),
             "glDeleteProgram": ctypes.CFUNCTYPE(None, uint), "glIsShader": ctypes.CFUNCTYPE(boolean, uint),
             "glIsProgram": ctypes.CFUNCTYPE(boolean, uint)}
    addresses = {name: load(name) for name in kinds}
    if not all(addresses.values()):
        return None
    return _GL(*(kinds[name](addresses[name]) for name in kinds))


def compile_program(
    ctx: moderngl.Context,
    vertex: Path | str,
    fragment: Path | str,
    *,
    roots: Iterable[Path | str] = (),
    virtual: Mapping[str, str] | None = None,
    defines: Mapping[str, object] | None = None,
    varyings: tuple[str, ...] = (),
) -> tuple[moderngl.Program, tuple[str, ...]]:
    """Compile and link a program; return it and every file it was made from.

    Each stage gets only the ``defines`` its expanded source reads (``expand(only_read=True)``); the
    program's ``extra`` is a hash of the sources linked, equal for every define set that compiles
    the same program.

    Raises
    ------
    ShaderError
        With the first mapped message in its text and all of them in ``diagnostics``.
    """
    roots = tuple(roots)
    stages = {}
    all_files: list[str] = []
    for stage, path in (("vertex_shader", vertex), ("fragment_shader", fragment)):
        expanded = expand(path, roots=roots, virtual=virtual, defines=defines, only_read=True)
        stages[stage] = expanded
        all_files += [f for f in expanded.files if f not in all_files]
    leaks = _LeakGuard(ctx)
    try:
        program = ctx.program(**{k: v.text for k, v in stages.items()})
    except moderngl.Error as exc:
        leaks.clean()
        log = str(exc)
        diags: list[Diagnostic] = []
        for stage, expanded in stages.items():
            # moderngl prefixes each stage's log with its stage name.
            part = log.split(stage, 1)[1] if stage in log else ""
            part = re.split(r"\n(vertex|fragment|geometry)_shader\n", part)[0]
            diags += map_log(part, expanded.files, expanded.segments)
        if not diags:
            stage = stages["fragment_shader"]
            diags = map_log(log, stage.files, stage.segments)
        errors = [d for d in diags if d.severity == "error"] or diags
        if errors:
            raise ShaderError(str(errors[0]), errors) from None
        summary = " ".join(log.split())
        raise ShaderError(f"{display_path(fragment)}: link failed: {summary}") from None
    # What the program is, whatever define set it was asked for: its sources (see Renderer's cached passes).
    program.extra = hash(tuple(v.text for v in stages.values()))
    return program, tuple(all_files)


@dataclass
class _Entry:
    program: moderngl.Program | None = None
    files: tuple[str, ...] = ()
    #: path -> stamp (mtime_ns, size, inode) of the version the entry was built from; None if missing
    stamps: dict = field(default_factory=dict)
    error: ShaderError | None = None
    built_at: float = 0.0  # monotonic time of the last build


def _stamps(files: Iterable[str]) -> dict:
    # A file that cannot be stat'ed (deleted, mid-rename) gets None: it counts as changed
    # when it comes back, and the watcher never takes its absence as final too early.
    return {f: stamp(f) for f in files if not f.startswith("<")}


@dataclass
class ProgramCache:
    """One compiled program per (vertex, fragment, define set), with hot reload.

    :meth:`get` compiles on first use and raises :class:`ShaderError` when no
    good program exists yet. :meth:`refresh` recompiles every program whose
    files changed on disk; :meth:`poll` does the same for the live window, but
    only once each changed file has settled (see :mod:`playground.watch`). On a
    failure both keep the last good program and record the error in
    :attr:`errors` until a later edit compiles.
    """

    ctx: moderngl.Context
    roots: tuple[Path, ...] = ()
    virtual: dict[str, str] = field(default_factory=dict)
    #: how long an entry whose includes do not resolve waits before it looks again
    retry_s: float = 0.5
    _entries: dict[tuple, _Entry] = field(default_factory=dict)
    #: decides when a changed file is final (see playground.watch)
    settler: Settler = field(default_factory=Settler)
    #: called as ``validate(key, program)`` on each newly linked program before it replaces
    #: the last good one; a ShaderError it raises refuses the program like a compile error
    validate: Callable[[tuple, moderngl.Program], None] | None = None

    def _key(self, vertex, fragment, defines):
        return (str(vertex), str(fragment), tuple(sorted((defines or {}).items())))

    def _sources(self, key) -> list[str]:
        """Every file the key's stages read, as far as their includes resolve."""
        vertex, fragment, defines = key
        files: list[str] = []
        for path in (vertex, fragment):
            try:
                files += expand(path, roots=self.roots, virtual=self.virtual, defines=dict(defines)).files
            except IncludeError:
                files.append(str(Path(path).resolve()))
        return files

    def _build(self, key, entry: _Entry, stamps: Mapping[str, object] | None = None) -> None:
        # Stamps taken before reading, so that a save landing during the build is seen next time.
        before = dict(stamps) if stamps is not None else _stamps(entry.files)
        vertex, fragment, defines = key
        entry.built_at = time.monotonic()
        try:
            program, files = compile_program(self.ctx, vertex, fragment, roots=self.roots,
                                             virtual=self.virtual, defines=dict(defines))
        except ShaderError as exc:
            entry.error = exc
            # Watch the last good files and whatever the broken version includes, so that a fix
            # in a newly included file is seen too.
            files = tuple(dict.fromkeys((*entry.files, *self._sources(key))))
        else:
            try:
                if self.validate is not None:
                    self.validate(key, program)
            except ShaderError as exc:
                program.release()
                entry.error = exc
            else:
                if entry.program is not None:
                    entry.program.release()
                entry.program, entry.error = program, None
        entry.files = files
        entry.stamps = {f: before[f] if f in before else s for f, s in _stamps(files).items()}

    def get(self, vertex, fragment, defines: Mapping[str, object] | None = None) -> moderngl.Program:
        key = self._key(vertex, fragment, defines)
        entry = self._entries.get(key)
        if entry is None:
            entry = self._entries[key] = _Entry()
            self._build(key, entry)
        if entry.program is None:
            raise entry.error
        return entry.program

    def refresh(self) -> bool:
        """Recompile programs whose files changed; return True if any program changed."""
        changed = False
        for key, entry in self._entries.items():
            if _stamps(entry.files) != entry.stamps:
                before = entry.program
                self._build(key, entry)
                changed |= entry.program is not before
        return changed

    def poll(self) -> bool:
        """Hot reload, once per frame: rebuild programs whose changed files have all settled.

        A file still being written, or missing for less than the watcher's grace
        time, is looked at again on the next call rather than compiled. An entry
        whose includes did not resolve looks again every ``retry_s`` seconds, so
        that creating the missing file is enough. Returns True if any entry was
        rebuilt (its program or its error may have changed).
        """
        rebuilt = False
        current: dict[str, object] = {}  # one stat per file per poll
        for key, entry in self._entries.items():
            ready, waiting = {}, False
            for f, old in entry.stamps.items():
                now = current[f] if f in current else current.setdefault(f, stamp(f))
                if now != old:
                    if self.settler.settled(f, now):
                        ready[f] = now
                    else:
                        waiting = True
            retry = isinstance(entry.error, IncludeError) and time.monotonic() - entry.built_at >= self.retry_s
            if waiting or not (ready or retry):
                continue
            self._build(key, entry, {**entry.stamps, **ready})
            rebuilt = True
        for f in current:
            if all(entry.stamps.get(f, current[f]) == current[f] for entry in self._entries.values()):
                self.settler.forget(f)
        return rebuilt

    def retry(self) -> bool:
        """Rebuild every entry that holds an error, whether or not its files changed (after a
        condition of :attr:`validate` was relaxed); return True if any program changed."""
        changed = False
        for key, entry in self._entries.items():
            if entry.error is not None:
                before = entry.program
                self._build(key, entry)
                changed |= entry.program is not before
        return changed

    @property
    def programs(self) -> list[moderngl.Program]:
        """Every live program (the good one of each entry)."""
        return [e.program for e in self._entries.values() if e.program is not None]

    @property
    def errors(self) -> list[ShaderError]:
        return [e.error for e in self._entries.values() if e.error is not None]

    @property
    def files(self) -> set[str]:
        return {f for e in self._entries.values() for f in e.files}

    def clear(self) -> None:
        for entry in self._entries.values():
            if entry.program is not None:
                entry.program.release()
        self._entries.clear()
