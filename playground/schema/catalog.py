"""Every parameter, in the order the panel and the docs list them, grouped under physics headings.

Each group's parameters live in the module of its part of the technique: :mod:`.model` (the model,
the weather, the noise), :mod:`.light` (the medium, the lighting, the atmosphere, the environment, the
phase functions), :mod:`.march` (the march, the truth), :mod:`.view` (the camera, the output).
"""

from __future__ import annotations

from . import light, march, model, view
from .param import Param

GROUPS = ("model", "weather", "noise", "medium", "lighting", "atmosphere", "environment", "phase", "march", "truth",
          "camera", "output")
PARAMS: tuple[Param, ...] = (*model.PARAMS, *light.PARAMS, *march.PARAMS, *view.PARAMS)
BY_NAME: dict[str, Param] = {p.name: p for p in PARAMS}
