"""Work-precision of the maneuver integrators, family by family: many modes, the full model.

Each family (integrator × model) is flown on the τ0 = 300 N·m FOAM slew at several
tolerances; its tip error is the max |v(L)| difference at the samples against a tight DOP853
run of the same model (rtol 1e-11), so the reference is independent of the exponential method.
:func:`target_ratios` then reads the cost off at equal tip error: for each error level, the
cheapest run of each model meeting it, against the cheapest n = 5 simplified run — of any
method, and of DOP853 (the paper's model on its default integrator). Used by
``flexsat bench maneuvers`` and by the report.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import amm
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate

__all__ = ["Family", "StiffRun", "IntegratorStudy", "fly_families", "REPORT_FAMILIES",
           "cheapest", "target_ratios", "ERROR_LEVELS_M", "CASE", "REPORT_LADDER"]

CASE = TorqueSlew(300.0, 15.0)
ERROR_LEVELS_M = (1e-6, 1e-7, 1e-8)
N5_ANY = ("DOP853, simplified n = 5", "exponential, simplified n = 5")
N5_DOP853 = ("DOP853, simplified n = 5",)


@dataclass(frozen=True)
class Family:
    """One integrator on one model, flown at ``rtols``."""

    label: str
    modes: int
    full: bool
    method: str
    rtols: tuple[float, ...]
    options: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class StiffRun:
    """One run of a family: tolerance, tip error against the reference (m), cost."""

    family: str
    rtol: float
    tip_error_m: float
    steps: int
    wall_s: float


def _fly(modes: int, full: bool, t_end_s: float, samples: int, **options):
    return simulate(amm.PAPER_SATELLITE, CASE, "foam", t_end_s, modes=modes, full=full,
                    samples=samples, **options)


@dataclass(frozen=True)
class IntegratorStudy:
    """Every family's runs, and the DOP853 references (rtol 1e-11) they are measured against.

    A reference's ``tip_error_m`` is NaN (it is the yardstick); its steps and wall time say
    what DOP853 costs on that model — on the stiff ones, at any tolerance, since its step is
    bound by stability there.
    """

    runs: tuple[StiffRun, ...]
    references: tuple[StiffRun, ...]


def fly_families(families, repeat: int = 3, t_end_s: float = 40.0,
                 samples: int = 401) -> IntegratorStudy:
    """Every family at every tolerance (atol = 1e-2 rtol), best wall of ``repeat``.

    Parameters
    ----------
    families : sequence of Family
    repeat : int
        Runs per point, the fastest kept (DOP853 on the stiff models, bound by stability,
        once).
    t_end_s : float
        Flight time (s).
    samples : int
        Sample times the tip is compared at.
    """
    references = {}
    runs = []
    for family in families:
        key = (family.modes, family.full)
        if key not in references:
            references[key] = _fly(family.modes, family.full, t_end_s, samples, rtol=1e-11,
                                   atol=1e-13, method="compiled")
        reference = references[key]
        if family.rtols == ():
            continue
        # DOP853 on a stiff model is bound by stability: one repeat says what it costs
        times = 1 if family.method == "compiled" and (family.full or family.modes > 10) \
            else repeat
        for rtol in family.rtols:
            best = None
            for _ in range(times):
                run = _fly(family.modes, family.full, t_end_s, samples, rtol=rtol,
                           atol=rtol * 1e-2, method=family.method, **dict(family.options))
                if best is None or run.wall_s < best.wall_s:
                    best = run
            error = float(np.max(np.abs(best.tip_deflection_m - reference.tip_deflection_m)))
            runs.append(StiffRun(family.label, rtol, error, best.steps, best.wall_s))
    labels = {(f.modes, f.full): f for f in families}
    yardsticks = tuple(
        StiffRun(f"DOP853 reference, {'full' if full else 'simplified'} n = {modes}", 1e-11,
                 math.nan, run.steps, run.wall_s)
        for (modes, full), run in references.items() if (modes, full) in labels)
    return IntegratorStudy(tuple(runs), yardsticks)


# three rungs a decade from 1e-5 to 1e-9 for every family, as the bench's ladder: the cheapest
# run meeting a level must not depend on which family happens to have a rung just under it
# (with two to four decade rungs a family the full model read 4.0x at 1e-7 m for 1.7x)
REPORT_LADDER = (1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9, 2e-9, 1e-9)
REPORT_FAMILIES = (
    Family("DOP853, simplified n = 5", 5, False, "compiled", REPORT_LADDER),
    Family("exponential, simplified n = 5", 5, False, "exponential", REPORT_LADDER),
    Family("exponential, simplified n = 40", 40, False, "exponential", REPORT_LADDER),
    Family("exponential, full n = 5", 5, True, "exponential", REPORT_LADDER),
)
"""The report's share of the study: what it costs is the DOP853 references (n = 40: ~1 s);
the 52 runs add ~0.5 s at three repeats."""


def cheapest(runs: list[StiffRun], labels, level_m: float) -> StiffRun | None:
    """The fastest run among the families ``labels`` whose tip error is <= ``level_m``."""
    meeting = [r for r in runs if r.family in labels and r.tip_error_m <= level_m]
    return min(meeting, key=lambda r: r.wall_s) if meeting else None


def target_ratios(runs: list[StiffRun]) -> list[tuple[float, str, StiffRun | None,
                                                      StiffRun | None, float]]:
    """(level, comparison, run, baseline, ratio) for n = 40 / n = 5 and full / simplified.

    The baseline is the fastest n = 5 simplified run of any method meeting the level, and
    separately DOP853 n = 5; the compared run is the fastest of its model meeting the level.
    """
    n5_any, n5_dop = N5_ANY, N5_DOP853
    n40 = ("exponential, simplified n = 40", "DOP853, simplified n = 40",
           "residual DOP853 (modes above 1000 rad/s quasi-static), simplified n = 40")
    full = ("exponential, full n = 5", "DOP853, full n = 5")
    rows = []
    for level in ERROR_LEVELS_M:
        for name, labels in (("n = 40 / n = 5", n40), ("full / simplified", full)):
            run = cheapest(runs, labels, level)
            for base_name, base_labels in (("fastest n = 5", n5_any), ("DOP853 n = 5", n5_dop)):
                base = cheapest(runs, base_labels, level)
                ratio = run.wall_s / base.wall_s if run and base else math.nan
                rows.append((level, f"{name} (vs {base_name})", run, base, ratio))
    return rows


