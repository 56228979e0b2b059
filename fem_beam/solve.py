"""Entry points on a Beam: the mesh is chosen from what is asked unless given."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .axial import assemble_full
from .campbell import CampbellResult, campbell_on
from .critical import critical_speed_on
from .export import write_shapes_vtu
from .full_model import (
    FullCampbellResult,
    choose_full_elements,
    full_campbell_on,
    full_critical_speed_on,
)
from .gyroscopic import FullFrequencyResult, full_frequencies_on
from .meshing import DEFAULT_TOLERANCE, MeshChoice, choose_elements, converged_modes
from .modal import FrequencyResult, frequencies_on, result_on
from .models import check_model, check_omega
from .operators import assemble
from .shape_errors import ModeShapes, mode_shapes
from .static import tip_load_deflection
from .structure import Beam

__all__ = ["frequencies", "converged_frequencies", "campbell", "critical_speed",
           "tip_deflection", "write_modes_vtu", "write_mode_shapes_vtu", "shape_field_data"]


def _elements(beam: Beam, model: str, omegas: list[float], count: int,
              elements: int | None, full: bool = False,
              axial_force: str = "inextensible") -> int:
    if elements is not None:
        return elements
    if full:
        return max(choose_full_elements(beam, model, w, count, DEFAULT_TOLERANCE,
                                        axial_force).elements for w in omegas)
    return max(choose_elements(beam, model, w, count, DEFAULT_TOLERANCE).elements
               for w in omegas)


def _flag(full: object) -> bool:
    if not isinstance(full, bool):
        raise ValueError(f"full must be True or False, got {full!r}")
    return full


def frequencies(beam: Beam, omega_rad_s: float, model: str, count: int = 5,
                elements: int | None = None, refine: bool = True, full: bool = False,
                axial_force: str = "inextensible") -> FrequencyResult | FullFrequencyResult:
    """Lowest ``count`` modes of the beam spinning at ``omega_rad_s``.

    Parameters
    ----------
    beam : Beam
        The structure (plane of bending included).
    omega_rad_s : float
        Spin speed Ω (rad/s); ``natural`` ignores it.
    model : {"natural", "tlam", "foam"}
        Which spin terms to keep.
    count : int
        Number of modes, >= 1.
    elements : int, optional
        Mesh size. By default the smallest mesh whose frequencies are within 1e-6 relative of
        the mesh-converged values (:func:`fem_beam.choose_elements`).
    refine : bool
        Refine eigenvalues in factored form (default); False is plain shift-invert
        (inextensible model only).
    full : bool
        Full model (docs/theory/full-model.md): axial field beside the bending one, coupled by
        Coriolis forces in plane; the modes of both fields come out, lowest first.
    axial_force : {"inextensible", "stretched"}
        Full model only: centrifugal force Ω² n(x) of the paper's first-order model (default,
        as ``amm.frequencies(..., full=True)``) or EA s₀' of the steady stretched state.

    Returns
    -------
    FrequencyResult or FullFrequencyResult
        The latter (``full=True``) with complex mode shapes of both fields and, per mode,
        ``instability`` = ``none``, ``divergence`` or ``flutter``.
    """
    check_model(model)
    omega_rad_s = check_omega(omega_rad_s)
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise ValueError(f"count must be an integer >= 1, got {count!r}")
    if not _flag(full) and axial_force != "inextensible":
        raise ValueError(f"axial_force applies to the full model (full=True) only, got "
                         f"axial_force={axial_force!r} with full=False")
    if full:
        ne = _elements(beam, model, [omega_rad_s], count, elements, True, axial_force)
        return full_frequencies_on(assemble_full(beam, ne), omega_rad_s, model, count,
                                   axial_force)
    if elements is None and refine:
        # the modes the mesh check solved are the answer: no second solve
        ops, values, vectors, _ = converged_modes(beam, model, omega_rad_s, count,
                                                  DEFAULT_TOLERANCE)
        return result_on(ops, omega_rad_s, model, values, vectors)
    ne = _elements(beam, model, [omega_rad_s], count, elements)
    return frequencies_on(assemble(beam, ne), omega_rad_s, model, count, refine=refine)


def converged_frequencies(beam: Beam, omega_rad_s: float, model: str, count: int,
                          tolerance: float = DEFAULT_TOLERANCE
                          ) -> tuple[FrequencyResult, MeshChoice]:
    """The lowest ``count`` modes on the mesh :func:`fem_beam.choose_elements` picks for
    ``tolerance``, with that choice: one solve for both (the modes the mesh check solved are
    the answer).

    Parameters
    ----------
    beam, omega_rad_s, model, count
        As in :func:`frequencies`.
    tolerance : float
        Relative frequency error the mesh must meet, in (0, 1).

    Returns
    -------
    FrequencyResult, MeshChoice
        Bit for bit what ``frequencies(beam, omega_rad_s, model, count, choice.elements)``
        and ``choose_elements(beam, model, omega_rad_s, count, tolerance)`` return.
    """
    check_model(model)
    omega_rad_s = check_omega(omega_rad_s)
    ops, values, vectors, choice = converged_modes(beam, model, omega_rad_s, count, tolerance)
    return result_on(ops, omega_rad_s, model, values, vectors), choice


def campbell(beam: Beam, model: str, omega_max_rad_s: float, points: int, count: int = 5,
             elements: int | None = None, tolerance: float = 1e-9,
             full: bool = False) -> CampbellResult | FullCampbellResult:
    """Eigenvalues over ``points`` speeds on [0, omega_max_rad_s] from one assembly.

    The default mesh is converged (1e-6) at both ends of the sweep; ``tolerance`` bounds the
    reduced-basis error measured against full solves (see :mod:`fem_beam.campbell`).
    ``full=True``: the full model's exponents (:func:`fem_beam.full_model.full_campbell_on`).
    """
    check_model(model)
    omega_max = check_omega(omega_max_rad_s, "omega_max_rad_s")
    if _flag(full):
        ne = _elements(beam, model, [0.0, omega_max], count, elements, True)
        return full_campbell_on(assemble_full(beam, ne), model, omega_max, points, count,
                                tolerance)
    ne = _elements(beam, model, [0.0, omega_max], count, elements)
    return campbell_on(assemble(beam, ne), model, omega_max, points, count, tolerance)


def critical_speed(beam: Beam, model: str = "tlam", elements: int | None = None,
                   full: bool = False) -> float | None:
    """Spin speed (rad/s) at which the lowest ω² of ``model`` crosses zero, or None.

    In plane, the ``tlam`` critical speed equals the first natural circular frequency.
    ``full=True``: the lower of that and the first axial natural frequency, where the full
    model's stiffness stops being positive definite (:mod:`fem_beam.full_model`).
    """
    check_model(model)
    if _flag(full):
        ne = _elements(beam, "natural", [0.0], 1, elements, True)
        return full_critical_speed_on(assemble_full(beam, ne), model)
    ne = _elements(beam, "natural", [0.0], 1, elements)
    return critical_speed_on(assemble(beam, ne), model)


def tip_deflection(beam: Beam, omega_rad_s: float, model: str, tip_force_n: float = 1.0,
                   elements: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Node positions (m) and nodal deflections (m) under a transverse tip force (N)."""
    ne = _elements(beam, model, [check_omega(omega_rad_s)], 1, elements)
    ops = assemble(beam, ne)
    return ops.node_x_m, tip_load_deflection(ops, omega_rad_s, model, tip_force_n)[0::2]


