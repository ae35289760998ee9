"""The GL helpers: headless contexts, GLSL sources and programs, and the pass base."""
