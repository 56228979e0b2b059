"""FE natural frequencies against the analytic cantilever, and how they converge."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from analytic import natural_eigenvalues, tip_mass_roots

from fem_beam import PAPER_BEAM, assemble, cantilever_beta_l, frequencies
from fem_beam.modal import frequencies_on


def freq_error(ne: int, count: int, refine: bool = True) -> np.ndarray:
    result = frequencies_on(assemble(PAPER_BEAM, ne), 0.0, "natural", count, refine=refine)
    exact = np.sqrt(natural_eigenvalues(PAPER_BEAM, count))
    return np.abs(np.sqrt(result.eigenvalues_rad2_s2) / exact - 1)


def test_beta_l_roots_match_independent_brent():
    from analytic import cantilever_roots

    # both are root finders to ~1e-15 on the same equation written the same stable way
    np.testing.assert_allclose(cantilever_beta_l(30), cantilever_roots(30), rtol=1e-13)


@pytest.mark.parametrize("ne", [400, 600, 1000, 1500, 2000, 3000, 4000])
def test_five_natural_frequencies_within_1e8_on_fine_meshes(ne):
    # 1e-8 is the requirement; discretization alone is (βh)⁴/1440 ≈ 1.1e-9 for mode 5 at
    # NE = 400, and round-off in the factored energies ~ ε·NE² ≈ 2e-9 at NE = 4000.
    assert freq_error(ne, 5).max() < 1e-8


@pytest.mark.parametrize("ne", [100, 200, 500, 1000])
def test_first_mode_within_1e9(ne):
    # discretization for mode 1 at NE = 100: (1.875·0.01)⁴/1440 ≈ 9e-11.
    assert freq_error(ne, 1)[0] < 1e-9


def test_stock_shift_invert_loses_digits_where_refinement_does_not():
    # the hard case the refinement exists for: the assembled-matrix route is measured here
    # at ~2e-3 (NE = 2000); if a future scikit-fem fixes this, this test says so.
    assert freq_error(2000, 5, refine=False).max() > 1e-6
    assert freq_error(2000, 5, refine=True).max() < 1e-10


def test_observed_order_is_four():
    # coarse meshes, modes 1-3 in the asymptotic range: slope of log(error) vs log(h)
    meshes = np.array([8, 16, 32, 64])
    errors = np.array([freq_error(ne, 3) for ne in meshes])
    for mode in range(3):
        slope = np.polyfit(np.log(1 / meshes), np.log(errors[:, mode]), 1)[0]
        assert abs(slope - 4) < 0.2, (mode, slope)


def test_error_constant_of_the_mesh_rule():
    # meshing.HERMITE_ERROR_CONSTANT = 1/720 for the relative eigenvalue error / (βh)⁴:
    # re-measure it on meshes where round-off is negligible (errors 1e-4 … 1e-7).
    from fem_beam.meshing import HERMITE_ERROR_CONSTANT

    beta_l = cantilever_beta_l(5)
    for ne in [20, 40, 80]:
        relative_eig = (1 + freq_error(ne, 5)) ** 2 - 1
        constant = relative_eig / (beta_l / ne) ** 4
        np.testing.assert_allclose(constant[2:], HERMITE_ERROR_CONSTANT, rtol=0.05)


@pytest.mark.parametrize(("model", "omega"), [("natural", 0.0), ("foam", 5.0), ("tlam", 3.0)])
def test_nested_refinement_approaches_from_above(model, omega):
    # Rayleigh–Ritz on nested spaces: eigenvalues never increase and never cross the
    # converged value (taken at NE = 2000, converged to ~1e-12).
    meshes = [2, 4, 8, 16, 32, 64, 128, 256]
    values = np.array([frequencies(PAPER_BEAM, omega, model, 3, elements=ne).eigenvalues_rad2_s2
                       for ne in meshes])
    converged = frequencies(PAPER_BEAM, omega, model, 3, elements=2000).eigenvalues_rad2_s2
    # "never increase" up to round-off in the eigenvalues themselves
    assert np.all(np.diff(values, axis=0) <= 1e-12 * np.abs(values[1:]))
    assert np.all(values - converged >= -1e-10 * np.abs(converged))


def test_tip_mass_against_its_frequency_equation():
    # m_t = 0.5 ρAL; analytic roots from 1 + cos β cosh β + μβ(cos β sinh β − sin β cosh β) = 0
    beam = replace(PAPER_BEAM, tip_mass=0.5 * PAPER_BEAM.mass_per_length * PAPER_BEAM.length)
    roots = tip_mass_roots(0.5, 4)
    exact = roots**4 * beam.frequency_scale_rad2_s2
    result = frequencies(beam, 0.0, "natural", 4, elements=400)
    # discretization at NE = 400 for mode 4 is ~1e-10; round-off smaller
    np.testing.assert_allclose(result.eigenvalues_rad2_s2, exact, rtol=1e-8)


@pytest.mark.slow
@pytest.mark.parametrize("ne", range(400, 4001, 100))
def test_five_natural_frequencies_within_1e8_every_100_elements(ne):
    # the same requirement on a dense sweep of meshes (the default run samples seven)
    assert freq_error(ne, 5).max() < 1e-8
