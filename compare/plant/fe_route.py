"""The finite-element hub–beam system with the hub free: the FE beam plus the hub row.

``fem_beam`` models one beam clamped to a hub whose rotation is prescribed. Freeing the hub
adds its angle θ as a coordinate. For in-plane bending the beam's absolute transverse velocity
is ``(r0 + x) θ̇ + v̇``, so the kinetic energy of the two (anti-symmetric) beams is

    T = ½ J θ̇² + 2 θ̇ ∫ ρA (r0 + x) v̇ dx + 2 m_t (r0 + L) θ̇ v̇(L) + ½ · 2 v̇ᵀ M_b v̇,

``J = J_h + 2∫ρA (r0 + x)² dx + 2 m_t (r0 + L)²``. With Hermite shape functions ``N(x)`` the
hub–beam coupling is the vector ``c = ∫ ρA (r0 + x) N dx + m_t (r0 + L) N(L)`` (assembled
here with scikit-fem, restricted to the free DOFs), and about steady spin Ω0

    J θ̈ + 2cᵀ v̈ = τ,     2c θ̈ + 2M_b v̈ + 2K_b(Ω0) v = 0,

``K_b(Ω0)`` the beam's spin stiffness of ``fem_beam`` (``bending + Ω0²(g K_g − s M)``). It is
the FE counterpart of the assumed-mode hub row ``J θ̈ + V2 q̈2`` (``V2 = 2∫ρA (r0 + x) φ dx``).
Out of plane the deflection is parallel to the spin axis: no arm, ``c = 0``, the torque does
not reach the beam. The simplified model has no Coriolis term: ``G = 0``.
"""

from __future__ import annotations

import numpy as np
from skfem import Basis, ElementLineHermite, LinearForm, MeshLine, asm

import fem_beam
from compare.plant.second_order import SecondOrderSystem
from fem_beam.models import spin_terms
from fem_beam.operators import QUADRATURE_ORDER

__all__ = ["fe_system", "hub_coupling", "beam_inertia", "check_plant_beam"]


def hub_coupling(ops: fem_beam.BeamOperators) -> np.ndarray:
    """``c = ∫ρA (r0 + x) N dx + m_t (r0 + L) N(L)`` on the free DOFs (kg·m per unit DOF)."""
    beam = ops.beam
    basis = Basis(MeshLine(ops.node_x_m), ElementLineHermite(), intorder=QUADRATURE_ORDER)
    rho_a, r0 = beam.mass_per_length, beam.hub_radius

    @LinearForm
    def arm(v, w):
        return rho_a * (r0 + w.x[0]) * v

    vector = np.asarray(asm(arm, basis), dtype=float)
    vector[int(basis.nodal_dofs[0, -1])] += beam.tip_mass * (r0 + beam.length)
    return vector[ops.free_dofs]


def beam_inertia(beam: fem_beam.Beam) -> float:
    """``J_b`` of the two beams about the spin axis (kg·m²), tip masses included."""
    r0, length = beam.hub_radius, beam.length
    distributed = beam.mass_per_length * ((r0 + length) ** 3 - r0**3) / 3.0
    return 2.0 * (distributed + beam.tip_mass * (r0 + length) ** 2)


def check_plant_beam(beam: fem_beam.Beam) -> None:
    """Refuse a beam the FE plants cannot model: :func:`hub_coupling` and :func:`beam_inertia`
    integrate a uniform ρA and a point tip mass (ValueError naming the other route)."""
    if not beam.is_uniform or beam.has_tip_body:
        raise ValueError("the FE linear plant takes uniform beams with a point tip mass only; "
                         "use the amm route for tabulated sections or tip bodies")


def fe_system(ops: fem_beam.BeamOperators, hub_inertia_kg_m2: float, omega_rad_s: float,
              model: str, outputs: tuple[str, ...]) -> SecondOrderSystem:
    """The linearized free-hub FE system (module docstring) in ``z = (θ, v_free)``.

    Parameters
    ----------
    ops : fem_beam.BeamOperators
        Assembled beam.
    hub_inertia_kg_m2 : float
        Rigid hub inertia J_h (kg·m²), > 0.
    omega_rad_s : float
        Steady spin Ω0 (rad/s).
    model : {"natural", "tlam", "foam"}
        Spin terms kept.
    outputs : tuple of str
        Among ``hub_angle``, ``hub_rate``, ``tip_deflection``, ``root_moment``.

    Returns
    -------
    SecondOrderSystem
    """
    beam = ops.beam
    check_plant_beam(beam)
    geometric, softening = spin_terms(model, beam.plane, omega_rad_s)
    stiffness_b = ops.stiffness(geometric, softening).toarray()
    mass_b = ops.mass.toarray()
    s = 1.0 if beam.plane == "in" else 0.0
    c = s * hub_coupling(ops)
    ndof = ops.free_dofs.size
    size = 1 + ndof
    mass = np.zeros((size, size))
    mass[0, 0] = hub_inertia_kg_m2 + beam_inertia(beam)
    mass[0, 1:] = mass[1:, 0] = 2.0 * c
    mass[1:, 1:] = 2.0 * mass_b
    stiffness = np.zeros((size, size))
    stiffness[1:, 1:] = 2.0 * stiffness_b
    index = {int(dof): k + 1 for k, dof in enumerate(ops.free_dofs)}
    tip = index[2 * ops.elements]
    h = ops.node_x_m[1] - ops.node_x_m[0]
    rows_z, rows_v = [], []
    for name in outputs:
        row_z, row_v = np.zeros(size), np.zeros(size)
        if name == "hub_angle":
            row_z[0] = 1.0
        elif name == "hub_rate":
            row_v[0] = 1.0
        elif name == "tip_deflection":
            row_z[tip] = 1.0
        elif name == "root_moment":
            # v''(0) of the clamped first element: (6 u1 − 2h u1') / h² (cubic Hermite)
            row_z[index[2]] = 6.0 * beam.bending_stiffness / h**2
            row_z[index[3]] = -2.0 * beam.bending_stiffness / h
        elif name == "tip_axial":
            raise ValueError("output tip_axial needs the full model, which the FE route "
                             "does not have yet (use --method amm --full)")
        else:
            raise ValueError(f"unknown output {name!r}")
        rows_z.append(row_z)
        rows_v.append(row_v)
    torque = np.zeros(size)
    torque[0] = 1.0
    bk, bg, bm = ops.curvature_rows, ops.slope_rows, ops.value_rows

    def energy(v: np.ndarray) -> np.ndarray:
        # 2 vᵀK_b v as sums of squares over quadrature points (fem_beam's factored forms): the
        # assembled K_b's entries EI/h³ cancel down to ρA h ω², which cost the lowest pole
        # ~1e-8 of its value at NE = 104 (and made it change with the BLAS thread count)
        out = np.sum((bk @ v) ** 2, axis=0)
        if geometric:
            out = out + geometric * np.sum((bg @ v) ** 2, axis=0)
        if softening:
            out = out - softening * np.sum((bm @ v) ** 2, axis=0)
        return 2.0 * out

    return SecondOrderSystem(mass=0.5 * (mass + mass.T), gyroscopic=np.zeros((size, size)),
                             stiffness=0.5 * (stiffness + stiffness.T), torque_vector=torque,
                             output_displacement=np.array(rows_z),
                             output_velocity=np.array(rows_v), elastic_energy=energy)
