"""The simulated weather: a 2-D model of vapour, cloud water and buoyancy over heated ground, stepped as a
fragment pass on ping-pong textures at ``weather_size`` (docs/weather.md).

Each step (``glsl/weather/simulate.frag``, ``STEP_SECONDS`` of simulated time) advects the state by the
wind semi-Lagrangianly on the periodic tile, then lets the ground act on it: the heated ground raises the
buoyancy by day (the sun's elevation from :func:`playground.world.clock.sun_position`), the ground's water
evaporates into the vapour, strong thermals condense vapour into cloud water, and cloud water evaporates
where the air no longer rises. ``glsl/weather/weather_map.frag`` turns the state into the weather map the
cloud model reads (coverage, type and the local top), so that the rest of the model is unchanged.

The simulation runs only when the clock moves: :class:`SimulationPass` steps from its current state to the
clock's, or, when the clock went back or far ahead, from the nearest cached state of an earlier hour
(memory, then the disk cache), so that any moment of the day costs at most an hour of steps once the day
has been simulated once. Each day starts afresh at :data:`playground.world.clock.DAY_START` (see there).
"""

from __future__ import annotations

import functools
import hashlib
from typing import Any, Mapping

import moderngl
import numpy as np

from . import clock, land
from ..cache import Expect, cached_array, read_array
from ..errors import PlaygroundError
from ..gpu.passes import Pass
from ..gpu.sources import expand
from ..schema import params_glsl

#: simulated seconds per step
STEP_SECONDS = 60.0
#: steps between cached states (one simulated hour)
BUCKET_STEPS = 60
#: the surface map's channels: R heating (0 cold water .. 1 dry fields), G the ground's wetness, B how fast
#: it exchanges water with the air (0: none)
WATER = (0.0, 1.0, 1.0)
FOREST = (0.55, 0.7, 1.0)
FIELDS = (1.0, 0.4, 1.0)


def surface_map(seed: int, size: int) -> np.ndarray:
    """The ground under the tile, (size, size, 4) uint8, deterministic from ``seed``: the land's types
    (:func:`playground.world.land.land_types`) as the simulation sees them, lakes and sea (cold water),
    forest, and fields (bare ground heats and exchanges water as fields do). Row j is the map's
    v = (j + 0.5) / size (world z)."""
    rows = np.empty((4, 3))  # indexed by the land's types
    rows[[land.WATER, land.FOREST, land.FIELDS, land.BARE]] = WATER, FOREST, FIELDS, FIELDS
    out = rows[land.land_types(seed, size)]
    rgba = np.concatenate([out, np.ones((size, size, 1))], axis=2)
    return np.round(rgba * 255).astype(np.uint8)


def insolation(values: Mapping[str, Any], clock_s: float) -> float:
    """The sunlight on level ground as a fraction of the overhead sun's: sin(elevation), 0 at night."""
    el, _ = clock.sun_position(values["latitude"], values["day_of_year"], (clock_s % clock.DAY) / 3600.0)
    return max(0.0, float(np.sin(np.radians(el))))


def wind_uv(values: Mapping[str, Any]) -> tuple[float, float]:
    """The wind in map units (tiles) per simulated second; the map's u is world x, v is world z."""
    a = np.radians(values["wind_direction"])
    k = values["wind_speed"] / values["coverage_scale"]
    return float(np.sin(a) * k), float(-np.cos(a) * k)


