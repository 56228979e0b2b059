"""How accurate a written mode shape is: Richardson on nested meshes, per field.

``flexsat modes`` writes on the mesh chosen for the frequencies' tolerance. The shapes
converge at their own rate, so each written field (``mode_k``, ``mode_k_quarter``,
``tip_load_1n``) gets its own estimate: the same field solved on two check meshes whose
nodes are a subset of the answer's (NE/2 and NE/4; 2·NE and 4·NE when NE/4 would hold fewer
than two elements per mode, or NE is not a multiple of 4), normalized as the writer
normalizes (mass-normalized, tip >= 0; a complex mode's phase turned so that the same tip
displacement the answer's phase was taken from is real and positive), compared at the
shared nodes in the max norm of the nodal displacement vector, relative to the field's own
largest displacement. A check solve the caller already has (``solved``: the mesh selector's
Richardson checks are the same request on the same meshes) is used rather than repeated.

With ``f_h − f* ≈ C h^p``, the gaps d₁ (answer to the nearer check) and d₂ (between the
checks) give the observed order p = log₂(d₂/d₁) (coarse checks; log₂(d₁/d₂) for finer ones)
and the error d₁/(2^p − 1) (coarse checks; d₁/(1 − 2^−p) for finer ones). Nodal values of
cubic Hermite elements converge as h⁴ (measured: p = 3.93–4.00 for the five lowest
cantilever modes from NE = 64 on, docs/guide/commands.md); the order used is the
observed one capped at 4, and below 1 the sequence is not converging and no estimate is
claimed. The estimate is multiplied by :data:`SAFETY` so that it bounds the error rather than
equals it, and a round-off floor :func:`roundoff_floor` is added (a direct solve at rest
reproduces the exact static deflection to that level, so Richardson sees only noise there).

A mode whose frequency is close to another's has an ill-conditioned shape: how the two mix
depends on the mesh. When the check meshes move the eigenvalue (ω², or the exponent of a
gyroscopic mode) by more than :data:`DEGENERACY_SHARE` of its distance to the nearest other
one, the mixing of the two shapes is not a small perturbation on the checks, their gap says
nothing about the answer's error, and the estimate is reported as not meaningful (None, with
the reason), never as a small number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .axial import assemble_full
from .gyroscopic import FullFrequencyResult, full_frequencies_on
from .modal import FrequencyResult, frequencies_on
from .operators import MAX_ELEMENTS, assemble
from .static import tip_load_deflection
from .structure import Beam

__all__ = ["FieldEstimate", "ModeShapes", "mode_shapes", "shape_fields", "check_meshes",
           "SAFETY", "DEGENERACY_SHARE", "roundoff_floor", "TIP_LOAD"]

SAFETY = 1.5
"""Factor on the Richardson estimate: the bare extrapolation measured 0.95–2.8 of the true
error (0.95–1.1 once the checks are in the h⁴ regime; cantilever at rest, the assumed-mode
route at spin, a fine mesh for the full model and the static deflection), so with it the
written estimate bounds the error (tests/test_shape_errors.py)."""

DEGENERACY_SHARE = 0.1
"""Largest eigenvalue move on the check meshes, as a share of the distance to the nearest
other mode, for which the shape estimate is claimed."""

TIP_LOAD = "tip_load_1n"
"""Name of the static field (deflection under 1 N at the tip)."""

_ROUNDOFF_CONSTANT = 0.5
_ZERO_FIELD = 1e-10
# a field below this share of its mode's largest displacement is zero but for round-off (the
# quarter-period field of a real mode): its error is stated relative to the mode instead


def roundoff_floor(elements: int) -> float:
    """Round-off of nodal displacements on ``elements`` elements, relative to the largest.

    Measured: the direct solve's static deflection at rest, which Hermite elements give
    exactly, and the refined cantilever modes at NE = 2000–4000 are off by at most
    0.14·ε·NE^1.5 (NE = 50–4000; tests/test_shape_errors.py checks the static one up to
    NE = 2000); the floor is 0.5·ε·NE^1.5. A mode's
    round-off is relative to the whole mode, so a field that is a small part of it (the
    axial quarter-period field, ~1e-5 of the mode) carries it magnified.
    """
    return _ROUNDOFF_CONSTANT * float(np.finfo(float).eps) * max(elements, 1) ** 1.5


@dataclass(frozen=True)
class FieldEstimate:
    """The estimated error of one written field.

    Attributes
    ----------
    name : str
        Field name as written (``mode_3``, ``mode_3_quarter``, ``tip_load_1n``).
    error : float or None
        Estimated max-norm nodal error relative to the field's largest nodal displacement
        (to its mode's, when ``relative_to == "mode"``); None when not meaningful.
    order : float or None
        Convergence order the estimate used (observed, capped at 4).
    relative_to : str
        ``field`` or ``mode`` (a field that is zero but for round-off).
    note : str
        Why no estimate is claimed, or '' when it is.
    roundoff : float
        The round-off floor's part of ``error`` (a finer mesh raises it).
    """

    name: str
    error: float | None
    order: float | None
    relative_to: str = "field"
    note: str = ""
    roundoff: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"error": self.error, "order": self.order, "relative_to": self.relative_to,
                "note": self.note, "roundoff": self.roundoff}


@dataclass(frozen=True, eq=False)
class ModeShapes:
    """The fields ``flexsat modes`` writes, with the estimate of each.

    Attributes
    ----------
    result : FrequencyResult or FullFrequencyResult
        The solve the modes come from.
    transverse : dict of str to ndarray
        Field name → nodal transverse displacement (m), shape (NE + 1,).
    axial : dict of str to ndarray or None
        Field name → nodal axial displacement (m) (full model), same names.
    estimates : dict of str to FieldEstimate
        One per written field.
    check_elements : tuple of int
        The two check meshes.
    """

    result: FrequencyResult | FullFrequencyResult
    transverse: dict
    axial: dict | None
    estimates: dict = field(default_factory=dict)
    check_elements: tuple[int, ...] = ()

    def largest(self) -> FieldEstimate | None:
        """The field with the largest estimate; a field without one (not meaningful) first."""
        if not self.estimates:
            return None
        missing = [e for e in self.estimates.values() if e.error is None]
        if missing:
            return missing[0]
        return max(self.estimates.values(), key=lambda e: e.error)


def check_meshes(elements: int, count: int) -> tuple[int, int]:
    """The two meshes nested with ``elements``: NE/2 and NE/4, else 2·NE and 4·NE.

    Examples
    --------
    >>> check_meshes(104, 5), check_meshes(20, 5), check_meshes(10, 1)
    ((52, 26), (40, 80), (20, 40))
    """
    if elements % 4 == 0 and elements // 4 >= max(2, 2 * count):
        return elements // 2, elements // 4
    return 2 * elements, 4 * elements


def _solve(beam: Beam, omega_rad_s: float, model: str, count: int, elements: int, full: bool):
    if full:
        return full_frequencies_on(assemble_full(beam, elements), omega_rad_s, model, count)
    return frequencies_on(assemble(beam, elements), omega_rad_s, model, count)


def shape_fields(result: FrequencyResult | FullFrequencyResult,
                 full: bool) -> tuple[dict, dict | None]:
    """The mode fields of a solve as written: transverse and (full model) axial, by name.

    ``full``: ``mode_k`` is the complex mode at phase 0 (real part), ``mode_k_quarter`` a
    quarter period later (imaginary part), each with both fields.
    """
    transverse = result.displacements_m()
    shapes = {f"mode_{k + 1}": transverse[:, k].real for k in range(result.count)}
    if not full:
        return shapes, None
    along = result.axial_displacements_m()
    axial = {f"mode_{k + 1}": along[:, k].real for k in range(result.count)}
    for k in range(result.count):
        shapes[f"mode_{k + 1}_quarter"] = transverse[:, k].imag
        axial[f"mode_{k + 1}_quarter"] = along[:, k].imag
    return shapes, axial


def _vectors(result, full: bool, reference_axial: np.ndarray | None) -> np.ndarray:
    """Complex nodal (transverse, axial) of each mode, (NE + 1, count, 2), with the phase
    taken from the tip displacement ``reference_axial`` names (the answer's choice)."""
    v = result.displacements_m()
    if not full:
        return np.stack([v, np.zeros_like(v)], axis=2)
    s = result.axial_displacements_m()
    reference = np.where(reference_axial, s[-1], v[-1])
    phase = np.where(np.abs(reference) > 0, np.conj(reference) / np.abs(reference), 1.0)
    return np.stack([v * phase, s * phase], axis=2)


def _spectrum(result, full: bool) -> np.ndarray:
    return np.asarray(result.exponents_1_s if full else result.eigenvalues_rad2_s2)


def _shared(fine_x: np.ndarray, coarse_x: np.ndarray, length: float):
    """Indices (fine, coarse) of the nodes the two meshes share."""
    index = np.searchsorted(fine_x, coarse_x).clip(0, fine_x.size - 1)
    hit = np.abs(fine_x[index] - coarse_x) <= 1e-12 * length
    return index[hit], np.flatnonzero(hit)


def _gap(a_x, a, b_x, b, length):
    """Largest nodal distance |a − b| over the shared nodes, per field column, and whether
    every node of the coarser mesh is shared."""
    if a_x.size < b_x.size:
        a_x, a, b_x, b = b_x, b, a_x, a
    i, j = _shared(a_x, b_x, length)
    gaps = np.linalg.norm(a[i] - b[j], axis=-1).max(axis=0)
    return gaps, j.size == b_x.size


def _richardson(d1: float, d2: float, coarse: bool, floor: float,
                scale: float) -> tuple[float | None, float | None, str]:
    """Estimate relative to ``scale`` from the gaps; ``floor`` is the round-off in the units
    of the gaps (it is added, and below it the gaps are noise)."""
    if d1 <= floor:
        # the answer and its check agree to round-off: the floor is the estimate
        return floor / scale, 4.0, ""
    ratio = (d2 / d1) if coarse else (d1 / max(d2, 1e-300))
    order = math.log2(ratio) if ratio > 0 else -math.inf
    if order < 1.0:
        return None, None, (f"not converging on the check meshes (observed order "
                            f"{order:.1f})")
    order = min(order, 4.0)
    factor = 1 / (2**order - 1) if coarse else 1 / (1 - 2**-order)
    return (SAFETY * d1 * factor + floor) / scale, order, ""


def _degenerate(fine: np.ndarray, checks: list[np.ndarray], beyond: np.ndarray,
                k: int) -> str:
    """Why mode k's shape is ill-conditioned on these meshes ('' when it is not); ``beyond``
    holds the next mode's eigenvalue above the answer's."""
    values = np.concatenate([fine, beyond])
    others = np.delete(values, k)
    if others.size == 0:
        return ""
    j = int(np.argmin(np.abs(others - fine[k])))
    gap = float(np.abs(others[j] - fine[k]))
    move = max(float(np.abs(c[k] - fine[k])) for c in checks)
    if move <= DEGENERACY_SHARE * gap:
        return ""
    neighbour = j + 1 if j < k else j + 2
    scale = max(float(np.abs(fine[k])), 1e-300)
    return (f"the check meshes move its eigenvalue by {move / scale:.1e} (relative), more "
            f"than a tenth of its distance to mode {neighbour}'s ({gap / scale:.1e}): the two "
            f"shapes mix (modes too close, or a mesh too coarse for them)")


def mode_shapes(beam: Beam, omega_rad_s: float, model: str, count: int, elements: int,
                full: bool = False, result=None, estimate: bool = True,
                solved: tuple = ()) -> ModeShapes:
    """The fields of ``flexsat modes`` on ``elements`` elements, each with its estimate.

    Parameters
    ----------
    beam : Beam
        The structure.
    omega_rad_s : float
        Spin speed Ω (rad/s).
    model : {"natural", "tlam", "foam"}
        Spin terms kept.
    count : int
        Number of modes, >= 1.
    elements : int
        The answer's mesh NE.
    full : bool
        Full model (complex gyroscopic modes, both fields).
    result : FrequencyResult or FullFrequencyResult, optional
        The solve of exactly this request when the caller has it (not solved again).
    estimate : bool
        False: the fields only (no check solves).
    solved : sequence of FrequencyResult or FullFrequencyResult
        Solves of this request (beam, speed, model, count, model kind) on other meshes that
        the caller has, such as the mesh selector's Richardson checks: a check mesh among
        them is not solved again (the same call, so the same estimate). One for another
        request raises ValueError.

    Returns
    -------
    ModeShapes
        Fields ``mode_k`` (and ``mode_k_quarter`` with ``full``) and ``tip_load_1n`` with
        their :class:`FieldEstimate`.
    """
    if result is None:
        result = _solve(beam, omega_rad_s, model, count, elements, full)
    if result.elements != elements or result.count != count:
        raise ValueError(f"the given result is on {result.elements} elements with "
                         f"{result.count} modes, not {elements} with {count}")
    transverse, axial = shape_fields(result, full)
    tip = {elements: tip_load_deflection(assemble(beam, elements), omega_rad_s, model,
                                         1.0)[0::2]}
    transverse[TIP_LOAD] = tip[elements]
    if not estimate:
        return ModeShapes(result, transverse, axial)
    meshes = check_meshes(elements, count)
    if max(meshes) > MAX_ELEMENTS:
        note = f"the check mesh of {max(meshes)} elements exceeds {MAX_ELEMENTS}"
        return ModeShapes(result, transverse, axial,
                          {name: FieldEstimate(name, None, None, note=note)
                           for name in transverse}, meshes)
    # the checks solve exactly the answer's count: the full model's iterative solve converges
    # its vectors differently with one mode more (1.6e-8 on the stubby beam's axial mode,
    # where the mesh changes it by 5e-10), which would read as a gap
    given = _given_checks(solved, beam, omega_rad_s, model, count, full)
    checks = [given[ne] if ne in given else _solve(beam, omega_rad_s, model, count, ne, full)
              for ne in meshes]
    # the distance from the highest mode to the next one: its eigenvalue only, from the
    # cheapest mesh (eigenvalues are far more accurate than vectors)
    beyond = _spectrum(_solve(beam, omega_rad_s, model, count + 1, min(elements, *meshes),
                              full), full)[count:]
    for ne in meshes:
        tip[ne] = tip_load_deflection(assemble(beam, ne), omega_rad_s, model, 1.0)[0::2]
    estimates = _estimates(beam, result, checks, tip, full, meshes, beyond)
    return ModeShapes(result, transverse, axial, estimates, meshes)


def _given_checks(solved, beam: Beam, omega_rad_s: float, model: str, count: int,
                  full: bool) -> dict:
    """The caller's solves by mesh, each checked to be of this request: a solve of another
    speed, model, count or model kind would give a wrong estimate, not a slower one."""
    kind = FullFrequencyResult if full else FrequencyResult
    given = {}
    for r in solved:
        if not (isinstance(r, kind) and r.omega_rad_s == float(omega_rad_s)
                and r.model == model and r.plane == beam.plane and r.count == count
                and getattr(r, "axial_force", "inextensible") == "inextensible"
                and abs(r.node_x_m[-1] - beam.length) <= 1e-12 * beam.length):
            raise ValueError(f"a given check solve ({type(r).__name__} on {r.elements} "
                             f"elements) is not of this request ({model}, omega = "
                             f"{omega_rad_s:g} rad/s, {count} modes, "
                             f"{'full' if full else 'simplified'} model)")
        given[r.elements] = r
    return given


def _estimates(beam: Beam, result, checks, tip: dict, full: bool, meshes,
               beyond: np.ndarray) -> dict:
    elements, count, length = result.elements, result.count, beam.length
    coarse = meshes[0] < elements
    floor = roundoff_floor(max(elements, *meshes))
    reference_axial = None
    if full:
        # the answer's phase came from the larger tip displacement: keep that choice
        reference_axial = (np.abs(result.axial_displacements_m()[-1])
                           > np.abs(result.displacements_m()[-1]))
    x = [result.node_x_m] + [c.node_x_m for c in checks]
    modes = [_vectors(r, full, reference_axial) for r in [result, *checks]]
    estimates = {}
    parts = [("", np.real)] + ([("_quarter", np.imag)] if full else [])
    spectra = [_spectrum(r, full) for r in [result, *checks]]
    for suffix, part in parts:
        fields = [part(m) for m in modes]
        d1, nested1 = _gap(x[0], fields[0], x[1], fields[1], length)
        d2, nested2 = _gap(x[1], fields[1], x[2], fields[2], length)
        for k in range(count):
            name = f"mode_{k + 1}{suffix}"
            mode_max = float(np.abs(modes[0][:, k]).max())
            field_max = float(np.linalg.norm(fields[0][:, k], axis=-1).max())
            relative_to = "field" if field_max > _ZERO_FIELD * mode_max else "mode"
            scale = field_max if relative_to == "field" else mode_max
            note = "" if nested1 and nested2 else "the check meshes' nodes are not nested"
            note = note or _degenerate(spectra[0], spectra[1:], beyond, k)
            if note:
                estimates[name] = FieldEstimate(name, None, None, relative_to, note)
                continue
            error, order, note = _richardson(float(d1[k]), float(d2[k]), coarse,
                                             floor * mode_max, scale)
            estimates[name] = FieldEstimate(name, error, order, relative_to, note,
                                            floor * mode_max / scale)
    fields = [np.stack([tip[ne], np.zeros_like(tip[ne])], axis=1)[:, None, :]
              for ne in (elements, *meshes)]
    d1, nested1 = _gap(x[0], fields[0], x[1], fields[1], length)
    d2, nested2 = _gap(x[1], fields[1], x[2], fields[2], length)
    scale = float(np.abs(tip[elements]).max())
    if nested1 and nested2:
        error, order, note = _richardson(float(d1[0]), float(d2[0]), coarse, floor * scale,
                                         scale)
    else:
        error, order, note = None, None, "the check meshes' nodes are not nested"
    estimates[TIP_LOAD] = FieldEstimate(TIP_LOAD, error, order, "field", note, floor)
    return estimates
