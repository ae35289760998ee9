"""The live window: the app, its panels, camera, controls, presets, captures and the tour's side."""
