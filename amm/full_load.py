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

__all__ = ["full_load_arrays", "blocks_first", "call_full_load", "FULL_LOAD_TYPES",
           "SCRATCH_ROWS"]

_F, _I, _VEC, _MAT = nb.float64, nb.int64, nb.float64[::1], nb.float64[:, ::1]
_IVEC = nb.int64[::1]
FULL_LOAD_TYPES = (_MAT, _MAT)
"""Types of (coupling, coupling_vecs) in the integrator's split tuple."""
SCRATCH_ROWS = 7
"""Rows of the (rows, n + 1) scratch the load writes."""

# rows of coupling_vecs
_V1, _RC, _GC, _KC, _HUB, _V2, _SCALARS = 0, 1, 2, 3, 4, 5, 6


@jit(nb.void(_F, _MAT, _I, _MAT, _I, _IVEC, _VEC, _VEC, _MAT, _MAT, _F, _MAT),
     refcounts=False, wrapper=False, ssa=False)
def _full_load(t, modal, row, loads, out_row, ints, reals, mu, coupling, cvecs, split_rate2,
               work):
    """loads[out_row] = N at modal[row] = (ξ, ξ̇) (see the module docstring), the modes of the
    hub–bending block first (η, nb of them), then the axial ones (ζ, n); ``coupling``:
    R̃ (n rows) over G̃ (nb rows); ``cvecs``: the rows _V1 … _SCALARS; ``split_rate2``: Ω²
    of a prescribed hub's split about the spin rate Ω (its oscillators hold Ω²M1 and
    Ω²G, so N has (θ̇² − Ω²) on them; 0 at rest); ``work``: scratch.

    One body for both hubs (each loop is code LLVM optimizes and emits): a prescribed hub is
    the free hub's formulas with p = 0, no shift, the hub row's coupling ΨqᵀV2 in w̃ and θ̇, θ̈
    given instead of solved for."""
    m = mu.size
    n = ints[I_N]
    nb_ = m - n
    free = ints[I_FREE] != 0
    _, rate, accel = hub_motion(ints[I_PROFILE], reals[R_P0], reals[R_P1], t)
    # scratch rows: 0 R̃η, 1 R̃η̇, 2 R̃ᵀζ, 3 R̃ᵀζ̇, 4 G̃η, 5 w̃ (axial), 6 w̃ (block)
    for k in range(nb_):
        work[2, k] = 0.0
        work[3, k] = 0.0
    c = c_rate = u1_ru2 = v1z = v1zd = zz = zzd = rcz = 0.0
    # one pass over R̃: its rows give R̃η and R̃η̇, and accumulated, R̃ᵀζ and R̃ᵀζ̇
    for i in range(n):
        z = modal[row, nb_ + i]
        zd = modal[row, m + nb_ + i]
        s = sd = 0.0
        for k in range(nb_):
            r_ik = coupling[i, k]
            s += r_ik * modal[row, k]
            sd += r_ik * modal[row, m + k]
            work[2, k] += r_ik * z
            work[3, k] += r_ik * zd
        work[0, i] = s
        work[1, i] = sd
        c += z * s
        c_rate += zd * s + z * sd
        u1_ru2 += zd * sd
        v1z += cvecs[_V1, i] * z
        v1zd += cvecs[_V1, i] * zd
        zz += z * z
        zzd += z * zd
        rcz += cvecs[_RC, i] * z
    eg = edg = gc = gcd = hub_rate = 0.0
    for k in range(nb_):
        s = 0.0
        for j in range(nb_):
            s += coupling[n + k, j] * modal[row, j]
        work[4, k] = s
        eta = modal[row, k]
        eta_rate = modal[row, m + k]
        eg += eta * s
        edg += eta_rate * s
        gc += cvecs[_GC, k] * eta
        gcd += cvecs[_GC, k] * eta_rate
        hub_rate += cvecs[_HUB, k] * eta_rate
    js = reals[R_SCHUR0]
    shift = shift_rate = 0.0
    if free:
        shift = c / js
        shift_rate = c_rate / js
        # θ̇ of the model
        rate = hub_rate + shift_rate
    gcc = cvecs[_SCALARS, 0]
    # q2ᵀGq2 and q2ᵀGu2 with q2 = q̃2 − c2 c/Js
    q2gq2 = eg - 2.0 * shift * gc + shift * shift * gcc
    q2gu2 = edg - shift * gcd - shift_rate * gc + shift * shift_rate * gcc
    inertia_change = 2.0 * v1z + zz + q2gq2
    hub = v1zd + zzd + q2gu2
    we = (0.5 * inertia_change - rcz) / js
    w2 = rate * rate
    # the spin terms the oscillators do not hold
    w2s = w2 - split_rate2
    torque = accel - 2.0 * rate * hub
    pp = pw = pz = ww = wz = pb = wb = zb = 0.0
    for i in range(n):
        a = nb_ + i
        y = w2 * cvecs[_V1, i] + w2s * modal[row, a] + 2.0 * rate * (
            work[1, i] - cvecs[_RC, i] * shift_rate)
        w = -(work[0, i] - cvecs[_RC, i] * shift)
        zi = work[0, i]
        bi = y - mu[a] * modal[row, a]
        loads[out_row, a] = y
        work[5, i] = w
        ww += w * w
        wz += w * zi
        wb += w * bi
        zb += zi * bi
    for k in range(nb_):
        p = cvecs[_HUB, k]
        y = (p * torque + w2s * (work[4, k] - cvecs[_GC, k] * shift)
             - 2.0 * rate * work[3, k] + cvecs[_KC, k] * shift)
        w = p * 0.5 * inertia_change + cvecs[_V2, k] + work[2, k]
        zk = work[2, k]
        bk = y - mu[k] * modal[row, k]
        loads[out_row, k] = y
        work[6, k] = w
        pp += p * p
        pw += p * w
        pz += p * zk
        ww += w * w
        wz += w * zk
        pb += p * bk
        wb += w * bk
        zb += zk * bk
    sigma = 0.0
    if free:
        # (θ̈, σ, c̈): [[1 + pw, pp, −1/Js], [ww, 1 + pw, −(1 + we)], [wz, pz, 1]] x = rhs
        a11, a12, a13 = 1.0 + pw, pp, -1.0 / js
        a21, a22, a23 = ww, 1.0 + pw, -(1.0 + we)
        a31, a32, a33 = wz, pz, 1.0
        r1, r2, r3 = pb, wb, zb + 2.0 * u1_ru2
        m23 = a22 * a33 - a23 * a32
        det = a11 * m23 - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31)
        accel = (r1 * m23 - a12 * (r2 * a33 - a23 * r3) + a13 * (r2 * a32 - a22 * r3)) / det
        sigma = (a11 * (r2 * a33 - a23 * r3) - r1 * (a21 * a33 - a23 * a31)
                 + a13 * (a21 * r3 - r2 * a31)) / det
    for i in range(n):
        loads[out_row, nb_ + i] -= work[5, i] * accel
    for k in range(nb_):
        loads[out_row, k] -= cvecs[_HUB, k] * sigma + work[6, k] * accel


