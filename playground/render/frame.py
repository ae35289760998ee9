"""What the passes of one frame share (:class:`Frame`), and what they use of the renderer
(:class:`FrameHost`).

The renderer (:class:`~playground.render.renderer.Renderer`) makes a :class:`Frame` at the start of each
frame and runs the passes of :func:`playground.render.passes.default_passes` over it: each publishes its
result in :attr:`Frame.textures` for the passes after it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Protocol

import moderngl

from ..gpu.passes import PassHost
from .history import Slot


class FrameHost(PassHost, Protocol):
    """The renderer as a pass of the frame sees it: the GL helpers' host, and how often the temporal
    window was reset (a pass with a history of its own restarts with it)."""

    history_resets: int


@dataclass
class Frame:
    """What the passes of one frame share: the values, sizes, uniforms and the textures published so far."""

    values: Mapping[str, Any]
    size: tuple[int, int]
    render_size: tuple[int, int]
    uniforms: dict[str, Any]
    output: moderngl.Framebuffer
    #: name -> texture, as published by the resources and the passes run so far
    textures: dict[str, Any] = field(default_factory=dict)
    #: name -> version of that texture (cached passes key on it)
    versions: dict[str, int] = field(default_factory=dict)
    #: the temporal window: this frame's slot, and per slot whether it is valid and whether it moved
    slot: Slot | None = None
    slots: list[Slot] = field(default_factory=list)
    valid: list[bool] = field(default_factory=list)
    moved: list[bool] = field(default_factory=list)
    camera: tuple = ()
