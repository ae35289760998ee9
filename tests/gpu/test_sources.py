"""#include resolution, #line mapping of compiler errors, and the driver log formats."""

import textwrap
from pathlib import Path

import pytest

from playground.probe import context
from playground.gpu.context import live_objects
from playground.gpu.sources import Diagnostic, IncludeError, ShaderError, expand, map_log
from playground.gpu.programs import compile_program
from playground.files import display_path
from playground import GLSL_ROOT


def write(root: Path, name: str, text: str) -> Path:
    path = root / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def test_each_file_is_included_once_and_lines_are_mapped(tmp_path):
    write(tmp_path, "lib/a.glsl", 'float a() { return 1.0; }\n')
    write(tmp_path, "lib/b.glsl", '#include "a.glsl"\nfloat b() { return a(); }\n')
    root = write(tmp_path, "main.frag", '''
        #version 330 core
        #include "lib/a.glsl"
        #include "lib/b.glsl"
        out vec4 o;
        void main() { o = vec4(b()); }
    ''')
    out = expand(root)
    assert out.text.count("float a()") == 1
    assert out.files == tuple(str(p.resolve()) for p in (root, tmp_path / "lib/a.glsl", tmp_path / "lib/b.glsl"))
    lines = out.text.splitlines()
    assert lines[0] == "#version 330 core"
    # Every line of the expanded text maps back to the file and line that hold the same text
    # (the files read independently here); only the #line markers are the expander's own, and the
    # root's #version line, moved to the top, leaves a blank line at its place.
    for physical, text in enumerate(lines[1:], start=2):
        if text.startswith("#line "):
            continue
        path, line = out.locate(physical)
        source = Path(path).read_text().splitlines()[line - 1]
        assert source == text or (source == "#version 330 core" and text == ""), (physical, text, path, line)
    # Each file's text starts after a marker naming its physical line and source id.
    at = lines.index("float a() { return 1.0; }")
    assert lines[at - 1] == f"#line {at + 1} 1"
    assert out.locate(at + 1) == (str((tmp_path / "lib/a.glsl").resolve()), 1)
    # The line after the second include is root line 4, and the skipped "#include a.glsl" of b.glsl
    # leaves b.glsl's line 2 at its place.
    assert out.locate(lines.index("out vec4 o;") + 1) == (str(root.resolve()), 4)
    assert out.locate(lines.index("float b() { return a(); }") + 1) == (str((tmp_path / "lib/b.glsl").resolve()), 2)


def test_include_searches_the_including_folder_then_the_roots(tmp_path):
    write(tmp_path, "roots/extra/shared.glsl", "float shared() { return 2.0; }\n")
    root = write(tmp_path, "main.frag", '#include "shared.glsl"\n#include "lighting/transmittance.glsl"\n')
    out = expand(root, roots=[tmp_path / "roots/extra"])
    assert str((tmp_path / "roots/extra/shared.glsl").resolve()) in out.files
    assert str((GLSL_ROOT / "lighting/transmittance.glsl").resolve()) in out.files
    assert out.text.splitlines()[0] == "#version 330 core"  # added when the root has none


def test_a_cycle_names_the_chain(tmp_path):
    write(tmp_path, "a.glsl", '#include "b.glsl"\n')
    write(tmp_path, "b.glsl", 'float b;\n#include "a.glsl"\n')
    root = write(tmp_path, "main.frag", '#version 330 core\n#include "a.glsl"\n')
    with pytest.raises(IncludeError) as err:
        expand(root)
    d = lambda n: display_path((tmp_path / n).resolve())
    assert str(err.value) == (f'{d("b.glsl")}:2: include cycle '
                              f'(include chain: {d("main.frag")} -> {d("a.glsl")} -> {d("b.glsl")} -> {d("a.glsl")})')


