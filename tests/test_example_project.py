"""examples/shader-tests run as a user runs it: the package pip-installed into a fresh virtual
environment, pytest started in a copy of the example's own folder.

The virtual environment sees the site-packages of the interpreter that runs this suite (moderngl,
numpy, pytest: nothing of this project's is built there), wherever that interpreter keeps them: the
system's, a virtual environment's, or the user's (``pip install --user``); and it gets the package itself
by ``pip install``, which builds it from a copy of this checkout. It needs what any ``pip install`` of the
project needs: the build backend (setuptools, from the package index or pip's cache). 20 to 40 s in all.
"""

from __future__ import annotations

import os
import re
import shutil
import site
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from playground import ROOT

EXAMPLE = ROOT / "examples" / "shader-tests"
#: what `pip install` builds the package from (pyproject.toml's packages and readme)
PROJECT_FILES = ("pyproject.toml", "README.md", "playground", "glsl", "presets", "tours")
#: the edit of the example's GLSL function: the sunlit colour of slabTint, bluer
SUN = "vec3 sun = vec3(1.00, 0.85, 0.60);"
BLUER_SUN = "vec3 sun = vec3(0.60, 0.85, 1.00);"
SHADOW = np.array([0.35, 0.40, 0.50])
SIGMA_T, SIDE = 0.05, 32  # as examples/shader-tests/test_slab.py


def _copy(source, target) -> None:
    ignore = shutil.ignore_patterns("__pycache__", ".pytest_cache", "*.actual.png", "*.diff.png", "*.egg-info", "build")
    if source.is_dir():
        shutil.copytree(source, target, ignore=ignore)
    else:
        shutil.copy2(source, target)


def _environment() -> dict[str, str]:
    """This process's environment less what would reach this checkout instead of the installed package;
    and pip told to install into the virtual environment even where the user's own setting (PIP_USER, a
    pip.conf with ``user = true``: how a ``pip install --user`` user keeps it) says otherwise."""
    drop = ("PYTHONPATH", "CLOUD_PLAYGROUND_GLSL", "PYTEST_ADDOPTS", "PYTEST_PLUGINS", "VIRTUAL_ENV")
    return {**{k: v for k, v in os.environ.items() if k not in drop}, "PIP_USER": "0"}


def _run(args, cwd, timeout=120) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in args], cwd=cwd, env=_environment(), capture_output=True, text=True,
                          timeout=timeout)


def _png(path) -> np.ndarray:
    with Image.open(path) as picture:
        return np.asarray(picture).astype(np.int16)


def _slab_picture(sun: np.ndarray) -> np.ndarray:
    """numpy's slabTint(slabTransmittance(...)) over the golden's grid, as 8 bits."""
    row, column = np.mgrid[0:SIDE, 0:SIDE]
    rho = (column + 0.5) / SIDE
    depth = (SIDE - row - 0.5) / SIDE * 80.0
    t = np.exp(-SIGMA_T * rho * depth)[..., None]
    return np.rint((SHADOW + (sun - SHADOW) * t) * 255).astype(np.int16)


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> tuple:
    """(the venv's python, the seconds that making it and installing into it took)."""
    base = tmp_path_factory.mktemp("user")
    project = base / "project"
    project.mkdir()
    for name in PROJECT_FILES:
        _copy(ROOT / name, project / name)
    venv = base / "venv"
    start = time.perf_counter()
    made = _run([sys.executable, "-m", "venv", "--without-pip", venv], base)
    assert made.returncode == 0, made.stderr
    python = venv / "bin" / "python"
    _see_this_interpreters_packages(venv)
    # --without-pip: this interpreter's pip (seen through its site-packages) installs into the venv.
    pip = _run([python, "-m", "pip", "install", "--no-deps", "--disable-pip-version-check", "-q", project], base,
               timeout=300)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    return python, time.perf_counter() - start


def _site_folders() -> list[str]:
    """The folders this interpreter imports installed packages from: its site-packages (a virtual
    environment's, and the system's beneath it when it sees them) and the user's."""
    folders = list(site.getsitepackages())
    if site.ENABLE_USER_SITE:
        folders.append(site.getusersitepackages())
    return [f for f in dict.fromkeys(folders) if Path(f).is_dir()]


