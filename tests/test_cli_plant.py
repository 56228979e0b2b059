"""``flexsat linearize``: files, refusals (exit 2, nothing written), unstable plants written."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.io

from compare.cli import main
from compare.plant.files import read_npz


def test_linearize_writes_each_format(tmp_path, capsys):
    for suffix in ("npz", "mat", "json"):
        path = tmp_path / f"plant.{suffix}"
        assert main(["linearize", "--modes", "3", "--damping", "0.02",
                     "--outputs", "hub_angle,tip_deflection,root_moment",
                     "--out", str(path)]) == 0
        assert "stable" in capsys.readouterr().out
    npz = read_npz(tmp_path / "plant.npz")
    mat = scipy.io.loadmat(tmp_path / "plant.mat")
    doc = json.loads((tmp_path / "plant.json").read_text())
    for key in "ABCD":
        assert np.array_equal(npz[key], mat[key]) and np.array_equal(npz[key], doc[key])
    assert npz["output_units"] == ("rad", "m", "N*m")
    assert doc["damping"] == [0.02] * 3


def test_fe_plant_past_divergence_is_written_and_called_unstable(tmp_path, capsys):
    path = tmp_path / "p.json"
    assert main(["linearize", "--method", "fe", "--model", "tlam", "--omega", "2.5",
                 "--modes", "3", "--elements", "24", "--out", str(path)]) == 0
    out = capsys.readouterr().out
    assert "UNSTABLE: divergence (TLAM)" in out
    doc = json.loads(path.read_text())
    assert doc["stable"] is False and doc["growth_rate_1_s"] > 0


@pytest.mark.parametrize(("argv", "message"), [
    (["--outputs", "tip"], "unknown output 'tip'"),
    (["--damping", "-0.1"], "damping ratio must be in [0, 1), got -0.1"),
    (["--damping", "1"], "damping ratio must be in [0, 1), got 1.0"),
    (["--damping", "abc"], "--damping must be a number"),
    (["--elements", "10"], "--elements applies to --method fe only"),
    (["--outputs", "tip_axial"], "needs the full model"),
])
def test_linearize_refusals(tmp_path, capsys, argv, message):
    path = tmp_path / "p.npz"
    assert main(["linearize", *argv, "--out", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_linearize_refuses_an_extension_it_cannot_write(tmp_path, capsys):
    assert main(["linearize", "--out", str(tmp_path / "p.csv")]) == 2
    assert "--out must end in one of .npz, .mat, .json" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_plant_without_axial_stiffness_does_not_invent_its_effect(tmp_path, capsys):
    # a scene given as ρA and EI has no EA (its satellite carries a placeholder): the
    # simplified plant says the axial field is left out, unmeasured, rather than printing
    # what the placeholder would do (1.7e-2 here); with EA (Table I) the effect is a number
    scene = tmp_path / "s.toml"
    scene.write_text("[beam]\nlength = 10.0\nmass_per_length_kg_m = 0.19379\n"
                     "bending_stiffness_n_m2 = 556.0\nhub_radius = 1.0\n[hub]\ninertia = 500.0\n")
    out = tmp_path / "p.json"
    assert main(["linearize", "--scene", str(scene), "--omega", "1", "--out", str(out)]) == 0
    assert "axial field left out (the structure gives no axial stiffness)" in \
        capsys.readouterr().out
    assert json.loads(out.read_text())["axial_field_effect_rel"] is None
    paper = tmp_path / "paper.json"
    assert main(["linearize", "--omega", "1", "--out", str(paper)]) == 0
    assert "axial field left out: with it (--full) these modes move by up to" in \
        capsys.readouterr().out
    assert json.loads(paper.read_text())["axial_field_effect_rel"] > 1e-8
