"""Chapter files written for a test, a tiny tour of three chapters whose pictures differ, and a chapter's
values read from its file with tomllib, apart from the tour's own loader."""

import tomllib
from pathlib import Path

import pytest

from playground import schema


def write_chapter(folder: Path, name: str, text: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(text)
    return path


GOOD = 'title = "T"\ncaption = "C"\nsource = "docs/technique.md"\n'


def tiny_tour(folder: Path) -> Path:
    """Three chapters whose pictures differ: a clear sky, clouds, and clouds in the coverage view."""
    write_chapter(folder, "1-clear.toml", GOOD + "[params]\ncoverage = 0.0\nsun_elevation = 20.0\n")
    write_chapter(folder, "2-clouds.toml", GOOD + 'animate = { name = "coverage", from = 0.1, to = 0.9, seconds = 0.6 }\n'
                                                  "[params]\ncoverage = 0.8\nerosion = 0.2\n")
    write_chapter(folder, "3-map.toml", GOOD + '[params]\nview = "coverage"\ncoverage = 0.6\n')
    return folder


def expected_values(path: Path) -> dict:
    """A chapter's values from its file alone: the schema's defaults with its [params] over them."""
    params = tomllib.loads(path.read_text())["params"]
    return {**schema.defaults(), **{k: tuple(v) if isinstance(v, list) else v for k, v in params.items()}}


def same_values(got: dict, want: dict) -> bool:
    return all(got[k] == pytest.approx(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else got[k] == v
               for k, v in want.items()) and set(got) == set(want)
