"""The rotating beam as input data: geometry, material, hub radius, tip mass, bending plane."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Literal

Plane = Literal["in", "out"]
PLANES: tuple[str, ...] = ("in", "out")

_POSITIVE = ("length", "area", "second_moment", "density", "youngs_modulus")
_NON_NEGATIVE = ("hub_radius", "tip_mass")


@dataclass(frozen=True)
class Beam:
    """Uniform Euler–Bernoulli beam clamped to a hub that spins about a fixed axis.

    Parameters
    ----------
    length : float
        Beam length L (m).
    area : float
        Cross-section area A (m²).
    second_moment : float
        Area moment of inertia I of the section for the bending direction (m⁴).
    density : float
        Mass density ρ (kg/m³).
    youngs_modulus : float
        Young's modulus E (Pa).
    hub_radius : float
        Distance r0 from the spin axis to the clamped root (m), >= 0.
    tip_mass : float
        Point mass at the free end (kg), >= 0.
    plane : {"in", "out"}
        Bending in the plane of rotation ("in", chordwise: centrifugal stiffening and spin
        softening) or out of it ("out", flapwise: stiffening only).

    Examples
    --------
    >>> from dataclasses import replace
    >>> round(PAPER_BEAM.bending_stiffness, 2)
    555.98
    >>> replace(PAPER_BEAM, hub_radius=0.0).hub_radius
    0.0
    """

    length: float
    area: float
    second_moment: float
    density: float
    youngs_modulus: float
    hub_radius: float = 0.0
    tip_mass: float = 0.0
    plane: Plane = "in"

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name == "plane":
                continue
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"{f.name} must be a real number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"{f.name} must be finite, got {value!r}")
            if f.name in _POSITIVE and not value > 0:
                raise ValueError(f"{f.name} must be > 0, got {value!r}")
            if f.name in _NON_NEGATIVE and not value >= 0:
                raise ValueError(f"{f.name} must be >= 0, got {value!r}")
            object.__setattr__(self, f.name, float(value))
        if self.plane not in PLANES:
            raise ValueError(f"plane must be one of {PLANES}, got {self.plane!r}")

    @property
    def bending_stiffness(self) -> float:
        """EI (N·m²)."""
        return self.youngs_modulus * self.second_moment

    @property
    def mass_per_length(self) -> float:
        """ρA (kg/m)."""
        return self.density * self.area

    @property
    def frequency_scale_rad2_s2(self) -> float:
        """EI/(ρA L⁴) (rad²/s²): natural eigenvalues are (βL)⁴ times this."""
        return self.bending_stiffness / (self.mass_per_length * self.length**4)

    def axial_force(self, x):
        """Centrifugal axial force per unit Ω², n(x) = ∫_x^L ρA (r0 + ξ) dξ + m_t (r0 + L) (kg·m).

        Parameters
        ----------
        x : array_like
            Distance from the root (m), 0 <= x <= L.
        """
        r0, length = self.hub_radius, self.length
        outboard = length - x
        distributed = self.mass_per_length * (r0 * outboard + 0.5 * outboard * (length + x))
        return distributed + self.tip_mass * (r0 + length)


PAPER_BEAM = Beam(
    length=10.0,
    area=7.3025e-5,
    second_moment=8.0265e-9,
    density=2.6538e3,
    youngs_modulus=6.9268e10,
    hub_radius=1.0,
    tip_mass=0.0,
    plane="in",
)
"""One beam of the paper's satellite (Bai, Huang & Liu, Table I)."""
