"""Where the two routes meet: the FE operators projected on the assumed modes, and AMM
frequencies converging to the converged FE ones as the mode count grows."""

from __future__ import annotations

import numpy as np
import pytest

import amm
import fem_beam
from compare.scene import PAPER_SCENE, amm_satellite, fe_beam

BEAM = fe_beam(PAPER_SCENE)
SATELLITE = amm_satellite(PAPER_SCENE)


def projected(ne: int, modes: int) -> dict[str, np.ndarray]:
    """2 Φᵀ A Φ for the FE operators, Φ the Hermite interpolant of the cantilever modes.

    The factored rows are used (A = BᵀB), which keep round-off at ε·NE² (see
    fem_beam.operators); the factor 2 is the second beam.
    """
    ops = fem_beam.assemble(BEAM, ne)
    x = ops.node_x_m
    shapes = np.zeros((ops.total_dofs, modes))
    shapes[0::2] = amm.cantilever_modes(x, BEAM.length, modes)
    shapes[1::2] = amm.cantilever_modes(x, BEAM.length, modes, derivative=1)
    phi = shapes[ops.free_dofs]
    out = {}
    for name, rows in (("D", ops.slope_rows), ("M2", ops.value_rows), ("K2", ops.curvature_rows)):
        y = rows @ phi
        out[name] = 2.0 * y.T @ y
    return out


def relative_gap(ne: int, modes: int) -> dict[str, float]:
    matrices = amm.modal_matrices(SATELLITE, modes, axial=False)
    return {name: float(np.abs(value - getattr(matrices, name)).max()
                        / np.abs(getattr(matrices, name)).max())
            for name, value in projected(ne, modes).items()}


def test_projected_fe_geometric_stiffness_equals_d():
    # The gap is the Hermite interpolation error of the modes: O(h⁴) for D and M2, O(h²)
    # for K2 (curvature of a cubic interpolant). Measured: D 2.8e-8 (NE 250) → 1.8e-9 (500)
    # → 1.2e-10 (1000), i.e. ×16 per halving; the tolerance sits a factor ~4 above that.
    coarse, fine, finer = relative_gap(250, 5), relative_gap(500, 5), relative_gap(1000, 5)
    assert finer["D"] < 5e-10 and finer["M2"] < 5e-10
    for name in ("D", "M2"):
        assert np.log2(coarse[name] / fine[name]) == pytest.approx(4.0, abs=0.3)
    assert np.log2(coarse["K2"] / fine["K2"]) > 1.8
    assert finer["K2"] < 1e-6


@pytest.mark.parametrize(("omega", "tolerance"), [(1.0, 5e-10), (20.0, 1e-4)])
def test_amm_foam_converges_to_fe_from_above(omega, tolerance):
    # FE at NE = 2000 is converged to ~1e-12; AMM is Rayleigh–Ritz on cantilever modes, so
    # its ω² lies above and decreases with n. Measured at n = 40: 1.4e-10 (Ω = 1) and
    # 3.2e-5 (Ω = 20, where the spin-stiffened shapes are far from the cantilever modes);
    # tolerances are ~3× those.
    fe = fem_beam.frequencies(BEAM, omega, "foam", 5, elements=2000).eigenvalues_rad2_s2
    by_count = amm.frequencies_by_mode_count(SATELLITE, "foam", omega, max_modes=40)
    errors = []
    for result in by_count:
        k = min(result.modes, 5)
        errors.append((result.eigenvalues_rad2_s2[:k] - fe[:k]) / fe[:k])
    first = np.array([e[0] for e in errors])
    assert np.all(first >= -1e-11)
    assert np.all(np.diff(first) <= 1e-12)
    assert np.all(np.abs(errors[-1]) < tolerance)


@pytest.mark.parametrize("model", ["natural", "tlam", "foam"])
@pytest.mark.parametrize("plane", ["in", "out"])
def test_table2_setting_agrees_between_routes(model, plane):
    # n = 5 against FE: natural is exact in both (cantilever modes); TLAM in plane only
    # shifts by −Ω²; FOAM carries the n = 5 truncation, measured 3.6e-6 in ω² at Ω = 1.
    from dataclasses import replace

    beam, sat = replace(BEAM, plane=plane), replace(SATELLITE, plane=plane)
    fe = fem_beam.frequencies(beam, 1.0, model, 5, elements=1000).eigenvalues_rad2_s2
    am = amm.frequencies(sat, model, 1.0, modes=5).eigenvalues_rad2_s2
    tolerance = 1e-5 if model == "foam" else 1e-10
    np.testing.assert_allclose(am, fe, rtol=tolerance)
