"""Weak forms of the rotating Euler–Bernoulli beam (scikit-fem bilinear forms).

Parameters reach the forms as quadrature-point fields: ``EI``, ``rhoA`` and ``n`` (the
centrifugal axial force per unit Ω², kg·m). The centrifugal form is multiplied by Ω² and the
spin-softening form (the mass form) by −Ω² when the stiffness at a speed is put together.
"""

from __future__ import annotations

from skfem import BilinearForm
from skfem.helpers import dd, ddot, dot, grad

__all__ = ["bending", "mass", "centrifugal"]


@BilinearForm
def bending(u, v, w):
    """Bending stiffness ∫ EI w'' v'' dx."""
    return w.EI * ddot(dd(u), dd(v))


@BilinearForm
def mass(u, v, w):
    """Distributed mass ∫ ρA w v dx; also the in-plane spin softening per unit −Ω²."""
    return w.rhoA * u * v


@BilinearForm
def centrifugal(u, v, w):
    """Geometric stiffness of the centrifugal axial force per unit Ω², ∫ n(x) w' v' dx."""
    return w.n * dot(grad(u), grad(v))