def test_a_missing_include_names_the_chain(tmp_path):
    write(tmp_path, "a.glsl", 'float x;\n#include "nowhere.glsl"\n')
    root = write(tmp_path, "main.frag", '#include "a.glsl"\n')
    with pytest.raises(IncludeError) as err:
        expand(root)
    d = lambda n: display_path((tmp_path / n).resolve())
    assert str(err.value) == f'{d("a.glsl")}:2: cannot find include "nowhere.glsl" (include chain: {d("main.frag")} -> {d("a.glsl")})'


def test_an_include_may_not_leave_the_shader_roots(tmp_path):
    outside = write(tmp_path, "secret.glsl", "float secret;\n")
    root = write(tmp_path, "shaders/main.frag", '#include "../secret.glsl"\n')
    with pytest.raises(IncludeError, match=r'main\.frag:1: include "\.\./secret\.glsl" leaves the shader roots'):
        expand(root)
    assert outside.exists()
    # Named as a root, the same folder is allowed.
    assert "float secret;" in expand(root, roots=[tmp_path]).text


def test_a_non_utf8_include_is_an_error(tmp_path):
    (tmp_path / "bad.glsl").write_bytes(b"float x = 1.0; // \xff\xfe\n")
    root = write(tmp_path, "main.frag", '#include "bad.glsl"\n')
    with pytest.raises(IncludeError, match=r"bad\.glsl: not UTF-8 text \(byte 18\)"):
        expand(root)


def test_compile_error_in_an_included_file_is_reported_at_its_file_and_line(tmp_path):
    """Exact text, as Mesa reports it: the include's own path, line and column."""
    lib = write(tmp_path, "lib/noise.glsl", '''
        float good() { return 1.0; }

        float broken() { return undefinedThing; }
    ''')
    frag = write(tmp_path, "main.frag", '''
        #version 330 core
        #include "lib/noise.glsl"
        out vec4 o;
        void main() { o = vec4(broken()); }
    ''')
    with pytest.raises(ShaderError) as err:
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    if "llvmpipe" not in context().info["GL_RENDERER"]:
        pytest.skip("the exact text is Mesa's")
    assert str(err.value) == f"{display_path(lib.resolve())}:3:25: error: `undefinedThing' undeclared"
    first = err.value.diagnostics[0]
    assert (first.path, first.line, first.column) == (str(lib.resolve()), 3, 25)


def test_compile_error_in_the_root_file_after_an_include(tmp_path):
    write(tmp_path, "lib.glsl", "float a() { return 1.0; }\nfloat b() { return 2.0; }\n")
    frag = write(tmp_path, "main.frag", '''
        #version 330 core
        #include "lib.glsl"
        out vec4 o;
        void main() { o = vec4(a() + nope); }
    ''')
    with pytest.raises(ShaderError) as err:
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    first = err.value.diagnostics[0]
    assert (first.path, first.line) == (str(frag.resolve()), 4)


FILES = ("/root.frag", "/lib/phase.glsl", "/lib/noise.glsl")


@pytest.mark.parametrize("log, want", [
    ("0:28(16): error: `foo' undeclared", ("/lib/phase.glsl", 28, 16, "error", "`foo' undeclared")),  # Mesa
    ("2(7) : error C0000: syntax error, unexpected '}'", ("/lib/noise.glsl", 7, None, "error", "C0000: syntax error, unexpected '}'")),  # NVIDIA
    ("ERROR: 0:131: 'x' : undeclared identifier", ("/root.frag", 131, None, "error", "'x' : undeclared identifier")),  # AMD/Intel
    ("WARNING: 1:5: extension not supported", ("/lib/phase.glsl", 5, None, "warning", "extension not supported")),
])
def test_driver_log_formats(log, want):
    log = log.replace("0:28(16)", "1:28(16)")
    assert map_log(log, FILES) == [Diagnostic(*want)]


