"""GLSL sources: ``#include`` resolution and the ``#line`` mapping of driver errors.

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

Programs are compiled from these sources by :mod:`playground.gpu.programs`.
"""

from __future__ import annotations

import bisect
import codecs
import math
import os
import re
import stat
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

from .. import GLSL_ROOT
from ..errors import PlaygroundError
from ..files import display_path

GLSL_VERSION = "#version 330 core"

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*(//.*)?$')
_VERSION = re.compile(r"^\s*#\s*version\b")
_LINE = re.compile(r"^\s*#\s*line\s+(\d+)(\s+\d+)?\s*(//.*)?$")
# Driver log formats: Mesa "0:28(16): error: ...", and for its preprocessor (#error, an
# unterminated #if, a bad macro call) "1:6(1): preprocessor error: Unterminated #if"; NVIDIA
# "0(7) : error C0000: ...", AMD/Intel "ERROR: 0:131: ...". (vispy's gloo/glir.py parses the same three.)
_LOG_FORMATS = (
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\):\s*(?:preprocessor\s+)?(?P<sev>error|warning)\s*:?\s*(?P<msg>.*)$", re.I),
    re.compile(r"^(?P<src>\d+)\((?P<line>\d+)\)\s*:\s*(?P<sev>error|warning)\s*(?P<msg>.*)$", re.I),
    re.compile(r"^(?P<sev>ERROR|WARNING):\s*(?P<src>\d+):(?P<line>\d+):\s*(?P<msg>.*)$", re.I),
)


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
    #: the file's own ``#line`` directives: the number a message gives its line k is k + offset
    offset: int = 0


