"""The generated ``params.glsl`` that every shader includes: the schema's uniforms, its choices' constants,
the derived uniforms and the built-in per-frame uniforms. The host and the shaders agree on these
names because both come from here."""

from __future__ import annotations

from .catalog import GROUPS, PARAMS
from .param import Param
from .values import DERIVED_UNIFORMS


def choice_constant(param: Param, choice: str) -> str:
    return f"{param.glsl_name if param.kind == 'define' else param.name.upper()}_{choice.upper().replace('-', '_')}"


def glsl_declarations() -> str:
    """The generated ``params.glsl``: every uniform and the constants of every choice."""
    lines = ["// Generated from playground/schema: the schema's uniforms and choice constants."]
    for group in GROUPS:
        members = [p for p in PARAMS if p.group == group and p.kind in ("uniform", "define")]
        if not members:
            continue
        lines.append(f"\n// ---- {group} ----")
        for p in members:
            if p.type == "choice":
                lines += [f"#define {choice_constant(p, c)} {i}" for i, c in enumerate(p.choices)]
            if p.kind == "define" and p.type == "int":
                # A count the shaders use as a number: its default where no define gives it (a probe
                # of a function without the frame's defines); a switch left out reads as 0 in #if.
                lines += [f"#ifndef {p.glsl_name}", f"#define {p.glsl_name} {p.default}  // {p.doc}", "#endif"]
            if p.kind == "uniform":
                unit = f" [{p.unit}]" if p.unit else ""
                lines.append(f"uniform {p.glsl_type} {p.glsl_name};  // {p.doc}{unit}")
    lines.append("\n// ---- derived from the parameters (schema.DERIVED_UNIFORMS) ----")
    lines += [f"uniform {kind} {name};  // {doc}" for kind, name, _, doc in DERIVED_UNIFORMS]
    return "\n".join(lines) + "\n"


#: Built-in per-frame uniforms, declared beside the schema's in the generated params.glsl.
BUILTINS = """
// ---- built-in, per frame ----
uniform float u_time;        // seconds since the start [s]
uniform vec3 u_windOffset;   // the wind's drift at u_time [m] (playground/world/wind.py)
uniform vec2 u_resolution;   // size of the output frame [px]
uniform vec2 u_targetSize;   // size of the target the pass draws into [px]
uniform int u_frame;         // frame counter
uniform float u_renderScale; // output pixels per clouds-pass pixel along each side (1, 2 or 4)
uniform int u_taaFrames;     // N, frames of the temporal window
uniform int u_taaIndex;      // k = frame mod N, this frame's place in the window
uniform vec2 u_pixelJitter;  // the k-th N-rooks offset inside the pixel [render px]
uniform float u_detailMinimum; // least value of the detail noise's FBM (bounds its erosion)
uniform float u_detailMean;    // its mean (erodes the light march's cheap samples)
uniform float u_detailMaximum; // its greatest value (bounds the inverted detail's erosion)
uniform int u_detailFrequency; // Worley cells per tile of its first octave (detail_frequency)
uniform vec2 u_shadowOrigin;   // the camera's ground point (x, z) snapped to the shadow map's texels [m]
uniform vec2 u_farShadowOrigin; // the same, snapped to the far shadow map's texels [m]
uniform vec2 u_lightVolumeOrigin; // the light volume's centre (x, z), snapped to its texels [m]
uniform vec2 u_upscalePixel;   // temporal upscaling: the pixel of each block this frame marches [render px]
uniform ivec2 u_upscaleLayout; // temporal upscaling: the clouds target's (column group stride, blocks across)
"""


def params_glsl() -> str:
    """The generated ``params.glsl`` every shader includes: the schema's uniforms and defaults, and the
    built-in per-frame uniforms."""
    return glsl_declarations() + BUILTINS