def test_the_driver_line_maps_through_the_table_whatever_source_id_it_reports(tmp_path):
    """Mesa sometimes says source 0 for an error in another file; the physical line decides."""
    lib = write(tmp_path, "lib.glsl", "float a;\nfloat b;\nfloat c = undefinedThing;\n")
    root = write(tmp_path, "main.frag", '#version 330 core\n#include "lib.glsl"\nout vec4 o;\n')
    out = expand(root, defines={"HILLAIRE": 1})
    physical = out.text.splitlines().index("float c = undefinedThing;") + 1
    for sid in (0, 1, 5):
        log = f"{sid}:{physical}(11): error: `undefinedThing' undeclared"
        assert map_log(log, out.files, out.segments) == [Diagnostic(str(lib.resolve()), 3, 11, "error", "`undefinedThing' undeclared")]
    assert out.locate(2) == ("<defines>", 1) and out.text.splitlines()[1] == "#define HILLAIRE 1"


def test_expand_command_prints_the_expanded_source(capsys):
    from playground.cli import main

    assert main(["shader", "--expand", "render/present.frag"]) == 0
    out = capsys.readouterr().out
    # The pass's defines that the shader reads follow the version line, by name, as the program cache passes them.
    passed = out.split("\n#line ", 1)[0].splitlines()
    assert passed[0] == "#version 330 core" and passed[1:] == sorted(passed[1:])
    assert "#define TONE_MAPPING 2" in passed and "#define BACKGROUND 1" in passed
    assert not any(line.startswith("#define LOD ") for line in passed)  # the march's, not the present pass's
    assert "uniform float u_exposure;" in out  # the generated params.glsl
    assert "vec3 toneMapAces(vec3 x)" in out and "\n#line " in out


def test_an_include_chain_1000_files_deep_expands_and_maps_its_deepest_error(tmp_path):
    """Expansion keeps its own stack: the depth of a chain is not bounded by Python's recursion limit."""
    depth = 1000
    for k in range(depth - 1):
        write(tmp_path, f"chain/f{k}.glsl", f'#include "f{k + 1}.glsl"\nfloat f{k}() {{ return 1.0; }}\n')
    deepest = write(tmp_path, f"chain/f{depth - 1}.glsl", "float good() { return 1.0; }\nfloat broken() { return undefinedThing; }\n")
    frag = write(tmp_path, "main.frag", '#version 330 core\n#include "chain/f0.glsl"\nout vec4 o;\nvoid main() { o = vec4(broken()); }\n')
    out = expand(frag)
    assert len(out.files) == depth + 1 and out.files[-1] == str(deepest.resolve())
    with pytest.raises(ShaderError) as err:
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    first = err.value.diagnostics[0]
    assert (first.path, first.line) == (str(deepest.resolve()), 2), str(err.value)


def test_an_error_on_the_last_line_of_a_1_2_million_line_include_names_that_file_and_line(tmp_path):
    """No line count overflows the mapping (a stride of 10^6 lines per source id once did)."""
    n = 1_200_000
    big = tmp_path / "lib/big.glsl"
    big.parent.mkdir()
    big.write_text("//\n" * (n - 1) + "float broken() { return undefinedThing; }\n")
    frag = write(tmp_path, "main.frag", '#version 330 core\n#include "lib/big.glsl"\nout vec4 o;\nvoid main() { o = vec4(broken()); }\n')
    with pytest.raises(ShaderError) as err:
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    first = err.value.diagnostics[0]
    # Measured: the old stride reported <source 2>:200000; a table off by one line reports 1200001.
    assert (first.path, first.line) == (str(big.resolve()), n), str(err.value)
    # The driver's line is the expanded source's own line, whatever source id it reports with it.
    out = expand(frag)
    physical = out.text.splitlines().index("float broken() { return undefinedThing; }") + 1
    for sid in (0, 1, 7):
        assert map_log(f"{sid}:{physical}(25): error: `x' undeclared", out.files, out.segments) == [
            Diagnostic(str(big.resolve()), n, 25, "error", "`x' undeclared")]


