"""The CLI contract of the assumed-mode route."""

from __future__ import annotations

import json

import pytest

from compare.cli import main

ACCURACY = {"estimated_error", "error_units", "tolerance", "error_budget",
            "total_estimated_error", "met", "model_record"}
KEYS = {"method", "model", "plane", "omega_rad_s", "count", "elements", "modes", "hub", "full",
        "eigenvalues_rad2_s2", "frequencies_hz", "stable", "growth_rate_1_s", "instability",
        "flutter_frequency_hz", "error_bound_rel", "warnings", "provenance"} | ACCURACY


def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_amm_frequencies_json(capsys):
    out = run_json(capsys, ["frequencies", "--method", "amm", "--model", "foam", "--omega", "1",
                            "--json"])
    assert set(out) == KEYS
    # n is chosen for the default rtol 1e-6 (the paper's fixed n = 5 is ~1e-4 off at 1 rad/s)
    # the axial field moves these modes by 2.9e-6 > 1e-6, so the full model is built
    assert out["modes"] > 5 and out["hub"] == "prescribed" and out["full"] is True
    assert out["met"] and out["total_estimated_error"] <= 1e-6
    assert out["estimated_error"] <= 1e-6 / 2 and out["model_record"]["route"] == "amm"
    assert out["model_record"]["n"] == out["modes"] and not out["model_record"]["explicit"]
    assert out["elements"] is None and out["omega_rad_s"] == 1.0


def test_explicit_modes_win_and_are_estimated(capsys):
    out = run_json(capsys, ["frequencies", "--method", "amm", "--model", "foam", "--omega", "1",
                            "--modes", "5", "--json"])
    assert out["modes"] == 5 and out["model_record"]["explicit"]
    assert 1e-6 < out["estimated_error"] < 1e-3 and out["met"] is False


def test_amm_and_fe_agree_through_the_cli(capsys):
    fe = run_json(capsys, ["frequencies", "--model", "tlam", "--omega", "1", "--json"])
    am = run_json(capsys, ["frequencies", "--method", "amm", "--model", "tlam", "--omega", "1",
                           "--json"])
    # TLAM with exact cantilever modes is exact; FE's default mesh is converged to 1e-6
    assert am["frequencies_hz"] == pytest.approx(fe["frequencies_hz"], rel=1e-6)


def test_amm_free_hub_full(capsys):
    out = run_json(capsys, ["frequencies", "--method", "amm", "--model", "foam", "--omega", "1",
                            "--hub", "free", "--full", "--count", "6", "--json"])
    assert out["hub"] == "free" and out["full"] is True and out["count"] == 6


def test_amm_critical_speed(capsys):
    out = run_json(capsys, ["critical-speed", "--method", "amm", "--modes", "3", "--json"])
    fe = run_json(capsys, ["critical-speed", "--json"])
    assert out["critical_speed_rad_s"] == pytest.approx(fe["critical_speed_rad_s"], rel=1e-6)


@pytest.mark.parametrize(("argv", "message"), [
    (["frequencies", "--method", "amm", "--model", "foam", "--modes", "0"],
     "--modes must be in [1, 200], got 0"),
    (["frequencies", "--method", "amm", "--model", "foam", "--modes", "5", "--count", "9"],
     "count must be an integer between 1 and 5"),
    (["frequencies", "--model", "foam", "--modes", "3"], "--modes applies to --method amm only"),
    (["critical-speed", "--method", "amm", "--full"], "--full applies to --method fe only"),
    (["frequencies", "--method", "amm", "--model", "foam", "--elements", "9"],
     "--elements applies to --method fe only"),
    (["frequencies", "--method", "amm", "--model", "foam", "--hub", "loose"],
     "argument --hub: invalid choice"),
    (["critical-speed", "--method", "amm", "--model", "foam"],
     "computes the tlam critical speed only"),
])
def test_amm_cli_refusals(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_scene_without_hub_inertia_is_refused_for_a_free_hub(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text("[beam]\nlength = 10.0\narea = 7.3025e-5\nsecond_moment = 8.0265e-9\n"
                     "density = 2653.8\nyoungs_modulus = 6.9268e10\nhub_radius = 1.0\n")
    assert main(["frequencies", "--method", "amm", "--model", "foam", "--hub", "free",
                 "--scene", str(scene)]) == 2
    assert "[hub] inertia" in capsys.readouterr().err
    # a prescribed hub's inertia does not enter its equations: none is needed
    assert main(["frequencies", "--method", "amm", "--model", "foam", "--count", "1",
                 "--scene", str(scene)]) == 0
    capsys.readouterr()
    assert main(["frequencies", "--model", "foam", "--scene", str(scene), "--count", "1"]) == 0
