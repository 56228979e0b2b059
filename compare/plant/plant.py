"""The linear plant for controller design: ``ẋ = A x + B u``, ``y = C x + D u``.

The hub–beam satellite is linearized about steady spin Ω0 with the hub free; the input is the
hub torque (N·m), the outputs are named with units. Either route builds it (AMM with n
assumed modes, simplified or full; FE reduced to its lowest free-hub modes), always through
:mod:`compare.plant.second_order`, so the state is modal: ``x = (p_0 … p_m, ṗ_0 … ṗ_m)``,
``p_0`` the rigid-body mode. See ``docs/guide/linearize.md``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from compare.plant.estimates import (
    FE_ROUNDOFF_FACTOR,
    TAIL_RATIO_CAP,
    gain_note,
    gain_tail_errors,
    relative_errors,
    tail_errors,
)
from compare.plant.estimates import worst as _worst

__all__ = ["Plant", "OUTPUTS", "DEFAULT_OUTPUTS", "linearize_amm",
           "relative_errors", "tail_errors", "richer_assumed_modes", "FE_ROUNDOFF_FACTOR",
           "check_outputs", "check_damping"]

OUTPUTS: dict[str, str] = {
    "hub_angle": "rad",
    "hub_rate": "rad/s",
    "tip_deflection": "m",
    "tip_axial": "m",
    "root_moment": "N*m",
}
"""Every output a plant can have, with its unit (perturbations about the steady spin)."""

DEFAULT_OUTPUTS = ("hub_angle", "hub_rate", "tip_deflection")

_STABILITY_TOLERANCE = 1e-9
"""Re s above this fraction of the largest |s| counts as growth (round-off is ~1e-16 |s|)."""


@dataclass(frozen=True, eq=False)
class Plant:
    """A linear time-invariant plant of the spinning satellite (module docstring).

    Attributes
    ----------
    A, B, C, D : ndarray
        State-space matrices, shapes (2(m+1), 2(m+1)), (2(m+1), 1), (outputs, 2(m+1)),
        (outputs, 1); read-only.
    input_names, input_units : tuple of str
        ``("hub_torque",)``, ``("N*m",)``.
    output_names, output_units : tuple of str
        Outputs in row order of ``C``.
    state_names, state_units : tuple of str
        ``rigid``, ``mode_1`` … then their rates; modal amplitudes are in √(kg)·m units
        (mass-normalised), written ``kg^0.5*m`` (rate: ``kg^0.5*m/s``).
    omega0_rad_s : float
        Steady spin the plant is linearized about (rad/s).
    route, model, plane : str
        ``amm`` or ``fe``; ``natural``/``tlam``/``foam``; ``in``/``out``.
    full : bool
        Full model (axial field, Coriolis) or simplified.
    modes : int
        Elastic modes in the state (AMM: all of the n or 2n; FE: the kept lowest ones).
    assumed_modes, elements : int or None
        AMM's n per field, or the FE mesh size.
    damping : tuple of float
        Modal damping ratio ζ of each elastic mode.
    elastic_eigenvalues_rad2_s2 : tuple of float
        ``ω_k²`` of the undamped elastic modes (negative: divergence), ascending: the
        eigenvalues of ``(K, M)``, or, for the spinning full model (gyroscopic), those of the
        undamped poles ``s = ±iω`` (the state is in the ``(K, M)`` modal coordinates all the
        same).
    poles : ndarray
        Eigenvalues of ``A`` (1/s), complex.
    stable : bool
        No pole with a positive real part (the rigid-body pair at s = 0 is marginal).
    growth_rate_1_s : float or None
        Largest positive real part (1/s) when unstable, else None.
    verdict : str
        One line: stable, or unstable with the kind (divergence, TLAM or not) and growth rate.
    eigenvalue_errors : tuple of float
        Estimated relative error of each elastic √|ω_k²|, from the same plant on richer
        models (AMM: 2n and 4n assumed modes, the gaps' tail summed; FE: Richardson against
        a coarser or finer mesh); inf
        for a mode whose ω² changes sign between the two (stability not resolved).
    accuracy : str
        What limits the accuracy of the numbers (truncation, mesh), with the worst estimate.
    axial_field_effect : float or None
        Simplified plants: the worst relative change of √|ω_k²| the axial field makes (the
        full assumed-mode plant on the same n, each mode against its nearest one); None when
        it was not measured (full plant, FE route, or no axial stiffness given).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    input_names: tuple[str, ...]
    input_units: tuple[str, ...]
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    state_names: tuple[str, ...]
    state_units: tuple[str, ...]
    omega0_rad_s: float
    route: str
    model: str
    plane: str
    full: bool
    modes: int
    assumed_modes: int | None
    elements: int | None
    damping: tuple[float, ...]
    elastic_eigenvalues_rad2_s2: tuple[float, ...]
    poles: np.ndarray
    stable: bool
    growth_rate_1_s: float | None
    verdict: str
    eigenvalue_errors: tuple[float, ...]
    accuracy: str
    axial_field_effect: float | None = None
    dc_gain_errors: dict[str, float | None] | None = None

    @property
    def elastic_frequencies_hz(self) -> tuple[float | None, ...]:
        """Undamped elastic frequencies √ω²/2π (Hz); None for a divergent mode."""
        return tuple(math.sqrt(v) / (2 * math.pi) if v > 0 else None
                     for v in self.elastic_eigenvalues_rad2_s2)

    def output_index(self, name: str) -> int:
        """Row of ``C`` holding output ``name``."""
        if name not in self.output_names:
            raise ValueError(f"output must be one of {self.output_names}, got {name!r}")
        return self.output_names.index(name)

    def dc_gain(self) -> dict[str, float | None]:
        """Static gain of torque → each output with the rigid-body mode removed.

        A constant torque spins the free hub up at ``α = τ/J``: the hub angle grows as
        ``τ t²/2J`` (the rigid-body double integrator, pole pair at 0) while the beam settles
        to the quasi-static deflection of that uniform acceleration. The gain returned is
        the constant term ``G₀`` of ``G(s) = R₂/s² + R₁/s + G₀ + …`` at s = 0, taken with the
        rigid mode's Jordan pair (:mod:`compare.plant.static_gain`): for the tip deflection
        and the root moment the exact ``lim_{s→0} G(s)`` (the rigid mode does not move the
        beam, so they have no pole at 0); for the hub angle and rate the elastic part that
        rides on the rigid terms. Spinning, the full model's Coriolis terms couple the rigid
        mode of ``(K, M)`` to the axial field; holding its states at zero instead (as the
        elastic states alone, ``−C_e A_e⁻¹ B_e``, would) was 4.5e-6 off the tip's static
        limit at 1 rad/s and 1.1e-4 at 5.

        Returns
        -------
        dict
            Output name → gain (output unit per N·m); None for every output when an elastic
            ω² is exactly zero (at a critical speed the static gain is unbounded).
        """
        found = self._static
        if found is None:
            return dict.fromkeys(self.output_names)
        return {name: float(g) for name, g in zip(self.output_names, found[0], strict=True)}

    @functools.cached_property
    def _static(self) -> tuple[np.ndarray, float] | None:
        """:func:`compare.plant.static_gain.elastic_dc_gain` of this plant, solved once for
        :meth:`dc_gain` and :attr:`rigid_inertia_kg_m2` (the matrices are read-only)."""
        from compare.plant.static_gain import elastic_dc_gain

        return elastic_dc_gain(self.A, self.B, self.C)

    @property
    def rigid_inertia_kg_m2(self) -> float:
        """``J`` of the rigid-body mode: ``θ → 1/(J s²)`` at low frequency (kg·m²); spinning,
        the full model's ``J* + gᵀK⁻¹g`` (the stretch a spin-up adds,
        :mod:`compare.plant.static_gain`)."""
        order = self.A.shape[0] // 2
        found = self._static
        weight = self.B[order, 0] if found is None else found[1]
        return float(1.0 / (self.B[order, 0] * weight))

    def frequency_response(self, omega_rad_s: np.ndarray) -> np.ndarray:
        """``G(iω)`` for each output, shape (outputs, len(omega_rad_s)), complex."""
        omega = np.asarray(omega_rad_s, dtype=float)
        eye = np.eye(self.A.shape[0])
        columns = [self.C @ np.linalg.solve(1j * w * eye - self.A, self.B)[:, 0] + self.D[:, 0]
                   for w in omega]
        return np.array(columns).T