def test_a_byte_order_mark_at_the_start_of_the_root_or_an_include_is_ignored(tmp_path):
    bom = "\ufeff"
    lib = tmp_path / "lib.glsl"
    lib.write_text(bom + "float a() { return 1.0; }\nfloat b() { return undefinedThing; }\n", encoding="utf-8")
    frag = tmp_path / "main.frag"
    frag.write_text(bom + '#version 330 core\n#include "lib.glsl"\nout vec4 o;\nvoid main() { o = vec4(b()); }\n',
                    encoding="utf-8")
    out = expand(frag)
    assert bom not in out.text and out.text.startswith("#version 330 core\n")
    with pytest.raises(ShaderError) as err:  # the compiler gets as far as the real error, at its line
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    first = err.value.diagnostics[0]
    assert (first.path, first.line) == (str(lib.resolve()), 2), str(err.value)


def test_a_nul_byte_in_an_include_is_refused_at_its_line(tmp_path):
    (tmp_path / "lib.glsl").write_bytes(b"float a;\nfloat b\x00;\n")
    root = write(tmp_path, "main.frag", '#include "lib.glsl"\n')
    d = lambda n: display_path((tmp_path / n).resolve())
    with pytest.raises(IncludeError) as err:
        expand(root)
    assert str(err.value) == f"{d('lib.glsl')}:2: NUL byte (byte 16); a shader is text (include chain: {d('main.frag')} -> {d('lib.glsl')})"


@pytest.mark.parametrize("body, want", [
    ("float a;\n#error boom\n", "2:1: error: #error boom"),
    ("float a;\n#ifdef NEVER_DEFINED\nfloat b;\n", "2:1: error: Unterminated #if"),
    ("float a;\nfloat b;\n#endif\n", "3:1: error: #endif without #if"),
])
def test_a_preprocessor_error_in_an_include_is_reported_at_its_file_and_line(tmp_path, body, want):
    """Exact text, as Mesa's preprocessor reports it ("1:4(1): preprocessor error: #error boom")."""
    lib = write(tmp_path, "lib.glsl", body)
    frag = write(tmp_path, "main.frag", '#version 330 core\n#include "lib.glsl"\nout vec4 o;\nvoid main() { o = vec4(1.0); }\n')
    with pytest.raises(ShaderError) as err:
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    if "llvmpipe" not in context().info["GL_RENDERER"]:
        pytest.skip("the exact text is Mesa's")
    assert str(err.value) == f"{display_path(lib.resolve())}:{want}"


def test_mesa_preprocessor_log_lines_are_parsed():
    log = "1:6(1): preprocessor error: Unterminated #if\n2:9(3): preprocessor warning: something odd"
    assert map_log(log, FILES) == [Diagnostic("/lib/phase.glsl", 6, 1, "error", "Unterminated #if"),
                                   Diagnostic("/lib/noise.glsl", 9, 3, "warning", "something odd")]


def _live_gl_objects(ctx) -> tuple[int, int]:
    """(programs, shaders) alive in the context."""
    counts = live_objects(ctx)
    return counts["Program"], counts["Shader"]


def test_failed_compiles_leave_no_gl_program_or_shader_behind(tmp_path, ctx):
    """moderngl's failing ctx.program() leaks its program and the stages it had compiled."""
    vert = GLSL_ROOT / "common/fullscreen.vert"
    broken_fragment = write(tmp_path, "broken.frag", "#version 330 core\nout vec4 o;\nvoid main() { o = nope; }\n")
    bad_link = write(tmp_path, "link.frag", "#version 330 core\nout vec4 o;\nfloat missing();\nvoid main() { o = vec4(missing()); }\n")
    broken_vertex = write(tmp_path, "broken.vert", "#version 330 core\nvoid main() { gl_Position = nope; }\n")
    good = write(tmp_path, "good.frag", "#version 330 core\nout vec4 o;\nvoid main() { o = vec4(1.0); }\n")
    before = _live_gl_objects(ctx)
    for _ in range(10):
        for v, f in ((vert, broken_fragment), (vert, bad_link), (broken_vertex, good)):
            with pytest.raises(ShaderError):
                compile_program(ctx, v, f)
    # Measured without the clean-up: (+20, +10) after these 30 failures (a program for each failure,
    # and the compiled vertex shader of each failed fragment).
    assert _live_gl_objects(ctx) == before
    program, _ = compile_program(ctx, vert, good)  # names still hand out and work
    assert _live_gl_objects(ctx)[0] == before[0] + 1
    program.release()


