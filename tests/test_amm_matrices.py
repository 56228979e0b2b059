"""Modal matrices: closed forms, D by two routes, quadrature convergence, sub-blocks."""

import dataclasses
import math

import numpy as np
import pytest

from amm.basis import cantilever_modes, cantilever_roots, rod_wavenumbers
from amm.matrices import d_matrix_by_definition, modal_matrices, shape_integral
from amm.parameters import PAPER_SATELLITE
from amm.quadrature import GaussLegendreRule, default_rule

WITH_TIP_MASS = dataclasses.replace(PAPER_SATELLITE, tip_mass=0.8, hub_radius=0.3)
NO_HUB_RADIUS = dataclasses.replace(PAPER_SATELLITE, hub_radius=0.0)
SATELLITES = [PAPER_SATELLITE, WITH_TIP_MASS, NO_HUB_RADIUS]
NAMES = ("V1", "V2", "M1", "M2", "K1", "K2", "R", "D")


def relative_difference(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max()


@pytest.mark.parametrize("satellite", SATELLITES)
def test_rigid_inertia_and_first_moments_have_closed_forms(satellite):
    # Closed forms from integrating the mode shapes by parts (φ'''' = β⁴φ for the beam):
    # ∫φ2 dx = 2σL/β, ∫x φ2 dx = 2L²/β²; ∫φ1 dx = √2 L/γ, ∫x φ1 dx = √2 (−1)^{k+1} L²/γ².
    # Quadrature of smooth integrands on 16-point panels: round-off level, 1e-13 relative.
    n, sat = 8, satellite
    L, rho_a, r0, mt = sat.length, sat.mass_per_length, sat.hub_radius, sat.tip_mass
    matrices = modal_matrices(sat, n)
    beta, gamma = cantilever_roots(n), rod_wavenumbers(n)
    sigma = (np.cosh(beta) + np.cos(beta)) / (np.sinh(beta) + np.sin(beta))
    signs = (-1.0) ** np.arange(n)
    tip2, tip1 = 2.0 * signs, math.sqrt(2.0) * signs
    jb = 2 * rho_a * ((r0 + L) ** 3 - r0**3) / 3 + 2 * mt * (r0 + L) ** 2
    v2 = 2 * rho_a * (r0 * 2 * sigma * L / beta + 2 * L**2 / beta**2) + 2 * mt * (r0 + L) * tip2
    v1 = 2 * rho_a * math.sqrt(2) * (r0 * L / gamma + signs * L**2 / gamma**2)
    v1 = v1 + 2 * mt * (r0 + L) * tip1
    assert math.isclose(matrices.beam_inertia, jb, rel_tol=1e-13)
    assert relative_difference(matrices.V2, v2) < 1e-13
    assert relative_difference(matrices.V1, v1) < 1e-13


@pytest.mark.parametrize("satellite", SATELLITES)
def test_mass_and_stiffness_have_closed_forms(satellite):
    # Orthogonal modes with ∫φ² dx = L; a tip mass adds 2 m_t φ(L) φ(L)ᵀ. K1 = 2EA γ²/L I,
    # K2 = 2EI β⁴/L³ I. Round-off level agreement, 1e-13 relative to the largest entry.
    n, sat = 8, satellite
    L, rho_a, mt = sat.length, sat.mass_per_length, sat.tip_mass
    matrices = modal_matrices(sat, n)
    beta, gamma = cantilever_roots(n), rod_wavenumbers(n)
    signs = (-1.0) ** np.arange(n)
    tip2, tip1 = 2.0 * signs, math.sqrt(2.0) * signs
    eye = np.eye(n)
    expected = {
        "M2": 2 * rho_a * L * eye + 2 * mt * np.outer(tip2, tip2),
        "M1": 2 * rho_a * L * eye + 2 * mt * np.outer(tip1, tip1),
        "K2": np.diag(2 * sat.bending_stiffness * beta**4 / L**3),
        "K1": np.diag(2 * sat.axial_stiffness * gamma**2 / L),
    }
    for name, value in expected.items():
        assert relative_difference(getattr(matrices, name), value) < 1e-13, name


@pytest.mark.parametrize("satellite", SATELLITES)
@pytest.mark.parametrize("modes", [1, 4, 12])
def test_d_from_identity_equals_d_from_its_definition(satellite, modes):
    # Two quadratures of the same integral (single integral of n(x) φ'φ'ᵀ vs the double
    # integral of ρA(r0 + x) S(x)); both are at round-off, so 1e-13 of the largest entry.
    identity = modal_matrices(satellite, modes, axial=False).D
    definition = d_matrix_by_definition(satellite, modes)
    assert relative_difference(identity, definition) < 1e-13


def test_d_is_symmetric_positive_definite_and_exceeds_its_tip_mass_free_value():
    base = modal_matrices(PAPER_SATELLITE, 10, axial=False).D
    heavier = modal_matrices(dataclasses.replace(PAPER_SATELLITE, tip_mass=2.0), 10).D
    assert np.array_equal(base, base.T)
    assert np.linalg.eigvalsh(base).min() > 0.0
    assert np.linalg.eigvalsh(heavier - base).min() > 0.0


def test_shape_integral_is_the_running_integral_of_slope_products():
    # S(0) = 0, S is symmetric, and dS/dx = φ'φ'ᵀ: fourth-order central differences with
    # h = 1e-3 m have error ~ h⁴ (β/L)^6 / 30 < 1e-11 of the scale (β/L)² for n = 6.
    sat, n, h = PAPER_SATELLITE, 6, 1e-3
    x = np.array([0.37, 2.5, 5.0, 7.77, 9.9])
    assert np.all(shape_integral(sat, n, np.array([0.0])) == 0.0)
    slopes = cantilever_modes(x, sat.length, n, 1)
    s = [shape_integral(sat, n, x + k * h) for k in (-2, -1, 1, 2)]
    derivative = (s[0] - 8 * s[1] + 8 * s[2] - s[3]) / (12 * h)
    scale = (cantilever_roots(n)[-1] / sat.length) ** 2
    expected = np.einsum("ja,jb->jab", slopes, slopes)
    assert np.abs(derivative - expected).max() / scale < 1e-11


@pytest.mark.parametrize("modes", [1, 5, 20, 60])
def test_doubling_the_quadrature_changes_nothing_above_1e_12(modes):
    rule = default_rule(modes)
    coarse = modal_matrices(PAPER_SATELLITE, modes, rule=rule)
    fine = modal_matrices(PAPER_SATELLITE, modes, rule=rule.refined())
    assert fine.rule.panels == 2 * coarse.rule.panels
    assert math.isclose(coarse.beam_inertia, fine.beam_inertia, rel_tol=1e-12)
    for name in NAMES:
        assert relative_difference(getattr(coarse, name), getattr(fine, name)) < 1e-12, name


def test_more_points_per_panel_changes_nothing_above_1e_12():
    coarse = modal_matrices(PAPER_SATELLITE, 30)
    fine = modal_matrices(PAPER_SATELLITE, 30, rule=GaussLegendreRule(30, 32))
    for name in NAMES:
        assert relative_difference(getattr(coarse, name), getattr(fine, name)) < 1e-12, name


def test_default_rule_grows_with_the_mode_count():
    assert default_rule(7) == GaussLegendreRule(panels=7, points_per_panel=16)
    x, w = default_rule(7).nodes_weights(10.0)
    assert x.shape == w.shape == (7 * 16,)
    assert math.isclose(w.sum(), 10.0, rel_tol=1e-15)


def test_leading_sub_blocks_are_the_smaller_model():
    # Same integrals with different (both converged) rules: round-off, 1e-13.
    large = modal_matrices(PAPER_SATELLITE, 12)
    for n in (1, 5, 11):
        small, cut = modal_matrices(PAPER_SATELLITE, n), large.truncated(n)
        assert cut.modes == n and cut.M2.shape == (n, n) and cut.V1.shape == (n,)
        for name in NAMES:
            assert relative_difference(getattr(cut, name), getattr(small, name)) < 1e-13, name
    with pytest.raises(ValueError, match=r"modes must be between 1 and 12, got 13"):
        large.truncated(13)


def test_transverse_only_assembly_builds_no_axial_matrices_and_arrays_are_read_only():
    matrices = modal_matrices(PAPER_SATELLITE, 3, axial=False)
    assert not matrices.has_axial
    assert matrices.V1 is None and matrices.M1 is None and matrices.K1 is None
    assert matrices.R is None
    with pytest.raises(ValueError, match="read-only"):
        matrices.M2[0, 0] = 1.0


def test_shape_integral_rejects_points_off_the_beam():
    with pytest.raises(ValueError, match=r"x_m must lie in \[0, 10\.0\] m"):
        shape_integral(PAPER_SATELLITE, 2, np.array([10.5]))
