"""``flexsat modes``' shape estimate takes the check meshes the mesh selector already solved.

The selector's Richardson check of a full-model (or explicit) mesh solves the same request
on NE/2 and NE/4 (2·NE and 4·NE) that fem_beam.shape_errors checks the shapes on: those
solves are passed on instead of being made again. Shown two ways: the estimates equal the
ones made with fresh solves, and the shape estimate's own eigen-solves are counted.
"""

from __future__ import annotations

import pytest

import fem_beam.shape_errors as shape_errors
from compare.cli.app import main
from compare.scenes.beam_scene import PAPER_SCENE, fe_beam
from compare.selection.spectral import select_spectrum
from fem_beam import PAPER_BEAM, frequencies
from fem_beam.export import read_field_data_vtu
from fem_beam.shape_errors import mode_shapes


@pytest.fixture
def shape_solves(monkeypatch):
    """(elements, count, full) of every eigen-solve the shape estimate makes itself."""
    calls = []
    solve = shape_errors._solve

    def counted(beam, omega_rad_s, model, count, elements, full):
        calls.append((elements, count, full))
        return solve(beam, omega_rad_s, model, count, elements, full)

    monkeypatch.setattr(shape_errors, "_solve", counted)
    return calls


def _modes(capsys, tmp_path, *args) -> dict:
    path = tmp_path / "m.vtu"
    assert main(["modes", *args, "--vtu", str(path)]) == 0
    capsys.readouterr()
    return read_field_data_vtu(path)


@pytest.mark.parametrize("args, elements, full, checks", [
    # the default: the full model on NE = 104, which the selector checked on 52 and 26
    (["--omega", "1"], 104, True, (52, 26)),
    # an explicit coarse mesh of the simplified model (no axial effect at rest): 40 and 80
    (["--model", "tlam", "--omega", "0", "--elements", "20"], 20, False, (40, 80)),
    # an explicit full mesh not a multiple of 4: 14 and 28 on both sides
    (["--omega", "2", "--elements", "7", "--full"], 7, True, (14, 28)),
])
def test_the_check_meshes_the_selector_solved_are_not_solved_again(
        args, elements, full, checks, shape_solves, capsys, tmp_path):
    data = _modes(capsys, tmp_path, *args)
    # what is left is the one solve with a mode more, for the distance to the next mode (the
    # selector solves the answer's count only); before, both checks were solved here too
    assert shape_solves == [(min(elements, *checks), 6, full)]
    omega = float(args[args.index("--omega") + 1])
    model = args[args.index("--model") + 1] if "--model" in args else "foam"
    fresh = mode_shapes(PAPER_BEAM, omega, model, 5, elements, full=full)
    assert fresh.check_elements == checks
    # the same solves on the same meshes: the same estimates, digit for digit (a check's
    # vectors off by round-off would move a gap of 1e-7 of the mode by 1e-9 of itself)
    assert data.keys() == {f"shape_error_{name}" for name in fresh.estimates}
    for name, estimate in fresh.estimates.items():
        assert data[f"shape_error_{name}"] == pytest.approx(estimate.error, rel=1e-9, abs=0)


def test_meshes_that_are_not_the_estimates_checks_are_solved_fresh(shape_solves, capsys,
                                                                   tmp_path):
    # NE = 50: the selector checks ⌊NE/2⌋ = 25 and 12 (not nested), the shapes 100 and 200
    # (nested); nothing is forced, both are solved
    _modes(capsys, tmp_path, "--omega", "1", "--elements", "50", "--simplified")
    assert shape_solves == [(100, 5, False), (200, 5, False), (50, 6, False)]


def test_the_selectors_solves_give_the_fresh_estimate():
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [1.0], 5, 1e-6,
                             route="fe")
    assert answer.model.full and answer.model.size == 104
    assert {r.elements for r in answer.solves} >= {52, 26}
    beam = fe_beam(PAPER_SCENE, "in")
    reused = mode_shapes(beam, 1.0, "foam", 5, 104, full=True, result=answer.results[0],
                         solved=answer.solves)
    fresh = mode_shapes(beam, 1.0, "foam", 5, 104, full=True)
    for name, estimate in fresh.estimates.items():
        assert reused.estimates[name].error == pytest.approx(estimate.error, rel=1e-9, abs=0)
        assert reused.estimates[name].order == pytest.approx(estimate.order, rel=1e-9)


@pytest.mark.parametrize("other", [
    {"model": "tlam"}, {"omega_rad_s": 2.0}, {"count": 4}, {"full": False},
])
def test_a_solve_of_another_request_is_refused(other):
    """A check of another request would give a wrong estimate, not a slow one."""
    request = {"omega_rad_s": 1.0, "model": "foam", "count": 3, "full": True}
    given = frequencies(PAPER_BEAM, elements=20, **(request | other))
    with pytest.raises(ValueError, match="not of this request"):
        mode_shapes(PAPER_BEAM, elements=40, solved=(given,), **request)
