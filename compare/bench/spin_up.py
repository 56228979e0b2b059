"""Work-precision of a fast spin-up: the exponential method in pieces split about the spin rate.

The paper's beam spun to 20 rad/s in 20 s and coasting to 25 s (FOAM, simplified model,
n = 5 and 40), flown at several tolerances by DOP853 and by the exponential method — as
shipped (the ramp in bands of θ̇², each split about its own rate, the coast about the final
rate: :func:`amm.simulation._spin_plan`) and, as the baseline measured in the same run, with
every piece split about the structure at rest, as before the pieces. Tip error: max |v(L)|
difference at 201 samples against DOP853 at rtol 1e-11 on the same model
(docs/theory/exponential-integrator.md, "Spinning: splits about the spin rate").
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

import amm
from amm import simulation
from amm.maneuvers import SpinUp

__all__ = ["SpinRun", "fly_spin_up", "spin_up_markdown", "CASE"]

CASE = SpinUp(20.0, 20.0)
T_END_S = 25.0
SAMPLES = 201
_RTOLS = (1e-6, 1e-7, 1e-8)


@dataclass(frozen=True)
class SpinRun:
    """One run: integrator and split, n, rtol; tip error (m) against the reference; cost
    (``wall_s`` the integration, ``setup_s`` the preparation: matrices and splits)."""

    label: str
    modes: int
    rtol: float
    tip_error_m: float
    steps: int
    wall_s: float
    setup_s: float = 0.0


def _fly(modes: int, rtol: float, method: str, spin_splits: bool = True):
    return simulation.simulate(amm.PAPER_SATELLITE, CASE, "foam", T_END_S, modes=modes,
                               samples=SAMPLES, rtol=rtol, atol=rtol * 1e-2, method=method,
                               spin_splits=spin_splits)


def _setup_s(modes: int, method: str, spin_splits: bool, repeat: int) -> float:
    """Best time of the run's preparation (matrices, the splits: an eigen-solve each)."""
    best = np.inf
    for _ in range(max(repeat, 3)):
        start = time.perf_counter()
        simulation._prepare(amm.PAPER_SATELLITE, CASE, "foam", modes, "none", method=method,
                            spin_splits=spin_splits)
        best = min(best, time.perf_counter() - start)
    return float(best)


def fly_spin_up(modes_list=(5, 40), rtols=_RTOLS, repeat: int = 3) -> list[SpinRun]:
    """Every integrator at every tolerance, best wall of ``repeat`` (DOP853 at n = 40, bound
    by stability, once and at the middle tolerance only), with the preparation's time."""
    runs = []
    for modes in modes_list:
        reference = _fly(modes, 1e-11, "compiled")
        for label, method, rest in (("DOP853", "compiled", False),
                                    ("exponential, about rest", "exponential", True),
                                    ("exponential, in pieces", "exponential", False)):
            stiff = method == "compiled" and modes > 10
            setup = _setup_s(modes, method, not rest, repeat)
            for rtol in (rtols[len(rtols) // 2],) if stiff else rtols:
                best = None
                for _ in range(1 if stiff else repeat):
                    run = _fly(modes, rtol, method, spin_splits=not rest)
                    if best is None or run.wall_s < best.wall_s:
                        best = run
                error = float(np.max(np.abs(best.tip_deflection_m
                                            - reference.tip_deflection_m)))
                runs.append(SpinRun(label, modes, rtol, error, best.steps, best.wall_s,
                                    setup))
    return runs


def spin_up_markdown(runs: list[SpinRun] | None = None) -> str:
    """The work-precision table and, per n and tolerance, pieces against about rest."""
    runs = fly_spin_up() if runs is None else runs
    lines = ["## Fast spin-up: splits about the spin rate", "",
             "FOAM, simplified model, spun to 20 rad/s in 20 s, 0–25 s. Tip error: max |v(L)| "
             "difference at 201 samples against DOP853 at rtol 1e-11 on the same model. "
             "Wall: best of 3 (DOP853 at n = 40, bound by stability: 1). "
             "\"About rest\": the same runs with every piece split about the structure at "
             "rest (the baseline, in this run).", "",
             "| integrator | n | rtol | tip error (m) | steps | wall (ms) | set-up (ms) |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for r in runs:
        lines.append(f"| {r.label} | {r.modes} | {r.rtol:.0e} | {r.tip_error_m:.1e} | "
                     f"{r.steps} | {r.wall_s * 1e3:.1f} | {r.setup_s * 1e3:.1f} |")
    lines += ["", "Wall: the integration; set-up: the run's preparation (the matrices and, in "
              "pieces, a split of each piece: an eigen-solve each), best of 3.", "",
              "| n | rtol | steps, about rest / in pieces | wall, about rest / in pieces | "
              "wall + set-up, about rest / in pieces |", "|---:|---:|---:|---:|---:|"]
    by = {(r.label, r.modes, r.rtol): r for r in runs}
    for r in runs:
        if r.label != "exponential, in pieces":
            continue
        rest = by[("exponential, about rest", r.modes, r.rtol)]
        lines.append(f"| {r.modes} | {r.rtol:.0e} | {rest.steps / r.steps:.1f}x | "
                     f"{rest.wall_s / r.wall_s:.1f}x | "
                     f"{(rest.wall_s + rest.setup_s) / (r.wall_s + r.setup_s):.1f}x |")
    return "\n".join(lines)
