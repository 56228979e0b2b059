"""Compiled maneuver integrator: an adaptive DOP853 loop with dense output, in numba.

The whole integration — stages, error control, dense output at the requested sample times and
the divergence checks — runs in compiled calls around the right-hand sides of
:mod:`amm.kernels`, so Python is entered once per chunk of steps instead of once per stage.
A run is integrated in chunks of a bounded number of steps (``max_steps`` per call, resumed
with the step size the previous chunk ended with): the same step sequence as one call, and
Python gets the chance to deliver Ctrl-C between chunks.

The method is Dormand & Prince's 8(5,3) pair with its 7th-order dense output (Hairer, Nørsett
& Wanner, *Solving ODEs I*, §II.5 and §II.6); the tableau is read from scipy, whose own DOP853
(``solve_ivp``) is the reference the tests hold this one to. Step-size control follows the
same book: safety 0.9, growth in [0.2, 10], error exponent −1/8, initial step as in §II.4.

The error norm (and the initial step's norms) are taken on the state in assumed-mode
coordinates (θ, θ̇, q2, u2) whatever coordinates a variant integrates: for the modal variant
one n×n product per block and step maps η back (q2 = Φη), so its steps are those of the
assumed-mode variant and of scipy. The stage sums run with the stage index outside and the
components inside (contiguous, vectorized), summing in the same order as before.
"""

from __future__ import annotations

import importlib.util
import math
import os

import numba as nb
import numpy as np
import scipy

from ._codes import I_BASIS, I_N, I_VARIANT, I_WIDTH, PROFILE_SPIN_UP, PROFILE_TORQUE, WORK_ROWS
from .kernels import SYSTEM_TYPES, by_symbol, call_rhs, hub_motion, jit, rhs, variant_entry

__all__ = ["integrate", "workspace", "initial_step", "hub_motion", "STATUS_OK", "STATUS_BOUND",
           "STATUS_NONFINITE", "STATUS_STEP", "STATUS_CHUNK", "PROFILE_SPIN_UP", "PROFILE_TORQUE"]

