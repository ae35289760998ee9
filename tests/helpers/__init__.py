"""What the tests share that is no fixture: fast parameter values and renders, numpy references, and the
folder of their fixture files."""

from pathlib import Path

#: tests/fixtures: the GLSL the probe tests include (glsl/) and the path tracer's reference images (truth/)
FIXTURES = Path(__file__).resolve().parent.parent / "fixtures"
