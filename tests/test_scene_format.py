"""Scene files: every shipped scene parses; bad keys, types, ranges and contradictions are
refused with the key (and the row) named; the structure reaches both routes unchanged."""

import math
from pathlib import Path

import pytest

from compare.cli.app import main
from compare.scenes.beam_scene import PAPER_SCENE, SceneError, amm_satellite, fe_beam
from compare.scenes.case import DEFAULT_ATOL_TIP_M, DEFAULT_RTOL
from compare.scenes.parse import load_case

SCENES = sorted((Path(__file__).parent.parent / "scenes").glob("*.toml"))

BEAM = """[beam]
length = 10.0
area = 7.3025e-5
second_moment = 8.0265e-9
density = 2653.8
youngs_modulus = 6.9268e10
"""
HUB = "[hub]\nradius = 1.0\ninertia = 500.0\n"
TABLE = """[beam]
length = 2.0
[[beam.sections]]
x_m = 0.0
mass_per_length_kg_m = 3.0
bending_stiffness_n_m2 = 900.0
[[beam.sections]]
x_m = 1.0
mass_per_length_kg_m = 2.0
bending_stiffness_n_m2 = 500.0
[[beam.sections]]
x_m = 2.0
mass_per_length_kg_m = 1.0
bending_stiffness_n_m2 = 250.0
[hub]
radius = 0.0
"""


def case_of(tmp_path, text):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return load_case(path)


def test_shipped_scenes_cover_what_the_issue_asks():
    names = {p.stem for p in SCENES}
    assert {"paper_satellite", "stubby_fast_beam", "heavy_tip_mass", "flapwise_uniform",
            "kane_spin_up"} <= names
    kinds = {a.kind for a in load_case(SCENES[[p.stem for p in SCENES]
                                              .index("paper_satellite")]).analyses}
    assert kinds == {"frequencies", "campbell", "critical-speed", "spin-up", "torque-slew",
                     "state-space"}
    for path in SCENES:
        assert load_case(path).analyses, path


def test_paper_scene_file_is_the_paper_scene():
    case = load_case(SCENES[[p.stem for p in SCENES].index("paper_satellite")])
    assert case.scene == PAPER_SCENE


def test_defaults_and_overrides(tmp_path):
    case = case_of(tmp_path, BEAM + HUB + '[[analysis]]\nkind = "frequencies"\n'
                   '[[analysis]]\nkind = "spin-up"\nfinal_rpm = 60.0\natol_tip_m = 1e-4\n')
    freq, spin = case.analyses
    assert (freq.speeds_rad_s, freq.planes, freq.count, freq.model, freq.rtol, freq.hub) == \
        ((0.0,), ("in",), 5, "foam", DEFAULT_RTOL, "prescribed")
    assert spin.final_rate_rad_s == pytest.approx(2 * math.pi)
    assert (spin.duration_s, spin.t_end_s, spin.atol_tip_m) == (20.0, 60.0, 1e-4)
    assert case.accuracy.atol_tip_m == DEFAULT_ATOL_TIP_M


def test_stiffness_form_keeps_rho_a_ei_ea_exact(tmp_path):
    case = case_of(tmp_path, "[beam]\nlength = 2.0\nmass_per_length_kg_m = 2.2\n"
                   "bending_stiffness_n_m2 = 520.0\naxial_stiffness_n = 3e7\n"
                   "[hub]\nradius = 0.3\n")
    beam = fe_beam(case.scene)
    sat = amm_satellite(case.scene, hub="prescribed")
    for structure in (beam, sat):
        assert structure.mass_per_length == pytest.approx(2.2, rel=1e-15)
        assert structure.bending_stiffness == pytest.approx(520.0, rel=1e-15)
        assert structure.axial_stiffness == pytest.approx(3e7, rel=1e-15)
    assert case.scene.axial_known


def test_tabulated_scene_reaches_both_routes_as_tables(tmp_path):
    case = case_of(tmp_path, TABLE + "[tip]\nmass = 0.5\nrotary_inertia = 0.01\noffset = 0.05\n")
    beam, sat = fe_beam(case.scene), amm_satellite(case.scene, hub="prescribed")
    for structure in (beam, sat):
        assert not structure.is_uniform and structure.has_tip_body
        assert float(structure.bending_stiffness_at(1.5)) == pytest.approx(375.0)
        assert structure.tip_rotary_inertia == 0.01 and structure.tip_offset == 0.05
    assert not case.scene.axial_known


