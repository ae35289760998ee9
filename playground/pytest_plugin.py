"""The pytest plugin for testing one's own GLSL (the ``pytest11`` entry point of the package).

Installed with the package, it gives every pytest run:

``playground_context``
    the session's headless OpenGL context (the one :mod:`playground.probe` shares);
``glsl_eval``
    :func:`playground.probe.evaluate` on it, with the ini option's include dirs searched
    before any ``include_dirs=`` given: ``glsl_eval("softStep(x, 0.5)", includes=["softstep.glsl"], x=xs)``;
``playground_render``
    a frame of the frame pipeline (:func:`playground.testing.render_image`) through one
    :class:`~playground.render.renderer.Renderer` of the session, whose shader roots are the include dirs;
``assert_image_close``, ``assert_finite``
    :mod:`playground.testing`'s assertions, bound to the test's ``goldens/`` folder;
``--update-goldens``
    (re)write the golden images instead of comparing;
``playground_include_dirs`` (ini)
    shader folders, one per line, relative to the ini file.

Every name starts with ``playground_`` or says what it asserts, so that a project's own
fixtures (a ``ctx`` or ``probe`` of its conftest) are left alone.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Callable, Iterator

import numpy as np
import pytest

from . import testing

INI_INCLUDE_DIRS = "playground_include_dirs"


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("playground", "Cloud Playground (GLSL tests)")
    group.addoption("--update-goldens", action="store_true", default=False,
                    help="write the golden images of assert_image_close from this run's images instead of comparing")
    parser.addini(INI_INCLUDE_DIRS, type="paths", default=[],
                  help="shader folders searched for includes by glsl_eval and playground_render, relative to the ini file")


def include_dirs(config: pytest.Config) -> list[Path]:
    """The ini option's folders; one that is not a folder is a usage error naming the ini file."""
    folders = [Path(p) for p in config.getini(INI_INCLUDE_DIRS)]
    missing = [p for p in folders if not p.is_dir()]
    if missing:
        ini = config.inipath or "the ini file"
        raise pytest.UsageError(f"{ini}: {INI_INCLUDE_DIRS}: {missing[0]} is not a folder")
    return folders


def pytest_configure(config: pytest.Config) -> None:
    include_dirs(config)  # refuse a bad folder before any test runs


def _goldens(item: pytest.Item) -> testing.Goldens:
    """The item's goldens folder and this run's update flag, one written-list for the whole run."""
    written = item.config.stash.setdefault(_WRITTEN, [])
    return testing.Goldens(Path(item.path).parent / testing.GOLDENS_FOLDER,
                           update=item.config.getoption("update_goldens"), written=written)


_WRITTEN = pytest.StashKey[list]()
_ITEM_GOLDENS = pytest.StashKey[testing.Goldens]()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item: pytest.Item) -> None:
    goldens = item.stash[_ITEM_GOLDENS] = _goldens(item)
    testing._running.append(goldens)  # for assert_image_close imported from playground.testing


@pytest.hookimpl(trylast=True)
def pytest_runtest_teardown(item: pytest.Item) -> None:
    goldens = item.stash.get(_ITEM_GOLDENS, None)
    if goldens is not None and testing._running and testing._running[-1] is goldens:
        testing._running.pop()


def pytest_terminal_summary(terminalreporter, config: pytest.Config) -> None:
    written = config.stash.get(_WRITTEN, [])
    if written:
        terminalreporter.write_sep("-", f"playground: wrote {len(written)} golden image(s)")
        for path in written:
            terminalreporter.write_line(str(path))


@pytest.fixture(scope="session")
def playground_include_dirs(pytestconfig: pytest.Config) -> list[Path]:
    """The ini option ``playground_include_dirs``, as absolute folders."""
    return include_dirs(pytestconfig)


@pytest.fixture(scope="session")
def playground_context():
    """The session's headless OpenGL context (EGL): the one :func:`playground.probe.context` shares."""
    from .probe import context

    return context()


@pytest.fixture
def glsl_eval(playground_context, playground_include_dirs) -> Callable[..., np.ndarray]:
    """``glsl_eval(expression, includes=[...], **inputs)``: :func:`playground.probe.evaluate`,
    searching ``include_dirs=`` and then the ini option's folders before the library's ``glsl/``."""
    from .probe import evaluate

    def run(expression: str, *, include_dirs=(), **kwargs) -> np.ndarray:
        return evaluate(expression, include_dirs=[*include_dirs, *playground_include_dirs], **kwargs)

    return run


@pytest.fixture(scope="session")
def _playground_renderer(playground_context, playground_include_dirs) -> Iterator:
    from .render.renderer import Renderer

    renderer = Renderer(playground_context, roots=tuple(playground_include_dirs))
    yield renderer
    renderer.release()


@pytest.fixture
def playground_render(_playground_renderer) -> Callable[..., np.ndarray]:
    """``playground_render(preset=None, size=(32, 32), values={...}, converged=False, target=None)``:
    one frame (see :func:`playground.testing.render_image`), uint8 sRGB or a float target."""
    return functools.partial(testing.render_image, _playground_renderer)


@pytest.fixture
def assert_image_close(request: pytest.FixtureRequest) -> Callable[..., Path]:
    """``assert_image_close(image, "name", rmse=0.01)`` against ``goldens/name.png`` beside the test."""
    return functools.partial(testing.assert_image_close, goldens=request.node.stash[_ITEM_GOLDENS])


@pytest.fixture
def assert_finite() -> Callable[..., None]:
    """``assert_finite(values, "what")``: fails naming how many values are NaN or infinite and where."""
    return testing.assert_finite
