"""Sweep throughput: cases per second of ``flexsat sweep`` against two loops in this process.

Every sweep case goes through the model selector, so its work is the selection (a ladder of
model sizes, each checked against a richer one, and the axial field's effect) plus the answer.
Two baselines are measured in the same run, with the compiled kernel already loaded:

- the *selected loop*: the single-case commands' own path, one case after the other
  (``flexsat frequencies --method amm`` / ``flexsat simulate`` without the printing) — the
  same work as the sweep, so its ratio is the sweep's own overhead or gain;
- the *fixed n = 5 loop*: one solve per case with five modes and no error estimate (what a
  sweep did before it reported its accuracy) — its ratio is the price of the estimate.

The sweep rows include everything a sweep does: journal, result table, summary and (for
processes) the pool start-up.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass

import numpy as np

__all__ = ["ThroughputRow", "throughput", "bench_markdown", "TORQUE_END_S"]

TORQUE_END_S = 40.0
"""End time of the benchmark's torque slews (s), ``flexsat simulate``'s default."""


@dataclass(frozen=True)
class ThroughputRow:
    """One way of running the same cases: wall time (s) and cases/s."""

    kind: str
    way: str
    cases: int
    wall_s: float

    @property
    def cases_per_s(self) -> float:
        """Throughput."""
        return self.cases / self.wall_s


def _fixed_loop(kind: str, values: np.ndarray) -> float:
    import amm
    from amm.maneuvers import TorqueSlew
    from amm.simulation import sweep
    from compare.sweeps.cases import SAMPLES

    start = time.perf_counter()
    if kind == "torque":
        sweep(amm.PAPER_SATELLITE, [TorqueSlew(float(v), 15.0) for v in values], model="foam",
              t_end_s=TORQUE_END_S, samples=SAMPLES)
    else:
        for v in values:
            amm.frequencies(amm.PAPER_SATELLITE, float(v), "foam")
    return time.perf_counter() - start


def _selected_loop(kind: str, values: np.ndarray) -> float:
    from amm.maneuvers import TorqueSlew
    from compare.scenes.beam_scene import PAPER_SCENE
    from compare.selection import commands
    from compare.selection.records import SelectionError

    start = time.perf_counter()
    for v in values:
        try:
            if kind == "torque":
                commands.maneuver_model(PAPER_SCENE, TorqueSlew(float(v), 15.0), "foam",
                                        TORQUE_END_S, atol_tip_m=None, modes=None,
                                        full=False)
            else:
                commands.frequencies_payload(PAPER_SCENE, "amm", None, "foam", float(v), 5,
                                             rtol=None, modes=None, elements=None, hub=None,
                                             full=False)
        except SelectionError:  # unanswered: the sweep records it, the loop goes on too
            pass
    return time.perf_counter() - start


def _sweep(kind: str, values: np.ndarray, workers: int) -> float:
    from compare.scenes.beam_scene import PAPER_SCENE
    from compare.sweeps.grid import Parameter
    from compare.sweeps.runner import SweepSpec, run_sweep

    name = "tau0" if kind == "torque" else "omega"
    spec = SweepSpec(kind, (Parameter(name, tuple(float(v) for v in values)),), PAPER_SCENE)
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        run_sweep(spec, f"{folder}/out", workers=workers, progress=False)
        return time.perf_counter() - start


def throughput(torque_cases: int = 8, frequency_cases: int = 100,
               repeat: int = 3) -> list[ThroughputRow]:
    """Best of ``repeat`` for each way, the ways interleaved so drift hits all alike."""
    from compare.sweeps.backends import default_workers

    workers = default_workers()
    rows = []
    for kind, count, grid_values in (
            ("torque", torque_cases, np.linspace(50.0, 500.0, torque_cases)),
            ("frequencies", frequency_cases, np.linspace(0.0, 5.0, frequency_cases))):
        _fixed_loop(kind, grid_values[:2])  # load the kernel and warm caches outside the timing
        ways = {"fixed n = 5 loop (no estimate)": lambda k=kind, g=grid_values: _fixed_loop(k, g),
                "selected loop": lambda k=kind, g=grid_values: _selected_loop(k, g),
                "sweep, 1 process": lambda k=kind, g=grid_values: _sweep(k, g, 1),
                f"sweep, {workers} processes": lambda k=kind, g=grid_values: _sweep(k, g,
                                                                                    workers)}
        best = {way: np.inf for way in ways}
        for _ in range(repeat):
            for way, run in ways.items():
                best[way] = min(best[way], run())
        rows += [ThroughputRow(kind, way, count, best[way]) for way in ways]
    return rows


def bench_markdown() -> str:
    """The throughput table as Markdown."""
    rows = throughput()
    lines = ["## Sweep throughput: cases/s against the selected and the fixed-n loops", "",
             f"Torque slews: τ0 on [50, 500] N·m, FOAM, 0–{TORQUE_END_S:g} s, 1001 samples, "
             "modes selected for 1e-6 m at the tip. Frequencies: AMM FOAM, five lowest, "
             "Ω on [0, 5] rad/s, modes selected for 1e-6 relative. The fixed loop is n = 5 "
             "with no estimate. Best of 3, interleaved.", "",
             "| cases | way | count | wall (s) | cases/s | vs selected loop | vs fixed loop |",
             "|---|---|---:|---:|---:|---:|---:|"]
    selected = {r.kind: r for r in rows if r.way == "selected loop"}
    fixed = {r.kind: r for r in rows if r.way.startswith("fixed")}
    for r in rows:
        lines.append(f"| {r.kind} | {r.way} | {r.cases} | {r.wall_s:.3f} | "
                     f"{r.cases_per_s:.1f} | {selected[r.kind].wall_s / r.wall_s:.2f}x | "
                     f"{fixed[r.kind].wall_s / r.wall_s:.3f}x |")
    return "\n".join(lines)
