"""A numpy reference of the clouds pass's reference march (glsl/render/clouds.frag with
skip_empty off), written from docs/technique.md and not from the shaders' code.

Only the density is the shader's: the caller passes ``density(points) -> rho``, which the
tests answer by probing ``referenceDensity`` at the exact sample points (the model is
tested on its own in tests/glsl/test_model.py and tests/render/test_ladder.py). Everything else is
numpy, in float64: the camera ray through each pixel's centre (taa_frames 1, no blue
noise: no jitter, each step sampled at its middle), the ray's stretch inside the layer,
the variable step, the light march's optical depth from densities at its sample points,
Wrenninge's octaves with Jendersie and d'Eon's phase function, the height-graded ambient
light, Hillaire's step and the early exit.
"""

from __future__ import annotations

from typing import Callable, Mapping

import numpy as np

Density = Callable[[np.ndarray], np.ndarray]

#: The debug views the reference computes, with the octaves [first, last) each adds (None:
#: all of them) and whether it adds the ambient term.
TERMS = {"final": (0, None, True), "single": (0, 1, False), "multiple": (1, None, False),
         "ambient": (0, 0, True)}


def sun_direction(values: Mapping) -> np.ndarray:
    """Unit vector toward the sun: elevation above the horizon, azimuth clockwise from -z."""
    el, az = np.radians(values["sun_elevation"]), np.radians(values["sun_azimuth"])
    return np.array([np.sin(az) * np.cos(el), np.sin(el), -np.cos(az) * np.cos(el)])


def camera_rays(values: Mapping, size: tuple[int, int]) -> np.ndarray:
    """Unit view rays through the pixel centres of a (width, height) frame, (height, width, 3),
    row 0 at the bottom (as gl_FragCoord counts); a pinhole of vertical field of view fov."""
    width, height = size
    eye, target = np.asarray(values["camera_position"], float), np.asarray(values["camera_target"], float)
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    half = np.tan(np.radians(values["fov"]) / 2)
    u = ((np.arange(width) + 0.5) / width * 2 - 1) * width / height * half
    v = ((np.arange(height) + 0.5) / height * 2 - 1) * half
    rays = forward + u[None, :, None] * right + v[:, None, None] * up
    return rays / np.linalg.norm(rays, axis=-1, keepdims=True)


def altitude(p: np.ndarray, radius: float) -> np.ndarray:
    """Height above a planet of that radius centred at (0, -radius, 0)."""
    return np.linalg.norm(p + [0.0, radius, 0.0], axis=-1) - radius


def sphere_hits(o: np.ndarray, d: np.ndarray, height: float, radius: float) -> tuple[float, float] | None:
    """The ray parameters (near, far) where o + t d crosses the sphere at that altitude, or None."""
    oc = o + [0.0, radius, 0.0]
    b = np.dot(oc, d)
    disc = b * b - (np.dot(oc, oc) - (radius + height) ** 2)
    if disc < 0:
        return None
    return -b - np.sqrt(disc), -b + np.sqrt(disc)


def layer_segment(o: np.ndarray, d: np.ndarray, values: Mapping) -> tuple[float, float]:
    """The ray's first stretch inside the layer, clipped to [0, max_distance]; empty (t1 <= t0)
    where it meets the ground first or never enters the layer."""
    radius, bottom, top = values["planet_radius"], values["cloud_bottom"], values["cloud_top"]
    h = altitude(o, radius)
    ground, low, high = (sphere_hits(o, d, a, radius) for a in (0.0, bottom, top))
    t_ground = ground[0] if ground and ground[0] > 0 else np.inf
    if h < bottom:
        if low is None or low[1] <= 0 or t_ground < low[1]:
            return 0.0, -1.0
        t0, t1 = low[1], high[1]
    else:
        if h > top and (high is None or high[0] <= 0):
            return 0.0, -1.0
        t0 = 0.0 if h <= top else high[0]
        t1 = low[0] if low and low[0] > 0 else high[1]
    return max(t0, 0.0), min(t1, values["max_distance"])


