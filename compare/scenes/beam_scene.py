"""The structure a run models, as plain data both routes are built from (SI units).

A :class:`Scene` is route-neutral: :func:`fe_beam` turns it into a ``fem_beam.Beam`` and
:func:`amm_satellite` into an ``amm.Satellite``; the two routes share only these numbers.
Scene files are read by :mod:`compare.scenes.parse` (docs/guide/scenes.md).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import amm
    import fem_beam

__all__ = ["Scene", "SectionRows", "PAPER_SCENE", "SceneError", "load_scene", "fe_beam",
           "amm_satellite", "PLACEHOLDER_HUB_INERTIA"]

PLACEHOLDER_HUB_INERTIA = 1.0
"""Hub inertia (kg·m²) handed to the assumed-mode route when the scene gives none. It is only
ever used with the hub prescribed, where J_h does not enter the equations (a test checks the
frequencies do not change with it)."""


class SceneError(ValueError):
    """A scene file that cannot be used; the message names the file and the key."""


@dataclass(frozen=True)
class SectionRows:
    """Stations of a tabulated beam, root to tip, as read from ``[[beam.sections]]``."""

    x_m: tuple[float, ...]
    mass_per_length_kg_m: tuple[float, ...]
    bending_stiffness_n_m2: tuple[float, ...]
    axial_stiffness_n: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Scene:
    """The beam, its hub and its tip body.

    Uniform beams carry ``area``, ``second_moment``, ``density`` and ``youngs_modulus``; a
    beam given as ρA/EI(/EA) is stored with A = 1 m² (so ρ = ρA, I = EI/E, E = EA); without EA
    ``axial_known`` is False and no model with the axial field may be built. Tabulated beams
    carry ``sections`` and leave the four fields None.
    """

    length: float
    area: float | None
    second_moment: float | None
    density: float | None
    youngs_modulus: float | None
    hub_radius: float
    tip_mass: float = 0.0
    plane: str = "in"
    hub_inertia: float | None = None
    sections: SectionRows | None = None
    tip_rotary_inertia: float = 0.0
    tip_offset: float = 0.0
    axial_known: bool = True

    def beam_fields(self) -> dict:
        """The fields both route constructors take (the section table excluded)."""
        return {"length": self.length, "area": self.area, "second_moment": self.second_moment,
                "density": self.density, "youngs_modulus": self.youngs_modulus,
                "hub_radius": self.hub_radius, "tip_mass": self.tip_mass, "plane": self.plane,
                "tip_rotary_inertia": self.tip_rotary_inertia, "tip_offset": self.tip_offset}

    @property
    def mass_per_length(self) -> float:
        """ρA (kg/m); tabulated: the trapezoidal length average."""
        if self.sections is None:
            return self.density * self.area
        return _average(self.sections.x_m, self.sections.mass_per_length_kg_m)

    @property
    def bending_stiffness(self) -> float:
        """EI (N·m²); tabulated: the trapezoidal length average."""
        if self.sections is None:
            return self.youngs_modulus * self.second_moment
        return _average(self.sections.x_m, self.sections.bending_stiffness_n_m2)

    @property
    def beam_mass(self) -> float:
        """Mass of one beam (kg)."""
        return self.mass_per_length * self.length

    @property
    def slenderness(self) -> float | None:
        """L / r with r = √(I/A) the radius of gyration; None without an axial stiffness."""
        if not self.axial_known:
            return None
        if self.sections is None:
            return self.length / (self.second_moment / self.area) ** 0.5
        axial = self.sections.axial_stiffness_n
        return self.length / (self.bending_stiffness / _average(self.sections.x_m, axial)) ** 0.5

    def spin_parameter(self, omega_rad_s: float) -> float:
        """γ = Ω √(ρA L⁴ / EI), the dimensionless spin."""
        return abs(omega_rad_s) * (self.mass_per_length * self.length**4
                                   / self.bending_stiffness) ** 0.5


def _average(x: tuple[float, ...], values: tuple[float, ...]) -> float:
    total = sum((x[i + 1] - x[i]) * (values[i] + values[i + 1]) / 2 for i in range(len(x) - 1))
    return total / (x[-1] - x[0])


PAPER_SCENE = Scene(length=10.0, area=7.3025e-5, second_moment=8.0265e-9, density=2.6538e3,
                    youngs_modulus=6.9268e10, hub_radius=1.0, tip_mass=0.0, plane="in",
                    hub_inertia=500.0)
"""The paper's satellite (Bai, Huang & Liu, Table I)."""


def load_scene(path) -> Scene:
    """The structure of a scene file (its analyses and accuracy are ignored here).

    Raises
    ------
    SceneError
        On an unreadable file or any invalid key; see :func:`compare.scenes.parse.load_case`.
    """
    from compare.scenes.parse import load_case

    return load_case(path).scene


def amm_satellite(scene: Scene, plane: str | None = None, *,
                  hub: str = "free") -> amm.Satellite:
    """The assumed-mode satellite of a scene.

    With ``hub="free"`` (default, what the hub-free analyses and the old commands need) the
    scene must give ``[hub] inertia``; with ``hub="prescribed"`` a missing inertia is replaced
    by :data:`PLACEHOLDER_HUB_INERTIA`, which the prescribed-hub equations never use.
    """
    import amm

    if scene.hub_inertia is None and hub != "prescribed":
        raise SceneError("the scene has no [hub] inertia, which a free hub needs "
                         "(kg·m², > 0)")
    if plane is not None:
        scene = replace(scene, plane=plane)
    fields = scene.beam_fields()
    if scene.sections is not None:
        fields["sections"] = amm.SectionTable(**vars(scene.sections))
    inertia = scene.hub_inertia if scene.hub_inertia is not None else PLACEHOLDER_HUB_INERTIA
    return amm.Satellite(**fields, hub_inertia=inertia)


def fe_beam(scene: Scene, plane: str | None = None) -> fem_beam.Beam:
    """The finite-element structure of a scene, with an optional plane override."""
    import fem_beam

    if plane is not None:
        scene = replace(scene, plane=plane)
    fields = scene.beam_fields()
    if scene.sections is not None:
        fields["sections"] = fem_beam.SectionTable(**vars(scene.sections))
    return fem_beam.Beam(**fields)
