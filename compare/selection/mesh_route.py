"""The mesh route inside one spectral selection: its solves (each made once per request), the
mesh choice and its Richardson estimate, and the free hub on the mesh
(:mod:`compare.routes.fe_free_hub`)."""

from __future__ import annotations

import numpy as np

from compare.scenes.beam_scene import Scene, fe_beam
from compare.selection.gaps import SAFETY, relative_gaps, spectrum_scale
from compare.selection.records import ROUNDOFF_FLOOR
from compare.selection.richardson import check_meshes, coarse_then_fine, error_from_gaps

__all__ = ["fe_spectrum", "MeshSolves", "free_hub_refusal", "fe_select", "fe_estimate"]


def fe_spectrum(scene: Scene, plane: str, model: str, speeds, count: int, elements: int,
                full: bool = False):
    """FE results and eigenvalues (speeds × count) on ``elements`` elements."""
    import fem_beam

    beam = fe_beam(scene, plane)
    extra = {"full": True} if full else {}
    results = [fem_beam.frequencies(beam, w, model, count, elements, **extra) for w in speeds]
    return results, np.array([r.eigenvalues_rad2_s2[:count] for r in results])


class MeshSolves:
    """The mesh solves of one selection, each made once.

    With the axial field decided by measurement, one request solves the simplified mesh
    (its choice), the full model on that mesh (the effect) and then the full model's ladder,
    which starts from the same choice and estimates the same mesh first: at 100 modes on
    2 272 elements the repeated choice and full solve were 3.5 of 12 s.
    """

    def __init__(self, scene: Scene, plane: str, model: str, count: int,
                 hub: str = "prescribed"):
        self.scene, self.plane, self.model, self.count = scene, plane, model, count
        self.hub = hub
        self._spectra: dict = {}
        self._choices: dict = {}

    def spectrum(self, speeds, elements: int, full: bool):
        """As :func:`fe_spectrum` for this request's scene, plane, model, count and hub (the
        free hub: :func:`compare.routes.fe_free_hub.free_hub_spectrum`, simplified model)."""
        key = (tuple(speeds), int(elements), bool(full))
        if key not in self._spectra:
            if self.hub == "free":
                from compare.routes.fe_free_hub import free_hub_spectrum

                beam = fe_beam(self.scene, self.plane)
                results = [free_hub_spectrum(beam, self.scene.hub_inertia, w, self.model,
                                             self.count, elements) for w in speeds]
                self._spectra[key] = (results, np.array([r.eigenvalues_rad2_s2[:self.count]
                                                         for r in results]))
            else:
                self._spectra[key] = fe_spectrum(self.scene, self.plane, self.model, speeds,
                                                 self.count, elements, full)
        return self._spectra[key]

    def solved(self, speeds, full: bool, besides: int) -> tuple:
        """Every result solved at exactly ``speeds`` with ``full``, on a mesh other than
        ``besides`` (the answer's), one per speed and mesh."""
        return tuple(r for (at, elements, with_full), (results, _) in self._spectra.items()
                     if at == tuple(speeds) and with_full == full and elements != besides
                     for r in results)

    def converged(self, omega: float, rtol: float):
        """``fem_beam.converged_frequencies`` of the simplified beam (result, choice)."""
        import fem_beam

        result, choice = fem_beam.converged_frequencies(
            fe_beam(self.scene, self.plane), omega, self.model, self.count, rtol)
        self._choices[omega, rtol] = choice
        self._spectra[(omega,), choice.elements, False] = (
            [result], np.array([result.eigenvalues_rad2_s2[:self.count]]))
        return result, choice

    def choice(self, omega: float, rtol: float):
        """``fem_beam.choose_elements`` of the simplified beam: the same choice as
        :meth:`converged` made (one rule, deterministic)."""
        import fem_beam

        if (omega, rtol) not in self._choices:
            self._choices[omega, rtol] = fem_beam.choose_elements(
                fe_beam(self.scene, self.plane), self.model, omega, self.count, rtol)
        return self._choices[omega, rtol]


def free_hub_refusal(scene: Scene, plane: str) -> str | None:
    """Why the mesh route cannot take this free hub (None: it can)."""
    from compare.routes.fe_free_hub import supports

    return supports(fe_beam(scene, plane), scene.hub_inertia)


def fe_select(solves: MeshSolves, speeds, rtol, full):
    free = solves.hub == "free"
    if not full and not free and len(speeds) == 1:
        # one speed: the mesh check's solve is the answer (no second solve of the same mesh)
        result, choice = solves.converged(speeds[0], rtol)
        return choice.elements, max(choice.estimated_error, ROUNDOFF_FLOOR), [result]
    choices = [solves.choice(w, rtol) for w in speeds]
    elements = max(c.elements for c in choices)
    if free:
        from compare.routes.fe_free_hub import DENSE_ELEMENT_LIMIT

        # the prescribed hub's mesh is where the free hub starts (the hub row adds one
        # coupling, not resolution), then Richardson decides, up to the dense solve's limit
        elements = min(elements, DENSE_ELEMENT_LIMIT)
        while True:
            results, estimate = fe_estimate(solves, speeds, elements, False)
            if estimate <= SAFETY * rtol:
                return elements, estimate, results
            if elements >= DENSE_ELEMENT_LIMIT:
                raise ValueError(f"the free-hub mesh reaches {estimate:.1e} at the dense "
                                 f"solve's limit of {DENSE_ELEMENT_LIMIT} elements")
            elements = min(2 * elements, DENSE_ELEMENT_LIMIT)
    if full:
        # the mesh rule knows the bending part only: check the full model by Richardson and
        # refine until it meets the tolerance too
        for _ in range(6):
            results, estimate = fe_estimate(solves, speeds, elements, True)
            if estimate <= SAFETY * rtol:
                return elements, estimate, results
            elements = 2 * elements
        raise ValueError(f"the full mesh model does not reach {rtol:g} with {elements} "
                         "elements")
    results, _ = solves.spectrum(speeds, elements, full)
    # each speed's estimate was made on its own mesh; on the largest it is no larger
    estimate = max(max(c.estimated_error for c in choices), ROUNDOFF_FLOOR)
    return elements, estimate, results


def fe_estimate(solves: MeshSolves, speeds, elements, full):
    """Richardson estimate (eigenvalue error ∝ h^p, p observed in [2, 4]) of the mesh of
    ``elements`` elements, against the meshes
    :func:`compare.selection.richardson.check_meshes` names."""
    results, lam = solves.spectrum(speeds, elements, full)
    if solves.hub == "free":
        from compare.routes.fe_free_hub import DENSE_ELEMENT_LIMIT

        meshes = check_meshes(elements, solves.count, limit=DENSE_ELEMENT_LIMIT)
    else:
        meshes = check_meshes(elements, solves.count)
    _, check = solves.spectrum(speeds, meshes[0], full)
    _, further = solves.spectrum(speeds, meshes[1], full)
    scale = spectrum_scale(solves.scene)
    gap = relative_gaps(*coarse_then_fine(lam, check, elements, meshes[0]), scale)
    gap_next = relative_gaps(*coarse_then_fine(check, further, meshes[0], meshes[1]), scale)
    error = float(np.max(error_from_gaps(elements, meshes, gap, gap_next)))
    if solves.hub == "free":
        from compare.plant.plant import FE_ROUNDOFF_FACTOR

        # the dense free-hub solve's round-off, which Richardson does not see (as the plant)
        error += FE_ROUNDOFF_FACTOR * float(np.finfo(float).eps) * elements**2
    return results, max(error, ROUNDOFF_FLOOR)
