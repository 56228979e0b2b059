"""Vibration frequencies at constant spin: natural, TLAM and FOAM (docs/theory/model.md §5).

The linear system ``M ẍ + G ẋ + K x = 0`` of ``amm.linearization`` is solved for each mode's
``ω²`` (rad²/s²), the eigenvalue of ``(K − ω² M) φ = 0`` when ``G = 0``. The prescribed-hub
simplified case is the paper's Table II setting, ``(K2 + Ω²(D − M2)) φ = ω² M2 φ``.

With ``G ≠ 0`` (full in-plane model: Coriolis coupling ``2ΩR`` of axial and transverse
motion) the problem is solved in first-order form for the exponents ``s`` of ``x = φ e^{st}``,
and each pair ``±s`` is reported as one mode with ``ω² = −s²``: an oscillation ``s = ±iω``
gives ``ω² > 0``, a divergence ``s = ±σ`` gives ``ω² = −σ² < 0``. When ``K`` is positive
definite this is done as the Hermitian problem ``i C z = μ B z``,
``B = diag(K, M)``, ``C = [[0, K], [−K, −G]]``, whose eigenvalues ``μ = ±ω`` are real by
construction; otherwise by the general eigen-solver. A complex quadruple ``±a ± ib``
(flutter, possible only with indefinite ``K``) gives two modes with ``eigenvalues_rad2_s2 =
Re(−s²)``, not stable, growth rate ``a``.

A mode is stable when ``ω² > 0`` (and, in the gyroscopic case, ``s`` is imaginary); then its
frequency is ``√ω² / 2π`` Hz and its growth rate None. Otherwise its frequency is None, its
growth rate ``Re s`` (1/s, ``√(−ω²)`` for a real exponent), never NaN, and its
``instability`` says which kind (``docs/guide/instability.md``): ``"divergence"`` for a real
exponent (static buckling, no oscillation) or ``"flutter"`` for a complex one with positive
real part and nonzero imaginary part (a growing oscillation at ``|Im s| / 2π`` Hz, its
``flutter_frequency_hz``).

Each eigenvalue carries a round-off error bound, relative to ``max(|s|², 1e-6 λ₀)`` with
``λ₀`` the lowest first-mode eigenvalue at rest of the fields modelled (bending, and axial
in the full model), so that an ω² crossing zero at a critical speed is measured against the
beam's own scale, not against zero. The eigenvalues that are refined (the Rayleigh quotient,
or the Rayleigh functional of the gyroscopic problem, of the computed vector ``x``) are bounded
by what that refinement leaves: the rounding of its quadratic forms and of the stiffness
itself, ``n ε (|x|ᵀ(|K(0)| + |K(Ω) − K(0)|)|x| + |s| |x|ᵀ|G||x| + |s|² |x|ᵀ|M||x|) / |xᴴ M x|``
(the summands' magnitudes: they cancel near a critical speed), plus the functional's own
error, quadratic in the eigenvector's, ``‖r‖²_M⁻¹ / (|xᴴ M x| · gap)`` with the residual
``r = (s²M + sG + K) x`` and the distance to the nearest other ω². The flutter exponents,
which are not refined, keep the dense solver's first-order bound
``ε (‖K‖ + |s| ‖G‖ + |s|² ‖M‖) ‖x‖² / |xᴴ M x|``. (The norm bound applied to refined values
was ~1e8 times too pessimistic with many modes: 6.7e-2 against an agreement with the FE route
to 1e-13 at n = 200 on a slender beam, which it refused as meaningless.) A result whose bound
exceeds :data:`MEANINGLESS_ERROR` among the modes reported is refused
(:func:`refuse_meaningless`, ``ArithmeticError``); any non-finite eigenvalue always is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._arrays import frozen
from ._checks import check_choice, check_finite, check_flag, check_modes
from ._dense import generalized_eigh, is_positive_definite
from ._threads import bounded_threads
from .bases import Basis
from .linearization import (
    FREQUENCY_MODELS,
    HUB_CONDITIONS,
    FrequencyModel,
    HubCondition,
    LinearizedSystem,
    linearize,
)
from .matrices import ModalMatrices, modal_matrices
from .parameters import Satellite

__all__ = [
    "MEANINGLESS_ERROR",
    "refuse_meaningless",
    "FrequencyResult",
    "frequencies",
    "frequencies_by_mode_count",
    "frequencies_from_matrices",
    "tlam_critical_speed",
]

_IMAGINARY_TOLERANCE = 1e-8
"""Relative size of ``Re s`` below which a first-order exponent counts as purely imaginary."""

MEANINGLESS_ERROR = 1e-2
"""Relative error bound beyond which an eigenvalue is refused rather than reported."""

_ZERO_CROSSING = 1e-6
"""Fraction of the lowest field scale below which an ω² is measured absolutely."""


@dataclass(frozen=True, eq=False)
class FrequencyResult:
    """Elastic vibration modes at constant spin, lowest ``ω²`` first.

    The first seven fields are those of the finite-element route.

    Attributes
    ----------
    omega_rad_s : float
        Spin rate Ω (rad/s) the modes belong to; 0.0 for ``model="natural"``.
    model : str
        ``"natural"``, ``"tlam"`` or ``"foam"``.
    plane : str
        ``"in"`` or ``"out"`` of the plane of rotation.
    eigenvalues_rad2_s2 : numpy.ndarray
        ``ω²`` of each elastic mode (rad²/s²), ascending; negative for a divergence.
    frequencies_hz : tuple of float or None
        ``√ω² / 2π`` (Hz) for stable modes, None for unstable ones.
    stable : tuple of bool
        Whether each mode is a bounded oscillation.
    growth_rate_1_s : tuple of float or None
        Exponential growth rate (1/s) of unstable modes, None for stable ones.
    modes : int
        Number n of assumed modes per field.
    hub : str
        ``"prescribed"`` or ``"free"``.
    full : bool
        Full model (axial and transverse) or simplified (transverse only).
    rigid_body_modes : int
        Rigid-body rotation modes (ω = 0) of the free hub, not among the elastic modes.
    eigenvectors : numpy.ndarray
        Column j is mode j in the elastic coordinates: ``q2`` (simplified, shape (n, n)) or
        ``(q1, q2)`` (full, shape (2n, 2n), complex when the problem is gyroscopic).
    equilibrium_q1 : numpy.ndarray or None
        Static axial offset ``q1*`` (m) about which the full model was linearized.
    instability : tuple of str or None
        ``"divergence"`` or ``"flutter"`` for unstable modes, None for stable ones.
    flutter_frequency_hz : tuple of float or None
        Oscillation frequency ``|Im s| / 2π`` (Hz) of a flutter mode, None otherwise.
    error_bound_rel : tuple of float
        First-order bound on the relative error of each ``ω²`` from the conditioning of the
        eigenproblem (round-off only; the truncation to n modes is not included).
    """

    omega_rad_s: float
    model: str
    plane: str
    eigenvalues_rad2_s2: np.ndarray
    frequencies_hz: tuple[float | None, ...]
    stable: tuple[bool, ...]
    growth_rate_1_s: tuple[float | None, ...]
    modes: int
    hub: str
    full: bool
    rigid_body_modes: int
    eigenvectors: np.ndarray
    equilibrium_q1: np.ndarray | None
    instability: tuple[str | None, ...] = ()
    flutter_frequency_hz: tuple[float | None, ...] = ()
    error_bound_rel: tuple[float, ...] = ()

    @property
    def elastic_modes(self) -> int:
        """Number of elastic modes reported (n simplified, 2n full)."""
        return len(self.eigenvalues_rad2_s2)

    @property
    def circular_frequencies_rad_s(self) -> tuple[float | None, ...]:
        """``√ω²`` (rad/s) for stable modes, None for unstable ones."""
        return tuple(None if f is None else 2.0 * math.pi * f for f in self.frequencies_hz)


def frequencies(
    satellite: Satellite,
    omega_rad_s: float,
    model: FrequencyModel,
    modes: int = 5,
    hub: HubCondition = "prescribed",
    full: bool = False,
    *,
    basis: Basis | None = None,
    axial_basis: Basis | None = None,
) -> FrequencyResult:
    """Elastic vibration frequencies at constant spin.

    Parameters
    ----------
    satellite : Satellite
        Physical parameters; ``satellite.plane`` selects in- or out-of-plane bending.
    model : {"natural", "tlam", "foam"}
        ``natural``: non-rotating (``omega_rad_s`` is checked but not used);
        ``tlam``: no foreshortening; ``foam``: with the centrifugal stiffening ``Ω² D``.
    omega_rad_s : float
        Spin rate Ω (rad/s), finite.
    modes : int, optional
        Number n of assumed modes per field, >= 1 (the paper uses 5).
    hub : {"prescribed", "free"}, optional
        Hub rotation prescribed (default, the paper's Table II) or free (τ = 0).
    full : bool, optional
        Full model with the axial modes and their gyroscopic coupling, or simplified.
    basis, axial_basis : amm.bases.Basis, optional
        Admissible shapes for the transverse and axial fields (default cantilever and rod
        modes); ``modes`` of them are used.

    Returns
    -------
    FrequencyResult

    Examples
    --------
    >>> from amm.parameters import PAPER_SATELLITE
    >>> result = frequencies(PAPER_SATELLITE, 2.5, "tlam", modes=5)
    >>> result.stable[:2], result.frequencies_hz[0], round(result.growth_rate_1_s[0], 4)
    ((False, True), None, 1.6442)
    """
    _check_options(model, omega_rad_s, hub, full)
    matrices = modal_matrices(satellite, check_modes(modes), axial=full, basis=basis,
                              axial_basis=axial_basis)
    return frequencies_from_matrices(matrices, omega_rad_s, model, hub=hub, full=full)


@bounded_threads
def frequencies_from_matrices(
    matrices: ModalMatrices,
    omega_rad_s: float,
    model: FrequencyModel,
    *,
    hub: HubCondition = "prescribed",
    full: bool = False,
) -> FrequencyResult:
    """As ``frequencies``, from already assembled matrices (a Campbell sweep assembles once).

    Parameters
    ----------
    matrices : ModalMatrices
        From ``modal_matrices`` (with ``axial=True`` when ``full``).
    model, omega_rad_s, hub, full
        As in ``frequencies``.

    Returns
    -------
    FrequencyResult
    """
    _check_options(model, omega_rad_s, hub, full)
    system = linearize(matrices, omega_rad_s, model, hub=hub, full=full)
    if system.is_gyroscopic:
        exponents, vectors = _gyroscopic_modes(system)
        omega2 = -(exponents**2)
        growth = exponents.real
        stable = np.abs(growth) <= _IMAGINARY_TOLERANCE * np.abs(exponents)
        stable &= omega2.real > 0.0
        eigenvalues = np.where(stable, exponents.imag**2, omega2.real)
        oscillating = np.abs(exponents.imag) > _IMAGINARY_TOLERANCE * np.abs(exponents)
        flutter = ~stable & oscillating
    else:
        eigenvalues, vectors = _symmetric_modes(system)
        exponents = np.sqrt(-eigenvalues + 0j)
        stable = eigenvalues > 0.0
        growth = np.sqrt(np.maximum(-eigenvalues, 0.0))
        flutter = np.zeros(len(eigenvalues), dtype=bool)
    # the stiffness is a sum, K(Ω) = K(0) + Ω²(…): its entries carry the rounding of the
    # summands, which cancel near a critical speed, so the bound takes their magnitudes
    rest = linearize(matrices, 0.0, model, hub=hub, full=full).stiffness
    magnitude = np.abs(rest) + np.abs(system.stiffness - rest)
    # the flutter exponents are the only ones the Rayleigh functional does not refine
    bounds = _error_bounds(system, exponents, vectors, _lowest_field_scale(matrices, full),
                           refined=~flutter, stiffness_magnitude=magnitude)
    _refuse_meaningless(eigenvalues, bounds)
    return FrequencyResult(
        omega_rad_s=system.omega_rad_s,
        model=model,
        plane=matrices.satellite.plane,
        eigenvalues_rad2_s2=frozen(eigenvalues),
        frequencies_hz=tuple(
            math.sqrt(float(w2)) / (2.0 * math.pi) if ok else None
            for w2, ok in zip(eigenvalues, stable, strict=True)
        ),
        stable=tuple(bool(ok) for ok in stable),
        growth_rate_1_s=tuple(
            None if ok else float(abs(rate)) for ok, rate in zip(stable, growth, strict=True)
        ),
        modes=matrices.modes,
        hub=hub,
        full=full,
        rigid_body_modes=system.rigid_body_modes,
        eigenvectors=frozen(vectors, dtype=vectors.dtype),
        equilibrium_q1=system.equilibrium_q1,
        instability=tuple(
            None if ok else ("flutter" if fl else "divergence")
            for ok, fl in zip(stable, flutter, strict=True)
        ),
        flutter_frequency_hz=tuple(
            float(abs(s.imag)) / (2.0 * math.pi) if fl else None
            for s, fl in zip(exponents, flutter, strict=True)
        ),
        error_bound_rel=tuple(float(b) for b in bounds),
    )


def _lowest_field_scale(matrices: ModalMatrices, full: bool) -> float:
    """The lowest first-mode eigenvalue at rest of the fields in the model (rad²/s²)."""
    scales = [matrices.K2[0, 0] / matrices.M2[0, 0]]
    if full and getattr(matrices, "K1", None) is not None:
        scales.append(matrices.K1[0, 0] / matrices.M1[0, 0])
    return float(min(abs(v) for v in scales))


def _error_bounds(system: LinearizedSystem, exponents: np.ndarray, vectors: np.ndarray,
                  field_scale: float, refined: np.ndarray | None = None,
                  stiffness_magnitude: np.ndarray | None = None) -> np.ndarray:
    """Relative round-off error bound of each ``ω² = −s²`` (module doc); ``field_scale`` is
    the lowest first-mode eigenvalue at rest of the fields (rad²/s²), ``refined`` marks the
    eigenvalues replaced by their Rayleigh quotient or functional (default: all), and
    ``stiffness_magnitude`` bounds the entries' summands, |K(0)| + |K(Ω) − K(0)| (default
    |K|)."""
    eps = np.finfo(float).eps
    mass, gyro, stiffness = system.mass, system.gyroscopic, system.stiffness
    refined = np.ones(len(exponents), bool) if refined is None else np.asarray(refined)
    size = np.abs(exponents)

    def forms(matrix: np.ndarray, columns: np.ndarray) -> np.ndarray:
        return np.sum(columns.conj() * (matrix @ columns), axis=0).real

    xmx = np.abs(forms(mass, vectors))
    with np.errstate(all="ignore"):
        # what the refinement leaves: its quadratic forms' rounding (componentwise, n ε)...
        ax = np.abs(vectors)
        magnitude = np.abs(stiffness) if stiffness_magnitude is None else stiffness_magnitude
        rounding = len(mass) * eps * (forms(magnitude, ax) + size * forms(np.abs(gyro), ax)
                                      + size**2 * forms(np.abs(mass), ax)) / xmx
        # ... and its own error, quadratic in the eigenvector's (Temple-Kato): ‖r‖²_M⁻¹ / gap
        residual = (stiffness @ vectors + (gyro @ vectors) * exponents
                    + (mass @ vectors) * exponents**2)
        try:
            factor = np.linalg.cholesky(mass)
            squared = np.sum(np.abs(np.linalg.solve(factor, residual)) ** 2, axis=0)
        except np.linalg.LinAlgError:  # a mass not positive definite in floating point
            squared = np.full(size.shape, np.inf)  # then the solver's bound answers
        omega2 = -(exponents**2)
        order = np.argsort(omega2.real, kind="stable")
        ranked = omega2[order]
        gaps = np.full(ranked.size, np.inf)
        if ranked.size > 1:
            steps = np.abs(np.diff(ranked))
            gaps[:-1], gaps[1:] = steps, np.minimum(gaps[1:], steps)
        else:
            gaps[:] = np.abs(ranked)
        gap = np.empty_like(gaps)
        gap[order] = gaps
        # a double ω² (gap 0) leaves the quadratic term undefined: the solver's bound answers
        quadratic = np.where(gap > 0.0, squared / (xmx * gap), np.inf)
        absolute = rounding + quadratic
        # what the dense solver guarantees bounds the unrefined (flutter) exponents, and caps
        # a refined one whose quadratic term is large (a near-double ω², whose gap is ~0)
        if np.any(~refined | (quadratic > rounding)):
            x2 = np.sum(np.abs(vectors) ** 2, axis=0)
            solver = eps * (np.linalg.norm(stiffness, 2) + size * np.linalg.norm(gyro, 2)
                            + size**2 * np.linalg.norm(mass, 2)) * x2 / xmx
            absolute = np.where(refined, np.minimum(absolute, solver), solver)
        floor = _ZERO_CROSSING * field_scale
        return absolute / np.maximum(size**2, floor)


def _refuse_meaningless(eigenvalues: np.ndarray, bounds: np.ndarray) -> None:
    """Refuse non-finite results here; bounds are judged on the modes a caller reports
    (:func:`refuse_meaningless`), since the highest of n modes are always the least sure."""
    if not np.all(np.isfinite(eigenvalues)) or not np.all(np.isfinite(bounds)):
        raise ArithmeticError("an eigenvalue is not finite: the satellite's scales are beyond "
                              "floating-point range")


def refuse_meaningless(result: FrequencyResult, count: int) -> None:
    """Raise ArithmeticError if one of the ``count`` lowest modes has a round-off bound above
    :data:`MEANINGLESS_ERROR` (its ω² would be meaningless)."""
    bounds = np.asarray(result.error_bound_rel[:count])
    if bounds.size == 0:
        return
    worst = int(np.argmax(bounds))
    if bounds[worst] > MEANINGLESS_ERROR:
        raise ArithmeticError(
            f"mode {worst + 1}'s omega^2 = {result.eigenvalues_rad2_s2[worst]:.3g} rad^2/s^2 "
            f"has a relative error bound of {bounds[worst]:.2g} from the conditioning of the "
            "eigenproblem: the result would be meaningless")


def frequencies_by_mode_count(
    satellite: Satellite,
    omega_rad_s: float,
    model: FrequencyModel,
    max_modes: int,
    hub: HubCondition = "prescribed",
    full: bool = False,
    *,
    basis: Basis | None = None,
    axial_basis: Basis | None = None,
) -> tuple[FrequencyResult, ...]:
    """Results for n = 1 … ``max_modes`` from one assembly (leading sub-blocks).

    Parameters
    ----------
    satellite, model, omega_rad_s, hub, full
        As in ``frequencies``.
    max_modes : int
        Largest number of assumed modes N, >= 1.
    basis, axial_basis : amm.bases.Basis, optional
        As in ``frequencies``; entry n uses their leading n shapes.

    Returns
    -------
    tuple of FrequencyResult
        Entry ``n − 1`` is the result with n modes.
    """
    _check_options(model, omega_rad_s, hub, full)
    matrices = modal_matrices(satellite, check_modes(max_modes, "max_modes"), axial=full,
                              basis=basis, axial_basis=axial_basis)
    return tuple(
        frequencies_from_matrices(matrices.truncated(n), omega_rad_s, model, hub=hub, full=full)
        for n in range(1, matrices.modes + 1)
    )


@bounded_threads
def tlam_critical_speed(satellite: Satellite, modes: int = 5) -> float | None:
    """Spin rate (rad/s) at which the TLAM stiffness ``K2 − Ω² M2`` stops being positive.

    Found by bracketing and Brent's method on the lowest eigenvalue ``ω₁²(Ω)`` of the
    prescribed-hub simplified TLAM problem, to a relative tolerance of 1e-13 in Ω. Neither
    the free hub nor the full model changes it: the hub coupling and the gyroscopic terms do
    not enter the stiffness. The analytic value is the first natural circular frequency.

    Parameters
    ----------
    satellite : Satellite
        Physical parameters.
    modes : int, optional
        Number n of assumed modes, >= 1.

    Returns
    -------
    float or None
        None out of plane, where the TLAM has no spin softening and no critical speed.

    Examples
    --------
    >>> from amm.parameters import PAPER_SATELLITE
    >>> round(tlam_critical_speed(PAPER_SATELLITE), 4)
    1.8833
    """
    matrices = modal_matrices(satellite, check_modes(modes), axial=False)
    if satellite.plane == "out":
        return None

    def lowest(omega: float) -> float:
        stiffness = matrices.K2 - omega**2 * matrices.M2_spin
        return float(generalized_eigh(stiffness, matrices.M2)[0][0])

    upper = 1.0
    while lowest(upper) > 0.0:
        upper *= 2.0
    import scipy.optimize  # here only: the frequencies path needs no scipy at all

    return float(scipy.optimize.brentq(lowest, 0.0, upper, xtol=1e-300, rtol=1e-13))


def _check_options(model: object, omega_rad_s: object, hub: object, full: object) -> None:
    check_choice(model, "model", FREQUENCY_MODELS)
    check_finite(omega_rad_s, "omega_rad_s")
    check_choice(hub, "hub", HUB_CONDITIONS)
    check_flag(full, "full")


def _symmetric_modes(system: LinearizedSystem) -> tuple[np.ndarray, np.ndarray]:
    """``ω²`` (ascending) and mass-normalised mode shapes of ``(K − ω² M) φ = 0``.

    The dense solver's eigenvalues carry an absolute error of order ``ε ‖K‖``; with ``n``
    modes ``‖K‖`` grows like ``β_n⁴`` and the lowest ``ω²`` would lose up to ten digits at
    n = 60. Each eigenvalue is therefore replaced by the Rayleigh quotient of its computed
    eigenvector, whose error is quadratic in the eigenvector error (full relative accuracy).
    """
    stiffness, mass = system.stiffness, system.mass
    _, vectors = generalized_eigh(stiffness, mass)
    quotients = _quadratic_form(vectors, stiffness) / _quadratic_form(vectors, mass)
    order = np.argsort(quotients, kind="stable")
    return quotients[order], vectors[:, order]


def _quadratic_form(vectors: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``xᴴ A x`` for each column ``x`` of ``vectors``."""
    return np.einsum("ik,ij,jk->k", vectors.conj(), matrix, vectors)


