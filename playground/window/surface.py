"""The window's surface: a GLFW window with an OpenGL 3.3 core context, Dear ImGui on it, and the blit
that shows the scene.

:class:`Surface` is everything the live window asks of the operating system and of ImGui's backends:
opening the window (forward-compatible 3.3 core, so that macOS works), making its contexts current
each frame, ImGui's frame, putting a scene texture on the framebuffer, reading the framebuffer back,
swapping and closing. :class:`~playground.window.app.App` drives it; nothing here knows the clouds.
"""

from __future__ import annotations

import ctypes
import os
from typing import Callable

import numpy as np

# imgui_bundle before glfw: importing it points pyGLFW at the GLFW library that imgui's own GLFW
# backend is linked to, so that both see one GLFW state (and one window list).
from imgui_bundle import imgui, implot  # isort: skip
import glfw  # isort: skip
import moderngl

from ..errors import PlaygroundError

# The scene texture to the window: a full-screen triangle. Kept apart from glsl/ so that an edit
# there can never break the window's own drawing.
_BLIT_VERTEX = """
#version 330 core
out vec2 v_uv;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""
_BLIT_FRAGMENT = """
#version 330 core
uniform sampler2D u_image;
in vec2 v_uv;
out vec4 o_color;
void main() { o_color = vec4(texture(u_image, v_uv).rgb, 1.0); }
"""


def _check_glfw_library() -> None:
    """pyGLFW must use imgui_bundle's GLFW library, or imgui's backend would not know the window."""
    wanted = os.environ.get("PYGLFW_LIBRARY")
    loaded = getattr(getattr(glfw, "_glfw", None), "_name", None)
    if wanted and loaded and os.path.realpath(wanted) != os.path.realpath(loaded):
        raise PlaygroundError(
            f"glfw was imported before imgui_bundle and loaded {loaded}; import playground.window.surface "
            "(or imgui_bundle) first so that both use one GLFW library")


class Surface:
    """A GLFW window with a moderngl context and ImGui's contexts on it.

    Parameters
    ----------
    size : window size in screen coordinates.
    title : the window's title.
    vsync : wait for the display's refresh in :meth:`swap`.
    on_scroll : called with the wheel's vertical steps (installed before ImGui's backend, which chains to it).
    """

    def __init__(self, size: tuple[int, int], title: str, vsync: bool, on_scroll: Callable[[float], None]) -> None:
        _check_glfw_library()
        if not glfw.init():
            raise PlaygroundError("cannot initialise GLFW (is there a display?); "
                                  "use 'playground render' to render headless to a PNG")
        glfw.default_window_hints()
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)  # macOS only gives core 3.2+ this way
        glfw.window_hint(glfw.DOUBLEBUFFER, True)
        self.window = glfw.create_window(int(size[0]), int(size[1]), title, None, None)
        if not self.window:
            raise PlaygroundError("cannot open a window with an OpenGL 3.3 core context "
                                  "(the driver may be too old); 'playground render' works headless")
        glfw.make_context_current(self.window)
        glfw.swap_interval(1 if vsync else 0)
        glfw.set_scroll_callback(self.window, lambda window, dx, dy: on_scroll(dy))
        self.ctx = moderngl.create_context(require=330)
        self._blit = self.ctx.program(vertex_shader=_BLIT_VERTEX, fragment_shader=_BLIT_FRAGMENT)
        self._blit_vao = self.ctx.vertex_array(self._blit, [])
        self._imgui = imgui.create_context()
        self._implot = implot.create_context()
        imgui.get_io().set_ini_filename(None)  # the panel's layout is not saved between runs
        imgui.backends.glfw_init_for_opengl(self.address, True)
        imgui.backends.opengl3_init("#version 330")
        self._closed = False

    @property
    def address(self) -> int:
        """The GLFW window as the address ImGui's backend takes."""
        return ctypes.cast(self.window, ctypes.c_void_p).value

    @property
    def should_close(self) -> bool:
        return self._closed or bool(glfw.window_should_close(self.window))

    def make_current(self) -> None:
        """This window's GL context and ImGui's contexts current, then its events polled."""
        glfw.make_context_current(self.window)
        imgui.set_current_context(self._imgui)
        implot.set_current_context(self._implot)

    def framebuffer_size(self) -> tuple[int, int]:
        """The window's framebuffer in pixels; (0, 0) when minimised."""
        if glfw.get_window_attrib(self.window, glfw.ICONIFIED):
            return (0, 0)
        w, h = glfw.get_framebuffer_size(self.window)
        return int(w), int(h)

    def window_size(self) -> tuple[int, int]:
        w, h = glfw.get_window_size(self.window)
        return int(w), int(h)

    def set_title(self, title: str) -> None:
        glfw.set_window_title(self.window, title)

    def new_frame(self) -> None:
        """ImGui's frame begins (call after the events were polled)."""
        imgui.backends.opengl3_new_frame()
        imgui.backends.glfw_new_frame()
        imgui.new_frame()

    def blit(self, texture: moderngl.Texture | None, size: tuple[int, int]) -> None:
        """The scene texture over the whole framebuffer of ``size`` (black when there is none yet)."""
        screen = self.ctx.screen
        screen.use()
        self.ctx.viewport = (0, 0, *size)
        if texture is None:
            screen.clear(0.0, 0.0, 0.0, 1.0, viewport=(0, 0, *size))
            return
        self.ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        texture.use(0)
        self._blit["u_image"] = 0
        self._blit_vao.render(moderngl.TRIANGLES, vertices=3)

    def render_imgui(self) -> None:
        """ImGui's frame drawn over what the framebuffer holds."""
        imgui.render()
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())

    def read_screen(self) -> np.ndarray:
        """The window's framebuffer (back buffer, as drawn so far) as (h, w, 3) uint8, top row first."""
        w, h = self.framebuffer_size()
        data = self.ctx.screen.read(viewport=(0, 0, w, h), components=3, alignment=1)
        # moderngl selects GL_COLOR_ATTACHMENT0 as the read buffer even for the default framebuffer,
        # which GL refuses (GL_INVALID_OPERATION) while reading the back buffer all the same: drop it.
        self.ctx.error
        return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()

    def swap(self) -> None:
        glfw.swap_buffers(self.window)

    def close(self, release: Callable[[], None]) -> None:
        """Shut ImGui down, ``release`` what lives on the context (with it current), and destroy the window."""
        if self._closed:
            return
        self._closed = True
        self.make_current()
        imgui.backends.opengl3_shutdown()
        imgui.backends.glfw_shutdown()
        implot.destroy_context(self._implot)
        imgui.destroy_context(self._imgui)
        release()
        self._blit_vao.release()
        self._blit.release()
        glfw.destroy_window(self.window)
