"""Exponential Runge–Kutta integrator of the maneuvers: the linear elastic part solved exactly.

The equations of motion ``M(x) ẍ = f(t, x, ẋ)`` (generalized coordinates ``x`` = θ for a free
hub, then ``q1`` in the full model, then ``q2``) are split about the structure at rest,

    ẍ + M0⁻¹K0 x = N(t, x, ẋ),      N = ẍ(t, x, ẋ) + M0⁻¹K0 x,

with ``M0 = M(0)`` and ``K0`` the elastic stiffness. In the modes of the rest problem
(``K0ψ = μM0ψ``, ``ΨᵀM0Ψ = I``; for a free hub the rigid mode has μ = 0) the left-hand side is
a set of independent oscillators, which the method integrates exactly, and ``N`` — the spin,
Coriolis and foreshortening terms and the change of the hub inertia — is smooth and varies on
the time scale of the hub motion, not of the stiffest mode. So the step is set by the accuracy
of ``N``, not by the stability of the highest bending or axial mode: this is what makes many
modes and the full model affordable (docs/theory/exponential-integrator.md).

The scheme is Hochbruck & Ostermann's five-stage explicit exponential Runge–Kutta method of
stiff order four (SIAM J. Numer. Anal. 43, 2005; Acta Numerica 19, 2010, §2.3), with the
φ-functions of a 2 × 2 oscillator block in closed form. The step is controlled with the
difference between the fourth-order result and the three-node exponential quadrature that
uses ``N`` at the new point (evaluated anyway: it is the next step's first stage), an
estimate of order h⁴ measured in the physical coordinates with the same norm as the DOP853
path. Samples between steps come from the same quadrature with the φ-functions of the
partial step (third order), which reproduces the step's result at its end.

``N`` is evaluated in the rest modes directly, from the rest-mode images of the model's
matrices computed once per run: :func:`_lean_load` for the simplified model and
:mod:`amm.full_load` for the full one (the same N as :func:`amm.kernels.rhs`, the DOP853
path's right-hand side, would give through Ψ and ΨᵀM0, at a fraction of the arithmetic). The
full model with a free hub is flown in the shifted coordinates of :mod:`amm.shifted_hub`,
where the stiff axial force no longer reaches the hub through the deflection-dependent mass
coupling; there :func:`integrate`'s states (``y0``, the samples, the final state) are shifted
ones, which :func:`amm.shifted_hub.to_model` maps back.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numba as nb
import numpy as np
import scipy.linalg

from ._codes import I_FREE, I_PROFILE, R_P0, R_P1
from ._lean_ops import block, blocks
from .full_load import (
    FULL_LOAD_TYPES,
    SCRATCH_ROWS,
    blocks_first,
    call_full_load,
    full_load_arrays,
)
from .kernels import SYSTEM_TYPES, by_symbol, hub_motion, jit

__all__ = ["ModalSplit", "modal_split", "rest_split", "integrate", "workspace",
           "oscillator_coefficients"]

STATUS_OK, STATUS_BOUND, STATUS_NONFINITE, STATUS_STEP, STATUS_CHUNK = 0, 1, 2, 3, 4

_F, _I, _VEC, _MAT = nb.float64, nb.int64, nb.float64[::1], nb.float64[:, ::1]
_IVEC = nb.int64[::1]
SPLIT_TYPES = (_VEC, _MAT, _MAT, _IVEC, _IVEC, _VEC, _MAT, _VEC, _VEC, _VEC, *FULL_LOAD_TYPES,
               _VEC, _IVEC, _IVEC, _VEC)
WORKSPACE_TYPES = (_VEC, nb.int64[:, ::1])
_INTEGRATE_SIG = nb.types.Tuple((_I, _I, _F, _I, _I, _I, _F, nb.boolean))(
    _VEC, _F, _F, _VEC, _F, _F, _I, _VEC, _I, _F, nb.types.Tuple(SYSTEM_TYPES),
    nb.types.Tuple(SPLIT_TYPES), _F, _F, _F, nb.boolean, _I, _MAT, _VEC,
    nb.types.Tuple(WORKSPACE_TYPES))
_SERIES_BELOW = 0.5


def _lean(signature):
    """Compiled helper of the integrator: no CPython wrapper, no reference counting (none of
    them allocates or keeps an array; counting the array arguments of each call cost ~190 ns
    per load of the full model, measured 450 → 260 ns), float division as numpy's."""
    return jit(signature, refcounts=False, wrapper=False, ssa=False)


