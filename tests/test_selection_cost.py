"""What makes the selector cheaper per case changes none of its answers: the kept assemblies
are those a fresh assembly gives, bit for bit, and a selection with them warm answers exactly
as one from cold."""

from dataclasses import replace

import numpy as np

import amm
from compare.scenes.beam_scene import PAPER_SCENE, amm_satellite
from compare.selection import assembly
from compare.selection.spectral import select_spectrum

_FIELDS = ("V2", "M2", "K2", "D", "M2_spin", "V1", "M1", "K1", "R")


def test_kept_assembly_is_the_fresh_one_and_read_only():
    satellite = amm_satellite(PAPER_SCENE, "in", hub="prescribed")
    kept = assembly.modal_matrices(satellite, 6, True)
    fresh = amm.modal_matrices(satellite, 6, axial=True)
    for name in _FIELDS:
        assert np.array_equal(getattr(kept, name), getattr(fresh, name)), name
        assert not getattr(kept, name).flags.writeable, name
    assert kept.beam_inertia == fresh.beam_inertia
    # an equal satellite built anew finds the same entry; another size or flag does not
    again = amm_satellite(PAPER_SCENE, "in", hub="prescribed")
    assert assembly.modal_matrices(again, 6, True) is kept
    assert assembly.modal_matrices(satellite, 6, False) is not kept
    assert assembly.modal_matrices(satellite, 7, True).modes == 7
    # a changed structure is a new entry, not the old matrices
    longer = amm_satellite(replace(PAPER_SCENE, length=11.0), "in", hub="prescribed")
    assert assembly.modal_matrices(longer, 6, True).M2[0, 0] > kept.M2[0, 0]


def _answer_fields(answer):
    return (answer.model.route, answer.model.size, answer.model.full, answer.estimated_error,
            dict(answer.budget), answer.value["eigenvalues_rad2_s2"])


def test_selection_from_cold_and_warm_assemblies_is_the_same():
    assembly.forget_assemblies()
    cases = [("foam", [0.0, 2.0, 5.0], None), ("tlam", [1.5], False), ("foam", [3.0], True)]
    cold = [_answer_fields(select_spectrum(PAPER_SCENE, "in", "prescribed", model, speeds, 4,
                                           1e-6, full=full))
            for model, speeds, full in cases]
    assert assembly._assembled.cache_info().currsize > 0
    warm = [_answer_fields(select_spectrum(PAPER_SCENE, "in", "prescribed", model, speeds, 4,
                                           1e-6, full=full))
            for model, speeds, full in cases]
    assert warm == cold
    assert assembly._assembled.cache_info().hits > 0


def _maneuver(start_modes, flown=None, monkeypatch=None):
    from amm.maneuvers import TorqueSlew
    from compare.selection import maneuvers

    if monkeypatch is not None:
        fly = maneuvers._fly

        def counted(satellite, maneuver, model, t_end, n, full, *args, **kwargs):
            flown.append((n, full))
            return fly(satellite, maneuver, model, t_end, n, full, *args, **kwargs)

        monkeypatch.setattr(maneuvers, "_fly", counted)
    answer = maneuvers.select_maneuver(PAPER_SCENE, TorqueSlew(200.0, 15.0), "foam", 5.0,
                                       1e-6, full=False, kind="torque-slew",
                                       start_modes=start_modes)
    return (answer.model.size, answer.estimated_error, dict(answer.budget),
            answer.value["tip_deflection_m"])


def test_a_ladder_started_anywhere_answers_as_the_climb_from_the_bottom(monkeypatch):
    """Started above the answer it steps down until the rung below fails, started below it
    climbs: the same n, estimate and trajectory as from n = 2, and only fewer runs."""
    from compare.selection.maneuvers import _LADDER, richer_modes

    cold_runs: list = []
    cold = _maneuver(None, cold_runs, monkeypatch)
    n = cold[0]
    assert 2 < n < 24  # the case must have rungs on both sides
    below = _LADDER[_LADDER.index(n) - 1]
    for start in (n, n + 1, 24, below, 2):
        warm_runs: list = []
        assert _maneuver(start, warm_runs, monkeypatch) == cold, start
    # started at the answer: the axial check, the answer and the rung below with their checks
    at_answer: list = []
    _maneuver(n, at_answer, monkeypatch)
    expected = {(2, True), (2, False), (n, False), (richer_modes(n), False), (below, False),
                (richer_modes(below), False)}
    assert set(at_answer) == expected and len(at_answer) == len(expected) < len(cold_runs)


def test_a_started_ladder_whose_high_runs_fail_falls_back_to_the_climb(monkeypatch):
    """Started above the answer, a run the climb from n = 2 never needs may be refused (its
    step budget, on a longer case than the one before): the climb from the bottom answers."""
    from compare.selection import maneuvers

    cold = _maneuver(None)
    fly = maneuvers._fly

    def refusing(satellite, maneuver, model, t_end, n, *args, **kwargs):
        if n >= 16:
            raise ValueError("refused: would need more steps than max_steps")
        return fly(satellite, maneuver, model, t_end, n, *args, **kwargs)

    monkeypatch.setattr(maneuvers, "_fly", refusing)
    assert cold[0] + 4 < 16  # the answer and the rung above it are below the refused ones
    assert _maneuver(24) == cold


def test_a_bad_ladder_start_is_refused():
    import pytest

    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="start_modes must be an integer >= 1"):
            _maneuver(bad)


def test_a_task_of_maneuver_cases_answers_each_as_alone(monkeypatch):
    """``run_cases`` starts each ladder at the n of the case before: the same records as each
    case run alone from n = 2, with fewer runs flown."""
    from compare.selection import maneuvers
    from compare.sweeps.cases import run_case, run_cases
    from compare.sweeps.grid import Parameter
    from compare.sweeps.runner import SweepSpec, plan

    cases = plan(SweepSpec("torque", (Parameter("tau0", (150.0, 200.0, 250.0)),
                                      Parameter("t_end", (5.0,))), PAPER_SCENE))
    flown: list = []
    fly = maneuvers._fly

    def counted(*args, **kwargs):
        flown.append(args[4])
        return fly(*args, **kwargs)

    monkeypatch.setattr(maneuvers, "_fly", counted)
    alone = [run_case(case) for case in cases]
    alone_runs, flown[:] = len(flown), []
    together = run_cases(cases)
    assert len(flown) < alone_runs
    for a, b in zip(alone, together, strict=True):
        assert a["status"] == b["status"] == "ok"
        assert {**a, "wall_s": 0} == {**b, "wall_s": 0}
