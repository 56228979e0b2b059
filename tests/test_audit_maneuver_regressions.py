"""Regressions found by the maneuver audit (experiments/audit_maneuvers.py): maneuver answers
whose printed accuracy was wrong. Each test failed before its fix; the truth is independent
of the answer's own estimate: the same maneuver on the full model with many more modes at
integrator rtol 1e-11 (named in each test)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from amm.maneuvers import TorqueSlew
from amm.simulation import simulate
from compare.scenes.beam_scene import amm_satellite, load_scene
from compare.selection.maneuvers import SAMPLES, select_maneuver
from compare.selection.records import SelectionError

HEAVY = Path(__file__).resolve().parents[1] / "scenes" / "heavy_tip_mass.toml"
SLEW = TorqueSlew(100.0, 15.0)  # the scene's own torque-slew analysis, 30 s


def _reference(scene, modes: int) -> np.ndarray:
    # the full model (the scene gives an axial stiffness), exponential integrator at rtol
    # 1e-11: its integrator error is ~1e-11 m, far below the modal errors measured here
    return simulate(amm_satellite(scene, "in", hub="free"), SLEW, "foam", 30.0, modes=modes,
                    full=True, method="exponential", rtol=1e-11, atol=1e-13, samples=SAMPLES,
                    max_steps=20_000_000).tip_deflection_m


def test_a_tip_mass_answer_estimates_the_error_its_modes_leave():
    # With a tip mass the clamped-free modes converge at the tip as n^-3 only, and the gap
    # to n' = 1.25 n is half the error: n = 14 printed 4.0e-5 m for a true 8.6e-5 m (0.47x),
    # one step from calling a tolerance met that is not (see the slow test below).
    # Truth: n = 60 (its own error against n = 80 is 6e-7 m, under 1 % of the one measured).
    scene = load_scene(HEAVY)
    answer = select_maneuver(scene, SLEW, "foam", 30.0, 1e-4, kind="torque-slew")
    true = float(np.max(np.abs(np.asarray(answer.value["tip_deflection_m"])
                               - _reference(scene, 60))))
    assert answer.met and true <= 1e-4
    assert 0.7 * true <= answer.total_error <= 2.0 * true


@pytest.mark.slow
def test_a_tip_mass_answer_is_not_called_met_beyond_its_tolerance():
    # At 1.7e-5 m the simplified n = 24 was called met (estimate 8.4e-6 m + axial field
    # 1.6e-6 m) while its tip is 1.81e-5 m from n = 80 (n = 80 itself is within ~4e-7 m of the
    # limit: n = 60 against 80 differs by 6.4e-7 m at the measured order 3), so its true
    # error is at least 1.77e-5 m. Now n = 24 is not enough: the ladder goes on to n = 32
    # (estimated 7.2e-6 m, 7.6e-6 m from n = 80), or, were that short, says so.
    scene = load_scene(HEAVY)
    tolerance = 1.7e-5
    reference = _reference(scene, 80)
    try:
        answer = select_maneuver(scene, SLEW, "foam", 30.0, tolerance, kind="torque-slew")
    except SelectionError as exc:
        assert "n = 40 modes leave the tip" in str(exc)
        return
    true = float(np.max(np.abs(np.asarray(answer.value["tip_deflection_m"]) - reference)))
    assert not answer.met or true + 4e-7 <= tolerance


@pytest.mark.slow
@pytest.mark.parametrize("tip", [{"tip_rotary_inertia": 10.0}, {"tip_offset": 0.5}])
def test_a_tip_rotary_inertia_answer_is_not_called_met_beyond_its_tolerance(tip):
    # A tip rotary inertia (10 kg·m² on heavy_tip_mass) puts a moment on the free end the
    # clamped-free modes cannot carry: the tip error falls as n^-1 and the gap to n' = 1.25 n
    # is a fifth of it. At 3e-3 m n = 8 was called met (estimate 1.3e-3 m) with its tip
    # 4.0e-3 m from n = 80. n = 80 itself: the gaps to it at n = 30 and 60 give C/n with
    # C = 0.025-0.026 m, so it is within 3.5e-4 m of the limit. The tip mass 0.5 m off the
    # end (a moment arm) converges the same way: n = 30, 40, 60 are 6.0e-4, 3.4e-4, 1.1e-4 m
    # from n = 80 (C = 0.026-0.029 m, n = 80 within 3.6e-4 m of the limit).
    import dataclasses

    scene = dataclasses.replace(load_scene(HEAVY), **tip)
    tolerance = 3e-3
    answer = select_maneuver(scene, SLEW, "foam", 30.0, tolerance, full=False,
                             kind="torque-slew")
    true = float(np.max(np.abs(np.asarray(answer.value["tip_deflection_m"])
                               - _reference(scene, 80))))
    assert answer.met and true + 3.6e-4 <= tolerance
    assert 0.7 * true <= answer.total_error <= 3.0 * (true + 3.6e-4)