DAMP_ABOVE = 1.0
"""A damped mode's free oscillation is damped only in steps with ωh ≥ 1, where the step does not
resolve it; below, it is integrated exactly."""
AXIAL_STEP_LIMIT = 40.0 * np.pi
"""The full model's steps are at most ω_a h = 40π (twenty periods of the lowest axial mode,
157 ms on the paper's beam), so that a run's step count is bounded up front and a run far
beyond the step budget is refused before it starts. Accuracy does not need it: beyond ω_a h ≈ 30
the damping factor exp(−ζω_a h) slaves the axial field to the slow manifold of the step's
quadrature, whose tip error floor is 4.5e-10 m on the τ0 = 300 N·m slew (h → 0, all steps
slaved) since the hub is shifted (1.2e-8 m before, when the limit was 10π). Measured cost: none
on that slew; on the 50 N·m slew at rtol 1e-5, 299 steps against 185 without a limit."""
AXIAL_DAMPING_RATIO = 0.1
"""Damping ratio ζ of the full model's axial modes in the steps that do not resolve them
(docs/theory/exponential-integrator.md). Their free vibration, set off by a kink of the load
(amplitude ~2.5e-11 m in the τ0 = 300 N·m slew), reaches the bending through the Coriolis
coupling at ω_a, and with ω_a h > 1 the step's quadrature aliases it; neither error estimate
sees that. Measured on the τ0 = 300 N·m and 50 N·m slews and the 2 rad/s spin-up, 0–40 s, at
13 tolerances from 1e-6 to 1e-10 (tip error against DOP853 at rtol 1e-11, divided by rtol):
undamped 0.1–744, ζ = 0.01: 0.1–4.2 (both without :data:`AXIAL_STEP_LIMIT`), ζ = 0.1 with it:
0.0–6.1 (the estimate held to the tolerance; with :attr:`ModalSplit.per_step`, at 9 tolerances
from 1e-6 to 1e-10: 0.0–5.5)."""
PER_STEP_REFERENCE = 2.5 * np.pi
"""ω_a h_ref of the full model's error control (:attr:`ModalSplit.per_step`): the quantity held
to the tolerance is the estimate times h/h_ref, h_ref = this / ω_a (9.8 ms on the paper's beam).
Both estimates are O(h⁴), the local error of the accepted result O(h⁵); before the hub was
shifted (:mod:`amm.shifted_hub`) they read 7–11× too much at h < 8 ms, 1.3–1.9× above 16 ms,
and this control took 1.2–1.35× fewer steps at equal tip error. Measured since: on the
prescribed-hub spin-up (not shifted) it still reaches 1.3–1.5× less tip error for the same
steps; on the shifted slews the two controls lie on one work-precision curve
(docs/theory/exponential-integrator.md §The shifted hub)."""
PER_STEP_FLOOR = 0.1
"""h/h_ref is taken no lower than this: the scaled estimate is never looser than the over-read
measured at short steps (~10×). Without it a step collapsing at a singularity of the model
(a 2e4 N·m slew, the tip at 18 m) was accepted through it, h/h_ref → 0 loosening the estimate
without bound, and the run reported as diverged; on the slews and spin-ups measured it changes
no step down to rtol 3e-10 (at 1e-10: 12 425 steps on the slew instead of 12 421)."""
_FACTORIAL = np.array([1.0, 1.0, 2.0, 6.0, 24.0, 120.0])
_SERIES_TERMS = 8
# c_m = (1/m!) Σ_p Π_{i<=p} x/((2i + m − 1)(2i + m)): the ratio of term p to term p − 1
_SERIES_RATIO = np.array([[1.0 / ((2 * p + m - 1) * (2 * p + m)) for p in range(1, 9)]
                          for m in range(6)])


@dataclass(frozen=True, eq=False)
class ModalSplit:
    """The rest problem's modes, in the layout the compiled integrator reads.

    Attributes
    ----------
    mu : ndarray
        μ = ω² (rad²/s²) of the modes of ``K0ψ = μM0ψ``, ascending; 0 for the rigid mode.
    psi : ndarray
        Ψ, physical coordinates from modal ones (columns: M0-orthonormal modes).
    to_modal : ndarray
        ΨᵀM0, modal coordinates from physical ones.
    positions, velocities : ndarray of int64
        Where each generalized coordinate and its rate sit in the physical state vector.
    tip : ndarray
        Tip deflection per unit modal coordinate (m).
    spin : ndarray
        Simplified model only: Ψ_qᵀ(M2_spin − D)Ψ_q, the spin mass in modal coordinates.
    hub_row : ndarray
        Simplified model, free hub: θ per unit modal coordinate (Ψ's hub row).
    hub_load : ndarray
        Simplified model, prescribed hub: Ψ_qᵀV2ᵀ, the modal load per unit θ̈.
    damping : ndarray
        Damping ratio ζ of each mode's free oscillation in steps with ωh ≥ 1 (0: exact).
    spin_rate_rad_s : float
        Ω (rad/s) the split is about (:func:`rest_split`): the loads subtract Ω² times the
        spin mass, which the oscillators hold. 0 for the structure at rest.
    full_load : tuple of ndarray
        Full model only: :func:`amm.full_load.full_load_arrays`, the rest-mode images of the
        coupling matrices its load is evaluated with.
    lean : bool
        N can be evaluated in modal coordinates: the simplified model (``spin`` given) or the
        full one (``full_load`` given); :func:`integrate` takes no other.
    per_step : bool
        The step is controlled with the error estimate times h/h_ref, an O(h⁵) quantity like
        the step's local error, h_ref = :data:`PER_STEP_REFERENCE` / ω_a with ω_a the lowest
        damped mode (the full model; without a damped mode it has no effect). Otherwise the
        estimate itself, O(h⁴), is held to the tolerance.
    """

    mu: np.ndarray
    psi: np.ndarray
    to_modal: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    tip: np.ndarray
    spin: np.ndarray | None = None
    hub_row: np.ndarray | None = None
    hub_load: np.ndarray | None = None
    damping: np.ndarray | None = None
    per_step: bool = False
    full_load: tuple | None = None
    spin_rate_rad_s: float = 0.0

    @property
    def lean(self) -> bool:
        return self.spin is not None or self.full_load is not None

    def as_tuple(self) -> tuple:
        """The tuple passed to :func:`integrate`, for one run: its last entry is the step
        controller's memory (the previous step's error), which :func:`integrate` reads and
        leaves for the next chunk, so a run in chunks takes the steps of one call."""
        m = self.mu.size
        if not self.lean:
            raise ValueError("the exponential integrator evaluates N in the rest modes: give "
                             "the simplified model's spin mass or the full model's arrays")

        def given(array, shape):
            return np.zeros(shape) if array is None else np.ascontiguousarray(array)

        full = self.full_load or (np.zeros((1, 1)), np.zeros((1, 1)))
        return (self.mu, self.psi, self.to_modal, self.positions, self.velocities, self.tip,
                given(self.spin, (m, m)), given(self.hub_row, m), given(self.hub_load, m),
                given(self.damping, m), *full, np.array([self.spin_rate_rad_s ** 2]),
                _envelope(self.psi),
                np.array([1 if self.spin is not None else 2, int(self.per_step)],
                         dtype=np.int64), np.ones(1))


