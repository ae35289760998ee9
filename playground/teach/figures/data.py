"""The numbers behind the talk's figures, computed by the project's own code.

Each function returns a dict of numpy arrays and scalars: the plots in
``playground/teach/figures/plots.py`` draw them, and the tests check them against
independent numpy references without making an image. The GLSL functions are
evaluated through :func:`playground.probe.evaluate` on the schema's default
parameter values (``values``), the noise is the renderer's own bake, the blue noise
``playground.render.bluenoise``'s, and the ladder the JSON ``playground bench`` writes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ... import schema
from ...errors import PlaygroundError
from ...probe import evaluate
from . import mie

#: Where the figures' own GLSL (step_march.glsl) lives.
FIGURES_GLSL = Path(__file__).parent


def _model_probe(expression: str, values: Mapping[str, Any], includes, textures=None, **inputs) -> np.ndarray:
    """``evaluate`` with the uniforms and defines the renderer would set for ``values`` (at time 0)."""
    uniforms = {**schema.uniforms(values), "u_time": 0.0}
    return evaluate(expression, includes=includes, uniforms=uniforms, defines=schema.defines(values),
                    textures=textures, **inputs).astype(np.float64)


# --- 1. phase functions ----------------------------------------------------------------------

def phase_functions(diameters=(5.0, 10.0, 20.0), samples: int = 1441) -> dict[str, Any]:
    """Henyey-Greenstein, Draine and Jendersie-d'Eon through the GLSL, and Mie (miepython), per droplet size.

    HG and Draine take the Mie cloud's own asymmetry g (Draine with alpha 1, Cornette-Shanks),
    so each panel shows what one g buys against the fit to Mie. ``theta`` is dense at both
    ends (the diffraction peak and the glory), so the curves integrate over the sphere.
    """
    theta = mie.sphere_theta(samples)
    mu = np.cos(theta)
    out: dict[str, Any] = {"theta": theta, "diameters": tuple(float(d) for d in diameters), "curves": {}}
    for d in diameters:
        cloud = mie.mie_cloud(float(d), theta_cmp=theta)
        phase = ["lighting/phase.glsl"]
        out["curves"][float(d)] = {
            "mie": cloud.p_cmp,
            "g": cloud.g,                     # from the averaged phase function
            "g_miepython": cloud.g_efficiencies,  # from miepython's own g per size, weighted by sigma_sca
            "jendersie_deon": evaluate("phaseJendersieDEon(mu, d)", includes=phase, mu=mu, d=float(d)).astype(np.float64),
            "hg": evaluate("phaseHenyeyGreenstein(mu, g)", includes=phase, mu=mu, g=cloud.g).astype(np.float64),
            "draine": evaluate("phaseDraine(mu, g, 1.0)", includes=phase, mu=mu, g=cloud.g).astype(np.float64),
        }
    return out


# --- 2. height gradients ---------------------------------------------------------------------

def height_gradients(values: Mapping[str, Any], types=(0.0, 0.25, 0.5, 0.75, 1.0), samples: int = 401) -> dict[str, Any]:
    """heightGradient(type, h) over the layer for stratus (0), cumulus (1) and blends between."""
    h = np.linspace(0.0, 1.0, samples)
    gradients = {float(t): _model_probe("heightGradient(t, h)", values, ["model/height_gradient.glsl"], h=h, t=float(t))
                 for t in types}
    return {"h": h, "types": tuple(float(t) for t in types), "gradient": gradients,
            "stratus": tuple(values["stratus_gradient"]), "cumulus": tuple(values["cumulus_gradient"])}


# --- 3. noise --------------------------------------------------------------------------------

def _seam_ratio(image: np.ndarray) -> float:
    """Mean |step| across the tile seams (the middle row and column) over the mean |step| anywhere.

    About 1 where the noise tiles; well above 1 where a seam shows.
    """
    n = image.shape[0] // 2
    dx, dy = np.abs(np.diff(image, axis=1)), np.abs(np.diff(image, axis=0))
    seam = np.concatenate([dx[:, n - 1], dy[n - 1, :]])
    return float(seam.mean() / np.concatenate([dx.ravel(), dy.ravel()]).mean())


def noise_slices(values: Mapping[str, Any], height: float = 0.37) -> dict[str, Any]:
    """baseShape and detailErosion (model/density.glsl) over a 2x2 block of their tiles, one xz slice.

    Sampled by the shader from the renderer's baked textures (REPEAT, trilinear), two
    samples per texel, so a seam, if there were one, would be in the middle row and column.
    """
    from ...render.noise import NoiseTextures
    from ...probe import context

    noise = NoiseTextures.create(context(), values)
    textures = {"u_baseNoise": noise.base, "u_detailNoise": noise.detail, "u_weatherMap": noise.weather}
    out: dict[str, Any] = {"height": height}
    try:
        for name, function, scale, size in (("base", "baseShape", "base_scale", "base_noise_size"),
                                            ("detail", "detailErosion", "detail_scale", "detail_noise_size")):
            n = 4 * int(values[size])  # two tiles of two samples per texel
            u = (np.arange(n) + 0.5) / n * 2.0 * float(values[scale])
            x, z = (c.ravel() for c in np.meshgrid(u, u))
            image = _model_probe(f"{function}(vec3(x, y, z))", values, ["model/density.glsl"], textures,
                                 x=x, z=z, y=height * float(values[scale])).reshape(n, n)
            out[name] = image
            out[f"{name}_seam_ratio"] = _seam_ratio(image)
    finally:
        noise.release()
    return out


# --- 4. erosion ------------------------------------------------------------------------------

def erosion_curves(values: Mapping[str, Any], profiles=(0.2, 0.4, 0.6, 0.8, 1.0),
                   details=(0.0, 0.25, 0.5, 0.75, 1.0), detail_profile: float = 0.8, samples: int = 201) -> dict[str, Any]:
    """Density against the base noise N: erodeByProfile(N, dp) for several profiles dp, and
    erodeByDetail(erodeByProfile(N, detail_profile), detail) for several detail values."""
    base = np.linspace(0.0, 1.0, samples)
    density = ["model/density.glsl"]
    by_profile = {float(dp): _model_probe("erodeByProfile(n, dp)", values, density, n=base, dp=float(dp))
                  for dp in profiles}
    by_detail = {float(dd): _model_probe("erodeByDetail(erodeByProfile(n, dp), dd)", values, density,
                                         n=base, dp=float(detail_profile), dd=float(dd))
                 for dd in details}
    return {"base": base, "by_profile": by_profile, "by_detail": by_detail, "detail_profile": float(detail_profile),
            "erosion": float(values["erosion"]), "density_multiplier": float(values["density_multiplier"])}


# --- 5. multiple-scattering octaves ----------------------------------------------------------

def octave_contributions(values: Mapping[str, Any], angles_deg=(20.0, 90.0), tau_max: float = 10.0,
                         samples: int = 201) -> dict[str, Any]:
    """Each octave b^i p(cos theta; c^i g) exp(-a^i tau) and their sum, against the optical depth
    tau toward the sun, through scatteringOctaves with the renderer's phase function (cloudPhase)."""
    tau = np.linspace(0.0, tau_max, samples)
    n = int(values["ms_octaves"])
    abc = tuple(float(values[k]) for k in ("ms_a", "ms_b", "ms_c"))
    includes = ["lighting/cloud_phase.glsl", "lighting/multiple_scattering.glsl"]
    expression = "scatteringOctaves(mu, tau, {first}, {last}, vec3(a, b, c))"
    out: dict[str, Any] = {"tau": tau, "angles_deg": tuple(float(a) for a in angles_deg), "octaves": n,
                           "abc": abc, "phase_function": values["phase_function"], "per_octave": {}, "total": {}}
    for angle in angles_deg:
        mu = math.cos(math.radians(angle))

        def octaves(first: int, last: int) -> np.ndarray:
            return _model_probe(expression.format(first=first, last=last), values, includes,
                                tau=tau, mu=mu, a=abc[0], b=abc[1], c=abc[2])

        out["per_octave"][float(angle)] = [octaves(i, i + 1) for i in range(n)]
        out["total"][float(angle)] = octaves(0, n)
    return out


