"""Wall time of the full model on the exponential integrator with and without the per-step
error control, and of DOP853 on the simplified n = 5 model (the speed issue's baseline), all in
one process, interleaved, best of ``REPEAT`` (``Trajectory.wall_s``: the integration only).
The bench's rtol ladder; tip errors from product_ladder.py. docs/theory/
exponential-integrator.md §Limits."""

import numpy as np
import product_ladder as P

from amm.simulation import simulate

REPEAT = 7
RTOLS = (1e-6, 1e-7, 1e-8, 1e-9, 1e-10)

if __name__ == "__main__":
    maneuver, t_end = P.CASES["slew300"]
    best = {}
    for _ in range(REPEAT):
        for rt in RTOLS:
            tr = simulate(P.SAT, maneuver, "foam", t_end, samples=401, rtol=rt,
                          atol=rt * 1e-2, method="compiled")
            key = ("DOP853 simplified", rt)
            best[key] = min(best.get(key, (np.inf,))[0], tr.wall_s), tr.steps
            for per_step in (False, True):
                P.with_control(per_step)
                tr = P.fly("slew300", rt)
                key = (f"full per_step={per_step}", rt)
                best[key] = min(best.get(key, (np.inf,))[0], tr.wall_s), tr.steps
    P.with_control(True)
    for (name, rt), (wall, steps) in sorted(best.items()):
        print(f"{name:22s} rtol {rt:.0e}: {steps:6d} steps {wall * 1e3:7.2f} ms "
              f"{wall / steps * 1e6:5.2f} µs/step")
