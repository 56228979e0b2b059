"""Time-domain maneuvers of the hub–beam satellite: FOAM or TLAM, simplified or full.

Two integrators give the same trajectories:

- ``method="compiled"`` (default): the whole adaptive DOP853 loop compiled with numba
  (:mod:`amm.compiled`), one call per maneuver segment.
- ``method="scipy"``: ``scipy.integrate.solve_ivp`` with DOP853 on a straightforward numpy
  right-hand side built from :class:`amm.equations.EquationsOfMotion` (mass matrix, forces,
  ``np.linalg.solve``). It is the reference the compiled path is tested against.

Each run is split at the end of the maneuver (t_f or T), where the profile has a kink in a
higher derivative, so that neither integrator steps across it.

The full model's axial modes are hundreds to thousands of rad/s (against 107 rad/s for the
fifth bending mode), which bounds an explicit step by stability, not accuracy. The choice
made here: ``axial="dynamic"`` (default for ``full=True``) integrates the axial modes with
the step capped below DOP853's stability limit for the highest one, which stops the error
control from thrashing there and keeps the accuracy of a tight reference; it costs ~30× the
simplified model. The alternative ``axial="quasi-static"`` condenses the axial field onto its
centrifugal stretch ``(K1 − θ̇²M1) q1 = θ̇² V1ᵀ`` (axial inertia, axial rate and the
Coriolis/θ̈ axial loads neglected) at the simplified model's cost; measured against the
dynamic reference it is no closer than the simplified model, because what the axial field
does to the bending comes through the Coriolis coupling that a static condensation drops.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from . import compiled
from ._checks import check_choice, check_finite, check_flag, check_modes
from .basis import cantilever_modes, rod_modes
from .equations import EquationsOfMotion
from .maneuvers import Maneuver, SpinUp, TorqueSlew
from .matrices import ModalMatrices, modal_matrices, shape_integral
from .parameters import Satellite

__all__ = ["Trajectory", "simulate", "sweep", "DEFAULT_RTOL", "DEFAULT_ATOL",
           "DIVERGENCE_MULTIPLE",
           "AXIAL_TREATMENTS", "METHODS"]

DEFAULT_RTOL = 1e-8
DEFAULT_ATOL = 1e-10
"""Chosen from the measured work-precision data (``flexsat bench --maneuvers``): on the
τ0 = 300 N·m FOAM slew, 0–40 s, n = 5, rtol = 1e-8 gives a tip error of 1.0e-9 m at 401 sample
times against a 1e-13 reference (rtol 1e-7: 1.7e-8 m; 1e-9: 1.6e-10 m) — a factor 10 inside
the 1e-8 m target. atol (m, m/s, rad, rad/s) is 1e-2 rtol: the coordinates are O(0.1–10)."""

DIVERGENCE_MULTIPLE = 100.0
"""A run is stopped as diverged once the tip deflection exceeds this multiple of L: far beyond
anything physical (the model assumes small deflection), yet well before overflow."""

DOP853_IMAGINARY_LIMIT = 5.96
"""|R(iy)| <= 1 for DOP853's stability function up to y ≈ 5.96 (computed from the tableau;
a test recomputes it)."""

STABILITY_FRACTION = 0.8
"""Steps are capped at 0.8 · 5.96/ω_max, ω_max the highest elastic frequency integrated. For
the full model's axial modes (≈ 7200 rad/s at n = 5) this is what bounds the step: without
the cap the error control thrashes at the stability limit (measured on the τ0 = 300 N·m slew,
0–15 s, rtol 1e-8: 25657 steps + 6487 rejected, against 21669 steps and none with the cap;
tip difference to a 1e-13 reference 1.8e-12 m either way)."""

DEFAULT_SAMPLES = 1001
MAX_STEPS = 5_000_000

AXIAL_TREATMENTS: tuple[str, ...] = ("quasi-static", "dynamic")
METHODS: tuple[str, ...] = ("compiled", "scipy")
_AXIAL_CODE = {"none": compiled.AXIAL_NONE, "dynamic": compiled.AXIAL_DYNAMIC,
               "quasi-static": compiled.AXIAL_QUASI_STATIC}
_STATUS = {compiled.STATUS_OK: "ok", compiled.STATUS_BOUND: "diverged",
           compiled.STATUS_NONFINITE: "diverged", compiled.STATUS_STEP: "failed"}


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A simulated maneuver: samples of the state, derived outputs and how the run ended.

    Attributes
    ----------
    maneuver : SpinUp or TorqueSlew
        What was flown.
    model : {"foam", "tlam"}
    full : bool
        Axial field included.
    axial : {"none", "quasi-static", "dynamic"}
        How the axial field was treated.
    modes : int
        Assumed modes per field.
    t_s, theta_rad, omega_rad_s : ndarray
        Sample times (s), hub angle (rad) and rate (rad/s).
    q2, q1 : ndarray
        Transverse and axial modal coordinates (m), shape (samples, n); q1 is None for the
        simplified model.
    tip_deflection_m, tip_axial_m : ndarray
        Transverse tip displacement v(L) and, for the full model, axial tip displacement
        u(L) = φ1(L)·q1 − ½ q2ᵀS(L)q2 (FOAM; TLAM has no foreshortening) (m).
    energy_j, momentum_kg_m2_s : ndarray
        T + U (J) and ∂T/∂θ̇ (kg·m²/s) at each sample.
    status : {"ok", "diverged", "failed"}
    stop_reason : str or None
        Why a run that is not ``ok`` stopped.
    t_stop_s : float
        Time reached (s).
    steps, rejected, evaluations : int
        Accepted steps, rejected steps, right-hand-side evaluations.
    wall_s : float
        Wall time of the integration alone (s).
    method : {"compiled", "scipy"}
    """

    maneuver: Maneuver
    model: str
    full: bool
    axial: str
    modes: int
    t_s: np.ndarray
    theta_rad: np.ndarray
    omega_rad_s: np.ndarray
    q2: np.ndarray
    q1: np.ndarray | None
    tip_deflection_m: np.ndarray
    tip_axial_m: np.ndarray | None
    energy_j: np.ndarray
    momentum_kg_m2_s: np.ndarray
    jacobi_j: np.ndarray
    status: str
    stop_reason: str | None
    t_stop_s: float
    steps: int
    rejected: int
    evaluations: int
    wall_s: float
    method: str

    def summary(self) -> dict:
        """The ``flexsat simulate --json`` summary (see the CLI)."""
        after = self.t_s > self.maneuver.end_s
        tip = np.abs(self.tip_deflection_m)
        prescribed = isinstance(self.maneuver, SpinUp)
        # with τ = 0 after a slew, T + U and ∂T/∂θ̇ are conserved; after a prescribed spin-up
        # the hub rate is held by the motor, and the conserved quantity is the Jacobi integral
        conserved = self.jacobi_j if prescribed else self.energy_j
        return {
            "status": self.status,
            "t_end_s": float(self.t_stop_s),
            "diverged_at_s": float(self.t_stop_s) if self.status == "diverged" else None,
            "stop_reason": self.stop_reason,
            "peak_tip_deflection_m": float(tip.max()),
            "residual_tip_amplitude_m": float(tip[after].max()) if after.any() else None,
            "peak_omega_rad_s": float(np.max(np.abs(self.omega_rad_s))),
            "final_omega_rad_s": float(self.omega_rad_s[-1]),
            "energy_drift_rel": _drift(conserved, after),
            "energy_drift_quantity": "jacobi_integral" if prescribed else "energy",
            "momentum_drift_rel": None if prescribed else _drift(self.momentum_kg_m2_s, after),
            "steps": int(self.steps),
            "wall_s": float(self.wall_s),
            "model": self.model,
            "full": self.full,
            "axial": self.axial,
            "modes": self.modes,
            "method": self.method,
        }