@pytest.mark.parametrize("directive, reported", [("#line 500", 500), ("#line 500 7", 500), ("  #  line 40 // renumbered", 40)])
def test_a_files_own_line_directive_numbers_its_lines_in_that_file(tmp_path, directive, reported):
    """An included file that renumbers itself (``#line 500``, as a generator of GLSL writes): the error two
    lines after it is at line 501 of that file, as the driver numbers it, never at a line of the file
    that includes it (the table used to map it to line 500 of the whole source: another file). The
    lines after the include, in the including file, keep their own numbers."""
    write(tmp_path, "lib/tone.glsl", f"float a() {{ return 1.0; }}\n{directive}\nfloat b() {{ return 2.0; }}\n"
                                     "float broken() { return undefinedThing; }\n")
    frag = write(tmp_path, "main.frag", '#version 330 core\n#include "lib/tone.glsl"\nout vec4 o;\n'
                                        "void main() { o = vec4(a() + b() + alsoUndefined); }\n")
    with pytest.raises(ShaderError) as err:
        compile_program(context(), GLSL_ROOT / "common/fullscreen.vert", frag)
    places = [(Path(d.path).name, d.line) for d in err.value.diagnostics if d.severity == "error"]
    assert places[0] == ("tone.glsl", reported + 1), places
    assert ("main.frag", 4) in places, places
    assert "#line 500" not in expand(frag).text  # the driver's numbering stays the table's


def test_an_expansion_is_made_anew_after_any_change_to_what_it_read(tmp_path):
    """Expansions are held for the process and served again only while every file they read holds the
    same bytes and every include names the same file: an edit that keeps the size and the time, a new
    file that shadows an include in an earlier root, a file replaced by another and a removed one are
    all seen."""
    import os

    lib, extra = tmp_path / "lib", tmp_path / "extra"
    write(lib, "value.glsl", "float value() { return 1.0; }\n")
    root = write(tmp_path, "main.frag", '#include "value.glsl"\nout vec4 o;\nvoid main() { o = vec4(value()); }\n')
    extra.mkdir()

    def body() -> str:
        return expand(root, roots=[extra, lib]).text

    assert "return 1.0;" in body()
    assert body() == body()
    # Same size, same modification time: only the bytes tell.
    included = lib / "value.glsl"
    before = os.stat(included)
    included.write_text("float value() { return 2.0; }\n")
    os.utime(included, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert os.stat(included).st_size == before.st_size
    assert "return 2.0;" in body()
    # A file of the same name in a root searched first now wins.
    write(extra, "value.glsl", "float value() { return 3.0; }\n")
    assert "return 3.0;" in body()
    # Replaced by another file (a rename over it, as editors save), then removed.
    replacement = write(tmp_path, "new.glsl", "float value() { return 4.0; }\n")
    os.replace(replacement, extra / "value.glsl")
    assert "return 4.0;" in body()
    (extra / "value.glsl").unlink()
    assert "return 2.0;" in body()
    included.unlink()
    with pytest.raises(IncludeError, match='cannot find include "value.glsl"'):
        body()
    # The defines a source reads are inserted; one it does not read leaves the same text.
    write(lib, "value.glsl", "float value() { return float(STEPS); }\n")
    assert "#define STEPS 4" in expand(root, roots=[lib], defines={"STEPS": 4, "UNREAD": 1}, only_read=True).text
    write(lib, "value.glsl", "float value() { return 5.0; }\n")
    assert "#define" not in expand(root, roots=[lib], defines={"STEPS": 4, "UNREAD": 1}, only_read=True).text
