"""GLSL sources: ``#include`` resolution, ``#line`` mapping of driver errors, programs.

``#include "path.glsl"`` is resolved relative to the including file, then each
shader root in order; each file is included once; a cycle, a missing file or a
path that leaves the shader roots is an error naming the include chain. The
expanded source is mapped back by a table from each of its own (physical) lines
to the file and line it came from, and :func:`map_log` turns the Mesa, NVIDIA and
AMD/Intel error formats back into ``file:line`` messages through it. Every
driver reports the physical line faithfully, while Mesa reports some errors with
source string 0 whatever ``#line`` says, so the reported source id is never
needed; a ``#line <physical line> <source id>`` directive still marks where
each file's text starts, for a reader of the expanded source. No line count can
overflow the table (a source id carried in the line number once did).

:class:`ProgramCache` compiles one program per (shader files, define set) and,
for hot reload, keeps the last good program when an edit breaks it.
"""

from __future__ import annotations

import bisect
import codecs
import ctypes
import math
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Mapping

import moderngl

from . import GLSL_ROOT
from .errors import PlaygroundError
from .watch import Settler, stamp

GLSL_VERSION = "#version 330 core"

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*(//.*)?$')
_VERSION = re.compile(r"^\s*#\s*version\b")
# Driver log formats: Mesa "0:28(16): error: ...", and for its preprocessor (#error, an
# unterminated #if, a bad macro call) "1:6(1): preprocessor error: Unterminated #if"; NVIDIA
# "0(7) : error C0000: ...", AMD/Intel "ERROR: 0:131: ...". (vispy's gloo/glir.py parses the same three.)
_LOG_FORMATS = (
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\):\s*(?:preprocessor\s+)?(?P<sev>error|warning)\s*:?\s*(?P<msg>.*)$", re.I),
    re.compile(r"^(?P<src>\d+)\((?P<line>\d+)\)\s*:\s*(?P<sev>error|warning)\s*(?P<msg>.*)$", re.I),
    re.compile(r"^(?P<sev>ERROR|WARNING):\s*(?P<src>\d+):(?P<line>\d+):\s*(?P<msg>.*)$", re.I),
)


def display_path(path: Path | str) -> str:
    """A path as a message shows it: relative to the working directory when inside it."""
    text = str(path)
    if text.startswith("<"):
        return text
    try:
        return os.path.relpath(path)
    except ValueError:
        return text


@dataclass(frozen=True)
class Diagnostic:
    """One compiler message mapped to the file and line it is about."""

    path: str
    line: int
    column: int | None
    severity: str
    message: str

    def __str__(self) -> str:
        where = f"{display_path(self.path)}:{self.line}" + (f":{self.column}" if self.column is not None else "")
        return f"{where}: {self.severity}: {self.message}"


class ShaderError(PlaygroundError):
    """A shader that does not expand, compile or link; ``diagnostics`` holds the mapped messages."""

    def __init__(self, message: str, diagnostics: Iterable[Diagnostic] = ()):
        super().__init__(message)
        self.diagnostics = list(diagnostics)


class IncludeError(ShaderError):
    """A missing include, a cycle, or an include outside the shader roots."""


@dataclass(frozen=True)
class Expanded:
    """An expanded shader: the text the driver sees and the table that maps it back."""

    text: str
    files: tuple[str, ...]  # source id -> file path (or "<name>" for a virtual file)
    #: (first physical line, source id, its line in that file) of each run of consecutive lines
    segments: tuple[tuple[int, int, int], ...] = ()

    def locate(self, physical: int) -> tuple[str, int]:
        """The file and line that line ``physical`` (from 1) of :attr:`text` came from."""
        return _locate(self.files, self.segments, physical)


def _locate(files: tuple[str, ...], segments: tuple[tuple[int, int, int], ...], physical: int) -> tuple[str, int]:
    at = bisect.bisect_right(segments, (physical, math.inf)) - 1
    if at < 0:
        return files[0], physical
    first, sid, line = segments[at]
    return files[sid], line + physical - first


