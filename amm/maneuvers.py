"""Maneuvers as plain data: a prescribed spin-up of the hub, or a torque slew of a free hub.

Both are docs/theory/model.md §6. A new profile is a new frozen dataclass with the same three
members (``hub``, ``end_s``, ``kernel_code``) plus a branch in
:func:`amm.kernels.hub_motion`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from . import _codes
from ._checks import check_finite

__all__ = ["SpinUp", "TorqueSlew", "Maneuver", "MIN_DURATION_S"]

MIN_DURATION_S = 1e-9
"""Shortest maneuver (s): a run is split at its end, and a first segment shorter than this is
below what the integrators can step (the same floor as ``amm.simulation.MIN_T_END_S``: a
t_f or T of 1e-308 s ended as "step size collapsed" at t = 0)."""


def _duration(value: object, name: str) -> float:
    value = check_finite(value, name)
    if not value >= MIN_DURATION_S:
        raise ValueError(f"{name} must be >= {MIN_DURATION_S:g} s (the integrators' step floor "
                         f"is 1e-14·max(1, t) s), got {value!r}")
    return value


@dataclass(frozen=True)
class SpinUp:
    """Prescribed hub rate (paper eq. 31 with the missing ``t`` restored).

    θ̇(t) = w_f t/t_f − (w_f/2π) sin(2πt/t_f) for t <= t_f, then w_f: θ̇(0) = θ̈(0) = 0 and the
    rate reaches w_f with zero acceleration.

    Parameters
    ----------
    final_rate_rad_s : float
        w_f, the hub rate after the maneuver (rad/s), finite.
    duration_s : float
        t_f, the time to reach it (s), > 0.

    Examples
    --------
    >>> profile = SpinUp(1.0, 20.0)
    >>> float(profile.rate(20.0)), float(profile.acceleration(10.0))
    (1.0, 0.1)
    """

    final_rate_rad_s: float = 1.0
    duration_s: float = 20.0
    hub: Literal["prescribed"] = "prescribed"

    def __post_init__(self) -> None:
        object.__setattr__(self, "final_rate_rad_s",
                           check_finite(self.final_rate_rad_s, "final_rate_rad_s"))
        object.__setattr__(self, "duration_s", _duration(self.duration_s, "duration_s"))

    @property
    def end_s(self) -> float:
        """When the maneuver ends (s)."""
        return self.duration_s

    @property
    def kernel_code(self) -> tuple[int, float, float]:
        """Profile code and parameters for the compiled right-hand side."""
        return _codes.PROFILE_SPIN_UP, self.final_rate_rad_s, self.duration_s

    def _motion(self, t_s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(t_s, dtype=float)
        wf, tf = self.final_rate_rad_s, self.duration_s
        arg = 2 * math.pi * np.minimum(t, tf) / tf
        during = t <= tf
        angle = np.where(during, wf * t**2 / (2 * tf) + wf * tf / (4 * math.pi**2)
                         * (np.cos(arg) - 1), wf * tf / 2 + wf * (t - tf))
        rate = np.where(during, wf * t / tf - wf / (2 * math.pi) * np.sin(arg), wf)
        accel = np.where(during, wf / tf * (1 - np.cos(arg)), 0.0)
        return angle, rate, accel

    def angle(self, t_s):
        """θ(t) (rad), with θ(0) = 0."""
        return self._motion(t_s)[0]

    def rate(self, t_s):
        """θ̇(t) (rad/s)."""
        return self._motion(t_s)[1]

    def acceleration(self, t_s):
        """θ̈(t) (rad/s²)."""
        return self._motion(t_s)[2]


@dataclass(frozen=True)
class TorqueSlew:
    """Hub torque τ(t) = τ0 sin(2πt/T) for t <= T, then zero; the hub is free (paper eq. 32).

    Parameters
    ----------
    peak_torque_n_m : float
        τ0 (N·m), finite.
    period_s : float
        T (s), > 0.

    Examples
    --------
    >>> float(TorqueSlew(300.0, 15.0).torque(3.75))
    300.0
    """

    peak_torque_n_m: float = 300.0
    period_s: float = 15.0
    hub: Literal["free"] = "free"

    def __post_init__(self) -> None:
        object.__setattr__(self, "peak_torque_n_m",
                           check_finite(self.peak_torque_n_m, "peak_torque_n_m"))
        object.__setattr__(self, "period_s", _duration(self.period_s, "period_s"))

    @property
    def end_s(self) -> float:
        """When the torque stops (s)."""
        return self.period_s

    @property
    def kernel_code(self) -> tuple[int, float, float]:
        """Profile code and parameters for the compiled right-hand side."""
        return _codes.PROFILE_TORQUE, self.peak_torque_n_m, self.period_s

    def torque(self, t_s):
        """τ(t) (N·m)."""
        t = np.asarray(t_s, dtype=float)
        return np.where(t <= self.period_s,
                        self.peak_torque_n_m * np.sin(2 * math.pi * t / self.period_s), 0.0)


Maneuver = SpinUp | TorqueSlew
