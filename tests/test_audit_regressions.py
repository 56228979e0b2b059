"""Regressions found by the accuracy audit (experiments/audit.py): answers whose printed
accuracy was wrong. Each test failed before its fix; the truth is independent of the
answer's own estimate (named in each test)."""

from __future__ import annotations

import numpy as np

import amm
from compare.plant.plant import linearize_amm, relative_errors

SAT = amm.PAPER_SATELLITE


def _positive_frequencies(plant) -> np.ndarray:
    upper = plant.poles.imag[plant.poles.imag > 0]
    return np.sort(upper)


def test_spinning_full_plant_reports_the_frequencies_of_its_poles():
    # The full model spinning is gyroscopic (hub and Coriolis coupling of the axial field):
    # the plant printed the ω² of (K, M) instead, 2.2e-4 from its own first pole and 3.1e-4
    # from the first axial one at 10 rad/s with n = 4, the axial ones "estimated" at 1e-12.
    plant = linearize_amm(SAT, 10.0, "foam", modes=4, full=True)
    printed = np.sqrt(np.abs(plant.elastic_eigenvalues_rad2_s2))
    assert np.allclose(printed, _positive_frequencies(plant), rtol=1e-9, atol=0)
    # truth: the free-hub gyroscopic spectrum on 40 modes per field (amm.frequencies), each
    # mode against the nearest (the axial and bending modes interleave)
    reference = amm.frequencies(SAT, 10.0, "foam", 40, hub="free", full=True)
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2,
                                    reference.eigenvalues_rad2_s2, nearest=True))
    estimate = np.array(plant.eigenvalue_errors)
    resolved = true > 1e-10
    assert resolved.all()  # the rod modes are not exact once the Coriolis coupling acts
    assert np.all(estimate >= 0.5 * true) and np.all(estimate <= 2.0 * true)
