"""The README's parameter table is the schema's (regenerate: see the test's message)."""

import re

from playground import ROOT, schema


def test_readme_parameter_table_is_current():
    text = (ROOT / "README.md").read_text()
    table = re.search(r"<!-- params:begin -->\n(.*?)<!-- params:end -->", text, re.S).group(1)
    assert table == schema.table(markdown=True), (
        "README's parameter table is stale: replace the block between the params markers "
        "with the output of 'playground params --markdown' (scripts/update-readme-params)")


def test_readme_opens_with_the_two_setup_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert lines[3].startswith("scripts/setup && playground ")
    assert lines[4].startswith("scripts/setup && python3 -m pytest -q ")
    assert "scripts/setup && python3 -m pytest -q" in (ROOT / ".ci/run").read_text()


CITING = ("playground", "glsl", "tests", "scripts", "benchmarks", "docs", "presets")
MARKDOWN_PATH = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)*[\w-]+\.md)\b")


def _project_texts():
    """Every text file of the project that may cite a document, with its path."""
    for folder in CITING:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.is_file() and path.suffix in {".py", ".glsl", ".frag", ".vert", ".md", ".toml", ""}:
                yield path
    yield ROOT / "README.md"
    yield ROOT / "pyproject.toml"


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
