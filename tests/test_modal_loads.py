"""The exponential integrator's loads written out in the rest modes (amm.exponential._lean_load
for the simplified model, amm.full_load for the full one) against the same N through the
DOP853 path's kernel, amm.kernels.rhs, and the modal transforms: the two differ by round-off
only (docs/theory/exponential-integrator.md, "The full model's load")."""

from __future__ import annotations

import dataclasses
import functools

import numba as nb
import numpy as np
import pytest

import amm
from amm import exponential, full_load, kernels, shifted_hub
from amm._codes import I_N, R_SCHUR0, WORK_ROWS
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import _prepare

SAT = amm.PAPER_SATELLITE
SLEW = TorqueSlew(300.0, 15.0)
_F, _MAT, _VEC, _IVEC = nb.float64, nb.float64[:, ::1], nb.float64[::1], nb.int64[::1]


@functools.cache
def _full_entry():
    @nb.njit(nb.void(_F, _MAT, _MAT, _IVEC, _VEC, _VEC, _MAT, _MAT, _F, _MAT))
    def entry(t, modal, loads, ints, reals, mu, coupling, cvecs, rate2, work):
        full_load.call_full_load(t, modal, 0, loads, 0, ints, reals, mu, coupling, cvecs,
                                 rate2, work)
    return entry


@functools.cache
def _simplified_entry():
    @nb.njit(nb.void(_F, _MAT, _MAT, _IVEC, _VEC, _VEC, _MAT, _VEC, _VEC, _F, _VEC))
    def entry(t, modal, loads, ints, reals, mu, spin, hub_row, hub_load, rate2, w):
        exponential._call_lean_load(t, modal, 0, loads, 0, ints, reals, mu, spin, hub_row,
                                    hub_load, rate2, w)
    return entry


def _modal_load(t, xi, prepared, system) -> np.ndarray:
    """N of the integrator at (ξ, ξ̇) = xi, through its own compiled load."""
    split = prepared.split
    mu = split[0]
    loads = np.zeros((1, mu.size))
    modal = np.ascontiguousarray(xi.reshape(1, -1))
    ints, reals = system[0], system[1]
    rate2 = float(split[12][0])
    if split[-2][0] == 1:
        _simplified_entry()(t, modal, loads, ints, reals, mu, split[6], split[7], split[8],
                            rate2, np.zeros(mu.size))
    else:
        coupling, cvecs = split[10:12]
        _full_entry()(t, modal, loads, ints, reals, mu, coupling, cvecs, rate2,
                      np.zeros((full_load.SCRATCH_ROWS, coupling.shape[1])))
    return loads[0]


def _kernel_load(t, xi, prepared, system) -> np.ndarray:
    """The same N the long way: x = Ψξ (mapped from the shifted coordinates to the model's
    with a free hub in the full model), ẍ from amm.kernels.rhs, the shifted accelerations
    (φ̈ = θ̈ − c̈/Js, q̃̈2 = q̈2 + c2 c̈/Js), then N = ΨᵀM0ẍ + μξ."""
    mu, psi, to_modal, positions, velocities = prepared.split[:5]
    m = mu.size
    shifted_state = np.zeros(prepared.n_state)
    shifted_state[positions] = psi @ xi[:m]
    shifted_state[velocities] = psi @ xi[m:]
    shifted = shifted_hub.is_shifted(system)
    state = shifted_hub.to_model(shifted_state, system) if shifted else shifted_state
    ints, reals, ops, vecs = system
    derivative = np.zeros((1, state.size))
    kernels.rhs(float(t), state.reshape(1, -1).copy(), 0, derivative, 0, ints, reals, ops,
                vecs, np.zeros((WORK_ROWS, int(ints[5]))))
    d = derivative[0]
    if shifted:
        n = int(ints[I_N])
        v0, q0, u0 = 2 + n, 2 + 2 * n, 2 + 3 * n
        r, c2, js = ops[7], vecs[0], float(reals[R_SCHUR0])
        q1, u1 = state[2:v0], state[v0:q0]
        q2s, u2s = shifted_state[q0:u0], shifted_state[u0:]
        # c̈ (1 − q1ᵀRc2/Js) = q̈1ᵀRq̃2 + 2u1ᵀRũ2 + q1ᵀRq̈2
        c_accel = ((d[v0:q0] @ r @ q2s + 2.0 * u1 @ r @ u2s + q1 @ r @ d[u0:])
                   / (1.0 - q1 @ r @ c2 / js))
        d = d.copy()
        d[1] -= c_accel / js
        d[u0:] += c2 * c_accel / js
    return to_modal @ d[velocities] + mu * xi[:m]


