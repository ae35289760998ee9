"""The error overlay: a shader or preset error as ``file:line: message`` with the offending source line,
in a red box along the bottom of the window. :func:`error_lines` needs no window."""

from __future__ import annotations

import re
from pathlib import Path

def _source_line(path: str, line: int) -> str | None:
    try:
        lines = Path(path).read_bytes().decode("utf-8", errors="replace").splitlines()
    except OSError:
        return None
    return lines[line - 1] if 0 < line <= len(lines) else None


_WHERE = re.compile(r"^(?P<path>[^:]+):(?P<line>\d+): (?P<msg>.*)$")
_NOT_UTF8 = re.compile(r"^(?P<path>[^:]+): not UTF-8 text \(byte (?P<byte>\d+)\)")


def error_lines(exc: BaseException, max_diagnostics: int = 3) -> list[str]:
    """An error as the overlay shows it: ``file:line: message`` and the offending source line.

    Compiler diagnostics are already mapped through the includes; include errors
    and undecodable files carry their place in the message.
    """
    out: list[str] = []

    def source(path: str, line: int, column: int | None = None) -> None:
        text = _source_line(path, line)
        if text is None:
            return
        text = text.expandtabs(4).rstrip()
        out.append(f"  {line:>5} | {text}")
        if column:
            out.append(f"  {'':>5} | {' ' * (column - 1)}^")

    diagnostics = list(getattr(exc, "diagnostics", []) or [])
    for d in diagnostics[:max_diagnostics]:
        out.append(str(d))
        source(d.path, d.line, d.column)
    if len(diagnostics) > max_diagnostics:
        out.append(f"... and {len(diagnostics) - max_diagnostics} more")
    if diagnostics:
        return out
    text = str(exc)
    m = _NOT_UTF8.match(text)
    if m and Path(m["path"]).is_file():
        data = Path(m["path"]).read_bytes()
        line = data.count(b"\n", 0, int(m["byte"])) + 1
        out.append(f"{m['path']}:{line}: {text[len(m['path']) + 2:]}")
        source(m["path"], line)
        return out
    out.append(text)
    m = _WHERE.match(text)
    if m and Path(m["path"]).is_file():
        source(m["path"], int(m["line"]))
    return out


def overlay(lines: list[str], size: tuple[int, int], left: float = 0.0) -> None:
    """The error overlay: a red box along the bottom of the window with the error lines."""
    from imgui_bundle import imgui

    if not lines:
        return
    w, h = size
    imgui.set_next_window_pos((left + 8, h - 8), imgui.Cond_.always, (0.0, 1.0))
    imgui.set_next_window_size_constraints((min(300, w), 0), (max(300, w - left - 16), h * 0.6))
    imgui.push_style_color(imgui.Col_.window_bg, (0.35, 0.02, 0.02, 0.92))
    flags = (imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.always_auto_resize
             | imgui.WindowFlags_.no_focus_on_appearing | imgui.WindowFlags_.no_saved_settings)
    imgui.begin("Error: the last good frame keeps running###overlay", None, flags)
    for line in lines:
        if line.startswith("  "):
            imgui.text_colored((1.0, 0.9, 0.6, 1.0), line)
        else:
            imgui.text(line)
    imgui.end()
    imgui.pop_style_color()
