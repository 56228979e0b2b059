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

from compare.studies.integrators import Family, StiffRun, fly_families, target_ratios

__all__ = ["FAMILIES", "stiff_markdown"]


# every family compared at equal tip error on the same ladder, three rungs a decade: the
# cheapest run meeting a level should not depend on which family's ladder happens to have a
# rung just under it (with half-decades the full model's nearest rungs above 1e-8 m read
# 1.7e-8 and 2.2e-9 m, a factor of 1.6 in steps between them)
_LADDER = (1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9, 2e-9, 1e-9,
           1e-10)

FAMILIES = (
    Family("DOP853, simplified n = 5", 5, False, "compiled", _LADDER),
    Family("exponential, simplified n = 5", 5, False, "exponential", _LADDER + (1e-11,)),
    Family("exponential, simplified n = 40", 40, False, "exponential", _LADDER + (1e-11,)),
    Family("DOP853, simplified n = 40", 40, False, "compiled", (1e-8,)),
    Family("exponential, full n = 5", 5, True, "exponential", _LADDER),
    Family("DOP853, full n = 5", 5, True, "compiled", (1e-8,)),
    Family("residual DOP853 (modes above 1000 rad/s quasi-static), simplified n = 40", 40,
           False, "residual", (1e-8,), (("residual_cutoff_rad_s", 1000.0),)),
)


def _describe(run: StiffRun | None) -> str:
    if run is None:
        return "none meets it"
    return f"{run.family}, rtol {run.rtol:.0e}: {run.wall_s * 1e3:.1f} ms"


def stiff_markdown(runs: list[StiffRun] | None = None) -> str:
    """The work-precision table of every family and the target ratios, as Markdown."""
    runs = fly_families(FAMILIES).runs if runs is None else runs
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
