"""Painting the weather map in the live window: the mouse's own path (GLFW's buttons as the controls read
them, the pointer as X and imgui see it), the texels it changes against numpy discs, where they land in the
rendered picture, and the painting saved and loaded with its preset."""

from __future__ import annotations

import math

import numpy as np
import pytest

from playground.world import paint

pytestmark = pytest.mark.window

SCALE = 30000.0  # coverage_scale
SIZE = 256       # weather_size (the default: no extra bake)


def move_pointer(app, x: float, y: float) -> None:
    """As in test_window: X warps the pointer (what the controls read), imgui hears of it by its callback."""
    import ctypes

    import glfw
    from imgui_bundle import imgui

    glfw.set_cursor_pos(app.window, x, y)
    imgui.backends.glfw_cursor_pos_callback(ctypes.cast(app.window, ctypes.c_void_p).value, x, y)


@pytest.fixture
def buttons(monkeypatch):
    """The mouse buttons GLFW reports as held (Xvfb has nobody to press them)."""
    import glfw

    import playground.window.controls as controls

    held: set[int] = set()
    monkeypatch.setattr(controls.glfw, "get_mouse_button", lambda win, b: glfw.PRESS if b in held else glfw.RELEASE)
    return held


def disc(centre: tuple[float, float], radius: float) -> np.ndarray:
    """The texels whose centres lie within ``radius`` of ``centre`` (x, y in texels), the tile periodic."""
    c = np.arange(SIZE) + 0.5
    dx = np.minimum(np.abs(c - centre[0]), SIZE - np.abs(c - centre[0]))
    dy = np.minimum(np.abs(c - centre[1]), SIZE - np.abs(c - centre[1]))
    return np.hypot(dx[None, :], dy[:, None]) <= radius


def capsule(a: tuple[float, float], b: tuple[float, float], radius: float) -> np.ndarray:
    """The texels within ``radius`` of the segment a-b (away from the tile's edges)."""
    c = np.arange(SIZE) + 0.5
    px, py = np.meshgrid(c, c)
    ab = np.subtract(b, a)
    t = np.clip(((px - a[0]) * ab[0] + (py - a[1]) * ab[1]) / ab.dot(ab), 0.0, 1.0)
    return np.hypot(px - a[0] - t * ab[0], py - a[1] - t * ab[1]) <= radius


def wind_texels(values, time: float, xz: tuple[float, float]) -> tuple[float, float]:
    """Texels of world (x, z) on the noise map: (xz - wind drift) / coverage_scale, as glsl/model/wind.glsl
    offsets it (toward wind_direction, clockwise from -z)."""
    a = math.radians(values["wind_direction"])
    drift = values["wind_speed"] * time
    x, z = xz[0] - math.sin(a) * drift, xz[1] + math.cos(a) * drift
    return (x / SCALE % 1.0) * SIZE, (z / SCALE % 1.0) * SIZE


def changed(layer) -> np.ndarray:
    return (layer[..., :2] != paint.NEUTRAL).any(axis=2)


def test_a_drag_in_the_coverage_view_paints_exactly_the_texels_under_the_brush(make_app, buttons):
    import glfw

    app = make_app(size=(400, 200))
    assert app.set_params({"view": "coverage", "coverage": 0.05, "coverage_softness": 0.05, "taa_frames": 1, "blue_noise": False, "wind_speed": 40.0, "wind_direction": 30.0,
                           "camera_position": (4000.0, 1000.0, -24700.0), "camera_target": (4000.0, 1000.0, -34700.0)})
    app.time = 100.0  # 4 km of wind drift: the noise map is read 4 km upwind
    app.capture = True
    app.step()
    before = app.last_scene
    painter = app.painter
    painter.active, painter.radius, painter.strength = True, 5.0, 1.0

    # Over the panel: imgui has the mouse, nothing is painted.
    move_pointer(app, 100, 100)
    app.step()
    buttons.add(glfw.MOUSE_BUTTON_LEFT)
    app.step()
    assert painter.layer is None
    buttons.clear()
    app.step()

    # One press over the map: one disc, centred on the world point under the pointer (the map view spans
    # one tile across the window's height, -z up, centred under the camera), read upwind.
    w, h = app.window_size()
    px, py = 300.0, 120.0
    xz = (4000.0 + (px / w - 0.5) * w / h * SCALE, -24700.0 - (0.5 - py / h) * SCALE)
    a = wind_texels(app.values, app.time, xz)
    move_pointer(app, px, py)
    app.step()
    buttons.add(glfw.MOUSE_BUTTON_LEFT)
    app.step()
    # Planted: no wind offset (the simulated mode's lookup in noise mode): 160 texels differ (the disc lies
    # elsewhere); ignoring imgui's want_capture_mouse paints through the panel above (layer not None).
    np.testing.assert_array_equal(changed(painter.layer), disc(a, 5.0))
    assert (painter.layer[disc(a, 5.0), 0] == 255).all() and (painter.layer[..., 1] == paint.NEUTRAL).all()

    # The picture agrees: the coverage view brightens around the pointer or its copies a tile apart.
    # Measured: 84 pixels, the farthest 4.5 px from the pointer (bound 5.4), the centroid 0.66 px off
    # (bound 1); planted without the wind offset: farthest 30.4 px, centroid 26.9 px off.
    after = app.last_scene
    lit = np.argwhere(np.abs(after.astype(int) - before).max(axis=2) > 20)
    tile = h  # the view repeats the tile every window height
    off = (lit - (py, px) + tile / 2) % tile - tile / 2  # from the pointer or its nearest copy
    assert len(lit) > 20 and (np.hypot(*off.T) < 5.0 / SIZE * tile + 1.5).all()
    assert np.hypot(*off.mean(axis=0)) < 1.0

    # Dragged on with the button held: the stroke covers the capsule between both points, each texel raised
    # once (the union of dabs a quarter radius apart misses 0.04 texels of its radius at most; planted, dabs
    # at the two ends only, the inner capsule is not covered).
    px2, py2 = 350.0, 150.0
    xz2 = (4000.0 + (px2 / w - 0.5) * w / h * SCALE, -24700.0 - (0.5 - py2 / h) * SCALE)
    b = wind_texels(app.values, app.time, xz2)
    move_pointer(app, px2, py2)
    app.step()
    app.step()  # held still: nothing more
    mask = changed(painter.layer)
    assert (mask <= capsule(a, b, 5.0)).all() and (capsule(a, b, 4.95) <= mask).all()
    assert set(np.unique(painter.layer[mask, 0])) == {255}

    # Released, a right drag over the start erases (lowers) coverage there from the layer as it was.
    buttons.clear()
    app.step()
    move_pointer(app, px, py)
    app.step()
    buttons.add(glfw.MOUSE_BUTTON_RIGHT)
    app.step()
    app.step()  # held still: a stroke lowers each texel once (planted, each frame's dab added again: 79 differ)
    expected = np.clip(paint.NEUTRAL + 127 * mask - 127 * disc(a, 5.0), 1, 255)  # 128 there again
    np.testing.assert_array_equal(painter.layer[..., 0], expected)


