"""The full model's load N of the exponential integrator, evaluated in the rest modes.

The exponential integrator (:mod:`amm.exponential`) splits ``M(x) ẍ = F(x, ẋ)`` about the
structure at rest and needs, at each stage, ``N = Ψᵀ(M0 ẍ + K0 x)`` in the modes Ψ of the rest
problem. Going through the physical state (x = Ψξ, the kernel's ẍ, back with ΨᵀM0) costs
four products with the (2n+1)-square Ψ and eleven n-square ones in the kernel; here N is
formed from five products with the rest-mode images of the coupling matrices, about a fifth of
the arithmetic (docs/theory/exponential-integrator.md, "The full model's load").

The rest problem separates into the axial block (modes Ψ1 of (K1, M1), coordinates ζ,
q1 = Ψ1ζ) and the hub–bending block (modes of the hub and bending rows, coordinates η;
θ = ψh·η with a free hub, q2 = Ψq η). With a free hub the integrator's coordinates are the
shifted ones of :mod:`amm.shifted_hub`, (φ, q1, q̃2) = Ψξ. The deflection-dependent mass is a
rank-two change of M0 in the hub row and column, M(x) = M0 + e0wᵀ + we0ᵀ with
w = (ΔI/2, −Rq2, Rᵀq1), so

    N = Ỹ − p σ − w̃ θ̈,      σ = wᵀẍ + c̈,

where Ỹ = Ψᵀ(F + K0x + K2c2 c/Js) holds the spin, Coriolis and hub-torque terms, p = Ψᵀe0 (the
hub row of Ψ), w̃ = Ψᵀw, and (θ̈, σ, c̈) solve a 3 × 3 system from θ̈ = φ̈ + c̈/Js,
σ − c̈ = wᵀẍ and c̈ = zᵀx̃'' + 2u1ᵀRũ2 (z = (0, Rq̃2, Rᵀq1)), with x̃'' = Ψ(N − μξ). A prescribed
hub has no hub row and no shift: N = Ψᵀ(F + K0x) with θ̇, θ̈ given.

The images precomputed once per run (:func:`full_load_arrays`): R̃ = Ψ1ᵀRΨq, G̃ = ΨqᵀGΨq
(G = M2_spin − D in FOAM, M2_spin in TLAM), Ψ1ᵀV1, Ψ1ᵀRc2, ΨqᵀGc2, ΨqᵀK2c2, c2ᵀGc2 and the
hub row ψh (free hub) or ΨqᵀV2 (prescribed hub). The model is that of
:func:`amm.kernels.rhs`' full variant, and the tests check that both give the same N to
round-off (tests/test_modal_loads.py).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ._codes import I_FREE, I_N, I_PROFILE, R_P0, R_P1, R_SCHUR0
from .kernels import by_symbol, hub_motion, jit

__all__ = ["full_load_arrays", "call_full_load", "FULL_LOAD_TYPES", "SCRATCH_ROWS"]

_F, _I, _VEC, _MAT = nb.float64, nb.int64, nb.float64[::1], nb.float64[:, ::1]
_IVEC = nb.int64[::1]
FULL_LOAD_TYPES = (_IVEC, _MAT, _MAT)
"""Types of (index, coupling, coupling_vecs) in the integrator's split tuple."""
SCRATCH_ROWS = 9
"""Rows of the (rows, n + 1) scratch the load writes."""

# rows of coupling_vecs
_V1, _RC, _GC, _KC, _HUB, _SCALARS = 0, 1, 2, 3, 4, 5


@jit(nb.void(_F, _MAT, _I, _MAT, _I, _IVEC, _VEC, _VEC, _IVEC, _MAT, _MAT, _MAT),
     refcounts=False, wrapper=False)
