"""Run a sweep into a folder: journal as cases finish, then one CSV table and a JSON summary.

Layout of the output folder::

    journal.jsonl   one line per finished case (the resume record)
    results.csv     one row per grid point, in grid order (written whole, atomically)
    summary.json    what was swept, how many cases ended how, wall time and cases/s
"""

from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass, field
from pathlib import Path

from compare.output.files import atomic_path, to_json, write_csv
from compare.output.progress import ProgressBar
from compare.scenes.beam_scene import Scene
from compare.sweeps import backends
from compare.sweeps.cases import Case, make_case
from compare.sweeps.grid import Parameter, case_defaults, grid
from compare.sweeps.journal import JOURNAL_NAME, Journal, read_journal

__all__ = ["SweepSpec", "SweepSummary", "plan", "run_sweep", "RESULTS_NAME", "SUMMARY_NAME",
           "WORKERS_PER_PROCESSOR"]

RESULTS_NAME = "results.csv"
NOT_MET_LISTED = 100
"""Case indices listed in ``summary.json`` → ``not_met_cases`` (the count is always whole)."""
SUMMARY_NAME = "summary.json"
WORKERS_PER_PROCESSOR = 4
"""Most worker processes per processor a local sweep starts: the cases are CPU-bound, so
more only share the same cores."""


@dataclass(frozen=True)
class SweepSpec:
    """What to sweep: the case kind and route, the base scene, and the varied parameters.

    ``full`` as in :class:`compare.sweeps.cases.Case`: None lets each case decide on the
    axial field, True builds it, False leaves it out (its effect measured).
    """

    kind: str
    parameters: tuple[Parameter, ...]
    scene: Scene
    scene_source: str | None = None
    model: str = "foam"
    method: str = "amm"
    full: bool | None = None
    count: int = 5
    settings: dict = field(default_factory=dict)
    rtol: float | None = None
    atol_tip_m: float | None = None


@dataclass(frozen=True)
class SweepSummary:
    """How a sweep run ended (the JSON summary as a dict, and the folder)."""

    out_dir: Path
    payload: dict


def _tolerances(spec: SweepSpec) -> dict:
    """``rtol`` / ``atol_tip_m`` of the spec, checked as the single-case commands check them."""
    from compare.scenes.parse import RTOL_RANGE

    if spec.kind == "frequencies":
        if spec.atol_tip_m is not None:
            raise ValueError("--atol-tip applies to maneuver sweeps (--kind torque or slew) "
                             "only; frequency cases take --rtol")
        if spec.rtol is None:
            return {}
        low, high = RTOL_RANGE
        if isinstance(spec.rtol, bool) or not low <= spec.rtol <= high:
            raise ValueError(f"--rtol must be in [{low:g}, {high:g}], got {spec.rtol!r}")
        return {"rtol": float(spec.rtol)}
    if spec.rtol is not None:
        raise ValueError("--rtol applies to --kind frequencies only; maneuver cases take "
                         "--atol-tip")
    if spec.atol_tip_m is None:
        return {}
    # as ``flexsat simulate``: no finer than round-off, no coarser than the beam; a sweep
    # over the length is held to its shortest beam
    lengths = [v for p in spec.parameters if p.name == "length" for v in p.values if v > 0]
    longest_allowed = min(lengths or [spec.scene.length])
    if isinstance(spec.atol_tip_m, bool) or not 1e-12 <= spec.atol_tip_m <= longest_allowed:
        raise ValueError(f"--atol-tip must be in [1e-12, {longest_allowed:g}] m, got "
                         f"{spec.atol_tip_m!r}")
    return {"atol_tip_m": float(spec.atol_tip_m)}


def _check_sizes(spec: SweepSpec, settings: dict) -> None:
    """An explicit model size must belong to the route that runs the cases."""
    given = {p.name for p in spec.parameters} | {k for k in ("modes", "elements")
                                                   if settings.get(k) is not None}
    if spec.method == "fe" and "modes" in given:
        raise ValueError("--param modes applies to --method amm only (the finite-element "
                         "route takes elements)")
    if spec.kind == "frequencies" and spec.method == "amm" and "elements" in given:
        raise ValueError("--param elements applies to --method fe only (the assumed-mode "
                         "route takes modes)")