def _drift(values: np.ndarray, part: np.ndarray) -> float | None:
    """Spread of ``values`` over ``part``, relative to the largest |value| over the run."""
    if part.sum() < 2:
        return None
    scale = float(np.max(np.abs(values)))
    spread = float(np.ptp(values[part]))
    return spread / scale if scale > 0 else spread


@dataclass(frozen=True)
class _Model:
    """What one run needs: matrices, tip vectors and the compiled system tuple."""

    matrices: ModalMatrices
    axial: str
    free: bool
    foam: float
    tip2: np.ndarray
    tip1: np.ndarray | None
    s_tip: np.ndarray
    n_state: int
    max_step_s: float


def _prepare(satellite: Satellite, maneuver: Maneuver, model: str, modes: int,
             axial: str) -> tuple[_Model, tuple]:
    if satellite.plane != "in":
        raise ValueError("maneuvers are modelled for in-plane bending only (plane='in'), "
                         f"got plane={satellite.plane!r}")
    matrices = modal_matrices(satellite, modes, axial=axial != "none")
    n = modes
    free = maneuver.hub == "free"
    foam = 1.0 if model == "foam" else 0.0
    length = satellite.length
    tip2 = cantilever_modes(np.array([length]), length, n)[0]
    tip1 = rod_modes(np.array([length]), length, n)[0] if axial != "none" else None
    s_tip = shape_integral(satellite, n, np.array([length]))[0]
    n1 = n if axial == "dynamic" else 0
    n_state = (2 if free else 0) + 2 * n1 + 2 * n
    omega_max = _highest_frequency(matrices, axial == "dynamic")
    empty_vec, empty_mat = np.zeros(n), np.zeros((n, n))
    v1 = matrices.V1 if matrices.has_axial else empty_vec
    m1 = matrices.M1 if matrices.has_axial else np.eye(n)
    k1 = matrices.K1 if matrices.has_axial else np.eye(n)
    r = matrices.R if matrices.has_axial else empty_mat
    kind, p0, p1 = maneuver.kernel_code
    system = (free, _AXIAL_CODE[axial], kind, p0, p1, foam, matrices.rigid_inertia,
              np.ascontiguousarray(v1), np.ascontiguousarray(matrices.V2),
              np.ascontiguousarray(m1), np.linalg.inv(m1), np.ascontiguousarray(k1),
              np.ascontiguousarray(matrices.M2), np.linalg.inv(matrices.M2),
              np.ascontiguousarray(matrices.K2), np.ascontiguousarray(matrices.D),
              np.ascontiguousarray(r))
    return (_Model(matrices, axial, free, foam, tip2, tip1, s_tip, n_state,
                   STABILITY_FRACTION * DOP853_IMAGINARY_LIMIT / omega_max), system)


