"""Work-precision ladders of error-norm and estimate variants (estimate.py) on the full model:
for each variant, steps and tip error at rtol 1e-6, 3e-7, …, 1e-9 (``RTOLS="…"`` to change
them), the cheapest run meeting 1e-7 m and 1e-8 m, and the steps read off the work-precision
curve (``curve_steps``). ``python ladder.py VARIANT ...``, the variants in ``VARIANTS``
(``influence`` reads ``influence.txt``, written by ``python influence.py > influence.txt``).
Several variants are diagnostics that no product could use (``oracle``, ``coast*``).
Measured results: docs/theory/exponential-integrator.md §Limits."""

import os
import re
import sys
import time

import estimate as E
import numpy as np

RTOLS = (1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9)
AX = np.zeros(E.D, dtype=bool)
AX[E.BLOCKS["q1"]] = AX[E.BLOCKS["u1"]] = True


# (a) the error norm's weights

def axial_factor(k):
    """The axial components' tolerance times k."""
    def scale(y, ynew, rtol, atol):
        return E.shipped_scale(y, ynew, rtol, atol) * np.where(AX, k, 1.0)
    return scale


def block_amplitude(y, ynew, rtol, atol):
    """Each block's tolerance from the block's largest entry (rtol × own amplitude)."""
    a = np.maximum(np.abs(y), np.abs(ynew))
    sc = np.empty_like(a)
    for sl in E.BLOCKS.values():
        sc[sl] = atol + rtol * a[sl].max()
    return sc


def only(*names):
    """The norm over the named blocks only."""
    keep = np.zeros(E.D, dtype=bool)
    for b in names:
        keep[E.BLOCKS[b]] = True

    def scale(y, ynew, rtol, atol):
        return np.where(keep, E.shipped_scale(y, ynew, rtol, atol), np.inf)
    return scale


def influence_scale(path="influence.txt"):
    """Each component's tolerance divided by its measured influence on the coast's tip
    (influence.py, relative to the largest): the norm of the error's effect on the tip."""
    infl = np.array([float(re.search(r"max tip\s+(\S+)", line)[1]) for line in open(path)])
    w = infl / infl.max()

    def scale(y, ynew, rtol, atol):
        return E.shipped_scale(y, ynew, rtol, atol) / w
    return scale


# (b) the estimate

def embedded_only(method, t, y, h, ynew, e1, e2):
    return (e1,)


def defect_only(method, t, y, h, ynew, e1, e2):
    return (e2,)


def mixed(k):
    """The embedded estimate times k, the defect as it is."""
    def est(method, t, y, h, ynew, e1, e2):
        return (k * e1, e2)
    return est


def doubling(method, t, y, h, ynew, e1, e2):
    """Step doubling: two half steps from the same state, Richardson for order 4."""
    stages = method.stages
    N1 = method.N(t, y)
    ym, Nm, _, _ = method.step(t, y, N1, h / 2)
    y2, _, _, _ = method.step(t + h / 2, ym, Nm, h / 2)
    method.coefficients(h)
    method.stages = stages
    return ((ynew - y2) * 16 / 15,)


def oracle(method, t, y, h, ynew, e1, e2):
    """The true local error (DOP853 at rtol 1e-12 from the same state): diagnostic only."""
    return (ynew - E.exact_step(t, y, h, method.r_scale),)


# (c) where the steps go

def coast_factor(k):
    """Diagnostic only: the coast (after the pulse) gets rtol / k."""
    def scale(y, ynew, rtol, atol):
        return E.shipped_scale(y, ynew, rtol, atol) / (k if E.COAST[0] else 1.0)
    return scale


def per_step(h0, defect=False, floor=0.0, embedded=1.0):
    """The estimates times max(h/h0, floor): an O(h⁵) quantity like the true local error
    (above h = floor × h0); ``embedded`` weighs the embedded estimate."""
    def est(method, t, y, h, ynew, e1, e2):
        f = max(h / h0, floor)
        return (e2 * f,) if defect else (embedded * e1 * f, e2 * f)
    return est


VARIANTS = {
    "shipped": {},
    "r0": dict(r_scale=0.0),
    "axial0.1": dict(scale=axial_factor(0.1)),
    "axial10": dict(scale=axial_factor(10.0)),
    "block": dict(scale=block_amplitude),
    "bending": dict(scale=only("q2", "u2")),
    "bendrate": dict(scale=only("q2", "u2", "rate")),
    "positions": dict(scale=only("q1", "q2")),
    "embedded": dict(estimate=embedded_only),
    "defect": dict(estimate=defect_only),
    "mixed0.1": dict(estimate=mixed(0.1)),
    "mixed0.3": dict(estimate=mixed(0.3)),
    "doubling": dict(estimate=doubling),
    "oracle": dict(estimate=oracle),
    "coast3": dict(scale=coast_factor(3.0)),
    "coast10": dict(scale=coast_factor(10.0)),
    "perstep_cap": dict(estimate=per_step(E.CAP)),
    "perstep_cap_o5": dict(estimate=per_step(E.CAP), order=5),
    "perstep_10ms_o5": dict(estimate=per_step(0.01), order=5),
    "defect_perstep_cap": dict(estimate=per_step(E.CAP, defect=True)),
    "perstep_10ms_o5_floor0.1": dict(estimate=per_step(0.01, floor=0.1), order=5),
    "perstep_10ms_o5_floor1": dict(estimate=per_step(0.01, floor=1.0), order=5),
    "perstep_10ms_o5_mixed0.3": dict(estimate=per_step(0.01, embedded=0.3), order=5),
    "perstep_10ms_o5_defect": dict(estimate=per_step(0.01, defect=True), order=5),
}


def curve_steps(rows, level):
    """Steps at ``level`` on the work-precision curve: log-log interpolation between the two
    runs of the ladder that bracket it (the lower envelope of error against steps)."""
    pts = sorted((s, e) for rt, s, rej, e in rows)
    env = []
    for s, e in pts:
        env.append((s, min([e] + [x for _, x in env])))
    for (s0, e0), (s1, e1) in zip(env, env[1:], strict=False):
        if e0 > level >= e1 and e1 < e0:
            w = np.log(e0 / level) / np.log(e0 / e1)
            return s0 * (s1 / s0) ** w
    return env[0][0] if env and env[0][1] <= level else float("nan")


def ladder(name, rtols=RTOLS):
    opts = dict(VARIANTS[name]) if name != "influence" else dict(scale=influence_scale())
    r = opts.get("r_scale", 1.0)
    rows = []
    for rt in rtols:
        t0 = time.process_time()
        tip, steps, rej = E.run(rt, **opts)
        err = E.tip_error(tip, r)
        rows.append((rt, steps, rej, err))
        print(f"{name} rtol {rt:.0e}: steps {steps} (+{rej}) tip error {err:.2e} "
              f"[{time.process_time() - t0:.0f}s]", flush=True)
    for level in (1e-7, 1e-8):
        ok = [s for rt, s, rej, e in rows if e <= level]
        print(f"{name} <= {level:.0e} m: {min(ok) if ok else 'none'} steps (ladder), "
              f"{curve_steps(rows, level):.0f} (curve)", flush=True)
    return rows


if __name__ == "__main__":
    rt = tuple(float(x) for x in os.environ.get("RTOLS", "").split()) or RTOLS
    for v in sys.argv[1:]:
        ladder(v, rt)
