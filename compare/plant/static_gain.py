"""The static part of a free-hub plant: its elastic DC gain and the rigid mode's inertia.

A constant torque spins the free hub up: the transfer function has a double pole at s = 0,
``G(s) = R₂/s² + R₁/s + G₀ + O(s)``, and the DC gain with the rigid-body mode removed is the
constant term ``G₀``. When the rigid mode is decoupled from the elastic states (the simplified
model, whose modes are those of (K, M)), ``G₀ = −C_e A_e⁻¹ B_e`` on the elastic states alone.
Spinning, the full model is gyroscopic: the Coriolis force of the axial field couples the
hub's rate to the stretch (spinning up stretches the beams), so the rigid mode of (K, M) is not
an invariant subspace of ``A`` and holding its states at zero gives a different number (4.5e-6
off the tip's static limit at 1 rad/s on the paper's satellite, 1.1e-4 at 5 rad/s).

Here ``G₀`` is taken from the Jordan pair of the rigid mode, ``A x₁ = 0``, ``A x₂ = x₁``,
``l₂ᵀA = 0``, ``l₁ᵀA = l₂ᵀ``, normalized ``lᵢᵀxⱼ = δᵢⱼ``: with the spectral projector
``P₀ = x₁l₁ᵀ + x₂l₂ᵀ`` onto that pair, ``G₀ = −C (A + P₀)⁻¹ (I − P₀) B`` (``(A + P₀)⁻¹(I − P₀)``
is the Drazin inverse of ``A``), and ``R₂ = (C x₁)(l₂ᵀB)`` gives the rigid inertia the hub
feels, ``J_eff = 1 / ((C_θ x₁)(l₂ᵀB))`` (``J* + gᵀK⁻¹g`` in the full model,
docs/guide/linearize.md).
The plants' modal state ``x = (p₀ … p_m, ṗ₀ … ṗ_m)`` has ``x₁ = e_{p₀}`` exactly (θ is cyclic:
the rigid amplitude appears nowhere in the dynamics); the other three vectors come from
bordered solves, each nonsingular because the pair is a single Jordan block.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RigidPair", "rigid_pair", "elastic_dc_gain"]


@dataclass(frozen=True, eq=False)
class RigidPair:
    """The rigid mode's right and left Jordan vectors of a plant's ``A`` (module docstring).

    Attributes
    ----------
    x1, x2, l1, l2 : ndarray
        ``A x1 = 0``, ``A x2 = x1``, ``l2ᵀA = 0``, ``l1ᵀA = l2ᵀ``, ``lᵢᵀxⱼ = δᵢⱼ``.
    """

    x1: np.ndarray
    x2: np.ndarray
    l1: np.ndarray
    l2: np.ndarray

    @property
    def projector(self) -> np.ndarray:
        """``P₀ = x₁l₁ᵀ + x₂l₂ᵀ``."""
        return np.outer(self.x1, self.l1) + np.outer(self.x2, self.l2)


def rigid_pair(a: np.ndarray) -> RigidPair | None:
    """The rigid mode's Jordan pair of a modal-state ``A`` (rigid amplitude at index 0, its
    rate at index ``order``); None when ``A`` has more than that pair at s = 0 (an elastic
    ω² exactly zero: at a critical speed the static gain is unbounded)."""
    n = a.shape[0]
    order = n // 2
    e_p, e_v = np.zeros(n), np.zeros(n)
    e_p[0], e_v[order] = 1.0, 1.0
    right = np.block([[a, e_v[:, None]], [e_p[None, :], np.zeros((1, 1))]])
    left = np.block([[a.T, e_p[:, None]], [e_v[None, :], np.zeros((1, 1))]])
    try:
        x2 = np.linalg.solve(right, np.concatenate([e_p, [0.0]]))[:n]
        l2 = np.linalg.solve(left, np.concatenate([np.zeros(n), [1.0]]))[:n]
        l2 = l2 / float(l2 @ x2)
        l1 = np.linalg.solve(left, np.concatenate([l2, [0.0]]))[:n]
    except np.linalg.LinAlgError:
        return None
    l1 = l1 - float(l1 @ x2) * l2
    vectors = (e_p, x2, l1, l2)
    if not all(np.all(np.isfinite(v)) for v in vectors):
        return None
    return RigidPair(*vectors)


def elastic_dc_gain(a: np.ndarray, b: np.ndarray, c: np.ndarray
                    ) -> tuple[np.ndarray, float] | None:
    """``G₀`` per output (the constant term of ``C(sI − A)⁻¹B`` at s = 0) and ``l₂ᵀB``.

    Parameters
    ----------
    a, b, c : ndarray
        A plant's modal-state matrices, shapes (2(m+1), 2(m+1)), (2(m+1), 1), (outputs,
        2(m+1)).

    Returns
    -------
    (ndarray, float) or None
        The gains (output unit per N·m) and the rigid mode's input weight ``l₂ᵀB``
        (``1/(B[order] l₂ᵀB)`` is the effective inertia, kg·m²); None at a critical speed.
    """
    pair = rigid_pair(a)
    if pair is None:
        return None
    projector = pair.projector
    column = b[:, 0]
    try:
        elastic = np.linalg.solve(a + projector, column - projector @ column)
    except np.linalg.LinAlgError:
        return None
    gain = -(c @ elastic) + 0.0  # + 0.0: no -0.0 in the files for a zero gain
    if not np.all(np.isfinite(gain)):
        return None
    return gain, float(pair.l2 @ column)