def _polished_exponents(
    system: LinearizedSystem, exponents: np.ndarray, vectors: np.ndarray
) -> np.ndarray:
    """Rayleigh-functional refinement of gyroscopic exponents.

    For each computed pair ``(s, x)`` with ``s`` imaginary (oscillation) or real
    (divergence) the root closest to ``s`` of ``(xᴴMx) s² + (xᴴGx) s + xᴴKx = 0`` is taken:
    this functional is stationary at the eigenvectors of the self-adjoint gyroscopic problem,
    so, as for the symmetric Rayleigh quotient, its error is quadratic in the eigenvector
    error. Complex exponents (flutter) are left as computed: there the one-sided functional
    is not stationary.
    """
    m = _quadratic_form(vectors, system.mass).real
    g = _quadratic_form(vectors, system.gyroscopic)
    k = _quadratic_form(vectors, system.stiffness).real
    root = np.sqrt(g**2 - 4.0 * m * k + 0j)
    candidates = np.stack([(-g + root) / (2.0 * m), (-g - root) / (2.0 * m)])
    closest = np.argmin(np.abs(candidates - exponents), axis=0)
    polished = candidates[closest, np.arange(len(exponents))]
    imaginary = np.abs(exponents.real) <= _IMAGINARY_TOLERANCE * np.abs(exponents)
    real = exponents.imag == 0.0
    polished = np.where(imaginary, 1j * polished.imag, polished)
    polished = np.where(real, polished.real + 0j, polished)
    return np.where(imaginary | real, polished, exponents)


