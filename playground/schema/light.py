"""The light's parameters: the medium, the sun and sky, Hillaire's atmosphere, the environment (ground, shadows, shafts) and the phase functions."""

from __future__ import annotations

from .param import Param, param

#: The phase functions (phase_function), in the order the GLSL numbers them.
_PHASES = ("hg", "two-lobe-hg", "draine", "jendersie-deon")

#: What the ground can be (the ``ground`` parameter).
GROUNDS = ("uniform", "land", "sea")
#: The land types, in the order of the land map's channels (r, g, b, a), with their albedos' defaults and docs.
LAND_ALBEDOS = (
    ("water", (0.002, 0.010, 0.030), "Albedo of the light that water scatters back from below its surface (its "
     "reflection is Fresnel's, on top).", ("land", "sea")),
    ("forest", (0.045, 0.075, 0.035), "Albedo of forest.", ("land",)),
    ("fields", (0.13, 0.15, 0.07), "Albedo of fields and grass (parcels vary about it).", ("land",)),
    ("bare", (0.15, 0.12, 0.09), "Albedo of bare soil and rock.", ("land",)),
)
LAND_TYPES = tuple(kind for kind, *_ in LAND_ALBEDOS)

PARAMS: tuple[Param, ...] = (
    # -- Medium: the participating medium (Fong et al.) ---------------------------------------
    param("sigma_s", "float", 0.05, "medium", "Scattering coefficient at density 1.", 0.0, 0.5, unit="1/m"),
    param("sigma_a", "float", 0.0005, "medium", "Absorption coefficient at density 1 (sigma_t = sigma_s + sigma_a).", 0.0, 0.1, unit="1/m"),
    # -- Lighting --------------------------------------------------------------------------------
    param("sun_elevation", "float", 30.0, "lighting", "Sun elevation above the horizon.", -10.0, 90.0, unit="deg"),
    param("sun_azimuth", "float", 150.0, "lighting", "Sun azimuth, clockwise from -z.", 0.0, 360.0, unit="deg"),
    param("sun_color", "color", (1.0, 1.0, 1.0), "lighting",
       "Colour of the sunlight above the air (with the atmosphere on, a tint for art direction: white is none).", 0.0, 1.0),
    param("sun_intensity", "float", 12.0, "lighting", "The sun's illuminance E above the air, in the image's radiance units.", 0.0, 100.0),
    param("sky_ambient_tint", "color", (1.0, 1.0, 1.0), "lighting",
       "Tint of the sky's ambient light on the clouds, for art direction (white: the atmosphere's own).", 0.0, 4.0,
       requires={"atmosphere": (True,)}),
    param("ambient_color", "color", (0.45, 0.6, 0.85), "lighting", "Colour of the sky light scattered in from all around.", 0.0, 1.0, requires={"atmosphere": (False,)}),
    param("ambient_strength", "float", 0.6, "lighting", "Radiance scale of the ambient sky light.", 0.0, 10.0, requires={"atmosphere": (False,)}),
    param("ambient_bottom", "float", 0.35, "lighting", "Ambient light at the layer's base, as a fraction of that at its top.", 0.0, 1.0, requires={"atmosphere": (False,)}),
    param("sky_zenith_color", "color", (0.16, 0.33, 0.7), "lighting", "Sky radiance straight up, behind the clouds (L0).", 0.0, 1.0, requires={"atmosphere": (False,)}),
    param("sky_horizon_color", "color", (0.62, 0.74, 0.9), "lighting", "Sky radiance at the horizon, behind the clouds (L0).", 0.0, 1.0, requires={"atmosphere": (False,)}),
    param("ms_model", "choice", "wrenninge", "lighting",
       "Multiple scattering: Wrenninge's octaves as they are; (slab) their orders i >= 1 scaled by the diffuse "
       "albedo of a slab as thick as the ray's cloud, so thin cloud lets them escape; (escape) octave i weighed by "
       "the chance P^i that its light meets the ray's cloud again i times; (table) single scattering and a table of the "
       "higher orders fitted to the path-traced truth over many scenes (playground train-ms).", kind="define",
       choices=("wrenninge", "slab", "escape", "table"), requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    param("ms_slab_depth", "float", 5.0, "lighting",
       "Optical thickness at which the slab's albedo tau / (tau + D) is one half (two-stream: D = 2 / (1 - g)).",
       0.0, 50.0, requires={"ms_model": ("slab",)}),
    param("ms_escape_depth", "float", 2.0, "lighting",
       "Optical depth of a view ray's cloud per mean depth of escape: the chance that light scattered in it "
       "scatters again, P = 1 - exp(-tau / D) (0: always).", 0.0, 50.0, requires={"ms_model": ("escape",)}),
    param("ms_octaves", "int", 4, "lighting",
       "Wrenninge's octave count N (1: single scattering only). A define: the octaves' loops at every lit sample "
       "are unrolled to N, where a uniform count ran all eight (the clouds pass at 640x360: 3 % of its time).",
       1, 8, kind="define"),
    param("ms_a", "float", 0.45, "lighting", "Wrenninge's a: optical-depth attenuation per octave.", 0.0, 1.0, requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    param("ms_b", "float", 0.55, "lighting", "Wrenninge's b: contribution per octave.", 0.0, 1.0, requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    param("ms_c", "float", 0.5, "lighting", "Wrenninge's c: phase eccentricity attenuation per octave (1: the talk's form).", 0.0, 1.0, requires={"ms_octaves": (2, 3, 4, 5, 6, 7, 8)}),
    param("light_sources", "choice", "sun-and-sky", "lighting",
       "The lights that reach the clouds: both, the sun alone (its octaves and diffuse light), or the sky alone "
       "(to compare each term with the path-traced truth).", kind="define", choices=("sun-and-sky", "sun", "sky")),
    param("powder", "float", 0.0, "lighting", "Schneider's powder: darkens the sunlight of thin parts (edges, creases between heaps) so heaps read dense (0: off).", 0.0, 1.0),
    # -- Atmosphere: Hillaire's physical sky (EGSR 2020; docs/atmosphere.md) -----------------
    param("atmosphere", "bool", True, "atmosphere",
       "Physical atmosphere (Hillaire's LUTs) for the sky, aerial perspective and ambient light (off: the gradient sky).",
       kind="define"),
    param("rayleigh_scattering", "vec3", (5.802, 13.558, 33.1), "atmosphere",
       "Rayleigh scattering coefficient at the ground, per colour channel (air molecules; no absorption).",
       0.0, 100.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    param("rayleigh_scale_height", "float", 8000.0, "atmosphere", "Scale height of the Rayleigh density exp(-h/H).",
       1000.0, 30000.0, unit="m", requires={"atmosphere": (True,)}),
    param("mie_scattering", "float", 3.996, "atmosphere", "Mie (aerosol) scattering coefficient at the ground.",
       0.0, 100.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    param("mie_absorption", "float", 4.40, "atmosphere", "Mie (aerosol) absorption coefficient at the ground.",
       0.0, 100.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    param("mie_scale_height", "float", 1200.0, "atmosphere", "Scale height of the Mie density exp(-h/H).",
       100.0, 10000.0, unit="m", requires={"atmosphere": (True,)}),
    param("mie_g", "float", 0.8, "atmosphere", "Asymmetry g of the aerosols' Cornette-Shanks phase function.",
       -0.99, 0.99, requires={"atmosphere": (True,)}),
    param("ozone_absorption", "vec3", (0.650, 1.881, 0.085), "atmosphere",
       "Ozone absorption coefficient at the peak of its tent profile, per colour channel.",
       0.0, 10.0, unit="1/Mm", requires={"atmosphere": (True,)}),
    param("ozone_center", "float", 25000.0, "atmosphere", "Altitude of the peak of the ozone's tent profile.",
       0.0, 80000.0, unit="m", requires={"atmosphere": (True,)}),
    param("ozone_width", "float", 15000.0, "atmosphere", "Half-width of the ozone's tent profile (0 at ozone_center +- this).",
       1000.0, 50000.0, unit="m", requires={"atmosphere": (True,)}),
    param("ground_albedo", "color", (0.14, 0.13, 0.11), "atmosphere",
       "Albedo of the ground (Lambertian), lighting the air and the clouds from below.", 0.0, 1.0,
       requires={"atmosphere": (True,)}),
    param("atmosphere_height", "float", 100000.0, "atmosphere", "Height of the atmosphere's top above the ground.",
       10000.0, 300000.0, unit="m", requires={"atmosphere": (True,)}),
    param("sun_angular_radius", "float", 0.2675, "atmosphere", "Angular radius of the sun's disc.",
       0.05, 5.0, unit="deg", requires={"atmosphere": (True,)}),
    param("multiple_scattering_lut", "bool", True, "atmosphere",
       "Hillaire's multiple-scattering LUT: orders 2 and up of the air's scattering (off: single scattering only).",
       kind="define", requires={"atmosphere": (True,)}),
    param("aerial_perspective_distance", "float", 32000.0, "atmosphere",
       "Distance of the aerial-perspective LUT's farthest slice (slices spaced quadratically).",
       1000.0, 200000.0, unit="m", log=True, requires={"atmosphere": (True,)}),
    # -- Environment: the ground, the clouds' shadows and light shafts (docs/environment.md) ----------
    param("table_scale", "choice", "full", "atmosphere",
       "Resolution of the view's atmosphere tables (sky view, aerial perspective): each side, half or quarter of "
       "it. They are rebuilt whenever the camera moves; the live window lowers it while the view moves.",
       kind="host", choices=("full", "half", "quarter"), requires={"atmosphere": (True,)}),
    param("cloud_shadows", "bool", True, "environment",
       "Cloud shadows: a Beer shadow map rendered from the sun over the region around the camera darkens the ground "
       "(and, with light_shafts, the air) under each cloud.", kind="define"),
    param("shadow_extent", "float", 20000.0, "environment",
       "Half-width of the square region around the camera that the cloud shadow map covers.", 2000.0, 200000.0,
       unit="m", log=True, requires={"cloud_shadows": (True,)}),
    param("shadow_map_size", "int", 256, "environment", "Texels per side of the cloud shadow map.", 16, 2048,
       requires={"cloud_shadows": (True,)}),
    param("shadow_steps", "int", 24, "environment", "Density samples of each shadow-map ray through the layer.", 2, 256,
       requires={"cloud_shadows": (True,)}),
    param("far_shadows", "bool", True, "environment",
       "Far cloud shadows: beyond the shadow map's region, a second, coarser map over far_shadow_extent shadows the "
       "air, the ground and the far clouds' sky light, so that the air under a distant deck does not glow in "
       "unshadowed sunlight (off: no shadow beyond shadow_extent).", kind="define", requires={"cloud_shadows": (True,)}),
    param("far_shadow_extent", "float", 160000.0, "environment",
       "Half-width of the square region the far cloud shadow map covers.", 10000.0, 1000000.0, unit="m", log=True,
       requires={"far_shadows": (True,)}),
    param("far_shadow_map_size", "int", 64, "environment", "Texels per side of the far cloud shadow map.", 16, 1024,
       requires={"far_shadows": (True,)}),
    # The ground's kinds of land: the land map's channels in this order (playground/world/land.py), each with its
    # albedo, the columns of u_landAlbedos (schema/values.py) that lighting/land.glsl multiplies the shares by.
    param("ground", "choice", "land", "environment",
       "What the ground is: one Lambertian albedo everywhere (uniform: ground_albedo), the land map's water, forest, "
       "fields and bare ground (land; with the simulated weather, the ground it runs over), or water everywhere "
       "(sea). Water mirrors the sky and the clouds by Fresnel's law and shows the sun's glint on waves that the "
       "wind roughens.", kind="define", choices=GROUNDS),
    param("land_scale", "float", 60000.0, "environment",
       "Size of one tile of the land map (with the simulated weather, the weather's tile, coverage_scale).",
       5000.0, 400000.0, unit="m", log=True, requires={"ground": ("land",), "weather": ("noise",)}),
    *(param(f"{kind}_albedo", "color", albedo, "environment", doc, 0.0, 1.0, requires={"ground": grounds})
      for kind, albedo, doc, grounds in LAND_ALBEDOS),
    param("light_shafts", "bool", True, "environment",
       "Light shafts: the air's in-scattering of sunlight is masked by the cloud shadow map, so gaps between clouds "
       "send visible rays.", kind="define", requires={"atmosphere": (True,), "cloud_shadows": (True,)}),
    # -- Phase function --------------------------------------------------------------------------
    param("phase_function", "choice", "jendersie-deon", "phase", "Phase function of the droplets.", kind="define", choices=_PHASES),
    param("hg_g", "float", 0.6, "phase", "Henyey-Greenstein asymmetry g (forward lobe of the two-lobe form).", -0.99, 0.99, requires={"phase_function": ("hg", "two-lobe-hg")}),
    param("hg_back_g", "float", -0.3, "phase", "Asymmetry g of the backward lobe.", -0.99, 0.99, requires={"phase_function": ("two-lobe-hg",)}),
    param("hg_back_weight", "float", 0.3, "phase", "Weight of the backward lobe.", 0.0, 1.0, requires={"phase_function": ("two-lobe-hg",)}),
    param("draine_g", "float", 0.6, "phase", "Draine asymmetry g.", -0.99, 0.99, requires={"phase_function": ("draine",)}),
    param("draine_alpha", "float", 1.0, "phase", "Draine alpha (alpha 0 is Henyey-Greenstein, 1 is Cornette-Shanks).", 0.0, 50.0, requires={"phase_function": ("draine",)}),
    param("droplet_diameter", "float", 10.0, "phase",
       "Water droplet diameter d of the Jendersie-d'Eon Mie fit (the talk's slide values are d = 10 um).", 5.0, 50.0,
       unit="um", requires={"phase_function": ("jendersie-deon",)}),
)