def _dop853_tableau():
    """scipy's DOP853 coefficients (``scipy/integrate/_ivp/dop853_coefficients.py``, which
    imports numpy only), loaded from their file: importing them as a module imports the whole
    ``scipy.integrate`` package first, ~0.14 s of every maneuver command's start-up for a few
    constant arrays. Falls back to the import if the file moves."""
    path = os.path.join(os.path.dirname(scipy.__file__), "integrate", "_ivp",
                        "dop853_coefficients.py")
    if os.path.isfile(path):
        spec = importlib.util.spec_from_file_location("_amm_dop853_coefficients", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module
    from scipy.integrate._ivp import dop853_coefficients

    return dop853_coefficients


_tableau = _dop853_tableau()
_A = np.ascontiguousarray(_tableau.A, dtype=np.float64)
_C = np.ascontiguousarray(_tableau.C, dtype=np.float64)
_E3 = np.ascontiguousarray(_tableau.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_tableau.E5, dtype=np.float64)
_D = np.ascontiguousarray(_tableau.D, dtype=np.float64)
_STAGES = 12
_EXTENDED = 16

STATUS_OK = 0
STATUS_BOUND = 1       # tip deflection beyond the bound
STATUS_NONFINITE = 2   # the state stopped being finite
STATUS_STEP = 3        # step size collapsed (below 1e-14 |t|)
STATUS_CHUNK = 4       # this call's step allowance is used up: resume from (t, y, h)

# Explicit signatures (see amm.kernels): one specialization per function, compiled or loaded
# from numba's cache when this module is imported.
_F, _I, _VEC, _MAT = nb.float64, nb.int64, nb.float64[::1], nb.float64[:, ::1]
_SYS = SYSTEM_TYPES
WORKSPACE_TYPES = (_MAT,) * 6
_INTEGRATE_SIG = nb.types.Tuple((_I, _I, _F, _I, _I, _I, _F, nb.boolean))(
    _VEC, _F, _F, _VEC, _F, _F, _I, _VEC, _I, _F, nb.types.Tuple(_SYS), _F, _F, _F,
    nb.boolean, _I, _MAT, _VEC, nb.types.Tuple(WORKSPACE_TYPES))


_Y, _STAGE, _NEW = 0, 1, 2   # rows of the state buffer: accepted state, stage, step result
# rows of the buffer the error is measured in (the assumed-mode coordinates): y, y_new, the
# 5th- and 3rd-order error estimates
_PY, _PNEW, _P5, _P3 = 0, 1, 2, 3


@jit(nb.void(_MAT, _I, _MAT, _I, _MAT, _I, _I), refcounts=False, wrapper=False, ssa=False)
def _to_assumed(src, row, dst, drow, phi, off, nb_):
    """dst[drow] = the state src[row] in assumed-mode coordinates: the first ``off`` entries
    (hub) as they are, then q2 = Φη and u2 = Φη̇. ``nb_ = 0``: the state already is."""
    m = src.shape[1]
    if nb_ == 0:
        for i in range(m):
            dst[drow, i] = src[row, i]
        return
    for i in range(off):
        dst[drow, i] = src[row, i]
    for block in range(2):
        base = off + block * nb_
        for i in range(nb_):
            acc = 0.0
            for j in range(nb_):
                acc += phi[i, j] * src[row, base + j]
            dst[drow, base + i] = acc


_call_to_assumed = by_symbol(_to_assumed, "amm.compiled._to_assumed")


def workspace(n_state: int, system: tuple) -> tuple:
    """The work arrays of :func:`integrate` for a state of ``n_state`` entries: allocated
    here, once per run, so the compiled loop allocates nothing: it is compiled without
    reference counting, and neither integrator compiles numba's allocation code (with the
    exponential integrator's workspace, 0.6 s less cold compile for all paths,
    docs/guide/performance.md). Every entry is written before it is read in each call, so
    one workspace serves all the chunks of a run."""
    n = n_state
    return (np.zeros((_EXTENDED, n)), np.zeros((WORK_ROWS, int(system[0][I_WIDTH]))),
            np.zeros((3, n)), np.zeros((4, n)), np.zeros((2, n)), np.zeros((7, n)))


@jit(_INTEGRATE_SIG, refcounts=False, ssa=False)
def integrate(y0, t0, t_end, t_out, rtol, atol, max_steps, tip2, i2, bound, system,
              fixed_step, max_step, h_start, rejected_before, kernel, y_out, y_stop, arrays):
    """Integrate from ``t0`` towards ``t_end``; return samples at ``t_out`` (sorted, > t0
    except on a first call).

    ``system`` is the ``(ints, reals, ops, vecs)`` tuple of :func:`amm.systems.compiled_system`.
    ``i2`` is where the transverse coordinates start in the state: the tip is
    ``tip2 · y[i2:i2 + tip2.size]``. The first step is ``h_start`` (> 0: :func:`initial_step`
    at a segment's start, the step a previous chunk ended with when resuming, with
    ``rejected_before``, whether its last step attempt was rejected). At most ``max_steps``
    steps are taken. ``kernel`` is :func:`amm.kernels.rhs_address`, kept for the callers: the
    integrator calls the variant's compiled entry (:func:`amm.kernels.variant_entry`), which
    is what :func:`amm.kernels.rhs` dispatches to.

    The samples are written to the rows of ``y_out`` (at least ``t_out.size`` rows), the last
    accepted state to ``y_stop``; ``arrays`` is :func:`workspace`. Returns ``(filled, status,
    t_stop, steps, rejected, evaluations, h_next, rejected_last)``: rows of ``y_out`` past
    ``filled`` are unset because the call stopped at ``t_stop`` with ``status``
    (``STATUS_CHUNK`` when the step allowance ran out). Divergence is checked after every
    accepted step: |tip| > bound, or a non-finite state. ``fixed_step > 0`` switches the
    error control off and takes steps of that size (the last one shortened to land on
    ``t_end``): used to measure the order of the method.

    The stage sums, the error norm and the dense output are written out here rather than in
    inlined helpers: numba's inliner runs its front end over a helper again at every call
    site, ~0.2 s of this function's cold compile for the same code (docs/guide/performance.md).
    """
    ints, reals, ops, vecs = system
    k, rhs_work, ys, phys, err, coeffs = arrays
    n = y0.size
    # element-wise copies: a whole-row assignment would compile numba's broadcasting
    # machinery (~1 s of cold compile time)
    for i in range(n):
        ys[_Y, i] = y0[i]
    # the error is measured in assumed-mode coordinates whatever the integrated ones, so a
    # change of coordinates (amm.systems, VARIANT_MODAL) keeps the step sequence
    basis = ints[I_BASIS]
    nb_ = ints[I_N] if basis >= 0 else 0
    phi = ops[basis if basis >= 0 else 0]  # (an int max() compiles an overload of its own)
    off = n - 2 * nb_
    _call_to_assumed(ys, _Y, phys, _PY, phi, off, nb_)
    entry = variant_entry(ints[I_VARIANT])
    call_rhs(entry, t0, ys, _Y, k, 0, ints, reals, ops, vecs, rhs_work)
    evaluations = 1
    h = h_start

    t = t0
    out_i = 0
    while out_i < t_out.size and t_out[out_i] <= t0:
        for i in range(n):
            y_out[out_i, i] = ys[_Y, i]
        out_i += 1
    steps = 0
    rejected = 0
    status = STATUS_OK
    previous_rejected = rejected_before
    while t < t_end:
        if steps >= max_steps:
            status = STATUS_CHUNK
            break
        if h < 1e-14 * max(1.0, abs(t)):
            status = STATUS_STEP
            break
        h = min(h, max_step)
        if t + h > t_end:
            h = t_end - t
        # stages 1–12, and 13–15 (dense output) once the step is accepted and a sample falls
        # in it; A[12] = B, so stage 12 is the step's result and k[12] = f(t + h, y_new)
        last = _STAGES
        s = 1
        error = 0.0
        while s <= last:
            target = _NEW if s == _STAGES else _STAGE
            # ys[target] = ys[_Y] + h Σ_{j<s} A[s, j] k[j], the sum in ascending j for every
            # component: the stage index outside, so the inner loop runs over contiguous
            # components (and DOP853's zero coefficients are skipped)
            a0 = _A[s, 0]
            for i in range(n):
                ys[target, i] = a0 * k[0, i]
            for j in range(1, s):
                a = _A[s, j]
                if a != 0.0:
                    for i in range(n):
                        ys[target, i] += a * k[j, i]
            for i in range(n):
                ys[target, i] = ys[_Y, i] + h * ys[target, i]
            call_rhs(entry, t + _C[s] * h, ys, target, k, s, ints, reals, ops, vecs, rhs_work)
            if s == _STAGES:
                evaluations += _STAGES
                # the combined 5th/3rd-order error estimate in the tolerance norm, with the
                # state and the estimates in assumed-mode coordinates (phys[_PY] holds y)
                for i in range(n):
                    a5 = 0.0
                    a3 = 0.0
                    for j in range(_STAGES + 1):
                        a5 += _E5[j] * k[j, i]
                        a3 += _E3[j] * k[j, i]
                    err[0, i] = a5
                    err[1, i] = a3
                _call_to_assumed(ys, _NEW, phys, _PNEW, phi, off, nb_)
                _call_to_assumed(err, 0, phys, _P5, phi, off, nb_)
                _call_to_assumed(err, 1, phys, _P3, phi, off, nb_)
                e5 = 0.0
                e3 = 0.0
                for i in range(n):
                    sc = atol + max(abs(phys[_PY, i]), abs(phys[_PNEW, i])) * rtol
                    e5 += (phys[_P5, i] / sc) ** 2
                    e3 += (phys[_P3, i] / sc) ** 2
                if e5 != 0.0 or e3 != 0.0:
                    error = abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)
                if not math.isfinite(error):
                    finite = True
                    for i in range(n):
                        if not math.isfinite(ys[_NEW, i]):
                            finite = False
                    if not finite:
                        break
                    error = 1e10
                if fixed_step > 0.0:
                    error = 0.5  # fixed steps (order studies): every step accepted, h kept
                if error < 1.0 and out_i < t_out.size and t_out[out_i] <= t + h:
                    last = _EXTENDED - 1
                    evaluations += _EXTENDED - _STAGES - 1
            s += 1
        if not math.isfinite(error):
            status = STATUS_NONFINITE
            break
        if error >= 1.0:
            h *= max(0.2, 0.9 * error ** (-1.0 / 8.0))
            rejected += 1
            previous_rejected = True
            continue
        t_new = t + h
        if last == _EXTENDED - 1:
            # the 7th-order dense output's coefficients of the step (scipy's layout), then
            # the samples in it: the nested product of scipy's DOP853 output
            for i in range(n):
                delta = ys[_NEW, i] - ys[_Y, i]
                coeffs[0, i] = delta
                coeffs[1, i] = h * k[0, i] - delta
                coeffs[2, i] = 2.0 * delta - h * (k[_STAGES, i] + k[0, i])
                for row in range(4):
                    acc = 0.0
                    for j in range(_EXTENDED):
                        acc += _D[row, j] * k[j, i]
                    coeffs[3 + row, i] = h * acc
            while out_i < t_out.size and t_out[out_i] <= t_new:
                x = (t_out[out_i] - t) / h
                r = 1.0 - x
                for i in range(n):
                    acc = coeffs[6, i] * x
                    acc = (acc + coeffs[5, i]) * r
                    acc = (acc + coeffs[4, i]) * x
                    acc = (acc + coeffs[3, i]) * r
                    acc = (acc + coeffs[2, i]) * x
                    acc = (acc + coeffs[1, i]) * r
                    acc = (acc + coeffs[0, i]) * x
                    y_out[out_i, i] = ys[_Y, i] + acc
                out_i += 1
        factor = 10.0 if error == 0.0 else min(10.0, 0.9 * error ** (-1.0 / 8.0))
        if previous_rejected:
            factor = min(1.0, factor)
        previous_rejected = False
        t = t_new
        finite = True
        for i in range(n):
            value = ys[_NEW, i]
            ys[_Y, i] = value
            k[0, i] = k[_STAGES, i]
            phys[_PY, i] = phys[_PNEW, i]
            if not math.isfinite(value):
                finite = False
        h = fixed_step if fixed_step > 0.0 else h * factor
        steps += 1
        if not finite:
            status = STATUS_NONFINITE
            break
        tip = 0.0
        for i in range(tip2.size):
            tip += tip2[i] * ys[_Y, i2 + i]
        if abs(tip) > bound:
            status = STATUS_BOUND
            break
    for i in range(n):
        y_stop[i] = ys[_Y, i]
    return out_i, status, t, steps, rejected, evaluations, h, previous_rejected


