"""The scene's clock and the sun that follows it.

The clock reads ``time_of_day`` hours at time 0 and runs ``time_speed`` simulated seconds per second of
``time``; the simulated weather (:mod:`playground.world.weather`) and, with ``sun_from_clock``, the sun follow it.
Every simulated day starts afresh at ``DAY_START`` (each day is the same day), so that any moment costs at
most one day of simulation.

The sun's position is the standard one for local solar time: Spencer's (1971) Fourier series of the
declination, the hour angle 15 degrees per hour from noon, then

    sin(elevation) = sin(lat) sin(decl) + cos(lat) cos(decl) cos(hour angle)

and the azimuth clockwise from north, which the scene puts at -z (``sun_azimuth``'s convention).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from . import air

DAY = 86400.0
#: the clock's hour at which each simulated day starts (before it: the morning's state)
DAY_START = 6.0


def clock_seconds(values: Mapping[str, Any], time: float) -> float:
    """Seconds since midnight of the first day at ``time`` seconds of the render."""
    return float(values["time_of_day"]) * 3600.0 + float(time) * float(values["time_speed"])


def hour_of_day(values: Mapping[str, Any], time: float) -> float:
    return (clock_seconds(values, time) % DAY) / 3600.0


def declination(day_of_year: float) -> float:
    """Spencer's declination of the sun [rad]."""
    g = 2.0 * math.pi * (day_of_year - 1.0) / 365.0
    return (0.006918 - 0.399912 * math.cos(g) + 0.070257 * math.sin(g) - 0.006758 * math.cos(2 * g)
            + 0.000907 * math.sin(2 * g) - 0.002697 * math.cos(3 * g) + 0.00148 * math.sin(3 * g))


def sun_position(latitude_deg: float, day_of_year: float, solar_hour: float) -> tuple[float, float]:
    """(elevation, azimuth clockwise from north) of the sun, in degrees, at a local solar hour."""
    lat = math.radians(latitude_deg)
    decl = declination(day_of_year)
    hour_angle = math.radians(15.0 * (solar_hour - 12.0))
    sin_el = math.sin(lat) * math.sin(decl) + math.cos(lat) * math.cos(decl) * math.cos(hour_angle)
    el = math.asin(max(-1.0, min(1.0, sin_el)))
    # The azimuth from the east and north components of the direction to the sun.
    east = -math.cos(decl) * math.sin(hour_angle)
    north = math.cos(lat) * math.sin(decl) - math.sin(lat) * math.cos(decl) * math.cos(hour_angle)
    return math.degrees(el), math.degrees(math.atan2(east, north)) % 360.0


def resolve(values: Mapping[str, Any], time: float) -> dict[str, Any]:
    """The values a frame at ``time`` renders with: the layer from the air (:func:`playground.world.air.resolve`)
    and, with ``sun_from_clock``, the sun at the clock's hour (its elevation kept within the schema's range)."""
    out = air.resolve(values)
    if values["sun_from_clock"]:
        el, az = sun_position(values["latitude"], values["day_of_year"], hour_of_day(values, time))
        out["sun_elevation"], out["sun_azimuth"] = max(el, -10.0), az
    return out
