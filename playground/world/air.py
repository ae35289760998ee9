"""The cloud layer from the air's state: base at the lifting condensation level, top where a rising parcel
stops being buoyant.

The picture is the convective boundary layer of a sunny afternoon: the air below the cloud base is well
mixed, so it follows the dry adiabat (``DRY_LAPSE``) from the surface up to the lifting condensation level,
where a rising parcel saturates; above it the environment cools at the given ``lapse_rate`` and the
saturated parcel at the moist adiabatic lapse rate (computed from its temperature and pressure). The parcel
stays buoyant while it is warmer than its surroundings; the cloud top is the equilibrium level where it is
not (capped at the tropopause). A stable layer (lapse rate below the moist adiabat at the base) gives a thin
stratiform layer, ``MIN_THICKNESS`` thick.

References: J. P. Espy (1836), the cloud base about 125 m per kelvin of dew-point depression (M. G. Lawrence,
"The relationship between relative humidity and the dewpoint temperature in moist air", BAMS 2005);
D. Bolton, "The computation of equivalent potential temperature", MWR 1980 (saturation vapour pressure);
the moist adiabatic lapse rate as in the AMS Glossary of Meteorology ("saturation-adiabatic lapse rate").
"""

from __future__ import annotations

import math
from typing import Any, Mapping

#: Espy's cloud-base height per kelvin of dew-point depression [m/K]
ESPY_M_PER_K = 125.0
#: dry adiabatic lapse rate g / c_pd [K/m]
DRY_LAPSE = 9.8 / 1000.0
G = 9.80665           # [m/s^2]
CP_DRY = 1004.0       # specific heat of dry air at constant pressure [J/(kg K)]
R_DRY = 287.0         # gas constant of dry air [J/(kg K)]
L_VAP = 2.501e6       # latent heat of vaporisation [J/kg]
EPSILON = 0.622       # R_dry / R_vapour
SURFACE_PRESSURE = 1013.25  # [hPa]
SCALE_HEIGHT = 8400.0       # of the pressure, for the parcel's ascent [m]
#: the highest top: the tropopause, above which the air warms (no parcel rises through it) [m]
TROPOPAUSE = 12000.0
#: the thinnest layer the derived top gives (a stable layer's stratus) [m]
MIN_THICKNESS = 300.0
#: the parcel's ascent step [m]
ASCENT_STEP = 25.0


def lcl_height(temperature_c: float, dew_point_c: float) -> float:
    """The lifting condensation level above the surface, by Espy's rule [m]."""
    return ESPY_M_PER_K * max(temperature_c - dew_point_c, 0.0)


def saturation_vapour_pressure(temperature_k: float) -> float:
    """Bolton's (1980) saturation vapour pressure over water [hPa]."""
    t = temperature_k - 273.15
    return 6.112 * math.exp(17.67 * t / (t + 243.5))


def pressure(height_m: float) -> float:
    """The pressure at a height, an exponential atmosphere [hPa]."""
    return SURFACE_PRESSURE * math.exp(-height_m / SCALE_HEIGHT)


def moist_lapse_rate(temperature_k: float, pressure_hpa: float) -> float:
    """The saturated parcel's lapse rate [K/m]:

    Gamma_m = g (1 + L r / (R_d T)) / (c_pd + L^2 r eps / (R_d T^2)),  r = eps e_s / (p - e_s).
    """
    es = saturation_vapour_pressure(temperature_k)
    r = EPSILON * es / max(pressure_hpa - es, 1e-3)
    t = temperature_k
    return G * (1.0 + L_VAP * r / (R_DRY * t)) / (CP_DRY + L_VAP ** 2 * r * EPSILON / (R_DRY * t * t))


def parcel_top(temperature_c: float, dew_point_c: float, lapse_rate_k_per_km: float) -> float:
    """The equilibrium level of a parcel lifted from the surface [m] (see the module's doc)."""
    base = lcl_height(temperature_c, dew_point_c)
    t_base = temperature_c + 273.15 - DRY_LAPSE * base  # the mixed layer: parcel and air alike
    gamma = lapse_rate_k_per_km / 1000.0
    z, parcel, air = base, t_base, t_base
    while z < TROPOPAUSE:
        parcel -= moist_lapse_rate(parcel, pressure(z)) * ASCENT_STEP
        air -= gamma * ASCENT_STEP
        z += ASCENT_STEP
        if parcel < air:  # no longer buoyant: the top, to within one step
            break
    return max(min(z, TROPOPAUSE), base + MIN_THICKNESS)


def layer(values: Mapping[str, Any]) -> tuple[float, float]:
    """(cloud base, cloud top) from ``surface_temperature``, ``dew_point`` and ``lapse_rate`` [m]."""
    t, td, gamma = values["surface_temperature"], values["dew_point"], values["lapse_rate"]
    return lcl_height(t, td), parcel_top(t, td, gamma)


def resolve(values: Mapping[str, Any]) -> dict[str, Any]:
    """``values`` with ``cloud_bottom`` and ``cloud_top`` from the air when ``layer_from_air`` is on."""
    out = dict(values)
    if values["layer_from_air"]:
        out["cloud_bottom"], out["cloud_top"] = layer(values)
    return out
