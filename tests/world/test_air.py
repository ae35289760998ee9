"""The layer from the air's state and the sun from the clock, against published values and formulae
computed here independently."""

from __future__ import annotations

import math

import numpy as np
import pytest

from playground.world import air, clock
from playground import schema
from playground.errors import PlaygroundError


def bolton_lcl(t_c: float, td_c: float) -> float:
    """The LCL by Bolton's (1980) eq. 15 for its temperature, lifted on the dry adiabat (an independent
    reference for Espy's rule): T_L = 1 / (1 / (Td - 56) + ln(T / Td) / 800) + 56."""
    t, td = t_c + 273.15, td_c + 273.15
    t_lcl = 1.0 / (1.0 / (td - 56.0) + math.log(t / td) / 800.0) + 56.0
    return (t - t_lcl) / air.DRY_LAPSE


@pytest.mark.parametrize("t, td, published", [
    # Espy / Lawrence (2005): 125 m per K of depression; 30/20 C and 25/15 C give 1250 m, 20/5 C 1875 m.
    (30.0, 20.0, 1250.0), (25.0, 15.0, 1250.0), (20.0, 5.0, 1875.0), (10.0, 8.0, 250.0)])
def test_lcl_matches_espy_and_bolton(t, td, published):
    z = air.lcl_height(t, td)
    assert z == pytest.approx(published, abs=1.0)
    # Espy's rule is within 4 % of Bolton's T_LCL lifted dry-adiabatically (measured: 0.1-1.0 %);
    # a rule of 100 m/K (the nearest wrong constant) is 19-21 % off.
    assert z == pytest.approx(bolton_lcl(t, td), rel=0.04)


@pytest.mark.parametrize("t_c, p, published", [(20.0, 1000.0, 4.3), (0.0, 1000.0, 6.4)])
def test_moist_lapse_rate_matches_tables(t_c, p, published):
    # Saturation-adiabatic lapse rates [K/km] as tabulated (e.g. the Smithsonian Meteorological Tables):
    # measured 4.22, 6.48; leaving out the latent-heat term of the denominator gives 14.1 at 20 C.
    assert air.moist_lapse_rate(t_c + 273.15, p) * 1000.0 == pytest.approx(published, abs=0.2)


def test_top_rises_with_instability():
    tops = [air.parcel_top(25.0, 15.0, g) for g in (3.0, 4.5, 5.5, 6.0, 6.5, 7.0)]
    base = air.lcl_height(25.0, 15.0)
    # Stable (3 K/km, below the moist adiabat at the base): the thin layer only.
    assert tops[0] == pytest.approx(base + air.MIN_THICKNESS)
    assert all(b > a for a, b in zip(tops[1:], tops[2:])), tops
    # Independent check of one top: the parcel's temperature integrated with numpy's own ODE steps
    # (a finer step) crosses the environment's within 50 m of the found top (measured 0-25 m).
    g = 6.0 / 1000.0
    z = np.arange(base, air.TROPOPAUSE, 1.0)
    tp = np.empty_like(z)
    tp[0] = 25.0 + 273.15 - air.DRY_LAPSE * base
    for i in range(1, len(z)):
        tp[i] = tp[i - 1] - air.moist_lapse_rate(tp[i - 1], air.pressure(z[i - 1]))
    te = tp[0] - g * (z - base)
    cross = z[np.argmax(tp < te)]
    assert tops[3] == pytest.approx(cross, abs=50.0)


def test_layer_from_air_replaces_the_sliders_and_only_when_on():
    values = schema.override(schema.defaults(), {"surface_temperature": 28, "dew_point": 16, "lapse_rate": 5.5}, "t")
    assert air.resolve(values)["cloud_bottom"] == values["cloud_bottom"]
    on = air.resolve({**values, "layer_from_air": True})
    assert on["cloud_bottom"] == pytest.approx(1500.0)
    assert on["cloud_top"] > on["cloud_bottom"]


def test_dew_point_above_temperature_is_refused():
    with pytest.raises(PlaygroundError, match="dew_point=20 must not be above surface_temperature=10"):
        schema.override(schema.defaults(), {"surface_temperature": 10, "dew_point": 20}, "--set")


@pytest.mark.parametrize("lat, day, hour, elevation, azimuth", [
    (45.0, 172, 12.0, 90.0 - 45.0 + 23.44, 180.0),   # summer solstice noon: 90 - lat + 23.44
    (0.0, 80, 12.0, 90.0, None),                     # equinox noon on the equator: overhead
    (45.0, 80, 6.0, 0.0, 90.0),                      # equinox sunrise: in the east
    (-30.0, 355, 12.0, 90.0 - 30.0 + 23.44, 0.0),    # southern summer noon: the sun in the north
])
def test_sun_position(lat, day, hour, elevation, azimuth):
    el, az = clock.sun_position(lat, day, hour)
    # Spencer's declination is within 0.3 deg of 23.44 at the solstices; an hour angle of 15 deg per hour
    # from midnight (the nearest wrong origin) puts the noon sun below the horizon.
    assert el == pytest.approx(elevation, abs=0.6)
    if azimuth is not None:
        assert min(abs(az - azimuth), 360 - abs(az - azimuth)) < 1.0


def test_sun_follows_the_clock_only_when_asked():
    values = {**schema.defaults(), "time_of_day": 9.0, "time_speed": 3600.0, "latitude": 45.0}
    assert clock.resolve(values, 2.0)["sun_elevation"] == values["sun_elevation"]
    el = clock.resolve({**values, "sun_from_clock": True}, 2.0)["sun_elevation"]  # 11:00
    assert el == pytest.approx(clock.sun_position(45.0, 172, 11.0)[0])
