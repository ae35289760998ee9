"""playground.notebook: the scene's checks and pictures, the sliders driven through their widget models, and the
example notebooks run top to bottom in a real kernel (nbclient) with no display."""

from __future__ import annotations

import base64
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from helpers.render import FAST
from playground import ROOT, schema
from playground.errors import PlaygroundError
from playground.notebook import Scene
from playground.notebook.sliders import Sliders

EXAMPLES = ROOT / "examples" / "notebooks"
#: the pictures' size the tests ask the notebooks for (their parameters cell), and the comparison's
SIZE = (48, 27)
COMPARE = (64, 36)

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")


@pytest.fixture
def run_cli():
    """``python -m playground ARGS`` in a process of its own (its own context), which must succeed."""
    def run(*argv: str) -> subprocess.CompletedProcess:
        result = subprocess.run([sys.executable, "-m", "playground", *argv], capture_output=True, text=True, cwd=ROOT)
        assert result.returncode == 0, result.stderr
        return result

    return run


def decode(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


# -- the scene ------------------------------------------------------------------------------------
@pytest.mark.parametrize("values, words", [
    ({"coverage": 2.0}, "Scene: coverage=2.0: out of range; allowed 0 .. 1"),
    ({"covrage": 0.5}, "Scene: unknown parameter 'covrage' (did you mean 'coverage'?)"),
    ({"cloud_top": 500.0}, "Scene: cloud_top=500 must be above cloud_bottom"),
    ({"phase_function": "mie"}, "Scene: phase_function=mie"),
])
def test_bad_values_are_one_line_naming_the_key(values, words):
    with pytest.raises(PlaygroundError) as caught:
        Scene(size=SIZE, **values)
    message = str(caught.value)
    assert words in message and "\n" not in message


def test_a_refused_change_leaves_the_scene_as_it_was():
    scene = Scene(size=SIZE, coverage=0.4)
    with pytest.raises(PlaygroundError, match="coverage=-1"):
        scene.set(coverage=-1.0)
    assert scene.values["coverage"] == 0.4


@pytest.mark.parametrize("size", [(0, 10), (10,), "64x36", (64.5, 36), (True, 36), (20000, 10)])
def test_bad_sizes_are_refused(size):
    with pytest.raises(PlaygroundError, match="size="):
        Scene(size=size)


def test_the_picture_is_what_playground_render_writes(tmp_path, run_cli):
    """The scene's PNG against the CLI's for the same preset and values (a subprocess, its own context)."""
    values = {**FAST, "coverage": 0.55}
    scene = Scene("sunset", size=SIZE, **values)
    out = tmp_path / "cli.png"
    run_cli("render", "--preset", "sunset", "--size", "x".join(map(str, SIZE)), "--out", str(out),
            "--set", *(f"{k}={v}" for k, v in values.items()))
    cli = decode(out.read_bytes())
    shown = decode(scene._repr_png_())
    assert shown.shape == (SIZE[1], SIZE[0], 3)
    assert np.abs(shown.astype(int) - cli.astype(int)).max() <= 1
    assert np.array_equal(scene.image(), shown)
    # another value, another picture (the values reach the frame)
    assert np.abs(scene.with_values(coverage=0.2).image().astype(int) - shown.astype(int)).mean() > 2.0


def test_linear_radiance_is_one_term_before_tone_mapping():
    scene = Scene(size=SIZE, **FAST)
    single, final = scene.linear("single"), scene.linear()
    assert single.dtype == np.float32 and single.shape == (SIZE[1], SIZE[0], 3)
    assert np.isfinite(single).all() and single.min() >= 0.0
    # tone-mapped images never exceed 1; the sunlit sky and clouds' linear radiance does, and a term is a part
    assert final.max() > 1.0 and single.mean() < final.mean()


# -- the sliders -----------------------------------------------------------------------------------
class FakeClock:
    """A scheduler whose time only moves when the test says so."""

    def __init__(self) -> None:
        self.now, self.waiting = 0.0, []

    def __call__(self, delay, callback):
        entry = [self.now + delay, callback, False]
        self.waiting.append(entry)

        class Handle:
            def cancel(self_) -> None:
                entry[2] = True

        return Handle()

    def advance(self, seconds: float) -> None:
        self.now += seconds
        due = [e for e in self.waiting if e[0] <= self.now and not e[2]]
        self.waiting = [e for e in self.waiting if e[0] > self.now and not e[2]]
        for _, callback, _ in due:
            callback()


def picture(sliders: Sliders) -> np.ndarray:
    return decode(sliders.picture.value)


def test_a_slider_shows_a_preview_at_once_and_the_full_picture_once_it_rests():
    clock = FakeClock()
    scene = Scene(size=SIZE, **FAST)
    sliders = Sliders(scene, ["coverage", "sun_color", "phase_function"], preview_scale=0.25, rest_s=0.4,
                      schedule=clock)
    first = picture(sliders)
    assert first.shape == (SIZE[1], SIZE[0], 3) and sliders.history == [SIZE]
    preview = (12, 7)  # a quarter of each side, rounded up

    sliders.controls["coverage"].value = 0.25  # through the widget's model, as the front end sets it
    assert scene.values["coverage"] == 0.25
    assert sliders.history[-1] == preview and picture(sliders).shape == (preview[1], preview[0], 3)
    clock.advance(0.2)
    sliders.controls["coverage"].value = 0.2  # a second change before the first rests: its wait starts again
    clock.advance(0.3)
    assert sliders.history == [SIZE, preview, preview], "the full picture came before the sliders rested"
    clock.advance(0.2)
    assert sliders.history == [SIZE, preview, preview, SIZE]
    rested = picture(sliders)
    assert rested.shape == first.shape and np.abs(rested.astype(int) - first.astype(int)).mean() > 2.0
    assert np.array_equal(rested, scene.image())

    sliders.controls["sun_color"].children[2].value = 0.2  # one component of a colour
    assert scene.values["sun_color"][2] == pytest.approx(0.2)
    sliders.controls["phase_function"].value = "hg"
    assert scene.values["phase_function"] == "hg"
    # a saved notebook (no widget manager) shows the last full picture
    bundle = sliders.box._repr_mimebundle_()
    assert decode(base64.b64decode(bundle["image/png"])).shape == first.shape


def test_widgets_come_from_the_schema_in_the_panels_groups():
    import ipywidgets as w

    scene = Scene(size=SIZE, **FAST)
    logs = 0
    for group in ("lighting", "march"):  # the march holds logarithmic sliders (step_size, max_distance)
        sliders = Sliders(scene, group, schedule=FakeClock())
        members = [p for p in schema.PARAMS if p.group == group]
        assert list(sliders.controls) == [p.name for p in members]
        for p in members:
            widget = sliders.controls[p.name]
            if p.type == "float" and p.min is not None:
                assert isinstance(widget, w.FloatLogSlider if p.log else w.FloatSlider), p.name
                low, high = (10 ** widget.min, 10 ** widget.max) if p.log else (widget.min, widget.max)
                assert (low, high) == pytest.approx((p.min, p.max))
                assert widget.value == pytest.approx(scene.values[p.name], rel=1e-6)
                logs += p.log
            assert p.doc.split(".")[0] in widget.tooltip
    assert logs >= 2
    with pytest.raises(PlaygroundError, match="sliders: unknown parameter 'sun_direction'"):
        Sliders(Scene(size=SIZE), ["sun_direction"], schedule=FakeClock())
    with pytest.raises(PlaygroundError, match="'lightning' is neither a group"):
        Sliders(Scene(size=SIZE), "lightning", schedule=FakeClock())


def test_a_front_end_snapping_a_value_to_the_step_changes_nothing():
    """JupyterLab draws a slider by snapping its value to the step and sends the snapped value back: that
    echo must not move the scene off its exact value (a tour chapter's picture would drift) or re-render."""
    clock = FakeClock()
    scene = Scene(size=SIZE, sun_azimuth=20.0, **FAST)
    sliders = Sliders(scene, ["sun_azimuth", "sun_color"], schedule=clock)
    azimuth = sliders.controls["sun_azimuth"]
    azimuth.value = 20.0 - 0.4 * azimuth.step  # as the front end's rounding to the step sends it
    sliders.controls["sun_color"].children[0].value -= 0.3 * sliders.controls["sun_color"].children[0].step
    assert scene.values["sun_azimuth"] == 20.0 and sliders.history == [SIZE] and not clock.waiting
    azimuth.value = 20.0 + azimuth.step  # one step: a move
    assert scene.values["sun_azimuth"] == pytest.approx(20.0 + azimuth.step) and len(sliders.history) == 2


def test_a_refused_slider_value_keeps_the_scene_and_the_picture():
    clock = FakeClock()
    scene = Scene(size=SIZE, **FAST)
    sliders = Sliders(scene, ["cloud_bottom", "cloud_top"], schedule=clock)
    before = sliders.picture.value
    sliders.controls["cloud_bottom"].value = scene.values["cloud_top"] + 100.0
    assert "must be above cloud_bottom" in sliders.message.value
    assert scene.values["cloud_bottom"] < scene.values["cloud_top"]
    assert sliders.picture.value == before and sliders.history == [SIZE] and not clock.waiting


# -- figures, comparison, animation ---------------------------------------------------------------
def test_views_side_by_side_are_the_views_pictures():
    scene = Scene(size=SIZE, **FAST)
    figure = scene.views(["single", "final"])
    axes = figure.get_axes()
    assert [a.get_title() for a in axes] == ["single", "final"]
    single = scene.image(values=schema.override(scene.values, {"view": "single"}, "test"))
    assert np.array_equal(axes[0].get_images()[0].get_array(), single)


def test_animate_renders_the_frames_of_render_frames(tmp_path, run_cli):
    scene = Scene(size=(32, 18), **FAST)
    shown = scene.animate(frames=3, fps=10, video="gif", coverage=(0.3, 0.7))
    assert shown.mime == "image/gif" and "data:image/gif;base64," in shown._repr_html_()
    frames = Image.open(io.BytesIO(shown.data))
    assert frames.n_frames == 3 and frames.size == (32, 18)
    out = tmp_path / "f_%02d.png"
    run_cli("render", "--size", "32x18", "--frames", "0:3", "--fps", "10", "--animate", "coverage=0.3:0.7",
            "--out", str(out), "--set", *(f"{k}={v}" for k, v in FAST.items()))
    for k in (0, 2):
        frames.seek(k)
        ours = np.asarray(frames.convert("RGB")).astype(int)
        cli = decode((tmp_path / f"f_{k:02d}.png").read_bytes()).astype(int)
        assert np.abs(ours - cli).mean() < 4.0  # GIF's palette of 256 colours a frame
    with pytest.raises(PlaygroundError, match="animate: view is a choice"):
        scene.animate(frames=2, view=("final", "single"))


# -- the notebooks, in a real kernel ---------------------------------------------------------------
def execute(nb, timeout: int = 600):
    nbclient.NotebookClient(nb, timeout=timeout, kernel_name="python3", allow_errors=True).execute()
    return nb


def pngs(cell) -> list[np.ndarray]:
    return [decode(base64.b64decode(o["data"]["image/png"])) for o in cell.outputs
            if "data" in o and "image/png" in o["data"]]


def with_parameters(path: Path):
    """The notebook with its ``parameters`` cell asking for the tests' sizes."""
    nb = nbformat.read(path, as_version=4)
    (cell,) = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    cell.source = f"SIZE = {SIZE}\nCOMPARE = {COMPARE}\nSPP = 2"
    return nb


def errors(nb, skip: str = "") -> list[str]:
    """The errors the notebook's code cells showed (those tagged ``skip`` left out)."""
    return [f"{c.id}: {o.get('ename')}: {o.get('evalue')}" for c in nb.cells if c.cell_type == "code"
            and skip not in c.metadata.get("tags", []) for o in c.outputs if o.output_type == "error"]


#: Cells a test appends to the last example it runs, so that the kernel checks share its kernel (a kernel's
#: start, its context and its first compiles are seconds on a CPU): they run after every cell of the
#: notebook, which has asserted nothing of them.
KERNEL_CHECKS = [
    "Scene(coverage=2)",
    f"check = Scene(size={SIZE}, base_noise_size=32, detail_noise_size=16, weather_size=64)\n"
    "sliders = check.sliders(['coverage'], rest_s=0.2)\nsliders",
    "import asyncio\nsliders.controls['coverage'].value = 0.3\nprint(sliders.history)\nawait asyncio.sleep(1.0)\n"
    "print(sliders.history)",
]
_RUNS: dict[str, object] = {}


def executed(name: str):
    """The example notebook run in a kernel (once a process), with KERNEL_CHECKS after the droplets' cells."""
    if name not in _RUNS:
        nb = with_parameters(EXAMPLES / name)
        if name == "droplets.ipynb":
            nb.cells += [nbformat.v4.new_code_cell(source, metadata={"tags": ["check"]}) for source in KERNEL_CHECKS]
        _RUNS[name] = execute(nb)
    return _RUNS[name]


def html_of(cell) -> str:
    return "".join(o["data"].get("text/html", "") for o in cell.outputs if "data" in o)


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.ipynb")))
def test_every_example_notebook_runs_top_to_bottom(name, tmp_path):
    from playground.teach import tour

    nb = executed(name)
    assert not errors(nb, skip="check"), errors(nb, skip="check")
    tagged = lambda tag: [c for c in nb.cells if tag in c.metadata.get("tags", [])]  # noqa: E731
    assert tagged("picture")
    for cell in tagged("picture"):
        assert [p.shape for p in pngs(cell)] == [(SIZE[1], SIZE[0], 3)], cell.id
    for cell in tagged("figure"):
        assert len(pngs(cell)) == 1 and min(pngs(cell)[0].shape[:2]) > 100, cell.id
    for cell in tagged("comparison"):
        html = html_of(cell)
        assert "<table>" in html and html.count("<img ") == 8, cell.id
    if name == "tour.ipynb":  # each chapter's picture is playground tour --render's
        chapters = tour.load()
        written = tour.render_chapters(chapters, tmp_path, SIZE)
        cells = {c.id: c for c in tagged("picture")}
        assert len(cells) == len(chapters) == len(written)
        for chapter, path in zip(chapters, written):
            (shown,) = pngs(cells[f"{chapter.file_stem}-scene"])
            assert np.abs(shown.astype(int) - decode(path.read_bytes()).astype(int)).max() <= 1, chapter.title


def test_the_comparison_in_a_notebook_is_compares_table_and_pictures():
    """The droplets notebook's comparison: a row per term with finite figures, and per term real-time | truth
    (twice the width) and the difference, at the size asked for."""
    import re

    from playground.truth.compare import TERMS

    (cell,) = [c for c in executed("droplets.ipynb").cells if "comparison" in c.metadata.get("tags", [])]
    html = html_of(cell)
    rows = re.findall(r"<tr><td>(\w+)</td><td>(-?[\d.]+)%</td><td>([+-][\d.]+)%</td>", html)
    assert [r[0] for r in rows] == list(TERMS) and all(np.isfinite(float(r[1])) for r in rows), html[:400]
    shapes = [decode(base64.b64decode(m)).shape for m in re.findall(r'src="data:image/png;base64,([^"]+)"', html)]
    assert shapes == [(COMPARE[1], 2 * COMPARE[0], 3), (COMPARE[1], COMPARE[0], 3)] * len(TERMS)


def test_the_example_tour_is_what_tour_notebook_writes(tmp_path, run_cli):
    out = tmp_path / "tour.ipynb"
    run_cli("tour", "--notebook", str(out))
    assert json.loads(out.read_text()) == json.loads((EXAMPLES / "tour.ipynb").read_text()), \
        "examples/notebooks/tour.ipynb is stale: rewrite it with playground tour --notebook"


def test_in_a_kernel_a_refusal_is_one_line_the_kernel_lives_and_sliders_rest_on_its_loop():
    cells = [c for c in executed("droplets.ipynb").cells if "check" in c.metadata.get("tags", [])]
    (refusal,) = cells[0].outputs
    assert refusal.output_type == "error"
    assert refusal.traceback == ["PlaygroundError: Scene: coverage=2: out of range; allowed 0 .. 1"]
    assert [p.shape for p in pngs(cells[1])] == [(SIZE[1], SIZE[0], 3)]  # the kernel lived on
    text = "".join(o.get("text", "") for o in cells[2].outputs)
    preview = (12, 7)
    assert text.split("\n")[:2] == [str([SIZE, preview]), str([SIZE, preview, SIZE])], text
