"""Physical parameters of the hub–beam satellite (DESIGN §1)."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Literal

__all__ = ["PAPER_SATELLITE", "Plane", "Satellite"]

Plane = Literal["in", "out"]
_PLANES: tuple[str, ...] = ("in", "out")


@dataclass(frozen=True)
class Satellite:
    """A rigid hub carrying two identical uniform Euler–Bernoulli beams.

    The beams are clamped at ``hub_radius`` and point in opposite directions; they deform
    anti-symmetrically, so one beam is modelled and every beam integral carries a factor 2.

    Parameters
    ----------
    length : float
        Beam length ``L`` (m), > 0.
    area : float
        Cross-section area ``A`` (m²), > 0.
    second_moment : float
        Second moment of area ``I`` of the cross-section about the bending axis (m⁴), > 0.
    density : float
        Mass density ``ρ`` (kg/m³), > 0.
    youngs_modulus : float
        Young's modulus ``E`` (Pa), > 0.
    hub_radius : float
        Radius ``r0`` at which each beam is clamped to the hub (m), >= 0.
    hub_inertia : float
        Moment of inertia ``J_h`` of the rigid hub about the spin axis (kg·m²), > 0.
    tip_mass : float, optional
        Point mass ``m_t`` at each beam tip (kg), >= 0. Its rotary inertia is neglected.
    plane : {"in", "out"}, optional
        ``"in"``: bending in the plane of rotation (chordwise, the paper's case, with spin
        softening). ``"out"``: bending out of that plane (flapwise).

    Raises
    ------
    ValueError
        If a property is not a finite number in its allowed range, or ``plane`` is unknown.

    Examples
    --------
    >>> from dataclasses import replace
    >>> replace(PAPER_SATELLITE, hub_radius=0.0).hub_radius
    0.0
    >>> round(PAPER_SATELLITE.bending_stiffness, 2)
    555.98
    """

    length: float
    area: float
    second_moment: float
    density: float
    youngs_modulus: float
    hub_radius: float
    hub_inertia: float
    tip_mass: float = 0.0
    plane: Plane = "in"

    def __post_init__(self) -> None:
        positive = ("length", "area", "second_moment", "density", "youngs_modulus", "hub_inertia")
        for name in positive:
            _check_number(name, getattr(self, name), strictly_positive=True)
        for name in ("hub_radius", "tip_mass"):
            _check_number(name, getattr(self, name), strictly_positive=False)
        if self.plane not in _PLANES:
            raise ValueError(f"plane must be one of {_PLANES}, got {self.plane!r}")

    @property
    def mass_per_length(self) -> float:
        """Mass per unit length ``ρA`` (kg/m)."""
        return self.density * self.area

    @property
    def bending_stiffness(self) -> float:
        """Bending stiffness ``EI`` (N·m²)."""
        return self.youngs_modulus * self.second_moment

    @property
    def axial_stiffness(self) -> float:
        """Axial stiffness ``EA`` (N)."""
        return self.youngs_modulus * self.area


def _check_number(name: str, value: object, *, strictly_positive: bool) -> None:
    allowed = "a finite number > 0" if strictly_positive else "a finite number >= 0"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    if not math.isfinite(value) or value < 0 or (strictly_positive and value == 0):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")


PAPER_SATELLITE = Satellite(
    length=10.0,
    area=7.3025e-5,
    second_moment=8.0265e-9,
    density=2.6538e3,
    youngs_modulus=6.9268e10,
    hub_radius=1.0,
    hub_inertia=500.0,
)
"""Table I of Bai, Huang & Liu (SI units), bending in the plane of rotation."""