def test_in_the_final_view_the_brush_lands_on_the_cloud_base_under_the_pointer(make_app, buttons):
    import glfw

    app = make_app(size=(160, 100))
    app.show_panel = False  # the pointer at the window's centre, which the panel would cover
    bottom, radius = 1500.0, 6360000.0
    target_xz = (6000.0, -12000.0)
    # The target on the base: the sphere of altitude cloud_bottom about the planet's centre (0, -R, 0).
    target_y = math.sqrt((radius + bottom) ** 2 - target_xz[0] ** 2 - target_xz[1] ** 2) - radius
    assert app.set_params({"coverage": 0.01, "coverage_softness": 0.01, "taa_frames": 1, "blue_noise": False, "wind_speed": 25.0, "wind_direction": 200.0,
                           "camera_position": (0.0, 200.0, 0.0),
                           "camera_target": (target_xz[0], target_y, target_xz[1])})
    app.time = 60.0
    app.capture = True
    painter = app.painter
    painter.active, painter.radius, painter.strength = True, 8.0, 1.0
    w, h = app.window_size()
    app.step()  # mapped: X warps the pointer only into a window it shows
    move_pointer(app, w / 2, h / 2)
    app.step()
    sky = app.last_scene
    buttons.add(glfw.MOUSE_BUTTON_LEFT)
    app.step()
    # Planted: the ray's crossing of the flat plane y = cloud_bottom instead of the sphere: 40 of the texels
    # differ (of the 200 in the disc; 13 km out the planet's curve lowers the base by 14 m, and the ray at
    # 5.5 degrees meets the plane about 1.2 texels further on).
    np.testing.assert_array_equal(changed(painter.layer), disc(wind_texels(app.values, app.time, target_xz), 8.0))
    for _ in range(3):  # the temporal filter's window fills with the new map
        app.step()
    cloud = app.last_scene
    # The picture agrees: a cloud whose base sits on the pointer, centred on it (the tile's copies of the
    # painting, 30 km apart, lie far off toward the horizon). Measured: bottom row 49 (the pointer at 50),
    # the columns' mean 79.6 (the pointer at 80).
    near = np.zeros((h, w), bool)
    near[h // 2 - 20:h // 2 + 4, w // 2 - 12:w // 2 + 12] = True
    rows, cols = np.nonzero((np.abs(cloud.astype(int) - sky).max(axis=2) > 8) & near)
    assert len(rows) > 10 and abs(rows.max() + 0.5 - h / 2) <= 1.5 and abs(cols.mean() + 0.5 - w / 2) <= 1.5


def test_a_preset_saved_from_the_window_brings_its_painting_back(make_app, buttons, tmp_path):
    import glfw

    app = make_app(size=(400, 200))
    painter = app.painter
    painter.active, painter.channel, painter.radius, painter.strength = True, "type", 7.0, 0.3
    app.step()  # mapped: X warps the pointer only into a window it shows
    move_pointer(app, 320, 60)  # above the horizon: the ray meets the base
    app.step()
    buttons.add(glfw.MOUSE_BUTTON_LEFT)
    app.step()
    buttons.clear()
    app.step()
    layer = painter.layer.copy()
    assert changed(layer).sum() > 100
    app.capture = True
    app.step()
    weather = app.renderer.weather_map()

    path = app.save_preset(tmp_path / "mine", "painted")
    assert (tmp_path / "mine.paint.png").is_file()  # planted, the window's save without the layer: missing
    app.load_preset("overcast")
    assert painter.layer is None  # planted, no layer loaded with the preset: the old painting stays
    app.load_preset(path)
    np.testing.assert_array_equal(painter.layer, layer)
    app.step()
    np.testing.assert_array_equal(app.renderer.weather_map(), weather)

    # Cleared and saved over it: the old painting goes, and the preset loads back unpainted.
    painter.set_layer(None)
    app.save_preset(path, "clean", overwrite=True)
    assert not (tmp_path / "mine.paint.png").exists()  # planted, the old file kept: it exists
    app.load_preset(path)
    assert painter.layer is None