def check_outputs(outputs: Sequence[str] | None, full: bool) -> tuple[str, ...]:
    """Validated output names (default: hub angle, hub rate, tip deflection)."""
    if outputs is None:
        return DEFAULT_OUTPUTS
    names = tuple(outputs)
    if not names:
        raise ValueError(f"outputs must name at least one of {tuple(OUTPUTS)}")
    for name in names:
        if name not in OUTPUTS:
            raise ValueError(f"unknown output {name!r} (allowed: {', '.join(OUTPUTS)})")
    if len(set(names)) != len(names):
        raise ValueError(f"outputs must not repeat a name, got {', '.join(names)}")
    if "tip_axial" in names and not full:
        raise ValueError("output tip_axial needs the full model (full=True, --full)")
    return names


def check_damping(damping: float | Sequence[float], modes: int) -> np.ndarray:
    """ζ per elastic mode: one value for all, or one per mode; each in [0, 1)."""
    values = np.atleast_1d(np.asarray(damping, dtype=float))
    if values.ndim != 1 or values.size not in (1, modes):
        raise ValueError(f"damping must be one value or {modes} values (one per mode), "
                         f"got {values.size}")
    for zeta in values:
        if not (math.isfinite(zeta) and 0.0 <= zeta < 1.0):
            raise ValueError(f"damping ratio must be in [0, 1), got {float(zeta)!r}")
    return np.broadcast_to(values, (modes,)).astype(float)


