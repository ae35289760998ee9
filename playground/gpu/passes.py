"""Passes: the frame is an ordered list of fragment passes, each a small object.

A :class:`Pass` names its fragment shader, the textures it reads (its
``inputs``: sampler uniform -> the name of a texture another pass published,
or a resource such as the noise volumes), its target (format and a size rule)
and the defines it depends on. :class:`~playground.render.renderer.Renderer` runs the
list in order; each pass publishes its target's texture under its own name for
the passes after it.

A pass declared ``cached`` (a look-up table) runs again only when what it
reads changed: its program (a hot reload, a define), the values of the
uniforms its program uses, the versions of its inputs, or its size. Its
:attr:`Pass.runs` counts the times it ran. A pass talks to the renderer that runs it through
:class:`PassHost` alone.

Adding a term to the frame is one GLSL file and one declaration::

    Pass("ground", "render/ground.frag", inputs={"u_shadowMap": "shadow"},
         size=Size.OUTPUT, components=4)

:class:`ProgramState` holds what the pipeline keeps per linked program (its
vertex array, the uniform values last sent); it is keyed by the program object
and dropped with it, so hot reloads leave nothing behind.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Hashable, Mapping, Protocol

import moderngl

from .sources import ShaderError
from ..files import display_path

_UNSET = object()
#: The vertex shader of a pass that names none: the full-screen triangle.
FULLSCREEN_VERTEX = "common/fullscreen.vert"

#: GL type enum -> (scalar kind, components) for the uniform types the pipeline sets.
_GL_TYPES = {
    0x1406: ("f", 1), 0x8B50: ("f", 2), 0x8B51: ("f", 3), 0x8B52: ("f", 4),    # float, vec2..4
    0x1404: ("i", 1), 0x8B53: ("i", 2), 0x8B54: ("i", 3), 0x8B55: ("i", 4),    # int, ivec2..4
    0x1405: ("i", 1), 0x8DC6: ("i", 2), 0x8DC7: ("i", 3), 0x8DC8: ("i", 4),    # uint, uvec2..4
    0x8B56: ("b", 1), 0x8B57: ("b", 2), 0x8B58: ("b", 3), 0x8B59: ("b", 4),    # bool, bvec2..4
    0x8B5A: ("f", 4), 0x8B5B: ("f", 9), 0x8B5C: ("f", 16),                       # mat2, mat3, mat4
    0x8B65: ("f", 6), 0x8B66: ("f", 8), 0x8B67: ("f", 6), 0x8B68: ("f", 12),    # mat2x3, mat2x4, mat3x2, mat3x4
    0x8B69: ("f", 8), 0x8B6A: ("f", 12),                                         # mat4x2, mat4x3
}
#: The matrix types' names (a value of theirs is a flat tuple of floats, column by column).
_MATRIX_NAMES = {0x8B5A: "mat2", 0x8B5B: "mat3", 0x8B5C: "mat4", 0x8B65: "mat2x3", 0x8B66: "mat2x4",
                 0x8B67: "mat3x2", 0x8B68: "mat3x4", 0x8B69: "mat4x2", 0x8B6A: "mat4x3"}
#: Sampler types (sampler1D..samplerCubeShadow, isampler*, usampler*, sampler2DArray...).
#: The cloud model's textures, as every pass that evaluates the density binds them (sampler -> texture).
CLOUD_MODEL_INPUTS = {"u_baseNoise": "noise.base", "u_detailNoise": "noise.detail", "u_curlNoise": "noise.curl",
                      "u_weatherMap": "weather_map"}

SAMPLERS = _SAMPLERS = set(range(0x8B5D, 0x8B65)) | set(range(0x8DC0, 0x8DD8)) | {0x9108, 0x9109, 0x910A, 0x910B, 0x910C, 0x910D}


def _shape(value: Any) -> tuple[str, int]:
    """(scalar kind, components) of a value as the pipeline sends it."""
    if isinstance(value, bool):
        return "b", 1
    if isinstance(value, int):
        return "i", 1
    if isinstance(value, float):
        return "f", 1
    items = list(value)
    kinds = {_shape(v)[0] for v in items}
    return ("f" if "f" in kinds else kinds.pop() if kinds else "f"), len(items)


def check_uniform(member: moderngl.Uniform, value: Any, where: str) -> None:
    """Raise :class:`ShaderError` unless ``value`` fits the uniform as the linked program declares it.

    The host sends each uniform with the type the schema (or the pass) gives it;
    a shader that declares another type (an edit turning ``int`` into ``ivec2``)
    is refused with one message instead of failing inside moderngl.
    """
    gl_type = member.gl_type
    if isinstance(value, list):  # a uniform array: its elements must fit
        if member.array_length < 1:
            raise ShaderError(f"{where}: uniform {member.name} is not an array in the shader, "
                              "but the host sets an array")
        for item in value[:1]:
            check_uniform_element(member.name, gl_type, item, where)
        return
    if member.array_length > 1:
        raise ShaderError(f"{where}: uniform {member.name} is an array of {member.array_length} in the shader, "
                          "but the host sets one value")
    check_uniform_element(member.name, gl_type, value, where)


def check_uniform_element(name: str, gl_type: int, value: Any, where: str) -> None:
    kind, size = _shape(value)
    if gl_type in _SAMPLERS:
        ok = kind in ("i", "b") and size == 1
        declared = "a sampler"
    elif gl_type in _GL_TYPES:
        want_kind, want_size = _GL_TYPES[gl_type]
        # GL converts freely between int and bool uniforms, and an int value into a float uniform.
        ok = size == want_size and (want_kind == kind or want_kind == "b" or (want_kind == "f" and kind in "ib")
                                    or (want_kind == "i" and kind == "b"))
        declared = _MATRIX_NAMES.get(gl_type) or _glsl_type_name(want_kind, want_size)
    else:
        ok, declared = False, f"of GL type 0x{gl_type:04X}"
    if not ok:
        raise ShaderError(f"{where}: uniform {name} is {declared} in the shader, but the host sets "
                          f"{_glsl_type_name(kind, size)} (the schema's type; change the shader back or the schema)")


def _glsl_type_name(kind: str, size: int) -> str:
    base = {"f": "float", "i": "int", "b": "bool"}[kind]
    if size == 1:
        return base
    return {"f": "vec", "i": "ivec", "b": "bvec"}[kind] + str(size)


@dataclass
class ProgramState:
    """What the pipeline keeps for one linked program: its vertex array and the uniforms last sent."""

    program: moderngl.Program
    vao: moderngl.VertexArray
    sent: dict[str, Any] = field(default_factory=dict)
    #: names of the schema's uniforms the program reads (filled on first use by the pipeline)
    uses: tuple[str, ...] | None = None
    #: names of the frame's uniforms it reads, schema's and built-in (what a cached pass keys on)
    reads: tuple[str, ...] | None = None
    #: its sampler uniforms (each must be bound by the pass)
    samplers: tuple[str, ...] | None = None

    def release(self) -> None:
        self.vao.release()


class ProgramStates:
    """Per-program state keyed by the program object; :meth:`prune` drops the states of released programs."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._states: dict[int, ProgramState] = {}

    def __len__(self) -> int:
        return len(self._states)

    def get(self, program: moderngl.Program) -> ProgramState:
        state = self._states.get(id(program))
        if state is None or state.program is not program:
            # A program of the same id() was released and its id reused: its state goes with it.
            if state is not None:
                state.release()
            state = self._states[id(program)] = ProgramState(program, self.ctx.vertex_array(program, []))
        return state

    def prune(self, live: list[moderngl.Program]) -> None:
        """Release the states of programs that are no longer live (a hot reload replaced them)."""
        keep = {id(p) for p in live}
        for key in [k for k, s in self._states.items() if k not in keep or s.program not in live]:
            self._states.pop(key).release()

    def clear(self) -> None:
        for state in self._states.values():
            state.release()
        self._states.clear()


