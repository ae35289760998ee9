"""The frame: the renderer, its passes, the textures they read, stills and sequences."""
