"""The constants of one compiled run, computed once: operators with the mass inverses folded in.

:func:`compiled_system` returns the ``(ints, reals, ops, vecs)`` tuple that
:func:`amm.kernels.rhs` reads. Its element types never change (int64 vector, float64 vector,
float64 (k, n, n) stack, float64 (k, n) stack), which keeps numba at one specialization.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from . import _codes as kernels
from .matrices import ModalMatrices

__all__ = ["compiled_system", "axial_modes", "bending_modes", "residual_system",
           "ResidualBasis"]


def axial_modes(matrices: ModalMatrices) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs of K1 φ = λ M1 φ with ΦᵀM1Φ = I: (λ (rad²/s²), Φ)."""
    lam, phi = scipy.linalg.eigh(matrices.K1, matrices.M1)
    return lam, phi


def bending_modes(matrices: ModalMatrices) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs of K2 φ = λ M2 φ with ΦᵀM2Φ = I (non-rotating, hub clamped): (λ, Φ)."""
    return scipy.linalg.eigh(matrices.K2, matrices.M2)


def _stack(arrays, n: int, rows: int) -> np.ndarray:
    out = np.zeros((max(len(arrays), 1),) + ((n, n) if rows == 2 else (n,)))
    for i, a in enumerate(arrays):
        index = (i,) + tuple(slice(0, d) for d in np.shape(a))
        out[index] = a
    return np.ascontiguousarray(out)


@dataclass(frozen=True, eq=False)
class ResidualBasis:
    """The split of the bending field for the residual variant.

    Attributes
    ----------
    kept : int
        Number of low modes integrated (ω <= cutoff).
    phi_low, phi_high : ndarray
        M2-orthonormal mode shapes in the assumed-mode coordinates, (n, kept), (n, n − kept).
    lam_high, v_high : ndarray
        λ (rad²/s²) and ΦₕᵀV2ᵀ (kg·m… in mass-normalized units) of the quasi-static modes.
    g_high_low : ndarray
        ΦₕᵀGΦₗ, G = M2 − cD.
    omega_kept_rad_s : float
        Highest integrated frequency.
    """

    kept: int
    phi_low: np.ndarray
    phi_high: np.ndarray
    lam_high: np.ndarray
    v_high: np.ndarray
    g_high_low: np.ndarray
    omega_kept_rad_s: float

    def high_coordinates(self, rate, q_low, accel) -> np.ndarray:
        """η_h = (θ̇² ΦₕᵀGΦₗ ηₗ − vₕ θ̈)/λₕ per sample (rows)."""
        rate = np.asarray(rate, float)[:, None]
        forcing = rate**2 * (q_low @ self.g_high_low.T) - np.asarray(accel, float)[:, None] \
            * self.v_high[None, :]
        return forcing / self.lam_high[None, :]


def residual_system(matrices: ModalMatrices, free: bool, foam: float,
                    kernel_code: tuple[int, float, float],
                    cutoff_rad_s: float) -> tuple[tuple, ResidualBasis]:
    """The residual variant's constants: modes with ω <= cutoff integrated, the rest static.

    Parameters
    ----------
    cutoff_rad_s : float
        Bending modes (non-rotating, clamped hub) above this circular frequency (rad/s) are
        held quasi-static; at least one mode is always integrated.
    """
    m = matrices
    n = m.modes
    lam, phi = bending_modes(m)
    kept = max(1, int(np.sum(np.sqrt(np.maximum(lam, 0.0)) <= cutoff_rad_s)))
    g = phi.T @ (m.M2_spin - foam * m.D) @ phi
    v = phi.T @ m.V2
    low, high = slice(0, kept), slice(kept, n)
    basis = ResidualBasis(kept, phi[:, low], phi[:, high], lam[high], v[high],
                          g[high, low], float(np.sqrt(lam[kept - 1])))
    nh = n - kept
    width = max(kept, nh, 1)
    ops = [g[low, low], g[high, low]]
    vecs = [lam[low], v[low], lam[high], v[high]]
    kind, p0, p1 = kernel_code
    j0 = m.rigid_inertia
    ints = np.array([kernels.VARIANT_RESIDUAL, int(free), kind, kept, nh, width, -1],
                    dtype=np.int64)
    reals = np.array([p0, p1, j0 - v[low] @ v[low], j0], dtype=np.float64)
    return (ints, reals, _stack(ops, width, 2), _stack(vecs, width, 1)), basis


def compiled_system(matrices: ModalMatrices, variant: int, free: bool, foam: float,
                    kernel_code: tuple[int, float, float]) -> tuple:
    """The compiled right-hand side's constants for one run (see :mod:`amm.kernels`).

    Parameters
    ----------
    matrices : ModalMatrices
        With the axial matrices for the full and quasi-static variants.
    variant : int
        ``VARIANT_SIMPLIFIED`` or ``VARIANT_MODAL`` (the same model in q2 or in its clamped
        modes η, q2 = Φη), ``VARIANT_FULL`` or ``VARIANT_QUASI_STATIC``; the residual
        variant is :func:`residual_system`.
    free : bool
        Free hub (torque) or prescribed hub rate.
    foam : float
        1.0 for FOAM (D terms kept), 0.0 for TLAM.
    kernel_code : (int, float, float)
        The maneuver's profile code and its two parameters.
    """
    m = matrices
    n = m.modes
    # spin terms take M2 without a tip body's rotary inertia, the kinetic rows M2 itself
    g = m.M2_spin - foam * m.D
    m2_inv = np.linalg.inv(m.M2)
    c2 = m2_inv @ m.V2
    j0 = m.rigid_inertia
    basis, schur0 = -1, j0 - m.V2 @ c2
    if variant == kernels.VARIANT_MODAL:
        # q2 = Φη with ΦᵀM2Φ = I, ΦᵀK2Φ = Λ: G̃ = ΦᵀGΦ, v = ΦᵀV2ᵀ; Φ (ops[1]) is where the
        # integrator maps states back to measure its error
        lam, phi = bending_modes(m)
        v = phi.T @ m.V2
        ops = [phi.T @ g @ phi, phi]
        vecs = [lam, v]
        basis, schur0 = 1, j0 - v @ v
    elif variant == kernels.VARIANT_SIMPLIFIED:
        ops = [m2_inv @ g, m2_inv @ m.K2, g]
        vecs = [c2, m.K2 @ c2]
    elif variant == kernels.VARIANT_FULL:
        m1_inv = np.linalg.inv(m.M1)
        ops = [g, m.M1, m1_inv @ m.R, m1_inv @ m.K1, m2_inv @ g, m2_inv @ m.K2,
               m2_inv @ m.R.T, m.R, m.R.T]
        # Rc2: the exponential method's shifted hub (amm.shifted_hub)
        vecs = [c2, m1_inv @ m.V1, m.V1, m.V2, m.R @ c2]
    elif variant == kernels.VARIANT_QUASI_STATIC:
        lam, phi = axial_modes(m)
        ops = [g, m2_inv @ g, m2_inv @ m.K2, m2_inv @ m.R.T, m.R.T, m.M1, phi]
        vecs = [c2, m.V1, m.V2, phi.T @ m.V1, lam]
    else:
        raise ValueError(f"unknown variant {variant!r}")
    kind, p0, p1 = kernel_code
    ints = np.array([variant, int(free), kind, n, 0, max(n, 1), basis], dtype=np.int64)
    reals = np.array([p0, p1, schur0, j0], dtype=np.float64)
    return ints, reals, _stack(ops, n, 2), _stack(vecs, n, 1)
