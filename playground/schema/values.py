"""Values of the parameters: looked up, checked and overridden, and turned into what the shaders see
(uniforms, derived uniforms and defines)."""

from __future__ import annotations

import difflib
import math
from typing import Any, Callable, Iterable, Mapping

from ..errors import PlaygroundError
from .catalog import BY_NAME, PARAMS
from .light import LAND_TYPES
from .march import SPACE_SKIPPING_CELL
from .param import Param, _fmt, _show, clip


def lookup(name: str, where: str) -> Param:
    """The parameter called ``name``; an unknown name is refused with a close match."""
    try:
        return BY_NAME[name]
    except KeyError:
        close = difflib.get_close_matches(clip(name), BY_NAME, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise PlaygroundError(f"{where}: unknown parameter {clip(name)!r}{hint}; 'playground params' lists them") from None


def defaults() -> dict[str, Any]:
    return {p.name: p.default for p in PARAMS}


def override(values: Mapping[str, Any], changes: Mapping[str, Any], where: str) -> dict[str, Any]:
    """A copy of ``values`` with ``changes`` checked against the schema and applied."""
    out = dict(values)
    for name, value in changes.items():
        out[name] = lookup(name, where).coerce(value, where)
    check(out, where)
    return out


def check(values: Mapping[str, Any], where: str) -> None:
    """Constraints between parameters."""
    if values["space_skipping"] and values["weather_size"] % SPACE_SKIPPING_CELL:
        raise PlaygroundError(
            f"{where}: space_skipping needs weather_size={values['weather_size']} to be a multiple of "
            f"{SPACE_SKIPPING_CELL} (the skipping's cells tile the map)")
    if values["cloud_top"] <= values["cloud_bottom"]:
        raise PlaygroundError(
            f"{where}: cloud_top={_fmt(values['cloud_top'])} must be above cloud_bottom={_fmt(values['cloud_bottom'])}"
        )
    if values["dew_point"] > values["surface_temperature"]:
        raise PlaygroundError(
            f"{where}: dew_point={_fmt(values['dew_point'])} must not be above "
            f"surface_temperature={_fmt(values['surface_temperature'])}"
        )
    for name in ("stratus_gradient", "cumulus_gradient"):
        g = values[name]
        if any(b < a for a, b in zip(g, g[1:])):
            raise PlaygroundError(f"{where}: {name}={_show(g)} must not decrease")


def parse_assignments(items: Iterable[str], where: str = "--set") -> dict[str, Any]:
    """``["name=value", ...]`` from the command line, as raw strings by name."""
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise PlaygroundError(f"{where}: {clip(item)!r} is not name=value")
        out[name.strip()] = value.strip()
    return out


def uniforms(values: Mapping[str, Any]) -> dict[str, Any]:
    """GLSL uniform name -> value for moderngl, for every uniform parameter and every derived one."""
    out = {}
    for p in PARAMS:
        if p.kind != "uniform":
            continue
        v = values[p.name]
        out[p.glsl_name] = p.choices.index(v) if p.type == "choice" else v
    out.update({name: value(values) for _, name, value, _ in DERIVED_UNIFORMS})
    return out


def _inverse(x: float) -> float:
    """1 / x, and 0 where x is 0 (a term off at 0, compiled out where it would divide)."""
    return 1.0 / x if x else 0.0


def _trapezoid_inverse(g) -> tuple[float, float]:
    """The reciprocals of a height gradient's rise and fall widths, as model/height_gradient.glsl's
    trapezoid widens them (at least 1e-4: a step rather than a division by 0)."""
    return (1.0 / (max(g[1], g[0] + 1e-4) - g[0]), 1.0 / (max(g[3], g[2] + 1e-4) - g[2]))


def light_volume_warp(values: Mapping[str, Any]) -> float:
    """L of the light volume's warp x = a (e^(|s| L) - 1) from slice coordinate s in [-1, 1] to the offset
    from its centre (a = light_volume_near): the slice reaches max_distance at s = 1."""
    return math.log1p(float(values["max_distance"]) / float(values["light_volume_near"]))


#: Uniforms derived from the parameters: the reciprocals the model multiplies by at every sample (and the
#: light volume's warp, a logarithm). A
#: software rasteriser pays a division several times a multiplication, and nothing hoists a uniform's
#: reciprocal out of a shader's loop (the clouds pass at 640x360: 12 % of its time).
#: (GLSL type, name, value from the parameters, comment)
DERIVED_UNIFORMS: tuple[tuple[str, str, Callable[[Mapping[str, Any]], Any], str], ...] = (
    ("float", "u_layerThicknessInverse", lambda v: _inverse(v["cloud_top"] - v["cloud_bottom"]),
     "1 / (cloud_top - cloud_bottom) [1/m]"),
    ("float", "u_coverageScaleInverse", lambda v: _inverse(v["coverage_scale"]), "1 / coverage_scale [1/m]"),
    ("float", "u_coverageSoftnessInverse", lambda v: _inverse(v["coverage_softness"]), "1 / coverage_softness"),
    ("float", "u_baseScaleInverse", lambda v: _inverse(v["base_scale"]), "1 / base_scale [1/m]"),
    ("float", "u_detailBillowHeightInverse", lambda v: _inverse(v["detail_billow_height"]),
     "1 / detail_billow_height (0 at 0)"),
    ("vec2", "u_stratusGradientInverse", lambda v: _trapezoid_inverse(v["stratus_gradient"]),
     "1 / the stratus gradient's rise and fall widths"),
    ("vec2", "u_cumulusGradientInverse", lambda v: _trapezoid_inverse(v["cumulus_gradient"]),
     "1 / the cumulus gradient's rise and fall widths"),
    ("mat4x3", "u_landAlbedos", lambda v: tuple(c for kind in LAND_TYPES for c in v[f"{kind}_albedo"]),
     "the land types' albedos, a column each in the land map's channel order (schema.light.LAND_TYPES)"),
    ("float", "u_landScaleInverse",
     lambda v: _inverse(v["coverage_scale"] if v["weather"] == "simulated" else v["land_scale"]),
     "1 / the land map's tile: land_scale, or with the simulated weather its tile, coverage_scale [1/m]"),
    ("float", "u_lightVolumeWarp", light_volume_warp,
     "ln(1 + max_distance / light_volume_near), the light volume's warp (lighting/light_volume.glsl)"),
)


def defines(values: Mapping[str, Any]) -> dict[str, int]:
    """GLSL define name -> value, for every define parameter, and the derived switches.

    ``SHAPED_COVERAGE`` is 1 when a shape-by-height term is on (``coverage_shape`` or
    ``anvil_bias`` above 0): compiled out at their neutral values, since a software
    rasteriser paid 15 % of the frame for the terms behind a uniform test; ``ANVIL``
    (``anvil_bias`` above 0) leaves the domes without the anvil's power. So are the
    detail's terms: ``DETAIL_BILLOWS`` (``detail_billow_height`` above 0) and
    ``CURL_DETAIL`` (``curl_strength`` above 0).
    """
    out = {}
    for p in PARAMS:
        if p.kind == "define":
            v = values[p.name]
            out[p.glsl_name] = p.choices.index(v) if p.type == "choice" else int(v)
    out["SHAPED_COVERAGE"] = int(values["coverage_shape"] > 0.0 or values["anvil_bias"] > 0.0)
    out["ANVIL"] = int(values["anvil_bias"] > 0.0)
    out["DETAIL_BILLOWS"] = int(values["detail_billow_height"] > 0.0)
    out["CURL_DETAIL"] = int(values["curl_strength"] > 0.0)
    return out


def bake_key(values: Mapping[str, Any]) -> dict[str, Any]:
    return {p.name: values[p.name] for p in PARAMS if p.kind == "bake"}
