"""The FE full plant: the free-hub full FE system truncated in its gyroscopic modes.

:func:`linearize_fe_full` is what ``linearize_fe(..., full=True)`` and ``flexsat linearize
--method fe --full`` return (docs/guide/linearize.md). Each number says how accurate it is:

- every pole: Richardson against two more meshes (:func:`compare.selection.richardson.
  check_meshes`), modes matched by nearest frequency (the axial and bending modes interleave),
  plus the round-off ``4 ε NE²`` of the simplified FE plant; the truncation does not move the
  kept poles (they are the system's own exponents);
- every DC gain: the share of the dropped modes, measured against the unreduced system on the
  same mesh (one bordered solve, :func:`compare.plant.gyroscopic_modes.unreduced_dc_gain`),
  plus the mesh error of the unreduced gain by the same Richardson rule, plus that solve's
  round-off :data:`GAIN_ROUNDOFF_FACTOR` ε·NE⁴.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from compare.plant.estimates import FE_ROUNDOFF_FACTOR, relative_errors, worst
from compare.plant.plant import Plant, _plant, check_damping
from compare.selection.records import ROUNDOFF_FLOOR
from compare.selection.richardson import check_meshes, coarse_then_fine, error_from_gaps

__all__ = ["linearize_fe_full", "MAX_DENSE_ELEMENTS", "GAIN_ROUNDOFF_FACTOR", "GAIN_ORDER_RANGE",
           "relative_gain_errors", "gain_mesh_error"]

MAX_DENSE_ELEMENTS = 400
"""The simplified FE plant's mesh cap (``compare.plant.plant``), kept for the full one: the
assembled matrices' round-off grows like NE⁴ and the estimates' checks like 4 NE."""

GAIN_ROUNDOFF_FACTOR = 1.0
"""Round-off of the unreduced DC gain (a sparse solve with the assembled matrices, whose
condition grows like NE⁴), relative, as a multiple of ε·NE⁴: measured 0.11 at NE = 208 and
0.50 at 400 (the hub-angle and tip gains against the 30-mode modal sums, which do not drift)."""

_GUARD = 4
"""Modes solved beyond those kept on the check meshes, so that nearest matching finds each
kept mode's partner even where a mode crosses another between meshes."""


def _system(beam, hub_inertia: float, omega: float, model: str, elements: int,
            names: tuple[str, ...]):
    import fem_beam
    from compare.plant.fe_full_route import fe_full_system

    return fe_full_system(fem_beam.assemble_full(beam, elements), hub_inertia, omega, model,
                          names)