def _envelope(psi: np.ndarray) -> np.ndarray:
    """(first, last + 1) nonzero column of each row of Ψ, the first m entries and the last m:
    the full model's modes are block-diagonal (hub–bending, axial), so each physical
    coordinate is a sum over its block's modes only. The skipped products are exact zeros:
    the sums are the same to the bit."""
    m = psi.shape[0]
    nonzero = psi != 0.0
    first = np.where(nonzero.any(axis=1), nonzero.argmax(axis=1), 0)
    last = np.where(nonzero.any(axis=1), m - nonzero[:, ::-1].argmax(axis=1), 0)
    return np.ascontiguousarray(np.concatenate([first, last]), dtype=np.int64)


def modal_split(mass: np.ndarray, stiffness: np.ndarray, positions: np.ndarray,
                velocities: np.ndarray, tip_physical: np.ndarray,
                damped_block: np.ndarray | None = None,
                damping_ratio: float = AXIAL_DAMPING_RATIO) -> ModalSplit:
    """Modes of the rest problem ``K0 ψ = μ M0 ψ`` for the exponential integrator.

    Parameters
    ----------
    mass, stiffness : ndarray
        ``M0`` (symmetric positive definite) and ``K0`` (symmetric positive semi-definite) of
        the generalized coordinates (kg·m², kg·m, kg; N·m/rad, N/m by block).
    positions, velocities : array_like of int
        Indices of each generalized coordinate and of its rate in the physical state.
    tip_physical : ndarray
        Tip deflection per unit generalized coordinate (m per coordinate unit).
    damped_block : array_like of int, optional
        Coordinates uncoupled from the others in ``M0`` and ``K0`` (the full model's axial
        field) whose modes' free oscillation is damped with ``damping_ratio`` in steps with
        ωh ≥ 1 (:data:`DAMP_ABOVE`). Their modes are computed on their own, so none mixes with
        another block's mode of nearly the same frequency.
    damping_ratio : float
        ζ of the damped block's modes (default :data:`AXIAL_DAMPING_RATIO`).

    Returns
    -------
    ModalSplit
    """
    size = mass.shape[0]
    blocks = [np.arange(size)]
    if damped_block is not None:
        damped_block = np.asarray(damped_block, dtype=np.int64)
        rest = np.setdiff1d(blocks[0], damped_block)
        if np.any(mass[np.ix_(damped_block, rest)]) or np.any(stiffness[np.ix_(damped_block,
                                                                                rest)]):
            raise ValueError("the damped block must be uncoupled in the rest mass and "
                             "stiffness")
        blocks = [rest, damped_block]
    mu = np.zeros(size)
    psi = np.zeros((size, size))
    damping = np.zeros(size)
    column = 0
    for b, index in enumerate(blocks):
        values, vectors = scipy.linalg.eigh(stiffness[np.ix_(index, index)],
                                            mass[np.ix_(index, index)])
        columns = np.arange(column, column + index.size)
        mu[columns] = values
        psi[np.ix_(index, columns)] = vectors
        damping[columns] = damping_ratio if b == 1 else 0.0
        column += index.size
    order = np.argsort(mu, kind="stable")
    mu, psi, damping = mu[order], psi[:, order], damping[order]
    # the rigid hub mode comes out as ±ε·max μ; it is exactly zero
    mu = np.where(np.abs(mu) <= 1e-12 * max(float(np.max(np.abs(mu))), 1.0), 0.0, mu)
    if np.any(mu < 0):
        raise ValueError("the rest stiffness must be positive semi-definite")
    psi = np.ascontiguousarray(psi)
    return ModalSplit(np.ascontiguousarray(mu), psi, np.ascontiguousarray(psi.T @ mass),
                      np.ascontiguousarray(positions, dtype=np.int64),
                      np.ascontiguousarray(velocities, dtype=np.int64),
                      np.ascontiguousarray(tip_physical @ psi),
                      damping=damping if damped_block is not None else None)


@_lean(nb.void(_F, _F, _F, _F, _VEC))
def _coefficients(s, cos_s, sin_s, rho, c):
    """c[m] = Σ_p (−s²)^p / (2p + m)!, m = 0…5: φ_j(τL) = c_j I + c_{j+1} τL for L the
    oscillator block [[0, 1], [−ω², 0]] and s = ωτ; ``cos_s``, ``sin_s`` = cos s, sin s
    (computed by the caller, who derives them for several τ from one pair).

    ``rho`` scales the free oscillation (c0 = cos s and c1 = sin s / s times ρ, the recursion
    c_(m+2) = (1/m! − c_m)/s² kept): ρ = 1 is the exact solution, ρ = 0 the polynomial
    particular solution of the oscillator forced by the step's interpolated load (the mode's
    slow manifold). ρ < 1 is for s ≥ ½ only, where the closed form has no cancellation.
    """
    if s < _SERIES_BELOW:
        # s² < 1/4: eight terms reach round-off (the ninth is < 0.25⁸/16! ~ 7e-19)
        x = -s * s
        for m in range(6):
            acc = 1.0
            for p in range(_SERIES_TERMS, 0, -1):
                acc = 1.0 + x * _SERIES_RATIO[m, p - 1] * acc
            c[m] = acc / _FACTORIAL[m]
        return
    inverse = 1.0 / (s * s)
    c[0] = rho * cos_s
    c[1] = rho * sin_s / s
    for m in range(4):
        c[m + 2] = (1.0 / _FACTORIAL[m] - c[m]) * inverse


def oscillator_coefficients(s: float, rho: float = 1.0) -> np.ndarray:
    """The six φ-function coefficients ``c_m(s)`` of an oscillator block (tests, docs), with
    the free oscillation scaled by ``rho`` (1: exact; s ≥ ½ when ``rho`` < 1)."""
    c = np.zeros(6)
    _python_coefficients()(float(s), float(rho), c)
    return c


def _call_coefficients(s, rho, c):
    _coefficients(s, math.cos(s), math.sin(s), rho, c)


@functools.cache
def _python_coefficients():
    """:func:`_call_coefficients` compiled on first use: no maneuver path calls it, so a run
    does not pay its compile (~0.035 s)."""
    return jit(nb.void(_F, _F, _VEC), refcounts=False)(_call_coefficients)