def _highest_frequency(matrices: ModalMatrices, axial: bool) -> float:
    """Largest natural circular frequency of the integrated elastic modes (rad/s)."""
    def top(k, m):
        return float(np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(m, k)).real)))

    highest = top(matrices.K2, matrices.M2)
    return max(highest, top(matrices.K1, matrices.M1)) if axial else highest


def _check(maneuver: object, model: object, t_end_s: object, modes: object, full: object,
           axial: object, method: object, rtol: object, atol: object, samples: object) -> None:
    if not isinstance(maneuver, (SpinUp, TorqueSlew)):
        raise ValueError(f"maneuver must be a SpinUp or a TorqueSlew, got {maneuver!r}")
    check_choice(model, "model", ("foam", "tlam"))
    t_end = check_finite(t_end_s, "t_end_s")
    if not t_end > 0:
        raise ValueError(f"t_end_s must be > 0, got {t_end_s!r}")
    check_modes(modes)
    check_flag(full, "full")
    check_choice(axial, "axial", AXIAL_TREATMENTS)
    check_choice(method, "method", METHODS)
    for value, name in ((rtol, "rtol"), (atol, "atol")):
        v = check_finite(value, name)
        if not 0 < v < 1:
            raise ValueError(f"{name} must be in (0, 1), got {value!r}")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")