def draw(states: ProgramStates, program: moderngl.Program, uniforms: Mapping[str, Any], where: str,
         geometry: tuple[int, int] = (moderngl.TRIANGLES, 3)) -> None:
    """Draw ``geometry`` (a primitive and a vertex count: the full-screen triangle) with ``program``,
    sending only the uniforms it has and that changed."""
    state = states.get(program)
    sent = state.sent
    for name, value in uniforms.items():
        if sent.get(name, _UNSET) == value:
            continue
        member = program.get(name, None)
        if member is not None:
            check_uniform(member, value, where)
            if isinstance(value, list):
                # The linker keeps only the part of a uniform array the shader reads.
                member.value = value[0] if member.array_length == 1 else value[:member.array_length]
            else:
                member.value = value
        sent[name] = value
    state.vao.render(geometry[0], vertices=geometry[1])


def check_program(program: moderngl.Program, uniforms: Mapping[str, Any], where: str) -> None:
    """Refuse a program whose declared uniforms do not fit the values the host sends (see :func:`check_uniform`)."""
    for name, value in uniforms.items():
        member = program.get(name, None)
        if isinstance(member, moderngl.Uniform):
            check_uniform(member, value, where)


class PassHost(Protocol):
    """What a pass uses of the renderer that runs it: its context, a named target of its own, and one
    timed draw of its program."""

    ctx: moderngl.Context
    #: the shader library the passes compile from
    glsl_root: Path

    def target(self, name: str, size: tuple[int, int], components: int, dtype: str, filter: int = moderngl.LINEAR,
               repeat_x: bool = False, repeat_y: bool = False) -> moderngl.Framebuffer: ...

    def draw_pass(self, p: "Pass", program: moderngl.Program, uniforms: Mapping[str, Any],
                  fbo: moderngl.Framebuffer) -> None: ...


