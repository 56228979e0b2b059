"""The finite-element route at its verified mesh limit, and honest failures beyond it.

Past ~13000 elements the LU factors that drive the eigenvalue refinement are too
ill-conditioned (ε·cond(K) ~ ε·NE⁴ reaches 1) and ω₁² drifts (measured 7e-7 at 16000, 2e-5
at 20000, 3e-4 at 50000): the limit is where the accuracy is verified, and this test checks it.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from fem_beam import PAPER_BEAM, MeshLimitError, cantilever_beta_l, choose_elements
from fem_beam.modal import lowest_modes
from fem_beam.operators import MAX_ELEMENTS, build_operators


def test_natural_eigenvalues_are_exact_at_the_mesh_limit():
    ops = build_operators(PAPER_BEAM, MAX_ELEMENTS)
    values, _ = lowest_modes(ops, 0.0, 0.0, 3)
    exact = cantilever_beta_l(3) ** 4 * PAPER_BEAM.frequency_scale_rad2_s2
    # Hermite discretization error at h = L/12000 is ~(βh)⁴/720 < 1e-17; what remains is
    # round-off, measured 4e-12 at 12000 (and 3e-8 at 14000, where the drift starts)
    np.testing.assert_allclose(values, exact, rtol=1e-10)


def test_a_mesh_beyond_the_limit_is_refused():
    with pytest.raises(ValueError, match=rf"elements must be in \[1, {MAX_ELEMENTS}\]"):
        build_operators(PAPER_BEAM, MAX_ELEMENTS + 1)


def test_a_request_needing_more_is_a_numerical_failure_not_a_hang():
    start = time.perf_counter()
    with pytest.raises(MeshLimitError, match="exceeds the verified limit of 12000"):
        choose_elements(PAPER_BEAM, "natural", 0.0, 10**9)  # used to loop over 1e9 roots
    assert not isinstance(MeshLimitError("x"), ValueError)  # exit 1, not a usage error
    assert time.perf_counter() - start < 5


def test_a_mesh_that_does_not_converge_is_refused(monkeypatch):
    # an error estimate that falls too slowly for eight h⁴ refinements: the choice raises
    # instead of returning a mesh above the tolerance (the estimate stays 1.5 × tolerance)
    from fem_beam import meshing

    monkeypatch.setattr(meshing, "estimated_error", lambda *args: 1.5e-6)
    with pytest.raises(MeshLimitError, match="after 8 refinements"):
        meshing.converged_modes(PAPER_BEAM, "foam", 1.0, 5, tolerance=1e-6)
