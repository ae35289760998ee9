"""The panel's generated parts, without a window: widgets, groups, search, tooltips, phase plot, error text."""

from __future__ import annotations

import dataclasses
import textwrap

import numpy as np
import pytest
from numpy.testing import assert_allclose

from playground import GLSL_ROOT
from playground import schema
from playground.schema import docs
from playground import phase
from playground.window import overlay, widgets
from playground.gpu.sources import ShaderError
from playground.gpu.programs import compile_program
from playground.files import display_path


def test_every_parameter_gets_the_widget_of_its_type():
    expected = {"bool": "checkbox", "choice": "combo", "color": "color_edit3",
                "vec2": "drag_float2", "vec3": "drag_float3", "vec4": "drag_float4"}
    for p in schema.PARAMS:
        kind = widgets.widget_kind(p)
        if p.type in expected:
            assert kind == expected[p.type], p.name
        elif p.min is None:
            assert kind == f"drag_{'int' if p.type == 'int' else 'float'}", p.name
        else:
            assert kind == f"slider_{'int' if p.type == 'int' else 'float'}" + ("_log" if p.log else ""), p.name
    assert widgets.widget_kind(schema.BY_NAME["step_size"]) == "slider_float_log"
    assert widgets.widget_kind(schema.BY_NAME["view"]) == "combo"


def test_groups_follow_the_schema_and_hold_every_parameter_once():
    groups = docs.grouped()
    assert [g for g, _ in groups] == [g for g in schema.GROUPS if any(p.group == g for p in schema.PARAMS)]
    names = [p.name for _, members in groups for p in members]
    assert sorted(names) == sorted(p.name for p in schema.PARAMS) and len(names) == len(set(names))


def test_a_new_parameter_in_a_new_group_still_gets_a_widget():
    new = dataclasses.replace(schema.BY_NAME["coverage"], name="fog_density", group="haze")
    groups = docs.grouped(params=[*schema.PARAMS, new])
    assert groups[-1][0] == "haze" and [p.name for p in groups[-1][1]] == ["fog_density"]


@pytest.mark.parametrize("query, want", [
    ("sun", {"sun_elevation", "sun_azimuth", "sun_color", "sun_intensity", "sun_angular_radius", "sun_from_clock"}),
    ("sun el", {"sun_elevation"}),
    ("SUN_EL", {"sun_elevation"}),
    ("nothing-like-this", set()),
])
def test_the_search_box_filters_by_name(query, want):
    assert {p.name for _, members in docs.grouped(query) for p in members} == want


def test_the_tooltip_is_the_full_doc_with_range_and_default():
    p = schema.BY_NAME["ms_a"]
    tip = docs.tooltip(p)
    assert p.full_doc in tip and "Used only when ms_octaves is" in tip
    assert "range: 0 .. 1" in tip and "default: 0.45" in tip
    assert "recompiles" in docs.tooltip(schema.BY_NAME["phase_function"])


def test_slider_values_are_tidied_to_the_shortest_float32_decimal():
    assert schema.tidy(np.float32(0.45)) == 0.45
    assert schema.tidy(30000.0) == 30000.0


@pytest.mark.parametrize("choice", ["hg", "two-lobe-hg", "draine", "jendersie-deon"])
def test_the_phase_plot_matches_the_shader(probe, choice):
    values = {**schema.defaults(), "phase_function": choice, "hg_g": 0.7, "draine_alpha": 2.0}
    mu = np.linspace(-0.999, 0.999, 257)
    expression = {
        "hg": "phaseHenyeyGreenstein(mu, 0.7)",
        "two-lobe-hg": f"phaseTwoLobeHenyeyGreenstein(mu, 0.7, {values['hg_back_g']}, {values['hg_back_weight']})",
        "draine": f"phaseDraine(mu, {values['draine_g']}, 2.0)",
        "jendersie-deon": f"phaseJendersieDEon(mu, {values['droplet_diameter']})",
    }[choice]
    shader = probe(expression, includes=["lighting/phase.glsl"], mu=mu).astype(np.float64)
    mu32 = mu.astype(np.float32).astype(np.float64)
    assert_allclose(phase.phase_value(values, mu32), shader, rtol=2e-4)


def test_the_phase_curves_integrate_to_one_over_the_sphere():
    theta, curves = phase.phase_curves({**schema.defaults(), "phase_function": "draine"}, n=200001)
    assert list(curves)[0] == "current: draine" and len(curves) == 3
    t = np.radians(theta)
    for label, p in curves.items():
        assert 2 * np.pi * np.trapezoid(p * np.sin(t), t) == pytest.approx(1.0, rel=1e-3), label


def test_the_error_text_names_file_line_and_the_source_line(ctx, tmp_path):
    lib = tmp_path / "lib.glsl"
    lib.write_text("float ok() { return 1.0; }\nfloat broken() { return nope; }\n")
    frag = tmp_path / "main.frag"
    frag.write_text(textwrap.dedent('''\
        #version 330 core
        #include "lib.glsl"
        out vec4 o;
        void main() { o = vec4(broken()); }
    '''))
    with pytest.raises(ShaderError) as err:
        compile_program(ctx, GLSL_ROOT / "common/fullscreen.vert", frag)
    lines = overlay.error_lines(err.value)
    assert lines[0].startswith(f"{display_path(lib.resolve())}:2:")
    assert lines[1] == "      2 | float broken() { return nope; }"
    if err.value.diagnostics[0].column:
        assert lines[2] == "        | " + " " * (err.value.diagnostics[0].column - 1) + "^"


def test_the_error_text_of_an_undecodable_file_has_its_line(tmp_path):
    bad = tmp_path / "bad.glsl"
    bad.write_bytes(b"float a;\nfloat b; // \xff\n")
    from playground.gpu.sources import expand

    root = tmp_path / "main.frag"
    root.write_text('#include "bad.glsl"\n')
    with pytest.raises(ShaderError) as err:
        expand(root)
    lines = overlay.error_lines(err.value)
    assert lines[0].startswith(f"{display_path(bad.resolve())}:2: not UTF-8 text (byte 21)")
    assert lines[1] == "      2 | float b; // \ufffd"


def test_the_cost_plot_draws_at_most_its_points_and_keeps_every_spike():
    """playground/window/plots.py's bucketed: 600 frames into 120 points, each bucket its slowest frame, so a
    one-frame spike still shows at its time; a pass missing from some frames (NaN) is left out of their
    buckets, not made NaN. Planted: each bucket's mean (np.add.reduceat / counts) -> the spike 60 ms reads 24."""
    from playground.window.plots import PLOT_POINTS, bucketed

    xs = np.linspace(-10.0, 0.0, 600)
    ys = np.full(600, 15.0)
    ys[317] = 60.0
    ys[:40] = np.nan  # a pass that started late
    bx, by = bucketed(xs, ys)
    assert len(bx) == len(by) == PLOT_POINTS
    assert np.nanmax(by) == 60.0 and abs(bx[np.nanargmax(by)] - xs[317]) <= 5 * (xs[1] - xs[0])
    assert np.isnan(by[:8]).all() and not np.isnan(by[8:]).any()
    short = np.arange(50.0)
    assert bucketed(short, short)[1] is short  # fewer points than the plot's: as they are
