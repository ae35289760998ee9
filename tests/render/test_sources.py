"""``playground shader --expand`` (playground/render/sources.py): the source the driver compiles for every
entry shader of the library, its pass's defines and params.glsl included, accepted by an independent
GLSL front end (glslangValidator, Debian's glslang-tools) as GLSL 3.30 core, and the very text the
frame's programs are built from."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest

from playground import GLSL_ROOT, cli, schema
from playground.gpu.sources import expand
from playground.render.sources import driver_source

from helpers.render import fast_values

ENTRIES = sorted(p.relative_to(GLSL_ROOT).as_posix() for p in GLSL_ROOT.rglob("*") if p.suffix in (".frag", ".vert"))


@pytest.fixture(scope="module")
def validator() -> str:
    binary = shutil.which("glslangValidator")
    if binary is None:
        message = "glslangValidator is not installed (Debian/Ubuntu: apt-get install glslang-tools)"
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail(message + "; scripts/setup installs it")
        pytest.skip(message)
    return binary


def validate(binary: str, text: str, stage: str, tmp_path) -> subprocess.CompletedProcess:
    path = tmp_path / f"shader.{stage}"
    path.write_text(text)
    return subprocess.run([binary, str(path)], capture_output=True, text=True, timeout=60)


def test_the_library_has_its_entry_shaders():
    assert len(ENTRIES) == 24 and "render/clouds.frag" in ENTRIES and "render/clouds_cells.vert" in ENTRIES


@pytest.mark.parametrize("shader", ENTRIES)
def test_glslang_accepts_the_expansion_of_every_entry_shader(shader, validator, capsys, tmp_path):
    assert cli.main(["shader", "--expand", f"glsl/{shader}"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("#version 330 core\n")
    result = validate(validator, text, shader.rsplit(".", 1)[1], tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_without_its_pass_defines_an_expansion_is_refused(validator, tmp_path):
    # The expansion the command printed before it took the pass's defines: the schema's alone. The light
    # volume's slices are its pass's define, so glslang refuses it (what the test above would catch).
    text = expand(GLSL_ROOT / "lighting/light_volume.frag", virtual={"params.glsl": schema.params_glsl()},
                  defines=schema.defines(schema.defaults())).text
    result = validate(validator, text, "frag", tmp_path)
    assert result.returncode != 0 and "LIGHT_VOLUME_SLICES" in result.stdout, result.stdout


def test_the_path_may_name_the_glsl_folder_or_not_from_any_folder(capsys, tmp_path, monkeypatch):
    assert cli.main(["shader", "--expand", "lighting/light_volume.frag"]) == 0
    bare = capsys.readouterr().out
    monkeypatch.chdir(tmp_path)  # no glsl/ here: both names are the library's
    assert cli.main(["shader", "--expand", "glsl/lighting/light_volume.frag"]) == 0
    assert capsys.readouterr().out == bare
    assert "#define LIGHT_VOLUME_SLICES 8" in bare


def test_an_unknown_file_or_pass_is_refused_in_one_line(capsys):
    assert cli.main(["shader", "--expand", "render/cloudz.frag"]) == 2
    assert capsys.readouterr().err.strip() == ("playground: --expand render/cloudz.frag: no such shader file "
                                               f"(in {os.path.relpath(GLSL_ROOT)} or here)")
    assert cli.main(["shader", "--expand", "render/clouds.frag", "--pass", "cloudz"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("playground: --pass cloudz: no such pass; the frame's passes are weather_state, ")
    assert "\n" not in err


def test_the_expansion_is_what_the_frame_compiles(fresh):
    """The clouds and present passes' programs, as a renderer of its own built them for one frame (a shared
    one holds other tests' define sets too): the command's expansion of each stage is the text their cache
    key expands to."""
    values = fast_values()
    r = fresh
    r.render(values, (32, 18))
    built = {}
    for vertex, fragment, defines in r.programs._entries:
        built[(os.path.relpath(vertex, GLSL_ROOT), os.path.relpath(fragment, GLSL_ROOT))] = dict(defines)
    for vertex, fragment in [("render/clouds_cells.vert", "render/clouds.frag"),
                             ("common/fullscreen.vert", "render/present.frag")]:
        defines = built[(vertex, fragment)]
        for stage in (vertex, fragment):
            mine, _ = driver_source(stage, values, pass_name="clouds" if "clouds" in fragment else "present")
            assert mine.text == expand(GLSL_ROOT / stage, roots=(GLSL_ROOT,), defines=defines, only_read=True,
                                       virtual={"params.glsl": schema.params_glsl()}).text, stage


def test_a_stage_gets_only_the_defines_it_reads():
    """The march's switches reach the clouds pass and not the transmittance table, whose program is
    then one for every march; the octave count, which params.glsl only gives a default, reaches the
    shaders that use it and no other."""
    values = fast_values()
    lut, _ = driver_source("atmosphere/transmittance_lut.frag", values)
    clouds, _ = driver_source("render/clouds.frag", values)
    passed = lambda e: {line.split()[1] for line in e.text.splitlines()[1:] if line.startswith("#define")
                        and e.segments and line in e.text.split("#line", 1)[0]}
    assert {"LOD", "HILLAIRE", "MS_OCTAVES", "SKIP_EMPTY"} <= passed(clouds)
    assert not {"LOD", "HILLAIRE", "MS_OCTAVES", "SKIP_EMPTY", "VIEW"} & passed(lut)
    other, _ = driver_source("atmosphere/transmittance_lut.frag", fast_values(lod=False, ms_octaves=2))
    assert other.text == lut.text


def test_read_names_counts_every_use_but_a_definition():
    from playground.gpu.sources import read_names

    text = ("#version 330 core\n#ifndef GUARDED\n#define GUARDED 4\n#endif\n#ifndef USED\nfloat a;\n#endif\n"
            "#define DERIVED (FROM_VALUE * 2)\n#if IN_IF\n#endif\nfloat b = IN_CODE; // IN_COMMENT\n")
    names = read_names(text)
    assert {"USED", "FROM_VALUE", "IN_IF", "IN_CODE"} <= names
    assert not {"GUARDED", "DERIVED", "IN_COMMENT"} & names


def test_a_cached_table_keeps_its_result_when_a_define_it_does_not_read_changes(fresh):
    values = fast_values()
    fresh.render(values, (32, 18))
    lut = fresh.pass_named("transmittance_lut")
    runs = lut.runs
    fresh.render(fast_values(lod=False), (32, 18))
    assert lut.runs == runs
    fresh.render(fast_values(lod=False, mie_scale_height=values["mie_scale_height"] * 1.5), (32, 18))
    assert lut.runs == runs + 1
