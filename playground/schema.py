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
"""

from __future__ import annotations

import difflib
import functools
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Mapping

from .errors import PlaygroundError

#: The render modes that run the path tracer (playground/truth.py).
TRACED_MODES = ("path-traced", "split", "difference")
GROUPS = ("model", "weather", "noise", "medium", "lighting", "atmosphere", "environment", "phase", "march", "truth", "camera", "output")
_VECTOR_SIZES = {"vec2": 2, "vec3": 3, "vec4": 4, "color": 3}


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


_PHASES = ("hg", "two-lobe-hg", "draine", "jendersie-deon")
#: Weather-map texels a side of one cell of the march's space skipping (playground/majorant.py).
SPACE_SKIPPING_CELL = 4
#: ``cloud-light``: the final term's light from the clouds alone, before the air in front of them and
#: with no sky behind: what the path tracer computes (the bench's error against the truth reads it).
VIEWS = ("final", "coverage", "type", "profile", "density", "transmittance", "single", "multiple", "ambient",
         "cloud-light", "atmosphere", "aerial", "shadow", "ground")


def _p(name, type, default, group, doc, lo=None, hi=None, **kw) -> Param:
    return Param(name, type, default, group, doc, lo, hi, **kw)


PARAMS: tuple[Param, ...] = (
    # -- Model: where the clouds are (Schneider's Nubis) --------------------------------------
    _p("coverage", "float", 0.5, "model", "Global coverage: how much of the coverage map admits cloud (0 gives a clear sky).", 0.0, 1.0),
    _p("coverage_softness", "float", 0.7, "model", "Width of the coverage map's ramp from no cloud to full potential density (wider: more noise-carved edges).", 0.01, 1.0),
    _p("coverage_scale", "float", 30000.0, "model", "Size of one tile of the coverage and type maps.", 2000.0, 400000.0, unit="m", log=True),
    _p("cloud_type", "float", 0.75, "model", "Global cloud type, the type map's base value: 0 stratus, 1 cumulus.", 0.0, 1.0),
    _p("type_variation", "float", 0.3, "model", "How far the type map varies the type over x, z around the global value.", 0.0, 1.0),
    _p("cloud_bottom", "float", 1500.0, "model", "Altitude of the cloud layer's base.", 0.0, 10000.0, unit="m"),
    _p("cloud_top", "float", 4000.0, "model", "Altitude of the cloud layer's top (above cloud_bottom).", 200.0, 16000.0, unit="m"),
    _p("stratus_gradient", "vec4", (0.0, 0.06, 0.14, 0.25), "model",
       "Stratus height gradient: layer fractions where density starts rising, reaches 1, starts falling, reaches 0.", 0.0, 1.0),
    _p("cumulus_gradient", "vec4", (0.0, 0.08, 0.45, 0.95), "model",
       "Cumulus height gradient: layer fractions where density starts rising, reaches 1, starts falling, reaches 0.", 0.0, 1.0),
    _p("base_scale", "float", 9000.0, "model", "Size of one tile of the base (Perlin-Worley) 3D noise.", 500.0, 100000.0, unit="m", log=True),
    _p("detail_scale", "float", 900.0, "model", "Size of one tile of the detail (Worley FBM) 3D noise.", 50.0, 20000.0, unit="m", log=True),
    _p("erosion", "float", 0.5, "model", "How strongly the detail noise erodes the edges of the base shape.", 0.0, 1.0),
    _p("density_multiplier", "float", 1.0, "model", "Global multiplier of the eroded density.", 0.0, 8.0),
    _p("coverage_shape", "float", 0.3, "model", "Shape by height: the coverage a cloud needs rises by this times the squared height fraction, so cumulus close into domes (0: the talk's extruded blobs).", 0.0, 1.0),
    _p("detail_billow_height", "float", 0.3, "model", "Wisps and billows: the detail noise blends from its inverse (wispy) at the base of the layer to itself (billowy) at this height fraction and above (0: one detail everywhere).", 0.0, 1.0),
    _p("curl_strength", "float", 0.0, "model", "Curl-noise turbulence: the detail noise's coordinates are swirled by a tiling curl field, by this many detail tiles at the base, fading to none at the top (0: no swirl).", 0.0, 1.0),
    _p("anvil_bias", "float", 0.0, "model", "Anvils: the coverage of tall clouds spreads above 60 % of the layer (0: no anvils).", 0.0, 1.0),
    _p("wind_speed", "float", 15.0, "model", "Wind speed: the noise and maps drift by wind_speed * time (no change at time 0).", 0.0, 200.0, unit="m/s"),
    _p("wind_direction", "float", 30.0, "model", "Direction the wind blows toward, clockwise from -z (no change at time 0 or wind_speed 0).", 0.0, 360.0, unit="deg"),
    _p("planet_radius", "float", 6360000.0, "model", "Planet radius: the layer is a spherical shell, so the horizon is finite.", 100000.0, 100000000.0, unit="m", log=True),
    # -- Weather: the maps from the air's state and the ground's heating (docs/weather.md) -------
    _p("layer_from_air", "bool", False, "weather",
       "Cloud base at the lifting condensation level and top where a rising parcel stops being buoyant, from "
       "surface_temperature, dew_point and lapse_rate (off: cloud_bottom and cloud_top).", kind="host"),
    _p("surface_temperature", "float", 25.0, "weather", "Air temperature at the surface.", -30.0, 45.0, unit="degC",
       kind="host", requires={"layer_from_air": (True,)}),
    _p("dew_point", "float", 15.0, "weather", "Dew point at the surface (at most surface_temperature): Espy's base is "
       "125 m per kelvin of dew-point depression.", -40.0, 35.0, unit="degC", kind="host",
       requires={"layer_from_air": (True,)}),
    _p("lapse_rate", "float", 6.0, "weather", "The air's lapse rate above the mixed layer (above the moist adiabat, "
       "about 4-6.5 K/km: unstable, tall clouds; below it: a thin stable layer); the simulated weather's "
       "thermals need more excess in stabler air.", 2.0, 12.0, unit="K/km",
       requires={"layer_from_air": (True,), "weather": ("simulated",)}),
    _p("weather", "choice", "noise", "weather",
       "Where the coverage and type maps come from: baked noise drifting with the wind, or a simulation of vapour, "
       "cloud water and buoyancy over heated ground with a diurnal cycle.", kind="define",
       choices=("noise", "simulated")),
    _p("time_of_day", "float", 13.0, "weather", "Local solar time at time 0, the clock that the simulated weather "
       "and, with sun_from_clock, the sun follow (each simulated day starts at 06:00).",
       0.0, 24.0, unit="h", kind="host", requires={"weather": ("simulated",)}),
    _p("time_speed", "float", 60.0, "weather", "Simulated seconds of the clock per second of time.", 0.0, 3600.0,
       kind="host", requires={"weather": ("simulated",)}),
    _p("thermal_strength", "float", 1.0, "weather", "How strongly the heated ground raises the air's buoyancy.",
       0.0, 3.0, requires={"weather": ("simulated",)}),
    _p("sun_from_clock", "bool", False, "weather", "The sun follows the time of day at latitude and day_of_year "
       "(off: sun_elevation and sun_azimuth).", kind="host"),
    _p("latitude", "float", 45.0, "weather", "Latitude of the scene, for the sun's path.", -90.0, 90.0, unit="deg",
       kind="host", requires={"sun_from_clock": (True,)}),
    _p("day_of_year", "int", 172, "weather", "Day of the year, for the sun's declination.", 1, 366, kind="host",
       requires={"sun_from_clock": (True,)}),
    # -- Noise: the generated textures ---------------------------------------------------------
    _p("base_noise_size", "int", 96, "noise", "Voxels per side of the tiling base (Perlin-Worley) 3D texture.", 16, 256, kind="bake"),
    _p("base_frequency", "int", 4, "noise", "Worley cells (and Perlin periods) per tile of the base texture's first octave.", 1, 16, kind="bake"),
    _p("base_octaves", "int", 3, "noise", "FBM octaves of the base texture (frequency doubles, amplitude halves).", 1, 6, kind="bake"),
    _p("detail_noise_size", "int", 32, "noise", "Voxels per side of the tiling detail (Worley FBM) 3D texture.", 8, 128, kind="bake"),
    _p("detail_frequency", "int", 4, "noise", "Worley cells per tile of the detail texture's first octave.", 1, 16, kind="bake"),
    _p("detail_octaves", "int", 3, "noise", "FBM octaves of the detail texture.", 1, 6, kind="bake"),
    _p("weather_size", "int", 256, "noise", "Texels per side of the 2D coverage and type map.", 32, 2048, kind="bake"),
    _p("coverage_frequency", "int", 8, "noise", "Cells per tile of the coverage map's noises (inverted Worley FBM, Perlin, remapped Worley).", 1, 32, kind="bake"),
    _p("coverage_octaves", "int", 4, "noise", "FBM octaves of the coverage map's noises.", 1, 8, kind="bake"),
    _p("coverage_clustering", "float", 0.5, "noise", "Weight of the remapped low-frequency Worley noise that groups clouds into clusters.", 0.0, 1.0, kind="bake"),
    _p("noise_seed", "int", 1, "noise", "Seed of every generated noise.", 0, 1000, kind="bake"),
    # -- Medium: the participating medium (Fong et al.) ---------------------------------------
    _p("sigma_s", "float", 0.05, "medium", "Scattering coefficient at density 1.", 0.0, 0.5, unit="1/m"),
    _p("sigma_a", "float", 0.0005, "medium", "Absorption coefficient at density 1 (sigma_t = sigma_s + sigma_a).", 0.0, 0.1, unit="1/m"),
    # -- Lighting --------------------------------------------------------------------------------
    _p("sun_elevation", "float", 30.0, "lighting", "Sun elevation above the horizon.", -10.0, 90.0, unit="deg"),
    _p("sun_azimuth", "float", 150.0, "lighting", "Sun azimuth, clockwise from -z.", 0.0, 360.0, unit="deg"),
    _p("sun_color", "color", (1.0, 1.0, 1.0), "lighting",
       "Colour of the sunlight above the air (with the atmosphere on, a tint for art direction: white is none).", 0.0, 1.0),
    _p("sun_intensity", "float", 12.0, "lighting", "The sun's illuminance E above the air, in the image's radiance units.", 0.0, 100.0),
    _p("sky_ambient_tint", "color", (1.0, 1.0, 1.0), "lighting",
       "Tint of the sky's ambient light on the clouds, for art direction (white: the atmosphere's own).", 0.0, 4.0,
       requires={"atmosphere": (True,)}),
    _p("ambient_color", "color", (0.45, 0.6, 0.85), "lighting", "Colour of the sky light scattered in from all around.", 0.0, 1.0, requires={"atmosphere": (False,)}),
    _p("ambient_strength", "float", 0.6, "lighting", "Radiance scale of the ambient sky light.", 0.0, 10.0, requires={"atmosphere": (False,)}),
    _p("ambient_bottom", "float", 0.35, "lighting", "Ambient light at the layer's base, as a fraction of that at its top.", 0.0, 1.0, requires={"atmosphere": (False,)}),
    _p("sky_zenith_color", "color", (0.16, 0.33, 0.7), "lighting", "Sky radiance straight up, behind the clouds (L0).", 0.0, 1.0, requires={"atmosphere": (False,)}),
    _p("sky_horizon_color", "color", (0.62, 0.74, 0.9), "lighting", "Sky radiance at the horizon, behind the clouds (L0).", 0.0, 1.0, requires={"atmosphere": (False,)}),
    _p("ms_model", "choice", "wrenninge", "lighting",
       "Multiple scattering: Wrenninge's octaves as they are; (slab) their orders i >= 1 scaled by the diffuse "
       "albedo of a slab as thick as the ray's cloud, so thin cloud lets them escape; (escape) octave i weighed by "
       "the chance P^i that its light meets the ray's cloud again i times.", kind="define",
       choices=("wrenninge", "slab", "escape"), requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    _p("ms_slab_depth", "float", 5.0, "lighting",
       "Optical thickness at which the slab's albedo tau / (tau + D) is one half (two-stream: D = 2 / (1 - g)).",
       0.0, 50.0, requires={"ms_model": ("slab",)}),
    _p("ms_escape_depth", "float", 2.0, "lighting",
       "Optical depth of a view ray's cloud per mean depth of escape: the chance that light scattered in it "
       "scatters again, P = 1 - exp(-tau / D) (0: always).", 0.0, 50.0, requires={"ms_model": ("escape",)}),
    _p("ms_octaves", "int", 4, "lighting",
       "Wrenninge's octave count N (1: single scattering only). A define: the octaves' loops at every lit sample "
       "are unrolled to N, where a uniform count ran all eight (the clouds pass at 640x360: 3 % of its time).",
       1, 8, kind="define"),
    _p("ms_a", "float", 0.45, "lighting", "Wrenninge's a: optical-depth attenuation per octave.", 0.0, 1.0, requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    _p("ms_b", "float", 0.55, "lighting", "Wrenninge's b: contribution per octave.", 0.0, 1.0, requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    _p("ms_c", "float", 0.5, "lighting", "Wrenninge's c: phase eccentricity attenuation per octave (1: the talk's form).", 0.0, 1.0, requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    _p("light_sources", "choice", "sun-and-sky", "lighting",
       "The lights that reach the clouds: both, the sun alone (its octaves and diffuse light), or the sky alone "
       "(to compare each term with the path-traced truth).", kind="define", choices=("sun-and-sky", "sun", "sky")),
    _p("powder", "float", 0.0, "lighting", "Schneider's powder: darkens the sunlight of thin parts (edges, creases between heaps) so heaps read dense (0: off).", 0.0, 1.0),
    # -- Atmosphere: Hillaire's physical sky (EGSR 2020; docs/atmosphere.md) -----------------
    _p("atmosphere", "bool", True, "atmosphere",
       "Physical atmosphere (Hillaire's LUTs) for the sky, aerial perspective and ambient light (off: the gradient sky).",
       kind="define"),
    _p("rayleigh_scattering", "vec3", (5.802, 13.558, 33.1), "atmosphere",
       "Rayleigh scattering coefficient at the ground, per colour channel (air molecules; no absorption).",
       0.0, 100.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    _p("rayleigh_scale_height", "float", 8000.0, "atmosphere", "Scale height of the Rayleigh density exp(-h/H).",
       1000.0, 30000.0, unit="m", requires={"atmosphere": (True,)}),
    _p("mie_scattering", "float", 3.996, "atmosphere", "Mie (aerosol) scattering coefficient at the ground.",
       0.0, 100.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    _p("mie_absorption", "float", 4.40, "atmosphere", "Mie (aerosol) absorption coefficient at the ground.",
       0.0, 100.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    _p("mie_scale_height", "float", 1200.0, "atmosphere", "Scale height of the Mie density exp(-h/H).",
       100.0, 10000.0, unit="m", requires={"atmosphere": (True,)}),
    _p("mie_g", "float", 0.8, "atmosphere", "Asymmetry g of the aerosols' Cornette-Shanks phase function.",
       -0.99, 0.99, requires={"atmosphere": (True,)}),
    _p("ozone_absorption", "vec3", (0.650, 1.881, 0.085), "atmosphere",
       "Ozone absorption coefficient at the peak of its tent profile, per colour channel.",
       0.0, 10.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    _p("ozone_center", "float", 25000.0, "atmosphere", "Altitude of the peak of the ozone's tent profile.",
       0.0, 80000.0, unit="m", requires={"atmosphere": (True,)}),
    _p("ozone_width", "float", 15000.0, "atmosphere", "Half-width of the ozone's tent profile (0 at ozone_center +- this).",
       1000.0, 50000.0, unit="m", requires={"atmosphere": (True,)}),
    _p("ground_albedo", "color", (0.14, 0.13, 0.11), "atmosphere",
       "Albedo of the ground (Lambertian), lighting the air and the clouds from below.", 0.0, 1.0,
       requires={"atmosphere": (True,)}),
    _p("atmosphere_height", "float", 100000.0, "atmosphere", "Height of the atmosphere's top above the ground.",
       10000.0, 300000.0, unit="m", requires={"atmosphere": (True,)}),
    _p("sun_angular_radius", "float", 0.2675, "atmosphere", "Angular radius of the sun's disc.",
       0.05, 5.0, unit="deg", requires={"atmosphere": (True,)}),
    _p("multiple_scattering_lut", "bool", True, "atmosphere",
       "Hillaire's multiple-scattering LUT: orders 2 and up of the air's scattering (off: single scattering only).",
       kind="define", requires={"atmosphere": (True,)}),
    _p("aerial_perspective_distance", "float", 32000.0, "atmosphere",
       "Distance of the aerial-perspective LUT's farthest slice (slices spaced quadratically).",
       1000.0, 200000.0, unit="m", log=True, requires={"atmosphere": (True,)}),
    # -- Environment: the ground, the clouds' shadows and light shafts (docs/environment.md) ----------
    _p("table_scale", "choice", "full", "atmosphere",
       "Resolution of the view's atmosphere tables (sky view, aerial perspective): each side, half or quarter of "
       "it. They are rebuilt whenever the camera moves; the live window lowers it while the view moves.",
       kind="host", choices=("full", "half", "quarter"), requires={"atmosphere": (True,)}),
    _p("cloud_shadows", "bool", True, "environment",
       "Cloud shadows: a Beer shadow map rendered from the sun over the region around the camera darkens the ground "
       "(and, with light_shafts, the air) under each cloud.", kind="define"),
    _p("shadow_extent", "float", 20000.0, "environment",
       "Half-width of the square region around the camera that the cloud shadow map covers.", 2000.0, 200000.0,
       unit="m", log=True, requires={"cloud_shadows": (True,)}),
    _p("shadow_map_size", "int", 256, "environment", "Texels per side of the cloud shadow map.", 16, 2048,
       requires={"cloud_shadows": (True,)}),
    _p("shadow_steps", "int", 24, "environment", "Density samples of each shadow-map ray through the layer.", 2, 256,
       requires={"cloud_shadows": (True,)}),
    _p("light_shafts", "bool", True, "environment",
       "Light shafts: the air's in-scattering of sunlight is masked by the cloud shadow map, so gaps between clouds "
       "send visible rays.", kind="define", requires={"atmosphere": (True,), "cloud_shadows": (True,)}),
    # -- Phase function --------------------------------------------------------------------------
    _p("phase_function", "choice", "jendersie-deon", "phase", "Phase function of the droplets.", kind="define", choices=_PHASES),
    _p("hg_g", "float", 0.6, "phase", "Henyey-Greenstein asymmetry g (forward lobe of the two-lobe form).", -0.99, 0.99, requires={"phase_function": ("hg", "two-lobe-hg")}),
    _p("hg_back_g", "float", -0.3, "phase", "Asymmetry g of the backward lobe.", -0.99, 0.99, requires={"phase_function": ("two-lobe-hg",)}),
    _p("hg_back_weight", "float", 0.3, "phase", "Weight of the backward lobe.", 0.0, 1.0, requires={"phase_function": ("two-lobe-hg",)}),
    _p("draine_g", "float", 0.6, "phase", "Draine asymmetry g.", -0.99, 0.99, requires={"phase_function": ("draine",)}),
    _p("draine_alpha", "float", 1.0, "phase", "Draine alpha (alpha 0 is Henyey-Greenstein, 1 is Cornette-Shanks).", 0.0, 50.0, requires={"phase_function": ("draine",)}),
    _p("droplet_diameter", "float", 10.0, "phase",
       "Water droplet diameter d of the Jendersie-d'Eon Mie fit (the talk's slide values are d = 10 um).", 5.0, 50.0,
       unit="um", requires={"phase_function": ("jendersie-deon",)}),
    # -- Ray march -------------------------------------------------------------------------------
    _p("step_size", "float", 160.0, "march", "Length of a primary ray-march step.", 1.0, 2000.0, unit="m", log=True),
    _p("max_steps", "int", 320, "march", "Most primary ray-march steps per pixel (a longer step counts as the step_size lengths it spans).", 8, 8192),
    _p("max_distance", "float", 80000.0, "march", "Farthest distance from the camera the march reaches.", 1000.0, 500000.0, unit="m", log=True),
    _p("light_steps", "int", 6, "march", "Steps of the march toward the sun at each sample.", 1, 32),
    _p("light_march_length", "float", 1800.0, "march", "Length of the march toward the sun.", 50.0, 20000.0, unit="m", log=True),
    _p("light_beyond_march", "bool", False, "march",
       "The sun's optical depth past the light march's end, from the cloud shadow map (one fetch): a low sun's ray "
       "crosses tens of kilometres of the layer, far beyond light_march_length (off: the march alone; no effect "
       "without cloud_shadows or outside the map's region).", kind="define"),
    _p("lod", "bool", True, "march",
       "Level of detail by distance: the noise is read from pre-filtered (mipmap) levels chosen from the sample's "
       "footprint (the pixel's width and the step's length), the detail fades to its mean where its cells are smaller "
       "than the footprint, and far samples take fewer light steps (off: full detail everywhere).", kind="define"),
    _p("hillaire", "bool", True, "march", "Hillaire's energy-conserving step integration (off: the naive sum).", kind="define"),
    # The optimisation ladder (docs/technique.md section 4) and the unified temporal anti-aliasing (section 3.2).
    _p("early_exit_transmittance", "float", 0.05, "march",
       "Early exit: the march stops once the transmittance falls below this (0: never stops early).", 0.0, 0.5),
    _p("skip_empty", "bool", True, "march",
       "Skip low-density samples: cheap density first, detail noise and lighting only where there is cloud, "
       "long steps through empty space and a step back on entering cloud (off: full density and lighting at every step).",
       kind="define"),
    _p("space_skipping", "bool", False, "march",
       "Empty space in one step: where a coarse map of upper bounds of the coverage and the height profile's bound "
       "say a cell of the map holds no cloud along the ray, the march jumps to the cell's boundary (off: long "
       "steps through all of it).", kind="define", requires={"skip_empty": (True,)}),
    _p("ground_cull", "bool", True, "march",
       "Rays into the ground: the clouds pass leaves out the cells of its target whose rays all meet "
       "the ground before the layer, which march nothing, and clears them to what the march writes there, so the "
       "image stays as it was (off: every texel runs the march).", kind="host"),
    _p("height_bound", "bool", True, "march",
       "Bounded height: the march ends where the ray leaves the heights at which the profile's bound (the largest "
       "coverage, the height gradients, the least detail) can exceed skip_density, rather than at the layer's top: "
       "the steps it leaves out are ones that find no cloud, so the image stays as it was (off: the whole layer).", kind="define", requires={"skip_empty": (True,)}),
    _p("skip_density", "float", 0.02, "march",
       "Skip samples that are at most this dense, judged by the cheap density (an upper bound; 0 skips only empty space).",
       0.0, 1.0, requires={"skip_empty": (True,)}),
    _p("light_detail_steps", "int", 1, "march",
       "Steps of the march toward the sun, nearest the sample first, that read the detail noise; the farther ones "
       "erode by its mean (Schneider's cheap light samples). A define: a loop of a constant count is unrolled into "
       "straight code, which a software rasteriser runs once a sample where a loop of a uniform count costs it "
       "a pass more.", 0, 32, kind="define", requires={"skip_empty": (True,)}),
    _p("light_volume", "bool", False, "march",
       "Light in one fetch: the optical depth toward the sun past the light march's first light_detail_steps "
       "steps is read from a few slices through the layer's height over everything the camera sees, built "
       "once per change of the clouds or the sun (off: every lit sample marches all its light steps).",
       kind="define", requires={"skip_empty": (True,)}),
    _p("light_volume_size", "int", 256, "march", "Texels per side of each slice of the light volume.", 16, 1024,
       requires={"light_volume": (True,)}),
    _p("light_volume_near", "float", 4000.0, "march",
       "The light volume's near region: its texels are finest within about this distance of the camera and "
       "widen in proportion to the distance beyond it, out to max_distance, where a sample's footprint widens "
       "too.", 500.0, 50000.0, unit="m", log=True, requires={"light_volume": (True,)}),
    _p("empty_step_factor", "float", 2.0, "march",
       "Length of a step through empty space, in primary steps (1: no long steps).", 1.0, 8.0,
       requires={"skip_empty": (True,)}),
    _p("nearest_probe", "bool", True, "march",
       "A long step through empty space probes for cloud with the base noise's nearest texel rather than eight "
       "filtered, where a software rasteriser pays for each texel it reads (off: filtered, as every other sample).",
       kind="define", requires={"skip_empty": (True,)}),
    _p("step_growth", "float", 0.03, "march",
       "Variable step size: a step is at least this fraction of its distance from the camera (0: every step is step_size).",
       0.0, 0.05),
    _p("taa_frames", "int", 4, "march",
       "Unified temporal anti-aliasing: frames N of the sliding window, each weighted 1/N; frame k samples "
       "N-rooks cell k of the pixel and sub-segment k of each step (1: no temporal anti-aliasing).", 1, 8, kind="host"),
    _p("blue_noise", "bool", True, "march",
       "Blue-noise jitter: b1, b2 offset the sample inside the pixel, b3 inside each segment "
       "(off: the centres of the N-rooks cell and of the sub-segment)."),
    # -- Truth: the path-traced reference (README, 'Ground truth') ---------------------------------------
    _p("render_mode", "choice", "real-time", "truth",
       "real-time: the ray march; path-traced: the progressive path tracer of the same clouds (the truth), "
       "refining one sample per pixel per frame while the view is still; split: both in one frame, the "
       "real-time image on the left half and the truth on the right; difference: the truth's luminance minus "
       "the real-time image's, signed, in a diverging colour scale (truth_difference_scale).", kind="host",
       choices=("real-time", "path-traced", "split", "difference")),
    _p("truth_difference_scale", "float", 0.25, "truth",
       "The luminance difference (truth minus real-time, linear radiance) shown at full colour in the "
       "difference view: red where the truth is brighter, blue where it is darker, black where they agree.",
       1e-4, 10.0, log=True, requires={"render_mode": ("difference",)}),
    _p("truth_max_scattering", "int", 0, "truth",
       "Most scattering events of a path-traced path (1: single scattering; 0: every order, ended by Russian roulette).",
       0, 1000, requires={"render_mode": TRACED_MODES}),
    _p("truth_forward_cone", "float", 8.0, "truth",
       "Scattering within this angle of forward counts as no scattering when paths scatter more than once "
       "(truth_max_scattering other than 1): the phase's narrow forward peak, which otherwise needs thousands of "
       "samples, becomes a lower extinction (delta-M; 0: the exact phase), its light kept in the sun's beam (and "
       "its single scattering seen by camera rays within the cone of the sun). 8 deg: the all-orders truth's "
       "error falls as 1/sqrt(N) in the window, its mean within 1 % of 2 and 4 deg.", 0.0, 20.0, unit="deg",
       requires={"render_mode": TRACED_MODES}),
    _p("truth_max_iterations", "int", 16384, "truth",
       "Most free-path and shadow-ray steps of one path in one frame (a path cut there is counted; llvmpipe stops "
       "any shader at 65535 loop iterations).", 256, 60000, requires={"render_mode": TRACED_MODES}),
    # -- Camera ----------------------------------------------------------------------------------
    _p("camera_position", "vec3", (-2500.0, 800.0, 0.0), "camera", "Camera position (y is altitude).", -200000.0, 200000.0, unit="m"),
    _p("camera_target", "vec3", (-2500.0, 4500.0, -15000.0), "camera", "Point the camera looks at.", -200000.0, 200000.0, unit="m"),
    _p("fov", "float", 65.0, "camera", "Vertical field of view.", 10.0, 150.0, unit="deg"),
    # -- Output ----------------------------------------------------------------------------------
    _p("exposure", "float", 1.0, "output", "Exposure: radiance multiplier before tone mapping.", 0.01, 64.0, log=True),
    _p("tone_mapping", "choice", "aces", "output", "Tone mapping operator.", kind="define", choices=("none", "reinhard", "aces")),
    _p("view", "choice", "final", "output", "What the frame shows: the final image or one term alone (a debug view).", kind="define", choices=VIEWS),
    _p("render_scale", "choice", "full", "output",
       "Resolution of the clouds pass: each side of the output, half or quarter of it (rounded up), upsampled to the output.",
       kind="host", choices=("full", "half", "quarter")),
    _p("temporal_upscale", "bool", False, "output",
       "Temporal upscaling (Nubis): each frame marches one render pixel of every 4x4 block, in an order that "
       "covers the block in 16 frames, and the others are the history reprojected by the camera's motion and "
       "clamped to the new samples around them (the window's N samples of a pixel then take 16 N frames).",
       kind="host"),
    _p("upsample_filter", "choice", "bilinear", "output",
       "How a reduced clouds pass is upsampled: bilinear (the nearest to the full-resolution image, and the "
       "cheapest), Catmull-Rom, or edge-aware (a joint bilateral on transmittance that keeps cloud edges sharpest).",
       kind="define", choices=("bilinear", "catmull-rom", "edge-aware"), requires={"render_scale": ("half", "quarter")}),
    _p("target_frame_ms", "float", 100.0, "output",
       "The live window's frame time to hold while the view moves: it lowers the render scale, then its own "
       "resolution, until a frame fits, and back to full quality once nothing moves (0: always full quality; "
       "renders and the bench ignore it).", 0.0, 2000.0, unit="ms", kind="host"),
)

BY_NAME: dict[str, Param] = {p.name: p for p in PARAMS}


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


def choice_constant(param: Param, choice: str) -> str:
    return f"{param.glsl_name if param.kind == 'define' else param.name.upper()}_{choice.upper().replace('-', '_')}"


def glsl_declarations() -> str:
    """The generated ``params.glsl``: every uniform and the constants of every choice."""
    lines = ["// Generated from playground/schema.py: the schema's uniforms and choice constants."]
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


def table(markdown: bool = False) -> str:
    """Every parameter: name, type, default, range, kind, group and doc."""
    rows = [("name", "type", "default", "range", "kind", "group", "doc")]
    for p in PARAMS:
        unit = f" {p.unit}" if p.unit else ""
        rows.append((p.name, p.type, _show(p.default), p.range_text() + (unit if p.min is not None else ""),
                     p.kind, p.group, p.full_doc))
    if markdown:
        out = ["| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
        out += ["| " + " | ".join(f"`{c}`" if i == 0 else c.replace("|", "\\|") for i, c in enumerate(r)) + " |" for r in rows[1:]]
        return "\n".join(out) + "\n"
    widths = [max(len(r[i]) for r in rows) for i in range(6)]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r[:6], widths)) + "  " + r[6] for r in rows) + "\n"