def _verdict(poles: np.ndarray, eigenvalues: np.ndarray, model: str
             ) -> tuple[bool, float | None, str]:
    scale = max(float(np.max(np.abs(poles))), 1.0)
    growth = float(np.max(poles.real))
    if growth <= _STABILITY_TOLERANCE * scale:
        return True, None, ("stable: elastic poles in the closed left half-plane, rigid-body "
                            "double integrator at s = 0")
    if np.any(eigenvalues < 0.0):
        kind = "divergence (TLAM)" if model == "tlam" else "divergence"
        divergent = int(np.sum(eigenvalues < 0.0))
        return False, growth, (f"UNSTABLE: {kind}, {divergent} mode(s) with ω² < 0, growth "
                               f"rate {growth:.6g} 1/s")
    return False, growth, f"UNSTABLE: flutter, growth rate {growth:.6g} 1/s"


def _plant(space, *, outputs, omega0, route, model, plane, full, assumed_modes, elements,
           errors, accuracy, eigenvalues=None, axial_effect=None) -> Plant:
    order = space.A.shape[0] // 2
    elastic = order - 1
    state = ("rigid",) + tuple(f"mode_{k}" for k in range(1, elastic + 1))
    poles = np.linalg.eigvals(space.A)
    # the undamped modes' ω²: those of (K, M) unless the plant is gyroscopic, whose poles the
    # caller solved for (the state stays in the (K, M) modal coordinates either way)
    eigenvalues = space.eigenvalues_rad2_s2 if eigenvalues is None else eigenvalues
    stable, growth, verdict = _verdict(poles, eigenvalues, model)
    return Plant(
        A=_frozen(space.A), B=_frozen(space.B), C=_frozen(space.C), D=_frozen(space.D),
        input_names=("hub_torque",), input_units=("N*m",),
        output_names=outputs, output_units=tuple(OUTPUTS[o] for o in outputs),
        state_names=state + tuple(f"{s}_rate" for s in state),
        state_units=("kg^0.5*m",) * order + ("kg^0.5*m/s",) * order,
        omega0_rad_s=float(omega0), route=route, model=model, plane=plane, full=full,
        modes=elastic, assumed_modes=assumed_modes, elements=elements,
        damping=tuple(float(z) for z in space.damping),
        elastic_eigenvalues_rad2_s2=tuple(float(v) for v in eigenvalues),
        poles=_frozen(poles, dtype=complex), stable=stable, growth_rate_1_s=growth,
        verdict=verdict, eigenvalue_errors=tuple(errors), accuracy=accuracy,
        axial_field_effect=axial_effect)


