"""Which spin terms each model keeps: the Ω² coefficients of K(Ω) = K_b + Ω²(g K_g − s M)."""

from __future__ import annotations

import math
from typing import Literal

Model = Literal["natural", "tlam", "foam"]
MODELS: tuple[str, ...] = ("natural", "tlam", "foam")

__all__ = ["Model", "MODELS", "spin_terms", "check_model", "check_omega"]


def check_model(model: str) -> str:
    """Return ``model`` or raise ValueError listing the allowed names."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    return model


def check_omega(omega_rad_s: float, name: str = "omega_rad_s") -> float:
    """Return Ω as float or raise ValueError if it is not a finite real number."""
    if isinstance(omega_rad_s, bool) or not isinstance(omega_rad_s, (int, float)):
        raise ValueError(f"{name} must be a finite real number (rad/s), got {omega_rad_s!r}")
    if not math.isfinite(omega_rad_s):
        raise ValueError(f"{name} must be a finite real number (rad/s), got {omega_rad_s!r}")
    return float(omega_rad_s)


def spin_terms(model: str, plane: str, omega_rad_s: float) -> tuple[float, float]:
    """Coefficients (geometric, softening) multiplying K_g and M in K(Ω).

    ``natural`` ignores the spin; ``tlam`` keeps only the in-plane softening −Ω²M (so
    out of plane it is ``natural``); ``foam`` adds the centrifugal stiffening Ω²K_g.

    Examples
    --------
    >>> spin_terms("foam", "in", 2.0)
    (4.0, 4.0)
    >>> spin_terms("tlam", "out", 2.0)
    (0.0, 0.0)
    """
    check_model(model)
    omega2 = check_omega(omega_rad_s) ** 2
    geometric = omega2 if model == "foam" else 0.0
    softening = omega2 if (model != "natural" and plane == "in") else 0.0
    return geometric, softening