def _worst_difference(maneuver, model, modes, full, seed=1, spin_rate=0.0) -> float:
    prepared, system = _prepare(SAT, maneuver, model, modes, "dynamic" if full else "none",
                                method="exponential")
    if spin_rate:
        # the split about the structure spinning at Ω (a spin-up's pieces)
        split = exponential.rest_split(prepared.matrices, full, False, prepared.tip2,
                                       prepared.foam, spin_rate_rad_s=spin_rate)
        prepared = dataclasses.replace(prepared, split=split.as_tuple())
    mu = prepared.split[0]
    rng = np.random.default_rng(seed)
    worst = 0.0
    # states from far below to far beyond what a maneuver reaches (q2 ~ 1, q1 ~ 1e-6, rates
    # ~ 1): the shift's bilinear terms and the rank-two hub update are not small at 30
    for scale in (1e-6, 1e-3, 1.0, 30.0):
        for _ in range(6):
            xi = rng.normal(size=2 * mu.size) * scale
            t = float(rng.uniform(0.0, 25.0))
            lean = _modal_load(t, xi, prepared, system)
            reference = _kernel_load(t, xi, prepared, system)
            # normwise: the reference cancels μξ (up to ~1e8 on the axial modes) against
            # ΨᵀM0ẍ, so its own round-off scales with |μξ|
            scale_n = np.max(np.abs(reference)) + np.max(np.abs(mu * xi[:mu.size]))
            worst = max(worst, float(np.max(np.abs(lean - reference)) / scale_n))
    return worst


@pytest.mark.parametrize("maneuver", [SLEW, SpinUp(2.0, 20.0), SpinUp(20.0, 20.0)],
                         ids=["slew", "spin-up", "fast-spin-up"])
@pytest.mark.parametrize("model", ["foam", "tlam"])
@pytest.mark.parametrize("modes", [1, 5, 12])
def test_full_load_equals_the_kernel_path(maneuver, model, modes):
    # measured ≤ 3.2e-13 (free hub, shifted; n = 12) and ≤ 3e-15 (prescribed hub); a wrong
    # sign or a dropped term in any of the eleven terms reads ≥ 1e-9 at these states
    assert _worst_difference(maneuver, model, modes, full=True) < 1e-11


@pytest.mark.parametrize("maneuver", [SLEW, SpinUp(1.0, 15.0)], ids=["free", "prescribed"])
@pytest.mark.parametrize("model", ["foam", "tlam"])
def test_simplified_load_equals_the_kernel_path(maneuver, model):
    assert _worst_difference(maneuver, model, 6, full=False) < 1e-11


@pytest.mark.parametrize("full", [False, True], ids=["simplified", "full"])
@pytest.mark.parametrize("model,rate", [("foam", 1.0), ("foam", 15.0), ("tlam", 1.2)])
def test_loads_of_a_split_about_a_spin_rate(full, model, rate):
    # N = Ψᵀ(M0ẍ + K(Ω)x) in the modes of K(Ω) = K0 − Ω²(spin mass): the loads subtract
    # what the oscillators hold; a dropped Ω² term reads ≥ 1e-3 here
    assert _worst_difference(SpinUp(20.0, 20.0), model, 5, full, spin_rate=rate) < 1e-11


def test_full_load_on_other_satellites():
    # a tip body with rotary inertia, a light hub, a stubby beam: the matrices' structure
    # (M2 ≠ M2_spin, large V2 coupling) changes, the identity must not
    beam_mass = SAT.density * SAT.area * SAT.length
    for changes in ({"tip_mass": 2 * beam_mass, "tip_rotary_inertia": 0.5},
                    {"hub_inertia": SAT.hub_inertia / 5}, {"length": 3.0}):
        satellite = dataclasses.replace(SAT, **changes)
        prepared, system = _prepare(satellite, SLEW, "foam", 4, "dynamic",
                                    method="exponential")
        mu = prepared.split[0]
        rng = np.random.default_rng(3)
        for _ in range(5):
            xi = rng.normal(size=2 * mu.size)
            lean = _modal_load(1.0, xi, prepared, system)
            reference = _kernel_load(1.0, xi, prepared, system)
            scale = np.max(np.abs(reference)) + np.max(np.abs(mu * xi[:mu.size]))
            assert np.max(np.abs(lean - reference)) < 1e-11 * scale


def test_a_split_whose_axial_modes_mix_is_refused():
    prepared, _ = _prepare(SAT, SLEW, "foam", 3, "dynamic", method="exponential")
    psi = prepared.split[1].copy()
    # a hub–bending mode with an axial entry: the load's block formulas no longer apply
    psi[1, 0] = 1e-3
    with pytest.raises(ValueError, match="axial block"):
        full_load.full_load_arrays(prepared.matrices, psi, True, 1.0)


def test_a_split_without_a_modal_load_is_refused():
    split = exponential.modal_split(np.eye(2), np.diag([0.0, 4.0]), np.array([0, 2]),
                                    np.array([1, 3]), np.zeros(2))
    with pytest.raises(ValueError, match="rest modes"):
        split.as_tuple()
