"""The finite-element full hub–beam system with the hub free: axial field, Coriolis, hub row.

Each beam is ``fem_beam``'s full model (Hermite bending ``v``, quadratic Lagrange axial ``s``;
``M_b``, ``G_b``, ``K_b(Ω0)`` of :class:`fem_beam.full_forms.FullForms`). A point of the beam
at ``r0 + x`` moves in the rotating frame to ``(r0 + x + u, v)``, so with the hub angle θ

    T = ½ J_h θ̇² + ½ ∫ρA [(u̇ − θ̇ v)² + (v̇ + θ̇ (r0 + x + u))²] dx   (tip mass alike, per beam).

Expanded to second order about ``θ̇ = Ω0``, the centrifugal stretch ``u0 = N_s s0`` with
``(K_a − Ω0² M_a) s0 = Ω0² f`` and ``v = 0``, the terms beyond the beam's own ``M_b``,
``G_b``, ``K_b`` are

- ``½ J* θ̇²`` with ``J* = J_h + J_b + 2 (2 f·s0 + s0ᵀ M_a s0)`` (the stretched beams are
  heavier about the axis),
- ``2 θ̇ cᵀ v̇`` with ``c = s (∫ρA (r0 + x) N_v dx + m_t (r0 + L) N_v(L) + Cᵀ s0)``, ``s = 1``
  in plane and 0 out of plane (no lever arm): the hub–bending mass coupling,
- ``2 θ̇ gᵀ s`` with ``g = 2Ω0 (f + M_a s0)``: the hub–axial gyroscopic coupling (spinning
  the hub faster pulls the beam outwards, in either bending plane),

the two beams' matrices counted twice (they deform anti-symmetrically), so in
``z = (θ, v, s)``

    J* θ̈ + 2cᵀ v̈ + 2gᵀ ṡ = τ
    2c θ̈ + 2M_v v̈ + 2Ω0 s·2Cᵀ ṡ + 2K_v(Ω0) v = 0
    2M_a s̈ − 2g θ̇ − 2Ω0 s·2C v̇ + 2(K_a − Ω0² M_a) s = 0.

It is the FE counterpart of :mod:`compare.plant.amm_route`'s full system (docs/guide/
linearize.md). ``tests/full_plant_reference.py`` assembles the same expansion independently
(dense, one solve); the product code adds the outputs and the factored energies the
reduction polishes its poles with (:mod:`compare.plant.gyroscopic_modes`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

import fem_beam
from compare.plant.fe_route import beam_inertia, check_plant_beam, hub_coupling
from fem_beam.full_forms import FullForms

__all__ = ["FullSystem", "fe_full_system"]


@dataclass(frozen=True, eq=False)
class FullSystem:
    """``M z̈ + G ż + K z = b τ``, ``y = Cz z + Cv ż`` in ``z = (θ, v_free, s_free)``, sparse.

    Attributes
    ----------
    mass, gyroscopic, stiffness : scipy.sparse.csc_matrix
        Shape (N, N), N = 1 + bending + axial DOFs; ``stiffness`` has a zero first row and
        column (θ is cyclic), ``gyroscopic`` is skew.
    torque_vector : ndarray
        ``b = e_θ``.
    output_displacement, output_velocity : ndarray
        ``Cz``, ``Cv``, shape (outputs, N).
    forms : FullForms
        The beam's factored energies (the stiffness as sums of squares, for the poles).
    bending_size : int
        Free bending DOFs (they follow θ; the axial ones come after).
    """

    mass: sp.csc_matrix
    gyroscopic: sp.csc_matrix
    stiffness: sp.csc_matrix
    torque_vector: np.ndarray
    output_displacement: np.ndarray
    output_velocity: np.ndarray
    forms: FullForms
    bending_size: int

    @property
    def size(self) -> int:
        """Number of generalized coordinates N."""
        return self.mass.shape[0]

    def stiffness_energy(self, z: np.ndarray) -> np.ndarray:
        """``zᴴ K z`` per column of complex ``z`` (N, k), from the factored energies: the
        assembled matrix's entries EI/h³ cancel down to ρA h ω² (``fem_beam.modal``)."""
        return 2.0 * self.forms.functional(z[1:])[2]


