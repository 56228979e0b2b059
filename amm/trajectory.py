"""A simulated maneuver as data: samples, derived outputs, invariants and how the run ended."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .maneuvers import Maneuver, SpinUp
from .matrices import ModalMatrices

__all__ = ["Trajectory", "invariants", "elastic_energy"]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A simulated maneuver: samples of the state, derived outputs and how the run ended.

    Attributes
    ----------
    maneuver : SpinUp or TorqueSlew
        What was flown.
    model : {"foam", "tlam"}
    full : bool
        Axial field included.
    axial : {"none", "quasi-static", "dynamic"}
        How the axial field was treated.
    modes : int
        Assumed modes per field.
    t_s, theta_rad, omega_rad_s : ndarray
        Sample times (s), hub angle (rad) and rate (rad/s).
    q2, q1 : ndarray
        Transverse and axial modal coordinates (m), shape (samples, n); q1 is None for the
        simplified model.
    tip_deflection_m, tip_axial_m : ndarray
        Transverse tip displacement v(L) and, for the full model, axial tip displacement
        u(L) = φ1(L)·q1 − ½ q2ᵀS(L)q2 (FOAM; TLAM has no foreshortening) (m).
    energy_j, momentum_kg_m2_s : ndarray
        T + U (J) and ∂T/∂θ̇ (kg·m²/s) at each sample.
    jacobi_j : ndarray
        T₂ + U − T₀ (J): the invariant while the hub rate is held constant.
    status : {"ok", "diverged", "failed"}
    stop_reason : str or None
        Why a run that is not ``ok`` stopped.
    t_stop_s : float
        Time reached (s).
    steps, rejected, evaluations : int
        Accepted steps, rejected steps, right-hand-side evaluations.
    wall_s : float
        Wall time of the integration alone (s).
    method : {"compiled", "scipy"}
    elastic_energy_j : ndarray or None
        T₂ + U (J), the elastic part of the energy at each sample: the scale the energy drift
        is measured against (the hub's ½JΩ² would hide any drift of a prescribed spin-up).
    """

    maneuver: Maneuver
    model: str
    full: bool
    axial: str
    modes: int
    t_s: np.ndarray
    theta_rad: np.ndarray
    omega_rad_s: np.ndarray
    q2: np.ndarray
    q1: np.ndarray | None
    tip_deflection_m: np.ndarray
    tip_axial_m: np.ndarray | None
    energy_j: np.ndarray
    momentum_kg_m2_s: np.ndarray
    jacobi_j: np.ndarray
    status: str
    stop_reason: str | None
    t_stop_s: float
    steps: int
    rejected: int
    evaluations: int
    wall_s: float
    method: str
    elastic_energy_j: np.ndarray | None = None

    def growth_rate_1_s(self) -> float | None:
        """Exponential growth rate of |v(L)| (1/s) over the end of the record, after the maneuver.

        ln(|v|_stop / |v|_a) / (t_stop − t_a), t_a the first sample after the maneuver's end
        where |v(L)| reached a thousandth of its final value. A run that diverges before the
        maneuver ends gets the rate of its last tenfold growth instead (``summary()`` says
        which: ``growth_rate_basis``); None when neither span exists. Tests compare both
        with the linearized growth rate at the spin reached.
        """
        return self._growth()[0]

    def _growth(self) -> tuple[float | None, str | None]:
        tip = np.abs(self.tip_deflection_m)
        final = tip[-1]
        if final <= 0:
            return None, None
        reached = np.nonzero((tip >= final * 1e-3) & (self.t_s >= self.maneuver.end_s))[0]
        if reached.size and self.t_s[-1] > self.t_s[reached[0]]:
            a = reached[0]
            return (float(np.log(final / tip[a]) / (self.t_s[-1] - self.t_s[a])),
                    "after the maneuver")
        # diverged while the spin was still rising: the rate of the last tenfold growth,
        # a local value (the spin, and with it the rate, changes along the record)
        decade = np.nonzero(tip >= final * 0.1)[0]
        if decade.size and self.t_s[-1] > self.t_s[decade[0]]:
            a = decade[0]
            return (float(np.log(final / tip[a]) / (self.t_s[-1] - self.t_s[a])),
                    "during the maneuver: the last tenfold growth, the spin still rising")
        return None, None

    def summary(self) -> dict:
        """The ``flexsat simulate --json`` summary (see the CLI)."""
        after = self.t_s > self.maneuver.end_s
        tip = np.abs(self.tip_deflection_m)
        prescribed = isinstance(self.maneuver, SpinUp)
        # with τ = 0 after a slew, T + U and ∂T/∂θ̇ are conserved; after a prescribed spin-up
        # the hub rate is held by the motor, and the conserved quantity is the Jacobi integral
        conserved = self.jacobi_j if prescribed else self.energy_j
        return {
            "status": self.status,
            "t_end_s": float(self.t_stop_s),
            "diverged_at_s": float(self.t_stop_s) if self.status == "diverged" else None,
            "stop_reason": self.stop_reason,
            "verdict": _verdict(self.status),
            "growth_rate_1_s": self._growth()[0] if self.status == "diverged" else None,
            "growth_rate_basis": self._growth()[1] if self.status == "diverged" else None,
            "peak_tip_deflection_m": float(tip.max()),
            "residual_tip_amplitude_m": float(tip[after].max()) if after.any() else None,
            "peak_omega_rad_s": float(np.max(np.abs(self.omega_rad_s))),
            "final_omega_rad_s": float(self.omega_rad_s[-1]),
            # a prescribed hub's ½J_hΩ² is no part of the dynamics and would hide any drift:
            # there the spread is measured against the elastic energy T₂ + U
            "energy_drift_rel": _drift(conserved, after,
                                       self.elastic_energy_j if prescribed else None),
            "energy_drift_rel_total": _drift(conserved, after),
            "energy_drift_quantity": "jacobi_integral" if prescribed else "energy",
            "momentum_drift_rel": None if prescribed else _drift(self.momentum_kg_m2_s, after),
            "steps": int(self.steps),
            "wall_s": float(self.wall_s),
            "model": self.model,
            "full": self.full,
            "axial": self.axial,
            "modes": self.modes,
            "method": self.method,
        }


