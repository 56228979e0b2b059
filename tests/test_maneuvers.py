"""Time-domain maneuvers: invariants, closed forms, the compiled integrator against scipy."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from amm import PAPER_SATELLITE
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import DOP853_IMAGINARY_LIMIT, simulate, sweep

SAT = PAPER_SATELLITE
SLEW_300 = TorqueSlew(300.0, 15.0)


def rigid_inertia(sat) -> float:
    """J_h + J_b with J_b = 2ρA((r0 + L)³ − r0³)/3 for the two beams (kg·m²), closed form."""
    r0, length = sat.hub_radius, sat.length
    return sat.hub_inertia + 2 * sat.density * sat.area * ((r0 + length) ** 3 - r0**3) / 3


@pytest.mark.parametrize(("maneuver", "model", "t_end", "full"), [
    (SLEW_300, "foam", 40.0, False),
    (SpinUp(1.0, 20.0), "tlam", 40.0, False),
    (TorqueSlew(50.0, 15.0), "tlam", 30.0, False),
    (SLEW_300, "foam", 1.0, True),
])
def test_compiled_integrator_matches_solve_ivp(maneuver, model, t_end, full):
    # Same method, same tableau, same step control: the two differ by round-off only,
    # measured 2e-11 m over 40 s; 1e-9 m is 10× below the accuracy target of the maneuvers.
    a = simulate(SAT, maneuver, model, t_end, full=full, samples=401, method="compiled")
    b = simulate(SAT, maneuver, model, t_end, full=full, samples=401, method="scipy")
    assert a.status == b.status == "ok"
    assert abs(a.steps - b.steps) <= 2  # the same step sequence, not just the same answer
    np.testing.assert_allclose(a.tip_deflection_m, b.tip_deflection_m, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.omega_rad_s, b.omega_rad_s, rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.energy_j, b.energy_j, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("model", ["foam", "tlam"])
@pytest.mark.parametrize("full", [False, True])
def test_energy_and_momentum_conserved_after_the_slew(model, full):
    # τ = 0 for t > T: T + U and ∂T/∂θ̇ are invariants (θ cyclic). The drift must shrink as
    # the tolerance tightens; at rtol 1e-10 it is round-off level (< 1e-11 relative). In the
    # full model the steps are bound by the axial modes' stability, not by the tolerance
    # (measured: the same 37873 steps at rtol 1e-6 … 1e-10), so it sits at round-off for all.
    t_end = 25.0 if full else 40.0
    drifts = []
    for rtol in (1e-5, 1e-7, 1e-10):
        summary = simulate(SAT, SLEW_300, model, t_end, full=full, rtol=rtol,
                           atol=rtol * 1e-2, method="compiled").summary()
        drifts.append((summary["energy_drift_rel"], summary["momentum_drift_rel"]))
    energy, momentum = np.array(drifts).T
    assert energy[-1] < 1e-11 and momentum[-1] < 1e-11
    assert energy[0] > 0  # not vacuously constant
    if full:
        assert energy.max() < 1e-12 and momentum.max() < 1e-12
    else:
        assert energy[0] > 10 * energy[-1] and momentum[0] > 10 * momentum[-1]


@pytest.mark.parametrize("model", ["foam", "tlam"])
def test_jacobi_integral_conserved_at_constant_prescribed_rate(model):
    # after t_f the hub rate is held constant by the motor: T₂ + U − T₀ is the invariant
    summary = simulate(SAT, SpinUp(0.3, 20.0), model, 60.0).summary()
    assert summary["energy_drift_quantity"] == "jacobi_integral"
    assert summary["energy_drift_rel"] < 1e-9
    assert summary["momentum_drift_rel"] is None


def test_stiff_beam_reproduces_the_rigid_body_slew():
    # θ̇ = (τ0 T / 2πJ)(1 − cos 2πt/T), θ = (τ0 T / 2πJ)(t − (T/2π) sin 2πt/T) for a rigid
    # body. The elastic correction is a quasi-static deflection ∝ 1/EI: measured 2.5e-4 rad/s
    # at E×100 and 10× less per decade of E, which this checks (±5 %).
    deviations = []
    for factor in (1e2, 1e3):
        stiff = replace(SAT, youngs_modulus=SAT.youngs_modulus * factor)
        traj = simulate(stiff, SLEW_300, "foam", 20.0, samples=401)
        t, period = traj.t_s, SLEW_300.period_s
        c = SLEW_300.peak_torque_n_m * period / (2 * math.pi * rigid_inertia(stiff))
        rate = np.where(t <= period, c * (1 - np.cos(2 * np.pi * t / period)), 0.0)
        angle = np.where(t <= period, c * (t - period / (2 * np.pi)
                                           * np.sin(2 * np.pi * t / period)), c * period)
        deviations.append((np.abs(traj.omega_rad_s - rate).max(),
                           np.abs(traj.theta_rad - angle).max()))
    (rate_100, angle_100), (rate_1000, angle_1000) = deviations
    assert rate_100 < 1e-3 and angle_100 < 1e-3
    assert rate_100 / rate_1000 == pytest.approx(10.0, rel=0.05)
    assert angle_100 / angle_1000 == pytest.approx(10.0, rel=0.05)


def test_observed_order_is_eight():
    # fixed steps, two modes (ω₂ = 11.8 rad/s, so h ω₂ <= 2.4: inside the stability region),
    # against a 1e-13 adaptive reference; DOP853 is of order 8.
    spin = SpinUp(0.3, 20.0)
    reference = simulate(SAT, spin, "foam", 20.0, modes=2, rtol=1e-13, atol=1e-15, samples=21,
                         method="compiled")
    steps = np.array([0.2, 0.14, 0.1])
    errors = [np.abs(simulate(SAT, spin, "foam", 20.0, modes=2, fixed_step_s=h, samples=21,
                              method="compiled")
                     .tip_deflection_m - reference.tip_deflection_m).max() for h in steps]
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert slope == pytest.approx(8.0, abs=0.5)


def test_tlam_diverges_at_2_rad_s_and_foam_does_not():
    foam = simulate(SAT, SpinUp(2.0, 20.0), "foam", 60.0)
    tlam = simulate(SAT, SpinUp(2.0, 20.0), "tlam", 60.0)
    assert foam.status == "ok" and foam.summary()["peak_tip_deflection_m"] < 1.0
    summary = tlam.summary()
    assert summary["status"] == "diverged"
    # 2 rad/s is past the TLAM critical speed (1.883): it can only start after θ̇ crosses it
    crossing = float(np.interp(1.8833, tlam.omega_rad_s, tlam.t_s))
    assert crossing < summary["diverged_at_s"] < 60.0
    assert "exceeded" in summary["stop_reason"]
    assert np.all(np.isfinite(tlam.tip_deflection_m)) and np.all(np.isfinite(tlam.energy_j))
    assert abs(tlam.tip_deflection_m[-1]) > 100 * SAT.length  # the stop state is the last row


def test_foam_and_tlam_nearly_coincide_at_0_3_rad_s():
    # the models differ by Ω²D against K2: for mode 1 at 0.3 rad/s that is ~4 % in ω², and the
    # tip responses (measured) differ by 1.8 % of the peak; at 1 rad/s by 24 %.
    def gap(rate):
        foam = simulate(SAT, SpinUp(rate, 20.0), "foam", 60.0)
        tlam = simulate(SAT, SpinUp(rate, 20.0), "tlam", 60.0)
        return (np.abs(foam.tip_deflection_m - tlam.tip_deflection_m).max()
                / np.abs(foam.tip_deflection_m).max())

    slow, fast = gap(0.3), gap(1.0)
    assert slow < 0.03 < 0.15 < fast


def test_simplified_and_full_models_agree_to_the_measured_level():
    # Against the full model (axial modes integrated, tight tolerances), the simplified model
    # is off by 4.7e-5 m at the tip over the 300 N·m slew (peak 1.83 m): 2.6e-5 relative.
    # The quasi-static condensation is measured no closer (4.8e-5 m).
    full = simulate(SAT, SLEW_300, "foam", 40.0, full=True, rtol=1e-11, atol=1e-13, samples=401)
    simplified = simulate(SAT, SLEW_300, "foam", 40.0, samples=401)
    condensed = simulate(SAT, SLEW_300, "foam", 40.0, full=True, axial="quasi-static",
                         samples=401)
    gap = np.abs(simplified.tip_deflection_m - full.tip_deflection_m).max()
    gap_condensed = np.abs(condensed.tip_deflection_m - full.tip_deflection_m).max()
    assert 1e-6 < gap < 1e-4
    assert 1e-6 < gap_condensed < 1e-4
    assert full.tip_axial_m is not None and np.all(full.tip_axial_m <= 1e-3)


def test_dop853_imaginary_axis_limit():
    # recompute |R(iy)| <= 1 from scipy's tableau: the step cap relies on it
    from scipy.integrate._ivp import dop853_coefficients as c

    a, b = c.A[:12, :12], c.B

    def growth(y):
        z = 1j * y
        return abs(1 + z * b @ np.linalg.solve(np.eye(12) - z * a, np.ones(12)))

    assert growth(DOP853_IMAGINARY_LIMIT) <= 1.0 < growth(DOP853_IMAGINARY_LIMIT + 0.02)


def test_sweep_matches_single_runs():
    maneuvers = [TorqueSlew(tau, 15.0) for tau in (50.0, 150.0, 300.0)]
    batch = sweep(SAT, maneuvers, model="foam", t_end_s=30.0, samples=401)
    for maneuver, trajectory in zip(maneuvers, batch, strict=True):
        single = simulate(SAT, maneuver, "foam", 30.0, samples=401)
        np.testing.assert_array_equal(trajectory.tip_deflection_m, single.tip_deflection_m)


@pytest.mark.parametrize(("call", "message"), [
    (lambda: SpinUp(1.0, 0.0), r"duration_s must be >= 1e-09 s .*, got 0.0"),
    (lambda: SpinUp(math.nan, 20.0), r"final_rate_rad_s must be a finite real number"),
    (lambda: TorqueSlew(math.inf, 15.0), r"peak_torque_n_m must be a finite real number"),
    (lambda: TorqueSlew(300.0, -1.0), r"period_s must be >= 1e-09 s .*, got -1.0"),
    (lambda: simulate(SAT, SLEW_300, "foam", -5.0), r"t_end_s must be >= 1e-09 s .*, got -5.0"),
    (lambda: simulate(SAT, SLEW_300, "foam", math.nan), r"t_end_s must be a finite real"),
    (lambda: simulate(SAT, SLEW_300, "natural"), r"model must be one of \('foam', 'tlam'\)"),
    (lambda: simulate(SAT, SLEW_300, modes=0), r"modes must be an integer >= 1, got 0"),
    (lambda: simulate(SAT, SLEW_300, rtol=0.0), r"rtol must be in \(0, 1\)"),
    (lambda: simulate(SAT, SLEW_300, samples=1), r"samples must be an integer >= 2"),
    (lambda: simulate(SAT, SLEW_300, axial="frozen"), r"axial must be one of"),
    (lambda: simulate(SAT, SLEW_300, method="euler"), r"method must be one of"),
    (lambda: simulate(SAT, "slew"), r"maneuver must be a SpinUp or a TorqueSlew"),
    (lambda: simulate(replace(SAT, plane="out"), SLEW_300), r"in-plane bending only"),
    (lambda: simulate(SAT, SLEW_300, fixed_step_s=-1.0), r"fixed_step_s must be > 0"),
])
def test_bad_maneuver_inputs(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_many_modes_and_high_spin_stay_stable_and_converge():
    # hard cases: n = 20 puts bending modes up to ~830 rad/s into the explicit integrator
    # (steps capped at its stability limit); a spin-up to 20 rad/s is 10× the TLAM critical
    # speed. Measured tip differences against n = 20 on the 300 N·m slew: 1.2e-4 m (n = 5),
    # 6.4e-6 m (n = 10): the mode-count series converges.
    reference = simulate(SAT, SLEW_300, "foam", 40.0, modes=20, samples=401)
    assert reference.status == "ok" and reference.summary()["energy_drift_rel"] < 1e-12
    gaps = [np.abs(simulate(SAT, SLEW_300, "foam", 40.0, modes=n, samples=401)
                   .tip_deflection_m - reference.tip_deflection_m).max() for n in (5, 10)]
    assert gaps[1] < gaps[0] / 10 and gaps[0] < 1e-3
    fast = simulate(SAT, SpinUp(20.0, 20.0), "foam", 40.0, modes=10, samples=401)
    assert fast.status == "ok" and fast.summary()["peak_tip_deflection_m"] < SAT.length



@pytest.mark.parametrize("full", [False, True])
@pytest.mark.parametrize("model", ["foam", "tlam"])
def test_vectorized_invariants_equal_the_equations_energies(model, full):
    # the trajectory's per-sample T + U, ∂T/∂θ̇ and Jacobi integral against the energies of
    # EquationsOfMotion at random states (round-off agreement)
    from amm import modal_matrices
    from amm.equations import EquationsOfMotion
    from amm.trajectory import invariants

    rng = np.random.default_rng(7)
    matrices = modal_matrices(SAT, 4, axial=full)
    eom = EquationsOfMotion(matrices, model=model, full=full)
    samples, n = 6, 4
    rate = rng.normal(size=samples)
    q2, u2 = rng.normal(scale=0.3, size=(2, samples, n))
    q1, u1 = rng.normal(scale=1e-3, size=(2, samples, n)) if full else (None, None)
    energy, momentum, jacobi = invariants(matrices, 1.0 if model == "foam" else 0.0, rate, q1,
                                          u1, q2, u2)
    for i in range(samples):
        parts = [[0.0]] + ([q1[i]] if full else []) + [q2[i]]
        rates = [[rate[i]]] + ([u1[i]] if full else []) + [u2[i]]
        eta, eta_dot = np.concatenate(parts), np.concatenate(rates)
        assert energy[i] == pytest.approx(eom.energy(eta, eta_dot), rel=1e-12)
        assert momentum[i] == pytest.approx(eom.angular_momentum(eta, eta_dot), rel=1e-12)
        still = np.concatenate([[0.0], eta_dot[1:]])
        # Jacobi: T₂ + U − T₀, T₂ from the elastic rates alone, T₀ from the spin alone
        t2 = eom.kinetic_energy(eta, still)
        t0 = eom.kinetic_energy(eta, np.concatenate([[rate[i]], 0 * eta_dot[1:]]))
        assert jacobi[i] == pytest.approx(t2 + eom.potential_energy(eta) - t0, rel=1e-12)


def test_divergence_during_the_spin_up_has_a_local_growth_rate():
    # TLAM spun to 4 rad/s in 15 s diverges at ~10 s, before the spin-up ends: the rate of
    # the last tenfold growth lies between the linearized TLAM growth rates at the spins at
    # the start and at the end of that decade (measured 2.37 in [2.23, 2.73] 1/s)
    from amm import frequencies

    run = simulate(SAT, SpinUp(4.0, 15.0), "tlam", 60.0, modes=5)
    summary = run.summary()
    assert summary["status"] == "diverged" and run.t_s[-1] < 15.0
    assert summary["growth_rate_basis"].startswith("during the maneuver")
    tip = np.abs(run.tip_deflection_m)
    start = np.nonzero(tip >= 0.1 * tip[-1])[0][0]
    low, high = (frequencies(SAT, float(run.omega_rad_s[i]), "tlam").growth_rate_1_s[0]
                 for i in (start, -1))
    assert low < summary["growth_rate_1_s"] < high