def march_steps(segment: tuple[float, float], values: Mapping) -> tuple[np.ndarray, np.ndarray]:
    """(distance of each sample, length of its step): steps of max(step_size, step_growth t)
    from the segment's start, the last one cut at its end, each sampled at its middle,
    at most max_steps step_size lengths in all."""
    t, end = segment
    samples, lengths, steps = [], [], 0.0
    while steps < values["max_steps"] and t < end:
        dt = min(max(values["step_size"], values["step_growth"] * t), end - t)
        steps += dt / values["step_size"]
        samples.append(t + 0.5 * dt)
        lengths.append(dt)
        t += dt
    return np.array(samples), np.array(lengths)


def phase_hg(mu: float, g: float) -> float:
    """Henyey-Greenstein: (1 - g^2) / (4 pi (1 + g^2 - 2 g mu)^(3/2))."""
    return (1 - g * g) / (4 * np.pi * (1 + g * g - 2 * g * mu) ** 1.5)


def phase_draine(mu: float, g: float, alpha: float) -> float:
    """Draine: p_HG(g) (1 + alpha mu^2) / (1 + alpha (1 + 2 g^2) / 3)."""
    return phase_hg(mu, g) * (1 + alpha * mu * mu) / (1 + alpha * (1 + 2 * g * g) / 3)


def phase_jendersie_deon(mu: float, diameter_um: float, g_scale: float = 1.0) -> float:
    """Jendersie and d'Eon's fit to Mie for droplets of that diameter (5 to 50 um), with
    both asymmetries scaled by g_scale (Wrenninge's c^i): (1 - w) p_HG + w p_D."""
    d = float(np.clip(diameter_um, 5.0, 50.0))
    g_hg = np.exp(-0.0990567 / (d - 1.67154))
    g_d = np.exp(-2.20679 / (d + 3.91029) - 0.428934)
    alpha = np.exp(3.62489 - 8.29288 / (d + 5.52825))
    w = np.exp(-0.599085 / (d - 0.641583) - 0.665888)
    return (1 - w) * phase_hg(mu, g_hg * g_scale) + w * phase_draine(mu, g_d * g_scale, alpha)


def octave_sum(mu: float, tau: np.ndarray, values: Mapping, first: int, last: int | None) -> np.ndarray:
    """Wrenninge's octaves i in [first, last): sum b^i p(mu; c^i g) exp(-a^i tau)."""
    a, b, c = values["ms_a"], values["ms_b"], values["ms_c"]
    last = values["ms_octaves"] if last is None else min(last, values["ms_octaves"])
    total = np.zeros_like(tau)
    for i in range(first, last):
        total += b ** i * phase_jendersie_deon(mu, values["droplet_diameter"], c ** i) * np.exp(-(a ** i) * tau)
    return total


def ambient_radiance(h: np.ndarray, values: Mapping) -> np.ndarray:
    """Sky light graded by height fraction h: colour * strength * (bottom + (1 - bottom) h), (n, 3)."""
    grade = values["ambient_bottom"] + (1 - values["ambient_bottom"]) * np.clip(h, 0.0, 1.0)
    return np.outer(grade, np.asarray(values["ambient_color"]) * values["ambient_strength"])


def light_points(points: np.ndarray, sun: np.ndarray, values: Mapping) -> np.ndarray:
    """The light march's sample points from each point toward the sun, (n, light_steps, 3):
    the middles of light_steps equal steps over light_march_length."""
    ds = values["light_march_length"] / values["light_steps"]
    offsets = (np.arange(values["light_steps"]) + 0.5) * ds
    return points[:, None, :] + offsets[None, :, None] * sun


def integrate(source: np.ndarray, sigma_t: np.ndarray, dt: np.ndarray, exit_below: float) -> tuple[np.ndarray, float, int]:
    """Hillaire's step along one ray, (n, 3) sources: L += T (S - S exp(-sigma_t dt)) / sigma_t,
    T *= exp(-sigma_t dt), stopping after the step that takes T below exit_below.
    Returns (L, T, steps taken)."""
    x = sigma_t * dt
    after = np.exp(-np.cumsum(x))
    below = np.flatnonzero(after < exit_below)
    n = below[0] + 1 if below.size else len(x)
    before = np.concatenate([[1.0], after[:-1]])[:n]
    within = dt[:n] * np.where(x[:n] > 0, -np.expm1(-x[:n]) / np.maximum(x[:n], 1e-300), 1.0)
    radiance = (before * within) @ source[:n] if n else np.zeros(3)
    return radiance, (after[n - 1] if n else 1.0), n


