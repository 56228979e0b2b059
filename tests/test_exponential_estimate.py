"""The full model's per-step error control on the exponential integrator (amm.exponential,
ModalSplit.per_step; docs/theory/exponential-integrator.md §Limits): less tip error for the
same steps than the estimate itself on the spin-up, the tip error within a stated factor of
rtol × 1 m, and no effect on a split without damped (axial) modes."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

import amm
from amm import exponential
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import simulate

SAT = amm.PAPER_SATELLITE
SLEW = TorqueSlew(300.0, 15.0)
SPIN_UP = SpinUp(2.0, 15.0)
T_END = 40.0


@functools.cache
def _reference_tip(maneuver=SLEW) -> np.ndarray:
    # DOP853 at rtol 1e-11 on the same model: independent of the exponential method
    return simulate(SAT, maneuver, "foam", T_END, full=True, samples=401, rtol=1e-11,
                    atol=1e-13, method="compiled").tip_deflection_m


def _fly(monkeypatch, rtol: float, per_step: bool | None = None, full: bool = True,
         maneuver=SLEW):
    """The slew with the split's per-step control forced on or off (None: as shipped)."""
    if per_step is not None:
        original = exponential.rest_split

        def rest_split(*args, **kwargs):
            return dataclasses.replace(original(*args, **kwargs), per_step=per_step)

        monkeypatch.setattr(exponential, "rest_split", rest_split)
    trajectory = simulate(SAT, maneuver, "foam", T_END, full=full, samples=401, rtol=rtol,
                          atol=rtol * 1e-2, method="exponential")
    monkeypatch.undo()
    assert trajectory.status == "ok"
    return trajectory


def _tip_error(trajectory, maneuver=SLEW) -> float:
    return float(np.max(np.abs(trajectory.tip_deflection_m - _reference_tip(maneuver))))


def test_only_the_full_model_is_controlled_per_step():
    matrices = amm.modal_matrices(SAT, 5)
    tip2 = np.ones(5)
    assert exponential.rest_split(matrices, True, True, tip2).per_step
    assert not exponential.rest_split(matrices, False, True, tip2).per_step


def test_less_tip_error_for_the_same_steps_than_the_estimate_itself(monkeypatch):
    # the two estimates are O(h⁴), the local error O(h⁵): held to rtol themselves they
    # over-read short steps most. On the prescribed-hub spin-up (the hub is not shifted
    # there) at rtol 1e-9: 6 552 steps and 7.6e-11 m per step, against 6 769 steps and
    # 1.35e-10 m with the estimate itself (ratios 0.97 and 0.56). On the slew, where the
    # shifted hub took the over-read away, the two lie on one curve (not asserted).
    old = _fly(monkeypatch, 1e-9, per_step=False, maneuver=SPIN_UP)
    new = _fly(monkeypatch, 1e-9, maneuver=SPIN_UP)
    assert new.steps < 1.1 * old.steps
    assert _tip_error(new, SPIN_UP) < 0.7 * _tip_error(old, SPIN_UP)


@pytest.mark.parametrize("rtol", [1e-8, 1e-9])
def test_tip_error_within_a_factor_of_rtol(monkeypatch, rtol):
    # measured 0.07 and 0.16 rtol × 1 m since the hub is shifted (before: 1.4 and 1.6; the
    # control it replaced: 3.0 and 2.8)
    assert _tip_error(_fly(monkeypatch, rtol)) < 0.5 * rtol * 1.0


def test_no_effect_without_damped_modes(monkeypatch):
    # the simplified model has no axial modes: its split forced per step flies the same
    # steps and samples as the shipped one (h_ref comes from the lowest damped mode)
    shipped = _fly(monkeypatch, 1e-8, full=False)
    forced = _fly(monkeypatch, 1e-8, per_step=True, full=False)
    assert forced.steps == shipped.steps
    np.testing.assert_array_equal(forced.tip_deflection_m, shipped.tip_deflection_m)