def simulate(satellite: Satellite, maneuver: Maneuver, model: str = "foam",
             t_end_s: float = 60.0, modes: int = 5, full: bool = False,
             axial: str = "dynamic", method: str = "compiled",
             rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
             samples: int = DEFAULT_SAMPLES, fixed_step_s: float | None = None) -> Trajectory:
    """Fly a maneuver from rest and return the sampled trajectory.

    Parameters
    ----------
    satellite : Satellite
        Physical parameters (in-plane bending).
    maneuver : SpinUp or TorqueSlew
        Prescribed hub rate, or torque on a free hub.
    model : {"foam", "tlam"}
        FOAM keeps the foreshortening (centrifugal stiffening); TLAM drops it.
    t_end_s : float
        End time (s), > 0.
    modes : int
        Assumed modes per field, >= 1.
    full : bool
        Include the axial field (see ``axial``); default simplified (paper eq. 30).
    axial : {"dynamic", "quasi-static"}
        Treatment of the axial field in the full model: integrated (default; steps capped at
        the explicit stability limit of the axial modes) or condensed onto its centrifugal
        stretch (cheaper, but measured no closer to the full model than the simplified one).
    method : {"compiled", "scipy"}
        Integrator: compiled DOP853 (default) or scipy's ``solve_ivp`` DOP853 (reference).
    rtol, atol : float
        Integrator tolerances (relative; absolute in m, m/s, rad, rad/s).
    samples : int
        Number of evenly spaced sample times on [0, t_end_s] (dense output), >= 2.
    fixed_step_s : float, optional
        Compiled method only: constant steps of this size (s) with the error control off,
        for order-of-accuracy studies.

    Returns
    -------
    Trajectory
        Samples up to where the run stopped; ``status`` says whether it reached ``t_end_s``
        (``ok``), diverged (tip beyond 100 L, or a non-finite state) or failed (step size).
    """
    _check(maneuver, model, t_end_s, modes, full, axial, method, rtol, atol, samples)
    if fixed_step_s is not None:
        if method != "compiled":
            raise ValueError("fixed_step_s needs method='compiled'")
        if not check_finite(fixed_step_s, "fixed_step_s") > 0:
            raise ValueError(f"fixed_step_s must be > 0, got {fixed_step_s!r}")
    treatment = axial if full else "none"
    prepared, system = _prepare(satellite, maneuver, model, modes, treatment)
    t_end = float(t_end_s)
    t_out = np.linspace(0.0, t_end, int(samples))
    bound = DIVERGENCE_MULTIPLE * satellite.length
    runner = _run_compiled if method == "compiled" else _run_scipy
    if method == "compiled":
        # load (or compile) the kernel outside the timed part: wall_s is the integration only
        compiled.integrate(np.zeros(prepared.n_state), 0.0, 1e-9, t_out[:1], rtol, atol, 1,
                           prepared.tip2, bound, system, 0.0, prepared.max_step_s)
    start = time.perf_counter()
    y_out, filled, status, t_stop, counts, reason, stop_time = runner(
        prepared, system, maneuver, t_end, t_out, rtol, atol, bound, model,
        fixed_step_s or 0.0)
    wall = time.perf_counter() - start
    times = t_out[:filled] if stop_time is None else np.append(t_out[:filled - 1], stop_time)
    return _trajectory(satellite, prepared, maneuver, model, full, treatment, modes,
                       times, y_out[:filled], status, reason, t_stop, counts, wall, method)


def sweep(satellite: Satellite, maneuvers: list[Maneuver], **options) -> list[Trajectory]:
    """Fly many maneuvers with the same options (keyword arguments of :func:`simulate`).

    Each case is one compiled call, so the cost per case is that of a single run (measured:
    64 torque amplitudes, 15.6 ms per case in all against 13.7 ms of integration).
    """
    return [simulate(satellite, maneuver, **options) for maneuver in maneuvers]


def _segments(maneuver: Maneuver, t_end: float) -> list[tuple[float, float]]:
    if maneuver.end_s < t_end:
        return [(0.0, maneuver.end_s), (maneuver.end_s, t_end)]
    return [(0.0, t_end)]


