"""Chapter files written for a test, and a tiny tour of three chapters whose pictures differ."""

from pathlib import Path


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
