"""``flexsat simulate``: JSON summary, trajectory CSV, response plot, refusals."""

from __future__ import annotations

import csv
import json
import re

import pytest

from compare.cli import main

SUMMARY_KEYS = {"status", "t_end_s", "diverged_at_s", "peak_tip_deflection_m",
                "residual_tip_amplitude_m", "peak_omega_rad_s", "final_omega_rad_s",
                "energy_drift_rel", "momentum_drift_rel", "steps", "wall_s"}


def test_torque_json_summary(capsys):
    assert main(["simulate", "torque", "--model", "foam", "--tau0", "50", "--t-end", "30",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert SUMMARY_KEYS <= set(out)
    assert out["status"] == "ok" and out["diverged_at_s"] is None and out["t_end_s"] == 30.0
    assert out["residual_tip_amplitude_m"] <= out["peak_tip_deflection_m"]


@pytest.mark.parametrize("extra,low,high", [
    # the default integrator against the selector's far tighter run: measured 3.4e-9 m
    ([], 1e-11, 1e-7),
    # the residual method holds modes above 150 rad/s quasi-static: measured 1.1e-4 m, the
    # error its own guide table gives for this cutoff
    (["--integrator", "residual", "--modes", "8"], 1e-5, 1e-3)])
def test_the_printed_runs_integrator_error_is_in_the_budget(capsys, extra, low, high):
    assert main(["simulate", "torque", "--model", "foam", "--json", *extra]) == 0
    out = json.loads(capsys.readouterr().out)
    share = out["error_budget"]["integrator"]
    assert low < share < high
    assert out["total_estimated_error"] == pytest.approx(
        sum(v for v in out["error_budget"].values() if v is not None), rel=1e-12)


def test_a_text_answer_that_misses_its_tolerance_says_why(capsys):
    # the simplified model is 5e-5 m from the full one on this slew, above the 1e-6 m default:
    # the text output names the largest part of the budget and what to change
    assert main(["simulate", "torque", "--model", "foam", "--t-end", "20",
                 "--simplified"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("NOT MET: total estimated error") and "axial_field" in last
    assert "drop --simplified" in last


def test_the_axial_field_is_built_when_it_matters(capsys):
    # the same slew without --simplified: the measured 5e-5 m exceeds the tolerance, so the
    # full model is flown and the answer meets 1e-6 m
    assert main(["simulate", "torque", "--model", "foam", "--t-end", "20"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert ", full model (" in lines[0]
    assert any(line.startswith("axial field included: it changes the tip by") for line in lines)
    assert ["met", "True"] in [line.split() for line in lines]


def test_an_unmeasurable_integrator_share_is_said(capsys):
    # 777 samples share 9 times with the selector's 1001: not enough for a maximum
    assert main(["simulate", "torque", "--model", "foam", "--samples", "777", "--t-end", "20",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["error_budget"]["integrator"] is None
    assert any("not measured" in w for w in out["warnings"])
    # the rest of the budget is within the tolerance, but an unmeasured part is not "met"
    assert out["total_estimated_error"] <= out["tolerance"] and out["met"] is False


def test_diverged_slew_reports_when_and_why(capsys):
    assert main(["simulate", "slew", "--model", "tlam", "--wf", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "diverged" and out["diverged_at_s"] == out["t_end_s"] < 60.0
    assert "tip deflection exceeded" in out["stop_reason"]


def test_csv_and_plot(tmp_path, capsys):
    path, png = tmp_path / "t.csv", tmp_path / "t.png"
    assert main(["simulate", "torque", "--model", "tlam", "--full", "--t-end", "5",
                 "--csv", str(path), "--plot", str(png)]) == 0
    rows = list(csv.DictReader(path.open()))
    assert list(rows[0]) == ["t_s", "theta_rad", "omega_rad_s", "tip_deflection_m",
                             "tip_axial_m", "energy_j", "momentum_kg_m2_s"]
    assert len(rows) >= 400 and float(rows[-1]["t_s"]) == 5.0
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert "nan" not in path.read_text().lower()


@pytest.mark.parametrize(("argv", "message"), [
    (["simulate", "slew", "--model", "foam", "--tf", "0"], "--tf must be >= 1e-09 s"),
    (["simulate", "slew", "--model", "foam", "--t-end", "-1"], "--t-end must be >= 1e-09 s"),
    (["simulate", "torque", "--model", "foam", "--tau0", "inf"],
     "argument --tau0: must be a finite number, got 'inf'"),
    (["simulate", "torque", "--model", "natural"], "argument --model: invalid choice"),
    (["simulate", "torque", "--model", "foam", "--modes", "0"],
     "--modes must be in [1, 200], got 0"),
    (["simulate", "spin", "--model", "foam"], "invalid choice: 'spin'"),
    (["simulate", "torque", "--model", "foam", "--samples", "50"],
     "--samples must be in [400, 1000000] (memory), got 50"),
])
def test_simulate_refusals(tmp_path, capsys, argv, message):
    csv_path = tmp_path / "x.csv"
    assert main(argv + ["--csv", str(csv_path)] if argv[1] in ("slew", "torque") else argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not csv_path.exists()


def test_bench_refuses_a_scene_for_maneuvers(tmp_path, capsys):
    assert main(["bench", "maneuvers", "--scene", str(tmp_path / "s.toml")]) == 2
    assert "paper's satellite only" in capsys.readouterr().err


def test_huge_run_is_refused_up_front_naming_t_end(capsys):
    # 1e6 s at the stability cap of the fifth mode (0.0445 s) is ~2.2e7 steps > 2e6
    assert main(["simulate", "torque", "--model", "foam", "--t-end", "1e6", "--json"]) == 2
    err = capsys.readouterr().err
    assert "--t-end" in err and "--max-steps" in err and err.count("\n") == 1


def test_t_end_near_the_float_range_is_refused_not_crashed(capsys):
    # 1e308 s over the full model's 0.157 s step limit overflows to inf steps: still refused
    # with the one-line message, not a numerical failure
    assert main(["simulate", "torque", "--model", "foam", "--full", "--t-end", "1e308",
                 "--json"]) == 2
    err = capsys.readouterr().err
    assert "--t-end" in err and "--max-steps" in err and err.count("\n") == 1


def test_run_that_uses_up_its_budget_exits_1_without_output(tmp_path, capsys):
    # n = 5: estimated >= 899 steps (stability cap), the error control needs ~2600: budget
    # 1000 (the modes are fixed: the selector's choice for 1e-6 m would be refused up front)
    path = tmp_path / "t.csv"
    assert main(["simulate", "torque", "--model", "foam", "--modes", "5", "--max-steps",
                 "1000", "--simplified", "--csv", str(path)]) == 1
    err = capsys.readouterr().err
    assert "step budget of 1000 steps exhausted" in err and err.count("\n") == 1
    # and what the whole run would take at that pace (measured ~2 700 steps to 40 s)
    pace = re.search(r"at that pace the run to t = 40 s takes about ([0-9.e+]+) steps", err)
    assert pace and 1500 < float(pace.group(1)) < 5000, err
    assert not path.exists()


def test_divergence_is_an_answer_with_its_growth_rate(capsys):
    # TLAM past its critical speed: exit 0, the summary says diverged and how fast; the
    # growth rate matches the linearized one at 2 rad/s (0.673 1/s) within 2 %
    from amm import PAPER_SATELLITE, frequencies

    assert main(["simulate", "slew", "--model", "tlam", "--wf", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"].startswith("diverged") and "not a numerical failure" in out["verdict"]
    linear = frequencies(PAPER_SATELLITE, 2.0, "tlam").growth_rate_1_s[0]
    assert out["growth_rate_1_s"] == pytest.approx(linear, rel=0.02)


def test_ctrl_c_exits_130(monkeypatch, capsys):
    # KeyboardInterrupt arrives between compiled chunks (of either integrator); the CLI ends
    # with 130, no traceback
    from amm import compiled, exponential

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(compiled, "integrate", interrupted)
    monkeypatch.setattr(exponential, "integrate", interrupted)
    assert main(["simulate", "torque", "--model", "foam", "--t-end", "5"]) == 130
    assert capsys.readouterr().err == "flexsat: interrupted\n"


def test_a_scene_without_hub_inertia_spins_up_but_refuses_a_torque_slew(capsys):
    # the spin-up prescribes the hub, whose inertia it never uses; it was refused with
    # "which --method amm needs" (simulate has no --method)
    scene = "scenes/stubby_fast_beam.toml"
    assert main(["simulate", "slew", "--model", "foam", "--scene", scene, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok" and out["met"]
    assert main(["simulate", "torque", "--model", "foam", "--scene", scene]) == 2
    err = capsys.readouterr().err
    assert "the torque slew turns a free hub, whose [hub] inertia the scene does not give" \
        in err and err.count("\n") == 1


def test_not_met_advice_for_the_axial_field_names_what_left_it_out():
    # --simplified left it out: drop it; --integrator residual (simplified only) left it out:
    # the advice must not name an option the user never gave
    from compare.cli.maneuvers import _not_met

    summary = {"error_budget": {"discretization": 1e-7, "axial_field": 4e-5},
               "total_estimated_error": 4.01e-5, "tolerance": 1e-6, "error_units": "m"}
    assert _not_met(summary).endswith("(the simplified model leaves out the axial field: "
                                      "drop --simplified)")
    residual = _not_met(summary, residual=True)
    assert "--simplified" not in residual and "--integrator auto" in residual


def test_a_selection_run_that_fails_is_not_called_a_tolerance_out_of_reach(monkeypatch,
                                                                          capsys):
    # a rung of the selection that stops before its end (here its budget, as a --t-end of
    # 2e5 s does after ~4 s) was printed as "cannot meet the tolerance"; it is an error of
    # the run, with the run's own reason
    from types import SimpleNamespace

    import compare.selection.maneuvers as selection

    def failed(*args, **kwargs):
        return SimpleNamespace(status="failed",
                               stop_reason="step budget of 5 steps exhausted at t = 1 s")

    monkeypatch.setattr(selection, "_fly", failed)
    assert main(["simulate", "torque", "--model", "foam", "--json"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("flexsat: error: torque-slew: the run with n = 2"), err
    assert "step budget of 5 steps exhausted" in err and "cannot meet" not in err
    assert err.count("\n") == 1
