"""Work-precision of the maneuver integrators on the stiff cases: many modes, the full model.

Each family (integrator × model) is flown on the τ0 = 300 N·m FOAM slew, 0–40 s, at several
tolerances; its tip error is the max |v(L)| difference at 401 samples against a tight DOP853
run of the same model (rtol 1e-11, so the reference is independent of the exponential
method). The targets of the speed issue are then read off at equal tip error: for each
error level, the cheapest run of each family meeting it, and the ratios n = 40 / n = 5 and
full / simplified — against the fastest n = 5 run of any method, and against DOP853 n = 5
(the default path of the paper's model). Wall times are best of ``repeat`` in this process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import amm
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate

__all__ = ["Family", "StiffRun", "FAMILIES", "fly_families", "cheapest", "target_ratios",
           "stiff_markdown", "ERROR_LEVELS_M"]

CASE = TorqueSlew(300.0, 15.0)
T_END = 40.0
SAMPLES = 401
ERROR_LEVELS_M = (1e-6, 1e-7, 1e-8)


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


FAMILIES = (
    Family("DOP853, simplified n = 5", 5, False, "compiled", (1e-6, 1e-7, 1e-8, 1e-9, 1e-10)),
    Family("exponential, simplified n = 5", 5, False, "exponential",
           (1e-8, 1e-9, 1e-10, 1e-11)),
    Family("exponential, simplified n = 40", 40, False, "exponential",
           (1e-8, 1e-9, 1e-10, 1e-11)),
    Family("DOP853, simplified n = 40", 40, False, "compiled", (1e-8,)),
    Family("exponential, full n = 5", 5, True, "exponential", (1e-8, 1e-9, 1e-10, 1e-11)),
    Family("DOP853, full n = 5", 5, True, "compiled", (1e-8,)),
    Family("residual DOP853 (modes above 1000 rad/s quasi-static), simplified n = 40", 40,
           False, "residual", (1e-8,), (("residual_cutoff_rad_s", 1000.0),)),
)


def _fly(modes: int, full: bool, **options):
    return simulate(amm.PAPER_SATELLITE, CASE, "foam", T_END, modes=modes, full=full,
                    samples=SAMPLES, **options)


def fly_families(families=FAMILIES, repeat: int = 3) -> list[StiffRun]:
    """Every family at every tolerance (atol = 1e-2 rtol), best wall of ``repeat``."""
    references = {}
    runs = []
    for family in families:
        key = (family.modes, family.full)
        if key not in references:
            references[key] = _fly(family.modes, family.full, rtol=1e-11, atol=1e-13,
                                   method="compiled")
        reference = references[key]
        # DOP853 on a stiff model is bound by stability: one repeat says what it costs
        times = 1 if family.method == "compiled" and (family.full or family.modes > 10) \
            else repeat
        for rtol in family.rtols:
            best = None
            for _ in range(times):
                run = _fly(family.modes, family.full, rtol=rtol, atol=rtol * 1e-2,
                           method=family.method, **dict(family.options))
                if best is None or run.wall_s < best.wall_s:
                    best = run
            error = float(np.max(np.abs(best.tip_deflection_m - reference.tip_deflection_m)))
            runs.append(StiffRun(family.label, rtol, error, best.steps, best.wall_s))
    return runs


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
    n5_any = ("DOP853, simplified n = 5", "exponential, simplified n = 5")
    n5_dop = ("DOP853, simplified n = 5",)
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


def _describe(run: StiffRun | None) -> str:
    if run is None:
        return "none meets it"
    return f"{run.family}, rtol {run.rtol:.0e}: {run.wall_s * 1e3:.1f} ms"


def stiff_markdown(runs: list[StiffRun] | None = None) -> str:
    """The work-precision table of every family and the target ratios, as Markdown."""
    runs = fly_families() if runs is None else runs
    lines = ["## Stiff maneuvers: exponential integrator against DOP853", "",
             "τ0 = 300 N·m FOAM slew, 0–40 s. Tip error: max |v(L)| difference at 401 samples "
             "against DOP853 at rtol 1e-11 on the same model. Wall: best of 3 (1 for DOP853 "
             "on the stiff models, which is bound by stability).", "",
             "| family | rtol | tip error (m) | steps | wall (ms) |", "|---|---:|---:|---:|---:|"]
    for r in runs:
        lines.append(f"| {r.family} | {r.rtol:.0e} | {r.tip_error_m:.1e} | {r.steps} | "
                     f"{r.wall_s * 1e3:.1f} |")
    lines += ["", "At equal tip error: the cheapest run of each model meeting the level, "
              "against the cheapest n = 5 simplified run (targets: n = 40 ≤ 10×, "
              "full ≤ 3×).", "",
              "| tip error ≤ (m) | ratio | run | baseline | ratio |",
              "|---:|---|---|---|---:|"]
    for level, name, run, base, ratio in target_ratios(runs):
        lines.append(f"| {level:.0e} | {name} | {_describe(run)} | {_describe(base)} | "
                     f"{ratio:.1f}x |")
    return "\n".join(lines)
