"""The live window's camera and sun controls: orbit, look, zoom, fly, and the sun under the pointer.

:class:`CameraControl` turns input into parameter changes: each move computes
new ``camera_position`` / ``camera_target`` (or ``sun_elevation`` /
``sun_azimuth``) and hands them to the window's ``set_params``, which checks
them against the schema like any slider. :meth:`CameraControl.view_ray` is the
host's copy of ``cameraRay`` in ``glsl/render/camera.glsl``, for picking.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping

import numpy as np

from .. import schema
from ..schema import tidy


def orbit_vector(v: np.ndarray, yaw_deg: float, pitch_deg: float, limit: float = 89.0) -> np.ndarray:
    """``v`` turned by yaw about +y and by pitch toward +y, its pitch kept inside +-limit degrees."""
    r = float(np.linalg.norm(v))
    if r == 0.0:
        return v
    yaw = math.atan2(v[0], -v[2]) + math.radians(yaw_deg)
    pitch = math.asin(max(-1.0, min(1.0, v[1] / r))) + math.radians(pitch_deg)
    pitch = max(-math.radians(limit), min(math.radians(limit), pitch))
    return r * np.array([math.sin(yaw) * math.cos(pitch), math.sin(pitch), -math.cos(yaw) * math.cos(pitch)])


def _sphere_hits(o: np.ndarray, d: np.ndarray, r: float) -> list[float]:
    """The ray parameters where o + t d (d unit, o from the sphere's centre) crosses the sphere of radius r,
    in float64 (metres stay exact at planet sizes)."""
    b = float(np.dot(o, d))
    disc = b * b - (float(np.dot(o, o)) - r * r)
    if disc < 0.0:
        return []
    root = np.sqrt(disc)
    return [-b - root, -b + root]


class CameraControl:
    """Camera and sun moves on the window's values.

    Parameters
    ----------
    values : returns the current parameter values.
    set_params : applies several checked values at once (``App.set_params``).
    window_size : returns the window's size in screen coordinates (for picking).
    """

    def __init__(self, values: Callable[[], Mapping[str, Any]], set_params: Callable[[Mapping[str, Any], str], bool],
                 window_size: Callable[[], tuple[int, int]]) -> None:
        self._values = values
        self._set_params = set_params
        self._window_size = window_size

    def _camera(self) -> tuple[np.ndarray, np.ndarray]:
        values = self._values()
        return (np.array(values["camera_position"], dtype=np.float64),
                np.array(values["camera_target"], dtype=np.float64))

    def _set_camera(self, position: np.ndarray, target: np.ndarray) -> None:
        lo, hi = schema.BY_NAME["camera_position"].min, schema.BY_NAME["camera_position"].max
        clamp = lambda v: tuple(tidy(min(max(float(c), lo), hi)) for c in v)  # noqa: E731
        self._set_params({"camera_position": clamp(position), "camera_target": clamp(target)}, "camera")

    def orbit(self, yaw_deg: float, pitch_deg: float) -> None:
        """Move the camera around its target (left drag)."""
        pos, target = self._camera()
        self._set_camera(target + orbit_vector(pos - target, yaw_deg, -pitch_deg), target)

    def look(self, yaw_deg: float, pitch_deg: float) -> None:
        """Turn the view about the camera (right drag): the target moves around the camera."""
        pos, target = self._camera()
        self._set_camera(pos, pos + orbit_vector(target - pos, yaw_deg, pitch_deg))

    def zoom(self, steps: float) -> None:
        """Move the camera toward (steps > 0) or away from its target (the wheel)."""
        pos, target = self._camera()
        offset = (pos - target) * 0.85 ** steps
        if np.linalg.norm(offset) < 10.0:
            return
        self._set_camera(target + offset, target)

    def fly(self, forward: float, right: float, up: float, seconds: float) -> None:
        """Move camera and target together (WASD, Q/E), at a speed that grows with altitude."""
        pos, target = self._camera()
        f = target - pos
        f /= max(np.linalg.norm(f), 1e-9)
        r = np.cross(f, [0.0, 1.0, 0.0])
        r /= max(np.linalg.norm(r), 1e-9)
        speed = max(200.0, abs(pos[1]))  # m/s
        move = speed * seconds * (forward * f + right * r + up * np.array([0.0, 1.0, 0.0]))
        self._set_camera(pos + move, target + move)

    def view_ray(self, x: float, y: float) -> np.ndarray:
        """The world direction through window point (x, y), as ``cameraRay`` in camera.glsl."""
        w, h = self._window_size()
        pos, target = self._camera()
        forward = (target - pos) / max(np.linalg.norm(target - pos), 1e-9)
        world_up = np.array([0.0, 0.0, -1.0]) if abs(forward[1]) > 0.999 else np.array([0.0, 1.0, 0.0])
        right = np.cross(forward, world_up)
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        half = math.tan(math.radians(self._values()["fov"]) * 0.5)
        u, v = x / max(w, 1), 1.0 - y / max(h, 1)
        ndc = np.array([(u * 2 - 1) * w / max(h, 1), v * 2 - 1]) * half
        d = forward + ndc[0] * right + ndc[1] * up
        return d / np.linalg.norm(d)

    def map_point(self, x: float, y: float) -> tuple[float, float]:
        """The world (x, z) under window point (x, y) in the top-down map views (``coverage``, ``type``):
        the host's copy of ``mapPosition`` in glsl/render/clouds.frag (one tile across the height, -z up)."""
        w, h = self._window_size()
        values = self._values()
        u, v = x / max(w, 1) - 0.5, 0.5 - y / max(h, 1)
        scale = values["coverage_scale"]
        pos = values["camera_position"]
        return pos[0] + u * w / max(h, 1) * scale, pos[2] - v * scale

    def altitude_point(self, x: float, y: float, altitude: float) -> np.ndarray | None:
        """Where the view ray through window point (x, y) first meets the sphere of ``altitude`` above the
        planet (the layer's geometry in glsl/model/layer.glsl), or None where it does not: it misses, points
        away, or meets the ground first from below."""
        origin, _ = self._camera()
        d = self.view_ray(x, y)
        radius = float(self._values()["planet_radius"])
        centre = np.array([0.0, -radius, 0.0])
        hits = [t for t in _sphere_hits(origin - centre, d, radius + altitude) if t > 0.0]
        if not hits:
            return None
        t = min(hits)
        ground = [g for g in _sphere_hits(origin - centre, d, radius) if g > 0.0]
        if ground and min(ground) < t:
            return None
        return origin + t * d

    def point_sun(self, x: float, y: float) -> None:
        """Put the sun in the direction under window point (x, y) (Ctrl+left or middle drag)."""
        d = self.view_ray(x, y)
        el_p, az_p = schema.BY_NAME["sun_elevation"], schema.BY_NAME["sun_azimuth"]
        elevation = min(max(math.degrees(math.asin(max(-1.0, min(1.0, d[1])))), el_p.min), el_p.max)
        azimuth = math.degrees(math.atan2(d[0], -d[2])) % 360.0
        self._set_params({"sun_elevation": round(elevation, 2), "sun_azimuth": min(round(azimuth, 2), az_p.max)}, "sun")
