"""The window's mouse and keyboard: drags move the camera or the sun, keys fly and toggle.

Input that Dear ImGui wants (a slider under the pointer, a text field with
focus) never reaches the camera.
"""

from __future__ import annotations

from typing import Callable

# imgui_bundle before glfw, as in surface.py: pyGLFW then loads the GLFW library imgui's backend uses.
from imgui_bundle import imgui  # isort: skip
import glfw  # isort: skip

from .host import WindowHost



class InputControls:
    """Reads GLFW's input once per frame and applies it to the app's camera and toggles."""

    def __init__(self, app: WindowHost) -> None:
        self.app = app
        self._drag: str | None = None
        self._last_cursor: tuple[float, float] | None = None
        self._keys_down: set[int] = set()
        self.scroll = 0.0  # wheel steps since the last frame (the scroll callback adds to it)
        #: GLFW key -> what a press of it does, for keys that other parts of the window bring (the tour's)
        self.bindings: dict[int, Callable[[], None]] = {}

    def bind(self, key: int, action: Callable[[], None]) -> None:
        """Run ``action`` once each time ``key`` goes down (not while it is held, nor while imgui has the keyboard)."""
        self.bindings[key] = action

    def on_scroll(self, dy: float) -> None:
        """The wheel's vertical steps (the window's scroll callback)."""
        self.scroll += dy

    def handle(self, dt: float) -> None:
        app, camera, window = self.app, self.app.camera, self.app.window
        io = imgui.get_io()
        x, y = glfw.get_cursor_pos(window)
        left = glfw.get_mouse_button(window, glfw.MOUSE_BUTTON_LEFT) == glfw.PRESS
        right = glfw.get_mouse_button(window, glfw.MOUSE_BUTTON_RIGHT) == glfw.PRESS
        middle = glfw.get_mouse_button(window, glfw.MOUSE_BUTTON_MIDDLE) == glfw.PRESS
        ctrl = any(glfw.get_key(window, k) == glfw.PRESS for k in (glfw.KEY_LEFT_CONTROL, glfw.KEY_RIGHT_CONTROL))
        if app.painter.active:  # the drags paint the map (playground/window/painter.py) instead
            app.painter.handle(x, y, left, right, io.want_capture_mouse)
            self._drag = None
        elif self._drag is None and not io.want_capture_mouse:
            if middle or (left and ctrl):
                self._drag = "sun"
            elif left:
                self._drag = "orbit"
            elif right:
                self._drag = "look"
        elif self._drag is not None and not (left or right or middle):
            self._drag = None
        if self._drag is not None and self._last_cursor is not None:
            dx, dy = x - self._last_cursor[0], y - self._last_cursor[1]
            if self._drag == "sun":
                camera.point_sun(x, y)
            elif (dx or dy) and self._drag == "orbit":
                camera.orbit(-0.3 * dx, 0.3 * dy)
            elif (dx or dy) and self._drag == "look":
                camera.look(-0.15 * dx, -0.15 * dy)
        self._last_cursor = (x, y)
        if self.scroll and not io.want_capture_mouse:
            camera.zoom(self.scroll)
        self.scroll = 0.0

        if io.want_capture_keyboard:
            self._keys_down.clear()
            return
        key = lambda k: glfw.get_key(window, k) == glfw.PRESS  # noqa: E731
        fast = 5.0 if key(glfw.KEY_LEFT_SHIFT) or key(glfw.KEY_RIGHT_SHIFT) else 1.0
        forward = key(glfw.KEY_W) - key(glfw.KEY_S)
        side = key(glfw.KEY_D) - key(glfw.KEY_A)
        up = key(glfw.KEY_E) - key(glfw.KEY_Q)
        if forward or side or up:
            camera.fly(forward, side, up, dt * fast)
        pressed = {k for k in (glfw.KEY_SPACE, glfw.KEY_TAB, glfw.KEY_F12, glfw.KEY_F9, glfw.KEY_F5, *self.bindings) if key(k)}
        for k in pressed - self._keys_down:
            if k in self.bindings:
                self.bindings[k]()
            elif k == glfw.KEY_SPACE:
                app.playing = not app.playing
            elif k == glfw.KEY_TAB:
                app.show_panel = not app.show_panel
            elif k == glfw.KEY_F12:
                app.screenshots.request(None, panel=fast == 1.0)  # Shift+F12: without the panel
            elif k == glfw.KEY_F9:
                app.recording.toggle(panel=fast == 1.0)  # Shift+F9: the clouds without the panel
            elif k == glfw.KEY_F5:
                app.force_slow_programs()
        self._keys_down = pressed
