"""Maneuver benchmarks: the compiled integrator against solve_ivp scripts, stiff cases, sweeps.

Everything is measured in one run against baselines from the same run (best of several
repeats). Accuracy is the max tip-deflection difference at 401 sample times against a tight
run of the same model (rtol 1e-13 for n = 5, 1e-11 for the stiff cases).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numba as nb
import numpy as np

import amm
from amm import kernels
from amm._codes import I_VARIANT
from amm.basis import cantilever_modes
from amm.maneuvers import TorqueSlew
from amm.matrices import modal_matrices
from amm.simulation import _prepare, simulate, sweep
from compare.bench.maneuver_baselines import fly_baseline, lean_rhs, straightforward_rhs
from compare.bench.spin_up import spin_up_markdown
from compare.bench.stiff import stiff_markdown

__all__ = ["WorkPrecisionRow", "work_precision", "baseline_rows",
           "bench_markdown"]

CASE = TorqueSlew(300.0, 15.0)
T_END = 40.0
SAMPLES = 401


@dataclass(frozen=True)
class WorkPrecisionRow:
    """One run: what was flown and how, its tip error (m) against the reference, its cost."""

    label: str
    modes: int
    method: str
    setting: str
    tip_error_m: float
    steps: int
    evaluations: int
    wall_s: float

    @property
    def ns_per_evaluation(self) -> float:
        """Wall time per right-hand-side evaluation, integrator overhead included (ns)."""
        return self.wall_s / max(self.evaluations, 1) * 1e9


def _best(runs: int, **options):
    # this module measures DOP853 (the stiff section is compare.bench.stiff)
    options.setdefault("method", "compiled")
    best = None
    for _ in range(runs):
        trajectory = simulate(amm.PAPER_SATELLITE, CASE, "foam", T_END, samples=SAMPLES,
                              **options)
        if best is None or trajectory.wall_s < best.wall_s:
            best = trajectory
    return best


def _row(label, reference, trajectory, setting) -> WorkPrecisionRow:
    error = float(np.abs(trajectory.tip_deflection_m - reference.tip_deflection_m).max())
    return WorkPrecisionRow(label, trajectory.modes, trajectory.method, setting, error,
                            trajectory.steps, trajectory.evaluations, trajectory.wall_s)


def work_precision(rtols=(1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11),
                   repeat: int = 7) -> list[WorkPrecisionRow]:
    """Compiled DOP853 on the τ0 = 300 N·m FOAM slew, 0–40 s, n = 5 (best of ``repeat``)."""
    reference = simulate(amm.PAPER_SATELLITE, CASE, "foam", T_END, samples=SAMPLES, rtol=1e-13,
                         atol=1e-15)
    return [_row("simplified n = 5", reference, _best(repeat, rtol=r, atol=r * 1e-2),
                 f"rtol {r:.0e}") for r in rtols]


def baseline_rows(repeat: int = 3, compiled_repeat: int = 7) -> list[WorkPrecisionRow]:
    """The straightforward and the lean ``solve_ivp`` scripts against the compiled run, all at
    rtol 1e-8, atol 1e-10 on the same slew."""
    sat = amm.PAPER_SATELLITE
    reference = simulate(sat, CASE, "foam", T_END, samples=SAMPLES, rtol=1e-13, atol=1e-15)
    matrices = modal_matrices(sat, 5)
    tip2 = cantilever_modes(np.array([sat.length]), sat.length, 5)[0]
    t_out = np.linspace(0.0, T_END, SAMPLES)
    rows = []
    for label, build in (("solve_ivp, straightforward numpy RHS", straightforward_rhs),
                         ("solve_ivp, lean numpy RHS", lean_rhs)):
        run = fly_baseline(build(matrices, CASE.peak_torque_n_m, CASE.period_s), matrices, tip2,
                           T_END, t_out, 1e-8, 1e-10, repeat)
        error = float(np.abs(run.tip_deflection_m - reference.tip_deflection_m).max())
        rows.append(WorkPrecisionRow(label, 5, "scipy", "rtol 1e-08", error, run.steps,
                                     run.evaluations, run.wall_s))
    rows.append(_row("compiled DOP853, assumed-mode coordinates", reference,
                     _best(compiled_repeat, coordinates="assumed"), "rtol 1e-08"))
    rows.append(_row("compiled DOP853, modal coordinates (default)", reference,
                     _best(compiled_repeat), "rtol 1e-08"))
    return rows


@nb.njit  # not cached, compiled when the bench runs: nothing of it at import
def _rhs_loop(ys, out, ints, reals, ops, vecs, work, count):
    # as the integrators call it: the variant's own compiled entry through its address (a
    # call of kernels.rhs would add its dispatch, which no integrator runs)
    entry = kernels.variant_entry(ints[I_VARIANT])
    acc = 0.0
    for i in range(count):
        ys[0, 3] = 1e-3 * (i % 7)
        kernels.call_rhs(entry, 0.3, ys, 0, out, 0, ints, reals, ops, vecs, work)
        acc += out[0, 3]
    return acc


def kernel_ns_per_call(count: int = 200_000, repeat: int = 5,
                       coordinates: str = "modal") -> float:
    """The compiled right-hand side alone (simplified, n = 5, free hub), ns per call."""
    prepared, system = _prepare(amm.PAPER_SATELLITE, CASE, "foam", 5, "none",
                                coordinates=coordinates)
    ys = np.full((1, prepared.n_state), 0.01)
    out = np.zeros((1, prepared.n_state))
    work = np.zeros((kernels.WORK_ROWS, int(system[0][5])))
    _rhs_loop(ys, out, *system, work, 10)
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        _rhs_loop(ys, out, *system, work, count)
        best = min(best, time.perf_counter() - start)
    return best / count * 1e9


def _table(rows: list[WorkPrecisionRow]) -> list[str]:
    lines = ["| model | method | setting | tip error (m) | steps | RHS evaluations | wall (ms) "
             "| ns / evaluation |", "|---|---|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r.label} | {r.method} | {r.setting} | {r.tip_error_m:.1e} | "
                     f"{r.steps} | {r.evaluations} | {r.wall_s * 1e3:.1f} | "
                     f"{r.ns_per_evaluation:.0f} |")
    return lines


def bench_markdown() -> str:
    """All maneuver benchmarks as Markdown tables."""
    base = baseline_rows()
    compiled_run = base[-1]
    lines = ["## Compiled DOP853 against solve_ivp scripts: τ0 = 300 N·m FOAM slew, 0–40 s, "
             "n = 5, rtol 1e-8", "",
             "Tip error: max |v(L)| difference at 401 samples against a compiled run at rtol "
             "1e-13. Wall: best of 3 (scripts) and 7 (compiled) in this process.", ""]
    lines += _table(base)
    lines += ["", "| speed-up of the compiled run (modal) over | ratio |", "|---|---:|"]
    for row in base[:-1]:
        lines.append(f"| {row.label} | {row.wall_s / compiled_run.wall_s:.0f}x |")
    lines += ["", "Right-hand side against the integrator, per evaluation (n = 5, free hub). "
              "RHS: the compiled `rhs` alone in a compiled loop of 200 000 calls (best of 5). "
              "Integrator: the run's wall time per evaluation minus the RHS, i.e. the "
              "DOP853 stage combinations, error norm, dense output and checks.", "",
              "| coordinates | run (ns / evaluation) | RHS (ns / call) | integrator (ns / "
              "evaluation) | RHS / integrator |", "|---|---:|---:|---:|---:|"]
    for row, coordinates in ((base[-2], "assumed"), (base[-1], "modal")):
        kernel = kernel_ns_per_call(coordinates=coordinates)
        integrator = row.ns_per_evaluation - kernel
        lines.append(f"| {coordinates} | {row.ns_per_evaluation:.0f} | {kernel:.0f} | "
                     f"{integrator:.0f} | {kernel / integrator:.2f} |")
    lines += [""]
    lines += ["## Work-precision, compiled DOP853, n = 5", ""]
    lines += _table(work_precision())
    lines += ["", stiff_markdown(), "", spin_up_markdown()]

    taus = np.linspace(10.0, 300.0, 64)
    single = _best(5)
    batch = sweep(amm.PAPER_SATELLITE, [TorqueSlew(float(t), 15.0) for t in taus],
                  model="foam", t_end_s=T_END, samples=SAMPLES)
    per_case = float(np.mean([t.wall_s for t in batch]))
    lines += ["", "## Sweep: 64 torque amplitudes (10 … 300 N·m), FOAM, 0–40 s", "",
              "| runs | integration per case (ms) | single run (ms) | ratio |",
              "|---:|---:|---:|---:|",
              f"| {len(batch)} | {per_case * 1e3:.1f} | {single.wall_s * 1e3:.1f} | "
              f"{per_case / single.wall_s:.2f} |"]
    lines += _start_lines()
    return "\n".join(lines)


def _start_lines() -> list[str]:
    from compare.bench.compile_time import start_timing

    start = start_timing()
    kinds = ", ".join(f"{name}: {count}" for name, count in start.specializations.items())
    return ["", "## Start: every compiled maneuver path in a fresh process", "",
            "One short run of each path (DOP853: simplified modal and assumed-mode, full with "
            "the axial field integrated and quasi-static, residual; the exponential method: "
            "simplified and full; torque slew and spin-up) in a new process; CPU seconds "
            "(user + system). Cold: empty `NUMBA_CACHE_DIR` "
            "(best of 2); warm: the same cache again.", "",
            "| process | CPU (s) | × `python -c \"import numpy\"` |", "|---|---:|---:|",
            f"| cold (compiles every kernel) | {start.cold_cpu_s:.2f} | "
            f"{start.cold_over_numpy:.0f} |",
            f"| warm (numba's cache) | {start.warm_cpu_s:.2f} | "
            f"{start.warm_cpu_s / start.numpy_cpu_s:.0f} |",
            f"| `python -c \"import numpy\"` | {start.numpy_cpu_s:.2f} | 1 |", "",
            f"Specializations after all paths: {kinds} (one each).", ""]