def _verdict(status: str) -> str:
    if status == "diverged":
        return ("diverged: the response grows without bound, a result of the model (e.g. "
                "TLAM past its critical speed), not a numerical failure")
    if status == "failed":
        return "failed: the integration stopped (numerical failure); no answer past t_end_s"
    return "ok: reached t_end_s"


def _drift(values: np.ndarray, part: np.ndarray,
           scale_of: np.ndarray | None = None) -> float | None:
    """Spread of ``values`` over ``part``, relative to the largest |value| of ``scale_of``
    (default ``values``) over the run; None when undefined (too few samples, zero scale with
    a non-zero spread)."""
    if part.sum() < 2:
        return None
    scale = float(np.max(np.abs(values if scale_of is None else scale_of)))
    spread = float(np.ptp(values[part]))
    if scale > 0 and np.isfinite(scale) and np.isfinite(spread):
        return spread / scale
    return 0.0 if spread == 0 else None


def elastic_energy(m: ModalMatrices, q1, u1, q2, u2) -> np.ndarray:
    """T₂ + U (J) per sample: elastic kinetic and strain energy (as in :func:`invariants`)."""
    def quad(a, mat, b):
        return np.einsum("ta,ab,tb->t", a, mat, b)

    energy = 0.5 * quad(u2, m.M2, u2) + 0.5 * quad(q2, m.K2, q2)
    if q1 is not None:
        energy = energy + 0.5 * quad(u1, m.M1, u1) + 0.5 * quad(q1, m.K1, q1)
    return energy


def invariants(m: ModalMatrices, foam: float, rate, q1, u1, q2, u2):
    """T + U (J), ∂T/∂θ̇ (kg·m²/s) and the Jacobi integral T₂ + U − T₀ (J) per sample.

    Vectorized over samples (rows); the same energies as
    :class:`amm.equations.EquationsOfMotion`, which a test checks. ``foam`` is 1.0 for FOAM,
    0.0 for TLAM; q1, u1 are None for the simplified model.
    """
    def quad(a, mat, b):
        return np.einsum("ta,ab,tb->t", a, mat, b)

    inertia = m.rigid_inertia + quad(q2, m.M2_spin - foam * m.D, q2)
    coupling = u2 @ m.V2
    elastic_t = 0.5 * quad(u2, m.M2, u2)
    strain = 0.5 * quad(q2, m.K2, q2)
    if q1 is not None:
        inertia = inertia + 2 * (q1 @ m.V1) + quad(q1, m.M1, q1)
        coupling = coupling + quad(q1, m.R, u2) - quad(q2, m.R.T, u1)
        elastic_t = elastic_t + 0.5 * quad(u1, m.M1, u1)
        strain = strain + 0.5 * quad(q1, m.K1, q1)
    rigid_t = 0.5 * rate**2 * inertia
    energy = rigid_t + rate * coupling + elastic_t + strain
    momentum = rate * inertia + coupling
    jacobi = elastic_t + strain - rigid_t
    return energy, momentum, jacobi