def _frozen(array: np.ndarray, dtype: type = float) -> np.ndarray:
    """A read-only copy."""
    out = np.array(array, dtype=dtype)
    out.setflags(write=False)
    return out


def _check_common(omega_rad_s: float, model: str) -> float:
    if isinstance(omega_rad_s, bool) or not isinstance(omega_rad_s, (int, float)) or \
            not math.isfinite(omega_rad_s):
        raise ValueError(f"omega_rad_s must be a finite number (rad/s), got {omega_rad_s!r}")
    if model not in ("natural", "tlam", "foam"):
        raise ValueError(f"model must be one of ('natural', 'tlam', 'foam'), got {model!r}")
    return 0.0 if model == "natural" else float(omega_rad_s)


def linearize_amm(satellite, omega_rad_s: float, model: str = "foam", *, modes: int = 5,
                  full: bool = False, damping: float | Sequence[float] = 0.0,
                  outputs: Sequence[str] | None = None, axial_known: bool = True) -> Plant:
    """The assumed-mode plant about steady spin Ω0, hub free (no truncation of the n modes).

    Parameters
    ----------
    satellite : amm.Satellite
        Physical parameters.
    omega_rad_s : float
        Steady spin Ω0 (rad/s), finite; 0 allowed. Past the TLAM critical speed the plant is
        returned and its verdict says unstable.
    model : {"natural", "tlam", "foam"}
        Spin terms kept.
    modes : int
        Assumed modes n per field, >= 1.
    full : bool
        Full model (axial field, Coriolis coupling) or simplified.
    damping : float or sequence of float
        Modal damping ratio ζ, in [0, 1): one for all elastic modes or one per mode.
    outputs : sequence of str, optional
        Output names (:data:`OUTPUTS`); default hub angle, hub rate, tip deflection.
    axial_known : bool
        False when the satellite's axial stiffness is a placeholder (a scene that gives
        none): a simplified plant then does not measure the axial field's effect.

    Returns
    -------
    Plant

    Examples
    --------
    >>> from amm import PAPER_SATELLITE
    >>> plant = linearize_amm(PAPER_SATELLITE, 0.0, "foam", modes=3)
    >>> plant.A.shape, plant.output_names
    ((8, 8), ('hub_angle', 'hub_rate', 'tip_deflection'))
    """
    import amm
    from compare.plant.amm_route import amm_system
    from compare.plant.second_order import modal_state_space

    omega = _check_common(omega_rad_s, model)
    if not isinstance(full, bool):
        raise ValueError(f"full must be True or False, got {full!r}")
    names = check_outputs(outputs, full)
    matrices = amm.modal_matrices(satellite, modes, axial=full)
    system = amm_system(matrices, omega, model, full, names)
    elastic = (2 if full else 1) * matrices.modes
    zeta = check_damping(damping, elastic)
    space = modal_state_space(system, None, zeta)
    # the same plant on two richer bases (nested: their modes contain these) bounds the
    # truncation, with the richer basis' own error taken from how the gaps shrink
    richer = richer_assumed_modes(matrices.modes)
    richest = richer_assumed_modes(richer)

    # spinning, the full model is gyroscopic (the hub and the Coriolis coupling of the axial
    # field): its modes are not those of (K, M) — 2.2e-4 apart on the paper's first mode and
    # 3.1e-4 on its first axial one at 10 rad/s, n = 4 — so its ω² are those of its poles,
    # solved as amm.frequencies solves the free hub, and estimated as such
    gyroscopic = full and omega != 0.0

    def undamped(matrices_n, space_n) -> np.ndarray:
        if not gyroscopic:
            return np.asarray(space_n.eigenvalues_rad2_s2, float)
        return np.asarray(amm.frequencies_from_matrices(
            matrices_n, omega, model, hub="free", full=True).eigenvalues_rad2_s2, float)

    def richer_plant(n: int) -> tuple[np.ndarray, np.ndarray | None]:
        richer_matrices = amm.modal_matrices(satellite, n, axial=full)
        space_n = modal_state_space(amm_system(richer_matrices, omega, model, full, names),
                                    None, np.zeros((2 if full else 1) * n))
        return undamped(richer_matrices, space_n), _gains(space_n)

    values = undamped(matrices, space)
    (richer_values, richer_gains), (richest_values, richest_gains) = (
        richer_plant(richer), richer_plant(richest))
    errors, shrinking = tail_errors(values, richer_values, richest_values, nearest=full)
    # the static response converges more slowly than the poles (a load, not an eigenvalue:
    # 1.8e-3 off at n = 5 on the full model at 5 rad/s, where the poles are within 1e-6)
    gain_errors = gain_tail_errors(names, _gains(space), richer_gains, richest_gains)
    note = "" if shrinking else (
        f"; the gaps to n = {richer} and {richest} do not shrink for every mode (the tail "
        f"is summed with ratio {TAIL_RATIO_CAP}): add modes before trusting these")
    effect, axial = None, ""
    if not full:
        effect = _axial_field_effect(satellite, matrices.modes, omega, model,
                                     space.eigenvalues_rad2_s2) if axial_known else None
        axial = ("; axial field left out (the structure gives no axial stiffness)"
                 if effect is None else
                 f"; axial field left out: with it (--full) these modes move by up to "
                 f"{effect:.1e} (relative √|ω²|, same n)")
    plant = _plant(space, outputs=names, omega0=omega, route="amm", model=model,
                   plane=satellite.plane, full=full, assumed_modes=matrices.modes,
                   elements=None, errors=errors, eigenvalues=values, axial_effect=effect,
                   accuracy=(f"assumed-mode truncation, n = {matrices.modes} per field, "
                             f"checked against n = {richer} and {richest}: {_worst(errors)}"
                             f"{note}; the highest modes of the state are the least accurate"
                             f"{gain_note(gain_errors)}{axial}"))
    return dataclasses.replace(plant, dc_gain_errors=gain_errors)


def _gains(space) -> np.ndarray | None:
    from compare.plant.static_gain import elastic_dc_gain

    found = elastic_dc_gain(space.A, space.B, space.C)
    return None if found is None else found[0]


def _axial_field_effect(satellite, n: int, omega: float, model: str,
                        values: np.ndarray) -> float | None:
    """Worst relative change of √|ω²| the axial field makes to a simplified plant's modes
    (the full model's free-hub modes on the same n, gyroscopic when spinning, each mode
    against its nearest full one); None when the satellite gives no axial stiffness."""
    import amm

    try:
        matrices = amm.modal_matrices(satellite, n, axial=True)
    except ValueError:
        return None
    full = amm.frequencies_from_matrices(matrices, omega, model, hub="free", full=True)
    return float(np.max(relative_errors(values, full.eigenvalues_rad2_s2, nearest=True)))


def richer_assumed_modes(n: int) -> int:
    """The basis an n-mode plant is checked against: 2n, at most n + 50 (the spectral
    selector's check; the cap keeps a 200-mode plant's check affordable)."""
    return min(2 * n, n + 50)
