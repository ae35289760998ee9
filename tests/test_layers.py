"""The import layers are a test: the import-linter contracts in pyproject.toml hold, no module imports
another in a circle (imports under TYPE_CHECKING counted), and the contracts catch an import that runs
up a layer."""

from __future__ import annotations

import shutil
import site
import subprocess
import sys

import grimp
import pytest

from playground import ROOT


def _lint(cwd, pythonpath) -> subprocess.CompletedProcess:
    """lint-imports over the package found first on ``pythonpath``, in an environment of its own; import-linter
    from wherever this interpreter has it (its site-packages or the user's: PYTHONUSERBASE names the latter
    without the rest of HOME)."""
    return subprocess.run([sys.executable, "-c", "import sys; from importlinter.cli import lint_imports; "
                           "sys.exit(lint_imports(config_filename='pyproject.toml', no_cache=True))"],
                          cwd=cwd, env={"PYTHONPATH": str(pythonpath), "PATH": "/usr/bin:/bin",
                                        "PYTHONUSERBASE": site.getuserbase()},
                          capture_output=True, text=True, timeout=120)


def _circles(graph: grimp.ImportGraph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, without recursion)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    circles = []
    for start in sorted(graph.modules):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.find_modules_directly_imported_by(start))))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.find_modules_directly_imported_by(child)))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    circles.append(sorted(component))
    return circles


def test_no_module_imports_another_in_a_circle():
    graph = grimp.build_graph("playground", include_external_packages=False, exclude_type_checking_imports=False)
    assert len(graph.modules) > 60  # the whole package was read
    assert _circles(graph) == []


def test_the_circle_finder_finds_a_planted_circle():
    graph = grimp.ImportGraph()
    for name in ("p", "p.a", "p.b", "p.c"):
        graph.add_module(name)
    graph.add_import(importer="p.a", imported="p.b")
    graph.add_import(importer="p.b", imported="p.c")
    graph.add_import(importer="p.c", imported="p.a")
    assert _circles(graph) == [["p.a", "p.b", "p.c"]]


def test_the_contracts_hold():
    result = _lint(ROOT, ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "4 kept, 0 broken" in result.stdout, result.stdout


@pytest.mark.parametrize("module, planted", [
    ("render/still.py", "from ..window.app import App"),          # the renderer below the window
    ("gpu/passes.py", "from ..render.renderer import Renderer"),   # the GL helpers below the renderer
    ("world/weather.py", "import glfw"),                           # only the window touches GLFW
    ("window/panel.py", "from ..notebook.scene import Scene"),     # the window and the notebook are siblings
    ("teach/tour.py", "import ipywidgets"),                        # only the notebook touches the widgets
])
def test_an_import_up_a_layer_breaks_the_contracts(tmp_path, module, planted):
    shutil.copytree(ROOT / "playground", tmp_path / "playground", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    path = tmp_path / "playground" / module
    text = path.read_text()
    anchor = "\nfrom __future__ import annotations\n"
    assert anchor in text
    path.write_text(text.replace(anchor, anchor + planted + "  # planted\n", 1))
    result = _lint(tmp_path, tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "BROKEN" in result.stdout and module.replace("/", ".").removesuffix(".py") in result.stdout, result.stdout