call_full_load = by_symbol(_full_load, "amm.full_load._full_load")


def full_load_arrays(matrices, psi: np.ndarray, free: bool,
                     foam: float) -> tuple[np.ndarray, np.ndarray]:
    """The rest-mode images :func:`_full_load` reads, for the full model's split.

    Parameters
    ----------
    matrices : ModalMatrices
        With the axial matrices.
    psi : ndarray
        Ψ of the split (:func:`amm.exponential.modal_split`, ordered by
        :func:`blocks_first`): rows θ (free hub), q1, q2; columns the hub–bending modes,
        then the axial ones.
    free : bool
        Free hub (torque) or prescribed hub.
    foam : float
        1 for FOAM, 0 for TLAM (the D term of G).

    Returns
    -------
    coupling : ndarray, shape (n + nb, nb)
        R̃ = Ψ1ᵀRΨq over G̃ = ΨqᵀGΨq.
    coupling_vecs : ndarray, shape (7, nb)
        Ψ1ᵀV1, Ψ1ᵀRc2 (padded), ΨqᵀGc2, ΨqᵀK2c2, ψh (free hub, else 0), ΨqᵀV2 (prescribed
        hub, else 0), and (c2ᵀGc2, 0, …).
    """
    m = matrices
    n = m.modes
    hub = 1 if free else 0
    axial_rows = hub + np.arange(n)
    bending_rows = hub + n + np.arange(n)
    size = psi.shape[1]
    rest, axial = np.arange(size - n), np.arange(size - n, size)
    if (np.any(psi[np.ix_(axial_rows, rest)] != 0.0)
            or np.any(np.delete(psi, axial_rows, axis=0)[:, axial] != 0.0)):
        raise ValueError("the split's last n modes must be those of the axial block alone, "
                         "its others free of the axial coordinates (blocks_first)")
    psi1 = psi[np.ix_(axial_rows, axial)]
    psi_q = psi[np.ix_(bending_rows, rest)]
    g = m.M2_spin - foam * m.D
    c2 = np.linalg.solve(m.M2, m.V2)
    nb_ = rest.size
    coupling = np.vstack([psi1.T @ m.R @ psi_q, psi_q.T @ g @ psi_q])
    vecs = np.zeros((7, nb_))
    vecs[_V1, :n] = psi1.T @ m.V1
    vecs[_RC, :n] = psi1.T @ (m.R @ c2)
    vecs[_GC] = psi_q.T @ (g @ c2)
    vecs[_KC] = psi_q.T @ (m.K2 @ c2)
    if free:
        vecs[_HUB] = psi[0, rest]
    else:
        vecs[_V2] = psi_q.T @ m.V2
    vecs[_SCALARS, 0] = c2 @ g @ c2
    return np.ascontiguousarray(coupling), vecs


def blocks_first(mu: np.ndarray, psi: np.ndarray, axial_rows: np.ndarray) -> np.ndarray:
    """The order of the split's modes :func:`_full_load` reads: those of the hub–bending
    block, then the axial ones (each ascending in μ), so that each block is contiguous.

    Parameters
    ----------
    mu : ndarray
        The split's μ (rad²/s²).
    psi : ndarray
        Its Ψ.
    axial_rows : ndarray of int
        The rows of Ψ that hold q1.

    Returns
    -------
    ndarray of int
        A permutation of the modes.
    """
    in_axial = np.any(psi[axial_rows] != 0.0, axis=0)
    return np.lexsort((mu, in_axial))
