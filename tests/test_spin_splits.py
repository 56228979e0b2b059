"""A prescribed spin-up on the exponential integrator, simplified model: flown in pieces, each
split about the structure spinning at a rate of its own (amm.simulation._spin_plan;
docs/theory/exponential-integrator.md, "Spinning: splits about the spin rate")."""

from __future__ import annotations

import numpy as np
import pytest

import amm
from amm import exponential
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import SPIN_SPLITS_MAX, _prepare, simulate

SAT = amm.PAPER_SATELLITE
FAST = SpinUp(20.0, 20.0)


def _tip_error(reference, trajectory) -> float:
    return float(np.max(np.abs(trajectory.tip_deflection_m - reference.tip_deflection_m)))


def _plan(maneuver, model="foam", modes=5):
    prepared, _ = _prepare(SAT, maneuver, model, modes, "none", method="exponential")
    return prepared.split_plan


def test_the_ramp_is_cut_by_bands_of_the_squared_rate():
    plan = _plan(FAST)
    # θ̇² up to 400 rad²/s² against μ1 = 3.55 (the clamped beam's lowest bending mode, ω1 =
    # 1.88 rad/s): more bands than the cap, then the coast
    assert len(plan) == SPIN_SPLITS_MAX + 1
    starts = np.array([start for start, _ in plan])
    assert starts[0] == 0.0 and starts[-1] == FAST.duration_s and np.all(np.diff(starts) > 0)
    # each band spans an equal share of θ̇² (16 rad²/s² ... 25 here), and its split is about
    # the middle of it: Ω² of piece k is (k + ½)·400/16
    rates2 = np.array([split[12][0] for _, split in plan])
    np.testing.assert_allclose(rates2[:-1], (np.arange(16) + 0.5) * 25.0, rtol=1e-12)
    assert rates2[-1] == pytest.approx(400.0, rel=1e-12)
    band = FAST.rate(starts[1:-1]) ** 2
    np.testing.assert_allclose(band, 25.0 * np.arange(1, 16), rtol=1e-3)


def test_no_plan_without_a_prescribed_spin():
    assert _plan(TorqueSlew(300.0, 15.0)) is None
    assert _plan(SpinUp(0.0, 10.0)) is None
    prepared, _ = _prepare(SAT, FAST, "foam", 5, "dynamic", method="exponential")
    assert prepared.split_plan is None  # the full model: measured no gain (see the docs)


@pytest.mark.parametrize("modes,bound", [(5, 3e-9), (12, 3e-9)])
def test_fast_spin_up_agrees_with_dop853(modes, bound):
    # measured 5.2e-10 m (n = 5, 2 958 steps) and 6.0e-11 m (n = 12, 4 417 steps) at
    # rtol 1e-8; about the structure at rest the same run took 7 269 and ~15 000 steps
    reference = simulate(SAT, FAST, "foam", 25.0, modes=modes, samples=201, rtol=1e-11,
                         atol=1e-13, method="compiled")
    trajectory = simulate(SAT, FAST, "foam", 25.0, modes=modes, samples=201, rtol=1e-8,
                          atol=1e-10, method="exponential")
    assert trajectory.status == "ok"
    assert _tip_error(reference, trajectory) < bound


def test_the_coast_is_free_vibration_solved_exactly():
    # at the final rate N = 0 in the split about it: the coast costs a handful of steps
    # whatever its length (about the structure at rest, 60 s of coast took ~23 000 steps),
    # its samples are those of DOP853 at 1e-11, and the Jacobi integral is kept to round-off
    ramp = simulate(SAT, FAST, "foam", 20.0, modes=5, samples=21, rtol=1e-8, atol=1e-10,
                    method="exponential")
    whole = simulate(SAT, FAST, "foam", 80.0, modes=5, samples=301, rtol=1e-8, atol=1e-10,
                     method="exponential")
    assert whole.steps - ramp.steps <= 20
    reference = simulate(SAT, FAST, "foam", 80.0, modes=5, samples=301, rtol=1e-11,
                         atol=1e-13, method="compiled")
    # (measured 5.4e-10 m: the ramp's error, carried on)
    assert _tip_error(reference, whole) < 3e-9
    coast = whole.t_s > FAST.duration_s
    jacobi = whole.jacobi_j[coast]
    assert np.ptp(jacobi) <= 1e-10 * np.max(np.abs(whole.energy_j))


