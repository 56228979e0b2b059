"""The free-hub full model flown in shifted coordinates (amm.shifted_hub): the change of
variables is exact and invertible, the samples come back in the model's coordinates, and it
takes the stiff axial force off the hub (docs/theory/exponential-integrator.md, "The shifted
hub")."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import amm
from amm import shifted_hub
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import _prepare, simulate

SAT = amm.PAPER_SATELLITE
SLEW = TorqueSlew(300.0, 15.0)


def _system(maneuver=SLEW, modes: int = 5, axial: str = "dynamic"):
    return _prepare(SAT, maneuver, "foam", modes, axial, method="exponential")


@functools.cache
def _reference(modes: int):
    # DOP853 at rtol 1e-11 in the model's own coordinates: nothing shifted
    return simulate(SAT, SLEW, "foam", 40.0, modes=modes, full=True, samples=401, rtol=1e-11,
                    atol=1e-13, method="compiled")


def _tip_error(reference, trajectory) -> float:
    return float(np.max(np.abs(trajectory.tip_deflection_m - reference.tip_deflection_m)))


def test_only_the_free_hub_full_model_is_shifted():
    assert shifted_hub.is_shifted(_system()[1])
    assert not shifted_hub.is_shifted(_system(SpinUp(1.0, 20.0))[1])
    assert not shifted_hub.is_shifted(_system(axial="none")[1])


def test_the_shift_is_inverted_exactly():
    # states of the size the slew reaches (q1 ~ 1e-6, q2 ~ 1, rates ~ 1) and 1e3× larger:
    # there the bilinear c = q1ᵀRq̃2 is no longer small, and the inverse must still be exact
    prepared, system = _system()
    rng = np.random.default_rng(7)
    for scale in (1.0, 1e3):
        y = rng.normal(size=(6, prepared.n_state))
        y[:, 2:12] *= 1e-6 * scale
        back = shifted_hub.to_model(shifted_hub.from_model(y, system), system)
        np.testing.assert_allclose(back, y, rtol=1e-13, atol=1e-15 * scale)
        again = shifted_hub.from_model(shifted_hub.to_model(y, system), system)
        np.testing.assert_allclose(again, y, rtol=1e-13, atol=1e-15 * scale)
    # at rest nothing moves; a single state keeps its shape
    rest = np.zeros(prepared.n_state)
    np.testing.assert_array_equal(shifted_hub.to_model(rest, system), rest)


@pytest.mark.parametrize("modes", [1, 5])
def test_fixed_steps_as_accurate_as_the_simplified_model(modes):
    # unshifted, the full model's tip error at a fixed step was 15–180× the simplified
    # model's (n = 5: 5.2e-9 against 2.1e-10 m at h = 5 ms; n = 1: 5.4e-9 against 3.0e-11),
    # whatever n: the stiff axial force reached the hub through −Rq2. Shifted, measured
    # n = 5: 3.8e-10 at 5 ms and 5.6e-9 at 10 ms (simplified 2.1e-10, 3.3e-9); n = 1:
    # 2.6e-10 and 2.2e-9. The bound is the simplified n = 5 error times 3.
    simplified = {0.005: 2.11e-10, 0.01: 3.34e-9}
    reference = _reference(modes)
    for h, bound in simplified.items():
        trajectory = simulate(SAT, SLEW, "foam", 40.0, modes=modes, full=True, samples=401,
                              method="exponential", fixed_step_s=h)
        assert _tip_error(reference, trajectory) < 3 * bound, h


def test_samples_are_in_the_models_coordinates():
    # the shift moves θ by up to 1.5e-7 rad and the tip by 1.7e-6 m on this slew; the samples
    # agree with DOP853 to 7e-11 rad, 5e-11 rad/s and 3e-11 m (rtol 1e-10), so a sample left
    # shifted would be seen 2 000× over
    reference = _reference(5)
    trajectory = simulate(SAT, SLEW, "foam", 40.0, full=True, samples=401, rtol=1e-10,
                          atol=1e-12, method="exponential")
    assert np.max(np.abs(trajectory.theta_rad - reference.theta_rad)) < 1e-9
    assert np.max(np.abs(trajectory.omega_rad_s - reference.omega_rad_s)) < 1e-9
    assert _tip_error(reference, trajectory) < 1e-9
    np.testing.assert_allclose(trajectory.q1, reference.q1, rtol=0, atol=1e-9)


_BEAM_MASS = SAT.density * SAT.area * SAT.length


@pytest.mark.parametrize("changes", [
    {"tip_mass": 2 * _BEAM_MASS, "tip_rotary_inertia": 0.5},   # c2 and Js carry the tip body
    {"hub_inertia": SAT.hub_inertia / 5},                      # a hub the beam moves more
    {"length": 3.0},                                           # stubby: stiff bending too
])
@pytest.mark.parametrize("model", ["foam", "tlam"])
def test_other_satellites_meet_the_tolerance(changes, model):
    # the shift's constants (R, c2 = M2⁻¹V2, Js) come from each satellite's own matrices;
    # measured at rtol 1e-8 on the 50 N·m slew, 0–30 s, against DOP853 at 1e-11: tip error
    # 0.00–0.02 rtol × L, hub angle 3e-11–2.6e-9 rad
    import dataclasses

    satellite = dataclasses.replace(SAT, **changes)
    slew = TorqueSlew(50.0, 15.0)
    reference = simulate(satellite, slew, model, 30.0, full=True, samples=301, rtol=1e-11,
                         atol=1e-13, method="compiled", max_steps=5_000_000)
    trajectory = simulate(satellite, slew, model, 30.0, full=True, samples=301, rtol=1e-8,
                          atol=1e-10, method="exponential")
    assert trajectory.status == reference.status == "ok"
    assert _tip_error(reference, trajectory) < 0.1 * 1e-8 * satellite.length
    assert np.max(np.abs(trajectory.theta_rad - reference.theta_rad)) < 1e-8
