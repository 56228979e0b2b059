"""Why the full model's local error estimates under-read the error the axial–bending
coupling R makes, and whether an estimate that saw it saves steps at equal tip error
(docs/theory/exponential-integrator.md §Limits). Not part of the package.

The method is that of ``frozen_spin.py`` with the linear part at rest (the shipped method,
reproduced to ~0.2 %), written once more here so that the error norm and the estimate can be
swapped: ``run(rtol, scale=..., estimate=...)``. ``diagnose`` flies a run and, at every k-th
accepted step, integrates the same step from the same state with DOP853 at rtol 1e-12 (the
step's true local error) and records it beside the two estimates, per block of the state.
"""

from __future__ import annotations

import frozen_spin as F
import numpy as np
import scipy.linalg
from scipy.integrate import solve_ivp

n = F.n
S = F.S
D = 2 * S - 1            # the state without θ: q1, q2, θ̇, u1, u2
BLOCKS = {"q1": slice(0, n), "q2": slice(n, 2 * n), "rate": slice(2 * n, 2 * n + 1),
          "u1": slice(2 * n + 1, 3 * n + 1), "u2": slice(3 * n + 1, 4 * n + 1)}
WA = float(np.sqrt(np.min(scipy.linalg.eigvalsh(F.K1, F.M1))))
CAP = 10 * np.pi / WA


def tip_rows():
    """Tip deflection and tip rate per unit of the reduced state."""
    t = np.zeros((2, D))
    t[0, BLOCKS["q2"]] = F.tip2
    t[1, BLOCKS["u2"]] = F.tip2
    return t


TIP = tip_rows()


class Method:
    """The step of the shipped method about the structure at rest (frozen_spin.run, 'rest')."""

    def __init__(self, r_scale):
        self.r_scale = r_scale
        self.A = F.linear_part(0.0, r_scale, False, False)
        self.eig = F.Eig(self.A)
        self._h = None

    def N(self, t, z):
        return F.f(t, np.concatenate([[0.0], z]), self.r_scale)[1:] - self.A @ z

    def coefficients(self, h):
        if h != self._h:
            self._h = h
            self.E, p1, p2, p3, p4 = F.phis(self.eig, h, 4, h)
            self.Eh, p1h, p2h, p3h = F.phis(self.eig, 0.5 * h, 3, h)
            Eq, q1, q2, q3 = F.phis(self.eig, 0.75 * h, 3, h)
            self.a21 = 0.5 * p1h
            self.a31, self.a32 = 0.5 * p1h - p2h, p2h
            self.a41, self.a42 = p1 - 2 * p2, p2
            a52 = 0.5 * p2h - p3 + 0.25 * p2 - 0.5 * p3h
            a54 = 0.25 * p2h - a52
            self.a51, self.a52, self.a54 = 0.5 * p1h - 2 * a52 - a54, a52, a54
            self.b1, self.b4, self.b5 = p1 - 3 * p2 + 4 * p3, -p2 + 4 * p3, 4 * p2 - 8 * p3
            P1, P2, P3 = 0.75 * q1, 0.75 ** 2 * q2, 0.75 ** 3 * q3
            self.Eq = Eq
            self.c1, self.c4, self.c5 = P1 - 3 * P2 + 4 * P3, -P2 + 4 * P3, 4 * P2 - 8 * P3
            self.defect = (6 * p4 - 3 * p3 + 0.5 * p2) / (-3 / 64)

    def step(self, t, y, N1, h):
        """The result, N at it, and the two estimates (embedded, defect)."""
        self.coefficients(h)
        U2 = self.Eh @ y + h * (self.a21 @ N1)
        N2 = self.N(t + h / 2, U2)
        U3 = self.Eh @ y + h * (self.a31 @ N1 + self.a32 @ N2)
        N3 = self.N(t + h / 2, U3)
        U4 = self.E @ y + h * (self.a41 @ N1 + self.a42 @ (N2 + N3))
        N4 = self.N(t + h, U4)
        U5 = self.Eh @ y + h * (self.a51 @ N1 + self.a52 @ (N2 + N3) + self.a54 @ N4)
        N5 = self.N(t + h / 2, U5)
        ynew = self.E @ y + h * (self.b1 @ N1 + self.b4 @ N4 + self.b5 @ N5)
        Nnew = self.N(t + h, ynew)
        yq = self.Eq @ y + h * (self.c1 @ N1 + self.c4 @ N4 + self.c5 @ N5)
        Nq = self.N(t + 0.75 * h, yq)
        e1 = h * self.b5 @ (N5 - 0.5 * (N2 + N3))
        e2 = h * self.defect @ (Nq - (-0.125 * N1 + 0.75 * N5 + 0.375 * N4))
        self.stages = (N1, N4, N5)
        return ynew, Nnew, e1, e2

    def dense(self, t, y, h, theta):
        N1, N4, N5 = self.stages
        Ed, d1, d2, d3 = F.phis(self.eig, theta * h, 3, h)
        Q1, Q2, Q3 = theta * d1, theta ** 2 * d2, theta ** 3 * d3
        return Ed @ y + h * ((Q1 - 3 * Q2 + 4 * Q3) @ N1 + (-Q2 + 4 * Q3) @ N4
                             + (4 * Q2 - 8 * Q3) @ N5)


