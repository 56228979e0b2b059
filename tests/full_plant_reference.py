"""An independent reference for the full free-hub plant: the finite-element beam with its
axial field, the hub freed, linearized about steady spin (test helper, not part of the
package).

Each beam of the pair is the FE full model of ``fem_beam`` (Hermite bending ``v``, quadratic
axial ``s``; ``M``, ``G``, ``K(Ω)`` from :class:`fem_beam.full_forms.FullForms`). A point of
the beam at ``r0 + x`` moves in the rotating frame to ``(r0 + x + u, v)``; with the hub angle
``θ`` the kinetic energy is ``T = ½∫ρA [(u̇ − θ̇v)² + (v̇ + θ̇(r0 + x + u))²] dx`` (tip mass
alike). Expanded to second order about ``θ̇ = Ω``, the stretch ``u0`` with
``(K_a − Ω²M_a) s0 = Ω² f`` and ``v = 0`` it gives, besides the beam's own ``M``, ``G``, ``K``:

- the hub inertia ``J* = J_h + J_b + 2 (2 f·s0 + s0ᵀM_a s0)`` (two beams),
- the hub–bending mass coupling ``c = s (∫ρA (r0 + x) N_v + Cᵀ s0)`` (``s = 1`` in plane),
- the hub–axial gyroscopic coupling ``g = 2Ω (f + M_a s0)``: ``G[θ, s] = g = −G[s, θ]``,

each beam's matrices counted twice (the beams deform anti-symmetrically). This is the FE
counterpart of ``compare.plant.amm_route``'s system, derived and assembled apart from it; its
undamped poles are those of the dense first-order matrix, its frequency response a dense
solve per frequency. ``compare.plant.fe_full_route`` is the product code for the same
expansion: the two share the algebra (and ``hub_coupling``/``beam_inertia``), not the
assembly, the solvers or the realization, so the agreement checks those; the physics is
checked against the assumed-mode plant and the Ω = 0 decoupling (tests/test_fe_full_plant.py).
"""

from __future__ import annotations

import numpy as np

import fem_beam
from compare.plant.fe_route import beam_inertia, hub_coupling
from fem_beam.full_forms import FullForms


def _assembled(beam: fem_beam.Beam, hub_inertia_kg_m2: float, omega_rad_s: float,
               model: str, elements: int) -> dict:
    """Dense (M, G, K) of the free-hub full system in z = (θ, v, s) and the tip DOFs."""
    ops = fem_beam.assemble_full(beam, elements)
    mass_b, gyro_b, stiffness_b = (m.toarray() for m in FullForms(ops, omega_rad_s,
                                                                  model).assembled())
    axial = ops.axial
    nb, ns = ops.bending_size, axial.free_dofs.size
    mass_a, stiffness_a = axial.mass.toarray(), axial.stiffness.toarray()
    spin = 0.0 if model == "natural" else float(omega_rad_s)
    stretch = (np.linalg.solve(stiffness_a - spin**2 * mass_a, spin**2 * axial.load)
               if spin else np.zeros(ns))
    in_plane = 1.0 if beam.plane == "in" else 0.0
    c = in_plane * (hub_coupling(ops.bending) + axial.coupling.toarray().T @ stretch)
    g = 2.0 * spin * (axial.load + mass_a @ stretch)
    inertia = (hub_inertia_kg_m2 + beam_inertia(beam)
               + 2.0 * (2.0 * axial.load @ stretch + stretch @ mass_a @ stretch))
    size = 1 + nb + ns
    mass, gyro, stiffness = (np.zeros((size, size)) for _ in range(3))
    mass[0, 0] = inertia
    mass[0, 1:1 + nb] = mass[1:1 + nb, 0] = 2.0 * c
    mass[1:, 1:] = 2.0 * mass_b
    gyro[1:, 1:] = 2.0 * gyro_b
    gyro[0, 1 + nb:] = 2.0 * g
    gyro[1 + nb:, 0] = -2.0 * g
    stiffness[1:, 1:] = 2.0 * stiffness_b
    # the tip's transverse and axial DOFs: the last node's value DOFs of each field
    tip_v = 1 + int(np.flatnonzero(ops.bending.free_dofs == 2 * elements)[0])
    tip_s = 1 + nb + int(np.flatnonzero(axial.free_dofs == axial.vertex_dofs[-1])[0])
    return {"mass": mass, "gyro": gyro, "stiffness": stiffness, "tip_v": tip_v,
            "tip_s": tip_s}


def full_free_hub_poles(beam: fem_beam.Beam, hub_inertia_kg_m2: float, omega_rad_s: float,
                        model: str, elements: int) -> np.ndarray:
    """Positive imaginary parts (rad/s) of the undamped elastic poles, ascending."""
    parts = _assembled(beam, hub_inertia_kg_m2, omega_rad_s, model, elements)
    mass, gyro, stiffness = parts["mass"], parts["gyro"], parts["stiffness"]
    size = mass.shape[0]
    inverse = np.linalg.inv(mass)
    first_order = np.block([[np.zeros((size, size)), np.eye(size)],
                            [-inverse @ stiffness, -inverse @ gyro]])
    poles = np.linalg.eigvals(first_order)
    return np.sort(poles.imag[poles.imag > 1e-6])


def full_free_hub_response(beam: fem_beam.Beam, hub_inertia_kg_m2: float,
                           omega_rad_s: float, model: str, elements: int,
                           frequencies_rad_s) -> dict[str, np.ndarray]:
    """Torque → hub angle, tip deflection and tip stretch at s = iω of the unreduced,
    undamped system: one dense solve of (K − ω²M + iωG) z = e_θ per frequency."""
    parts = _assembled(beam, hub_inertia_kg_m2, omega_rad_s, model, elements)
    torque = np.zeros(parts["mass"].shape[0])
    torque[0] = 1.0
    out = {"hub_angle": [], "tip_deflection": [], "tip_axial": []}
    for w in np.asarray(frequencies_rad_s, float):
        z = np.linalg.solve(parts["stiffness"] - w**2 * parts["mass"] + 1j * w * parts["gyro"],
                            torque)
        out["hub_angle"].append(z[0])
        out["tip_deflection"].append(z[parts["tip_v"]])
        out["tip_axial"].append(z[parts["tip_s"]])
    return {k: np.array(v) for k, v in out.items()}
