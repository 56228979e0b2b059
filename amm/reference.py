"""The reference integration: scipy's ``solve_ivp`` DOP853 on a straightforward numpy
right-hand side.

The right-hand side rebuilds the mass matrix and generalized forces of
:class:`amm.equations.EquationsOfMotion` at every call and solves them with
``np.linalg.solve`` — the obvious implementation, independent of the compiled kernel's
Schur-complement algebra, which is what makes it a reference. It uses the compiled kernel's
state layout (θ, θ̇ for a free hub; then q1, q̇1 when the axial modes are integrated; then
q2, q̇2) so that both paths return the same arrays.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .equations import EquationsOfMotion
from .maneuvers import Maneuver
from .matrices import ModalMatrices

__all__ = ["axial_stretch", "numpy_rhs", "integrate_reference"]


def axial_stretch(matrices: ModalMatrices, rate: float) -> np.ndarray:
    """Quasi-static axial coordinates under the centrifugal load, (K1 − θ̇²M1) q1 = θ̇² V1ᵀ."""
    return np.linalg.solve(matrices.K1 - rate**2 * matrices.M1, rate**2 * matrices.V1)


def numpy_rhs(matrices: ModalMatrices, model: str, axial: str, maneuver: Maneuver,
              free: bool) -> Callable[[float, np.ndarray], np.ndarray]:
    """``f(t, y)`` for one maneuver; ``axial`` is ``none``, ``dynamic`` or ``quasi-static``."""
    n = matrices.modes
    eom = EquationsOfMotion(matrices, model=model, full=axial != "none")
    q2_rows = np.arange(1 + n, 1 + 2 * n) if eom.full else np.arange(1, 1 + n)
    q1_rows = np.arange(1, 1 + n) if axial == "dynamic" else np.arange(0)
    rows = np.concatenate([[0] if free else [], q1_rows, q2_rows]).astype(int)
    off = 2 if free else 0

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        if free:
            theta, rate, accel, torque = y[0], y[1], None, float(maneuver.torque(t))
        else:
            theta, rate = float(maneuver.angle(t)), float(maneuver.rate(t))
            accel, torque = float(maneuver.acceleration(t)), 0.0
        if axial == "dynamic":
            q1, u1, q2, u2 = np.split(y[off:], 4)
        else:
            q2, u2 = np.split(y[off:], 2)
            q1 = axial_stretch(matrices, rate) if axial == "quasi-static" else None
            u1 = np.zeros(n) if q1 is not None else None
        eta = np.concatenate([[theta]] + ([q1] if eom.full else []) + [q2])
        eta_dot = np.concatenate([[rate]] + ([u1] if eom.full else []) + [u2])
        mass = eom.mass_matrix(eta)
        force = eom.generalized_forces(eta, eta_dot, torque)
        rhs_rows = force[rows] if free else force[rows] - mass[rows, 0] * accel
        acc = np.linalg.solve(mass[np.ix_(rows, rows)], rhs_rows)
        parts = [[rate, acc[0]]] if free else []
        acc = acc[1:] if free else acc
        if axial == "dynamic":
            parts += [u1, acc[:n]]
            acc = acc[n:]
        parts += [u2, acc]
        return np.concatenate(parts)

    return rhs


class _BudgetUsedUp(Exception):
    """Raised from the right-hand side when the run has used its step budget."""

    def __init__(self, t: float) -> None:
        super().__init__(t)
        self.t = t


def integrate_reference(rhs, n_state: int, segments, t_out: np.ndarray, rtol: float,
                        atol: float, tip2: np.ndarray, bound: float, max_step: float,
                        max_steps: int | None = None, progress=None):
    """Integrate segment by segment with ``solve_ivp`` DOP853, stopping when |tip| > bound.

    Returns ``(y_out, status, t_stop, steps, evaluations, stop_time, message)`` with status
    ``ok``, ``diverged`` (bound crossed or non-finite) or ``failed`` (also when ``max_steps``
    is used up: DOP853 takes 12 evaluations a step, so the right-hand side stops the run past
    12 × ``max_steps`` evaluations); ``stop_time`` is set when the last row of ``y_out`` is the
    state where the bound was crossed. ``progress(t)`` is called at each segment's end.
    """
    # here, not at the top: the other integrators do not need scipy.integrate (~0.3 s)
    from scipy.integrate import solve_ivp

    call = rhs
    if max_steps is not None:
        limit, count = 12 * int(max_steps), [0]

        def call(t, y):
            count[0] += 1
            if count[0] > limit:
                raise _BudgetUsedUp(float(t))
            return rhs(t, y)

    n2 = tip2.size
    i2 = n_state - 2 * n2

    def beyond(t, y):
        return bound - abs(tip2 @ y[i2:i2 + n2])

    beyond.terminal = True
    y = np.zeros(n_state)
    rows, steps, evaluations = [], 0, 0
    status, t_stop, message, stop_time = "ok", 0.0, None, None
    for index, (a, b) in enumerate(segments):
        lo = 0 if index == 0 else np.searchsorted(t_out, a, side="right")
        hi = np.searchsorted(t_out, b, side="right")
        try:
            with np.errstate(all="ignore"):
                sol = solve_ivp(call, (a, b), y, method="DOP853", t_eval=t_out[lo:hi],
                                rtol=rtol, atol=atol, events=beyond, dense_output=True,
                                max_step=max_step)
        except _BudgetUsedUp as used_up:
            # the last state known exactly is this segment's start: the run stops there
            status, t_stop, stop_time = "failed", used_up.t, a
            rows.append(y[None, :])
            message = (f"step budget of {max_steps} steps used up at t = {used_up.t:.6g} s "
                       "(solve_ivp)")
            break
        evaluations += sol.nfev
        steps += len(sol.sol.ts) - 1  # accepted steps: the dense output's step boundaries
        rows.append(sol.y.T)
        t_stop = float(sol.t[-1]) if sol.t.size else a
        if sol.status == 1:
            t_stop = stop_time = float(sol.t_events[0][0])
            rows.append(sol.y_events[0][:1])  # the state where the bound was crossed
            status = "diverged"
            break
        if sol.status != 0 or not np.all(np.isfinite(sol.y)):
            status = "diverged" if not np.all(np.isfinite(sol.y)) else "failed"
            message = f"solve_ivp stopped at t = {t_stop:.6g} s: {sol.message}"
            break
        y = sol.sol(b)
        t_stop = b
        if progress is not None:
            progress(float(b))
    y_out = np.vstack(rows) if rows else np.zeros((0, n_state))
    finite = np.all(np.isfinite(y_out), axis=1)
    y_out = y_out[: np.argmin(finite) if not finite.all() else len(y_out)]
    return y_out, status, t_stop, steps, evaluations, stop_time, message