def _reason(status: int, t_stop: float, bound: float) -> str | None:
    if status == compiled.STATUS_BOUND:
        return (f"tip deflection exceeded {bound:g} m ({DIVERGENCE_MULTIPLE:g} L) "
                f"at t = {t_stop:.6g} s")
    if status == compiled.STATUS_NONFINITE:
        return f"state became non-finite at t = {t_stop:.6g} s"
    if status == compiled.STATUS_STEP:
        return f"step size collapsed or step budget exhausted at t = {t_stop:.6g} s"
    return None


def _run_compiled(prepared, system, maneuver, t_end, t_out, rtol, atol, bound, model, fixed):
    y = np.zeros(prepared.n_state)
    rows = []
    stop_time = None
    steps = rejected = evaluations = 0
    status, t_stop = compiled.STATUS_OK, 0.0
    for index, (a, b) in enumerate(_segments(maneuver, t_end)):
        # a sample on a segment boundary belongs to the first segment
        lo = 0 if index == 0 else np.searchsorted(t_out, a, side="right")
        hi = np.searchsorted(t_out, b, side="right")
        y_seg, filled, status, t_stop, s, r, e, y_stop = compiled.integrate(
            y, a, b, t_out[lo:hi], rtol, atol, MAX_STEPS, prepared.tip2, bound, system, fixed,
            prepared.max_step_s)
        steps, rejected, evaluations = steps + s, rejected + r, evaluations + e
        rows.append(y_seg[:filled])
        if status != compiled.STATUS_OK:
            if np.all(np.isfinite(y_stop)):
                stop_row = y_stop[None, :]  # where it stopped, so peaks include that state
                rows.append(stop_row)
                stop_time = t_stop
            break
        y = _state_at(y_seg, filled, hi - lo, y, a, b, t_out[lo:hi], system, rtol, atol,
                      prepared, bound, fixed)
    y_out = np.vstack(rows) if rows else np.zeros((0, prepared.n_state))
    return (y_out, len(y_out), _STATUS[status], t_stop, (steps, rejected, evaluations),
            _reason(status, t_stop, bound), stop_time)


def _state_at(y_seg, filled, wanted, y_start, a, b, t_seg, system, rtol, atol, prepared, bound,
              fixed):
    """The state at the segment's end, for the next segment's start."""
    if filled == wanted and t_seg.size and t_seg[-1] == b:
        return y_seg[filled - 1].copy()
    end, *_ = compiled.integrate(y_start, a, b, np.array([b]), rtol, atol, MAX_STEPS,
                                 prepared.tip2, bound, system, fixed, prepared.max_step_s)
    return end[0].copy()


def _run_scipy(prepared, system, maneuver, t_end, t_out, rtol, atol, bound, model, fixed):
    eom = EquationsOfMotion(prepared.matrices, model=model, full=prepared.axial == "dynamic")
    rhs = _numpy_rhs(eom, prepared, maneuver)
    n2 = prepared.matrices.modes
    i2 = prepared.n_state - 2 * n2

    def beyond(t, y):
        return bound - abs(prepared.tip2 @ y[i2:i2 + n2])

    beyond.terminal = True
    y = np.zeros(prepared.n_state)
    rows, steps, evaluations = [], 0, 0
    status, t_stop, reason = "ok", 0.0, None
    for index, (a, b) in enumerate(_segments(maneuver, t_end)):
        lo = 0 if index == 0 else np.searchsorted(t_out, a, side="right")
        hi = np.searchsorted(t_out, b, side="right")
        with np.errstate(all="ignore"):
            sol = solve_ivp(rhs, (a, b), y, method="DOP853", t_eval=t_out[lo:hi], rtol=rtol,
                            atol=atol, events=beyond, dense_output=True,
                            max_step=prepared.max_step_s)
        evaluations += sol.nfev
        steps += len(sol.sol.ts) - 1  # accepted steps: the dense output's step boundaries
        rows.append(sol.y.T)
        t_stop = float(sol.t[-1]) if sol.t.size else a
        if sol.status == 1:
            t_stop = float(sol.t_events[0][0])
            status, reason = "diverged", _reason(compiled.STATUS_BOUND, t_stop, bound)
            break
        if sol.status != 0 or not np.all(np.isfinite(sol.y)):
            status = "diverged" if not np.all(np.isfinite(sol.y)) else "failed"
            reason = f"solve_ivp stopped at t = {t_stop:.6g} s: {sol.message}"
            break
        y = sol.sol(b)
        t_stop = b
    stop_time = None
    if status == "diverged" and sol.status == 1:
        rows.append(sol.y_events[0][:1])  # the state where the bound was crossed
        stop_time = t_stop
    y_out = np.vstack(rows)
    finite = np.all(np.isfinite(y_out), axis=1)
    y_out = y_out[: np.argmin(finite) if not finite.all() else len(y_out)]
    return y_out, len(y_out), status, t_stop, (steps, 0, evaluations), reason, stop_time


