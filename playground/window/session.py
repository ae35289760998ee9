"""The window's preset session: the open preset file, loaded, watched and saved.

:class:`PresetSession` loads a preset into the window's values, watches its
file so that a saved edit applies the values that changed in it (sliders moved
by hand keep theirs), and saves the current values as a preset, atomically;
the preset's painted layer (:mod:`playground.world.paint`) is loaded and saved with it. A
preset that does not read changes nothing: the reason is kept in
:attr:`PresetSession.error` for the overlay, and the file stays watched so that
fixing it applies it.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from .. import PRESETS_ROOT
from ..world import paint
from .. import presets, schema
from ..errors import PlaygroundError
from ..files import display_path
from ..watch import FileWatcher, Settler
from .host import WindowHost



class PresetSession:
    """The open preset of an :class:`~playground.window.app.App`."""

    def __init__(self, app: WindowHost, settler: Settler) -> None:
        self.app = app
        self.path: Path | None = None
        #: why the open preset does not apply (None: it does)
        self.error: str | None = None
        #: parameters in the file that the schema does not know
        self.unknown: list[str] = []
        self._watch = FileWatcher(settler)
        self._values: dict[str, Any] = schema.defaults()  # the values the open preset file gave

    def target(self, name: str | Path) -> Path:
        """Where "save as" writes: a bare name goes to presets/NAME.toml, a path stays a path."""
        text = str(name)
        if "/" in text or os.sep in text or text.endswith(".toml"):
            path = Path(text)
        else:
            path = PRESETS_ROOT / text
        return path if path.suffix == ".toml" else path.with_suffix(".toml")

    def load(self, ref: str | Path) -> bool:
        """Load a preset (name or file): every value from it, the rest from the defaults.

        Unknown keys are reported and the known ones applied; a preset that does
        not read changes nothing and says why.
        """
        app = self.app
        try:
            path = presets.resolve(ref)
        except PlaygroundError as exc:
            app.message(str(exc), "error")
            return False
        self._open(path)
        try:
            preset = presets.read(path, strict=False)
        except PlaygroundError as exc:
            self.error = str(exc)
            self._values = schema.defaults()
            app.message(str(exc), "error")
            return False
        values = {**schema.defaults(), **preset.params}
        app.values = values
        self._values = dict(values)
        self._loaded(preset)
        self._load_paint(path)
        app.set_title(preset.name)
        return True

    def _load_paint(self, path: Path) -> None:
        """The preset's painted layer (``NAME.paint.png`` beside it) onto the map; a broken one is reported
        and the map is left unpainted."""
        try:
            layer = presets.paint_layer(path, self.app.values["weather_size"])
        except PlaygroundError as exc:
            self.app.message(str(exc), "error")
            layer = None
        self.app.painter.set_layer(layer)

    def _loaded(self, preset: presets.Preset) -> None:
        self.error = None
        self.unknown = list(preset.unknown)
        if preset.unknown:
            hints = []
            for name in preset.unknown:
                try:
                    schema.lookup(name, display_path(preset.path))
                except PlaygroundError as exc:
                    hints.append(str(exc))
            self.app.message("; ".join(hints) + " (ignored; the other values were applied)", "warning")
        else:
            self.app.message(f"preset {display_path(preset.path)} loaded")

    def _open(self, path: Path) -> None:
        """Make ``path`` the open preset, watched from its current version on."""
        for old in list(self._watch.baseline):
            self._watch.unwatch(old)
        self.path = path
        self._watch.watch([path])

    def poll(self) -> None:
        """Apply a saved edit of the open preset: only the values that changed in the file."""
        changes = self._watch.poll()
        if not changes:
            return
        self._watch.accept(changes)
        path = self.path
        if None in changes.values():
            self.error = f"{display_path(path)}: the preset file was deleted (values kept)"
            return
        try:
            preset = presets.read(path, strict=False)
        except PlaygroundError as exc:
            self.error = str(exc)
            return
        new = {**schema.defaults(), **preset.params}
        edited = {k: v for k, v in new.items() if v != self._values.get(k)}
        try:
            self.app.values = schema.override(self.app.values, edited, display_path(path))
        except PlaygroundError as exc:
            self.error = str(exc)
            return
        self._values = new
        self._loaded(preset)

    def save(self, target: str | Path, description: str = "", *, overwrite: bool = False) -> Path:
        """Save the values that differ from the defaults as a preset (atomically), and the painted layer
        beside it as ``NAME.paint.png`` (an unpainted map removes an old one, so that the preset loads back
        as it was saved).

        Raises :class:`PlaygroundError` when the file exists and ``overwrite``
        is False, or when it cannot be written (the old file is then intact).
        The saved file becomes the open, watched preset.
        """
        layer = self.app.painter.layer
        path = presets.save(self.target(target), self.app.values, description, overwrite=overwrite, paint=layer)
        stale = paint.path_for(path)
        if layer is None and stale.is_file():  # an older painting beside it would come back with the preset
            stale.unlink()
        self._open(path)
        self._values = dict(self.app.values)
        self.error, self.unknown = None, []
        self.app.message(f"saved {display_path(path)}")
        return path
