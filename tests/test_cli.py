"""The command line: renders, listings, and every bad input refused with one line and exit code 2."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from playground import GLSL_ROOT
from playground.cli import main

from helpers.render import FAST

FAST_SET = [f"{k}={v}" for k, v in FAST.items()]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def refused(capsys, *argv) -> str:
    code, out, err = run(capsys, *argv)
    assert code == 2, (code, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("playground: ")
    return lines[0]


def test_render_writes_a_png_of_the_requested_size(capsys, tmp_path):
    out = tmp_path / "made/on/demand/frame.png"  # missing folders are created
    code, stdout, _ = run(capsys, "render", "--size", "40x24", "--set", *FAST_SET, "--out", str(out))
    assert code == 0 and "wrote" in stdout
    image = np.asarray(Image.open(out))
    assert image.shape == (24, 40, 3) and image.std() > 3
    assert [p.name for p in out.parent.iterdir()] == ["frame.png"]  # no temporary file left behind


@pytest.mark.parametrize("argv, message", [
    (["--set", "coverge=0.3"], "playground: --set: unknown parameter 'coverge' (did you mean 'coverage'?); 'playground params' lists them"),
    (["--set", "coverage=1.5"], "playground: --set: coverage=1.5: out of range; allowed 0 .. 1"),
    (["--set", "fov=wide"], "playground: --set: fov=wide: expected a number"),
    (["--set", "max_steps=12.5"], "playground: --set: max_steps=12.5: expected an integer"),
    (["--set", "hillaire=maybe"], "playground: --set: hillaire=maybe: expected true or false"),
    (["--set", "sun_color=1,1"], "playground: --set: sun_color=1,1: expected 3 comma-separated numbers"),
    (["--set", "phase_function=mie"], "playground: --set: phase_function=mie: not one of hg, two-lobe-hg, draine, jendersie-deon"),
    (["--set", "coverage"], "playground: --set: 'coverage' is not name=value"),
    (["--set", "cloud_bottom=5000"], "playground: --set: cloud_top=4000 must be above cloud_bottom=5000"),
    (["--view", "densty"], "playground: --view: view=densty: not one of final, coverage, type, profile, density, transmittance, single, multiple, ambient, cloud-light, atmosphere, aerial, shadow, ground (did you mean 'density'?)"),
    (["--preset", "cumulous"], "playground: --preset cumulous: unknown preset (did you mean 'cumulus'?); choose one of above-the-clouds, cumulus-fitted, cumulus, inside-the-cloud, low-sun-halo, over-the-sea, overcast, simulated-day, storm, stratocumulus, stratus, sunset or give a .toml file"),
    (["--size", "big"], "playground: --size big: expected WIDTHxHEIGHT, e.g. 640x360"),
    (["--size", "0x10"], "playground: --size 0x10: width and height must be 1 to 16384"),
    (["--time", "noon"], "playground: --time noon: expected a number of seconds"),
    (["--backend", "vulkan"], "playground: --backend: unknown backend 'vulkan'; choose one of egl, osmesa"),
])
def test_bad_render_input_is_refused_in_one_line(capsys, tmp_path, argv, message):
    out = tmp_path / "x.png"
    assert refused(capsys, "render", *argv, "--out", str(out)) == message
    assert not out.exists()


def test_an_unwritable_output_is_one_line(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    line = refused(capsys, "render", "--size", "8x8", "--set", *FAST_SET, "--out", str(blocker / "x.png"))
    assert line.startswith(f"playground: --out {blocker / 'x.png'}: cannot write there")
    assert refused(capsys, "render", "--out", str(tmp_path / "x.jpg")) == f"playground: --out {tmp_path / 'x.jpg'}: the output must be a .png or .npy file"


def write_preset(tmp_path, text, name="mine.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, tail", [
    ('description = "x"\n[params]\ncoverage = 0.3\nfov = = 2\nexposure = 1.0\n', "not valid TOML: "),
    ('[params]\ncoverag = 0.3\n', ": unknown parameter 'coverag' (did you mean 'coverage'?); 'playground params' lists them"),
    ('[params]\ncoverage = "lots"\n', ": coverage=lots: expected a number"),
    ('[params]\nsigma_s = 3.0\n', ": sigma_s=3.0: out of range; allowed 0 .. 0.5 1/m"),
    ('colour = "blue"\n', ": unknown top-level key 'colour'; a preset has 'description' and a [params] table"),
])
def test_a_bad_preset_is_refused_with_its_path(capsys, tmp_path, text, tail):
    path = write_preset(tmp_path, text)
    before = path.read_bytes()
    out = tmp_path / "x.png"
    line = refused(capsys, "render", "--preset", str(path), "--out", str(out))
    assert str(path) in line or os.path.relpath(path) in line
    assert tail in line
    if "TOML" in tail:
        assert "line 4" in line  # the parser's line
    assert path.read_bytes() == before and not out.exists()


def test_presets_and_params_listings(capsys):
    code, out, _ = run(capsys, "presets")
    names = [line.split()[0] for line in out.strip().splitlines()]
    assert code == 0 and {"cumulus", "stratus", "stratocumulus", "overcast", "low-sun-halo", "storm"} <= set(names)
    assert all(len(line.split(maxsplit=1)) == 2 for line in out.strip().splitlines())  # each has a description
    code, out, _ = run(capsys, "params")
    from playground.schema import PARAMS

    assert code == 0 and len(out.strip().splitlines()) == len(PARAMS) + 1
    for p in PARAMS:
        assert f"\n{p.name} " in out


def copy_glsl(tmp_path) -> Path:
    root = tmp_path / "glsl"
    shutil.copytree(GLSL_ROOT, root)
    return root


def run_subprocess(*argv, glsl: Path, tmp_path: Path):
    env = {**os.environ, "CLOUD_PLAYGROUND_GLSL": str(glsl)}
    return subprocess.run([sys.executable, "-m", "playground", *argv], capture_output=True, text=True,
                          env=env, cwd=tmp_path, timeout=120)


def test_a_broken_shader_is_refused_at_its_file_and_line(tmp_path):
    glsl = copy_glsl(tmp_path)
    phase = glsl / "lighting/phase.glsl"
    lines = phase.read_text().splitlines()
    n = next(i for i, line in enumerate(lines) if line.startswith("float phaseDraine"))
    lines[n + 1] = "    return phaseHenyeyGreenstein(cosTheta, g) * (1.0 + alpha * cosTheta * cosTheta) +;"
    phase.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out.png"
    result = run_subprocess("render", "--size", "8x8", "--out", str(out), glsl=glsl, tmp_path=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1
    assert result.stderr.startswith(f"playground: glsl/lighting/phase.glsl:{n + 2}:")
    assert "error" in result.stderr and not out.exists()


def test_a_missing_include_is_refused_with_the_chain(tmp_path):
    glsl = copy_glsl(tmp_path)
    density = glsl / "model/density.glsl"
    density.write_text(density.read_text().replace('#include "layer.glsl"', '#include "layers.glsl"'))
    result = run_subprocess("render", "--size", "8x8", "--out", str(tmp_path / "o.png"), glsl=glsl, tmp_path=tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith('playground: glsl/model/density.glsl:')
    assert 'cannot find include "layers.glsl" (include chain: glsl/render/clouds.frag -> glsl/model/density.glsl)' in result.stderr
    assert not (tmp_path / "o.png").exists()


def test_bare_playground_without_a_display_renders_headless(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run([sys.executable, "-m", "playground"], capture_output=True, text=True,
                            env=env, cwd=tmp_path, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "no display" in result.stderr and (tmp_path / "out/playground.png").exists()
    run_ = subprocess.run([sys.executable, "-m", "playground", "run"], capture_output=True, text=True,
                          env=env, cwd=tmp_path, timeout=60)
    assert run_.returncode == 2
    assert run_.stderr.strip() == ("playground: no display to open a window on (DISPLAY is not set); "
                                   "use 'playground render' to render headless to a PNG")


def test_osmesa_backend_renders_the_same_image(capsys, tmp_path):
    outs = []
    for backend in ("egl", "osmesa"):
        out = tmp_path / f"{backend}.png"
        code, _, err = run(capsys, "render", "--backend", backend, "--size", "32x18", "--set", *FAST_SET, "--out", str(out))
        assert code == 0, err
        outs.append(np.asarray(Image.open(out)).astype(int))
    assert np.abs(outs[0] - outs[1]).max() <= 2  # the same llvmpipe behind both


def test_no_context_names_the_missing_library(capsys, monkeypatch, tmp_path):
    import ctypes

    import moderngl

    def no_egl(**kwargs):
        raise Exception("libEGL.so.1: cannot open shared object file")

    monkeypatch.setattr(moderngl, "create_standalone_context", no_egl)
    line = refused(capsys, "render", "--out", str(tmp_path / "x.png"))
    assert line == ("playground: cannot create an OpenGL 3.3 core context with EGL (libEGL.so.1: cannot open shared "
                    "object file); it needs libEGL.so.1 with a Mesa driver (Debian/Ubuntu: apt-get install libegl1 "
                    "libegl-mesa0 libgl1-mesa-dri)")

    def no_library(name, *args, **kwargs):
        raise OSError(f"{name}: cannot open shared object file")

    monkeypatch.setattr(ctypes, "CDLL", no_library)
    line = refused(capsys, "render", "--backend", "osmesa", "--out", str(tmp_path / "x.png"))
    assert line == ("playground: cannot create an OpenGL 3.3 core context with OSMESA (libOSMesa not found); "
                    "it needs libOSMesa.so (Debian/Ubuntu: apt-get install libosmesa6)")
    assert not (tmp_path / "x.png").exists()