# --- 6. naive against Hillaire integration ---------------------------------------------------

def step_convergence(depths=(1.0, 4.0), steps=tuple(2 ** k for k in range(7)), length: float = 1000.0) -> dict[str, Any]:
    """Relative error of the in-scattered radiance along a ray into a cloud (step_march.glsl) against
    its exact value 1 - exp(-tau), naive sum and Hillaire's step, by step length.

    ``order`` is the slope of log error against log step over 4 steps and more (the first
    steps are not yet asymptotic); from 64 steps on, Hillaire's error nears float32's 1e-6.
    """
    steps = np.asarray(steps, np.float64)
    out: dict[str, Any] = {"steps": steps, "step_m": length / steps, "length": length,
                           "depths": tuple(float(t) for t in depths), "radiance": {}, "error": {}, "order": {}}
    for tau in depths:
        exact = -math.expm1(-tau)
        for method, flag in (("naive", 0.0), ("hillaire", 1.0)):
            radiance = evaluate("marchRisingCloud(tau, len, steps, hillaire)", includes=["step_march.glsl"],
                                include_dirs=[FIGURES_GLSL], tau=float(tau), len=length, steps=steps,
                                hillaire=flag).astype(np.float64)
            error = np.abs(radiance / exact - 1.0)
            out["radiance"][(float(tau), method)] = radiance
            out["error"][(float(tau), method)] = error
            fit = steps >= 4
            out["order"][(float(tau), method)] = float(-np.polyfit(np.log(steps[fit]), np.log(error[fit]), 1)[0])
    return out


