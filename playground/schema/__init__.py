"""The one parameter schema: every model, lighting, march and output term, in one place.

Each :class:`Param` carries its GLSL type, default, range, group, one-line doc
and kind. The schema drives the uniforms and defines the shaders see (the
generated ``params.glsl``), the presets, the CLI's ``--set``, the ImGui sliders
and the README's table; nothing else lists parameters.

Kinds:

``uniform``
    a value per frame (``u_camelCaseName`` in GLSL);
``define``
    a value that changes the shader's code (``UPPER_SNAKE_NAME``); changing it
    recompiles, with one cached program per define set;
``bake``
    an input to the generated noise textures, which are rebuilt (and cached on
    disk) when it changes;
``host``
    read by the frame pipeline on the CPU (render scale, frame window).

The parameters live in one module per part of the technique (:mod:`.model`, :mod:`.light`,
:mod:`.march`, :mod:`.view`), listed in order by :mod:`.catalog`; :mod:`.values` checks values and
turns them into uniforms and defines, :mod:`.glsl` generates ``params.glsl`` and :mod:`.docs` the
parameter table. This package's face re-exports them.
"""

from .catalog import BY_NAME, GROUPS, PARAMS
from .docs import table
from .glsl import BUILTINS, choice_constant, glsl_declarations, params_glsl
from .light import GROUNDS, LAND_TYPES
from .march import CLOUD_CELL, LIGHT_VOLUME_SLICES, MAX_TAA_FRAMES, SPACE_SKIPPING_CELL, TRACED_MODES
from .param import QUOTE_LIMIT, Param, clip, tidy
from .values import (DERIVED_UNIFORMS, bake_key, check, defaults, defines, light_volume_warp, lookup, override,
                     parse_assignments, uniforms)
from .view import RENDER_SCALES, UPSCALE_BLOCK, UPSCALE_COLUMN_GROUPS, VIEWS

__all__ = ["BUILTINS", "BY_NAME", "CLOUD_CELL", "DERIVED_UNIFORMS", "GROUNDS", "GROUPS", "LAND_TYPES", "LIGHT_VOLUME_SLICES", "MAX_TAA_FRAMES",
           "PARAMS", "QUOTE_LIMIT", "RENDER_SCALES", "SPACE_SKIPPING_CELL", "TRACED_MODES", "UPSCALE_BLOCK",
           "UPSCALE_COLUMN_GROUPS", "VIEWS", "Param", "bake_key", "check", "choice_constant", "clip",
           "defaults", "defines", "glsl_declarations", "light_volume_warp", "lookup", "override", "params_glsl",
           "parse_assignments", "table", "tidy", "uniforms"]
