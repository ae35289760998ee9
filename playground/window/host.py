"""What the window's helpers use of the app: a protocol, so that the panel, the preset session, the
controls, the painter, the tour and the truth's readout depend on these members and not on
:class:`~playground.window.app.App` (which imports them all).

The helpers the app owns are typed ``Any`` here, each with what it is: naming their classes would tie
this module to theirs.
"""

from __future__ import annotations

from collections import deque
from pathlib import Path
from typing import Any, Mapping, Protocol


class WindowHost(Protocol):
    """The live window as its helpers see it."""

    #: the parameter values of the next frame (checked: change them through set_param / set_params)
    values: dict[str, Any]
    #: seconds of the wind's clock, the frame counter, whether the clock plays and how fast
    time: float
    frame: int
    playing: bool
    speed: float
    #: whether the panel is drawn (Tab)
    show_panel: bool
    #: (level, text, time) of the panel's message list
    messages: deque
    #: the helpers: FrameBudget, PresetSession, Painter, Panel, CameraControl, InputControls, Screenshots,
    #: Recording, and the frame pipeline's Renderer
    budget: Any
    session: Any
    painter: Any
    panel: Any
    camera: Any
    controls: Any
    screenshots: Any
    recording: Any
    renderer: Any
    #: the GLFW window handle
    window: Any

    @property
    def history(self) -> list[tuple[float, float, float, dict[str, float]]]:
        """The last frames' (time, cpu ms, gpu ms, {pass: ms}), oldest first."""

    def message(self, text: str, level: str = "info") -> None: ...

    def set_param(self, name: str, value: Any) -> bool: ...

    def set_params(self, changes: Mapping[str, Any], where: str = "ui") -> bool: ...

    def reset_param(self, name: str) -> bool: ...

    def reset_group(self, group: str) -> bool: ...

    def load_preset(self, ref: str | Path) -> bool: ...

    def save_preset(self, target: str | Path, description: str = "", *, overwrite: bool = False) -> Path: ...

    def set_title(self, preset_name: str) -> None: ...

    def window_size(self) -> tuple[int, int]: ...

    def framebuffer_size(self) -> tuple[int, int]: ...

    def force_slow_programs(self) -> None: ...