# --- 7. blue and white noise -----------------------------------------------------------------

def noise_spectra(size: int = 64, seed: int = 7) -> dict[str, Any]:
    """The renderer's first blue-noise texture and white noise of the same size and range, with the
    radially averaged power spectrum of each."""
    from ...render.bluenoise import blue_noise_textures, radial_power_spectrum

    blue = blue_noise_textures(size)[0].astype(np.float64)
    white = np.random.default_rng(seed).random((size, size))
    out: dict[str, Any] = {"blue": blue, "white": white}
    for name, image in (("blue", blue), ("white", white)):
        out[f"{name}_freq"], out[f"{name}_power"] = radial_power_spectrum(image)
    return out


# --- 8. the optimisation ladder --------------------------------------------------------------

def _number(row: Mapping[str, Any], key: str, where: str, *, optional: bool = False) -> float | None:
    value = row.get(key)
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PlaygroundError(f"{where}: key {key!r} must be a finite number, got {value!r}")
    return float(value)


def ladder(path: Path) -> dict[str, Any]:
    """The rungs, their ms per frame, speed-up and PSNR from ``playground bench --json``'s file."""
    try:
        rows = json.loads(Path(path).read_text())
    except OSError as exc:
        raise PlaygroundError(f"--bench {path}: {exc.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        line = f"line {exc.lineno}: {exc.msg}" if isinstance(exc, json.JSONDecodeError) else "not UTF-8 text"
        raise PlaygroundError(f"--bench {path}: {line}") from None
    if not isinstance(rows, list) or not rows:
        raise PlaygroundError(f"--bench {path}: expected a non-empty list of rungs, as 'playground bench --json' writes")
    names, ms, speedup, psnr, step = [], [], [], [], []
    for i, row in enumerate(rows):
        where = f"--bench {path}: rung {i + 1}"
        if not isinstance(row, dict) or not isinstance(row.get("rung"), str):
            raise PlaygroundError(f"{where}: expected an object with a 'rung' name")
        names.append(row["rung"])
        ms.append(_number(row, "ms", where))
        if ms[-1] <= 0:
            raise PlaygroundError(f"{where}: key 'ms' must be above 0, got {ms[-1]!r}")
        speedup.append(_number(row, "speedup", where))
        step.append(_number(row, "step_size", where))
        psnr_db = _number(row, "psnr_db", where, optional=True)
        psnr.append(math.nan if psnr_db is None else psnr_db)
    return {"rungs": tuple(names), "ms": np.array(ms), "speedup": np.array(speedup),
            "psnr_db": np.array(psnr), "step_size": np.array(step), "source": str(path)}
