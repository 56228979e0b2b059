"""Limits and failures of the CLI (issue 11, items 8–11 and 13): every size bounded, every
physical input scale-checked, usage errors (exit 2) told from numerical failures (exit 1),
Ctrl-C (130), and never a traceback."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import compare.cli.studies
from amm import PAPER_SATELLITE
from amm.maneuvers import SpinUp
from amm.simulation import simulate
from compare.cli import main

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


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "Traceback" not in out
    return code, out, err


@pytest.mark.parametrize(("argv", "message"), [
    (["frequencies", "--model", "foam", "--omega", "1e100"], "--omega 1e+100 rad/s gives gamma"),
    (["frequencies", "--method", "amm", "--model", "foam", "--modes", "400"],
     "--modes must be in [1, 200], got 400"),
    (["campbell", "--omega-max", "20", "--points", "11", "--count", "0"],
     "--count must be in [1, 100], got 0"),
    (["simulate", "slew", "--model", "foam", "--wf", "1e300"], "--wf 1e+300 rad/s gives gamma"),
    (["simulate", "slew", "--model", "foam", "--samples", "1000000000"],
     "--samples must be in [400, 1000000]"),
    (["campbell", "--omega-max", "20", "--points", "10000000"],
     "--points must be in [2, 100000]"),
    (["frequencies", "--model", "foam", "--count", "1000000000"],
     "--count must be in [1, 100]"),
    (["frequencies", "--model", "foam", "--elements", "90000"],
     "--elements must be in [1, 12000] (the verified mesh limit), got 90000"),
    (["frequencies", "--model", "foam", "--omega", "-inf"],
     "argument --omega: must be a finite number, got '-inf'"),
    (["campbell", "--omega-max", "20", "--points", "11", "--count", "30", "--elements", "10"],
     "count must be in [1, 20] on 10 elements, got"),  # 30 plus the tracking guard modes
])
def test_usage_errors_exit_2_naming_the_option(capsys, argv, message):
    code, _, err = _run(capsys, argv)
    assert code == 2, err
    assert message in err and err.count("\n") == 1


def test_negative_numbers_are_values_not_options(capsys):
    code, out, _ = _run(capsys, ["frequencies", "--model", "natural", "--omega", "-1e-3",
                                 "--count", "1", "--elements", "20"])
    assert code == 0 and "omega = -0.001 rad/s" in out


def test_a_mesh_beyond_the_limit_is_a_numerical_failure(capsys):
    code, _, err = _run(capsys, ["frequencies", "--model", "foam", "--omega", "1e6"])
    assert code == 1
    assert err.startswith("flexsat: numerical failure: the mesh needed for 1e-06 at omega = "
                          "1e+06 rad/s") and err.count("\n") == 1
    assert "--elements" not in err  # the user gave none


@pytest.mark.parametrize(("extra", "message"), [
    ("youngs_modulus_x = 1", "unknown key [beam] youngs_modulus_x"),
    ("tip_mass = 1e300", "tip_mass / (density area length)"),
])
def test_scene_scale_checks_name_the_inputs(tmp_path, capsys, extra, message):
    path = tmp_path / "s.toml"
    path.write_text(SCENE.format(extra=extra))
    code, _, err = _run(capsys, ["frequencies", "--model", "foam", "--scene", str(path)])
    assert code == 2 and message in err and str(path) in err


def test_a_huge_youngs_modulus_is_refused_not_a_traceback(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(SCENE.format(extra="").replace("6.9268e10", "1e200"))
    code, _, err = _run(capsys, ["frequencies", "--model", "foam", "--scene", str(path)])
    assert code == 2 and "youngs_modulus" in err


def test_a_non_utf8_scene_names_the_file(tmp_path, capsys):
    path = tmp_path / "latin1.toml"
    path.write_bytes(SCENE.format(extra="# caf\xe9").encode("latin-1"))
    code, _, err = _run(capsys, ["frequencies", "--model", "foam", "--scene", str(path)])
    assert code == 2 and str(path) in err and "UTF-8" in err


def test_simulate_refuses_an_out_of_plane_scene(tmp_path, capsys):
    path = tmp_path / "flap.toml"
    path.write_text(SCENE.format(extra="plane = 'out'"))
    csv = tmp_path / "t.csv"
    code, _, err = _run(capsys, ["simulate", "slew", "--model", "foam", "--scene", str(path),
                                 "--csv", str(csv)])
    assert code == 2 and "plane = 'out'" in err and str(path) in err
    assert not csv.exists()


def test_ctrl_c_exits_130_without_a_traceback(capsys, monkeypatch):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(compare.cli.studies, "_table2", interrupted)
    code, _, err = _run(capsys, ["table2"])
    assert code == 130 and err == "flexsat: interrupted\n"


@pytest.mark.parametrize(("error", "code"), [
    (RuntimeError("Factor is exactly singular"), 1),
    (ZeroDivisionError("float division by zero"), 1),
    (KeyError("oops"), 1),
])
def test_internal_failures_exit_1_in_one_line(capsys, monkeypatch, error, code):
    def broken(args):
        raise error

    monkeypatch.setattr(compare.cli.studies, "_table2", broken)
    got, _, err = _run(capsys, ["table2"])
    assert got == code and err.count("\n") == 1 and err.startswith("flexsat: ")


def test_a_value_error_inside_scipy_is_a_numerical_failure(capsys, monkeypatch):
    import numpy as np
    import scipy.linalg

    def overflowed(args):
        return str(scipy.linalg.eigh(np.array([[np.inf, 0.0], [0.0, 1.0]])))

    monkeypatch.setattr(compare.cli.studies, "_table2", overflowed)
    code, _, err = _run(capsys, ["table2"])
    assert code == 1 and err.startswith("flexsat: numerical failure: ") and "inf" in err


def test_energy_drift_is_measured_against_the_elastic_energy():
    run = simulate(PAPER_SATELLITE, SpinUp(1.0, 20.0), "foam", 40.0, samples=401)
    summary = run.summary()
    # a correct run: the Jacobi integral holds to round-off of the elastic energy
    assert summary["energy_drift_rel"] < 1e-9
    # a drift of 1e-6 of the peak elastic energy after the spin-up
    peak = float(abs(run.elastic_energy_j).max())
    after = run.t_s > run.maneuver.end_s
    drift = 1e-6 * peak * (run.t_s - run.t_s[after][0]) / run.t_s[-1] * after
    bad = dataclasses.replace(run, jacobi_j=run.jacobi_j + drift).summary()
    assert bad["energy_drift_rel"] == pytest.approx(1e-6 * (1 - run.t_s[after][0] / 40.0),
                                                    rel=1e-3)
    # the old figure, relative to the hub's ½JΩ², hides it below 1e-8
    assert bad["energy_drift_rel_total"] < 1e-8


BLADE = str(Path(__file__).resolve().parents[1] / "scenes" / "flapwise_blade.toml")


@pytest.mark.parametrize("argv", [
    ["frequencies", "--model", "foam", "--full", "--scene", BLADE],
    ["critical-speed", "--full", "--scene", BLADE],
    ["campbell", "--model", "foam", "--omega-max", "10", "--points", "3", "--full", "--scene",
     BLADE],
    ["simulate", "slew", "--model", "foam", "--full", "--scene", BLADE],
    ["sweep", BLADE, "--kind", "frequencies", "--param", "omega=1,2", "--full", "--out", "s"],
])
def test_full_on_a_scene_without_axial_stiffness_is_refused_up_front(argv, capsys, tmp_path,
                                                                     monkeypatch):
    # it was "cannot meet the tolerance" (exit 1) for the spectral commands and a plain
    # error for simulate: the request, not the numerics, lacks the axial stiffness
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "--full needs the beam's axial stiffness" in err and err.count("\n") == 1
    assert not (tmp_path / "s").exists()


def test_version_is_printed_on_stdout(capsys):
    from importlib import metadata

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"flexsat {metadata.version('flexsat')}\n"
