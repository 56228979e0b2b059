"""How big the studies are: the full report's settings and the quick ones, as plain data."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

__all__ = ["StudySettings", "FULL", "QUICK", "settings_for", "best_time", "Tick"]

T = TypeVar("T")
Tick = Callable[[str], None]
"""Called once per finished unit of work with a short label (drives a progress bar)."""


def _log_meshes(low: int, high: int, count: int) -> tuple[int, ...]:
    return tuple(int(n) for n in np.unique(np.round(np.geomspace(low, high, count)).astype(int)))


@dataclass(frozen=True)
class StudySettings:
    """Sizes of the Campbell, convergence and work-precision studies.

    Attributes
    ----------
    name : str
        ``"full"`` or ``"quick"``.
    campbell_max_rad_s, campbell_points : float, int
        Sweep 0 … max (rad/s) at this many evenly spaced speeds.
    campbell_elements : int
        FE mesh of the sweep (converged far below the AMM differences shown).
    campbell_modes : tuple of int
        Assumed-mode counts of the AMM sweeps: the paper's n and a converged one.
    projection_elements : tuple of int
        Meshes on which the FE geometric stiffness is projected on the assumed modes.
    amm_max_modes : int
        AMM convergence runs n = 1 … this.
    amm_omegas_rad_s : tuple of float
        Spins of the AMM convergence study (rad/s).
    fe_elements : tuple of int
        Meshes of the FE convergence study (log-spaced).
    fe_omegas_rad_s : tuple of float
        Spins of the FE study: 0 against the analytic values, the others against the
        reference mesh.
    reference_elements : int
        Converged FE mesh that serves as reference at spin (AMM and FE studies).
    repeat : int
        Timing repeats; the best is kept.
    work_rtols_compiled, work_rtols_scipy : tuple of float
        Tolerances of the integrators' work-precision runs (atol = rtol / 100).
    work_reference_rtol : float
        Tolerance of the reference run.
    work_t_end_s, work_samples : float, int
        Span and samples of the work-precision maneuver (the τ0 = 300 N·m FOAM slew).
    """

    name: str
    campbell_max_rad_s: float
    campbell_points: int
    campbell_elements: int
    campbell_modes: tuple[int, ...]
    projection_elements: tuple[int, ...]
    amm_max_modes: int
    amm_omegas_rad_s: tuple[float, ...]
    fe_elements: tuple[int, ...]
    fe_omegas_rad_s: tuple[float, ...]
    reference_elements: int
    repeat: int
    work_rtols_compiled: tuple[float, ...]
    work_rtols_scipy: tuple[float, ...]
    work_reference_rtol: float
    work_t_end_s: float
    work_samples: int


FULL = StudySettings(
    name="full", campbell_max_rad_s=20.0, campbell_points=101, campbell_elements=1000,
    campbell_modes=(5, 40), projection_elements=(125, 250, 500, 1000), amm_max_modes=40,
    amm_omegas_rad_s=(0.0, 1.0, 2.0, 5.0, 10.0, 20.0), fe_elements=_log_meshes(10, 4000, 12),
    fe_omegas_rad_s=(0.0, 1.0, 20.0), reference_elements=8000, repeat=3,
    work_rtols_compiled=(1e-4, 1e-6, 1e-8, 1e-10), work_rtols_scipy=(1e-4, 1e-6),
    work_reference_rtol=1e-13, work_t_end_s=40.0, work_samples=401)
"""What ``flexsat report`` runs."""

QUICK = StudySettings(
    name="quick", campbell_max_rad_s=20.0, campbell_points=21, campbell_elements=200,
    campbell_modes=(5, 12), projection_elements=(62, 125, 250), amm_max_modes=12,
    amm_omegas_rad_s=(0.0, 1.0, 20.0), fe_elements=_log_meshes(10, 320, 6),
    fe_omegas_rad_s=(0.0, 1.0), reference_elements=1280, repeat=1,
    work_rtols_compiled=(1e-4, 1e-7), work_rtols_scipy=(1e-3,), work_reference_rtol=1e-11,
    work_t_end_s=20.0, work_samples=201)
"""What ``flexsat report --quick`` runs: the same studies, fewer and smaller points."""


def settings_for(quick: bool) -> StudySettings:
    """``QUICK`` or ``FULL``."""
    if not isinstance(quick, bool):
        raise ValueError(f"quick must be True or False, got {quick!r}")
    return QUICK if quick else FULL


REPEAT_BUDGET_S = 0.02
"""Runs longer than this are timed once: repeating is there to filter the scheduler noise
of millisecond calls; a call of 20 ms or more is timed to a few per cent in one go on a
quiet machine (on a loaded one no repeat count helps much). In the full report this takes
the FE study from ~1.7 s to ~1.0 s of CPU: its NE = 1346 … 4000 points (20–60 ms a call)
are timed once; the speed-vs-error table's entries (under 20 ms) stay best of 3. It was
0.1 s before, which timed those points three times."""


def best_time(run: Callable[[], T], repeat: int,
              budget_s: float = REPEAT_BUDGET_S) -> tuple[float, T]:
    """Shortest wall time (s) of up to ``repeat`` calls, and the last call's value.

    Stops repeating once a call took longer than ``budget_s``.
    """
    best, value = np.inf, None
    for _ in range(max(1, repeat)):
        start = time.perf_counter()
        value = run()
        elapsed = time.perf_counter() - start
        best = min(best, elapsed)
        if elapsed > budget_s:
            break
    return float(best), value