def write_modes_vtu(path: str | os.PathLike, beam: Beam, omega_rad_s: float, model: str = "foam",
                    count: int = 5, elements: int | None = None, full: bool = False,
                    result=None) -> Path:
    """Write ``count`` mode shapes and the unit-tip-force deflection at Ω to a VTU file.

    Point fields: ``mode_1`` … ``mode_K`` (mass-normalized, tip >= 0) and ``tip_load_1n``
    (deflection under 1 N at the tip, m). ``full=True``: each mode carries both fields
    (axial along the beam, transverse across it); a gyroscopic mode is complex, so
    ``mode_k`` is its shape at phase 0 (real part) and ``mode_k_quarter`` a quarter period
    later (imaginary part). A transverse tip force loads no axial DOF in the full model's
    stiffness, so ``tip_load_1n`` is the same static deflection as the inextensible one.

    Field data: ``shape_error_<field>``, each field's estimated max-norm nodal error relative
    to its largest displacement (:mod:`fem_beam.shape_errors`, docs/guide/commands.md), or
    ``shape_unestimated_<field>`` = 1 where no estimate is meaningful. ``result``: the solve
    of exactly this request, when the caller has it (it is not solved again).
    """
    ne = elements if elements is not None else (
        result.elements if result is not None else
        _elements(beam, model, [check_omega(omega_rad_s)], count, None, _flag(full)))
    shapes = mode_shapes(beam, omega_rad_s, model, count, ne, full=full, result=result)
    return write_mode_shapes_vtu(path, beam, shapes)


def shape_field_data(shapes: ModeShapes) -> dict[str, float]:
    """The VTU field data of :func:`write_modes_vtu`: one number per written field."""
    data = {}
    for name, estimate in shapes.estimates.items():
        if estimate.error is None:
            data[f"shape_unestimated_{name}"] = 1.0
        else:
            data[f"shape_error_{name}"] = estimate.error
    return data


def write_mode_shapes_vtu(path: str | os.PathLike, beam: Beam, shapes: ModeShapes) -> Path:
    """Write :func:`fem_beam.shape_errors.mode_shapes` fields and their estimates."""
    return write_shapes_vtu(path, shapes.result.node_x_m, beam.hub_radius, beam.plane,
                            shapes.transverse, shapes.axial, shape_field_data(shapes))