def _rows(text, row, key, value):
    """TABLE with ``key`` of section row ``row`` (from 1) replaced by ``value``."""
    parts = text.split("[[beam.sections]]")
    parts[row] = "\n".join(f"{key} = {value}" if line.startswith(f"{key} =") else line
                           for line in parts[row].split("\n"))
    return "[[beam.sections]]".join(parts)


@pytest.mark.parametrize(("text", "message"), [
    (_rows(TABLE, 3, "bending_stiffness_n_m2", "-1.0"),
     "[[beam.sections]] row 3 bending_stiffness_n_m2 must be > 0, got -1.0"),
    (_rows(TABLE, 2, "x_m", "0.0"), "[[beam.sections]] row 2 x_m must be > row 1 x_m"),
    (_rows(TABLE, 1, "x_m", "0.5"), "[[beam.sections]] row 1 x_m must be 0"),
    (_rows(TABLE, 3, "x_m", "2.5"), "row 3 x_m must equal [beam] length 2.0"),
    (_rows(TABLE, 2, "mass_per_length_kg_m", "'x'"),
     "[[beam.sections]] row 2 mass_per_length_kg_m must be a number"),
    (TABLE.replace("x_m = 1.0", "x_m = 1.0\ncolour = 1"), "row 2 unknown key colour"),
    (TABLE.replace("x_m = 1.0", "x_m = 1.0\naxial_stiffness_n = 1e6"),
     "row 2 axial_stiffness_n must be given in every row or in none"),
    (TABLE.replace("length = 2.0", "length = 2.0\narea = 1.0"),
     "give the beam one way: area and sections cannot be combined"),
    (BEAM + "mass_per_length_kg_m = 1.0\n" + HUB, "area and mass_per_length_kg_m cannot"),
    ("[beam]\nlength = 1.0\nmass_per_length_kg_m = 1.0\n[hub]\nradius = 0.0\n",
     "missing key [beam] bending_stiffness_n_m2"),
    (BEAM + "hub_radius = 1.0\n" + HUB, "give [hub] radius or [beam] hub_radius, not both"),
    (BEAM + "[hub]\ninertia = 1.0\n", "missing key [hub] radius (or [beam] hub_radius)"),
    (BEAM + '[hub]\nradius = 0.0\nrotation = "free"\n', 'rotation = "free" needs [hub] inertia'),
    (BEAM + '[hub]\nradius = 0.0\nrotation = "spinning"\n', "[hub] rotation must be one of"),
    (BEAM + HUB + "[tip]\nmass = -1.0\n", "[tip] mass must be >= 0, got -1.0"),
    (BEAM + HUB + "[tip]\nvolume = 1.0\n", "unknown key [tip] volume"),
    (BEAM + HUB + "[accuracy]\nrtol = 1e-15\n", "[accuracy] rtol must be >= 1e-12"),
    (BEAM + HUB + "[accuracy]\nrtol = 0.5\n", "[accuracy] rtol must be <= 0.1"),
    (BEAM + HUB + "[accuracy]\natol_tip_m = 0.0\n", "[accuracy] atol_tip_m must be >= 1e-12"),
    (BEAM + HUB + "[accuracy]\nslack = 1\n", "unknown key [accuracy] slack"),
    (BEAM + HUB + '[[analysis]]\nkind = "modal"\n', "[[analysis]] 1 kind must be one of"),
    (BEAM + '[hub]\nradius = 1.0\n[[analysis]]\nkind = "state-space"\n',
     "(state-space) needs [hub] inertia"),
    (BEAM + HUB + '[[analysis]]\nkind = "state-space"\ndamping = 1.0\n',
     "(state-space) damping must be a number in [0, 1), got 1.0"),
    (BEAM + HUB + '[[analysis]]\nkind = "state-space"\ndamping = [0.1, -0.1]\n',
     "(state-space) damping entry 2 must be a number in [0, 1)"),
    (BEAM + HUB + '[[analysis]]\nkind = "state-space"\noutputs = ["tip"]\n',
     "(state-space) outputs: unknown output 'tip'"),
    (BEAM + HUB + '[[analysis]]\nkind = "state-space"\nomega = 1.0\n',
     "unknown key [[analysis]] 1 omega"),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\nspeed = 1.0\n',
     "unknown key [[analysis]] 1 speed"),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\ncount = 0\n',
     "[[analysis]] 1 (frequencies) count must be an integer in [1, 20]"),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\nplanes = ["up"]\n',
     'planes entries must be "in" or "out"'),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\nspeeds_rad_s = [1.0]\n'
     'speeds_rpm = [1.0]\n', "give speeds_rad_s or speeds_rpm, not both"),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\nspeeds_rad_s = [-1.0]\n',
     "speeds_rad_s must be >= 0, got -1.0"),
    (BEAM + HUB + '[[analysis]]\nkind = "campbell"\nomega_max_rad_s = 5.0\n'
     'speeds_rad_s = [0.0, 1.0]\n', "a speed list or a range"),
    (BEAM + HUB + '[[analysis]]\nkind = "campbell"\n', "missing key omega_max_rad_s"),
    (BEAM + HUB + '[[analysis]]\nkind = "campbell"\nrpm_max = 10.0\npoints = 1\n',
     "points must be an integer in [2, 2001]"),
    (BEAM + HUB + '[[analysis]]\nkind = "spin-up"\n', "missing key final_rate_rad_s"),
    (BEAM + HUB + '[[analysis]]\nkind = "spin-up"\nfinal_rate_rad_s = 1.0\nmodel = "natural"\n',
     "(spin-up) model must be one of ('foam', 'tlam')"),
    (BEAM + HUB + '[[analysis]]\nkind = "spin-up"\nfinal_rate_rad_s = 1.0\n'
     'duration_s = 0.0\n', "duration_s must be >= 1e-09"),
    (BEAM + "[hub]\nradius = 1.0\n" + '[[analysis]]\nkind = "torque-slew"\n'
     'peak_torque_n_m = 1.0\nperiod_s = 1.0\n', "(torque-slew) needs [hub] inertia"),
    (BEAM + "[hub]\nradius = 1.0\n" + '[[analysis]]\nkind = "frequencies"\nhub = "free"\n',
     'hub = "free" needs [hub] inertia'),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\nname = "a"\n'
     '[[analysis]]\nkind = "campbell"\nname = "a"\nrpm_max = 1.0\n',
     "[[analysis]] 2 name 'a' is already used by [[analysis]] 1"),
    (BEAM + HUB + '[[analysis]]\nkind = "frequencies"\nname = "a/b"\n',
     "name must be letters, digits"),
    (BEAM + HUB + "[[analysis]]\ncount = 2\n", "[[analysis]] 1 kind must be one of"),
    ("title = 3\n" + BEAM + HUB, "title must be a string"),
])
def test_bad_scenes_name_the_key(tmp_path, text, message):
    with pytest.raises(SceneError) as info:
        case_of(tmp_path, text)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_cli_refuses_a_bad_scene_with_exit_2_and_one_line(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(_rows(TABLE, 3, "bending_stiffness_n_m2", "0.0"))
    assert main(["frequencies", "--model", "foam", "--scene", str(path)]) == 2
    err = capsys.readouterr().err
    assert "[[beam.sections]] row 3 bending_stiffness_n_m2 must be > 0" in err
    assert err.count("\n") == 1


def test_placeholder_hub_inertia_does_not_enter_prescribed_hub_frequencies():
    import dataclasses

    import amm

    scene = dataclasses.replace(PAPER_SCENE, hub_inertia=None)
    placeholder = amm.frequencies(amm_satellite(scene, hub="prescribed"), 2.0, "foam")
    paper = amm.frequencies(amm_satellite(PAPER_SCENE), 2.0, "foam")
    assert placeholder.eigenvalues_rad2_s2 == pytest.approx(paper.eigenvalues_rad2_s2,
                                                            rel=1e-14)
