"""Driving a live window in a test: the pointer, frames read back, waiting for a condition."""

import time

import numpy as np
import pytest


def move_pointer(app, x: float, y: float) -> None:
    """Move the pointer over the window: X warps it (what the camera reads), and imgui's GLFW backend gets
    the motion through its own callback (GLFW does not report a warp it made itself)."""
    import ctypes

    import glfw
    from imgui_bundle import imgui

    glfw.set_cursor_pos(app.window, x, y)
    imgui.backends.glfw_cursor_pos_callback(ctypes.cast(app.window, ctypes.c_void_p).value, x, y)


def frames(app, n: int = 1):
    app.capture = True
    for _ in range(n):
        assert app.step()
    return app.last_scene, app.last_frame


def same_image(a: np.ndarray, b: np.ndarray, tol: float = 2.0) -> bool:
    """Equal up to the frame-to-frame noise of the temporal anti-aliasing (mean difference, 0..255)."""
    return a.shape == b.shape and float(np.abs(a.astype(float) - b).mean()) < tol


def is_colour(image: np.ndarray, rgb) -> bool:
    return image is not None and bool(np.all(np.abs(image.astype(int) - rgb).max(axis=2) <= 1))


def step_until(app, condition, timeout: float) -> float:
    """Step the window until ``condition()`` holds; the seconds it took (pytest fails past ``timeout``)."""
    start = time.perf_counter()
    while True:
        app.step()
        elapsed = time.perf_counter() - start
        if condition():
            return elapsed
        if elapsed > timeout:
            pytest.fail(f"not within {timeout} s; overlay: {app.overlay_lines()}")
