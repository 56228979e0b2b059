"""A hub–beam second-order system and its modal state-space form.

Both routes deliver the same structure (``docs/guide/linearize.md``): generalized coordinates
``z`` whose first entry is the hub angle θ, and

    M z̈ + G ż + K z = b τ,        y = Cz z + Cv ż,

with ``M`` symmetric positive definite, ``G`` skew-symmetric (Coriolis; zero in the simplified
model), ``K`` symmetric with a zero first row and column (θ is cyclic: the hub angle itself
stores no energy) and ``b = e_θ`` (the torque acts on the hub row).

The state-space form is written in the modal coordinates of ``(K, M)``: the rigid-body mode
``r = e_θ / √M_θθ`` and the elastic modes, which carry zero angular momentum
(``M_θθ θ + M_θy y = 0``). Eliminating θ with that constraint gives the elastic problem
``K_yy y = ω² (M_yy − M_yθ M_θy / M_θθ) y`` (the Routh reduction of ``amm.linearize``), solved
densely. With ``z = Φ p`` and ``Φᵀ M Φ = I`` every mode obeys ``p̈_k + 2ζ_k ω_k ṗ_k + ω_k² p_k
= φ_kᵀ b τ`` (plus ``ΦᵀGΦ ṗ`` when spinning in the full model): modal damping is added here,
where it is unambiguous, and the rigid-body mode gets none (a damper to inertial space would
be a physical device, not structural damping). Keeping only the lowest modes is the modal
truncation of the FE route.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

__all__ = ["SecondOrderSystem", "ModalStateSpace", "modal_state_space", "modal_sum_gain",
           "elastic_modes"]


@dataclass(frozen=True, eq=False)
class SecondOrderSystem:
    """``M z̈ + G ż + K z = b τ``, ``y = Cz z + Cv ż`` with ``z[0]`` the hub angle.

    Attributes
    ----------
    mass, gyroscopic, stiffness : ndarray
        Shape (N, N): kg·m² / kg·m / kg by block, the same units per unit velocity, and
        N·m / N/m; the first row and column of ``stiffness`` are zero.
    torque_vector : ndarray
        ``b``, shape (N,).
    output_displacement, output_velocity : ndarray
        ``Cz`` and ``Cv``, shape (outputs, N).
    elastic_energy : callable, optional
        ``Y -> (yᵀ K_yy y per column)`` for elastic coordinates ``y = z[1:]`` (N − 1, k),
        computed more accurately than from ``stiffness`` (the FE route's factored energies,
        whose round-off grows like ε·NE² where the assembled matrix's grows like ε·NE⁴);
        None: from ``stiffness``.
    """

    mass: np.ndarray
    gyroscopic: np.ndarray
    stiffness: np.ndarray
    torque_vector: np.ndarray
    output_displacement: np.ndarray
    output_velocity: np.ndarray
    elastic_energy: Callable[[np.ndarray], np.ndarray] | None = None


@dataclass(frozen=True, eq=False)
class ModalStateSpace:
    """State-space matrices in modal coordinates ``x = (p_0 … p_m, ṗ_0 … ṗ_m)``.

    ``p_0`` is the rigid-body mode; ``eigenvalues_rad2_s2`` are the ``ω_k²`` of the kept
    elastic modes (negative: divergence), ascending.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    eigenvalues_rad2_s2: np.ndarray
    damping: np.ndarray
    modal_gyroscopic: np.ndarray


def _elastic_modes(system: SecondOrderSystem) -> tuple[np.ndarray, np.ndarray]:
    """``ω²`` (ascending) and full-coordinate, mass-normalised elastic mode shapes."""
    mass, stiffness = system.mass, system.stiffness
    inertia = mass[0, 0]
    coupling = mass[1:, 0]
    reduced_mass = mass[1:, 1:] - np.outer(coupling, coupling) / inertia
    reduced_stiffness = stiffness[1:, 1:]
    _, vectors = la.eigh(reduced_stiffness, reduced_mass)
    # Rayleigh quotients: an error quadratic in the eigenvector error (full relative accuracy
    # of the small ω² even when ‖K‖ is large, provided the energy is evaluated accurately)
    energy = (np.einsum("ik,ij,jk->k", vectors, reduced_stiffness, vectors)
              if system.elastic_energy is None else system.elastic_energy(vectors))
    quotients = energy / np.einsum("ik,ij,jk->k", vectors, reduced_mass, vectors)
    order = np.argsort(quotients, kind="stable")
    quotients, vectors = quotients[order], vectors[:, order]
    # a deterministic sign: the largest entry of each shape positive
    largest = vectors[np.argmax(np.abs(vectors), axis=0), np.arange(vectors.shape[1])]
    vectors = vectors * np.where(largest < 0, -1.0, 1.0)
    hub = -(coupling @ vectors) / inertia  # zero angular momentum
    return quotients, np.vstack([hub[None, :], vectors])


def elastic_modes(system: SecondOrderSystem) -> tuple[np.ndarray, np.ndarray]:
    """Every elastic mode of ``system``: ω² (rad²/s², ascending Rayleigh quotients) and the
    mass-normalised shapes in full coordinates (hub row first), as :func:`modal_state_space`
    and :func:`modal_sum_gain` use them: solved once, passed to both (``elastic=``)."""
    return _elastic_modes(system)


def modal_state_space(system: SecondOrderSystem, keep: int | None,
                      damping: np.ndarray,
                      elastic: tuple[np.ndarray, np.ndarray] | None = None) -> ModalStateSpace:
    """The modal state-space form with the rigid-body mode and the ``keep`` lowest elastic ones.

    Parameters
    ----------
    system : SecondOrderSystem
        The linearized hub–beam system.
    keep : int or None
        Number of elastic modes kept (None: all, no truncation).
    damping : ndarray
        Modal damping ratio ζ of each kept elastic mode, shape (keep,), each in [0, 1).
    elastic : (ndarray, ndarray), optional
        :func:`elastic_modes` of ``system``, when the caller has them already.

    Returns
    -------
    ModalStateSpace
    """
    values, shapes = _elastic_modes(system) if elastic is None else elastic
    size = len(values)
    keep = size if keep is None else keep
    if not 1 <= keep <= size:
        raise ValueError(f"modes must be between 1 and {size} for this model, got {keep}")
    values, shapes = values[:keep], shapes[:, :keep]
    rigid = np.zeros((system.mass.shape[0], 1))
    rigid[0, 0] = 1.0 / np.sqrt(system.mass[0, 0])
    phi = np.hstack([rigid, shapes])
    order = keep + 1
    stiffness = np.diag(np.concatenate([[0.0], values]))
    gyroscopic = phi.T @ system.gyroscopic @ phi
    rates = np.sqrt(np.abs(values))
    viscous = np.diag(np.concatenate([[0.0], 2.0 * damping * rates]))
    a = np.block([[np.zeros((order, order)), np.eye(order)],
                  [-stiffness, -(gyroscopic + viscous)]])
    b = np.concatenate([np.zeros(order), phi.T @ system.torque_vector])[:, None]
    c = np.hstack([system.output_displacement @ phi, system.output_velocity @ phi])
    d = np.zeros((c.shape[0], 1))
    return ModalStateSpace(A=a, B=b, C=c, D=d, eigenvalues_rad2_s2=values,
                           damping=np.asarray(damping, float), modal_gyroscopic=gyroscopic)


def modal_sum_gain(system: SecondOrderSystem, keep: int | None = None,
                   elastic: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """The elastic DC gain of a system without gyroscopic terms (the simplified model),
    torque → each output, as the sum over its lowest ``keep`` elastic modes (None: all)
    of ``(output · φ_k)(φ_kᵀ b) / ω_k²`` (output unit per N·m).

    The rigid mode is decoupled there, so this is the constant term of the transfer function
    at s = 0 (:mod:`compare.plant.static_gain`); with every mode it is the unreduced
    system's, which a truncated plant's gain is measured against. The ω_k² are the Rayleigh
    quotients of :func:`modal_state_space` (factored energies): a sum of modal terms, not a
    solve with the assembled stiffness, whose condition grows like NE⁴. ``elastic``:
    :func:`elastic_modes` of ``system`` when the caller has them already.
    """
    values, shapes = _elastic_modes(system) if elastic is None else elastic
    keep = values.size if keep is None else keep
    values, shapes = values[:keep], shapes[:, :keep]
    return system.output_displacement @ (shapes @ ((shapes.T @ system.torque_vector) / values))
