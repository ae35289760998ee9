"""The model's parameters: where the clouds are (Schneider's Nubis), the weather that makes the maps, and the generated noise."""

from __future__ import annotations

from .param import Param, param

PARAMS: tuple[Param, ...] = (
    # -- Model: where the clouds are (Schneider's Nubis) --------------------------------------
    param("coverage", "float", 0.5, "model", "Global coverage: how much of the coverage map admits cloud (0 gives a clear sky).", 0.0, 1.0),
    param("coverage_softness", "float", 0.7, "model", "Width of the coverage map's ramp from no cloud to full potential density (wider: more noise-carved edges).", 0.01, 1.0),
    param("coverage_scale", "float", 30000.0, "model", "Size of one tile of the coverage and type maps.", 2000.0, 400000.0, unit="m", log=True),
    param("cloud_type", "float", 0.75, "model", "Global cloud type, the type map's base value: 0 stratus, 1 cumulus.", 0.0, 1.0),
    param("type_variation", "float", 0.3, "model", "How far the type map varies the type over x, z around the global value.", 0.0, 1.0),
    param("cloud_bottom", "float", 1500.0, "model", "Altitude of the cloud layer's base.", 0.0, 10000.0, unit="m"),
    param("cloud_top", "float", 4000.0, "model", "Altitude of the cloud layer's top (above cloud_bottom).", 200.0, 16000.0, unit="m"),
    param("stratus_gradient", "vec4", (0.0, 0.06, 0.14, 0.25), "model",
       "Stratus height gradient: layer fractions where density starts rising, reaches 1, starts falling, reaches 0.", 0.0, 1.0),
    param("cumulus_gradient", "vec4", (0.0, 0.08, 0.45, 0.95), "model",
       "Cumulus height gradient: layer fractions where density starts rising, reaches 1, starts falling, reaches 0.", 0.0, 1.0),
    param("base_scale", "float", 9000.0, "model", "Size of one tile of the base (Perlin-Worley) 3D noise.", 500.0, 100000.0, unit="m", log=True),
    param("detail_scale", "float", 900.0, "model", "Size of one tile of the detail (Worley FBM) 3D noise.", 50.0, 20000.0, unit="m", log=True),
    param("erosion", "float", 0.5, "model", "How strongly the detail noise erodes the edges of the base shape.", 0.0, 1.0),
    param("density_multiplier", "float", 1.0, "model", "Global multiplier of the eroded density.", 0.0, 8.0),
    param("coverage_shape", "float", 0.3, "model", "Shape by height: the coverage a cloud needs rises by this times the squared height fraction, so cumulus close into domes (0: the talk's extruded blobs).", 0.0, 1.0),
    param("detail_billow_height", "float", 0.3, "model", "Wisps and billows: the detail noise blends from its inverse (wispy) at the base of the layer to itself (billowy) at this height fraction and above (0: one detail everywhere).", 0.0, 1.0),
    param("curl_strength", "float", 0.0, "model", "Curl-noise turbulence: the detail noise's coordinates are swirled by a tiling curl field, by this many detail tiles at the base, fading to none at the top (0: no swirl).", 0.0, 1.0),
    param("anvil_bias", "float", 0.0, "model", "Anvils: the coverage of tall clouds spreads above 60 % of the layer (0: no anvils).", 0.0, 1.0),
    param("wind_speed", "float", 15.0, "model", "Wind speed: the noise and maps drift by wind_speed * time (no change at time 0).", 0.0, 200.0, unit="m/s"),
    param("wind_direction", "float", 30.0, "model", "Direction the wind blows toward, clockwise from -z (no change at time 0 or wind_speed 0).", 0.0, 360.0, unit="deg"),
    param("planet_radius", "float", 6360000.0, "model", "Planet radius: the layer is a spherical shell, so the horizon is finite.", 100000.0, 100000000.0, unit="m", log=True),
    # -- Weather: the maps from the air's state and the ground's heating (docs/weather.md) -------
    param("layer_from_air", "bool", False, "weather",
       "Cloud base at the lifting condensation level and top where a rising parcel stops being buoyant, from "
       "surface_temperature, dew_point and lapse_rate (off: cloud_bottom and cloud_top).", kind="host"),
    param("surface_temperature", "float", 25.0, "weather", "Air temperature at the surface.", -30.0, 45.0, unit="degC",
       kind="host", requires={"layer_from_air": (True,)}),
    param("dew_point", "float", 15.0, "weather", "Dew point at the surface (at most surface_temperature): Espy's base is "
       "125 m per kelvin of dew-point depression.", -40.0, 35.0, unit="degC", kind="host",
       requires={"layer_from_air": (True,)}),
    param("lapse_rate", "float", 6.0, "weather", "The air's lapse rate above the mixed layer (above the moist adiabat, "
       "about 4-6.5 K/km: unstable, tall clouds; below it: a thin stable layer); the simulated weather's "
       "thermals need more excess in stabler air.", 2.0, 12.0, unit="K/km",
       requires={"layer_from_air": (True,), "weather": ("simulated",)}),
    param("weather", "choice", "noise", "weather",
       "Where the coverage and type maps come from: baked noise drifting with the wind, or a simulation of vapour, "
       "cloud water and buoyancy over heated ground with a diurnal cycle.", kind="define",
       choices=("noise", "simulated")),
    param("time_of_day", "float", 13.0, "weather", "Local solar time at time 0, the clock that the simulated weather "
       "and, with sun_from_clock, the sun follow (each simulated day starts at 06:00).",
       0.0, 24.0, unit="h", kind="host", requires={"weather": ("simulated",)}),
    param("time_speed", "float", 60.0, "weather", "Simulated seconds of the clock per second of time.", 0.0, 3600.0,
       kind="host", requires={"weather": ("simulated",)}),
    param("thermal_strength", "float", 1.0, "weather", "How strongly the heated ground raises the air's buoyancy.",
       0.0, 3.0, requires={"weather": ("simulated",)}),
    param("sun_from_clock", "bool", False, "weather", "The sun follows the time of day at latitude and day_of_year "
       "(off: sun_elevation and sun_azimuth).", kind="host"),
    param("latitude", "float", 45.0, "weather", "Latitude of the scene, for the sun's path.", -90.0, 90.0, unit="deg",
       kind="host", requires={"sun_from_clock": (True,)}),
    param("day_of_year", "int", 172, "weather", "Day of the year, for the sun's declination.", 1, 366, kind="host",
       requires={"sun_from_clock": (True,)}),
    # -- Noise: the generated textures ---------------------------------------------------------
    param("base_noise_size", "int", 96, "noise", "Voxels per side of the tiling base (Perlin-Worley) 3D texture.", 16, 256, kind="bake"),
    param("base_frequency", "int", 4, "noise", "Worley cells (and Perlin periods) per tile of the base texture's first octave.", 1, 16, kind="bake"),
    param("base_octaves", "int", 3, "noise", "FBM octaves of the base texture (frequency doubles, amplitude halves).", 1, 6, kind="bake"),
    param("detail_noise_size", "int", 32, "noise", "Voxels per side of the tiling detail (Worley FBM) 3D texture.", 8, 128, kind="bake"),
    param("detail_frequency", "int", 4, "noise", "Worley cells per tile of the detail texture's first octave.", 1, 16, kind="bake"),
    param("detail_octaves", "int", 3, "noise", "FBM octaves of the detail texture.", 1, 6, kind="bake"),
    param("weather_size", "int", 256, "noise", "Texels per side of the 2D coverage and type map.", 32, 2048, kind="bake"),
    param("coverage_frequency", "int", 8, "noise", "Cells per tile of the coverage map's noises (inverted Worley FBM, Perlin, remapped Worley).", 1, 32, kind="bake"),
    param("coverage_octaves", "int", 4, "noise", "FBM octaves of the coverage map's noises.", 1, 8, kind="bake"),
    param("coverage_clustering", "float", 0.5, "noise", "Weight of the remapped low-frequency Worley noise that groups clouds into clusters.", 0.0, 1.0, kind="bake"),
    param("noise_seed", "int", 1, "noise", "Seed of every generated noise.", 0, 1000, kind="bake"),
)
