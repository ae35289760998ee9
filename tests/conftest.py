"""Shared pytest fixtures: one headless OpenGL context for the whole session.

The context is made once. Every test that asks for ``ctx`` (directly or through
``probe``) gets it checked for a pending GL error before and after it runs, as
moderngl's own ``tests/conftest.py`` does, so an error is blamed on the test
that caused it rather than on the next one.
"""

from __future__ import annotations

import os
from typing import Callable, Iterator

import moderngl
import numpy as np
import pytest

from playground.probe import context, evaluate

# pytester runs pytest inside a test (the plugin's tests); the project's own suite runs with the
# plugin loaded, as it is wherever the package is installed, so that its fixtures and hooks are
# shown to leave this suite's alone (the entry point has the module's name: one plugin either way).
pytest_plugins = ["pytester", "playground.pytest_plugin"]


@pytest.fixture(scope="session", autouse=True)
def temporary_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """Generated noise and blue noise go to a folder of this session, never the user's ~/.cache.

    Autouse and session-scoped, so it is set before any renderer or context fixture runs; set in
    ``os.environ``, so a subprocess started with the inherited environment uses it too.
    """
    folder = str(tmp_path_factory.mktemp("cache"))
    before = os.environ.get("CLOUD_PLAYGROUND_CACHE")
    os.environ["CLOUD_PLAYGROUND_CACHE"] = folder
    yield folder
    if before is None:
        os.environ.pop("CLOUD_PLAYGROUND_CACHE", None)
    else:
        os.environ["CLOUD_PLAYGROUND_CACHE"] = before


@pytest.fixture(scope="session")
def ctx_session() -> moderngl.Context:
    """The session's headless context: the one ``playground.probe`` uses by default."""
    return context()


@pytest.fixture
def ctx(ctx_session: moderngl.Context) -> Iterator[moderngl.Context]:
    """The session context, made current, with no GL error pending before or after the test."""
    context()  # current again: a CLI render or a window in an earlier test changes the current context
    assert ctx_session.error == "GL_NO_ERROR", "a GL error was pending before the test"
    yield ctx_session
    assert ctx_session.error == "GL_NO_ERROR", "the test left a GL error behind"


@pytest.fixture
def fresh():
    """A renderer of its own on the shared context, so that no other test's history is in its window."""
    from playground.pipeline import Renderer

    r = Renderer(context())
    yield r
    r.release()


@pytest.fixture
def probe(ctx: moderngl.Context) -> Callable[..., np.ndarray]:
    """``playground.probe.evaluate`` on the checked context: ``probe(expression, includes=..., **inputs)``."""

    def run(expression: str, **kwargs) -> np.ndarray:
        return evaluate(expression, ctx=ctx, **kwargs)

    return run


# ---- Window tests (playground.window): a display, an App per test, and the probes' EGL context ------------

import ctypes  # noqa: E402
import select  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
from contextlib import contextmanager  # noqa: E402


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
    """``make_app(**kwargs)``: a live :class:`playground.window.App` on the test display.

    Small, paused, without vsync and without the frame budget (playground.interactive) unless asked
    otherwise; every app is closed after the test.
    """
    monkeypatch.setenv("DISPLAY", display)
    apps = []
    with _egl_released():
        from playground.window import App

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