def march(values: Mapping, size: tuple[int, int], density: Density) -> dict:
    """The clouds pass's output (radiance rgb, transmittance) for each view in TERMS, as
    (height, width, 4) arrays with the top row first (as Renderer.read_float gives them);
    also "steps" (samples taken per pixel) and "exited" (whether the early exit stopped it)."""
    if values["phase_function"] != "jendersie-deon" or not values["hillaire"] or values["skip_empty"]:
        raise ValueError("the reference marches Jendersie-d'Eon, Hillaire's step and skip_empty off only")
    eye = np.asarray(values["camera_position"], float)
    sun = sun_direction(values)
    sun_radiance = np.asarray(values["sun_color"]) * values["sun_intensity"]
    sigma_s, sigma_t = values["sigma_s"], values["sigma_s"] + values["sigma_a"]
    rays = camera_rays(values, size).reshape(-1, 3)
    marches = [march_steps(layer_segment(eye, d, values), values) for d in rays]
    points = np.concatenate([eye + ts[:, None] * d for (ts, _), d in zip(marches, rays)] + [np.zeros((0, 3))])
    rho = density(points)
    # Each step's light is found where its own transmittance draws it (lighting/integration.glsl's
    # lightPoint, at the middle fraction 1/2): s = -ln(1 - (1 - e^(-x)) / 2) / (sigma_t rho) from its start.
    starts = np.concatenate([ts - dt / 2 for ts, dt in marches] + [np.zeros(0)])
    lengths = np.concatenate([dt for _, dt in marches] + [np.zeros(0)])
    directions = np.concatenate([np.repeat(d[None], len(ts), 0) for (ts, _), d in zip(marches, rays)] + [np.zeros((0, 3))])
    sigma = sigma_t * rho
    x = sigma * lengths
    thick = x >= 1e-3
    offset = np.where(thick, -np.log1p(np.expm1(-x) / 2) / np.where(thick, sigma, 1.0), lengths / 2)
    lit = eye + (starts + offset)[:, None] * directions
    lights = light_points(lit, sun, values)
    rho_light = density(lights.reshape(-1, 3)).reshape(lights.shape[:2])
    tau_sun = rho_light.sum(axis=1) * sigma_t * values["light_march_length"] / values["light_steps"]
    h = (altitude(lit, values["planet_radius"]) - values["cloud_bottom"]) / (values["cloud_top"] - values["cloud_bottom"])
    ambient = ambient_radiance(h, values)

    out = {view: np.zeros((len(rays), 4)) for view in TERMS}
    steps, exited = np.zeros(len(rays), int), np.zeros(len(rays), bool)
    start = 0
    for k, ((_, dt), d) in enumerate(zip(marches, rays)):
        span = slice(start, start + len(dt))
        start += len(dt)
        mu = float(np.dot(d, sun))
        for view, (first, last, with_ambient) in TERMS.items():
            radiance = np.outer(octave_sum(mu, tau_sun[span], values, first, last), sun_radiance)
            if with_ambient:
                radiance = radiance + ambient[span]
            source = sigma_s * rho[span, None] * radiance
            light, transmittance, n = integrate(source, sigma_t * rho[span], dt, values["early_exit_transmittance"])
            out[view][k] = (*light, transmittance)
        steps[k], exited[k] = n, n < len(dt)  # alike in every view: T does not depend on the source
    return {name: _top_row_first(a, size) for name, a in {**out, "steps": steps, "exited": exited}.items()}


def _top_row_first(per_ray: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Per-ray values (bottom row first, as camera_rays makes them) as an image, top row first."""
    width, height = size
    return per_ray.reshape(height, width, *per_ray.shape[1:])[::-1]