def _full_load(t, modal, row, loads, out_row, ints, reals, mu, index, coupling, cvecs, work):
    """loads[out_row] = N at modal[row] = (ξ, ξ̇) (see the module docstring). ``index``: the
    modal columns of the axial block (n), then of the hub–bending block (nb); ``coupling``:
    R̃ (n rows) over G̃ (nb rows); ``cvecs``: the rows _V1 … _SCALARS; ``work``: scratch."""
    m = mu.size
    n = ints[I_N]
    nb_ = m - n
    free = ints[I_FREE] != 0
    _, rate, third = hub_motion(ints[I_PROFILE], reals[R_P0], reals[R_P1], t)
    # scratch rows: 0 R̃η, 1 R̃η̇, 2 R̃ᵀζ, 3 R̃ᵀζ̇, 4 G̃η, 5 η, 6 η̇, 7 w̃ (axial), 8 w̃ (block)
    for k in range(nb_):
        b = index[n + k]
        work[5, k] = modal[row, b]
        work[6, k] = modal[row, m + b]
        work[2, k] = 0.0
        work[3, k] = 0.0
    c = c_rate = u1_ru2 = 0.0
    # one pass over R̃: its rows give R̃η and R̃η̇, and accumulated, R̃ᵀζ and R̃ᵀζ̇
    for i in range(n):
        a = index[i]
        z = modal[row, a]
        zd = modal[row, m + a]
        s = sd = 0.0
        for k in range(nb_):
            r_ik = coupling[i, k]
            s += r_ik * work[5, k]
            sd += r_ik * work[6, k]
            work[2, k] += r_ik * z
            work[3, k] += r_ik * zd
        work[0, i] = s
        work[1, i] = sd
        c += z * s
        c_rate += zd * s + z * sd
        u1_ru2 += zd * sd
    for k in range(nb_):
        s = 0.0
        for j in range(nb_):
            s += coupling[n + k, j] * work[5, j]
        work[4, k] = s
    if not free:
        # prescribed hub: N = Ψᵀ(F + K0x), θ̇ and θ̈ given; no shift
        w2 = rate * rate
        for i in range(n):
            a = index[i]
            loads[out_row, a] = (w2 * (cvecs[_V1, i] + modal[row, a])
                                 + 2.0 * rate * work[1, i] + work[0, i] * third)
        for k in range(nb_):
            loads[out_row, index[n + k]] = (w2 * work[4, k] - 2.0 * rate * work[3, k]
                                            - (cvecs[_HUB, k] + work[2, k]) * third)
        return
    js = reals[R_SCHUR0]
    shift = c / js
    shift_rate = c_rate / js
    eg = edg = gc = gcd = hub_rate = 0.0
    for k in range(nb_):
        eg += work[5, k] * work[4, k]
        edg += work[6, k] * work[4, k]
        gc += cvecs[_GC, k] * work[5, k]
        gcd += cvecs[_GC, k] * work[6, k]
        hub_rate += cvecs[_HUB, k] * work[6, k]
    gcc = cvecs[_SCALARS, 0]
    # θ̇ of the model; q2ᵀGq2 and q2ᵀGu2 with q2 = q̃2 − c2 c/Js
    rate = hub_rate + shift_rate
    q2gq2 = eg - 2.0 * shift * gc + shift * shift * gcc
    q2gu2 = edg - shift * gcd - shift_rate * gc + shift * shift_rate * gcc
    v1z = v1zd = zz = zzd = rcz = 0.0
    for i in range(n):
        a = index[i]
        z = modal[row, a]
        zd = modal[row, m + a]
        v1z += cvecs[_V1, i] * z
        v1zd += cvecs[_V1, i] * zd
        zz += z * z
        zzd += z * zd
        rcz += cvecs[_RC, i] * z
    inertia_change = 2.0 * v1z + zz + q2gq2
    hub = v1zd + zzd + q2gu2
    we = (0.5 * inertia_change - rcz) / js
    w2 = rate * rate
    torque = third - 2.0 * rate * hub
    pp = pw = pz = ww = wz = pb = wb = zb = 0.0
    for i in range(n):
        a = index[i]
        y = w2 * (cvecs[_V1, i] + modal[row, a]) + 2.0 * rate * (
            work[1, i] - cvecs[_RC, i] * shift_rate)
        w = -(work[0, i] - cvecs[_RC, i] * shift)
        zi = work[0, i]
        bi = y - mu[a] * modal[row, a]
        loads[out_row, a] = y
        work[7, i] = w
        ww += w * w
        wz += w * zi
        wb += w * bi
        zb += zi * bi
    for k in range(nb_):
        b = index[n + k]
        p = cvecs[_HUB, k]
        y = (p * torque + w2 * (work[4, k] - cvecs[_GC, k] * shift)
             - 2.0 * rate * work[3, k] + cvecs[_KC, k] * shift)
        w = p * 0.5 * inertia_change + work[2, k]
        zk = work[2, k]
        bk = y - mu[b] * work[5, k]
        loads[out_row, b] = y
        work[8, k] = w
        pp += p * p
        pw += p * w
        pz += p * zk
        ww += w * w
        wz += w * zk
        pb += p * bk
        wb += w * bk
        zb += zk * bk
    # (θ̈, σ, c̈): [[1 + pw, pp, −1/Js], [ww, 1 + pw, −(1 + we)], [wz, pz, 1]] x = rhs
    a11, a12, a13 = 1.0 + pw, pp, -1.0 / js
    a21, a22, a23 = ww, 1.0 + pw, -(1.0 + we)
    a31, a32, a33 = wz, pz, 1.0
    r1, r2, r3 = pb, wb, zb + 2.0 * u1_ru2
    det = (a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31)
           + a13 * (a21 * a32 - a22 * a31))
    accel = (r1 * (a22 * a33 - a23 * a32) - a12 * (r2 * a33 - a23 * r3)
             + a13 * (r2 * a32 - a22 * r3)) / det
    sigma = (a11 * (r2 * a33 - a23 * r3) - r1 * (a21 * a33 - a23 * a31)
             + a13 * (a21 * r3 - r2 * a31)) / det
    for i in range(n):
        loads[out_row, index[i]] -= work[7, i] * accel
    for k in range(nb_):
        loads[out_row, index[n + k]] -= cvecs[_HUB, k] * sigma + work[8, k] * accel


