"""The CLI contract of the FE route: JSON keys, CSV, PNG, VTU."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from compare.cli import main
from fem_beam import PAPER_BEAM, campbell, frequencies

KEYS = {"method", "model", "plane", "hub", "omega_rad_s", "count", "elements",
        "eigenvalues_rad2_s2", "frequencies_hz", "stable", "growth_rate_1_s", "full",
        "instability", "flutter_frequency_hz", "warnings", "provenance",
        "estimated_error", "error_units", "tolerance", "error_budget", "total_estimated_error",
        "met", "model_record"}


def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_frequencies_json_contract(capsys):
    out = run_json(capsys, ["frequencies", "--method", "fe", "--model", "foam", "--omega", "1",
                            "--json"])
    assert set(out) == KEYS
    assert out["count"] == 5 and out["plane"] == "in" and out["method"] == "fe"
    # at 1 rad/s the axial field moves the paper's beam by 2.9e-6 > 1e-6: it is built
    assert out["full"] is True and out["model_record"]["dofs"][-1] == "axial stretch"
    direct = frequencies(PAPER_BEAM, 1.0, "foam", 5, elements=out["elements"], full=True)
    assert out["frequencies_hz"] == list(direct.frequencies_hz)
    assert out["growth_rate_1_s"] == [None] * 5
    assert out["estimated_error"] <= 1e-6 and out["model_record"]["NE"] == out["elements"]


def test_rtol_chooses_the_mesh(capsys):
    loose = run_json(capsys, ["frequencies", "--model", "foam", "--omega", "1", "--rtol", "1e-3",
                              "--json"])
    tight = run_json(capsys, ["frequencies", "--model", "foam", "--omega", "1", "--rtol", "1e-9",
                              "--json"])
    assert loose["elements"] < tight["elements"]
    assert loose["estimated_error"] <= 1e-3 / 2 and tight["estimated_error"] <= 1e-9 / 2
    assert tight["frequencies_hz"] == pytest.approx(loose["frequencies_hz"], rel=1e-3)


def test_frequencies_json_unstable(capsys):
    out = run_json(capsys, ["frequencies", "--model", "tlam", "--omega", "3", "--count", "2",
                            "--elements", "60", "--json"])
    assert out["stable"] == [False, True]
    assert out["frequencies_hz"][0] is None
    assert out["growth_rate_1_s"][0] == pytest.approx(math.sqrt(-out["eigenvalues_rad2_s2"][0]))


def test_frequencies_plane_override_and_scene(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text("[beam]\nlength = 10.0\narea = 7.3025e-5\nsecond_moment = 8.0265e-9\n"
                     "density = 2653.8\nyoungs_modulus = 6.9268e10\nhub_radius = 1.0\n"
                     "plane = 'in'\n")
    # the identity ω²_out = ω²_in + Ω² is the simplified model's
    inside = run_json(capsys, ["frequencies", "--model", "foam", "--omega", "2", "--scene",
                               str(scene), "--elements", "60", "--simplified", "--json"])
    outside = run_json(capsys, ["frequencies", "--model", "foam", "--omega", "2", "--scene",
                                str(scene), "--elements", "60", "--plane", "out",
                                "--simplified", "--json"])
    assert outside["plane"] == "out"
    np.testing.assert_allclose(np.array(outside["eigenvalues_rad2_s2"]) - 4.0,
                               inside["eigenvalues_rad2_s2"], rtol=1e-10)


def test_readable_table(capsys):
    assert main(["frequencies", "--model", "tlam", "--omega", "3", "--count", "2"]) == 0
    out = capsys.readouterr().out
    assert "UNSTABLE" in out and "growth rate" in out


def test_critical_speed_json(capsys):
    out = run_json(capsys, ["critical-speed", "--method", "fe", "--json"])
    assert out["critical_speed_rad_s"] == pytest.approx(1.8832, abs=1e-4)
    out = run_json(capsys, ["critical-speed", "--model", "foam", "--json"])
    assert out["critical_speed_rad_s"] is None


def test_campbell_csv_and_plot(tmp_path, capsys):
    csv_path, png = tmp_path / "c.csv", tmp_path / "c.png"
    assert main(["campbell", "--method", "fe", "--model", "tlam", "--omega-max", "20",
                 "--points", "41", "--elements", "60", "--simplified", "--csv", str(csv_path),
                 "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = list(csv.DictReader(csv_path.open()))
    assert len(rows) == 41
    sweep = campbell(PAPER_BEAM, "tlam", 20.0, 41, 5, elements=60)
    for row, values in zip(rows, sweep.eigenvalues_rad2_s2, strict=True):
        assert float(row["mode1_eigenvalue_rad2_s2"]) == pytest.approx(values[0], rel=1e-9)
        stable = values[0] >= 0
        assert (row["mode1_frequency_hz"] == "") == (not stable)
        assert (row["mode1_growth_rate_1_s"] == "") == stable
    assert "nan" not in csv_path.read_text().lower()


def test_modes_vtu(tmp_path, capsys):
    path = tmp_path / "m.vtu"
    assert main(["modes", "--method", "fe", "--omega", "1", "--vtu", str(path)]) == 0
    out = capsys.readouterr().out
    assert path.exists() and "wrote 5 foam full-model mode shapes" in out
    assert "axial field included: it changes the lowest 5 modes by 2.9e-06" in out
    # the shapes' frequencies with the estimate of the mesh they were written on
    assert main(["frequencies", "--model", "foam", "--omega", "1", "--json"]) == 0
    spectrum = json.loads(capsys.readouterr().out)
    # printed with the digits the tolerance needs (compare.output.digits)
    from compare.output.digits import significant_digits

    d = significant_digits(spectrum["tolerance"])
    assert ", ".join(f"{f:.{d}g} Hz" for f in spectrum["frequencies_hz"]) in out
    assert (f"estimated error {spectrum['estimated_error']:.1e} (relative" in out
            and f"NE = {spectrum['elements']}" in out)


def test_modes_vtu_of_an_explicit_coarse_mesh_says_how_far_off_it_is(tmp_path, capsys):
    path = tmp_path / "m.vtu"
    assert main(["modes", "--omega", "1", "--elements", "2", "--count", "3", "--vtu",
                 str(path)]) == 0
    out = capsys.readouterr().out
    assert path.exists() and "explicit model fe NE = 2" in out
    assert "estimated error 2.4e-01" in out and "NOT MET" in out


def test_modes_past_the_critical_speed_names_the_divergence(tmp_path, capsys):
    # the mode list formatted a divergent mode's frequency (None) and crashed with an
    # internal error after the VTU was already in place (found by the CLI fuzz test)
    path = tmp_path / "m.vtu"
    assert main(["modes", "--model", "tlam", "--omega", "2.5", "--elements", "8",
                 "--count", "3", "--vtu", str(path)]) == 0
    out = capsys.readouterr().out
    assert main(["frequencies", "--model", "tlam", "--omega", "2.5", "--elements", "8",
                 "--count", "3", "--json"]) == 0
    spectrum = json.loads(capsys.readouterr().out)
    growth = spectrum["growth_rate_1_s"][0]
    from compare.output.digits import significant_digits

    d = significant_digits(spectrum["tolerance"])  # the digits the tolerance needs
    assert path.exists() and f"divergence (growth rate {growth:.{d}g} 1/s), 1.8" in out


def test_not_met_advice_names_the_largest_part_of_the_budget(capsys):
    # one element misses by 7e-3 (discretization); the default mesh only by the axial field
    assert main(["frequencies", "--model", "foam", "--omega", "1", "--elements", "1",
                 "--count", "1"]) == 0
    coarse = capsys.readouterr().out.strip().splitlines()[-1]
    assert coarse.startswith("NOT MET") and "drop --elements" in coarse
    assert "axial" not in coarse
    assert main(["frequencies", "--model", "foam", "--omega", "1", "--simplified"]) == 0
    simplified = capsys.readouterr().out.strip().splitlines()[-1]
    assert simplified.startswith("NOT MET") and "leaves out the axial field" in simplified
    assert "drop --simplified" in simplified