@_lean(nb.void(_F, _F, _VEC, _MAT, _MAT, _VEC, _VEC, _MAT))
def _step_coefficients(h, theta, omega, phi, prop, c, damping, trig):
    """Per mode, the φ-operators of one step applied to a load (0, g): row 2j holds the
    position coefficient, row 2j+1 the velocity one, for j = 0, 1, … (up to 3) the operators
    θ^(j+1) φ_(j+1)(θhL); ``prop`` = (c0, θh c1, μθh c1) of the propagator E(θh); ``c`` is
    scratch of six; ``trig`` = (cos ωθh, sin ωθh, ρ) per mode. A mode with ``damping``
    ζ > 0 in a step with ωh ≥ 1 has its free oscillation damped by ρ = exp(−ζωθh)
    (:func:`_coefficients`; θ ≥ ½ there)."""
    tau = theta * h
    for k in range(omega.size):
        s = omega[k] * tau
        rho = trig[2, k] if damping[k] > 0.0 and omega[k] * h >= DAMP_ABOVE else 1.0
        _coefficients(s, trig[0, k], trig[1, k], rho, c)
        power = theta
        for j in range(phi.shape[0] // 2):
            phi[2 * j, k] = power * tau * c[j + 2]
            phi[2 * j + 1, k] = power * c[j + 1]
            power *= theta
        prop[0, k] = c[0]
        prop[1, k] = tau * c[1]
        prop[2, k] = omega[k] * omega[k] * tau * c[1]

_call_step_coefficients = by_symbol(_step_coefficients, "amm.exponential._step_coefficients")


@_lean(nb.void(_F, _F, _VEC, _VEC, _MAT))
def _angles(h, theta, omega, damping, trig):
    """trig = (cos ωθh, sin ωθh, exp(−ζωθh)) per mode."""
    for k in range(omega.size):
        s = omega[k] * theta * h
        trig[0, k] = math.cos(s)
        trig[1, k] = math.sin(s)
        trig[2, k] = math.exp(-damping[k] * s)

_call_angles = by_symbol(_angles, "amm.exponential._angles")


@_lean(nb.void(_MAT, nb.float64[:, :, ::1]))
def _multiples(quarter, trig):
    """From the angles of a quarter step, those of ½, 1 and ¾ of it (trig[0], [1], [2]) by
    the double- and sum-angle formulas: one cos/sin/exp per mode and step instead of three
    (measured ~40 ns each; the step's φ-functions of 41 modes were a third of its cost)."""
    for k in range(quarter.shape[1]):
        cq, sq, rq = quarter[0, k], quarter[1, k], quarter[2, k]
        ch = 1.0 - 2.0 * sq * sq
        sh = 2.0 * sq * cq
        trig[0, 0, k], trig[0, 1, k], trig[0, 2, k] = ch, sh, rq * rq
        trig[1, 0, k] = 1.0 - 2.0 * sh * sh
        trig[1, 1, k] = 2.0 * sh * ch
        trig[1, 2, k] = rq * rq * rq * rq
        trig[2, 0, k] = ch * cq - sh * sq
        trig[2, 1, k] = sh * cq + ch * sq
        trig[2, 2, k] = rq * rq * rq

_call_multiples = by_symbol(_multiples, "amm.exponential._multiples")


@_lean(nb.types.UniTuple(_F, 2)(_MAT, _MAT, _I, _VEC))
def _spin_product(spin, modal, row, w):
    """w = S̃ξ and (ξ·w, ξ̇·w) for modal[row] = (ξ, ξ̇). Compiled on its own, where LLVM
    vectorizes the product (inlined into the integrator it ran ~3× slower at n = 40)."""
    m = w.size
    for i in range(m):
        w[i] = 0.0
    # S̃ is symmetric: column j is row j, so w accumulates rows (no dependent sum, which
    # LLVM cannot vectorize without reassociating)
    for j in range(m):
        x = modal[row, j]
        for i in range(m):
            w[i] += spin[j, i] * x
    s = 0.0
    c = 0.0
    for i in range(m):
        s += modal[row, i] * w[i]
        c += modal[row, m + i] * w[i]
    return s, c

_call_spin_product = by_symbol(_spin_product, "amm.exponential._spin_product")


@_lean(nb.void(_F, _MAT, _I, _MAT, _I, _IVEC, _VEC, _VEC, _MAT, _VEC, _VEC, _F, _VEC))
def _lean_load(t, modal, row, loads, out_row, ints, reals, mu, spin, hub_row, hub_load,
               split_rate2, w):
    """N of the simplified model in the rest modes, one m × m product
    (docs/theory/exponential-integrator.md): with w = S̃ξ (S̃ the modal spin mass), s = ξ·w = q·Gq,
    free hub: r = ψ0 (τ − 2θ̇ ξ̇·w) + θ̇² w, θ̈ = ψ0·(r − μξ)/(1 + |ψ0|² s), N = r − ψ0 s θ̈;
    prescribed hub: N = (θ̇² − Ω²) w − ṽ θ̈ with Ω² = ``split_rate2`` the rate the split is
    about (:func:`rest_split`; the modes, S̃ and ṽ are that split's). Compiled on its own,
    its arrays passed unpacked: inlined into the integrator at numba's IR level it cost
    ~0.5 s more cold compile and ran ~1.7× slower (n = 5)."""
    m = mu.size
    _, rate, third = hub_motion(ints[I_PROFILE], reals[R_P0], reals[R_P1], t)
    free = ints[I_FREE] != 0
    if free:
        rate = 0.0
        for k in range(m):
            rate += hub_row[k] * modal[row, m + k]
    s, c = _call_spin_product(spin, modal, row, w)
    w2 = rate * rate
    if free:
        f0 = third - 2.0 * rate * c
        num = 0.0
        norm = 0.0
        for k in range(m):
            rk = hub_row[k] * f0 + w2 * w[k]
            num += hub_row[k] * (rk - mu[k] * modal[row, k])
            norm += hub_row[k] * hub_row[k]
        accel = num / (1.0 + norm * s)
        for k in range(m):
            loads[out_row, k] = hub_row[k] * f0 + w2 * w[k] - hub_row[k] * s * accel
    else:
        for k in range(m):
            loads[out_row, k] = (w2 - split_rate2) * w[k] - hub_load[k] * third

_call_lean_load = by_symbol(_lean_load, "amm.exponential._lean_load")


@_lean(nb.void(_MAT, _I, _MAT, _IVEC, _IVEC, _MAT, _I))
def _to_physical(modal, row, psi, positions, velocities, out, out_row):
    """out[out_row] = the physical state of modal[row] (x = Ψξ, ẋ = Ψξ̇)."""
    m = psi.shape[0]
    for i in range(m):
        x = 0.0
        v = 0.0
        for j in range(m):
            x += psi[i, j] * modal[row, j]
            v += psi[i, j] * modal[row, m + j]
        out[out_row, positions[i]] = x
        out[out_row, velocities[i]] = v

_call_to_physical = by_symbol(_to_physical, "amm.exponential._to_physical")


# stages 2–5, the result, and the check at ¾ of the step
_STAGE_TIME = np.array([0.5, 0.5, 1.0, 0.5, 1.0, 0.75])
_STAGE_PROPAGATOR = np.array([0, 0, 1, 0, 1, 2])       # E(½h), E(h) or E(¾h)
_CHECK = 0.75


@_lean(nb.void(_F, _VEC, _MAT, _MAT, _MAT, nb.float64[:, :, :, ::1],
               nb.float64[:, :, ::1], _MAT, _VEC, _VEC, _MAT, nb.float64[:, :, ::1]))
def _tableau(h, omega, half, full, check, table, prop, defect, scratch, damping, quarter,
             trig):
    """The step's coefficients per mode: ``table[s, j, 0|1]`` the position and velocity
    weights of load j in stage s + 2 (s = 4: the result; s = 5: the dense state at ¾ of the
    step, where N is checked), ``prop[0|1|2]`` E(½h), E(h), E(¾h), and ``defect`` the weights
    that turn the check's interpolation defect into the local error.

    Hochbruck & Ostermann's method (docs/theory/exponential-integrator.md), with
    φ_{j,½} = φ_j(½hL) and φ_j = φ_j(hL):
    a21 = ½φ1,½; a31 = ½φ1,½ − φ2,½, a32 = φ2,½; a41 = φ1 − 2φ2, a42 = a43 = φ2;
    a52 = a53 = ½φ2,½ − φ3 + ¼φ2 − ½φ3,½, a54 = ¼φ2,½ − a52, a51 = ½φ1,½ − 2a52 − a54;
    b1 = φ1 − 3φ2 + 4φ3, b4 = −φ2 + 4φ3, b5 = 4φ2 − 8φ3.
    """
    _call_angles(h, 0.25, omega, damping, quarter)
    _call_multiples(quarter, trig)
    _call_step_coefficients(h, 0.5, omega, half, prop[0], scratch, damping, trig[0])
    _call_step_coefficients(h, 1.0, omega, full, prop[1], scratch, damping, trig[1])
    _call_step_coefficients(h, _CHECK, omega, check, prop[2], scratch, damping, trig[2])
    # the entries of ``table`` not set here stay the zeros it was allocated with
    for r in range(2):
        for k in range(omega.size):
            # rows of ``half`` hold θ^j φ_j(θhL) at θ = ½, so φ_j(½hL) = 2^j × row j
            p1h, p2h, p3h = 2.0 * half[r, k], 4.0 * half[2 + r, k], 8.0 * half[4 + r, k]
            p1, p2, p3, p4 = full[r, k], full[2 + r, k], full[4 + r, k], full[6 + r, k]
            table[0, 0, r, k] = 0.5 * p1h
            table[1, 0, r, k] = 0.5 * p1h - p2h
            table[1, 1, r, k] = p2h
            table[2, 0, r, k] = p1 - 2.0 * p2
            table[2, 1, r, k] = p2
            table[2, 2, r, k] = p2
            a52 = 0.5 * p2h - p3 + 0.25 * p2 - 0.5 * p3h
            a54 = 0.25 * p2h - a52
            table[3, 0, r, k] = 0.5 * p1h - 2.0 * a52 - a54
            table[3, 1, r, k] = a52
            table[3, 2, r, k] = a52
            table[3, 3, r, k] = a54
            table[4, 0, r, k] = p1 - 3.0 * p2 + 4.0 * p3
            table[4, 3, r, k] = -p2 + 4.0 * p3
            table[4, 4, r, k] = 4.0 * p2 - 8.0 * p3
            # the dense output at θ = ¾ (rows of ``check`` hold θ^j φ_j(θhL) = P_j)
            q1, q2, q3 = check[r, k], check[2 + r, k], check[4 + r, k]
            table[5, 0, r, k] = q1 - 3.0 * q2 + 4.0 * q3
            table[5, 3, r, k] = -q2 + 4.0 * q3
            table[5, 4, r, k] = 4.0 * q2 - 8.0 * q3
            # N − p2 ≈ C σ(σ − ½)(σ − 1) over the step (p2 the quadratic through N1, N5,
            # N4), so the local error is h ∫ e^{(1−σ)hL} C σ(σ−½)(σ−1) dσ
            # = h (6φ4 − 3φ3 + ½φ2) C, and C = defect at ¾ / (¾ · ¼ · (−¼))
            defect[r, k] = (6.0 * p4 - 3.0 * p3 + 0.5 * p2) / (-3.0 / 64.0)

_call_tableau = by_symbol(_tableau, "amm.exponential._tableau")


def workspace(n_state: int, split: tuple, system: tuple) -> tuple:
    """The work arrays of :func:`integrate` for a state of ``n_state`` entries and the modes
    of ``split`` (:meth:`ModalSplit.as_tuple`): allocated here, once per run, so the compiled
    loop allocates nothing (it is compiled without reference counting and numba's allocation
    code; docs/guide/performance.md). What :func:`integrate` reads it writes first in each
    call, except the entries of ``table`` that stay zero, so one workspace serves all the
    chunks of a run."""
    n, m = n_state, split[0].size
    # in the order integrate takes them: omega, work, accel, modal,
    # loads, half, full, check, table, prop, defect, dense_phi, error_time, dense_prop,
    # scratch, undamped, quarter, trig, dense_trig, y_new, y_old, error_modal,
    # error_physical, error_time_physical; one buffer (amm._lean_ops.blocks)
    # work: the full model's load scratch (amm.full_load), n + 1 wide
    return blocks([(m,), (SCRATCH_ROWS, int(system[0][5]) + 1), (m,), (3, 2 * m),
                   (7, m), (8, m), (8, m), (8, m), (6, 5, 2, m), (3, 3, m), (2, m), (6, m),
                   (1, 2 * m), (3, m), (6,), (m,), (3, m), (3, 3, m), (3, m), (1, n), (1, n),
                   (1, 2 * m), (1, n), (n,)])


@jit(_INTEGRATE_SIG, refcounts=False, ssa=False)
def integrate(y0, t0, t_end, t_out, rtol, atol, max_steps, tip2, i2, bound, system, split,
              fixed_step, max_step, h_start, rejected_before, kernel, y_out, y_stop, arrays):
    """Integrate from ``t0`` towards ``t_end``; the same contract as
    :func:`amm.compiled.integrate` (states in the physical layout, samples written to
    ``y_out`` at ``t_out``, the last accepted state to ``y_stop``, chunked with
    ``max_steps``, resumed with ``h_start`` and ``rejected_before``).

    ``split`` is :meth:`ModalSplit.as_tuple`, ``arrays`` :func:`workspace`; ``tip2``/``i2``
    are unused (the tip is ``split.tip · ξ``) but kept so the chunk driver calls both
    integrators alike, and so is ``kernel`` (:func:`amm.kernels.rhs_address`). Both models
    evaluate their load in the rest modes: the simplified one in :func:`_lean_load`, the full
    one in :func:`amm.full_load._full_load` (``lean_flag[0]`` 1 and 2).
    """
    (mu, psi, to_modal, positions, velocities, tip, spin, hub_row, hub_load, damping,
     coupling, coupling_vecs, reference, envelope, lean_flag, memory) = split
    ints, reals, _ops, _vecs = system
    simplified = lean_flag[0] == 1
    # per step (the full model): the error is the estimate times h/h_ref, of order 5
    per_step = lean_flag.size > 1 and lean_flag[1] != 0
    # the work arrays: views of one buffer (an array argument each would cost numba's
    # Python wrapper ~0.15 s more compile), in workspace()'s order
    buffer, layout = arrays
    omega = block(buffer, layout, 0, 1)
    work = block(buffer, layout, 1, 2)
    accel = block(buffer, layout, 2, 1)
    modal = block(buffer, layout, 3, 2)
    loads = block(buffer, layout, 4, 2)
    half = block(buffer, layout, 5, 2)
    full = block(buffer, layout, 6, 2)
    check = block(buffer, layout, 7, 2)
    table = block(buffer, layout, 8, 4)
    prop = block(buffer, layout, 9, 3)
    defect = block(buffer, layout, 10, 2)
    dense_phi = block(buffer, layout, 11, 2)
    error_time = block(buffer, layout, 12, 2)
    dense_prop = block(buffer, layout, 13, 2)
    scratch = block(buffer, layout, 14, 1)
    undamped = block(buffer, layout, 15, 1)
    quarter = block(buffer, layout, 16, 2)
    trig = block(buffer, layout, 17, 3)
    dense_trig = block(buffer, layout, 18, 2)
    y_new = block(buffer, layout, 19, 2)
    y_old = block(buffer, layout, 20, 2)
    error_modal = block(buffer, layout, 21, 2)
    error_physical = block(buffer, layout, 22, 2)
    error_time_physical = block(buffer, layout, 23, 1)
    m = mu.size
    n = y0.size
    lowest_damped = math.inf
    for k in range(m):
        omega[k] = math.sqrt(mu[k])
        if damping[k] > 0.0 and omega[k] > 0.0:
            lowest_damped = min(lowest_damped, omega[k])
    per_step = per_step and lowest_damped < math.inf
    reference_step = PER_STEP_REFERENCE / lowest_damped if per_step else 1.0
    order = 5.0 if per_step else 4.0
    # rows of modal: 0 accepted state, 1 stage, 2 new state
    for i in range(m):
        a = 0.0
        b = 0.0
        for j in range(m):
            a += to_modal[i, j] * y0[positions[j]]
            b += to_modal[i, j] * y0[velocities[j]]
        modal[0, i] = a
        modal[0, m + i] = b
    # loads: N1 … N5, N(new), N at ¾ of the step
    h_coefficients = -1.0
    for i in range(n):
        y_old[0, i] = y0[i]
    h = h_start
    if h <= 0.0:
        h = min(1e-3 * (t_end - t0), max_step)
        if fixed_step > 0.0:
            h = fixed_step
    t = t0
    out_i = 0
    while out_i < t_out.size and t_out[out_i] <= t0:
        for i in range(n):
            y_out[out_i, i] = y0[i]
        out_i += 1
    steps = 0
    rejected = 0
    evaluations = 0
    status = STATUS_OK
    previous_rejected = rejected_before
    previous_error = memory[0]
    # s = −1 evaluates N1 at the start; s = 0…3 the stages 2–5; s = 4 the result and N there
    # (the next step's N1): one call site, so the load is compiled once
    s = -1
    while True:
        if s == 0:
            if t >= t_end:
                break
            if steps >= max_steps:
                status = STATUS_CHUNK
                break
            if h < 1e-14 * max(1.0, abs(t)):
                status = STATUS_STEP
                break
            if fixed_step <= 0.0:
                # the cap is an accuracy device (see amm.simulation): fixed steps are as asked
                h = min(h, max_step)
            if t + h > t_end:
                h = t_end - t
            if h != h_coefficients:
                # a step of the same size (fixed steps, the cap) reuses them
                _call_tableau(h, omega, half, full, check, table, prop, defect, scratch, damping,
                         quarter, trig)
                h_coefficients = h
        row = 0
        t_load = t0
        if s >= 0:
            row = 2 if s == 4 else 1
            t_load = t + _STAGE_TIME[s] * h
            p = _STAGE_PROPAGATOR[s]
            for k in range(m):
                a = modal[0, k]
                b = modal[0, m + k]
                x = prop[p, 0, k] * a + prop[p, 1, k] * b
                v = prop[p, 0, k] * b - prop[p, 2, k] * a
                # N1 … N(s+1), at most the step's five (an int min() would compile an
                # overload of its own; a lookup table hid the bound from LLVM: 5 % slower)
                for j in range(s + 1 if s < 5 else 5):
                    g = h * loads[j, k]
                    x += table[s, j, 0, k] * g
                    v += table[s, j, 1, k] * g
                modal[row, k] = x
                modal[row, m + k] = v
        if simplified:
            _call_lean_load(t_load, modal, row, loads, s + 1, ints, reals, mu, spin, hub_row,
                       hub_load, reference[0], accel)
        else:
            call_full_load(t_load, modal, row, loads, s + 1, ints, reals, mu, coupling,
                           coupling_vecs, reference[0], work)
        evaluations += 1
        if s < 5:
            s += 1
            continue
        s = 0
        # two estimates: the embedded third-order result (the mean of stages 2 and 3 for N5)
        # sees how N depends on the stage states; the defect of N at ¾ of the step against
        # the quadratic through N1, N5, N4 sees what the quadrature misses of N's variation
        # in time, which the first is blind to (its stages share their times)
        for r in range(2):
            for k in range(m):
                error_modal[0, r * m + k] = h * table[4, 4, r, k] * (
                    loads[4, k] - 0.5 * (loads[1, k] + loads[2, k]))
                interpolated = (-0.125 * loads[0, k] + 0.75 * loads[4, k]
                                + 0.375 * loads[3, k])
                error_time[0, r * m + k] = h * defect[r, k] * (loads[6, k] - interpolated)
        # the new state and both estimates in physical coordinates, in one pass over Ψ (each
        # row over its nonzero columns)
        for i in range(m):
            x = v = ex = ev = tx = tv = 0.0
            for j in range(envelope[i], envelope[m + i]):
                p_ij = psi[i, j]
                x += p_ij * modal[2, j]
                v += p_ij * modal[2, m + j]
                ex += p_ij * error_modal[0, j]
                ev += p_ij * error_modal[0, m + j]
                tx += p_ij * error_time[0, j]
                tv += p_ij * error_time[0, m + j]
            y_new[0, positions[i]] = x
            y_new[0, velocities[i]] = v
            error_physical[0, positions[i]] = ex
            error_physical[0, velocities[i]] = ev
            error_time_physical[positions[i]] = tx
            error_time_physical[velocities[i]] = tv
        finite = True
        embedded_norm = 0.0
        defect_norm = 0.0
        for i in range(n):
            if not math.isfinite(y_new[0, i]):
                finite = False
            sc = atol + max(abs(y_old[0, i]), abs(y_new[0, i])) * rtol
            embedded_norm += (error_physical[0, i] / sc) ** 2
            defect_norm += (error_time_physical[i] / sc) ** 2
        error = math.sqrt(max(embedded_norm, defect_norm) / n)
        if per_step:
            # both estimates are O(h⁴), the step's local error O(h⁵): measured on the full
            # model they over-read it most at short steps (7–11× below 8 ms), which took the
            # steps the coast needed (docs/theory/exponential-integrator.md §Limits)
            error *= max(h / reference_step, PER_STEP_FLOOR)
        if not finite:
            status = STATUS_NONFINITE
            break
        if not math.isfinite(error):
            error = 1e10
        if fixed_step > 0.0:
            error = 0.5
        if error >= 1.0:
            h *= max(0.2, 0.9 * error ** (-1.0 / order))
            rejected += 1
            previous_rejected = True
            continue
        t_new = t + h
        while out_i < t_out.size and t_out[out_i] <= t_new:
            # the same quadrature over [t, t + θh]: third order, the step's result at θ = 1
            theta = (t_out[out_i] - t) / h
            _call_angles(h, theta, omega, undamped, dense_trig)
            _call_step_coefficients(h, theta, omega, dense_phi, dense_prop, scratch, undamped,
                               dense_trig)
            for k in range(m):
                a = modal[0, k]
                b = modal[0, m + k]
                x = dense_prop[0, k] * a + dense_prop[1, k] * b
                v = dense_prop[0, k] * b - dense_prop[2, k] * a
                for r in range(2):
                    p1, p2, p3 = (dense_phi[r, k], dense_phi[2 + r, k],
                                  dense_phi[4 + r, k])
                    g = h * ((p1 - 3.0 * p2 + 4.0 * p3) * loads[0, k]
                             + (-p2 + 4.0 * p3) * loads[3, k]
                             + (4.0 * p2 - 8.0 * p3) * loads[4, k])
                    if r == 0:
                        x += g
                    else:
                        v += g
                if damping[k] > 0.0 and omega[k] * h >= DAMP_ABOVE:
                    # ρ × the exact interpolant + (1 − ρ) × the slow manifold of the
                    # quadratic p through N1, N5, N4 (x = p/μ − p''/μ², ẋ = p'/μ): at θ = 1
                    # what the step's damped coefficients give
                    rho = math.exp(-damping[k] * omega[k] * theta * h)
                    n1, n5, n4 = loads[0, k], loads[4, k], loads[3, k]
                    d1 = (-3.0 * n1 + 4.0 * n5 - n4) / h
                    d2 = (2.0 * n1 - 4.0 * n5 + 2.0 * n4) / (h * h)
                    pv = n1 + theta * h * (d1 + theta * h * d2)
                    x = rho * x + (1.0 - rho) * (pv - 2.0 * d2 / mu[k]) / mu[k]
                    v = rho * v + (1.0 - rho) * (d1 + 2.0 * theta * h * d2) / mu[k]
                modal[1, k] = x
                modal[1, m + k] = v
            _call_to_physical(modal, 1, psi, positions, velocities, y_out, out_i)
            out_i += 1
        # PI control (Gustafsson): the estimate is noisy from step to step; the previous
        # step's error damps the reaction (measured: a quarter of the steps rejected without)
        factor = 5.0 if error == 0.0 else min(
            5.0, 0.9 * error ** (-0.7 / order) * previous_error ** (0.4 / order))
        previous_error = max(error, 1e-4)
        if previous_rejected:
            factor = min(1.0, factor)
        previous_rejected = False
        t = t_new
        for col in range(2 * m):
            modal[0, col] = modal[2, col]
        for k in range(m):
            loads[0, k] = loads[5, k]
        for i in range(n):
            y_old[0, i] = y_new[0, i]
        h = fixed_step if fixed_step > 0.0 else h * factor
        steps += 1
        deflection = 0.0
        for k in range(m):
            deflection += tip[k] * modal[0, k]
        if abs(deflection) > bound:
            status = STATUS_BOUND
            break
    memory[0] = previous_error
    for i in range(n):
        y_stop[i] = y_old[0, i]
    return out_i, status, t, steps, rejected, evaluations, h, previous_rejected


def rest_split(matrices, full: bool, free: bool, tip2: np.ndarray,
               foam: float = 1.0, spin_rate_rad_s: float = 0.0) -> ModalSplit:
    """The split about the structure at rest, or spinning steadily, for a maneuver's state
    layout.

    The physical state is ``(θ, θ̇)`` for a free hub, then ``(q1, u1)`` in the full model,
    then ``(q2, u2)`` (the layout of :mod:`amm.kernels`); the generalized coordinates are
    ``(θ, q1, q2)`` with the hub's row of ``M0`` = (J, 0, V2) and ``K0`` = diag(0, K1, K2)
    (docs/theory/time-integration.md).

    Parameters
    ----------
    matrices : ModalMatrices
        With the axial matrices when ``full``.
    full, free : bool
        Axial field integrated; hub free (torque) rather than prescribed.
    tip2 : ndarray
        Bending shapes at the tip, φ2(L) (m per unit q2).
    foam : float
        1 for FOAM (foreshortening kept), 0 for TLAM: both loads are evaluated in the rest
        modes (:func:`_lean_load`, :mod:`amm.full_load`) and need it.
    spin_rate_rad_s : float
        Ω (rad/s), prescribed hub only: split about the structure spinning at Ω, K0 less
        Ω² times the spin mass (K1 − Ω²M1, K2 − Ω²(M2_spin − D)), so that at the rate Ω the
        spin stiffening is in the oscillators and not in N
        (docs/theory/exponential-integrator.md, "Spinning: the split about the coast rate").

    Raises
    ------
    ValueError
        For a free hub with Ω ≠ 0, or where K0 − Ω² × the spin mass is not positive
        semi-definite (TLAM past its divergence speed).
    """
    m = matrices
    rate2 = float(spin_rate_rad_s) ** 2
    if free and rate2 != 0.0:
        raise ValueError("a split about a spin rate needs a prescribed hub")
    n = m.modes
    n1 = n if full else 0
    hub = 1 if free else 0
    size = hub + n1 + n
    mass = np.zeros((size, size))
    stiffness = np.zeros((size, size))
    positions = np.zeros(size, dtype=np.int64)
    velocities = np.zeros(size, dtype=np.int64)
    offset = 2 if free else 0
    if free:
        mass[0, 0] = m.rigid_inertia
        mass[0, hub + n1:] = m.V2
        mass[hub + n1:, 0] = m.V2
        positions[0], velocities[0] = 0, 1
    if full:
        block = slice(hub, hub + n1)
        mass[block, block] = m.M1
        stiffness[block, block] = m.K1 - rate2 * m.M1
        positions[block] = offset + np.arange(n)
        velocities[block] = offset + n + np.arange(n)
    block = slice(hub + n1, size)
    mass[block, block] = m.M2
    stiffness[block, block] = m.K2 - rate2 * (m.M2_spin - foam * m.D)
    positions[block] = offset + 2 * n1 + np.arange(n)
    velocities[block] = offset + 2 * n1 + n + np.arange(n)
    tip = np.zeros(size)
    tip[block] = tip2
    # the axial modes' free vibration is damped where a step does not resolve it
    split = modal_split(mass, stiffness, positions, velocities, tip,
                        np.arange(hub, hub + n1) if full else None, AXIAL_DAMPING_RATIO)
    if full:
        # the load reads each block's modes contiguously (amm.full_load)
        order = blocks_first(split.mu, split.psi, np.arange(hub, hub + n1))
        psi = np.ascontiguousarray(split.psi[:, order])
        return dataclasses.replace(
            split, mu=np.ascontiguousarray(split.mu[order]), psi=psi,
            to_modal=np.ascontiguousarray(split.to_modal[order]),
            tip=np.ascontiguousarray(split.tip[order]),
            damping=np.ascontiguousarray(split.damping[order]), per_step=True,
            full_load=full_load_arrays(m, psi, free, foam), spin_rate_rad_s=abs(
                float(spin_rate_rad_s)))
    psi_q = split.psi[block]
    spin = psi_q.T @ (m.M2_spin - foam * m.D) @ psi_q
    hub_row = split.psi[0] if free else None
    hub_load = None if free else psi_q.T @ m.V2
    return ModalSplit(split.mu, split.psi, split.to_modal, split.positions, split.velocities,
                      split.tip, spin, hub_row, hub_load,
                      spin_rate_rad_s=abs(float(spin_rate_rad_s)))