def _gyroscopic_modes(system: LinearizedSystem) -> tuple[np.ndarray, np.ndarray]:
    """One exponent ``s`` per pair ``±s`` and the ``x`` part of its eigenvector."""
    mass, gyro, stiffness = system.mass, system.gyroscopic, system.stiffness
    size = len(mass)
    zeros = np.zeros_like(mass)
    if is_positive_definite(stiffness):
        b = np.block([[stiffness, zeros], [zeros, mass]])
        c = np.block([[zeros, stiffness], [-stiffness, -gyro]])
        mu, z = generalized_eigh(1j * c, b)
        keep = np.argsort(mu)[size:]  # μ = ±ω: keep the positive half
        # s = −iμ pairs with z; its conjugate s = +iμ pairs with z̄ (real problem)
        vectors = z[:size, keep].conj()
        exponents = _polished_exponents(system, 1j * mu[keep], vectors)
        order = np.argsort(exponents.imag, kind="stable")
        return exponents[order], vectors[:, order]
    inverse_mass = np.linalg.inv(mass)
    a = np.block([[zeros, np.eye(size)], [-inverse_mass @ stiffness, -inverse_mass @ gyro]])
    s, z = np.linalg.eig(a)
    oscillating = np.flatnonzero(s.imag > 0.0)
    real = np.flatnonzero(s.imag == 0.0)
    real = real[np.argsort(s[real].real)][len(real) // 2 :]  # ±σ: keep σ >= 0
    keep = np.concatenate([oscillating, real])
    exponents = _polished_exponents(system, s[keep], z[:size, keep])
    order = np.lexsort((exponents.imag, (-(exponents**2)).real))
    return exponents[order], z[:size, keep[order]]
