"""Bad input gets a clear error naming the parameter: library tables, then the CLI."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from compare.cli import main
from fem_beam import PAPER_BEAM, Beam, assemble, campbell, choose_elements, frequencies

GOOD = dict(length=10.0, area=7.3025e-5, second_moment=8.0265e-9, density=2653.8,
            youngs_modulus=6.9268e10, hub_radius=1.0)


@pytest.mark.parametrize(("change", "message"), [
    ({"length": 0.0}, r"length must be > 0, got 0.0"),
    ({"area": -1.0}, r"area must be > 0, got -1.0"),
    ({"second_moment": math.nan}, r"second_moment must be finite, got nan"),
    ({"density": math.inf}, r"density must be finite, got inf"),
    ({"youngs_modulus": "7e10"}, r"youngs_modulus must be a real number, got '7e10'"),
    ({"hub_radius": -0.5}, r"hub_radius must be >= 0, got -0.5"),
    ({"tip_mass": -1.0}, r"tip_mass must be >= 0, got -1.0"),
    ({"length": True}, r"length must be a real number, got True"),
    ({"plane": "sideways"}, r"plane must be one of \('in', 'out'\), got 'sideways'"),
])
def test_beam_validation(change, message):
    with pytest.raises(ValueError, match=message):
        Beam(**{**GOOD, **change})


@pytest.mark.parametrize(("call", "message"), [
    (lambda: frequencies(PAPER_BEAM, 1.0, "rigid"),
     r"model must be one of \('natural', 'tlam', 'foam'\), got 'rigid'"),
    (lambda: frequencies(PAPER_BEAM, math.nan, "foam"), r"omega_rad_s must be a finite real"),
    (lambda: frequencies(PAPER_BEAM, math.inf, "foam"), r"omega_rad_s must be a finite real"),
    (lambda: frequencies(PAPER_BEAM, 1.0, "foam", count=0), r"count must be an integer >= 1"),
    (lambda: frequencies(PAPER_BEAM, 1.0, "foam", count=2.5), r"count must be an integer"),
    (lambda: frequencies(PAPER_BEAM, 1.0, "foam", count=30, elements=10),
     r"count must be in \[1, 20\] on 10 elements, got 30"),
    (lambda: assemble(PAPER_BEAM, 0), r"elements must be in \[1, 12000\], got 0"),
    (lambda: assemble(PAPER_BEAM, 3.0), r"elements must be an integer, got 3.0"),
    (lambda: campbell(PAPER_BEAM, "foam", 0.0, 10), r"omega_max_rad_s must be > 0"),
    (lambda: campbell(PAPER_BEAM, "foam", 20.0, 1), r"points must be an integer >= 2"),
    (lambda: choose_elements(PAPER_BEAM, "foam", 1.0, 5, tolerance=0.0),
     r"tolerance must be in \(0, 1\)"),
])
def test_library_entry_points(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_replace_revalidates():
    with pytest.raises(ValueError, match="hub_radius must be >= 0"):
        replace(PAPER_BEAM, hub_radius=-1.0)


SCENE = """[beam]
length = 10.0
area = 7.3025e-5
second_moment = 8.0265e-9
density = 2653.8
youngs_modulus = 6.9268e10
hub_radius = 1.0
{extra}
[hub]
inertia = 500.0
"""
BASE = SCENE.format(extra="")


@pytest.mark.parametrize(("text", "message"), [
    (SCENE.format(extra="colour = 'red'"), "unknown key [beam] colour"),
    (BASE.replace("area = 7.3025e-5\n", ""), "missing key [beam] area"),
    (BASE.replace("length = 10.0", "length = 'ten'"), "[beam] length must be a number"),
    (BASE.replace("length = 10.0", "length = -10.0"), "[beam] length must be > 0, got -10.0"),
    (SCENE.format(extra="tip_mass = -2.0"), "[beam] tip_mass must be >= 0, got -2.0"),
    (SCENE.format(extra="plane = 'up'"), "[beam] plane must be one of ('in', 'out')"),
    (SCENE.format(extra="plane = 3"), "[beam] plane must be a string"),
    (BASE.replace("inertia = 500.0", "inertia = 0.0"), "[hub] inertia must be finite and > 0"),
    (BASE.replace("inertia = 500.0", "mass = 1.0"), "unknown key [hub] mass"),
    (BASE + "[rotor]\nx = 1\n", "unknown table [rotor]"),
    ("[beam\n", "not valid TOML"),
    (BASE.replace("hub_radius = 1.0", "hub_radius = nan"), "[beam] hub_radius must be finite"),
])
def test_cli_scene_errors(tmp_path, capsys, text, message):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    code = main(["frequencies", "--model", "foam", "--omega", "1", "--scene", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize(("argv", "message"), [
    (["frequencies", "--model", "foam", "--omega", "nan"],
     "argument --omega: must be a finite number, got 'nan'"),
    (["frequencies", "--model", "foam", "--count", "0"], "--count must be in [1, 100], got 0"),
    (["frequencies", "--model", "foam", "--count", "x"],
     "argument --count: must be an integer, got 'x'"),
    (["frequencies", "--model", "fast"], "argument --model: invalid choice: 'fast'"),
    (["frequencies", "--omega", "1"], "the following arguments are required: --model"),
    (["frequencies", "--model", "foam", "--elements", "0"], "elements must be in [1, 12000]"),
    (["frequencies", "--model", "foam", "--scene", "/no/such.toml"], "cannot read scene file"),
    (["frequencies", "--model", "foam", "--rtol", "0"], "--rtol must be in [1e-12, 0.1]"),
    (["critical-speed", "--rtol", "0.5"], "--rtol must be in [1e-12, 0.1]"),
    (["simulate", "torque", "--model", "foam", "--atol-tip", "-1"], "--atol-tip must be in"),
    (["campbell", "--omega-max", "-1", "--points", "5"], "omega_max_rad_s must be > 0"),
    (["campbell", "--omega-max", "20", "--points", "1"], "--points must be in [2, 100000], got 1"),
    (["modes", "--vtu", "x.txt"], "--vtu must name a .vtu file"),
    (["critical-speed", "--plane", "diagonal"], "argument --plane: invalid choice"),
    ([], "the following arguments are required: command"),
])
def test_cli_refusals(capsys, argv, message):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_cli_writes_nothing_on_refusal(tmp_path, capsys):
    csv = tmp_path / "c.csv"
    code = main(["campbell", "--omega-max", "20", "--points", "1", "--csv", str(csv)])
    assert code == 2 and not csv.exists()
    code = main(["modes", "--vtu", str(tmp_path / "missing" / "m.vtu")])
    assert code == 2 and list(tmp_path.iterdir()) == []
