"""Modal matrices of the assumed-mode model (docs/theory/model.md §3), by Gauss–Legendre
quadrature.

All beam integrals carry the factor 2 for the two beams. The coefficients ρA(x), EI(x),
EA(x) of a tabulated beam are evaluated at the quadrature nodes, whose panels end at the
stations (and at the breakpoints of the basis), so each integrand is smooth inside every
panel. The shapes come from any :class:`amm.bases.Basis` (default: cantilever and rod modes).

A tip body of mass ``m_t`` with centre of mass at offset ``e`` beyond the free end and rotary
inertia ``J_t`` about it moves with ``y_c = w2(L) + e w2'(L)`` and turns with ``w2'(L)``; with
``φ_c = φ2(L) + e φ2'(L)`` and ``R_t = r0 + L + e`` it adds (docs/theory/sections-and-tip-
bodies.md §2)

    J_b += 2 (m_t R_t² + J_t),   V2 += 2 (m_t R_t φ_c + J_t φ2'(L)),
    M2 += 2 (m_t φ_c φ_cᵀ + J_t φ2'(L) φ2'(L)ᵀ),   M2_spin = M2 − 2 J_t φ2'(L) φ2'(L)ᵀ,
    D += 2 m_t R_t e φ2'(L) φ2'(L)ᵀ,   n(x) += m_t R_t,
    V1 += 2 m_t R_t φ1(L),   M1 += 2 m_t φ1(L) φ1(L)ᵀ,   R += 2 m_t φ1(L) φ_cᵀ.

``M2_spin`` is the mass in the spin terms (the θ̇² bracket and the in-plane softening): the
rotary inertia has none. ``D`` is computed from the geometric-stiffness identity

    D = 2 ∫ n(x) φ2' φ2'ᵀ dx + 2 m_t R_t e φ2'(L) φ2'(L)ᵀ,   n(x) = ∫ₓᴸ ρA (r0 + ξ) dξ + m_t R_t,

and, as an independent check, from its definition ``D = 2 ∫ ρA (r0 + x) S(x) dx + 2 m_t R_t
(S(L) + e φ2'(L) φ2'(L)ᵀ)`` with ``S(x) = ∫_0^x φ2' φ2'ᵀ dξ`` (``d_matrix_by_definition``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ._arrays import frozen, symmetric
from ._checks import check_modes
from ._shapes import admissible_basis, split_rule
from ._threads import bounded_threads
from .bases import Basis, CantileverBasis, RodBasis
from .foreshortening import d_matrix_by_definition, shape_integral  # re-exported
from .parameters import Satellite
from .quadrature import GaussLegendreRule

__all__ = [
    "ModalMatrices",
    "axial_force",
    "d_matrix_by_definition",
    "modal_matrices",
    "shape_integral",
]



@dataclass(frozen=True, eq=False)
class ModalMatrices:
    """Modal matrices for n transverse (and optionally n axial) assumed modes.

    Symbols follow docs/theory/model.md §3; coordinates ``q1`` (axial) and ``q2`` (transverse)
    are the amplitudes (m) of dimensionless admissible functions. The arrays are read-only.

    Attributes
    ----------
    satellite : Satellite
        The parameters the matrices were assembled for.
    modes : int
        Number n of assumed modes per field.
    rule : GaussLegendreRule
        The quadrature rule used.
    beam_inertia : float
        ``J_b = 2∫ρA (r0 + x)² dx`` (+ tip masses) (kg·m²).
    V2, M2, K2, D : numpy.ndarray
        ``V2`` (kg·m, shape (n,)), ``M2`` (kg), ``K2`` (N/m), ``D`` (kg), shapes (n, n).
    M2_spin : numpy.ndarray
        ``M2`` without the tip body's rotary inertia (kg): the mass of the spin terms.
    basis : Basis
        The transverse shapes.
    V1, M1, K1, R : numpy.ndarray or None
        Axial counterparts and the axial–transverse coupling ``R = 2∫ρA φ1 φ2ᵀ dx`` (kg);
        ``None`` when assembled with ``axial=False``.
    axial_basis : Basis or None
        The axial shapes.
    """

    satellite: Satellite
    modes: int
    rule: GaussLegendreRule
    beam_inertia: float
    V2: np.ndarray
    M2: np.ndarray
    K2: np.ndarray
    D: np.ndarray
    M2_spin: np.ndarray
    basis: Basis
    axial_basis: Basis | None = None
    V1: np.ndarray | None = None
    M1: np.ndarray | None = None
    K1: np.ndarray | None = None
    R: np.ndarray | None = None

    @property
    def has_axial(self) -> bool:
        """Whether the axial matrices ``V1, M1, K1, R`` are present."""
        return self.M1 is not None

    @property
    def rigid_inertia(self) -> float:
        """Undeformed moment of inertia ``J_h + J_b`` about the spin axis (kg·m²)."""
        return self.satellite.hub_inertia + self.beam_inertia

    def truncated(self, modes: int) -> ModalMatrices:
        """The leading ``modes × modes`` sub-blocks: the model with fewer assumed modes.

        The matrices of shape k do not depend on the others, so these are the matrices of
        the leading ``modes`` shapes, integrated with the (finer) rule of the larger set.

        Parameters
        ----------
        modes : int
            Number of modes to keep, ``1 <= modes <= self.modes``.

        Returns
        -------
        ModalMatrices
        """
        modes = check_modes(modes)
        if modes > self.modes:
            raise ValueError(f"modes must be between 1 and {self.modes}, got {modes}")
        vector = slice(0, modes)
        block = (slice(0, modes), slice(0, modes))

        def cut(array: np.ndarray | None, index: object) -> np.ndarray | None:
            return None if array is None else frozen(array[index])

        return replace(
            self,
            modes=modes,
            V2=cut(self.V2, vector),
            M2=cut(self.M2, block),
            K2=cut(self.K2, block),
            D=cut(self.D, block),
            M2_spin=cut(self.M2_spin, block),
            basis=self.basis.truncated(modes),
            axial_basis=None if self.axial_basis is None else self.axial_basis.truncated(modes),
            V1=cut(self.V1, vector),
            M1=cut(self.M1, block),
            K1=cut(self.K1, block),
            R=cut(self.R, block),
        )


@bounded_threads
def modal_matrices(
    satellite: Satellite,
    modes: int,
    *,
    axial: bool = True,
    rule: GaussLegendreRule | None = None,
    basis: Basis | None = None,
    axial_basis: Basis | None = None,
) -> ModalMatrices:
    """Assemble the modal matrices of docs/theory/model.md §3 (factor 2 for the two beams
    included).

    Parameters
    ----------
    satellite : Satellite
        Physical parameters (uniform or tabulated beam, tip body).
    modes : int
        Number n of assumed shapes per field, >= 1 (at most the size of a given basis).
    axial : bool, optional
        Also assemble the axial matrices ``V1, M1, K1, R`` (needed by the full model only).
    rule : GaussLegendreRule, optional
        Quadrature rule; default ``default_rule(modes)`` (n panels × 16 points). Its panels
        are always split at the stations and at the bases' breakpoints.
    basis : Basis, optional
        Transverse shapes (admissible: ``w(0) = w'(0) = 0``); default the cantilever modes.
    axial_basis : Basis, optional
        Axial shapes (``w(0) = 0``); default the rod modes.

    Returns
    -------
    ModalMatrices

    Examples
    --------
    >>> from amm.parameters import PAPER_SATELLITE
    >>> m = modal_matrices(PAPER_SATELLITE, 2, axial=False)
    >>> bool(abs(m.M2[0, 0] - 2 * PAPER_SATELLITE.mass_per_length * 10.0) < 1e-12)
    True
    """
    modes = check_modes(modes)
    sat = satellite
    length, r0 = sat.length, sat.hub_radius
    basis = admissible_basis(basis, CantileverBasis(length, modes), modes, "basis", sat,
                             slope=True)
    if axial:
        axial_basis = admissible_basis(axial_basis, RodBasis(length, modes), modes,
                                       "axial_basis", sat, slope=False)
    rule = split_rule(sat, modes, rule, basis, axial_basis if axial else None)
    x, w = rule.nodes_weights(length)
    tip_x = np.array([length])
    arm = r0 + x
    # a uniform beam keeps its coefficients outside the sums (today's round-off, bit for bit)
    rho_a = sat.mass_per_length if sat.is_uniform else sat.mass_per_length_at(x)
    bending = sat.bending_stiffness if sat.is_uniform else sat.bending_stiffness_at(x)
    m_t, e, j_t = sat.tip_mass, sat.tip_offset, sat.tip_rotary_inertia
    tip_arm = r0 + length + e

    phi2 = basis.evaluate(x, 0)
    dphi2 = basis.evaluate(x, 1)
    ddphi2 = basis.evaluate(x, 2)
    slope_tip = basis.evaluate(tip_x, 1)[0]
    centre = basis.evaluate(tip_x, 0)[0] + e * slope_tip  # φ_c: the body's centre of mass
    rotary = j_t * np.outer(slope_tip, slope_tip)

    rotational = rho_a * (w @ arm**2) if sat.is_uniform else w @ (rho_a * arm**2)
    beam_inertia = 2.0 * (rotational + m_t * tip_arm**2 + j_t)
    V2 = 2.0 * (_weighted(phi2, w * arm, rho_a) + m_t * tip_arm * centre + j_t * slope_tip)
    M2_spin = 2.0 * (_weighted_gram(phi2, phi2, w, rho_a) + m_t * np.outer(centre, centre))
    M2 = M2_spin + 2.0 * rotary
    K2 = 2.0 * _weighted_gram(ddphi2, ddphi2, w, bending)
    D = 2.0 * (_gram(dphi2, dphi2, w * axial_force(sat, x, rule=rule))
               + m_t * tip_arm * e * np.outer(slope_tip, slope_tip))

    axial_matrices: dict[str, np.ndarray] = {}
    if axial:
        phi1 = axial_basis.evaluate(x, 0)
        dphi1 = axial_basis.evaluate(x, 1)
        phi1_tip = axial_basis.evaluate(tip_x, 0)[0]
        stretch = sat.axial_stiffness if sat.is_uniform else sat.axial_stiffness_at(x)
        axial_matrices = {
            "V1": 2.0 * (_weighted(phi1, w * arm, rho_a) + m_t * tip_arm * phi1_tip),
            "M1": 2.0 * (_weighted_gram(phi1, phi1, w, rho_a)
                         + m_t * np.outer(phi1_tip, phi1_tip)),
            "K1": 2.0 * _weighted_gram(dphi1, dphi1, w, stretch),
            "R": 2.0 * (_weighted_gram(phi1, phi2, w, rho_a) + m_t * np.outer(phi1_tip, centre)),
        }
    _check_independent(M2, "basis")
    if axial:
        _check_independent(axial_matrices["M1"], "axial_basis")
    return ModalMatrices(
        satellite=sat,
        modes=modes,
        rule=rule,
        beam_inertia=float(beam_inertia),
        V2=frozen(V2),
        M2=frozen(symmetric(M2)),
        K2=frozen(symmetric(K2)),
        D=frozen(symmetric(D)),
        M2_spin=frozen(symmetric(M2_spin)),
        basis=basis,
        axial_basis=axial_basis if axial else None,
        **{
            name: frozen(symmetric(a) if a.ndim == 2 and name != "R" else a)
            for name, a in axial_matrices.items()
        },
    )


def _check_independent(mass: np.ndarray, name: str) -> None:
    try:
        np.linalg.cholesky(symmetric(mass))
    except np.linalg.LinAlgError:
        raise ValueError(f"{name} shapes are linearly dependent (their mass matrix is not "
                         "positive definite)") from None


def axial_force(satellite: Satellite, x_m: np.ndarray, *,
                rule: GaussLegendreRule | None = None) -> np.ndarray:
    """Centrifugal axial force per unit spin rate squared, ``n(x)`` (N·s² = kg·m).

    ``n(x) = ∫ₓᴸ ρA (r0 + ξ) dξ + m_t (r0 + L + e)``; the axial force at spin ``Ω`` is
    ``Ω² n(x)``. Uniform beam: ``ρA [r0 (L − x) + (L² − x²)/2]`` in closed form; tabulated:
    by the composite Gauss–Legendre rule split at the stations (exact: the integrand is
    quadratic between stations).

    Parameters
    ----------
    satellite : Satellite
        Physical parameters.
    x_m : array_like
        Distances from the root (m).
    rule : GaussLegendreRule, optional
        Rule for a tabulated beam; default one panel per station interval.

    Returns
    -------
    numpy.ndarray
        Same shape as ``x_m``.
    """
    sat = satellite
    x = np.asarray(x_m, dtype=float)
    length = sat.length
    tip = sat.tip_mass * (sat.hub_radius + length + sat.tip_offset)
    if sat.sections is None:
        rho_a = sat.mass_per_length
        return rho_a * (sat.hub_radius * (length - x) + 0.5 * (length**2 - x**2)) + tip
    rule = GaussLegendreRule(1, 4) if rule is None else rule
    rule = rule.with_breaks(sat.sections.x_m[1:-1])

    def density(xi: np.ndarray) -> np.ndarray:
        return sat.mass_per_length_at(xi) * (sat.hub_radius + xi)

    return rule.outboard_integral(density, length, x) + tip


def _weighted(values: np.ndarray, weights: np.ndarray, coefficient) -> np.ndarray:
    """``∫ c(x) f(x) dx``: a scalar coefficient (uniform beam) multiplies the sum."""
    return (coefficient * weights) @ values


def _weighted_gram(left: np.ndarray, right: np.ndarray, weights: np.ndarray,
                   coefficient) -> np.ndarray:
    """``∫ c(x) f g ᵀ dx``: a scalar coefficient (uniform beam) multiplies the sum."""
    if np.ndim(coefficient) == 0:
        return coefficient * _gram(left, right, weights)
    return _gram(left, right, weights * coefficient)


def _gram(left: np.ndarray, right: np.ndarray, weights: np.ndarray) -> np.ndarray:
    return (left * weights[:, np.newaxis]).T @ right

