"""The temporal window: the last N frames of the clouds pass, one slot each, and when they still hold.

Frame k of the window (k = frame mod N) draws into slot k; the resolve averages the valid slots,
reprojecting those whose camera moved. The window forgets its frames (:meth:`TemporalWindow.reset`)
when what its frames depend on changes (:attr:`TemporalWindow.key` differs: a parameter the clouds
read, a define, the noise, the size) and, without reprojection, when the camera moves.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import moderngl

from .targets import Targets


@dataclass
class Slot:
    """One frame of the temporal window: its clouds target and the camera it saw."""

    texture: moderngl.Texture
    fbo: moderngl.Framebuffer  # attachments: the slot's texture, the shared depth texture
    camera: tuple | None = None
    call: int | None = None  # the render call that wrote it

    def release(self) -> None:
        self.fbo.release()
        self.texture.release()


@dataclass
class TemporalWindow:
    """The slots of the window, the depth texture they share, and what their frames were made of."""

    targets: Targets
    slots: list[Slot] = field(default_factory=list)
    depth: moderngl.Texture | None = None
    #: the slot of the last frame
    current: int = 0
    #: frames the last resolve averaged (1 after a reset, up to N)
    length: int = 0
    #: how often the window has been reset
    resets: int = 0
    _key: tuple | None = None
    _camera: tuple | None = None
    _calls: int = 0

    def sized(self, count: int, size: tuple[int, int]) -> list[Slot]:
        """``count`` slots at ``size`` (made anew, and so empty, on a change)."""
        if len(self.slots) != count or self.slots[0].texture.size != size:
            self.release()
            self.depth = self.targets.texture(size, 1, "f4")
            for _ in range(count):
                tex = self.targets.texture(size, 4, "f4")
                self.slots.append(Slot(tex, self.targets.ctx.framebuffer([tex, self.depth])))
        return self.slots

    def reset(self) -> None:
        """Forget the window's frames: the next frame is averaged alone."""
        for slot in self.slots:
            slot.call = None
            slot.camera = None
        self.resets += 1

    def advance(self, frame, k: int, count: int, size: tuple[int, int], key: tuple, camera: tuple,
                reproject: bool) -> None:
        """Put ``frame`` in slot k of a window of ``count`` slots at ``size``, resetting it first where
        ``key`` changed or, without ``reproject``, the ``camera`` moved; fill the frame's view of the window."""
        slots = self.sized(count, size)
        if key != self._key or (camera != self._camera and not reproject):
            self.reset()
        self._key, self._camera = key, camera
        self._calls += 1
        slot = slots[k]
        slot.camera, slot.call = camera, self._calls
        self.current = k
        frame.slot, frame.slots, frame.camera = slot, slots, camera
        frame.valid = [s.call is not None and self._calls - s.call < count for s in slots]
        frame.moved = [v and s.camera != camera for v, s in zip(frame.valid, slots)]
        self.length = sum(frame.valid)

    def forget(self) -> None:
        """Forget what the frames were made of, so that the next frame resets the window."""
        self._key = self._camera = None

    def release(self) -> None:
        if self.slots:
            self.targets.unbind()
        for slot in self.slots:
            slot.release()
        self.slots.clear()
        if self.depth is not None:
            self.depth.release()
            self.depth = None
