"""Critical speed: the spin at which the lowest eigenvalue of a model crosses zero."""

from __future__ import annotations

import math

import scipy.optimize as opt

from .modal import lowest_modes
from .models import check_model, spin_terms
from .operators import BeamOperators

__all__ = ["critical_speed_on"]

_SEARCH_DECADES = 12


def critical_speed_on(ops: BeamOperators, model: str = "tlam",
                      rtol: float = 1e-12) -> float | None:
    """Smallest Ω > 0 with λ₁(Ω) = 0, or None if the model never loses stability.

    λ₁ is concave in s = Ω² (the lowest eigenvalue of a pencil affine in s), so it has at most
    one root for s > 0: bracketed by doubling s from the natural λ₁ up to 1e12 times it, then
    found by Brent's method in s. A model that stays stable that far returns None.

    Parameters
    ----------
    ops : BeamOperators
        Assembled mesh.
    model : str
        ``tlam`` (the case that has one in plane), ``foam`` or ``natural``.
    rtol : float
        Relative tolerance on Ω² (the tolerance on Ω is half of it).

    Returns
    -------
    float or None
        Critical speed (rad/s).
    """
    check_model(model)

    def lowest(s: float) -> float:
        geometric, softening = spin_terms(model, ops.beam.plane, math.sqrt(s))
        return float(lowest_modes(ops, geometric, softening, 1)[0][0])

    if model == "natural":
        return None
    low, high = 0.0, 2.0 * lowest(0.0)
    for _ in range(math.ceil(_SEARCH_DECADES / math.log10(2))):
        if lowest(high) < 0:
            break
        low, high = high, 2.0 * high
    else:
        return None
    root = opt.brentq(lowest, low, high, xtol=1e-300, rtol=max(rtol, 4e-16), maxiter=200)
    return math.sqrt(root)
