"""Admissible functions: cantilever roots, stable mode shapes, rod modes; n = 60 checks."""

import math

import numpy as np
import pytest
import scipy.optimize

from amm.basis import cantilever_modes, cantilever_roots, rod_modes, rod_wavenumbers
from amm.matrices import modal_matrices
from amm.parameters import PAPER_SATELLITE

N_LARGE = 60


def independent_roots(count):
    """Roots of cos β cosh β = −1 by bracketing: exactly one root in each ((k−1)π, kπ)."""

    def f(beta):
        return math.cos(beta) + 1.0 / math.cosh(beta)

    return np.array(
        [
            scipy.optimize.brentq(f, (k - 1) * math.pi, k * math.pi, xtol=1e-15, rtol=1e-15)
            for k in range(1, count + 1)
        ]
    )


def textbook_modes(x, length, count, derivative):
    """The textbook cosh/sinh form: accurate only while e^β is small (k <= 3 here)."""
    beta = independent_roots(count)
    bx = beta * np.asarray(x)[:, None] / length
    sigma = (np.cosh(beta) + np.cos(beta)) / (np.sinh(beta) + np.sin(beta))
    forms = [
        np.cosh(bx) - np.cos(bx) - sigma * (np.sinh(bx) - np.sin(bx)),
        np.sinh(bx) + np.sin(bx) - sigma * (np.cosh(bx) - np.cos(bx)),
        np.cosh(bx) + np.cos(bx) - sigma * (np.sinh(bx) + np.sin(bx)),
    ]
    return forms[derivative] * (beta / length) ** derivative


def test_roots_match_bracketed_roots_to_machine_precision():
    # Newton from the asymptote vs Brent in a bracket: both converge to the double nearest
    # the root, so they agree to a few ulps (4e-16 relative).
    assert np.allclose(cantilever_roots(N_LARGE), independent_roots(N_LARGE), rtol=4e-16, atol=0)


def test_roots_stay_finite_past_the_cosh_overflow():
    # β_k ≈ (2k − 1)π/2 passes 710 (where cosh overflows) at k = 227; the selector checks
    # n = 200 against n' = 250. From k = 12 on (sech β < 1e-16) the root is the asymptote to
    # round-off.
    roots = cantilever_roots(300)
    asymptote = (2 * np.arange(1, 301) - 1) * math.pi / 2
    assert np.all(np.isfinite(roots))
    assert np.allclose(roots[11:], asymptote[11:], rtol=4e-16, atol=0)
    tip = cantilever_modes([10.0], 10.0, 300)[0]
    assert np.allclose(np.abs(tip), 2.0, rtol=0, atol=1e-12)


def test_roots_match_the_classic_table():
    # docs/theory/model.md §1 quotes βL to 4 decimals, then (2k − 1)π/2; half a unit in the
    # 4th decimal.
    roots = cantilever_roots(10)
    assert np.allclose(roots[:5], [1.8751, 4.6941, 7.8548, 10.9955, 14.1372], atol=5e-5, rtol=0)
    assert np.allclose(roots[5:], (2 * np.arange(6, 11) - 1) * math.pi / 2, atol=5e-5, rtol=0)


@pytest.mark.parametrize("derivative", [0, 1, 2])
def test_stable_form_equals_textbook_form_where_that_is_accurate(derivative):
    # For k <= 3 (e^β < 3e3) the textbook form loses at most ~4 digits of 16: 1e-11 absolute
    # on values of size <= 2 (β/L)^d.
    length = 10.0
    x = np.linspace(0.0, length, 41)
    ours = cantilever_modes(x, length, 3, derivative)
    scale = (cantilever_roots(3) / length) ** derivative
    assert np.allclose(ours / scale, textbook_modes(x, length, 3, derivative) / scale, atol=1e-11)


def test_boundary_conditions_hold_for_sixty_modes():
    # Clamped root: φ = φ' = 0; free tip: φ'' = 0 and |φ(L)| = 2 in this normalisation. Values
    # are O(1) after dividing by (β/L)^d, so 1e-12 absolute is ~5000 ulps: a cancelling form
    # (e^β ~ 1e81 at k = 60) would be off by many orders of magnitude.
    length = 10.0
    ends = np.array([0.0, length])
    scale = cantilever_roots(N_LARGE) / length
    phi = cantilever_modes(ends, length, N_LARGE)
    dphi = cantilever_modes(ends, length, N_LARGE, 1) / scale
    ddphi = cantilever_modes(ends, length, N_LARGE, 2) / scale**2
    signs = (-1.0) ** np.arange(N_LARGE)
    assert np.allclose(phi[0], 0.0, atol=1e-12)
    assert np.allclose(dphi[0], 0.0, atol=1e-12)
    assert np.allclose(ddphi[1], 0.0, atol=1e-12)
    assert np.allclose(phi[1], 2.0 * signs, atol=1e-12, rtol=0)