def test_past_the_divergence_speed_the_rest_split_is_kept():
    # TLAM at 3 rad/s: θ̇² up to 9 in three bands of μ1 = 3.55 rad²/s²; spinning at
    # Ω² = 4.5, 7.5 and 9 (past ω1² = μ1, TLAM's divergence speed) its structure has no
    # oscillating modes, so those pieces keep the split about rest; the run still diverges
    # as DOP853's does
    maneuver = SpinUp(3.0, 10.0)
    plan = _plan(maneuver, "tlam")
    rates2 = [float(split[12][0]) for _, split in plan]
    assert rates2[0] == pytest.approx(1.5) and rates2[1:] == [0.0, 0.0, 0.0]
    reference = simulate(SAT, maneuver, "tlam", 20.0, modes=5, samples=201, method="compiled",
                         rtol=1e-10, atol=1e-12)
    trajectory = simulate(SAT, maneuver, "tlam", 20.0, modes=5, samples=201,
                          method="exponential", rtol=1e-8, atol=1e-10)
    assert reference.status == trajectory.status == "diverged"
    assert trajectory.t_stop_s == pytest.approx(reference.t_stop_s, rel=2e-3)


def test_a_split_about_a_rate_needs_a_prescribed_hub():
    prepared, _ = _prepare(SAT, TorqueSlew(300.0, 15.0), "foam", 3, "none",
                           method="exponential")
    with pytest.raises(ValueError, match="prescribed hub"):
        exponential.rest_split(prepared.matrices, False, True, prepared.tip2,
                               spin_rate_rad_s=1.0)


def test_pieces_too_short_to_step_are_merged():
    # a run ending within the shortest tail after a cut flies that cut's piece as one
    from amm.runs import _segments

    pieces = _segments(FAST, 7.5, (7.353, 8.5, 9.3))
    assert pieces == [(0.0, 7.353), (7.353, 7.5)]
    pieces = _segments(FAST, 7.353 + 1e-12, (7.353,))
    assert pieces == [(0.0, 7.353 + 1e-12)]


def test_spin_splits_off_is_the_split_about_rest():
    # the baseline the pieces are measured against (flexsat bench maneuvers): the same run
    # about rest takes the steps it took before the pieces (10 601 at n = 5, rtol 1e-8)
    kwargs = dict(modes=5, samples=51, rtol=1e-8, atol=1e-10, method="exponential")
    pieces = simulate(SAT, FAST, "foam", 25.0, **kwargs)
    rest = simulate(SAT, FAST, "foam", 25.0, spin_splits=False, **kwargs)
    assert rest.steps > 3 * pieces.steps
    prepared, _ = _prepare(SAT, FAST, "foam", 5, "none", method="exponential",
                           spin_splits=False)
    assert prepared.split_plan is None
    with pytest.raises(ValueError, match="spin_splits must be True or False"):
        simulate(SAT, FAST, "foam", 1.0, spin_splits="no")


def test_spin_up_bench_rows():
    from compare.bench.spin_up import fly_spin_up, spin_up_markdown

    runs = fly_spin_up(modes_list=(3,), rtols=(1e-6,), repeat=1)
    assert [r.label for r in runs] == ["DOP853", "exponential, about rest",
                                       "exponential, in pieces"]
    assert all(r.tip_error_m < 1e-6 for r in runs)
    text = spin_up_markdown(runs)
    assert "| 3 | 1e-06 |" in text and text.count("\n| exponential, in pieces |") == 1


def test_fourth_order_in_pieces():
    # fixed steps through the ramp's pieces (each piece's last step shortened to its end):
    # measured errors 1.1e-6, 5.8e-8, 3.7e-9 m at h = 40, 20, 10 ms (orders 4.20, 3.99)
    # against 1.4e-3, 2.6e-5, 2.1e-7 m about rest (pre-asymptotic: 5.7, 7.0)
    maneuver = SpinUp(10.0, 10.0)
    reference = simulate(SAT, maneuver, "foam", 12.0, modes=5, samples=49, rtol=1e-12,
                         atol=1e-14, method="compiled")

    def errors(spin_splits):
        return np.array([_tip_error(reference, simulate(
            SAT, maneuver, "foam", 12.0, modes=5, samples=49, method="exponential",
            fixed_step_s=h, spin_splits=spin_splits)) for h in (0.04, 0.02, 0.01)])

    pieces = errors(True)
    orders = np.log2(pieces[:-1] / pieces[1:])
    assert np.all(orders > 3.5) and np.all(orders < 4.5), orders
    assert pieces[-1] < 0.1 * errors(False)[-1]
