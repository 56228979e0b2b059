"""The free hub on the mesh route (compare.routes.fe_free_hub): the second route beside the
assumed modes, and the one that answers where they converge too slowly."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from compare.cli import main
from compare.scenes.beam_scene import PAPER_SCENE
from compare.selection.spectral import select_spectrum


def _sqrt(values) -> np.ndarray:
    return np.sqrt(np.abs(np.asarray(values, float)))


@pytest.mark.parametrize(("model", "omega"), [("foam", 1.0), ("foam", 6.0), ("tlam", 1.5)])
def test_the_two_routes_agree_on_the_free_hub_within_their_estimates(model, omega):
    fe = select_spectrum(PAPER_SCENE, "in", "free", model, [omega], 5, 1e-7, route="fe",
                         full=False)
    am = select_spectrum(PAPER_SCENE, "in", "free", model, [omega], 5, 1e-7, route="amm",
                         modes=30, full=False)
    assert fe.model.route == "fe" and "hub rotation (Routh-reduced)" in fe.model.dofs
    a = _sqrt(fe.value["eigenvalues_rad2_s2"][0])
    b = _sqrt(am.value["eigenvalues_rad2_s2"][0])
    # the hub row moves these modes from the clamped ones by 1e-2 ... 1e-1: a hub left out
    # would fail by far
    clamped = _sqrt(select_spectrum(PAPER_SCENE, "in", "prescribed", model, [omega], 5, 1e-7,
                                    route="fe", full=False).value["eigenvalues_rad2_s2"][0])
    assert np.max(np.abs(clamped - b) / b) > 1e-3
    assert np.all(np.abs(a - b) / b <= fe.estimated_error + am.estimated_error)


def test_a_heavy_tip_mass_the_assumed_modes_cannot_meet_is_answered_by_the_mesh(capsys):
    # tip mass twice the beam's, γ = 10: the assumed modes converge at order ~2.9 in n (n ≈
    # 160 for 1e-6), once "cannot meet"; the mesh answers, checked against 400 elements
    scene = replace(PAPER_SCENE, tip_mass=2 * PAPER_SCENE.beam_mass)
    answer = select_spectrum(scene, "in", "free", "foam", [5.36], 5, 1e-6, full=False)
    # (the simplified model asked for: its discretization meets the tolerance, the axial
    # field's 1.9e-5 is in the budget)
    assert answer.model.route == "fe" and answer.estimated_error <= 1e-6 / 2
    assert any(note.startswith("amm:") for note in answer.model.notes)
    fine = select_spectrum(scene, "in", "free", "foam", [5.36], 5, 1e-6, elements=400,
                           full=False)
    got, truth = (_sqrt(a.value["eigenvalues_rad2_s2"][0]) for a in (answer, fine))
    true_error = float(np.max(np.abs(got - truth) / truth))
    assert true_error <= 1e-6 / 2 and 0.1 <= answer.estimated_error / true_error <= 10


def test_the_cli_answers_a_free_hub_on_the_mesh_and_says_so(capsys):
    assert main(["frequencies", "--hub", "free", "--model", "foam", "--omega", "1",
                 "--simplified", "--count", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "fe" and out["hub"] == "free" and out["elements"] >= 16
    assert main(["frequencies", "--hub", "free", "--model", "foam", "--omega", "1",
                 "--simplified", "--count", "3"]) == 0
    assert "elements, hub free)" in capsys.readouterr().out.splitlines()[0]


def test_what_the_mesh_route_does_not_take_on_a_free_hub_is_said():
    # the full model on a free hub is the assumed modes' only; so are tabulated sections
    from compare.selection.records import SelectionError

    with pytest.raises(SelectionError, match="the free hub on the mesh route is the "
                                             "simplified model's only"):
        select_spectrum(PAPER_SCENE, "in", "free", "foam", [1.0], 3, 1e-6, route="fe",
                        full=True)


def test_a_free_hub_without_its_inertia_is_bad_input_on_either_route(tmp_path, capsys):
    # it read "cannot meet the tolerance" (exit 1) on the mesh route
    scene = tmp_path / "s.toml"
    scene.write_text("[beam]\nlength = 10.0\narea = 7.3025e-5\nsecond_moment = 8.0265e-9\n"
                     "density = 2653.8\nyoungs_modulus = 6.9268e10\nhub_radius = 1.0\n")
    for method in ("fe", "amm"):
        assert main(["frequencies", "--scene", str(scene), "--hub", "free", "--model", "foam",
                     "--omega", "1", "--method", method]) == 2
        assert "no [hub] inertia, which a free hub needs" in capsys.readouterr().err