call_full_load = by_symbol(_full_load, "amm.full_load._full_load")


def full_load_arrays(matrices, psi: np.ndarray, free: bool,
                     foam: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rest-mode images :func:`_full_load` reads, for the full model's split.

    Parameters
    ----------
    matrices : ModalMatrices
        With the axial matrices.
    psi : ndarray
        Ψ of the split (:func:`amm.exponential.modal_split`): rows θ (free hub), q1, q2;
        each column in one block (the axial block is solved on its own).
    free : bool
        Free hub (torque) or prescribed hub.
    foam : float
        1 for FOAM, 0 for TLAM (the D term of G).

    Returns
    -------
    index : ndarray of int64
        Modal columns of the axial block, then of the hub–bending block.
    coupling : ndarray, shape (n + nb, nb)
        R̃ = Ψ1ᵀRΨq over G̃ = ΨqᵀGΨq.
    coupling_vecs : ndarray, shape (6, nb)
        Ψ1ᵀV1, Ψ1ᵀRc2 (padded), ΨqᵀGc2, ΨqᵀK2c2, ψh or ΨqᵀV2, and (c2ᵀGc2, 0, …).
    """
    m = matrices
    n = m.modes
    hub = 1 if free else 0
    axial_rows = hub + np.arange(n)
    bending_rows = hub + n + np.arange(n)
    in_axial = np.any(psi[axial_rows] != 0.0, axis=0)
    in_rest = np.any(np.delete(psi, axial_rows, axis=0) != 0.0, axis=0)
    if np.count_nonzero(in_axial) != n or np.any(in_axial & in_rest):
        raise ValueError("the split's axial modes must be those of the axial block alone")
    axial = np.flatnonzero(in_axial)
    rest = np.flatnonzero(~in_axial)
    psi1 = psi[np.ix_(axial_rows, axial)]
    psi_q = psi[np.ix_(bending_rows, rest)]
    g = m.M2_spin - foam * m.D
    c2 = np.linalg.solve(m.M2, m.V2)
    nb_ = rest.size
    coupling = np.vstack([psi1.T @ m.R @ psi_q, psi_q.T @ g @ psi_q])
    vecs = np.zeros((6, nb_))
    vecs[_V1, :n] = psi1.T @ m.V1
    vecs[_RC, :n] = psi1.T @ (m.R @ c2)
    vecs[_GC] = psi_q.T @ (g @ c2)
    vecs[_KC] = psi_q.T @ (m.K2 @ c2)
    vecs[_HUB] = psi[0, rest] if free else psi_q.T @ m.V2
    vecs[_SCALARS, 0] = c2 @ g @ c2
    return (np.ascontiguousarray(np.concatenate([axial, rest]), dtype=np.int64),
            np.ascontiguousarray(coupling), vecs)