@dataclass
class _Frame:
    """A file being expanded: its lines and the next one to read."""

    key: str
    sid: int
    lines: list[str]
    here: Path | None  # folder its includes are looked up in first (None for a virtual file)
    next: int = 0


def _read(path: Path, chain: list[str]) -> str:
    """A shader file's text: a leading UTF-8 byte order mark is dropped (editors on Windows
    write one, and the compiler would take it for a stray token), a NUL byte is refused at its
    line (the driver would cut the source there and report a missing main() instead)."""
    where = display_path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise IncludeError(f"{where}: cannot read ({exc.strerror}){_chain_text(chain)}") from None
    start = len(codecs.BOM_UTF8) if data.startswith(codecs.BOM_UTF8) else 0
    nul = data.find(b"\0", start)
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        raise IncludeError(f"{where}:{line}: NUL byte (byte {nul}); a shader is text{_chain_text(chain)}")
    try:
        return data[start:].decode("utf-8")
    except UnicodeDecodeError as exc:
        raise IncludeError(f"{where}: not UTF-8 text (byte {start + exc.start}){_chain_text(chain)}") from None


def _chain_text(chain: list[str]) -> str:
    return f" (include chain: {' -> '.join(display_path(c) for c in chain)})" if len(chain) > 1 else ""


def _inside(path: Path, roots: Iterable[Path]) -> bool:
    return any(path == root or root in path.parents for root in roots)


def expand(
    path: Path | str,
    *,
    roots: Iterable[Path | str] = (),
    virtual: Mapping[str, str] | None = None,
    defines: Mapping[str, object] | None = None,
) -> Expanded:
    """Expand the includes of a shader file into one source and the table mapping it back.

    Parameters
    ----------
    path : path of the root shader. Its ``#version`` line, if any, is kept first;
        without one, ``#version 330 core`` is added.
    roots : shader roots searched after the including file's folder; the glsl
        root is always last. An include may not resolve outside these roots.
    virtual : generated files by include name (``"params.glsl"``), used when no
        real file of that name is found.
    defines : ``#define NAME value`` lines inserted after ``#version`` (mapped
        to the file ``<defines>``).
    """
    return _Expander(Path(path).resolve(), roots, dict(virtual or {}), dict(defines or {})).run()


