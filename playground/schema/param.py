"""One parameter of the schema (:class:`Param`): its GLSL type, default, range, group, doc and kind, and
how a value of it from TOML or the command line is checked and converted."""

from __future__ import annotations

import difflib
import functools
import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from ..errors import PlaygroundError

_VECTOR_SIZES = {"vec2": 2, "vec3": 3, "vec4": 4, "color": 3}


def tidy(x: float) -> float:
    """A float32 value (a slider's, a camera move's) as the shortest decimal that rounds to it (0.45, not
    0.449999988)."""
    return float(str(np.float32(x)))


@dataclass(frozen=True)
class Param:
    """One parameter of the technique."""

    name: str
    type: str  # float | int | bool | choice | vec2 | vec3 | vec4 | color
    default: Any
    group: str
    doc: str
    min: float | None = None
    max: float | None = None
    kind: str = "uniform"
    choices: tuple[str, ...] = ()
    unit: str = ""
    #: the values of other parameters under which this one changes the image
    requires: Mapping[str, tuple] = field(default_factory=dict)
    #: sliders use a logarithmic scale
    log: bool = False

    @functools.cached_property  # read for every uniform at every frame
    def glsl_name(self) -> str:
        if self.kind == "define":
            return self.name.upper()
        head, *rest = self.name.split("_")
        return "u_" + head + "".join(w.capitalize() for w in rest)

    @property
    def glsl_type(self) -> str:
        return {"choice": "int", "color": "vec3"}.get(self.type, self.type)

    @property
    def size(self) -> int:
        return _VECTOR_SIZES.get(self.type, 1)

    @property
    def full_doc(self) -> str:
        """The doc with the conditions under which the parameter matters."""
        if not self.requires:
            return self.doc
        conds = " and ".join(
            f"{k} is {' or '.join(str(v).lower() for v in vals)}" for k, vals in self.requires.items()
        )
        return f"{self.doc} Used only when {conds}."

    def range_text(self) -> str:
        if self.type == "choice":
            return " | ".join(self.choices)
        if self.type == "bool":
            return "true | false"
        if self.min is None:
            return ""
        return f"{_fmt(self.min)} .. {_fmt(self.max)}"

    def coerce(self, value: Any, where: str) -> Any:
        """Check and convert one value (from TOML or a ``--set`` string).

        ``where`` names the source for the error message, e.g. ``--set`` or a
        preset's path.
        """
        key = f"{where}: {self.name}={_show(value)}"
        if self.type == "choice":
            if isinstance(value, str) and value in self.choices:
                return value
            close = difflib.get_close_matches(_show(value), self.choices, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise PlaygroundError(f"{key}: not one of {', '.join(self.choices)}{hint}")
        if self.type == "bool":
            if isinstance(value, bool):
                return value
            if isinstance(value, str) and value.lower() in ("true", "false", "1", "0", "on", "off", "yes", "no"):
                return value.lower() in ("true", "1", "on", "yes")
            raise PlaygroundError(f"{key}: expected true or false")
        if self.size > 1:
            if isinstance(value, str):
                parts = [p for p in value.replace("(", "").replace(")", "").split(",")]
            elif isinstance(value, (list, tuple)):
                parts = list(value)
            else:
                parts = None
            if parts is None or len(parts) != self.size:
                raise PlaygroundError(f"{key}: expected {self.size} comma-separated numbers")
            return tuple(self._number(p, key, float) for p in parts)
        return self._number(value, key, int if self.type == "int" else float)

    def _number(self, value: Any, key: str, kind: type) -> float | int:
        if isinstance(value, bool):
            raise PlaygroundError(f"{key}: expected a number, got a boolean")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise PlaygroundError(f"{key}: expected {'an integer' if kind is int else 'a number'}") from None
        if not math.isfinite(number):
            raise PlaygroundError(f"{key}: expected a finite number")
        if kind is int:
            if number != int(number):
                raise PlaygroundError(f"{key}: expected an integer")
            number = int(number)
        if self.min is not None and not (self.min <= number <= self.max):
            raise PlaygroundError(f"{key}: out of range; allowed {self.range_text()}{' ' + self.unit if self.unit else ''}")
        return number


def _fmt(x: float) -> str:
    return f"{x:g}"


#: characters of a value or name that a message quotes before an ellipsis
QUOTE_LIMIT = 40


def clip(text: str, limit: int = QUOTE_LIMIT) -> str:
    """``text`` cut to ``limit`` characters and an ellipsis: a message quotes a value, never all of it."""
    return text if len(text) <= limit else text[:limit] + "..."


def _show(value: Any) -> str:
    """A value as a message quotes it, bounded (a preset may hold a huge one)."""
    if isinstance(value, (list, tuple)):
        # No more items than the limit could show, so that a huge list costs nothing.
        return clip(",".join(_show(v) for v in value[:QUOTE_LIMIT]) + ("," if len(value) > QUOTE_LIMIT else ""))
    if isinstance(value, str):
        return clip(value)
    return clip(str(value).lower() if isinstance(value, bool) else str(value))


def param(name, type, default, group, doc, lo=None, hi=None, **kw) -> Param:
    return Param(name, type, default, group, doc, lo, hi, **kw)
