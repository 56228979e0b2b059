"""The residual method: low bending modes integrated, the high ones held quasi-static."""

from __future__ import annotations

import numpy as np
import pytest

from amm import PAPER_SATELLITE
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import simulate

SAT = PAPER_SATELLITE
SLEW = TorqueSlew(300.0, 15.0)


def test_keeping_every_mode_is_the_compiled_path_in_modal_coordinates():
    # cutoff above the highest mode: nothing is residualized, only the coordinates change
    # (M2-orthonormal modes); both at tight tolerance agree to round-off (measured 6e-12 m)
    for maneuver, model in ((SLEW, "foam"), (SpinUp(1.0, 20.0), "tlam")):
        a = simulate(SAT, maneuver, model, 30.0, modes=8, samples=401, rtol=1e-11, atol=1e-13)
        b = simulate(SAT, maneuver, model, 30.0, modes=8, samples=401, rtol=1e-11, atol=1e-13,
                     method="residual", residual_cutoff_rad_s=1e9)
        np.testing.assert_allclose(b.tip_deflection_m, a.tip_deflection_m, rtol=0, atol=1e-9)
        np.testing.assert_allclose(b.omega_rad_s, a.omega_rad_s, rtol=0, atol=1e-10)


def test_error_falls_with_the_cutoff_and_the_step_is_not_bound_by_n():
    # n = 20 (top mode ~830 rad/s). Measured against the DOP853 n = 20 reference at 1e-11:
    # cutoff 150 rad/s (5 modes kept) 1.2e-4 m, 300 (8 kept) 1.4e-5 m; each costs what its
    # kept modes cost, not what the 20th mode costs.
    reference = simulate(SAT, SLEW, "foam", 40.0, modes=20, samples=401, rtol=1e-11,
                         atol=1e-13, method="compiled")
    errors, steps = [], []
    for cutoff in (150.0, 300.0):
        t = simulate(SAT, SLEW, "foam", 40.0, modes=20, samples=401, method="residual",
                     residual_cutoff_rad_s=cutoff)
        errors.append(np.abs(t.tip_deflection_m - reference.tip_deflection_m).max())
        steps.append(t.steps)
    assert errors[1] < errors[0] / 5 and errors[0] < 3e-4
    assert max(steps) < reference.steps / 2


@pytest.mark.parametrize("model", ["foam", "tlam"])
def test_energy_and_momentum_conserved_after_the_slew(model):
    # τ = 0 after T: the residual model conserves T + U and ∂T/∂θ̇ to the level of the
    # neglected rate of the static part (measured 6e-13 relative at cutoff 300, n = 20)
    t = simulate(SAT, SLEW, model, 40.0, modes=20, method="residual",
                 residual_cutoff_rad_s=300.0, rtol=1e-10, atol=1e-12).summary()
    assert t["energy_drift_rel"] < 1e-10 and t["momentum_drift_rel"] < 1e-10


def test_observed_order_is_eight():
    # fixed steps on the kept modes (n = 6, cutoff 20 rad/s: 2 modes kept, ω <= 11.8 rad/s)
    spin = SpinUp(0.3, 20.0)
    options = dict(modes=6, method="residual", residual_cutoff_rad_s=20.0, samples=21)
    reference = simulate(SAT, spin, "foam", 20.0, rtol=1e-13, atol=1e-15, **options)
    steps = np.array([0.2, 0.14, 0.1])
    errors = [np.abs(simulate(SAT, spin, "foam", 20.0, fixed_step_s=h, **options)
                     .tip_deflection_m - reference.tip_deflection_m).max() for h in steps]
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert slope == pytest.approx(8.0, abs=0.5)


@pytest.mark.parametrize(("options", "message"), [
    (dict(full=True), r"method='residual' holds high bending modes"),
    (dict(residual_cutoff_rad_s=0.0), r"residual_cutoff_rad_s must be > 0"),
])
def test_bad_residual_inputs(options, message):
    with pytest.raises(ValueError, match=message):
        simulate(SAT, SLEW, "foam", 5.0, method="residual", **options)