def _see_this_interpreters_packages(venv: Path) -> None:
    """A .pth file in the venv's site-packages that lists this interpreter's site folders. They come after
    the venv's own, and as plain folders: their own .pth files (this checkout's editable install among
    them) are not run, so the venv imports the package it installs, not this checkout."""
    inner = Path(sysconfig.get_path("purelib", vars={"base": str(venv), "platbase": str(venv)}))
    inner.mkdir(parents=True, exist_ok=True)
    (inner / "outer-site-packages.pth").write_text("".join(f"{folder}\n" for folder in _site_folders()))


@pytest.mark.venv
def test_example_passes_fails_on_a_changed_function_and_passes_after_update(installed, tmp_path):
    python, install_s = installed
    assert install_s < 40, f"making the venv and installing took {install_s:.1f} s"
    example = tmp_path / "shader-tests"
    _copy(EXAMPLE, example)
    where = _run([python, "-c", "import playground.pytest_plugin, playground; print(playground.__file__); "
                  "print(playground.GLSL_ROOT)"], example)
    package, glsl = where.stdout.split()
    venv = python.parent.parent
    assert package.startswith(str(venv)) and glsl.startswith(str(venv)), where.stdout  # not this checkout

    # No -p: the plugin comes from the installed package's entry point.
    first = _run([python, "-m", "pytest", "-q"], example)
    assert first.returncode == 0 and "4 passed" in first.stdout, first.stdout + first.stderr

    shader = example / "glsl" / "slab.glsl"
    assert shader.read_text().count(SUN) == 1
    shader.write_text(shader.read_text().replace(SUN, BLUER_SUN))
    changed = _run([python, "-m", "pytest", "-q"], example)
    assert changed.returncode == 1, changed.stdout + changed.stderr
    assert "FAILED test_slab.py::test_slab_look" in changed.stdout and "3 passed" in changed.stdout, changed.stdout
    named = re.search(r"actual: (\S+\.actual\.png); difference: (\S+\.diff\.png)", changed.stdout)
    assert named, changed.stdout
    actual, diff = (_png(path) for path in named.groups())
    golden = _png(EXAMPLE / "goldens" / "slab.png")
    # The two pictures are what they say: the edited function's image (numpy's, to a level of
    # rounding), and |actual - golden| (the most over the channels) scaled so that its largest is 255.
    # Margins: the actual is within 0 levels of numpy's edited picture and 102 from the unedited one;
    # planted unscaled difference image (d as it is): off by up to 153 levels, the test failed.
    assert np.abs(actual - _slab_picture(np.array([0.60, 0.85, 1.00]))).max() <= 1
    d = np.abs(actual - golden).max(axis=2)
    np.testing.assert_array_equal(diff, np.rint(d * 255.0 / d.max()))

    updated = _run([python, "-m", "pytest", "-q", "--update-goldens"], example)
    assert updated.returncode == 0 and "4 passed" in updated.stdout, updated.stdout + updated.stderr
    np.testing.assert_array_equal(_png(example / "goldens" / "slab.png"), actual)
    again = _run([python, "-m", "pytest", "-q"], example)
    assert again.returncode == 0 and "4 passed" in again.stdout, again.stdout + again.stderr
    assert not (example / "goldens" / "slab.actual.png").exists()


def test_the_committed_golden_is_the_example_function(tmp_path):
    # The golden in the repo against numpy's picture of the unedited slabTint: within one level of
    # rounding (measured 0; numpy's picture with the edited, bluer sun is 102 levels away).
    golden = _png(EXAMPLE / "goldens" / "slab.png")
    assert golden.shape == (SIDE, SIDE, 3)
    assert np.abs(golden - _slab_picture(np.array([1.00, 0.85, 0.60]))).max() <= 1


def test_a_wheel_carries_every_package_of_the_source_tree():
    """pyproject.toml lists its packages by hand (the data folders glsl/, presets/, tours/ are mapped in):
    every folder of playground/ with an __init__.py is among them, or an installed playground lacks it."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "playground").rglob("__init__.py")}
    assert found <= listed, sorted(found - listed)
