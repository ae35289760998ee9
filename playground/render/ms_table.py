"""``ms_model = table``: the higher orders of scattering as a table fitted to the path-traced truth.

At a lit sample the clouds pass adds, beside single scattering, ``sigma_s rho E M(tau_sun, tau_below;
mu_sun, coverage, g)`` (``glsl/lighting/ms_table.glsl``): ``E`` the sunlight that reaches the
layer, ``tau_sun`` the optical depth toward the sun, ``tau_below`` the optical depth on the same line past
the sample (the cloud shadow map's), ``mu_sun`` the sine of the sun's elevation, ``coverage`` the global
coverage and ``g`` the phase function's asymmetry (:func:`playground.phase.asymmetry`), the last three the
same along a ray. ``M`` is a table of nodes on five axes: the depths mapped onto [0, 1] by
``tau / (tau + K)`` (:data:`SCALES`), ``mu_sun`` over [0, 1], the coverage over [:data:`COVERAGE_MIN`, 1]
and g over [:data:`G_MIN`, 1], each clamped there; between nodes it is multilinear (the texture's bilinear
filter over the depths, the ray's blend of eight layers over the rest), so the fit
(:mod:`playground.truth.train_ms`) is linear in the nodes' values.

This module is the one place that knows the axes: the shader's constants come from
:func:`table_defines`, and :func:`evaluate` is the same table in numpy (a test holds the two together).

The committed model is ``glsl/lighting/ms_table.json`` in the shader library (a copy of the library
carries its own): ``{"manifest": {...}, "shape": [n_mu, n_coverage, n_g, n_below, n_sun], "values": [...]}``,
the values with the sun's depth fastest.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from ..errors import PlaygroundError
from ..files import display_path

#: The table's file inside the shader library.
TABLE_FILE = "lighting/ms_table.json"
#: x = tau / (tau + K) on the depth axes: K of (sun, below), the texture's x and y.
SCALES = (2.0, 8.0)
#: The coverage axis spans [COVERAGE_MIN, 1] (the truth set's range), clamped there.
COVERAGE_MIN = 0.25
#: The asymmetry's axis spans [G_MIN, 1] (the shipped phase functions' g: 0.33 to 0.96), clamped there.
G_MIN = 0.3
#: The nodes per axis: (mu_sun, coverage, g, below, sun).
SHAPE = (3, 3, 3, 4, 8)


def table_defines() -> dict[str, float | int]:
    """The axes' constants as the clouds pass's defines."""
    return {"MS_TABLE_SUN_SCALE": SCALES[0], "MS_TABLE_BELOW_SCALE": SCALES[1], "MS_TABLE_COVERAGE_MIN": COVERAGE_MIN,
            "MS_TABLE_G_MIN": G_MIN, "MS_TABLE_MU_NODES": SHAPE[0], "MS_TABLE_COVERAGE_NODES": SHAPE[1],
            "MS_TABLE_G_NODES": SHAPE[2]}


def coordinates(tau_sun, tau_below, mu_sun, coverage, g) -> np.ndarray:
    """(..., 5): each axis's position in [0, 1], in the table's order (mu_sun, coverage, g, below, sun)."""
    tau_sun, tau_below, mu_sun, coverage, g = np.broadcast_arrays(*(np.asarray(a, np.float64) for a in
                                                                     (tau_sun, tau_below, mu_sun, coverage, g)))
    ts, tb = np.maximum(tau_sun, 0.0), np.maximum(tau_below, 0.0)
    return np.stack([np.clip(mu_sun, 0.0, 1.0), np.clip((coverage - COVERAGE_MIN) / (1.0 - COVERAGE_MIN), 0.0, 1.0),
                     np.clip((g - G_MIN) / (1.0 - G_MIN), 0.0, 1.0), tb / (tb + SCALES[1]), ts / (ts + SCALES[0])],
                    axis=-1)


def hat_weights(x: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The two nodes each position x in [0, 1] lies between on an axis of n nodes, and the second's weight."""
    u = np.clip(x, 0.0, 1.0) * (n - 1)
    i0 = np.minimum(np.floor(u).astype(int), max(n - 2, 0))
    return i0, np.minimum(i0 + 1, n - 1), u - i0


def node_weights(x: np.ndarray, n: int) -> np.ndarray:
    """(..., n): every node's hat weight at the positions x."""
    i0, i1, f = hat_weights(np.asarray(x, np.float64), n)
    out = np.zeros(np.shape(x) + (n,))
    np.put_along_axis(out, i0[..., None], (1.0 - f)[..., None], axis=-1)
    np.put_along_axis(out, i1[..., None], np.take_along_axis(out, i1[..., None], axis=-1) + f[..., None], axis=-1)
    return out


def evaluate(table: np.ndarray, tau_sun, tau_below, mu_sun, coverage, g) -> np.ndarray:
    """M at the given inputs: ``table`` (n_mu, n_coverage, n_g, n_below, n_sun), multilinear between its nodes."""
    x = coordinates(tau_sun, tau_below, mu_sun, coverage, g)
    w = [node_weights(x[..., k], table.shape[k]) for k in range(5)]
    return np.einsum("...a,...b,...c,...d,...e,abcde->...", *w, np.asarray(table, np.float64))


@dataclass(frozen=True)
class Table:
    values: np.ndarray  # (n_mu, n_coverage, n_g, n_below, n_sun) float32
    manifest: dict

    @staticmethod
    def read(path: Path) -> "Table":
        try:
            data = json.loads(Path(path).read_text())
            shape = tuple(int(n) for n in data["shape"])
            values = np.asarray(data["values"], np.float32)
            if len(shape) != 5 or min(shape) < 2 or values.size != int(np.prod(shape)):
                raise ValueError(f"shape {list(shape)} with {values.size} values (five axes of at least 2 nodes)")
            if shape[:3] != SHAPE[:3]:
                raise ValueError(f"shape {list(shape)}: the sun's height, the coverage and g must have "
                                 f"{SHAPE[0]}, {SHAPE[1]} and {SHAPE[2]} nodes (the shader's)")
            if not np.all(np.isfinite(values)):
                raise ValueError("a value is not finite")
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise PlaygroundError(f"{display_path(Path(path))}: not a multiple-scattering table: {e}") from None
        return Table(values.reshape(shape), dict(data.get("manifest", {})))

    def write_json(self) -> bytes:
        payload: dict[str, Any] = {"manifest": self.manifest, "shape": list(self.values.shape),
                                   "values": [round(float(v), 7) for v in self.values.ravel()]}
        return (json.dumps(payload, indent=1) + "\n").encode()


def texture(ctx: moderngl.Context, values: np.ndarray, channels: int = 1) -> moderngl.Texture:
    """A 3-D float texture of ``values`` ((n_mu, n_coverage, n_g, n_below, n_sun), or (..., channels)): the
    depths its x and y, linear and clamped, the (mu_sun, coverage, g) nodes its layers, g's fastest."""
    values = np.ascontiguousarray(values, np.float32)
    n_mu, n_coverage, n_g, n_below, n_sun = values.shape[:5]
    tex = ctx.texture3d((n_sun, n_below, n_mu * n_coverage * n_g), channels, values.tobytes(), dtype="f4")
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = tex.repeat_z = False
    return tex
