"""Headless OpenGL contexts: EGL (surfaceless, the default) or OSMesa (the fallback).

Every shader targets ``#version 330 core``; both backends ask for at least 3.3
core. When neither can be made, the error names the missing system library and
the package that provides it, in one line.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from contextlib import contextmanager
from typing import Iterator

import moderngl

from ..errors import PlaygroundError

BACKENDS = ("egl", "osmesa")

_HINTS = {
    "egl": "libEGL.so.1 with a Mesa driver (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)",
    "osmesa": "libOSMesa.so (Debian/Ubuntu: apt-get install libosmesa6)",
}

# osmesa.h
_OSMESA_FORMAT = 0x22
_OSMESA_RGBA = 0x1908
_OSMESA_DEPTH_BITS = 0x30
_OSMESA_PROFILE = 0x33
_OSMESA_CORE_PROFILE = 0x34
_OSMESA_CONTEXT_MAJOR_VERSION = 0x36
_OSMESA_CONTEXT_MINOR_VERSION = 0x37
_GL_UNSIGNED_BYTE = 0x1401


class _OSMesaLoader:
    """A moderngl loader over an OSMesa 3.3 core context (glcontext has no OSMesa backend)."""

    def __init__(self) -> None:
        name = ctypes.util.find_library("OSMesa")
        for candidate in ([name] if name else []) + ["libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"]:
            try:
                lib = ctypes.CDLL(candidate)
                break
            except OSError:
                continue
        else:
            raise OSError("libOSMesa not found")
        self._lib = lib
        lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        attribs = (ctypes.c_int * 11)(
            _OSMESA_FORMAT, _OSMESA_RGBA, _OSMESA_DEPTH_BITS, 24,
            _OSMESA_PROFILE, _OSMESA_CORE_PROFILE,
            _OSMESA_CONTEXT_MAJOR_VERSION, 3, _OSMESA_CONTEXT_MINOR_VERSION, 3, 0,
        )
        self._ctx = lib.OSMesaCreateContextAttribs(attribs, None)
        if not self._ctx:
            raise OSError("OSMesaCreateContextAttribs gave no 3.3 core context")
        # The default framebuffer is never drawn to (all passes use FBOs), so a 1x1 buffer will do.
        self._buffer = (ctypes.c_ubyte * 4)()
        if not lib.OSMesaMakeCurrent(self._ctx, self._buffer, _GL_UNSIGNED_BYTE, 1, 1):
            raise OSError("OSMesaMakeCurrent failed")

    def load_opengl_function(self, name: str) -> int:
        return self._lib.OSMesaGetProcAddress(name.encode()) or 0

    def release(self) -> None:
        if self._ctx:
            self._lib.OSMesaDestroyContext(self._ctx)
            self._ctx = None


def unbind(ctx: moderngl.Context) -> None:
    """Bind the default framebuffer, so that releasing the one in use leaves no dangling binding
    (moderngl would rebind the deleted object on the next framebuffer call)."""
    ctx.detect_framebuffer(0).use()


def create_context(backend: str = "egl") -> moderngl.Context:
    """Create a headless OpenGL 3.3+ core context.

    Parameters
    ----------
    backend : {"egl", "osmesa"}
        EGL uses the surfaceless platform (Mesa llvmpipe without a GPU, the
        vendor driver with one); OSMesa is Mesa's off-screen software renderer.

    Raises
    ------
    PlaygroundError
        When the backend's library is missing or gives no 3.3 core context.
    """
    if backend not in BACKENDS:
        raise PlaygroundError(f"--backend: unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    try:
        if backend == "egl":
            ctx = moderngl.create_standalone_context(backend="egl", require=330)
        else:
            loader = _OSMesaLoader()
            moderngl.init_context(loader=loader)
            ctx = moderngl.get_context()
            ctx.extra = {"loader": loader}  # keep the OSMesa context alive with the moderngl one
    except Exception as exc:  # moderngl and glcontext raise bare Exceptions here
        raise PlaygroundError(
            f"cannot create an OpenGL 3.3 core context with {backend.upper()} ({exc}); it needs {_HINTS[backend]}"
        ) from None
    if ctx.version_code < 330:
        raise PlaygroundError(f"{backend.upper()} gave OpenGL {ctx.version_code / 100:.1f}; OpenGL 3.3 core is required")
    return ctx


@contextmanager
def headless_context(backend: str = "egl") -> Iterator[moderngl.Context]:
    """A headless context for one job (a render, a bench), released at the end.

    Creating a context makes it current; releasing it leaves none current, so a
    long-lived context made before (the probes') must be made current again
    (:func:`playground.probe.context` does).
    """
    ctx = create_context(backend)
    try:
        yield ctx
    finally:
        loader = ctx.extra.get("loader") if isinstance(ctx.extra, dict) else None
        ctx.release()
        if loader is not None:
            loader.release()


_OBJECT_KINDS = ("Program", "Shader", "VertexArray", "Texture", "Framebuffer", "Buffer")


def live_objects(ctx: moderngl.Context, names: int = 65536) -> dict[str, int]:
    """Kind -> how many of GL names 1..``names`` are live objects of that kind in ``ctx`` (current),
    counted with glIsProgram and its kin: what leak tests and ``benchmarks/reload_leaks.py`` watch."""
    loader = getattr(getattr(ctx, "mglo", None), "_context", None)
    load = getattr(loader, "load_opengl_function", None)
    if load is None:
        raise PlaygroundError("live_objects: this moderngl context exposes no GL loader")
    counts = {}
    for kind in _OBJECT_KINDS:
        is_kind = ctypes.CFUNCTYPE(ctypes.c_ubyte, ctypes.c_uint)(load(f"glIs{kind}"))
        counts[kind] = sum(bool(is_kind(i)) for i in range(1, names + 1))
    return counts