def test_derivatives_are_derivatives_of_the_modes():
    # Fourth-order central differences: error ~ (h β/L)^4 / 30 + ε/h; with β/L < 19 and
    # h = 1e-3 m this is below 1e-9 of the derivative's scale (β/L)^d.
    length, h = 10.0, 1e-3
    x = np.linspace(0.05, length - 0.05, 23)
    scale = cantilever_roots(N_LARGE) / length
    for derivative in (1, 2):
        f = [cantilever_modes(x + k * h, length, N_LARGE, derivative - 1) for k in (-2, -1, 1, 2)]
        numeric = (f[0] - 8 * f[1] + 8 * f[2] - f[3]) / (12 * h)
        exact = cantilever_modes(x, length, N_LARGE, derivative)
        assert np.allclose(numeric / scale**derivative, exact / scale**derivative, atol=1e-9)


def test_mass_matrix_is_diagonal_for_sixty_modes():
    # Exact eigenfunctions are orthogonal with ∫φ² dx = L, so M2 = 2ρA L I. Quadrature and
    # evaluation round-off: ~100 ulps of a sum of 960 terms, below the 1e-12 asked for.
    matrices = modal_matrices(PAPER_SATELLITE, N_LARGE, axial=True)
    unit = 2.0 * PAPER_SATELLITE.mass_per_length * PAPER_SATELLITE.length
    assert np.allclose(matrices.M2 / unit, np.eye(N_LARGE), rtol=0, atol=1e-12)
    assert np.allclose(matrices.M1 / unit, np.eye(N_LARGE), rtol=0, atol=1e-12)


def test_stiffness_diagonal_is_the_analytic_beta_four_for_sixty_modes():
    # ∫ φ''² dx = (β/L)^4 ∫ φ² dx = β^4 / L^3, so K2 = 2 EI β^4 / L^3 I with the independently
    # bracketed roots; relative 1e-12 on the diagonal, and off-diagonals 1e-12 relative to
    # the geometric mean of the two diagonal entries they couple.
    sat = PAPER_SATELLITE
    matrices = modal_matrices(sat, N_LARGE, axial=False)
    analytic = 2.0 * sat.bending_stiffness * independent_roots(N_LARGE) ** 4 / sat.length**3
    assert np.allclose(np.diag(matrices.K2), analytic, rtol=1e-12, atol=0)
    normalised = matrices.K2 / np.sqrt(np.outer(analytic, analytic))
    assert np.allclose(normalised, np.eye(N_LARGE), rtol=0, atol=1e-12)


def test_rod_modes_satisfy_clamped_free_conditions_and_derivatives():
    length = 10.0
    gamma = rod_wavenumbers(N_LARGE)
    assert np.allclose(gamma, (2 * np.arange(1, N_LARGE + 1) - 1) * math.pi / 2, rtol=1e-15)
    ends = np.array([0.0, length])
    # sin(0) = 0 exactly; cos((2k−1)π/2) in floating point is ~k ε, so 1e-13 after scaling.
    assert np.all(rod_modes(ends, length, N_LARGE)[0] == 0.0)
    assert np.allclose(rod_modes(ends, length, N_LARGE, 1)[1] * length / gamma, 0.0, atol=1e-13)
    x = np.linspace(0.0, length, 17)
    second = rod_modes(x, length, N_LARGE, 2)
    expected = -((gamma / length) ** 2) * rod_modes(x, length, N_LARGE)
    assert np.allclose(second, expected, rtol=1e-14)


@pytest.mark.parametrize("count", [0, -3, 2.5, True, "5"])
def test_bad_mode_counts_are_rejected(count):
    with pytest.raises(ValueError, match=r"modes must be an integer >= 1"):
        cantilever_modes([0.0], 1.0, count)


@pytest.mark.parametrize("derivative", [-1, 3, True])
def test_bad_derivative_orders_are_rejected(derivative):
    with pytest.raises(ValueError, match=r"derivative must be 0, 1 or 2"):
        rod_modes([0.0], 1.0, 2, derivative)