def plan(spec: SweepSpec) -> list[Case]:
    """The cases of the grid, in grid order.

    Raises
    ------
    ValueError
        A tolerance out of range or for the wrong kind, or a model size for the other route.
    """
    settings = {**case_defaults(spec.kind), **spec.settings, **_tolerances(spec)}
    _check_sizes(spec, settings)
    return [make_case(i, spec.kind, spec.model, spec.method, spec.full, spec.count, spec.scene,
                      settings, point) for i, point in enumerate(grid(list(spec.parameters)))]


def _warm(spec: SweepSpec) -> None:
    """Load the route once here, before any worker is forked from us (they inherit it)."""
    import compare.selection.maneuvers
    import compare.selection.spectral  # noqa: F401 - the selection every case goes through

    if spec.kind == "frequencies":
        if spec.method == "fe":
            import compare.routes.fe_payloads  # noqa: F401 - scikit-fem and scipy, once
        return
    import amm
    from amm.maneuvers import TorqueSlew
    from amm.simulation import simulate

    # the selection flies the simplified and the full model (the axial field's effect)
    for full in {bool(spec.full), True}:
        simulate(amm.PAPER_SATELLITE, TorqueSlew(1.0, 1.0), "foam", 1e-3, full=full,
                 samples=2)


def _execute(pending: list[Case], backend: str, workers: int, scheduler: str | None):
    if backend == "dask":
        return backends.run_dask(pending, scheduler or "")
    if backend == "processes":
        return backends.run_processes(pending, workers)
    return backends.run_serial(pending)


def run_sweep(spec: SweepSpec, out_dir: str | Path, workers: int | None = None,
              scheduler: str | None = None, retry_failed: bool = False,
              progress: bool | None = None) -> SweepSummary:
    """Run the pending cases of ``spec`` and write ``results.csv`` and ``summary.json``.

    Parameters
    ----------
    spec : SweepSpec
    out_dir : str or Path
        Output folder; created if missing (its parent must exist). Cases already in its
        journal are not run again.
    workers : int, optional
        Worker processes; 1 runs in this process. Default: the processors available.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:port``): run the cases there instead.
    retry_failed : bool
        Run again the cases recorded with status ``error`` (default: keep their record;
        ``unanswered`` cases are kept: the same tolerance gives the same answer).
    progress : bool, optional
        Force the progress bar on or off (default: on a terminal only).

    Returns
    -------
    SweepSummary
    """
    if workers is None:
        # measured (flexsat bench sweep): with the model selection an assumed-mode frequency
        # case takes ~7 ms with the assemblies kept, and two processes run 1.6-1.8x one on
        # 100-400 cases (it used to be a sub-millisecond fixed solve, cheaper in this process
        # than a pool's overhead)
        workers = backends.default_workers()
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"--workers must be an integer >= 1, got {workers!r}")
    most = WORKERS_PER_PROCESSOR * backends.default_workers()
    if workers > most:
        # a forking pool starts every worker at once: --workers 1000000 forked until the
        # machine ran out of processes
        raise ValueError(f"--workers must be in [1, {most}] ({WORKERS_PER_PROCESSOR} per "
                         f"processor this process may use), got {workers}")
    cases = plan(spec)
    out = Path(out_dir)
    if not out.parent.is_dir():
        raise ValueError(f"--out: {str(out.parent)!r} is not a folder" if out.parent.exists()
                         else f"--out: folder {str(out.parent)!r} does not exist")
    created = not out.exists()
    out.mkdir(exist_ok=True)
    done = read_journal(out)
    wanted = {c.key for c in cases}
    pending = [c for c in cases if c.key not in done
               or (retry_failed and done[c.key]["status"] == "error")]
    backend = "dask" if scheduler else ("processes" if workers > 1 and len(pending) > 1
                                        else "serial")
    start = time.perf_counter()
    if pending and backend != "dask":
        _warm(spec)
    bar = ProgressBar(max(1, len(pending)), enabled=progress)
    journaled = 0
    try:
        with Journal(out) as journal:
            try:
                for records in _execute(pending, backend, workers, scheduler):
                    for record in records:
                        journal.append(record)
                        journaled += 1
                        done[record["key"]] = record
                        bar(f"case {record['index']} {record['status']}")
            finally:
                bar.close()
    except BaseException:
        if created and not journaled:  # e.g. an unreachable scheduler: leave no empty folder
            (out / JOURNAL_NAME).unlink(missing_ok=True)
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    wall = time.perf_counter() - start
    records = [dict(done[c.key], index=c.index, varied=c.varied) for c in cases]
    _write_table(out / RESULTS_NAME, spec, records)
    payload = _summary(spec, cases, records, len(pending), wall, backend, workers, scheduler)
    payload["journal_records_not_in_grid"] = len(set(done) - wanted)
    with atomic_path(out / SUMMARY_NAME) as tmp:
        tmp.write_text(to_json(payload) + "\n")
    return SweepSummary(out, payload)


