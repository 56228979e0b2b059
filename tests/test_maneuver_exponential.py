"""The exponential integrator of the maneuvers (amm.exponential): φ-functions, order,
agreement with DOP853 and the invariants (its modal loads against the kernel path:
tests/test_modal_loads.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import amm
from amm import exponential
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import simulate

SAT = amm.PAPER_SATELLITE
SLEW = TorqueSlew(300.0, 15.0)


def _series(s: float, m: int, terms: int = 60) -> float:
    return math.fsum((-s * s) ** p / math.factorial(2 * p + m) for p in range(terms))


@pytest.mark.parametrize("s", [0.0, 1e-9, 0.3, 0.49999, 0.50001, 1.0, 2.5])
def test_oscillator_coefficients_are_the_series(s):
    # both branches (series below 0.5, closed form with the recursion above) against the
    # defining series summed exactly; cancellation in the recursion costs < 1e-12 relative
    c = exponential.oscillator_coefficients(s)
    for m in range(6):
        assert c[m] == pytest.approx(_series(s, m), rel=1e-12, abs=1e-15)


def _tip_error(reference, trajectory) -> float:
    return float(np.max(np.abs(trajectory.tip_deflection_m - reference.tip_deflection_m)))


def test_fourth_order_with_fixed_steps():
    reference = simulate(SAT, SLEW, "foam", 10.0, modes=5, samples=41, rtol=1e-12, atol=1e-14)
    errors = [_tip_error(reference, simulate(SAT, SLEW, "foam", 10.0, modes=5, samples=41,
                                             method="exponential", fixed_step_s=h))
              for h in (0.025, 0.0125, 0.00625)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # measured 3.84 and 3.98 (the samples fall inside steps: the third-order dense output is
    # not what limits it here); a second-order error anywhere would show as <= 2.5
    assert np.all(orders > 3.5) and np.all(orders < 4.5), orders


def test_step_not_bound_by_the_fastest_mode():
    # n = 40 reaches ~8500 rad/s: DOP853's stability caps its step at 5.6e-4 s, while here a
    # fixed 0.0125 s step (hω ≈ 100) is as accurate as for n = 5 (measured 6e-9 m at both)
    errors = {}
    for modes in (5, 40):
        reference = simulate(SAT, SLEW, "foam", 10.0, modes=modes, samples=41, rtol=1e-12,
                             atol=1e-14)
        trajectory = simulate(SAT, SLEW, "foam", 10.0, modes=modes, samples=41,
                              method="exponential", fixed_step_s=0.0125)
        errors[modes] = _tip_error(reference, trajectory)
    assert errors[40] < 3 * errors[5] + 1e-10 and errors[40] < 5e-8, errors


@pytest.mark.parametrize("full,modes,maneuver,t_end,rtol,bound", [
    (False, 5, SLEW, 40.0, 1e-8, 5e-8), (True, 5, SLEW, 40.0, 1e-9, 1e-8),
    (False, 40, SLEW, 40.0, 1e-8, 5e-8), (False, 5, SpinUp(1.0, 15.0), 30.0, 1e-8, 2e-8),
    (True, 5, SpinUp(1.0, 15.0), 30.0, 1e-8, 2e-9)])
def test_agrees_with_dop853(full, modes, maneuver, t_end, rtol, bound):
    # measured tip errors against DOP853 at 1e-11: slew 7.6e-9 (n = 5, rtol 1e-8), 2.8e-9
    # (full, rtol 1e-9; 3.0e-8 at 1e-8: the full model's error is ~3 rtol × 1 m), 1.2e-8
    # (n = 40); spin-up 3.9e-9 and 5.6e-10 (full). The bounds leave a factor 3.5–7.
    reference = simulate(SAT, maneuver, "foam", t_end, modes=modes, full=full, samples=301,
                         rtol=1e-11, atol=1e-13, method="compiled")
    trajectory = simulate(SAT, maneuver, "foam", t_end, modes=modes, full=full, samples=301,
                          method="exponential", rtol=rtol, atol=rtol * 1e-2)
    assert trajectory.status == "ok"
    assert _tip_error(reference, trajectory) < bound
    if full:
        # the axial coordinates are O(1e-5 m): held to 1e-10 m (measured 2.5e-11 m on the
        # slew: the amplitude of the free axial vibration, which the damping removes)
        assert np.max(np.abs(trajectory.q1 - reference.q1)) < 1e-10


def test_damped_coefficients_give_the_slow_manifold():
    # with the free oscillation dropped (ρ = 0) one step of ẍ = −ω²x + g(t) from any state
    # lands on the particular solution: g = g0 gives x = g0/ω², ẋ = 0; g = g1 t/h gives
    # x = g(h)/ω², ẋ = ġ/ω² (positions h²c2, h²c3; rates h c1, h c2 per unit load)
    omega, h = 800.0, 0.01
    s = omega * h
    c = exponential.oscillator_coefficients(s, 0.0)
    assert c[0] == 0.0 and c[1] == 0.0
    assert h * h * c[2] == pytest.approx(1.0 / omega**2, rel=1e-14)
    assert h * h * c[3] == pytest.approx(1.0 / omega**2, rel=1e-14)
    assert h * c[2] == pytest.approx(1.0 / (h * omega**2), rel=1e-14)
    exact = exponential.oscillator_coefficients(s)
    np.testing.assert_array_equal(exponential.oscillator_coefficients(s, 1.0), exact)
    # in between, the coefficients are the linear blend of the two
    half = exponential.oscillator_coefficients(s, 0.5)
    np.testing.assert_allclose(half, 0.5 * (exact + c), rtol=1e-13, atol=1e-18)


def test_angle_multiples_match_the_direct_functions():
    # the step's cos/sin/exp at ½, 1 and ¾ of it come from those of a quarter step by double-
    # and sum-angle formulas: against the direct functions over ωh up to 4e4 (41 modes at
    # n = 40 reach ~1e4), within a few ulps of the angle itself (ωθh rounds differently from
    # 3 × ωh/4: that rounding, ~1.8e-12 at 1.5e4, is the size of either's error)
    import numba as nb

    @nb.njit
    def harness(h, omega, damping, quarter, trig):
        exponential._angles(h, 0.25, omega, damping, quarter)
        exponential._multiples(quarter, trig)

    rng = np.random.default_rng(7)
    omega = np.ascontiguousarray(np.sort(rng.uniform(0.0, 4e4, 64)))
    damping = np.where(rng.uniform(size=64) < 0.5, 0.1, 0.0)
    quarter, trig = np.zeros((3, 64)), np.zeros((3, 3, 64))
    h = 1.0
    harness(h, omega, damping, quarter, trig)
    for row, theta in enumerate((0.5, 1.0, 0.75)):
        s = omega * theta * h
        ulps = 8.0 * np.spacing(np.maximum(s, 1.0))
        assert np.all(np.abs(trig[row, 0] - np.cos(s)) <= ulps)
        assert np.all(np.abs(trig[row, 1] - np.sin(s)) <= ulps)
        # exp(−a) carries a's rounding as a relative error a·ε
        decay = np.exp(-damping * s)
        assert np.all(np.abs(trig[row, 2] - decay)
                      <= 8.0 * np.finfo(float).eps * np.maximum(damping * s, 1.0) * decay)


def test_axial_damping_removes_the_aliasing(monkeypatch):
    # undamped, the full model's free axial vibration is aliased by steps with ω_a h > 1,
    # which neither error estimate sees (measured at rtol 1e-9: 8.1e-10 m against 1.3e-10 m
    # damped; 7.4e-7 against 2.8e-9 before the hub was shifted, amm.shifted_hub)
    reference = simulate(SAT, SLEW, "foam", 40.0, full=True, samples=401, rtol=1e-11,
                         atol=1e-13, method="compiled")
    errors = {}
    for ratio in (exponential.AXIAL_DAMPING_RATIO, 0.0):
        monkeypatch.setattr(exponential, "AXIAL_DAMPING_RATIO", ratio)
        trajectory = simulate(SAT, SLEW, "foam", 40.0, full=True, samples=401, rtol=1e-9,
                              atol=1e-11, method="exponential")
        errors[ratio] = _tip_error(reference, trajectory)
    damped, undamped = errors.values()
    assert damped < 4e-10
    assert undamped > 3 * damped


@pytest.mark.slow
def test_full_model_coast_against_a_fine_dop853(monkeypatch):
    # DOP853's own step on the full model is capped at 0.8 of its stability limit for the
    # top axial mode (hω = 4.8, accurate only because those modes carry little); with the cap
    # at 0.1 (8.3e-5 s, 485 000 steps) it is a reference for the axial–bending coupling that
    # the damping of the unresolved axial modes is about (measured 2.7e-9 m at rtol 1e-9)
    import amm.simulation as simulation

    monkeypatch.setattr(simulation, "STABILITY_FRACTION", 0.1)
    fine = simulate(SAT, SLEW, "foam", 40.0, full=True, samples=401, rtol=1e-11, atol=1e-13,
                    method="compiled", max_steps=10**7)
    trajectory = simulate(SAT, SLEW, "foam", 40.0, full=True, samples=401,
                          method="exponential", rtol=1e-9, atol=1e-11)
    assert _tip_error(fine, trajectory) < 1e-8


@pytest.mark.parametrize("full", [False, True])
def test_energy_and_momentum_kept_while_coasting(full):
    # τ = 0 after T: T + U and ∂T/∂θ̇ are invariants of the equations, and the oscillators of
    # the rest problem are propagated exactly, so the drift is far below the tolerance even at
    # rtol 1e-7 (measured at rtol 1e-7 … 1e-10: energy 1e-14–4e-12 simplified, 2e-15–3e-13
    # full, 4e-13–4e-11 before the hub was shifted; momentum 8e-13–3e-10 simplified,
    # 8e-14–2e-11 full, 8e-12–5e-10 before). A wrong hub or Coriolis term in N shows
    # as drift of order 1e-3.
    for rtol in (1e-7, 1e-10):
        summary = simulate(SAT, SLEW, "foam", 25.0, full=full, rtol=rtol, atol=rtol * 1e-2,
                           method="exponential").summary()
        assert summary["energy_drift_rel"] < 1e-9
        assert summary["momentum_drift_rel"] < 1e-8


def test_divergence_is_reported():
    # TLAM spun past its critical speed (~1.9 rad/s) diverges: stopped with the bound
    trajectory = simulate(SAT, SpinUp(4.0, 15.0), "tlam", 60.0, modes=5, method="exponential")
    assert trajectory.status == "diverged"
    assert "tip deflection exceeded" in trajectory.stop_reason


def test_quasi_static_axial_is_refused():
    with pytest.raises(ValueError, match="axial='dynamic'"):
        simulate(SAT, SLEW, "foam", 1.0, full=True, axial="quasi-static",
                 method="exponential")