def step_of(values: Mapping[str, Any], time: float) -> int:
    """The step of the day the clock is at, at ``time``: 0 before the day starts."""
    seconds = clock.clock_seconds(values, time) % clock.DAY - clock.DAY_START * 3600.0
    return max(0, int(seconds // STEP_SECONDS))


@functools.lru_cache(maxsize=8)
def _surface(seed: int, size: int) -> np.ndarray:
    return surface_map(seed, size)


#: the values the state depends on (with the surface, the step shader's source and the GL renderer)
STATE_PARAMS = ("noise_seed", "weather_size", "wind_speed", "wind_direction", "coverage_scale",
                "thermal_strength", "latitude", "day_of_year", "lapse_rate")


class SimulationPass(Pass):
    """Steps the state to the frame's clock (see the module's doc) and publishes it.

    ``surface`` overrides the generated ground (a (size, size, 4) uint8 array), for tests and loaded maps.
    """

    def __init__(self, name: str, fragment: str, **kw) -> None:
        super().__init__(name, fragment, **kw)
        self.surface: np.ndarray | None = None
        self.steps_run = 0  # steps drawn in all (what the catch-up saves, tests count)
        self._tex: list[moderngl.Texture] = []
        self._fbo: list[moderngl.Framebuffer] = []
        self._surface_tex: moderngl.Texture | None = None
        self._current = 0  # which of the two textures holds the state
        self._step: int | None = None  # the state's step, None: none yet
        self._key: tuple | None = None
        self._buckets: dict[int, np.ndarray] = {}
        self._stepped = False

    # -- what the state depends on ----------------------------------------------------------------
    def ground(self, values: Mapping[str, Any]) -> np.ndarray:
        """The surface map the simulation runs over."""
        return self.surface if self.surface is not None else _surface(values["noise_seed"], values["weather_size"])

    def _state_key(self, renderer, values: Mapping[str, Any]) -> tuple:
        """What the state depends on: the values, the ground, the step shader's text, the GL renderer."""
        # The step shader as the driver reads it, its includes and all (a copy of the library's, if the renderer has one).
        source = expand(renderer.glsl_root / self.fragment, roots=(renderer.glsl_root,),
                        virtual={"params.glsl": params_glsl()}).text.encode()
        surface = self.ground(values)
        if surface.shape[0] != values["weather_size"]:
            raise PlaygroundError(f"weather surface is {surface.shape[0]} texels wide; weather_size is "
                                  f"{values['weather_size']}")
        return (tuple(float(values[n]) for n in STATE_PARAMS), id(surface), hashlib.sha256(source).hexdigest()[:16],
                renderer.ctx.info.get("GL_RENDERER", ""))

    def _prepare(self, renderer, values: Mapping[str, Any]) -> None:
        key = self._state_key(renderer, values)
        if key == self._key:
            return
        self.release()
        size = int(values["weather_size"])
        for _ in range(2):
            tex = renderer.ctx.texture((size, size), 4, dtype="f4")
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = True
            self._tex.append(tex)
            self._fbo.append(renderer.ctx.framebuffer([tex]))
        surface = self.ground(values)
        self._surface_tex = renderer.ctx.texture((size, size), 4, np.ascontiguousarray(surface).tobytes())
        self._surface_tex.repeat_x = self._surface_tex.repeat_y = True
        self._key = key
        # The disk cache's key names the ground by its content (an id names it in this process only).
        self._disk_key = repr((key[0], hashlib.sha256(surface.tobytes()).hexdigest()[:16], *key[2:]))

    def initial_state(self, values: Mapping[str, Any]) -> np.ndarray:
        """The morning's state: vapour at the ground's wetness, no cloud water, no buoyancy."""
        surface = self.ground(values)
        state = np.zeros(surface.shape[:2] + (4,), np.float32)
        state[..., 0] = 0.5 * surface[..., 1] / 255.0
        return state

    # -- the pass ---------------------------------------------------------------------------------
    def output(self, renderer, frame) -> moderngl.Framebuffer:
        self._prepare(renderer, frame.values)
        return self._fbo[self._current]

    def extra_uniforms(self, renderer, frame, first_unit: int) -> dict[str, Any]:
        self._surface_tex.use(first_unit)
        self._unit = first_unit + 1
        return {"u_surface": first_unit, "u_state": self._unit}

    def execute(self, renderer, frame, program, uniforms, fbo) -> None:
        values = frame.values
        target = step_of(values, frame.uniforms["u_time"])
        self._stepped = False
        if self._step is None or target < self._step or target - self._step > BUCKET_STEPS:
            self._restart(renderer, values, target)
        while self._step < target:
            self._draw_step(renderer, program, uniforms, values)
            if self._step % BUCKET_STEPS == 0:
                self._store(values, self._step)

    def _restart(self, renderer, values, target: int) -> None:
        """Load the latest cached state at or before ``target`` (the morning's when none)."""
        bucket = target // BUCKET_STEPS
        for b in range(bucket, 0, -1):
            state = self._buckets.get(b) if b in self._buckets else self._load(values, b)
            if state is not None:
                self._write(state, b * BUCKET_STEPS)
                return
        self._write(self.initial_state(values), 0)

    def _write(self, state: np.ndarray, step: int) -> None:
        self._tex[self._current].write(np.ascontiguousarray(state, np.float32).tobytes())
        self._step = step
        self._stepped = True

    def _draw_step(self, renderer, program, uniforms, values) -> None:
        clock_s = clock.DAY_START * 3600.0 + (self._step + 0.5) * STEP_SECONDS
        source, dest = self._current, 1 - self._current
        self._tex[source].use(self._unit)
        step_uniforms = {**uniforms, "u_state": self._unit, "u_stepSeconds": STEP_SECONDS,
                         "u_windUv": wind_uv(values), "u_insolation": insolation(values, clock_s)}
        renderer.draw_pass(self, program, step_uniforms, self._fbo[dest])
        self._current, self._step = dest, self._step + 1
        self.steps_run += 1
        self._stepped = True

    # -- the cache of hourly states ---------------------------------------------------------------
    def _cache_params(self, bucket: int) -> dict:
        return {"key": self._disk_key, "bucket": bucket, "dt": STEP_SECONDS, "per": BUCKET_STEPS}

    def _state_expect(self, values) -> Expect:
        size = int(values["weather_size"])
        return Expect((size, size, 4), "float32")

    def _load(self, values, bucket: int) -> np.ndarray | None:
        state = read_array("weather-state", self._cache_params(bucket), self._state_expect(values))
        if state is not None:
            self._buckets[bucket] = state
        return state

    def _store(self, values, step: int) -> None:
        bucket = step // BUCKET_STEPS
        if bucket in self._buckets:
            return
        state = self.state()
        self._buckets[bucket] = state
        cached_array("weather-state", self._cache_params(bucket), lambda: state, self._state_expect(values))

    def state(self) -> np.ndarray:
        """The current state, (size, size, 4) float32: vapour, cloud water, buoyancy, 0."""
        tex = self._tex[self._current]
        return np.frombuffer(tex.read(), np.float32).reshape(tex.size[1], tex.size[0], 4).copy()

    @property
    def step(self) -> int | None:
        return self._step

    def ran(self, key) -> None:
        self.runs += 1
        if self._stepped:
            self.version += 1

    def publish(self, frame, fbo) -> None:
        frame.textures[self.name] = self._tex[self._current]

    def forget(self) -> None:
        super().forget()
        self._step = None

    def release(self) -> None:
        if self._fbo:
            self._fbo[0].ctx.detect_framebuffer(0).use()  # never leave a released framebuffer bound
        for obj in (*self._fbo, *self._tex):
            obj.release()
        if self._surface_tex is not None:
            self._surface_tex.release()
        self._fbo, self._tex, self._surface_tex = [], [], None
        self._buckets.clear()
        self._key = None
        self.forget()
