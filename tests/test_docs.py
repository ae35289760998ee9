"""The documents: the README opens with the two commands and stays a user's document of at most 400
lines, its tables and docs/params.md are what scripts/update-docs writes from benchmarks/results/ and the
schema, and every path and module the project names exists."""

from __future__ import annotations

import importlib
import importlib.machinery
import importlib.util
import json
import re
from pathlib import Path

import pytest

from playground import ROOT


def _update_docs():
    loader = importlib.machinery.SourceFileLoader("update_docs", str(ROOT / "scripts" / "update-docs"))
    spec = importlib.util.spec_from_loader("update_docs", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def test_readme_opens_with_the_two_setup_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert lines[3].startswith("scripts/setup && playground ")
    assert lines[4].startswith("scripts/setup && python3 -m pytest -q ")
    assert "scripts/setup && python3 -m pytest -q" in (ROOT / ".ci/run").read_text()


def test_the_readme_is_a_users_document_of_at_most_400_lines():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 400
    for section in ("## The live window", "## Rendering headless", "## Guided tour", "## Speed", "## Ground truth",
                    "## Testing your own GLSL", "## Where the code lives"):
        assert section in text, section


def test_the_readmes_tables_are_the_results_json_and_params_md_the_schemas():
    """scripts/update-docs writes both; run it after a new result or a schema change."""
    update = _update_docs()
    readme = (ROOT / "README.md").read_text()
    blocks = dict(m.group("name", "body") for m in update.BLOCK.finditer(readme))
    assert set(blocks) == {"ladder", "window", "truth", "notebook", "motion"}
    assert update.readme_text(readme) == readme, "README's results tables are stale: run scripts/update-docs"
    assert (ROOT / "docs" / "params.md").read_text() == update.params_text(), \
        "docs/params.md is stale: run scripts/update-docs"


def test_a_changed_result_makes_the_tables_stale(tmp_path, monkeypatch):
    """The check can fail: a result moved by a tenth of a millisecond changes the README's table."""
    update = _update_docs()
    results = tmp_path / "results"
    results.mkdir()
    for path in (ROOT / "benchmarks" / "results").glob("*.json"):
        text = path.read_text()
        if path.stem == "ladder":
            ladder = json.loads(text)
            rung = next(r for r in ladder["rungs"] if r["rung"] == "light-volume")
            moved = round(rung["ms"] + 0.1, 1)
            rung["ms"] = moved
            text = json.dumps(ladder)
        (results / path.name).write_text(text)
    monkeypatch.setattr(update, "RESULTS", results)
    readme = (ROOT / "README.md").read_text()
    changed = update.readme_text(readme)
    assert changed != readme and f"| light-volume | 160 m | {moved:.1f} |" in changed


CITING = ("playground", "glsl", "tests", "scripts", "benchmarks", "docs", "presets", "tours", "examples")
MARKDOWN_PATH = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)*[\w-]+\.md)\b")
#: a path of the project as a docstring, a comment or a document names it
PROJECT_PATH = re.compile(r"(?<![\w./-])((?:playground|glsl|tests|docs|scripts|benchmarks|presets|tours|examples)"
                          r"/[\w.*/-]*[\w*/])")
#: a module of the package as a docstring names it (``:mod:`playground.render.renderer```)
MODULE = re.compile(r"(?<![\w.])playground((?:\.[A-Za-z_]\w*)+)")
#: this file names stale paths on purpose, to plant them
THIS = Path(__file__).resolve()
#: paths that commands write, not the project's files
WRITTEN = ("presets/fitted.toml", "docs/weather/day/")


def _project_texts():
    """Every text file of the project that may cite a document, a path or a module."""
    for folder in CITING:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.is_file() and path.suffix in {".py", ".glsl", ".frag", ".vert", ".md", ".toml", ""} \
                    and "fixtures" not in path.parts and "__pycache__" not in path.parts and path != THIS:
                yield path
    for name in ("README.md", "CHANGELOG.md", "pyproject.toml"):
        yield ROOT / name


def test_every_cited_document_is_in_the_project():
    """A .md file the code, the tests, the scripts or the docs name exists in the project (from the
    root or beside the citing file), and nothing names a folder outside it.

    Planted: a comment citing the technique's restatement outside the project fails it, naming
    the file and the path.
    """
    outside = []
    for path in _project_texts():
        text = path.read_text(errors="replace")
        for cited in MARKDOWN_PATH.findall(text):
            if not ((ROOT / cited).is_file() or (path.parent / cited).is_file()):
                outside.append(f"{path.relative_to(ROOT)}: {cited}")
        for foreign in ("/wo" + "rk/", "sha" + "red/", ".." + "/../"):  # split, so this file does not cite them
            if foreign in text:
                outside.append(f"{path.relative_to(ROOT)}: {foreign}")
    assert not outside, "documents cited that are not in the project: " + "; ".join(outside)


def _exists(named: str, beside: Path) -> bool:
    named = named.rstrip(".")
    if named in WRITTEN:
        return True
    pattern = re.sub(r"\bNAME\b|\bN\b", "*", named)
    if "*" in pattern:
        return any(ROOT.glob(pattern))
    return (ROOT / named).exists() or (beside / named).exists()


def _module_exists(dotted: str) -> bool:
    parts = dotted.split(".")
    for k in range(len(parts), 1, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attr in parts[k:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


def stale_names(text: str, beside: Path) -> list[str]:
    """Every project path or package module that ``text`` names and that does not exist. A dotted name is
    checked where it names a module of the package (``playground.render.renderer``,
    ``playground.window.app.App``), not a file name (``playground.png``) or the installed data folders."""
    modules = {p.stem for p in (ROOT / "playground").iterdir() if p.suffix == ".py" or (p / "__init__.py").exists()}
    stale = [named for named in PROJECT_PATH.findall(text) if not _exists(named, beside)]
    for tail in MODULE.findall(text):
        first = tail.split(".")[1]
        if first in modules and first != "__main__" and not _module_exists("playground" + tail):
            stale.append("playground" + tail)
    return stale


def test_every_path_and_module_named_exists():
    """Docstrings, comments, scripts and documents name playground/..., tests/..., docs/... paths and
    playground.x.y modules as they are now: a move leaves none behind."""
    stale = [f"{path.relative_to(ROOT)}: {named}" for path in _project_texts()
             for named in stale_names(path.read_text(errors="replace"), path.parent)]
    assert not stale, "stale names: " + "; ".join(stale)


@pytest.mark.parametrize("planted, named", [
    ("see playground/pipeline.py", "playground/pipeline.py"),                    # a module before the move
    ("(:mod:`playground.render.pipeline`)", "playground.render.pipeline"),
    (":class:`~playground.window.app.Window`", "playground.window.app.Window"),  # a class that is not there
    ("tests/test_truth.py checks it", "tests/test_truth.py"),
])
def test_a_stale_name_is_caught(planted, named):
    path = ROOT / "playground" / "render" / "renderer.py"
    assert stale_names(path.read_text(), path.parent) == []
    assert stale_names(path.read_text() + f"\n# {planted}\n", path.parent) == [named]
