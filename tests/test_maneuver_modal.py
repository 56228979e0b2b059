"""The simplified model integrated in clamped-mode coordinates (VARIANT_MODAL, the default).

q2 = Φη with ΦᵀM2Φ = I: the same equations in other coordinates, and the integrator measures
its error on (θ, θ̇, q2, u2) in both, so the two take the same steps and agree to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest

from amm import PAPER_SATELLITE, kernels
from amm._codes import I_WIDTH
from amm.maneuvers import SpinUp, TorqueSlew
from amm.matrices import modal_matrices
from amm.simulation import simulate
from amm.systems import bending_modes, compiled_system

SAT = PAPER_SATELLITE
SLEW = TorqueSlew(300.0, 15.0)


def _derivative(system, y, t):
    out = np.zeros((1, y.size))
    work = np.zeros((kernels.WORK_ROWS, int(system[0][I_WIDTH])))
    kernels.rhs(t, y[None, :].copy(), 0, out, 0, *system, work)
    return out[0]


@pytest.mark.parametrize(("maneuver", "free"), [(SLEW, True), (SpinUp(1.0, 20.0), False)])
@pytest.mark.parametrize("foam", [1.0, 0.0])
def test_modal_right_hand_side_is_the_assumed_mode_one_in_other_coordinates(maneuver, free,
                                                                             foam):
    # f_modal(η, η̇) mapped by Φ equals f_assumed(Φη, Φη̇): two algebras (M2⁻¹ folded in
    # against M2-orthonormal modes), round-off agreement at random states
    n = 6
    m = modal_matrices(SAT, n)
    code = maneuver.kernel_code
    modal = compiled_system(m, kernels.VARIANT_MODAL, free, foam, code)
    assumed = compiled_system(m, kernels.VARIANT_SIMPLIFIED, free, foam, code)
    _, phi = bending_modes(m)
    hub = 2 if free else 0
    rng = np.random.default_rng(7)
    for t in (3.0, 12.0, 25.0):
        eta = rng.normal(scale=0.2, size=hub + 2 * n)
        y = eta.copy()
        y[hub:hub + n], y[hub + n:] = phi @ eta[hub:hub + n], phi @ eta[hub + n:]
        f_modal, f_assumed = _derivative(modal, eta, t), _derivative(assumed, y, t)
        mapped = f_modal.copy()
        mapped[hub:hub + n] = phi @ f_modal[hub:hub + n]
        mapped[hub + n:] = phi @ f_modal[hub + n:]
        scale = np.abs(f_assumed).max()
        np.testing.assert_allclose(mapped, f_assumed, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize(("maneuver", "model"), [(SLEW, "foam"), (SpinUp(1.0, 20.0), "tlam"),
                                                 (TorqueSlew(50.0, 15.0), "foam")])
@pytest.mark.parametrize("rtol", [1e-6, 1e-9])
def test_modal_and_assumed_coordinates_take_the_same_steps(maneuver, model, rtol):
    # the error is measured on the assumed-mode state in both, so the step sequences agree
    # and the results differ by round-off, not by the tolerance: the tip differences are
    # measured <= 2e-11 m, against a global error of ~1e-9 m at rtol 1e-8 (~1e-7 m at 1e-6).
    # Accepted steps agree to +-1; a step-size factor that differs in the last bits can flip
    # accept/reject decisions made at an error ratio of ~1, of which these runs have many
    # (measured: at most 5 of 1039 rejections differ)
    options = dict(t_end_s=40.0, samples=401, rtol=rtol, atol=rtol * 1e-2, method="compiled")
    a = simulate(SAT, maneuver, model, **options)
    b = simulate(SAT, maneuver, model, coordinates="assumed", **options)
    assert a.status == b.status == "ok"
    assert abs(a.steps - b.steps) <= 2
    assert abs(a.rejected - b.rejected) <= max(2, 0.01 * b.rejected)
    np.testing.assert_allclose(a.tip_deflection_m, b.tip_deflection_m, rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.omega_rad_s, b.omega_rad_s, rtol=0, atol=1e-11)
    np.testing.assert_allclose(a.q2, b.q2, rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.energy_j, b.energy_j, rtol=1e-10, atol=1e-12)


def test_the_assumed_mode_path_still_matches_solve_ivp():
    # the default moved to modal coordinates; the assumed-mode variant stays the one that
    # shares scipy's coordinates (same step sequence, round-off differences)
    a = simulate(SAT, SLEW, "foam", 40.0, samples=401, coordinates="assumed",
                 method="compiled")
    b = simulate(SAT, SLEW, "foam", 40.0, samples=401, method="scipy")
    assert abs(a.steps - b.steps) <= 2
    np.testing.assert_allclose(a.tip_deflection_m, b.tip_deflection_m, rtol=0, atol=1e-9)


# tests/test_maneuvers.py holds the default (modal) path to the invariants and the order of
# DOP853; these two keep the assumed-mode variant held to the same


def test_assumed_mode_energy_and_momentum_drift_shrink_with_the_tolerance():
    drifts = [simulate(SAT, SLEW, "tlam", 40.0, rtol=r, atol=r * 1e-2,
                       coordinates="assumed", method="compiled").summary()
              for r in (1e-6, 1e-10)]
    assert drifts[1]["energy_drift_rel"] < 1e-11 and drifts[1]["momentum_drift_rel"] < 1e-11
    assert drifts[0]["energy_drift_rel"] > 10 * drifts[1]["energy_drift_rel"]


def test_assumed_mode_fixed_step_order_is_eight():
    # fixed steps, n = 2 (inside the stability region): the error falls as h⁸
    spin = SpinUp(0.3, 20.0)
    options = dict(modes=2, samples=21, coordinates="assumed", method="compiled")
    reference = simulate(SAT, spin, "foam", 20.0, rtol=1e-13, atol=1e-15, **options)
    steps = np.array([0.2, 0.14, 0.1])
    errors = [np.abs(simulate(SAT, spin, "foam", 20.0, fixed_step_s=h, **options)
                     .tip_deflection_m - reference.tip_deflection_m).max() for h in steps]
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert slope == pytest.approx(8.0, abs=0.5)


def test_modal_divergence_is_detected_on_the_tip():
    # the bound is checked on Φᵀφ(L)·η = v(L): TLAM past its critical speed diverges
    run = simulate(SAT, SpinUp(2.0, 20.0), "tlam", 60.0, method="compiled")
    assert run.status == "diverged" and abs(run.tip_deflection_m[-1]) > 100 * SAT.length


def test_bad_coordinates_are_refused():
    with pytest.raises(ValueError, match="coordinates"):
        simulate(SAT, SLEW, "foam", 1.0, coordinates="physical")


@pytest.mark.parametrize("variant", [kernels.VARIANT_FULL, kernels.VARIANT_SIMPLIFIED,
                                     kernels.VARIANT_QUASI_STATIC])
def test_rhs_and_the_variant_entry_the_integrators_call_write_the_same_derivative(variant):
    # kernels.call_rhs(rhs_address(), ...) is kernels.rhs itself (the address numba's
    # first-class functions find for its entry point); the integrators call the variant's own
    # compiled entry (kernels.variant_entry), which rhs dispatches to: both write the
    # derivative a Python call of rhs writes, to the bit
    import numba as nb
    from numba.experimental.function_type import _get_jit_address

    assert kernels.rhs_address() == _get_jit_address(kernels.rhs, kernels.RHS_SIG)

    @nb.njit
    def through_address(address, t, ys, out, ints, reals, ops, vecs, work):
        kernels.call_rhs(address, t, ys, 0, out, 0, ints, reals, ops, vecs, work)

    @nb.njit
    def through_entry(t, ys, out, ints, reals, ops, vecs, work):
        entry = kernels.variant_entry(ints[0])
        kernels.call_rhs(entry, t, ys, 0, out, 0, ints, reals, ops, vecs, work)

    system = compiled_system(modal_matrices(SAT, 4), variant, True, 1.0, SLEW.kernel_code)
    n_state = 2 + (4 if variant == kernels.VARIANT_FULL else 2) * 4
    y = np.random.default_rng(3).normal(scale=0.1, size=n_state)
    work = np.zeros((kernels.WORK_ROWS, int(system[0][I_WIDTH])))
    expected = _derivative(system, y, 4.0)
    for call in (lambda out: through_address(kernels.rhs_address(), 4.0, y[None, :].copy(),
                                             out, *system, work),
                 lambda out: through_entry(4.0, y[None, :].copy(), out, *system, work)):
        out = np.zeros((1, y.size))
        call(out)
        assert np.array_equal(out[0], expected)
    assert np.any(expected != 0.0)