def _write_table(path: Path, spec: SweepSpec, records: list[dict]) -> None:
    names = [p.name for p in spec.parameters]
    columns: list[str] = []
    for record in records:
        columns += [k for k in record["result"] if k not in columns]
    header = ["case", *names, "status", *columns, "note", "wall_s", "key"]
    rows = [[r["index"], *(r["varied"][n] for n in names), r["status"],
             *(r["result"].get(k) for k in columns), r["note"], r["wall_s"], r["key"]]
            for r in records]
    write_csv(path, header, rows)


def _summary(spec: SweepSpec, cases: list[Case], records: list[dict], ran: int, wall: float,
             backend: str, workers: int, scheduler: str | None) -> dict:
    statuses: dict[str, int] = {}
    for record in records:
        statuses[record["status"]] = statuses.get(record["status"], 0) + 1
    errors = [{"case": r["index"], "varied": r["varied"], "status": r["status"],
               "error": r["note"]}
              for r in records if r["status"] in ("error", "unanswered")]
    # answers whose total estimated error exceeds their tolerance (an explicit model too
    # small, or the simplified model leaving out an axial field that matters)
    answered = sum(1 for r in records if r["result"].get("met") is not None)
    not_met = [r for r in records if r["result"].get("met") is False]
    by_left_out = [r for r in not_met if _discretization_met(r["result"])]
    return {
        "kind": spec.kind, "model": spec.model, "method": spec.method, "full": spec.full,
        "count": spec.count if spec.kind == "frequencies" else None,
        "scene": spec.scene_source or "paper (Table I)",
        "parameters": {p.name: list(p.values) for p in spec.parameters},
        "settings": {k: v for k, v in (cases[0].settings if cases else {}).items()
                     if k not in {p.name for p in spec.parameters}},
        "cases": len(cases), "statuses": statuses,
        "answered": answered, "not_met": len(not_met),
        "not_met_by_left_out": len(by_left_out),
        "not_met_cases": [r["index"] for r in not_met[:NOT_MET_LISTED]],
        "ran_now": ran, "skipped_finished": len(cases) - ran,
        "backend": backend, "workers": None if backend == "dask" else workers,
        "scheduler": scheduler,
        "wall_s": wall, "cases_per_s": ran / wall if ran and wall > 0 else None,
        "errors": errors,
        "files": {"table": RESULTS_NAME, "journal": JOURNAL_NAME},
    }


def _discretization_met(result: dict) -> bool:
    """Whether the discretization estimate alone is within the tolerance (so what is left
    out, the axial field of the simplified model, is what misses it)."""
    for key, value in result.items():
        if key.startswith("estimated_error_"):
            tolerance = result.get("tolerance_" + key.removeprefix("estimated_error_"))
            return value is not None and tolerance is not None and value <= tolerance
    return False
