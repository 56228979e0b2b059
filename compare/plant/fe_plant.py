"""The FE plant: the free-hub FE system truncated to its lowest elastic modes.

:func:`linearize_fe` checks the request, chooses the mesh and builds the simplified plant here
(:mod:`compare.plant.fe_route`, its DC gains' estimates in :mod:`compare.plant.fe_gains`), or
hands the full model to :mod:`compare.plant.fe_full_plant`; docs/guide/linearize.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from compare.plant.estimates import (
    FE_ROUNDOFF_FACTOR,
    gain_note,
    relative_errors,
)
from compare.plant.estimates import worst as _worst
from compare.plant.plant import Plant, _check_common, _plant, check_damping, check_outputs
from compare.selection.records import ROUNDOFF_FLOOR
from compare.selection.richardson import check_meshes, coarse_then_fine, error_from_gaps

__all__ = ["linearize_fe"]

_MAX_DENSE_ELEMENTS = 400
"""The free-hub FE modes come from a dense solve of the assembled matrices, whose round-off
grows like NE⁴ (``fem_beam.modal``): the tip DC gain drifts by 1.6e-8 at NE = 160 and 1.2e-7 at
320 (measured); beyond 400 the plant would be less accurate than the mesh is fine."""


def linearize_fe(beam, hub_inertia_kg_m2: float, omega_rad_s: float, model: str = "foam", *,
                 modes: int = 5, elements: int | None = None,
                 damping: float | Sequence[float] = 0.0,
                 outputs: Sequence[str] | None = None, full: bool = False) -> Plant:
    """The FE plant: free-hub FE system truncated to its ``modes`` lowest elastic modes.

    Parameters
    ----------
    beam : fem_beam.Beam
        One beam of the satellite (the two beams deform anti-symmetrically).
    hub_inertia_kg_m2 : float
        Rigid hub inertia J_h (kg·m²), > 0.
    omega_rad_s, model, damping, outputs
        As in :func:`linearize_amm`.
    modes : int
        Elastic modes kept, >= 1.
    elements : int, optional
        Mesh size, 1 … 400; default the mesh ``fem_beam`` converges to 1e-6 for ``modes``
        modes at Ω0 (hub prescribed), at least 16 and at most 400 (then said in
        ``accuracy``; the estimates are that mesh's).
    full : bool
        Full model (axial field, Coriolis coupling): truncated in its gyroscopic modes
        (:mod:`compare.plant.fe_full_plant`; the default mesh converges the full model's
        exponents instead).

    Returns
    -------
    Plant
    """
    import fem_beam
    from compare.plant.fe_route import fe_system
    from compare.plant.second_order import elastic_modes, modal_state_space

    omega = _check_common(omega_rad_s, model)
    if not isinstance(full, bool):
        raise ValueError(f"full must be True or False, got {full!r}")
    if not (isinstance(hub_inertia_kg_m2, (int, float)) and math.isfinite(hub_inertia_kg_m2)
            and hub_inertia_kg_m2 > 0):
        raise ValueError(f"hub inertia must be finite and > 0 (kg·m²), got "
                         f"{hub_inertia_kg_m2!r}")
    if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) or modes < 1:
        raise ValueError(f"modes must be an integer >= 1, got {modes!r}")
    names = check_outputs(outputs, full)
    capped = ""
    if elements is None:
        chooser = fem_beam.choose_full_elements if full else fem_beam.choose_elements
        wanted = max(16, chooser(beam, model, omega, int(modes), 1e-6).elements)
        # many modes want a finer mesh than the dense solve takes: the largest it takes
        # answers, estimated (refusing named an --elements the user never gave)
        if wanted > _MAX_DENSE_ELEMENTS:
            capped = (f"; the mesh rule asks NE = {wanted} for 1e-6 on {modes} modes, "
                      f"beyond the dense free-hub solve's {_MAX_DENSE_ELEMENTS}: capped there "
                      "(the estimate is this mesh's)")
        elements = min(wanted, _MAX_DENSE_ELEMENTS)
    if isinstance(elements, bool) or not isinstance(elements, (int, np.integer)) or \
            not 1 <= elements <= _MAX_DENSE_ELEMENTS:
        raise ValueError(f"elements must be an integer in [1, {_MAX_DENSE_ELEMENTS}] for the "
                         f"dense free-hub solve, got {elements!r}")
    if full:
        from compare.plant.fe_full_plant import linearize_fe_full

        return linearize_fe_full(beam, float(hub_inertia_kg_m2), omega, model,
                                 modes=int(modes), elements=int(elements), capped=capped,
                                 damping=damping, names=names)
    ops = fem_beam.assemble(beam, elements)
    system = fe_system(ops, float(hub_inertia_kg_m2), omega, model, names)
    elastic = elastic_modes(system)  # once: the plant, its poles' check and its gains' check
    space = modal_state_space(system, int(modes), check_damping(damping, int(modes)),
                              elastic=elastic)
    # Richardson (eigenvalues ~h^p, p observed in [2, 4]) against ⌊NE/2⌋ and ⌊NE/4⌋ elements,
    # or 2 NE and 4 NE for a mesh whose quarter cannot hold the kept modes
    # (docs/guide/accuracy.md)
    meshes = check_meshes(ops.elements, int(modes), limit=_MAX_DENSE_ELEMENTS)

    check_systems = [fe_system(fem_beam.assemble(beam, m), float(hub_inertia_kg_m2), omega,
                               model, names) for m in meshes]
    check_elastic = [elastic_modes(s) for s in check_systems]
    if any(e[0].size < int(modes) for e in check_elastic):
        # what modal_state_space says when a check mesh holds fewer modes than kept
        modal_state_space(check_systems[0], int(modes), np.zeros(int(modes)))
    check, further = (e[0][:int(modes)] for e in check_elastic)
    gap = np.array(relative_errors(*coarse_then_fine(space.eigenvalues_rad2_s2, check,
                                                     ops.elements, meshes[0])))
    gap_next = np.array(relative_errors(*coarse_then_fine(check, further, *meshes)))
    # plus the round-off, which Richardson does not see and which grows like ε·NE²
    roundoff = FE_ROUNDOFF_FACTOR * np.finfo(float).eps * ops.elements**2
    # a stability flip (inf) between the answer and its first check leaves it unresolved;
    # below the eigen-solvers' round-off no estimate is claimed
    extrapolated = error_from_gaps(ops.elements, meshes, np.where(np.isfinite(gap), gap, 1.0),
                                   np.where(np.isfinite(gap_next), gap_next, 1.0))
    errors = tuple(max(float(e), ROUNDOFF_FLOOR) + roundoff if np.isfinite(g) else math.inf
                   for e, g in zip(extrapolated, gap, strict=True))
    from compare.plant.fe_gains import fe_gain_errors

    gain_errors, share = fe_gain_errors([system, *check_systems], [elastic, *check_elastic],
                                        int(modes), ops.elements, meshes, names)
    dropped = ("" if share is None else f", and {share:.1e} of the DC gain (measured "
               "against every mode of this mesh)")
    plant = _plant(space, outputs=names, omega0=omega, route="fe", model=model,
                   plane=beam.plane, full=False, assumed_modes=None, elements=ops.elements,
                   errors=errors,
                   accuracy=(f"FE mesh NE = {ops.elements} (cubic Hermite, Richardson against "
                             f"NE = {meshes[0]} and {meshes[1]}, eigenvalues ~h^p with p "
                             f"observed in [2, 4]): {_worst(errors)}{capped}; modal "
                             f"truncation to {modes} elastic modes: the response above the "
                             f"highest kept frequency is missing{dropped}"
                             f"{gain_note(gain_errors)}; axial field left out, not "
                             "measured on this route (--method amm measures it)"))
    return dataclasses.replace(plant, dc_gain_errors=gain_errors)