class Size:
    """Size rules of a pass's target."""

    OUTPUT = "output"   # the output frame's size
    RENDER = "render"   # the clouds pass's size (the output's, or half or quarter of it)
    ROWS = "rows"       # the output's width and the clouds pass's height (a separable upsample's first pass)


@dataclass
class Pass:
    """One fragment pass of the frame.

    Parameters
    ----------
    name : the pass's name; its target's texture is published under it.
    fragment : its fragment shader, relative to the glsl root.
    inputs : sampler uniform -> name of a published texture (another pass, or
        a resource the renderer publishes: ``noise.base``, ``noise.detail``,
        ``noise.weather``, ``noise.curl``, ``blue_noise``).
    size : :attr:`Size.OUTPUT`, :attr:`Size.RENDER`, a fixed (width, height), or
        a function of the values giving one.
    components, dtype : the target's texture format.
    cached : run only when what the pass reads changed (a look-up table).
    defines : a function of the values giving the pass's own extra defines.
    enabled : a function of the values: False leaves the pass out of the frame
        (and its published texture is what it last was, if any).
    filter : the target texture's filter (LINEAR or NEAREST).
    repeat_x : the target wraps horizontally (an azimuth).
    repeat_y : the target wraps vertically too (a tiling map).
    schema_defines : the schema's defines the shader reads (None: all of them). A pass that names them
        keeps one program, and so its cached result, when another define changes.
    vertex : its vertex shader, relative to the glsl root (None: the full-screen triangle's); a pass
        that names one gives what it draws (:meth:`geometry`).
    """

    name: str
    fragment: str
    inputs: Mapping[str, str] = field(default_factory=dict)
    size: Any = Size.OUTPUT
    components: int = 4
    dtype: str = "f4"
    cached: bool = False
    defines: Callable[[Mapping[str, Any]], Mapping[str, int]] | None = None
    enabled: Callable[[Mapping[str, Any]], bool] | None = None
    filter: int = moderngl.LINEAR
    repeat_x: bool = False
    repeat_y: bool = False
    schema_defines: tuple[str, ...] | None = None
    vertex: str | None = None
    #: times the pass has run (a cached pass: times its inputs changed)
    runs: int = field(default=0, init=False)
    #: version of its published texture, counted up on each run (what cached passes after it key on)
    version: int = field(default=0, init=False)
    _key: Hashable = field(default=None, init=False, repr=False)

    def target_size(self, frame) -> tuple[int, int]:
        if self.size == Size.OUTPUT:
            return tuple(frame.size)
        if self.size == Size.RENDER:
            return tuple(frame.render_size)
        if self.size == Size.ROWS:
            return (frame.size[0], frame.render_size[1])
        if callable(self.size):
            return tuple(self.size(frame.values))
        return tuple(self.size)

    def geometry(self, size: tuple[int, int]) -> tuple[int, int]:
        """The primitive and the vertex count of one draw into a target of ``size``: the full-screen
        triangle's."""
        return moderngl.TRIANGLES, 3

    def is_enabled(self, values: Mapping[str, Any]) -> bool:
        return self.enabled is None or bool(self.enabled(values))

    def extra_defines(self, values: Mapping[str, Any], frame=None) -> dict[str, int]:
        """The pass's own defines, beside the schema's."""
        return dict(self.defines(values)) if self.defines else {}

    def program_defines(self, schema_defines: Mapping[str, int], extra: Mapping[str, int]) -> dict[str, int]:
        """The defines the pass's program is compiled with: the schema's (those of :attr:`schema_defines`
        where it names them), then the pass's own ``extra`` (:meth:`extra_defines`)."""
        if self.schema_defines is not None:
            schema_defines = {name: schema_defines[name] for name in self.schema_defines}
        return {**schema_defines, **extra}

    def uses(self, shader: str) -> bool:
        """Whether the pass compiles ``shader`` (a path relative to the glsl root) as a stage of its program."""
        return shader in (self.fragment, self.vertex or FULLSCREEN_VERTEX)

    def keyed(self, name: str) -> bool:
        """For a cached pass: whether a change of the uniform ``name``, which its program reads, makes it run
        again (default: every one; a pass that shares its program with another leaves out the other's)."""
        return True

    def extra_uniforms(self, renderer: PassHost, frame, first_unit: int) -> dict[str, Any]:
        """Uniforms of the pass's own, beside the schema's and the frame's; texture units from ``first_unit`` are free."""
        return {}

    def output(self, renderer: PassHost, frame) -> moderngl.Framebuffer:
        """The framebuffer the pass draws into (default: its own target, kept between frames)."""
        return renderer.target(self.name, self.target_size(frame), self.components, self.dtype,
                               self.filter, self.repeat_x, self.repeat_y)

    def execute(self, renderer: PassHost, frame, program: moderngl.Program, uniforms: Mapping[str, Any],
                fbo: moderngl.Framebuffer) -> None:
        """Draw the pass into ``fbo`` once (a pass that steps a state draws as often as it needs)."""
        renderer.draw_pass(self, program, uniforms, fbo)

    def publish(self, frame, fbo: moderngl.Framebuffer) -> None:
        """Make the pass's result an input of the passes after it, under its name."""
        frame.textures[self.name] = fbo.color_attachments[0]

    def needs_run(self, key: Hashable) -> bool:
        """For a cached pass: whether ``key`` (what it reads now) differs from its last run's."""
        return not self.cached or key != self._key

    def ran(self, key: Hashable) -> None:
        self._key = key
        self.runs += 1
        self.version += 1

    def forget(self) -> None:
        """Make a cached pass run again on the next frame (its target was released)."""
        self._key = None

    def release(self) -> None:
        """Release what the pass holds of its own (the renderer releases the targets it made)."""

    def where(self, glsl_root) -> str:
        return display_path(glsl_root / self.fragment)
