"""The estimated error of each mode at one speed, on a chosen model.

A selection's estimate is the worst over the modes and speeds asked for; a number that
depends on one mode at one speed (a Campbell crossing) is as accurate as that mode there.
Printed with the worst one, the crossings of the paper's beam read 80–3.8e5 × their true
error (experiments/audit_fe.py). The estimators are the selection's own: Richardson against
the check meshes with the observed order (mesh), n against 2n (assumed modes).
"""

from __future__ import annotations

import numpy as np

from compare.scenes.beam_scene import Scene
from compare.selection.gaps import relative_gaps as _relative_gaps
from compare.selection.gaps import spectrum_scale
from compare.selection.records import ROUNDOFF_FLOOR

__all__ = ["mode_errors_at", "chosen_spectrum"]


def mode_errors_at(scene: Scene, plane: str, model: str, route: str, size: int, full: bool,
                   omega_rad_s: float, count: int, axial: bool = False, at_zero: bool = False
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """The lowest ``count`` ω² of the chosen model at one speed, each one's estimated
    relative error (of √|ω²|, at least the 1e-12 floor), prescribed hub, and (``axial``, a
    simplified model) what the axial field changes each by there.

    Parameters
    ----------
    scene : Scene
    plane : {"in", "out"}
    model : {"natural", "tlam", "foam"}
    route : {"fe", "amm"}
        The chosen route; ``size`` is its NE or n.
    size : int
    full : bool
        The chosen model's axial field.
    omega_rad_s : float
        Spin speed (rad/s).
    count : int
        Sorted modes wanted.
    at_zero : bool
        Where a mode's ω² crosses zero (an unstable edge): the gaps without the rule that
        counts a sign change as an error of 1 (there the meshes differ in sign by a hair).
    axial : bool
        Also measure the axial field: the full model on the same basis, rank by rank (the
        selection's measure; an axial mode among the lowest makes it large, not small).

    Returns
    -------
    eigenvalues, errors : ndarray
        Shape (count,) each.
    effects : ndarray or None
        The axial field's effect per mode; None unless asked (or when the model is full).
    """
    from compare.selection.richardson import check_meshes, coarse_then_fine, error_from_gaps

    scale = spectrum_scale(scene)
    speeds = (float(omega_rad_s),)

    def relative_gaps(a, b, scale):
        if not at_zero:
            return _relative_gaps(a, b, scale)
        a, b = np.asarray(a, float), np.asarray(b, float)
        return np.abs(a - b) / np.maximum(np.abs(b), scale) / 2.0

    if route == "fe":
        from compare.selection.mesh_route import MeshSolves

        solves = MeshSolves(scene, plane, model, count)
        _, lam = solves.spectrum(speeds, size, full)
        meshes = check_meshes(size, count)
        _, check = solves.spectrum(speeds, meshes[0], full)
        _, further = solves.spectrum(speeds, meshes[1], full)
        gap = relative_gaps(*coarse_then_fine(lam, check, size, meshes[0]), scale)
        gap_next = relative_gaps(*coarse_then_fine(check, further, meshes[0], meshes[1]),
                                 scale)
        errors = np.asarray(error_from_gaps(size, meshes, gap, gap_next), float)
        with_field = solves.spectrum(speeds, size, True)[1] if axial and not full else None
    else:
        from compare.selection.spectral import amm_spectrum

        _, lam, rich = amm_spectrum(scene, plane, "prescribed", model, speeds, count, size,
                                    full, richer=2 * size)
        # a basis of n modes holds n of them, however many are asked for
        lam, rich = lam[:, :size], rich[:, :size]
        errors = relative_gaps(lam, rich, scale)
        with_field = (amm_spectrum(scene, plane, "prescribed", model, speeds, count, size,
                                   True)[1] if axial and not full else None)
    if with_field is not None:
        lam, with_field = lam[:, :with_field.shape[1]], with_field[:, :lam.shape[1]]
        errors = errors[:, :lam.shape[1]]
    effects = None if with_field is None else relative_gaps(lam, with_field, scale)[0]
    return lam[0], np.maximum(errors[0], ROUNDOFF_FLOOR), effects


def chosen_spectrum(scene: Scene, plane: str, model: str, route: str, size: int, full: bool,
                    omega_rad_s: float, count: int) -> np.ndarray:
    """The lowest ``count`` ω² (rad²/s²) of the chosen model at one speed, prescribed hub."""
    speeds = (float(omega_rad_s),)
    if route == "fe":
        from compare.selection.mesh_route import MeshSolves

        return MeshSolves(scene, plane, model, count).spectrum(speeds, size, full)[1][0]
    from compare.selection.spectral import amm_spectrum

    return amm_spectrum(scene, plane, "prescribed", model, speeds, count, size, full)[1][0]
