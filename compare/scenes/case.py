"""A whole case: the structure, the hub condition, the accuracy asked for and the analyses.

Plain frozen data read by :mod:`compare.scenes.parse` and run by :mod:`compare.selection`
(docs/guide/scenes.md). Every analysis carries its own tolerance, resolved from ``[accuracy]``
or its own ``rtol`` / ``atol_tip_m`` key.
"""

from __future__ import annotations

from dataclasses import dataclass

from compare.scenes.beam_scene import Scene

__all__ = ["Accuracy", "DEFAULT_RTOL", "DEFAULT_ATOL_TIP_M", "Frequencies", "Campbell",
           "CriticalSpeed", "SpinUpRun", "TorqueSlewRun", "Analysis", "Case", "ANALYSIS_KINDS",
           "HUB_ROTATIONS", "MIN_T_END_S"]

DEFAULT_RTOL = 1e-6
"""Relative tolerance of frequencies and critical speeds when ``[accuracy]`` gives none: the
finite-element route's historical mesh rule, far below what any test rig measures."""

DEFAULT_ATOL_TIP_M = 1e-6
"""Absolute tolerance of tip deflections (m): a micrometre, 1e-7 of the paper's 10 m beam."""

MIN_T_END_S = 1e-9
"""Shortest maneuver run (s) a command, scene or sweep takes: ``amm.simulation.MIN_T_END_S``,
repeated here so that a refusal costs no numba import (a test checks the two agree). Below
it the integrators' step floor (1e-14·max(1, t) s) ends the run as "step size collapsed"
(docs/guide/maneuvers.md). The same bound holds for a maneuver's duration t_f or period T
(``amm.maneuvers.MIN_DURATION_S``): the run is split at its end."""

ANALYSIS_KINDS = ("frequencies", "campbell", "critical-speed", "spin-up", "torque-slew",
                  "state-space")
HUB_ROTATIONS = ("prescribed", "free")


@dataclass(frozen=True)
class Accuracy:
    """Tolerances: ``rtol`` relative (frequencies, critical speed), ``atol_tip_m`` in metres."""

    rtol: float = DEFAULT_RTOL
    atol_tip_m: float = DEFAULT_ATOL_TIP_M


@dataclass(frozen=True)
class Frequencies:
    """Lowest ``count`` modes at each speed (rad/s), in each plane."""

    name: str
    speeds_rad_s: tuple[float, ...]
    planes: tuple[str, ...]
    count: int
    model: str
    rtol: float
    hub: str
    kind: str = "frequencies"


@dataclass(frozen=True)
class Campbell:
    """Lowest ``count`` modes over a sweep of speeds (rad/s), in each plane."""

    name: str
    speeds_rad_s: tuple[float, ...]
    planes: tuple[str, ...]
    count: int
    model: str
    rtol: float
    hub: str
    kind: str = "campbell"


@dataclass(frozen=True)
class CriticalSpeed:
    """Spin speed at which the lowest ω² of ``model`` reaches zero, in each plane."""

    name: str
    planes: tuple[str, ...]
    model: str
    rtol: float
    hub: str
    kind: str = "critical-speed"


@dataclass(frozen=True)
class SpinUpRun:
    """Prescribed spin-up to ``final_rate_rad_s`` in ``duration_s``, flown to ``t_end_s``."""

    name: str
    final_rate_rad_s: float
    duration_s: float
    t_end_s: float
    model: str
    atol_tip_m: float
    kind: str = "spin-up"


@dataclass(frozen=True)
class TorqueSlewRun:
    """Torque τ0 sin(2πt/T) on the free hub for one period, flown to ``t_end_s``."""

    name: str
    peak_torque_n_m: float
    period_s: float
    t_end_s: float
    model: str
    atol_tip_m: float
    kind: str = "torque-slew"


@dataclass(frozen=True)
class StateSpace:
    """The linear plant (A, B, C, D) about steady spin, hub free, torque input.

    ``count`` elastic modes are held to ``rtol`` (their frequencies are the plant's poles);
    ``damping`` is one modal damping ratio for every elastic mode or one per mode.
    """

    name: str
    omega_rad_s: float
    model: str
    count: int
    rtol: float
    damping: tuple[float, ...]
    outputs: tuple[str, ...] | None
    kind: str = "state-space"


Analysis = Frequencies | Campbell | CriticalSpeed | SpinUpRun | TorqueSlewRun | StateSpace


@dataclass(frozen=True)
class Case:
    """A scene file: structure, default hub rotation, accuracy and the analyses in order.

    ``hub_rotation`` is the default of the spectral analyses' ``hub``; a spin-up always
    prescribes the hub's rate and a torque slew always turns a free hub.
    """

    source: str
    scene: Scene
    hub_rotation: str
    accuracy: Accuracy
    analyses: tuple[Analysis, ...]
