"""The march's parameters and the path-traced truth's."""

from __future__ import annotations

from .param import Param, param

#: Weather-map texels a side of one cell of the march's space skipping (playground/render/majorant.py).
SPACE_SKIPPING_CELL = 4
#: The render modes that run the path tracer (playground/render/path_tracer.py).
TRACED_MODES = ("path-traced", "split", "difference")
#: Most frames of the temporal window (``taa_frames``'s maximum, below); render/resolve.frag holds as many slots.
MAX_TAA_FRAMES = 8
#: Texels a side of a cell of the clouds pass's geometry (render/clouds_cells.vert).
CLOUD_CELL = 8
#: Slices of the light volume through the layer's height, from its base to its top (packed side by side in one
#: texture; lighting/light_volume.glsl).
LIGHT_VOLUME_SLICES = 8

PARAMS: tuple[Param, ...] = (
    # -- Ray march -------------------------------------------------------------------------------
    param("step_size", "float", 160.0, "march", "Length of a primary ray-march step.", 1.0, 2000.0, unit="m", log=True),
    param("max_steps", "int", 320, "march", "Most primary ray-march steps per pixel (a longer step counts as the step_size lengths it spans).", 8, 8192),
    param("max_distance", "float", 80000.0, "march", "Farthest distance from the camera the march reaches.", 1000.0, 500000.0, unit="m", log=True),
    param("light_steps", "int", 6, "march", "Steps of the march toward the sun at each sample.", 1, 32),
    param("light_march_length", "float", 1800.0, "march", "Length of the march toward the sun.", 50.0, 20000.0, unit="m", log=True),
    param("light_beyond_march", "bool", False, "march",
       "The sun's optical depth past the light march's end, from the cloud shadow map (one fetch): a low sun's ray "
       "crosses tens of kilometres of the layer, far beyond light_march_length (off: the march alone; no effect "
       "without cloud_shadows or outside the map's region).", kind="define"),
    param("far_field", "bool", False, "march",
       "The layer beyond max_distance, out to where each ray leaves it (at most 300 km), in three long steps of the "
       "density without its detail, lit through the cloud shadow maps: a deck reaches the horizon whatever "
       "max_distance is (off: the clouds end at max_distance). Off by default: on broken clouds its three steps "
       "are coarse against the truth (the cumulus view's single scattering 4.4 % -> 14.1 % off); the decks' "
       "presets turn it on.", kind="define"),
    param("lod", "bool", True, "march",
       "Level of detail by distance: the noise is read from pre-filtered (mipmap) levels chosen from the sample's "
       "footprint (the pixel's width), the detail fades to its mean where its cells are smaller "
       "than the footprint, and far samples take fewer light steps (off: full detail everywhere).", kind="define"),
    param("hillaire", "bool", True, "march", "Hillaire's energy-conserving step integration (off: the naive sum).", kind="define"),
    # The optimisation ladder (docs/technique.md section 4) and the unified temporal anti-aliasing (section 3.2).
    param("early_exit_transmittance", "float", 0.05, "march",
       "Early exit: the march stops once the transmittance falls below this (0: never stops early).", 0.0, 0.5),
    param("skip_empty", "bool", True, "march",
       "Skip low-density samples: cheap density first, detail noise and lighting only where there is cloud, "
       "long steps through empty space and a step back on entering cloud (off: full density and lighting at every step).",
       kind="define"),
    param("space_skipping", "bool", False, "march",
       "Empty space in one step: where a coarse map of upper bounds of the coverage and the height profile's bound "
       "say a cell of the map holds no cloud along the ray, the march jumps to the cell's boundary (off: long "
       "steps through all of it).", kind="define", requires={"skip_empty": (True,)}),
    param("ground_cull", "bool", True, "march",
       "Rays into the ground: the clouds pass leaves out the cells of its target whose rays all meet "
       "the ground before the layer, which march nothing, and clears them to what the march writes there, so the "
       "image stays as it was (off: every texel runs the march).", kind="host"),
    param("height_bound", "bool", True, "march",
       "Bounded height: the march ends where the ray leaves the heights at which the profile's bound (the largest "
       "coverage, the height gradients, the least detail) can exceed skip_density, rather than at the layer's top: "
       "the steps it leaves out are ones that find no cloud, so the image stays as it was (off: the whole layer).", kind="define", requires={"skip_empty": (True,)}),
    param("skip_density", "float", 0.02, "march",
       "Skip samples that are at most this dense, judged by the cheap density (an upper bound; 0 skips only empty space).",
       0.0, 1.0, requires={"skip_empty": (True,)}),
    param("light_detail_steps", "int", 1, "march",
       "Steps of the march toward the sun, nearest the sample first, that read the detail noise; the farther ones "
       "erode by its mean (Schneider's cheap light samples). A define: a loop of a constant count is unrolled into "
       "straight code, which a software rasteriser runs once a sample where a loop of a uniform count costs it "
       "a pass more.", 0, 32, kind="define", requires={"skip_empty": (True,)}),
    param("light_volume", "bool", True, "march",
       "Light in one fetch: the optical depth toward the sun past the light march's first light_detail_steps "
       "steps is read from a few slices through the layer's height over everything the camera sees, built "
       "once per change of the clouds or the sun (off: every lit sample marches all its light steps).",
       kind="define", requires={"skip_empty": (True,)}),
    param("light_volume_size", "int", 256, "march", "Texels per side of each slice of the light volume.", 16, 1024,
       requires={"light_volume": (True,)}),
    param("light_volume_near", "float", 4000.0, "march",
       "The light volume's near region: its texels are finest within about this distance of the camera and "
       "widen in proportion to the distance beyond it, out to max_distance, where a sample's footprint widens "
       "too.", 500.0, 50000.0, unit="m", log=True, requires={"light_volume": (True,)}),
    param("empty_step_factor", "float", 2.0, "march",
       "Length of a step through empty space, in primary steps (1: no long steps).", 1.0, 8.0,
       requires={"skip_empty": (True,)}),
    param("nearest_probe", "bool", True, "march",
       "A long step through empty space probes for cloud with the base noise's nearest texel rather than eight "
       "filtered, where a software rasteriser pays for each texel it reads (off: filtered, as every other sample).",
       kind="define", requires={"skip_empty": (True,)}),
    param("step_growth", "float", 0.03, "march",
       "Variable step size: a step is at least this fraction of its distance from the camera (0: every step is step_size).",
       0.0, 0.05),
    param("taa_frames", "int", 4, "march",
       "Unified temporal anti-aliasing: frames N of the sliding window, each weighted 1/N; frame k samples "
       "N-rooks cell k of the pixel and sub-segment k of each step (1: no temporal anti-aliasing).", 1, MAX_TAA_FRAMES,
       kind="host"),
    param("history_clip", "choice", "variance", "march",
       "How the window's reprojected frames are kept to what the current frame shows around a pixel: variance "
       "(clipped to the 3x3 neighbourhood's mean +- one standard deviation, inside its min-max box; Salvi 2016) "
       "or min-max (clamped to the neighbourhood's box; Karis 2014). The tighter box leaves less of a moved "
       "picture behind (playground motion's ghost figure).", kind="define", choices=("variance", "min-max")),
    param("blue_noise", "bool", True, "march",
       "Blue-noise jitter: b1, b2 offset the sample inside the pixel, b3 inside each segment "
       "(off: the centres of the N-rooks cell and of the sub-segment)."),
    # -- Truth: the path-traced reference (README, 'Ground truth') ---------------------------------------
    param("render_mode", "choice", "real-time", "truth",
       "real-time: the ray march; path-traced: the progressive path tracer of the same clouds (the truth), "
       "refining one sample per pixel per frame while the view is still; split: both in one frame, the "
       "real-time image on the left half and the truth on the right; difference: the truth's luminance minus "
       "the real-time image's, signed, in a diverging colour scale (truth_difference_scale).", kind="host",
       choices=("real-time", "path-traced", "split", "difference")),
    param("truth_difference_scale", "float", 0.25, "truth",
       "The luminance difference (truth minus real-time, linear radiance) shown at full colour in the "
       "difference view: red where the truth is brighter, blue where it is darker, black where they agree.",
       1e-4, 10.0, log=True, requires={"render_mode": ("difference",)}),
    param("truth_max_scattering", "int", 0, "truth",
       "Most scattering events of a path-traced path (1: single scattering; 0: every order, ended by Russian roulette).",
       0, 1000, requires={"render_mode": TRACED_MODES}),
    param("truth_forward_cone", "float", 8.0, "truth",
       "Scattering within this angle of forward counts as no scattering when paths scatter more than once "
       "(truth_max_scattering other than 1): the phase's narrow forward peak, which otherwise needs thousands of "
       "samples, becomes a lower extinction (delta-M; 0: the exact phase), its light kept in the sun's beam (and "
       "its single scattering seen by camera rays within the cone of the sun). 8 deg: the all-orders truth's "
       "error falls as 1/sqrt(N) in the window, its mean within 1 % of 2 and 4 deg.", 0.0, 20.0, unit="deg",
       requires={"render_mode": TRACED_MODES}),
    param("truth_max_iterations", "int", 16384, "truth",
       "Most free-path and shadow-ray steps of one path in one frame (a path cut there is counted; llvmpipe stops "
       "any shader at 65535 loop iterations).", 256, 60000, requires={"render_mode": TRACED_MODES}),
)
