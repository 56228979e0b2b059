"""Influence of a local error in each component of the state at the end of the pulse (15 s)
on the tip over the coast (15–40 s). The state at 15 s comes from this method at rtol 1e-11;
each component is perturbed by 1e4 × its scale in the error norm at rtol 1e-8 (atol + rtol |y|,
atol = 1e-2 rtol) and flown with fixed steps of 2.5 ms next to the unperturbed state (the same
steps, so their errors cancel in the difference); printed: the max tip difference over the
coast divided by 1e4, per component. Not part of the package; docs/theory/
exponential-integrator.md §Limits. ``python influence.py [R_SCALE]``."""

import sys

import estimate as E
import frozen_spin as F
import numpy as np

if __name__ == "__main__":
    r_scale = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    T0 = F.CASE.period_s
    final = []
    E.run(1e-11, r_scale, t_out=np.array([0.0]), t_end=T0, final=final)
    z0 = final[0]
    sc = 1e-10 + 1e-8 * np.abs(z0)
    t_out = np.linspace(T0, F.T_END, 251)
    kw = dict(r_scale=r_scale, fixed=2.5e-3, t0=T0, t_out=t_out)
    base, _, _ = E.run(1e-8, y0=z0, **kw)
    names = [f"{b}[{i}]" for b, sl in E.BLOCKS.items() for i in range(sl.stop - sl.start)]
    for i in range(E.D):
        z = z0.copy()
        z[i] += 1e4 * sc[i]
        tip, _, _ = E.run(1e-8, y0=z, **kw)
        d = np.abs(tip - base)[1:] / 1e4
        print(f"R={r_scale} {names[i]:8s} |y| {abs(z0[i]):9.2e} sc {sc[i]:9.2e}: max tip "
              f"{d.max():9.2e} m per sc, at 40 s {d[-1]:9.2e}", flush=True)