def _numpy_rhs(eom: EquationsOfMotion, prepared: _Model, maneuver: Maneuver):
    """A straightforward right-hand side: mass matrix and forces rebuilt and solved per call."""
    m = prepared.matrices
    n = m.modes
    axial = prepared.axial

    def coordinates(theta, q1, q2):
        return np.concatenate([[theta], q1, q2]) if eom.full else np.concatenate([[theta], q2])

    if prepared.free:
        def rhs(t, y):
            torque = float(maneuver.torque(t))
            if axial == "quasi-static":
                return _condensed_free(eom, m, y, torque)
            dof = eom.dof
            eta, eta_dot = _free_split(y, eom)
            return np.concatenate([eta_dot, eom.accelerations(eta, eta_dot, torque)])[
                _free_order(dof, eom.full, n)]
        return rhs

    def rhs(t, y):
        theta, rate, accel = maneuver.angle(t), maneuver.rate(t), maneuver.acceleration(t)
        if axial == "dynamic":
            q1, u1, q2, u2 = np.split(y, 4)
        else:
            q2, u2 = np.split(y, 2)
            q1 = u1 = np.zeros(n)
        if axial == "quasi-static":
            q1 = _stretch(m, float(rate))
        if axial == "none":
            eta = coordinates(float(theta), q1, q2)
            eta_dot = coordinates(float(rate), u1, u2)
            return np.concatenate([u2, eom.elastic_accelerations(eta, eta_dot, float(accel))])
        full_eom = EquationsOfMotion(m, model=eom.model, full=True)
        eta = np.concatenate([[theta], q1, q2])
        eta_dot = np.concatenate([[rate], u1, u2])
        if axial == "dynamic":
            acc = full_eom.elastic_accelerations(eta, eta_dot, float(accel))
            return np.concatenate([u1, acc[:n], u2, acc[n:]])
        mass = full_eom.mass_matrix(eta)
        force = full_eom.generalized_forces(eta, eta_dot)
        rows = slice(1 + n, None)
        acc2 = np.linalg.solve(mass[rows, rows], force[rows] - mass[rows, 0] * accel)
        return np.concatenate([u2, acc2])

    return rhs


def _stretch(m: ModalMatrices, rate: float) -> np.ndarray:
    return np.linalg.solve(m.K1 - rate**2 * m.M1, rate**2 * m.V1)


def _free_split(y, eom):
    """Compiled layout (θ, θ̇, q1, q̇1, q2, q̇2) → (η, η̇) of the equations of motion."""
    n = eom.modes
    if eom.full:
        theta, rate, q1, u1, q2, u2 = y[0], y[1], y[2:2 + n], y[2 + n:2 + 2 * n], \
            y[2 + 2 * n:2 + 3 * n], y[2 + 3 * n:]
        return np.concatenate([[theta], q1, q2]), np.concatenate([[rate], u1, u2])
    return np.concatenate([[y[0]], y[2:2 + n]]), np.concatenate([[y[1]], y[2 + n:]])


def _free_order(dof, full, n):
    """Index map (η, η̇) → compiled layout."""
    if full:
        return np.concatenate([[0, dof], np.arange(1, 1 + n), dof + np.arange(1, 1 + n),
                               np.arange(1 + n, dof), dof + np.arange(1 + n, dof)])
    return np.concatenate([[0, dof], np.arange(1, dof), dof + np.arange(1, dof)])


