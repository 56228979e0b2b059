"""Free-hub spectra on the finite-element route: the FE beam pair with the hub row of the
linear plant (:mod:`compare.plant.fe_route`), simplified model.

``fem_beam`` clamps its beam to a hub whose rotation is given. Freeing the hub couples the
hub angle to the beam through the arm ``(r0 + x)``; the system and its reduction to the
elastic modes are the FE plant's (``compare.plant.fe_route.fe_system``,
``compare.plant.second_order.modal_state_space``, whose ω² are Rayleigh quotients with the
elastic energy in fem_beam's factored rows). The solve is dense, so meshes are limited to
:data:`DENSE_ELEMENT_LIMIT` elements. This is the second route for the free hub beside the
assumed modes, and the one that answers where they converge too slowly (a heavy tip mass at
high spin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["FreeHubSpectrum", "free_hub_spectrum", "DENSE_ELEMENT_LIMIT", "supports"]

DENSE_ELEMENT_LIMIT = 400
"""Largest mesh of the dense free-hub solve (its round-off grows like NE⁴, see
``compare.plant.plant``)."""


@dataclass(frozen=True)
class FreeHubSpectrum:
    """The lowest elastic modes of the free-hub FE system at one spin speed.

    Attributes
    ----------
    omega_rad_s : float
        Steady spin Ω (rad/s).
    model : str
        ``natural``, ``tlam`` or ``foam``.
    count, elements : int
        Modes and mesh size.
    eigenvalues_rad2_s2 : tuple of float
        ω² of the elastic modes, ascending (negative: divergence).
    """

    omega_rad_s: float
    model: str
    count: int
    elements: int
    eigenvalues_rad2_s2: tuple[float, ...]

    @property
    def stable(self) -> tuple[bool, ...]:
        """ω² > 0 for each mode (without gyroscopic terms an instability is a divergence)."""
        return tuple(v > 0.0 for v in self.eigenvalues_rad2_s2)

    @property
    def frequencies_hz(self) -> tuple[float | None, ...]:
        """√ω²/2π (Hz), None for a divergent mode."""
        return tuple(math.sqrt(v) / (2.0 * math.pi) if v > 0.0 else None
                     for v in self.eigenvalues_rad2_s2)

    @property
    def growth_rate_1_s(self) -> tuple[float | None, ...]:
        """√(−ω²) (1/s) of a divergent mode, None for a stable one."""
        return tuple(None if v > 0.0 else math.sqrt(-v) for v in self.eigenvalues_rad2_s2)


def supports(beam, hub_inertia_kg_m2: float | None) -> str | None:
    """Why the FE route cannot model this free hub (None: it can)."""
    if hub_inertia_kg_m2 is None:
        return "the scene gives no [hub] inertia"
    if not beam.is_uniform or beam.has_tip_body:
        return "the free-hub mesh takes uniform beams with a point tip mass only"
    return None


def free_hub_spectrum(beam, hub_inertia_kg_m2: float, omega_rad_s: float, model: str,
                      count: int, elements: int) -> FreeHubSpectrum:
    """The ``count`` lowest elastic modes of the free-hub FE system (simplified model).

    Parameters
    ----------
    beam : fem_beam.Beam
        One beam of the pair (uniform, point tip mass at most).
    hub_inertia_kg_m2 : float
        Rigid hub inertia J_h (kg·m²), > 0.
    omega_rad_s : float
        Steady spin Ω (rad/s).
    model : {"natural", "tlam", "foam"}
        Spin terms kept.
    count : int
        Elastic modes, at most the mesh's free bending DOFs.
    elements : int
        Mesh size NE, 1 … :data:`DENSE_ELEMENT_LIMIT`.

    Returns
    -------
    FreeHubSpectrum
    """
    import fem_beam
    from compare.plant.fe_route import fe_system
    from compare.plant.second_order import modal_state_space

    if not 1 <= elements <= DENSE_ELEMENT_LIMIT:
        raise ValueError(f"elements (--elements) must be in [1, {DENSE_ELEMENT_LIMIT}] for "
                         f"the dense free-hub solve, got {elements}")
    why = supports(beam, hub_inertia_kg_m2)
    if why is not None:
        raise ValueError(f"free hub on the mesh route: {why}")
    ops = fem_beam.assemble(beam, elements)
    if not 1 <= count <= ops.free_dofs.size:
        # the message of the prescribed hub's route, which names the option the user gave
        raise ValueError(f"count must be in [1, {ops.free_dofs.size}] on {elements} elements, "
                         f"got {count}")
    system = fe_system(ops, float(hub_inertia_kg_m2), omega_rad_s, model, ("hub_angle",))
    space = modal_state_space(system, int(count), np.zeros(int(count)))
    return FreeHubSpectrum(omega_rad_s=float(omega_rad_s), model=model, count=int(count),
                           elements=int(elements),
                           eigenvalues_rad2_s2=tuple(float(v)
                                                     for v in space.eigenvalues_rad2_s2))
