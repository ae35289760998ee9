"""Pixel probes: evaluate a GLSL expression once per pixel and read the results into numpy.

This is how the tests check the shader library against numpy references, and
how users unit-test their own GLSL headless::

    from playground.probe import evaluate
    p = evaluate("phaseHenyeyGreenstein(mu, 0.8)", includes=["lighting/phase.glsl"],
                 mu=np.linspace(-1, 1, 101))

Each keyword becomes a ``float`` of that name in the expression: a scalar is a
uniform, a 1-D array is read per pixel from a float32 texture (all arrays one
length). The expression is written to a float32 framebuffer, one pixel per input.
The schema's generated ``params.glsl`` is available to includes, so model code
can be probed with ``uniforms=`` and ``textures=`` set as the renderer sets them.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path
from typing import Any, Iterable, Mapping

import moderngl
import numpy as np

from . import GLSL_ROOT, schema
from .errors import PlaygroundError
from .gpu.context import unbind
from .gpu.programs import compile_program



_WIDTH = 1024  # pixels per row of the probe framebuffer
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_context: moderngl.Context | None = None


def context() -> moderngl.Context:
    """The shared headless context the probes use (EGL), made on first use and made current."""
    global _context
    if _context is None:
        from .gpu.context import create_context

        _context = create_context("egl")
    # Current again each time: a context made or released since (a CLI render in the same process,
    # a window) changes which context the thread's GL calls reach.
    _context.__enter__()
    return _context


def _source(expression: str, includes: Iterable[str], arrays: list[str], scalars: list[str]) -> str:
    lines = ["#version 330 core"]
    lines += [f'#include "{inc}"' for inc in includes]
    lines += [f"uniform sampler2D u_probe_{n};" for n in arrays]
    lines += [f"uniform float {n};" for n in scalars]
    lines += [
        "layout(location = 0) out vec4 o_value;",
        "layout(location = 1) out vec4 o_width;",
        "vec4 probePack(float v) { return vec4(v, 0.0, 0.0, 0.0); }",
        "vec4 probePack(vec2 v) { return vec4(v, 0.0, 0.0); }",
        "vec4 probePack(vec3 v) { return vec4(v, 0.0); }",
        "vec4 probePack(vec4 v) { return v; }",
        "float probeWidth(float v) { return 1.0; }",
        "float probeWidth(vec2 v) { return 2.0; }",
        "float probeWidth(vec3 v) { return 3.0; }",
        "float probeWidth(vec4 v) { return 4.0; }",
        "void main() {",
        "    ivec2 probePixel = ivec2(gl_FragCoord.xy);",
    ]
    lines += [f"    float {n} = texelFetch(u_probe_{n}, probePixel, 0).r;" for n in arrays]
    lines += [
        "#line 1 0",
        f"    o_value = probePack({expression});",
        f"    o_width = vec4(probeWidth({expression}));",
        "}",
    ]
    return "\n".join(lines) + "\n"


def evaluate(
    expression: str,
    *,
    includes: Iterable[str] = (),
    include_dirs: Iterable[str | Path] = (),
    ctx: moderngl.Context | None = None,
    uniforms: Mapping[str, Any] | None = None,
    textures: Mapping[str, moderngl.Texture | moderngl.Texture3D] | None = None,
    defines: Mapping[str, object] | None = None,
    **inputs: float | np.ndarray,
) -> np.ndarray:
    """Evaluate a GLSL ``float`` or ``vecK`` expression once per input.

    Parameters
    ----------
    expression : GLSL expression; may call functions from ``includes`` and use
        each input by its keyword name.
    includes : files to ``#include``, relative to an ``include_dirs`` entry or
        to the glsl root.
    include_dirs : extra shader roots, searched before the glsl root.
    ctx : the context to use; by default a shared EGL context.
    uniforms : values of uniforms the included code declares, by GLSL name
        (e.g. ``schema.uniforms(values)``); names the program lacks are skipped.
    textures : textures for sampler uniforms, by GLSL name.
    defines : ``#define`` values (e.g. ``schema.defines(values)``, or the third item
        of :meth:`playground.render.renderer.Renderer.bindings`).
    **inputs : scalars (bound as uniforms) or 1-D arrays of one common length n
        (read per pixel). With no array input, n is 1.

    Returns
    -------
    numpy.ndarray
        float32, shape (n,) for a float expression, (n, k) for a vecK.
    """
    ctx = ctx or context()
    arrays, scalars, n = [], [], None
    for name, value in inputs.items():
        if not _IDENT.match(name):
            raise PlaygroundError(f"probe input {name!r} is not a GLSL identifier")
        value = np.asarray(value, dtype=np.float32)
        if value.ndim == 0:
            scalars.append(name)
        elif value.ndim == 1:
            if n is not None and len(value) != n:
                raise PlaygroundError(f"probe input {name!r} has length {len(value)}; the other arrays have {n}")
            n = len(value)
            arrays.append(name)
        else:
            raise PlaygroundError(f"probe input {name!r} must be a scalar or a 1-D array, got shape {value.shape}")
    n = 1 if n is None else n
    if n == 0:
        raise PlaygroundError("probe inputs are empty arrays")
    width = min(n, _WIDTH)
    height = -(-n // width)

    with tempfile.TemporaryDirectory() as tmp:
        frag = Path(tmp) / "probe.frag"
        frag.write_text(_source(expression, includes, arrays, scalars))
        program, _ = compile_program(ctx, GLSL_ROOT / "common/fullscreen.vert", frag,
                                     roots=[Path(d) for d in include_dirs],
                                     virtual={"params.glsl": schema.params_glsl()}, defines=defines)

    input_textures, objects = [], []
    try:
        for unit, name in enumerate(arrays):
            data = np.zeros(width * height, np.float32)
            data[:n] = np.asarray(inputs[name], np.float32)
            tex = ctx.texture((width, height), 1, data.tobytes(), dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.use(unit)
            input_textures.append(tex)
            if f"u_probe_{name}" in program:  # an input the expression ignores is optimised away
                program[f"u_probe_{name}"] = unit
        for name in scalars:
            if name in program:
                program[name] = float(inputs[name])
        for name, value in (uniforms or {}).items():
            member = program.get(name, None)
            if member is not None:
                member.value = value
        for unit, (name, tex) in enumerate((textures or {}).items(), start=len(arrays)):
            tex.use(unit)
            if name in program:
                program[name] = unit
        value_tex = ctx.texture((width, height), 4, dtype="f4")
        width_tex = ctx.texture((width, height), 4, dtype="f4")
        fbo = ctx.framebuffer([value_tex, width_tex])
        vao = ctx.vertex_array(program, [])
        objects += [value_tex, width_tex, fbo, vao, program]
        fbo.use()
        fbo.viewport = (0, 0, width, height)
        vao.render(moderngl.TRIANGLES, vertices=3)
        values = np.frombuffer(fbo.read(components=4, dtype="f4", attachment=0), np.float32)
        k = int(np.frombuffer(fbo.read(viewport=(0, 0, 1, 1), components=4, dtype="f4", attachment=1), np.float32)[0])
    finally:
        unbind(ctx)
        if any(isinstance(tex, moderngl.Sampler) for tex in (textures or {}).values()):
            ctx.clear_samplers(len(arrays), len(arrays) + len(textures))  # a sampler object outlives the draw
        for obj in input_textures + objects:
            obj.release()
    values = values.reshape(-1, 4)[:n, :k]
    return values[:, 0].copy() if k == 1 else values.copy()
