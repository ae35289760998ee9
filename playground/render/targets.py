"""The renderer's render targets: one named framebuffer each, made anew when its size or format changes.

A pass that draws into a target of its own (:meth:`~playground.gpu.passes.Pass.output`) asks for it by
its name; a texture of zeros stands in for the output of a pass left out of the frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import moderngl
import numpy as np


@dataclass
class Target:
    texture: moderngl.Texture
    fbo: moderngl.Framebuffer

    def release(self) -> None:
        self.fbo.release()
        self.texture.release()


class Targets:
    """Named render targets on one context."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._targets: dict[str, Target] = {}

    def __getitem__(self, name: str) -> Target:
        return self._targets[name]

    def __contains__(self, name: str) -> bool:
        return name in self._targets

    def texture(self, size: tuple[int, int], components: int, dtype: str, filter: int = moderngl.LINEAR,
                repeat_x: bool = False, repeat_y: bool = False) -> moderngl.Texture:
        """A new texture of this format, filter and wrapping."""
        tex = self.ctx.texture(size, components, dtype=dtype)
        tex.filter = (filter, filter)
        tex.repeat_x, tex.repeat_y = repeat_x, repeat_y
        return tex

    def get(self, name: str, size: tuple[int, int], components: int, dtype: str, filter: int = moderngl.LINEAR,
            repeat_x: bool = False, repeat_y: bool = False,
            remade: Callable[[str], None] | None = None) -> moderngl.Framebuffer:
        """The framebuffer of the named target, made anew when its size or format changes (then
        ``remade(name)`` is called, after the old one was released)."""
        target = self._targets.get(name)
        if target is None or target.texture.size != size or target.texture.components != components \
                or target.texture.dtype != dtype:
            if target is not None:
                self.unbind()
                target.release()
                if remade is not None:
                    remade(name)
            tex = self.texture(size, components, dtype, filter, repeat_x, repeat_y)
            target = self._targets[name] = Target(tex, self.ctx.framebuffer([tex]))
        return target.fbo

    def empty(self) -> moderngl.Texture:
        """A 1x1 texture of zeros: what a pass left out of the frame gives the passes that read it."""
        if "empty" not in self._targets:
            self.get("empty", (1, 1), 4, "f4")
            self._targets["empty"].texture.write(np.zeros(4, np.float32).tobytes())
        return self._targets["empty"].texture

    def unbind(self) -> None:
        """Bind framebuffer 0 before releasing one: moderngl would otherwise rebind the released
        framebuffer on the next ctx.framebuffer() call (GL_INVALID_OPERATION)."""
        self.ctx.detect_framebuffer(0).use()

    def release(self) -> None:
        self.unbind()
        for target in self._targets.values():
            target.release()
        self._targets.clear()
