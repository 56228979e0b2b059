"""Campbell diagram data as rotor and blade engineers read it (``docs/guide/campbell.md``).

Each route gives, at every speed of a sweep, the lowest modes with their shapes in
mass-orthonormal coordinates (FE: the reduced basis of ``fem_beam.campbell``; AMM: the assumed
modes scaled by the Cholesky factor of the mass matrix, hub prescribed). Modes are then
**tracked by MAC**: between neighbouring speeds the modal assurance criterion

    MAC(a, b) = |aᵀ M b|² / ((aᵀ M a)(bᵀ M b))

is computed for every pair, and identities are assigned by the pairing that maximises the
summed MAC (``scipy.optimize.linear_sum_assignment``). Through a crossing of modes that do not
interact (the full model's axial modes against bending modes out of plane) a mode keeps its
identity and colour, where sorting by frequency would swap them. A few modes above the
requested count are solved and tracked too, so a mode coming down from above is caught.

Per-rev lines ``f = kΩ/2π`` (kP) are intersected with every tracked mode; each crossing is
the root of ``ω² − (kΩ)²``, bracketed by two grid speeds and then root-found on the sweep's
own model (Brent's method, a handful of one-speed solves), so the error listed is the
root-finder's and the crossing is as accurate as the model's frequencies. Interpolating the
grid instead (a parabola in ``Ω²`` through three grid speeds, its distance to the linear root
as the estimate) read 0.07–0.44 of the true error on five- and six-point sweeps; it remains
the fallback where the tracked mode changes sorted branch inside the interval. Speeds where a
tracked mode has ``ω² < 0`` are unstable ranges (divergence); their ends inside the sweep are
root-found the same way, on the model's lowest ``ω²``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from compare.studies.mode_tracking import (
    RPM,
    PerRevCrossing,
    mac_matrix,
    per_rev_crossings,
    track_by_mac,
    unstable_ranges,
)

__all__ = ["CampbellData", "PerRevCrossing", "parse_speeds", "track_by_mac", "mac_matrix",
           "fe_campbell", "amm_campbell", "campbell_rows", "RPM"]

_GUARD = 3

_CROSSINGS = ("crossings root-found on this model between grid speeds (each with the "
              "root-finder's bound and what the model's estimated error moves it by)")


@dataclass(frozen=True, eq=False)
class CampbellData:
    """A tracked Campbell sweep of one route.

    Attributes
    ----------
    route, model, plane : str
        ``fe``/``amm``, model, bending plane.
    full : bool
        Full model (axial modes included).
    omega_rad_s : ndarray
        Speeds (rad/s), shape (P,), in the order given.
    eigenvalues_rad2_s2 : ndarray
        ω² per tracked mode, shape (P, count): column k is one mode's identity.
    sorted_eigenvalues_rad2_s2 : ndarray
        The same values sorted per speed (what a plain sort gives), shape (P, count).
    neighbour_mac : ndarray
        MAC of each tracked mode between speed i and i + 1, shape (P − 1, count).
    labels : tuple of str
        Mode names ("mode 1" … numbered by frequency at the first speed; "axial" or
        "bending" added in the full model).
    scale_s : float
        √(ρAL⁴/EI) (s): λ = ω·scale_s, γ = Ω·scale_s.
    unstable_ranges_rad_s : tuple of (float, float)
        Speed ranges with a divergent mode.
    crossings : tuple of PerRevCrossing
        Per-rev crossings for the orders asked.
    accuracy : str
        Mesh / basis / truncation statement.
    """

    route: str
    model: str
    plane: str
    full: bool
    omega_rad_s: np.ndarray
    eigenvalues_rad2_s2: np.ndarray
    sorted_eigenvalues_rad2_s2: np.ndarray
    neighbour_mac: np.ndarray
    labels: tuple[str, ...]
    scale_s: float
    unstable_ranges_rad_s: tuple[tuple[float, float], ...]
    crossings: tuple[PerRevCrossing, ...]
    accuracy: str

    @property
    def frequencies_hz(self) -> np.ndarray:
        """√ω²/2π (Hz) per tracked mode, NaN where divergent (for plotting only)."""
        lam = self.eigenvalues_rad2_s2
        return np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan) / (2 * math.pi)

    @property
    def divergence_label(self) -> str:
        """How the unstable ranges are labelled."""
        return "divergence (TLAM)" if self.model == "tlam" else "divergence"


def parse_speeds(text: str, unit: str = "rad/s") -> np.ndarray:
    """Speeds from ``"start:stop:points"`` (a range) or ``"a,b,c"`` (a list), in rad/s.

    Parameters
    ----------
    text : str
        The specification.
    unit : {"rad/s", "rpm"}
        Unit of the numbers given.

    Returns
    -------
    ndarray
        Speeds in rad/s.
    """
    if unit not in ("rad/s", "rpm"):
        raise ValueError(f"unit must be 'rad/s' or 'rpm', got {unit!r}")
    factor = RPM if unit == "rpm" else 1.0
    try:
        if ":" in text:
            start, stop, points = text.split(":")
            count = int(points)
            if count < 2:
                raise ValueError
            speeds = np.linspace(float(start), float(stop), count)
        else:
            speeds = np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise ValueError(f"--speeds must be START:STOP:POINTS (POINTS >= 2) or a "
                         f"comma-separated list, got {text!r}") from None
    if speeds.size < 2 or not np.all(np.isfinite(speeds)) or np.ptp(speeds) == 0:
        raise ValueError(f"--speeds must give at least two different finite speeds, "
                         f"got {text!r}")
    if np.any(speeds < 0):
        raise ValueError(f"--speeds must be >= 0, got {text!r}")
    return speeds * factor


def _assemble(route, model, plane, full, omegas, values, vectors, count, orders, scale,
              accuracy, labels, solve=None) -> CampbellData:
    tracked, mac = track_by_mac(values, vectors, count)
    crossings = per_rev_crossings(omegas, tracked, orders, solve=solve, sorted_values=values)
    return CampbellData(route=route, model=model, plane=plane, full=full, omega_rad_s=omegas,
                        eigenvalues_rad2_s2=tracked,
                        sorted_eigenvalues_rad2_s2=values[:, :count], neighbour_mac=mac,
                        labels=labels, scale_s=scale,
                        unstable_ranges_rad_s=unstable_ranges(omegas, tracked, solve),
                        crossings=crossings, accuracy=accuracy)


def fe_campbell(beam, model: str, speeds_rad_s: np.ndarray, count: int = 5,
                elements: int | None = None, per_rev: tuple[int, ...] = (),
                full: bool = False) -> CampbellData:
    """The FE route's tracked sweep (hub prescribed); ``full`` adds the axial field.

    Parameters
    ----------
    beam : fem_beam.Beam
        The structure.
    model : {"natural", "tlam", "foam"}
        Spin terms.
    speeds_rad_s : ndarray
        Speeds (rad/s).
    count : int
        Modes to show, >= 1.
    elements : int, optional
        Mesh size (default: converged to 1e-6 at both ends of the sweep).
    per_rev : tuple of int
        Excitation orders k (kP lines) whose crossings are listed.
    full : bool
        Full model (docs/theory/full-model.md): axial and bending modes in one list, coupled
        by Coriolis forces in plane; ω² is Re(−λ²) of each exponent.

    Returns
    -------
    CampbellData
    """
    import fem_beam
    from fem_beam.campbell import campbell_at

    speeds = np.asarray(speeds_rad_s, dtype=float)
    _check_count(count)
    solved = count + _GUARD
    if full:
        return _fe_full_campbell(beam, model, speeds, count, solved, elements, tuple(per_rev))
    ne = elements if elements is not None else max(
        fem_beam.choose_elements(beam, model, float(w), solved, 1e-6).elements
        for w in (speeds.min(), speeds.max()))
    result = campbell_at(fem_beam.assemble(beam, ne), model, speeds, solved, vectors=True)
    scale = math.sqrt(beam.mass_per_length * beam.length**4 / beam.bending_stiffness)
    labels = tuple(f"mode {k}" for k in range(1, count + 1))
    accuracy = (f"FE, NE = {ne}, reduced basis checked to {result.reduction_error:.1e}; "
                f"{_CROSSINGS}")

    def solve(w: float) -> np.ndarray:
        return np.asarray(fem_beam.frequencies(beam, w, model, solved, ne).eigenvalues_rad2_s2)

    return _assemble("fe", model, beam.plane, False, speeds, result.eigenvalues_rad2_s2,
                     result.mode_vectors, count, tuple(per_rev), scale, accuracy, labels,
                     solve)


def _fe_full_campbell(beam, model, speeds, count, solved, elements, per_rev) -> CampbellData:
    import fem_beam
    from fem_beam.full_model import full_campbell_at

    ne = elements if elements is not None else max(
        fem_beam.choose_full_elements(beam, model, float(w), solved, 1e-6).elements
        for w in (speeds.min(), speeds.max()))
    result = full_campbell_at(fem_beam.assemble_full(beam, ne), model, speeds, solved,
                              vectors=True)
    scale = math.sqrt(beam.mass_per_length * beam.length**4 / beam.bending_stiffness)
    labels = tuple(f"mode {k + 1} ({'axial' if result.axial_share[0, k] > 0.5 else 'bending'})"
                   for k in range(count))
    flutter = ~result.stable & (np.abs(result.exponents_1_s.imag) > 0)
    accuracy = (f"FE full model, NE = {ne}, reduced basis checked to "
                f"{result.reduction_error:.1e}; {_CROSSINGS}")
    if flutter.any():
        # ω² = Re(−λ²) can stay positive for a growing oscillation: say so rather than hide it
        where = result.omega_rad_s[np.any(flutter, axis=1)]
        accuracy += (f"; FLUTTER (growing oscillation) at {where.min():.6g} to "
                     f"{where.max():.6g} rad/s, not shown as an unstable range")
    def solve(w: float) -> np.ndarray:
        return np.asarray(fem_beam.frequencies(beam, w, model, solved, ne, full=True)
                          .eigenvalues_rad2_s2)

    return _assemble("fe", model, beam.plane, True, speeds, result.eigenvalues_rad2_s2,
                     result.mode_vectors, count, per_rev, scale, accuracy, labels, solve)


def amm_campbell(satellite, model: str, speeds_rad_s: np.ndarray, count: int = 5,
                 modes: int = 5, full: bool = False, per_rev: tuple[int, ...] = ()
                 ) -> CampbellData:
    """The assumed-mode route's tracked sweep (hub prescribed); ``full`` adds axial modes.

    Parameters
    ----------
    satellite : amm.Satellite
        Physical parameters.
    model, speeds_rad_s, count, per_rev
        As in :func:`fe_campbell`.
    modes : int
        Assumed modes n per field.
    full : bool
        Full model: axial and bending modes in one list (and, in plane, Coriolis coupling).

    Returns
    -------
    CampbellData
    """
    import amm

    speeds = np.asarray(speeds_rad_s, dtype=float)
    _check_count(count)
    matrices = amm.modal_matrices(satellite, modes, axial=full)
    available = (2 if full else 1) * matrices.modes
    if count > available:
        raise ValueError(f"count must be <= {available} ({'2n' if full else 'n'} with "
                         f"n = {modes} assumed modes), got {count}")
    solved = min(count + _GUARD, available)
    values, vectors = [], []
    factor = None
    for w in speeds:
        result = amm.frequencies_from_matrices(matrices, float(w), model, full=full)
        if factor is None:
            mass = amm.linearize(matrices, float(w), model, full=full).mass
            factor = la.cholesky(mass, lower=False)  # M = Uᵀ U: U x is mass-orthonormal
        values.append(result.eigenvalues_rad2_s2[:solved])
        vectors.append(factor @ result.eigenvectors[:, :solved])
    values_arr, vectors_arr = np.array(values), np.array(vectors)
    scale = math.sqrt(satellite.mass_per_length * satellite.length**4
                      / satellite.bending_stiffness)
    labels = []
    n = matrices.modes
    for k in range(count):
        if full:
            shape = vectors_arr[0][:, k]
            axial = np.linalg.norm(shape[:n]) > np.linalg.norm(shape[n:])
            labels.append(f"mode {k + 1} ({'axial' if axial else 'bending'})")
        else:
            labels.append(f"mode {k + 1}")
    accuracy = (f"AMM, n = {n} assumed modes per field (highest modes least accurate); "
                f"{_CROSSINGS}")

    def solve(w: float) -> np.ndarray:
        return np.asarray(amm.frequencies_from_matrices(matrices, float(w), model, full=full)
                          .eigenvalues_rad2_s2[:solved])

    return _assemble("amm", model, satellite.plane, full, speeds, values_arr, vectors_arr,
                     count, tuple(per_rev), scale, accuracy, tuple(labels), solve)


def _check_count(count: object) -> None:
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise ValueError(f"count must be an integer >= 1, got {count!r}")


def campbell_rows(data: CampbellData) -> tuple[list[str], list[list]]:
    """CSV header and rows: per tracked mode ω², frequency (empty if unstable), growth rate
    (empty if stable); column k is mode k's identity throughout."""
    count = data.eigenvalues_rad2_s2.shape[1]
    header = ["omega_rad_s"]
    for k in range(1, count + 1):
        header += [f"mode{k}_eigenvalue_rad2_s2", f"mode{k}_frequency_hz",
                   f"mode{k}_growth_rate_1_s"]
    rows = []
    for i, omega in enumerate(data.omega_rad_s):
        row: list = [float(omega)]
        for k in range(count):
            lam = float(data.eigenvalues_rad2_s2[i, k])
            ok = lam >= 0
            row += [lam, math.sqrt(lam) / (2 * math.pi) if ok else None,
                    None if ok else math.sqrt(-lam)]
        rows.append(row)
    return header, rows
