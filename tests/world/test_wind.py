"""The wind's drift (playground/world/wind.py): its direction convention, and the weather map the shaders
read under it against the host's copy of that read (playground/world/paint.py's map_texel)."""

from __future__ import annotations

import numpy as np
import pytest

from playground import schema
from playground.render.noise import NoiseTextures
from playground.world.paint import map_texel
from playground.probe import context, evaluate
from playground.world.wind import wind_offset
from helpers.render import fast_values


@pytest.mark.parametrize("direction, want", [(0.0, (0.0, 0.0, -1.0)), (90.0, (1.0, 0.0, 0.0)),
                                             (180.0, (0.0, 0.0, 1.0)), (270.0, (-1.0, 0.0, 0.0))])
def test_the_drift_goes_toward_the_wind_direction_clockwise_from_minus_z(direction, want):
    values = fast_values(wind_speed=12.0, wind_direction=direction)
    np.testing.assert_allclose(wind_offset(values, 10.0), np.array(want) * 120.0, atol=1e-9)


def test_the_shaders_read_the_weather_map_where_the_host_says():
    """weatherTexel under u_windOffset against map_texel, at random points after 900 s of wind."""
    values = fast_values(wind_speed=17.0, wind_direction=33.0)
    time = 900.0
    noise = NoiseTextures.create(context(), values)
    try:
        rng = np.random.default_rng(3)
        x, z = rng.uniform(-50000, 50000, 64), rng.uniform(-50000, 50000, 64)
        uniforms = {**schema.uniforms(values), "u_time": time, "u_windOffset": wind_offset(values, time)}
        got = evaluate("weatherUv(vec2(x, z)) * vec2(textureSize(u_weatherMap, 0))", includes=["model/coverage.glsl"],
                       uniforms=uniforms, textures={"u_weatherMap": noise.weather}, x=x, z=z)
    finally:
        noise.release()
    size = int(values["weather_size"])
    want = np.array([map_texel(values, time, (a, b), size) for a, b in zip(x, z)])
    # The shader's coordinates are unwrapped, the host's wrapped into the map: compared around it.
    d = (np.mod(got[:, :2], size) - want + size / 2) % size - size / 2
    assert np.abs(d).max() < 1e-3, np.abs(d).max()
    # Measured: within 7.7e-6 texels. With the drift added rather than subtracted in the shader
    # (the nearest wrong code) the texels are up to 28.4 apart.