def exact_step(t, y, h, r_scale):
    """The step from the same state by DOP853 at rtol 1e-12 (the true local solution)."""
    def rhs(tt, z):
        return F.f(tt, np.concatenate([[0.0], z]), r_scale)[1:]
    sol = solve_ivp(rhs, (t, t + h), y, "DOP853", rtol=1e-12, atol=1e-16)
    return sol.y[:, -1]


def shipped_scale(y, ynew, rtol, atol):
    return atol + np.maximum(np.abs(y), np.abs(ynew)) * rtol


def run(rtol, r_scale=1.0, scale=shipped_scale, estimate=None, t_out=F.T_OUT, fixed=None,
        diagnose_every=0, record=None, order=4, t0=0.0, y0=None,
        t_end=F.T_END, final=None):
    """Fly the τ0 = 300 N·m slew as frozen_spin.run('rest'). ``scale(y, ynew, rtol, atol)``
    gives the per-component tolerance; ``estimate(method, t, y, h, ynew, e1, e2)`` the error
    vector(s) normed (default: the larger of e1, e2). Returns tip, steps, rejected."""
    atol = rtol * 1e-2
    method = Method(r_scale)
    t = t0
    h = fixed if fixed else min(1e-3 * F.T_END, CAP)
    y = np.zeros(D) if y0 is None else y0.copy()
    N1 = method.N(t, y)
    out = np.zeros((t_out.size, D))
    oi = 1
    steps = rejected = 0
    prev_err, prev_rej = 1.0, False
    seg_end = F.CASE.period_s
    COAST[0] = False
    while t < t_end - 1e-12:
        if t >= seg_end:
            seg_end = t_end
            COAST[0] = True
            h = fixed if fixed else min(1e-3 * (t_end - F.CASE.period_s), CAP)
            prev_rej = False
        h = min(h, CAP) if not fixed else h
        if t + h > seg_end:
            h = seg_end - t
        ynew, Nnew, e1, e2 = method.step(t, y, N1, h)
        sc = scale(y, ynew, rtol, atol)
        vectors = (e1, e2) if estimate is None else estimate(method, t, y, h, ynew, e1, e2)
        err = np.sqrt(max(np.sum((e / sc) ** 2) for e in vectors) / D)
        if fixed:
            err = 0.5
        if err >= 1.0:
            h *= max(0.2, 0.9 * err ** (-1 / order))
            rejected += 1
            prev_rej = True
            continue
        if diagnose_every and steps % diagnose_every == 0 and record is not None:
            true = ynew - exact_step(t, y, h, r_scale)
            record.append(dict(t=t, h=h, sc=sc, true=true, e1=e1, e2=e2,
                               vectors=vectors, y=y.copy()))
        tn = t + h
        while oi < t_out.size and t_out[oi] <= tn + 1e-12:
            out[oi] = method.dense(t, y, h, (t_out[oi] - t) / h)
            oi += 1
        factor = 5.0 if err == 0 else min(
            5.0, 0.9 * err ** (-0.7 / order) * prev_err ** (0.4 / order))
        prev_err = max(err, 1e-4)
        if prev_rej:
            factor = min(1.0, factor)
        prev_rej = False
        t, y, N1 = tn, ynew, Nnew
        steps += 1
        if not fixed:
            h *= factor
    if final is not None:
        final.append(y)
    return out @ TIP[0], steps, rejected


_REF = {}
COAST = [False]   # the run is past the end of the pulse (for diagnostic scales)


def reference(r_scale=1.0):
    """DOP853 at rtol 1e-11 (R = 1, the product's compiled path) or this method at 1e-12."""
    if r_scale not in _REF:
        path = f"/tmp/estimator_ref_{r_scale}.npy"
        try:
            _REF[r_scale] = np.load(path)
        except OSError:
            _REF[r_scale] = F.reference(r_scale)
            np.save(path, _REF[r_scale])
    return _REF[r_scale]


def tip_error(tip, r_scale=1.0):
    return float(np.abs(tip - reference(r_scale)).max())