def _condensed_free(eom, m, y, torque):
    n = m.modes
    theta, rate, q2, u2 = y[0], y[1], y[2:2 + n], y[2 + n:]
    q1 = _stretch(m, float(rate))
    full_eom = EquationsOfMotion(m, model=eom.model, full=True)
    eta = np.concatenate([[theta], q1, q2])
    eta_dot = np.concatenate([[rate], np.zeros(n), u2])
    mass = full_eom.mass_matrix(eta)
    force = full_eom.generalized_forces(eta, eta_dot, torque)
    keep = np.concatenate([[0], np.arange(1 + n, 1 + 2 * n)])
    acc = np.linalg.solve(mass[np.ix_(keep, keep)], force[keep])
    return np.concatenate([[rate, acc[0]], u2, acc[1:]])


def _trajectory(satellite, prepared, maneuver, model, full, treatment, modes, t, y, status,
                reason, t_stop, counts, wall, method) -> Trajectory:
    m = prepared.matrices
    n = modes
    off = 2 if prepared.free else 0
    n1 = n if treatment == "dynamic" else 0
    q2 = y[:, off + 2 * n1:off + 2 * n1 + n]
    u2 = y[:, off + 2 * n1 + n:]
    if prepared.free:
        theta, rate = y[:, 0], y[:, 1]
    else:
        theta, rate = maneuver.angle(t), maneuver.rate(t)
    if treatment == "dynamic":
        q1, u1 = y[:, off:off + n], y[:, off + n:off + 2 * n]
    elif treatment == "quasi-static":
        q1 = np.array([_stretch(m, float(w)) for w in rate]).reshape(-1, n)
        u1 = np.zeros_like(q1)
    else:
        q1 = u1 = None
    energy, momentum, jacobi = _energies(m, prepared.foam, rate, q1, u1, q2, u2)
    tip = q2 @ prepared.tip2
    tip_axial = None
    if q1 is not None:
        tip_axial = q1 @ prepared.tip1 - prepared.foam * 0.5 * np.einsum(
            "ta,ab,tb->t", q2, prepared.s_tip, q2)
    return Trajectory(maneuver=maneuver, model=model, full=full, axial=treatment, modes=n,
                      t_s=t, theta_rad=np.asarray(theta, float),
                      omega_rad_s=np.asarray(rate, float),
                      q2=q2, q1=q1, tip_deflection_m=tip, tip_axial_m=tip_axial,
                      energy_j=energy, momentum_kg_m2_s=momentum, jacobi_j=jacobi,
                      status=status, stop_reason=reason, t_stop_s=float(t_stop),
                      steps=counts[0], rejected=counts[1], evaluations=counts[2], wall_s=wall,
                      method=method)


def _energies(m: ModalMatrices, foam: float, rate, q1, u1, q2, u2):
    """T + U, ∂T/∂θ̇ and the Jacobi integral T₂ + U − T₀ at every sample (vectorized)."""
    def quad(a, mat, b):
        return np.einsum("ta,ab,tb->t", a, mat, b)

    inertia = m.rigid_inertia + quad(q2, m.M2 - foam * m.D, q2)
    coupling = u2 @ m.V2
    elastic_t = 0.5 * quad(u2, m.M2, u2)
    strain = 0.5 * quad(q2, m.K2, q2)
    if q1 is not None:
        inertia = inertia + 2 * (q1 @ m.V1) + quad(q1, m.M1, q1)
        coupling = coupling + quad(q1, m.R, u2) - quad(q2, m.R.T, u1)
        elastic_t = elastic_t + 0.5 * quad(u1, m.M1, u1)
        strain = strain + 0.5 * quad(q1, m.K1, q1)
    rigid_t = 0.5 * rate**2 * inertia
    energy = rigid_t + rate * coupling + elastic_t + strain
    momentum = rate * inertia + coupling
    jacobi = elastic_t + strain - rigid_t
    return energy, momentum, jacobi
