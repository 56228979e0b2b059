"""The shipped full model on the exponential integrator, with and without the per-step error
control (amm.exponential.ModalSplit.per_step), in one process: steps and tip error against
DOP853 at rtol 1e-11 at a ladder of rtol, the cheapest run meeting 1e-7 and 1e-8 m, and the
same read off the work-precision curve (ladder.curve_steps). ``python product_ladder.py
[CASE ...]`` with CASE in ``CASES``. docs/theory/exponential-integrator.md §Limits."""

import dataclasses
import sys

import numpy as np
from ladder import curve_steps

import amm
import amm.exponential as exponential
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import simulate

SAT = amm.PAPER_SATELLITE
CASES = {"slew300": (TorqueSlew(300.0, 15.0), 40.0), "slew50": (TorqueSlew(50.0, 15.0), 40.0),
         "spinup2": (SpinUp(2.0, 15.0), 40.0), "spinup1": (SpinUp(1.0, 15.0), 30.0)}
RTOLS = (1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10)
_rest_split = exponential.rest_split


def with_control(per_step):
    def rest_split(*args, **kwargs):
        split = _rest_split(*args, **kwargs)
        return dataclasses.replace(split, per_step=per_step and split.per_step)
    exponential.rest_split = rest_split


def fly(case, rtol, samples=401):
    maneuver, t_end = CASES[case]
    return simulate(SAT, maneuver, "foam", t_end, full=True, samples=samples, rtol=rtol,
                    atol=rtol * 1e-2, method="exponential")


if __name__ == "__main__":
    for case in sys.argv[1:] or ["slew300"]:
        maneuver, t_end = CASES[case]
        ref = simulate(SAT, maneuver, "foam", t_end, full=True, samples=401, rtol=1e-11,
                       atol=1e-13, method="compiled").tip_deflection_m
        for per_step in (False, True):
            with_control(per_step)
            rows = []
            for rt in RTOLS:
                tr = fly(case, rt)
                err = float(np.abs(tr.tip_deflection_m - ref).max())
                rows.append((rt, tr.steps, tr.rejected, err))
                print(f"{case} per_step={per_step} rtol {rt:.0e}: steps {tr.steps} "
                      f"(+{tr.rejected}) tip error {err:.2e} ({err / rt:.1f} rtol)", flush=True)
            for level in (1e-7, 1e-8, 1e-9):
                ok = [s for rt, s, rej, e in rows if e <= level]
                print(f"{case} per_step={per_step} <= {level:.0e} m: "
                      f"{min(ok) if ok else 'none'} (ladder), {curve_steps(rows, level):.0f} "
                      f"(curve)", flush=True)
    exponential.rest_split = _rest_split
