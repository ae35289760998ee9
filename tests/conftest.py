"""Shared pytest fixtures: one headless OpenGL context for the whole session.

The context is made once. Every test that asks for ``ctx`` (directly or through
``probe``) gets it checked for a pending GL error before and after it runs, as
moderngl's own ``tests/conftest.py`` does, so an error is blamed on the test
that caused it rather than on the next one.
"""

from __future__ import annotations

import os
from typing import Callable, Iterator

import moderngl
import numpy as np
import pytest

from playground.probe import context, evaluate

# Mesa's llvmpipe compiles every shader through LLVM's optimisation passes; the suite's framebuffers are tiny (64x64
# and below), so compiling is most of its time and running little of it. Without the passes (Mesa's GALLIVM_PERF=nopt)
# the default frame compiles in two thirds of the time and renders the same pixels, and a cold run of the suite takes
# half as long (benchmarks/compile_passes.py, docs/performance.md). Set before any context exists, in the workers too
# and inherited by the subprocesses the CLI tests start; a value set outside is kept. Benchmarks never set it.
os.environ.setdefault("GALLIVM_PERF", "nopt")

# pytester runs pytest inside a test (the plugin's tests); the project's own suite runs with the
# plugin loaded, as it is wherever the package is installed, so that its fixtures and hooks are
# shown to leave this suite's alone (the entry point has the module's name: one plugin either way).
pytest_plugins = ["pytester", "playground.pytest_plugin"]


@pytest.fixture(scope="session", autouse=True)
def temporary_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """Generated noise and blue noise go to a folder of this session, never the user's ~/.cache.

    Autouse and session-scoped, so it is set before any renderer or context fixture runs; set in
    ``os.environ``, so a subprocess started with the inherited environment uses it too.
    """
    folder = str(tmp_path_factory.mktemp("cache"))
    before = os.environ.get("CLOUD_PLAYGROUND_CACHE")
    os.environ["CLOUD_PLAYGROUND_CACHE"] = folder
    yield folder
    if before is None:
        os.environ.pop("CLOUD_PLAYGROUND_CACHE", None)
    else:
        os.environ["CLOUD_PLAYGROUND_CACHE"] = before


@pytest.fixture(scope="session")
def ctx_session() -> moderngl.Context:
    """The session's headless context: the one ``playground.probe`` uses by default."""
    return context()


@pytest.fixture
def ctx(ctx_session: moderngl.Context) -> Iterator[moderngl.Context]:
    """The session context, made current, with no GL error pending before or after the test."""
    context()  # current again: a CLI render or a window in an earlier test changes the current context
    assert ctx_session.error == "GL_NO_ERROR", "a GL error was pending before the test"
    yield ctx_session
    assert ctx_session.error == "GL_NO_ERROR", "the test left a GL error behind"


@pytest.fixture
def fresh():
    """A renderer of its own on the shared context, so that no other test's history is in its window."""
    from playground.render.renderer import Renderer

    r = Renderer(context())
    yield r
    r.release()


@pytest.fixture
def probe(ctx: moderngl.Context) -> Callable[..., np.ndarray]:
    """``playground.probe.evaluate`` on the checked context: ``probe(expression, includes=..., **inputs)``."""

    def run(expression: str, **kwargs) -> np.ndarray:
        return evaluate(expression, ctx=ctx, **kwargs)

    return run


#: The longest test files (their share of a run's time, measured with --durations=0 at 43c2501), started first: under
#: pytest-xdist's --dist loadfile a file runs whole on one process, and a long one dealt out last keeps the other
#: process idle to the end.
LONGEST_FIRST = ("notebook/test_notebook.py", "bench/test_motion.py", "truth/test_truth_set.py", "glsl/test_model.py",
                 "window/test_app.py", "test_example_project.py", "window/test_truth_readout.py", "bench/test_ladder.py",
                 "window/test_hot_reload.py", "render/test_sequence.py", "window/test_faults.py", "window/test_tour.py",
                 "glsl/test_environment.py", "render/test_ground_cull.py", "test_cli.py", "render/test_taa.py",
                 "render/test_ladder.py")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    here = os.path.dirname(__file__)

    def rank(item: pytest.Item) -> int:
        name = os.path.relpath(str(item.path), here).replace(os.sep, "/")
        return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)  # stable: the order within a file, and of the other files, is kept
