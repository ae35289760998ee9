"""Counts of live GL objects in the current context, for leak tests (glIsProgram and its kin over a range of names)."""

from __future__ import annotations

import ctypes

_KINDS = ("Program", "Shader", "VertexArray", "Texture", "Framebuffer", "Buffer")
_functions: dict[str, ctypes._CFuncPtr] = {}


def _function(kind: str):
    if kind not in _functions:
        egl = ctypes.CDLL("libEGL.so.1")
        egl.eglGetProcAddress.restype = ctypes.c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        address = egl.eglGetProcAddress(f"glIs{kind}".encode())
        _functions[kind] = ctypes.CFUNCTYPE(ctypes.c_ubyte, ctypes.c_uint)(address)
    return _functions[kind]


def live_objects(names: int = 8192) -> dict[str, int]:
    """Kind -> how many of GL names 1..``names`` are live objects of that kind."""
    return {kind: sum(bool(_function(kind)(i)) for i in range(1, names + 1)) for kind in _KINDS}