def _read(path: Path, chain: list[str], read: dict[str, bytes] | None = None) -> str:
    """A shader file's text (its bytes recorded in ``read`` by path): a leading UTF-8 byte order mark is dropped (editors on Windows
    write one, and the compiler would take it for a stray token), a NUL byte is refused at its
    line (the driver would cut the source there and report a missing main() instead)."""
    where = display_path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise IncludeError(f"{where}: cannot read ({exc.strerror}){_chain_text(chain)}") from None
    if read is not None:
        read[str(path)] = data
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
    only_read: bool = False,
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
    only_read : insert only the defines the expanded source reads (:func:`read_names`). A define it
        never names changes nothing the driver compiles, so leaving it out keeps one source, and one
        compiled program, for every value of it: a look-up table's shader does not compile again
        when the march's step count changes.
    """
    root, virtual, defines = Path(path).resolve(), dict(virtual or {}), dict(defines or {})
    roots = tuple(Path(r).resolve() for r in roots)
    if only_read and defines:
        names = _expansion(root, roots, virtual, {}).names()
        defines = {name: value for name, value in defines.items() if name in names}
    return _expansion(root, roots, virtual, defines).expanded


@dataclass
class _Reads:
    """What one expansion read: every file's bytes, and every include candidate it looked at with
    the file it resolved to (None where it was not a file)."""

    files: dict[str, bytes] = field(default_factory=dict)
    #: (candidate path, (device, inode) of the file it named, or None where it named no file)
    probes: list[tuple[str, tuple[int, int] | None]] = field(default_factory=list)

    def unchanged(self) -> bool:
        """True while every candidate names the same file (or still none) and every file read holds the
        same bytes. A file is known by its device and inode, which ``os.stat`` reads through any link."""
        for candidate, found in self.probes:
            if _identity(candidate) != found:
                return False
        for path, data in self.files.items():
            try:
                with open(path, "rb") as fh:
                    if fh.read() != data:
                        return False
            except OSError:
                return False
        return True


@dataclass
class _Made:
    expanded: Expanded
    reads: _Reads
    _names: set[str] | None = None

    def names(self) -> set[str]:
        if self._names is None:
            self._names = read_names(self.expanded.text)
        return self._names


#: Expansions made in this process, by what they were asked for (the root, the roots, the virtual files'
#: texts, the defines). One is served again only while what it read is unchanged (:meth:`_Reads.unchanged`:
#: the same bytes in every file, every include resolving to the same file), so an edit or a new file that
#: shadows an include expands anew; reading the files back costs a small part of expanding them. Every
#: renderer and window of a process compiles the same passes: the expander's line-by-line work is done once.
_MADE: OrderedDict[tuple, _Made] = OrderedDict()
_MADE_LIMIT = 512
#: a larger expansion (a generated million-line include) is made each time rather than held
_MADE_TEXT_LIMIT = 1 << 22
_MADE_LOCK = threading.Lock()


def _expansion(root: Path, roots: tuple[Path, ...], virtual: dict, defines: dict) -> _Made:
    key = (str(root), tuple(map(str, roots)), tuple(sorted(virtual.items())),
           tuple((name, _define_value(value)) for name, value in defines.items()))
    with _MADE_LOCK:
        made = _MADE.get(key)
    if made is not None and made.reads.unchanged():
        with _MADE_LOCK:
            if key in _MADE:
                _MADE.move_to_end(key)
        return made
    expander = _Expander(root, roots, virtual, defines)
    made = _Made(expander.run(), expander.reads)
    if len(made.expanded.text) > _MADE_TEXT_LIMIT:
        return made
    with _MADE_LOCK:
        _MADE[key] = made
        while len(_MADE) > _MADE_LIMIT:
            _MADE.popitem(last=False)
    return made


_TOKEN = re.compile(r"[A-Za-z_]\w*")
_DIRECTIVE = re.compile(r"\s*#\s*(\w+)\s*(\w*)(.*)")


def read_names(text: str) -> set[str]:
    """The identifiers a source reads: every token but a macro's own name where ``#define`` gives
    it, and where ``#ifndef NAME`` only guards the ``#define NAME`` on the next line (a default
    that stands in when no value is passed in: a source that reads the name elsewhere reads it)."""
    lines = text.splitlines()
    names: set[str] = set()
    for i, line in enumerate(lines):
        m = _DIRECTIVE.match(line)
        if m and m.group(1) == "define":
            names.update(_TOKEN.findall(m.group(3)))
            continue
        if m and m.group(1) == "ifndef" and i + 1 < len(lines):
            after = _DIRECTIVE.match(lines[i + 1])
            if after and after.group(1) == "define" and after.group(2) == m.group(2):
                continue
        if m and m.group(1) == "line":
            continue
        names.update(_TOKEN.findall(line.split("//", 1)[0]))
    return names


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
        self.reads = _Reads()

    def run(self) -> Expanded:
        key = str(self.root)
        self.done.add(key)
        lines = _read(self.root, [key], self.reads.files).splitlines()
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
            renumber = _LINE.match(line)
            if renumber:
                # A file's own #line: the lines after it are numbered from it, as the driver would number
                # them, in this file (its source number, if any, is the expander's to give). The directive
                # itself becomes an empty line, so that the driver's numbering stays the table's.
                self._emit(frame.sid, number + frame.offset, "")
                frame.offset = int(renumber.group(1)) - (number + 1)
                return
            self._emit(frame.sid, number + frame.offset, line)
            return
        name = m.group(1)
        target = _resolve(name, frame.here, self.search, self.virtual, self.reads.probes)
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
            self._enter(tkey, _read(target, self.chain + [tkey], self.reads.files).splitlines(), target.parent)
        else:
            self._enter(tkey, self.virtual[name].splitlines(), None)


def _define_value(value: object) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


def _identity(path: Path | str) -> tuple[int, int] | None:
    """(device, inode) of the regular file at ``path`` (through links), or None."""
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    return (st.st_dev, st.st_ino) if stat.S_ISREG(st.st_mode) else None


def _resolve(name: str, here: Path | None, search: list[Path], virtual: Mapping[str, str],
             probes: list[tuple[str, tuple[int, int] | None]] | None = None):
    """The file an include names (the first candidate that is a file), else the virtual file's name, else None;
    each candidate looked at is recorded in ``probes`` with what it resolved to."""
    for folder in ([here] if here is not None else []) + search:
        candidate = (folder / name).resolve()
        if candidate.is_file():
            if probes is not None:
                probes.append((str(folder / name), _identity(candidate)))
            return candidate
        if probes is not None:
            probes.append((str(folder / name), None))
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