def relative_gain_errors(gain: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """|a − b| / |b| per output; 0 where both are zero (an output with no elastic DC part)."""
    gap = np.abs(gain - reference)
    scale = np.abs(reference)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(scale > 0, gap / np.where(scale > 0, scale, 1.0), np.where(
            gap > 0, np.inf, 0.0))
    return out


def _partners(values: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Each mode's partner on another mesh: the nearest √|ω²| (axial and bending modes
    interleave, so rank k may be another mode there)."""
    roots = np.sqrt(np.abs(reference))
    return np.array([reference[int(np.argmin(np.abs(roots - math.sqrt(abs(v)))))]
                     for v in values])


def _gaps(answer: np.ndarray, check: np.ndarray, elements: int, other: int) -> np.ndarray:
    """Relative gaps of √|ω²| mode by mode, normalized by the finer mesh; inf where a mode
    is stable on one mesh and divergent on the other."""
    return np.array(relative_errors(*coarse_then_fine(answer, check, elements, other)))


GAIN_ORDER_RANGE = (1.0, 4.0)
"""Orders a DC gain's Richardson estimate may use: down to h¹, not h² as for the poles. The
root moment EI v''(0) converges like h² only asymptotically and slower before (its gaps on
10–80 elements shrink by 3.5, 3.75, 3.97 per halving, 5 rad/s): clipped at 2 its estimate
read 0.95 of the true error."""


def gain_mesh_error(elements: int, meshes: tuple[int, int], gap: np.ndarray,
                     gap_next: np.ndarray) -> np.ndarray:
    """:func:`compare.selection.richardson.error_from_gaps` with :data:`GAIN_ORDER_RANGE`."""
    first, second = meshes
    low, high = GAIN_ORDER_RANGE
    with np.errstate(divide="ignore", invalid="ignore"):
        target = gap_next / gap

    def spread(a: float, b: float, p: np.ndarray) -> np.ndarray:
        return np.abs(float(a) ** -p - float(b) ** -p)

    lo, hi = np.full(np.shape(gap), low), np.full(np.shape(gap), high)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        ratio = spread(first, second, mid) / spread(elements, first, mid)
        above = ratio > target if second < first else ratio < target
        hi, lo = np.where(above, mid, hi), np.where(above, lo, mid)
    order = np.where(np.isfinite(target) | (gap > 0), 0.5 * (lo + hi), high)
    return gap * float(elements) ** -order / spread(elements, first, order)


def linearize_fe_full(beam, hub_inertia_kg_m2: float, omega: float, model: str, *,
                      modes: int, elements: int, capped: str,
                      damping: float | Sequence[float], names: tuple[str, ...]) -> Plant:
    """The full FE plant on ``elements`` elements, ``modes`` gyroscopic modes kept.

    Called by :func:`compare.plant.fe_plant.linearize_fe` once it has checked the inputs and
    chosen the mesh (``capped``: the note it adds when the mesh rule was capped).

    Parameters
    ----------
    beam : fem_beam.Beam
        One beam (uniform, point tip mass at most).
    hub_inertia_kg_m2 : float
        J_h (kg·m²), > 0.
    omega : float
        Steady spin Ω0 (rad/s), already 0 for ``natural``.
    model : {"natural", "tlam", "foam"}
        Spin terms.
    modes : int
        Elastic pole pairs kept, >= 1.
    elements : int
        Mesh, 1 … :data:`MAX_DENSE_ELEMENTS`.
    capped : str
        Accuracy note of the mesh choice ("" when not capped).
    damping : float or sequence of float
        ζ per kept mode (one for all, or one per mode), in [0, 1).
    names : tuple of str
        Validated output names.

    Returns
    -------
    Plant
    """
    from compare.plant.gyroscopic_modes import (
        gyroscopic_modes,
        modal_truncation,
        unreduced_dc_gain,
    )

    system = _system(beam, hub_inertia_kg_m2, omega, model, elements, names)
    found = gyroscopic_modes(system, modes)
    if found.exponents_1_s.size < modes:
        raise ValueError(f"modes must be at most {found.exponents_1_s.size} on NE = "
                         f"{elements} elements, got {modes} (give more --elements)")
    zeta = check_damping(damping, modes)
    space = modal_truncation(system, found, zeta)
    values = found.eigenvalues_rad2_s2
    meshes = check_meshes(elements, modes, limit=MAX_DENSE_ELEMENTS)
    checks = [_system(beam, hub_inertia_kg_m2, omega, model, m, names) for m in meshes]
    check_values = [gyroscopic_modes(s, modes + _GUARD).eigenvalues_rad2_s2 for s in checks]
    partner = _partners(values, check_values[0])
    gap = _gaps(values, partner, elements, meshes[0])
    gap_next = _gaps(partner, _partners(partner, check_values[1]), *meshes)
    roundoff = FE_ROUNDOFF_FACTOR * np.finfo(float).eps * elements**2
    extrapolated = error_from_gaps(elements, meshes, np.where(np.isfinite(gap), gap, 1.0),
                                   np.where(np.isfinite(gap_next), gap_next, 1.0))
    errors = tuple(float(max(float(e), ROUNDOFF_FLOOR) + roundoff) if np.isfinite(g) else math.inf
                   for e, g in zip(extrapolated, gap, strict=True))
    # DC gains: the dropped modes' share on this mesh (measured), plus the mesh error of the
    # unreduced gain (Richardson on the same three meshes)
    order = space.A.shape[0] // 2
    elastic = np.r_[1:order, order + 1:2 * order]
    kept_gain = -space.C[:, elastic] @ np.linalg.solve(space.A[np.ix_(elastic, elastic)],
                                                       space.B[elastic])[:, 0]
    unreduced = [unreduced_dc_gain(s) for s in [system, *checks]]
    truncation = relative_gain_errors(kept_gain, unreduced[0])
    gain_gap = relative_gain_errors(*coarse_then_fine(unreduced[0], unreduced[1], elements,
                                                       meshes[0]))
    gain_gap_next = relative_gain_errors(*coarse_then_fine(unreduced[1], unreduced[2],
                                                            *meshes))
    finite = np.isfinite(gain_gap) & np.isfinite(gain_gap_next)
    mesh_error = np.where(finite, gain_mesh_error(
        elements, meshes, np.where(finite, gain_gap, 1.0),
        np.where(finite, gain_gap_next, 1.0)), np.inf)
    # an output with no elastic static response (the hub rate; the stretch, which only the
    # rigid spin-up moves) is zero on every mesh: a relative error means nothing there
    structural = [name for k, name in enumerate(names)
                  if all(u[k] == 0.0 for u in unreduced)]
    gain_roundoff = GAIN_ROUNDOFF_FACTOR * np.finfo(float).eps * elements**4
    gain_errors = {name: (None if name in structural else
                          float(truncation[k] + mesh_error[k] + gain_roundoff))
                   for k, name in enumerate(names)}
    worst_gain = max(((truncation[k], name) for k, name in enumerate(names)
                      if name not in structural), default=None)
    truncation_note = ("" if worst_gain is None else
                       f"; the dropped modes' share of the DC gain, measured against the "
                       f"unreduced system: up to {worst_gain[0]:.1e} ({worst_gain[1]})")
    zero_note = ("" if not structural else
                 f"; no elastic static response in {', '.join(structural)} (zero on every "
                 "mesh: its printed DC gain is round-off)")
    accuracy = (f"FE full model (axial field, Coriolis, hub free) on NE = {elements} (cubic "
                f"Hermite bending, quadratic axial; Richardson against NE = {meshes[0]} and "
                f"{meshes[1]}, eigenvalues ~h^p with p observed in [2, 4]): {worst(errors)}"
                f"{capped}; modal truncation to the rigid mode and {modes} gyroscopic "
                f"elastic modes (right/left eigenvectors: the kept poles are the mesh's own)"
                f"{truncation_note}{zero_note}; the response above the highest kept "
                "frequency is missing")
    plant = _plant(space, outputs=names, omega0=omega, route="fe", model=model,
                   plane=beam.plane, full=True, assumed_modes=None, elements=elements,
                   errors=errors, accuracy=accuracy, eigenvalues=values)
    return replace(plant, dc_gain_errors=gain_errors)