def initial_step(y0: np.ndarray, t0: float, t_end: float, rtol: float, atol: float,
                 system: tuple) -> float:
    """The first step of an integration from (t0, y0) (Hairer, Nørsett & Wanner §II.4, as in
    scipy's DOP853), with the norms taken on the assumed-mode state like the error's.

    Computed here in Python (two calls of the compiled right-hand side, a few µs): inside
    :func:`integrate` it would cost ~0.3 s of its cold compile for something done once per
    segment.
    """
    ints, _, ops, _ = system
    n = y0.size
    work = np.zeros((WORK_ROWS, int(ints[I_WIDTH])))
    ys = np.zeros((2, n))
    ys[0] = y0
    f = np.zeros((2, n))
    rhs(t0, ys, 0, f, 0, *system, work)
    basis = int(ints[I_BASIS])
    hub, phi = n, None
    if basis >= 0:
        phi = ops[basis, :ints[I_N], :ints[I_N]]
        hub = n - 2 * phi.shape[0]

    def assumed(x: np.ndarray) -> np.ndarray:
        if phi is None:
            return x
        m = phi.shape[0]
        return np.concatenate([x[:hub], phi @ x[hub:hub + m], phi @ x[hub + m:]])

    scale = atol + np.abs(assumed(y0)) * rtol

    def rms(x: np.ndarray) -> float:
        return float(np.sqrt(np.mean((assumed(x) / scale) ** 2)))

    d0, d1 = rms(y0), rms(f[0])
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_end - t0)
    ys[1] = y0 + h0 * f[0]
    rhs(t0 + h0, ys, 1, f, 1, *system, work)
    d2 = rms(f[1] - f[0]) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, t_end - t0)