class _Expander:
    """One expansion: an explicit stack of the files being read (the include chain), so
    that no depth of includes is limited by Python's recursion limit."""

    def __init__(self, root: Path, roots: Iterable[Path | str], virtual: dict, defines: dict) -> None:
        self.root = root
        self.search = [Path(r).resolve() for r in roots] + [GLSL_ROOT.resolve()]
        self.allowed = self.search + [root.parent]
        self.virtual, self.defines = virtual, defines
        self.files: list[str] = []
        self.out: list[str] = []
        self.segments: list[tuple[int, int, int]] = []
        self.done: set[str] = set()
        self.stack: list[_Frame] = []
        self.chain: list[str] = []  # the keys of the stack, for messages and cycles

    def run(self) -> Expanded:
        key = str(self.root)
        self.done.add(key)
        lines = _read(self.root, [key]).splitlines()
        first = next((i for i, line in enumerate(lines) if line.strip()), None)
        version, version_line = GLSL_VERSION, None
        if first is not None and _VERSION.match(lines[first]):
            version, version_line = lines[first].strip(), first + 1
            lines[first] = ""  # keeps the body's line numbers
        self._enter(key, lines, self.root.parent)
        self.out.append(version)
        if version_line is not None:
            self.segments.append((1, 0, version_line))
        if self.defines:
            self.files.append("<defines>")
            self.segments.append((2, len(self.files) - 1, 1))
            self.out += [f"#define {name} {_define_value(value)}" for name, value in self.defines.items()]
        while self.stack:
            frame = self.stack[-1]
            if frame.next < len(frame.lines):
                self._step(frame)
            else:
                self.stack.pop()
                self.chain.pop()
        return Expanded("\n".join(self.out) + "\n", tuple(self.files), tuple(self.segments))

    def _enter(self, key: str, lines: list[str], here: Path | None) -> None:
        self.files.append(key)
        self.stack.append(_Frame(key, len(self.files) - 1, lines, here))
        self.chain.append(key)

    def _emit(self, sid: int, number: int, line: str) -> None:
        """Append line ``number`` of source ``sid``; a line that does not follow on from the
        one before (in a new file, or after an include) starts a new segment of the table."""
        physical = len(self.out) + 1
        if self.segments:
            first, last_sid, last_line = self.segments[-1]
            if last_sid == sid and last_line + physical - first == number:
                self.out.append(line)
                return
        self.out.append(f"#line {physical + 1} {sid}")
        self.segments.append((physical + 1, sid, number))
        self.out.append(line)

    def _step(self, frame: _Frame) -> None:
        """Emit the frame's next line, or enter the file it includes."""
        number, line = frame.next + 1, frame.lines[frame.next]
        frame.next += 1
        m = _INCLUDE.match(line)
        if not m:
            if _VERSION.match(line) and len(self.chain) > 1:
                raise IncludeError(f"{display_path(frame.key)}:{number}: #version is only allowed in the root shader{_chain_text(self.chain)}")
            self._emit(frame.sid, number, line)
            return
        name = m.group(1)
        target = _resolve(name, frame.here, self.search, self.virtual)
        where = f"{display_path(frame.key)}:{number}"
        if target is None:
            raise IncludeError(f'{where}: cannot find include "{name}"{_chain_text(self.chain)}')
        if isinstance(target, Path) and not _inside(target, self.allowed):
            raise IncludeError(f'{where}: include "{name}" leaves the shader roots{_chain_text(self.chain)}')
        tkey = str(target) if isinstance(target, Path) else f"<{name}>"
        if tkey in self.chain:
            raise IncludeError(f'{where}: include cycle{_chain_text(self.chain + [tkey])}')
        if tkey in self.done:
            return
        self.done.add(tkey)
        if isinstance(target, Path):
            self._enter(tkey, _read(target, self.chain + [tkey]).splitlines(), target.parent)
        else:
            self._enter(tkey, self.virtual[name].splitlines(), None)


def _define_value(value: object) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


def _resolve(name: str, here: Path | None, search: list[Path], virtual: Mapping[str, str]):
    for folder in ([here] if here is not None else []) + search:
        candidate = (folder / name).resolve()
        if candidate.is_file():
            return candidate
    return name if name in virtual else None


def map_log(log: str, files: tuple[str, ...], segments: tuple[tuple[int, int, int], ...] = ()) -> list[Diagnostic]:
    """Parse a driver's compile log into diagnostics at the right file and line.

    With ``segments`` (from :class:`Expanded`) the reported line is a line of the
    expanded source, mapped back through the table whatever source id the
    driver reports; without, the source id indexes ``files`` and the line is taken as it is.
    """
    found = []
    for raw in log.splitlines():
        line = raw.strip()
        for pattern in _LOG_FORMATS:
            m = pattern.match(line)
            if m:
                number, sid = int(m.group("line")), int(m.group("src"))
                if segments:
                    path, number = _locate(files, segments, number)
                else:
                    path = files[sid] if sid < len(files) else f"<source {sid}>"
                col = m.groupdict().get("col")
                found.append(Diagnostic(path, number, int(col) if col else None,
                                        m.group("sev").lower(), m.group("msg").strip()))
                break
    return found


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

    Raises
    ------
    ShaderError
        With the first mapped message in its text and all of them in ``diagnostics``.
    """
    roots = tuple(roots)
    stages = {}
    all_files: list[str] = []
    for stage, path in (("vertex_shader", vertex), ("fragment_shader", fragment)):
        expanded = expand(path, roots=roots, virtual=virtual, defines=defines)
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