def _stretch(ops: fem_beam.FullOperators, spin: float) -> np.ndarray:
    axial = ops.axial
    if not spin:
        return np.zeros(axial.free_dofs.size)
    import scipy.sparse.linalg as spla

    return spla.spsolve((axial.stiffness - spin**2 * axial.mass).tocsc(), spin**2 * axial.load)


def fe_full_system(ops: fem_beam.FullOperators, hub_inertia_kg_m2: float, omega_rad_s: float,
                   model: str, outputs: tuple[str, ...]) -> FullSystem:
    """The linearized free-hub full FE system (module docstring).

    Parameters
    ----------
    ops : fem_beam.FullOperators
        Assembled bending and axial fields (``fem_beam.assemble_full``).
    hub_inertia_kg_m2 : float
        Rigid hub inertia J_h (kg·m²), > 0.
    omega_rad_s : float
        Steady spin Ω0 (rad/s); ``natural`` uses 0.
    model : {"natural", "tlam", "foam"}
        Spin terms kept.
    outputs : tuple of str
        Among ``hub_angle``, ``hub_rate``, ``tip_deflection``, ``tip_axial``, ``root_moment``.

    Returns
    -------
    FullSystem
    """
    beam = ops.beam
    check_plant_beam(beam)
    spin = 0.0 if model == "natural" else float(omega_rad_s)
    forms = FullForms(ops, spin, model)
    mass_b, gyro_b, stiffness_b = forms.assembled()
    axial = ops.axial
    nb, ns = ops.bending_size, axial.free_dofs.size
    stretch = _stretch(ops, spin)
    mass_a = axial.mass
    in_plane = 1.0 if beam.plane == "in" else 0.0
    c = in_plane * (hub_coupling(ops.bending) + axial.coupling.T @ stretch)
    g = 2.0 * spin * (axial.load + mass_a @ stretch)
    inertia = (hub_inertia_kg_m2 + beam_inertia(beam)
               + 2.0 * (2.0 * axial.load @ stretch + stretch @ (mass_a @ stretch)))
    hub = sp.csc_matrix(([1.0], ([0], [0])), shape=(1, 1))
    zeros_b, zeros_a = sp.csc_matrix((1, nb)), sp.csc_matrix((1, ns))
    coupling_row = sp.hstack([sp.csc_matrix(2.0 * c[None, :]), zeros_a])
    gyro_row = sp.hstack([zeros_b, sp.csc_matrix(2.0 * g[None, :])])
    mass = sp.bmat([[inertia * hub, coupling_row], [coupling_row.T, 2.0 * mass_b]], format="csc")
    gyro = sp.bmat([[None, gyro_row], [-gyro_row.T, 2.0 * gyro_b]], format="csc")
    stiffness = sp.bmat([[sp.csc_matrix((1, 1)), None], [None, 2.0 * stiffness_b]],
                        format="csc")
    size = 1 + nb + ns
    bending = ops.bending
    index = {int(dof): k + 1 for k, dof in enumerate(bending.free_dofs)}
    axial_index = {int(dof): k + 1 + nb for k, dof in enumerate(axial.free_dofs)}
    h = bending.node_x_m[1] - bending.node_x_m[0]
    rows_z, rows_v = [], []
    for name in outputs:
        row_z, row_v = np.zeros(size), np.zeros(size)
        if name == "hub_angle":
            row_z[0] = 1.0
        elif name == "hub_rate":
            row_v[0] = 1.0
        elif name == "tip_deflection":
            row_z[index[2 * bending.elements]] = 1.0
        elif name == "tip_axial":
            row_z[axial_index[int(axial.vertex_dofs[-1])]] = 1.0
        elif name == "root_moment":
            # v''(0) of the clamped first element: (6 u1 − 2h u1') / h² (cubic Hermite)
            row_z[index[2]] = 6.0 * beam.bending_stiffness / h**2
            row_z[index[3]] = -2.0 * beam.bending_stiffness / h
        else:  # the caller validates names; this guards the route's own list
            raise ValueError(f"unknown output {name!r}")
        rows_z.append(row_z)
        rows_v.append(row_v)
    torque = np.zeros(size)
    torque[0] = 1.0
    return FullSystem(mass=mass, gyroscopic=gyro, stiffness=stiffness, torque_vector=torque,
                      output_displacement=np.array(rows_z), output_velocity=np.array(rows_v),
                      forms=forms, bending_size=nb)
