"""The window tests' fixtures: a display (Xvfb), an App per test, and a live window on a copy of glsl/."""

from __future__ import annotations

import ctypes
import os
import select
import shutil
import subprocess
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import pytest

from playground import GLSL_ROOT


def _in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.fixture(scope="session")
def display() -> Iterator[str]:
    """An X display for GLFW windows: $DISPLAY if set, else an Xvfb started on a free display number.

    Without Xvfb the window tests are skipped, except in CI (CI=true), where that is a failure:
    ``.ci/run`` installs it.
    """
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    binary = shutil.which("Xvfb")
    if binary is None:
        message = "Xvfb is not installed (Debian/Ubuntu: apt-get install xvfb) and DISPLAY is unset"
        if _in_ci():
            pytest.fail(message + "; .ci/run installs it")
        pytest.skip(message)
    read_fd, write_fd = os.pipe()
    # -displayfd: Xvfb picks a free display number itself and writes it to the pipe once it accepts clients.
    proc = subprocess.Popen([binary, "-displayfd", str(write_fd), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    number = b""
    while not number.endswith(b"\n"):
        ready, _, _ = select.select([read_fd], [], [], 20.0)
        chunk = os.read(read_fd, 16) if ready else b""
        if not chunk:
            proc.kill()
            pytest.fail("Xvfb did not start (no display number within 20 s)")
        number += chunk
    os.close(read_fd)
    name = f":{int(number)}"
    try:
        yield name
    finally:
        import glfw

        glfw.terminate()  # before its X server goes away
        proc.terminate()
        proc.wait(timeout=10)


def _egl():
    egl = ctypes.CDLL("libEGL.so.1")
    for fn in ("eglGetCurrentContext", "eglGetCurrentDisplay", "eglGetCurrentSurface"):
        getattr(egl, fn).restype = ctypes.c_void_p
    egl.eglGetCurrentSurface.argtypes = [ctypes.c_int]
    egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
    return egl


@contextmanager
def _egl_released() -> Iterator[None]:
    """Release the thread's EGL context (the probes') for the duration, then make it current again.

    libglvnd refuses to make a GLX context (GLFW's window) current on a thread that holds a
    current EGL context: X_GLXMakeCurrent fails with BadAccess and Xlib exits the process.
    """
    try:
        egl = _egl()
    except OSError:
        yield
        return
    state = (egl.eglGetCurrentDisplay(), egl.eglGetCurrentSurface(0x3059), egl.eglGetCurrentSurface(0x305A),
             egl.eglGetCurrentContext())  # EGL_DRAW, EGL_READ
    if state[3]:
        egl.eglMakeCurrent(state[0], None, None, None)
    try:
        yield
    finally:
        if state[3]:
            egl.eglMakeCurrent(*state)


@pytest.fixture
def make_app(display: str, monkeypatch: pytest.MonkeyPatch):
    """``make_app(**kwargs)``: a live :class:`playground.window.app.App` on the test display.

    Small, paused, without vsync and without the frame budget (playground.window.budget) unless asked
    otherwise; every app is closed after the test.
    """
    monkeypatch.setenv("DISPLAY", display)
    apps = []
    with _egl_released():
        from playground.window.app import App

        def make(**kwargs):
            kwargs.setdefault("size", (256, 160))
            kwargs.setdefault("playing", False)
            kwargs.setdefault("vsync", False)
            kwargs.setdefault("adaptive", False)  # every frame at full quality: the tests read frames back
            app = App(**kwargs)
            apps.append(app)
            return app

        try:
            yield make
        finally:
            for app in apps:
                app.close()


@pytest.fixture
def shaders(tmp_path) -> Path:
    """A copy of glsl/ that the renderer's passes compile from (the repository's files stay untouched)."""
    root = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, root)
    assert "encodeSrgb(" in (root / "render/present.frag").read_text()
    return root


@pytest.fixture
def live(make_app, shaders):
    """A small window rendering from the copied shaders, read back every frame."""
    app = make_app(glsl_root=shaders, size=(128, 80))
    app.capture = True
    app.step()
    app.step()
    return app
