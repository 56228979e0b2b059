"""Closed-form references for the tests, computed independently of the packages."""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq


def cantilever_roots(count: int) -> np.ndarray:
    """β_k L of the clamped-free beam by Brent's method on cos b + 1/cosh b (bracketed)."""
    roots = []
    for k in range(1, count + 1):
        guess = (2 * k - 1) * np.pi / 2
        roots.append(brentq(lambda b: np.cos(b) + 1 / np.cosh(b), guess - 0.6, guess + 0.6,
                            xtol=1e-15, rtol=1e-15))
    return np.array(roots)


def natural_eigenvalues(beam, count: int) -> np.ndarray:
    """ω² (rad²/s²) of the clamped-free beam: (βL)⁴ EI/(ρA L⁴)."""
    ei = beam.youngs_modulus * beam.second_moment
    rho_a = beam.density * beam.area
    return cantilever_roots(count) ** 4 * ei / (rho_a * beam.length**4)


def tip_mass_roots(mass_ratio: float, count: int) -> np.ndarray:
    """βL of a cantilever carrying a tip point mass m_t = mass_ratio · ρAL.

    Frequency equation 1 + cos β cosh β + μ β (cos β sinh β − sin β cosh β) = 0, divided by
    cosh β so that it stays finite.
    """
    def f(b):
        return (1 / np.cosh(b) + np.cos(b)
                + mass_ratio * b * (np.cos(b) * np.tanh(b) - np.sin(b)))

    grid = np.linspace(0.05, (count + 1) * np.pi, 4000)
    values = f(grid)
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb
             in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True) if fa * fb < 0]
    return np.array(roots[:count])


def southwell_coefficients() -> tuple[float, float]:
    """First-mode κ₀ and κ₁ of ω² = ω₀² + (κ₀ + κ₁ r0/L) Ω² (flapwise), by quadrature.

    κ = ∫ n φ'² / ∫ ρA φ² with the exact first cantilever mode; κ₀ = 1.1933 in the
    rotating-blade literature (hub radius zero).
    """
    b = cantilever_roots(1)[0]
    s = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))

    def phi(x):
        return np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))

    def dphi(x):
        return b * (np.sinh(b * x) + np.sin(b * x) - s * (np.cosh(b * x) - np.cos(b * x)))

    def integral(f):
        return quad(f, 0, 1, epsabs=1e-13, epsrel=1e-13, limit=200)[0]

    mass = integral(lambda x: phi(x) ** 2)
    k0 = integral(lambda x: 0.5 * (1 - x * x) * dphi(x) ** 2)
    k1 = integral(lambda x: (1 - x) * dphi(x) ** 2)
    return k0 / mass, k1 / mass
