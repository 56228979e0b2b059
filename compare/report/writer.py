"""``flexsat report``: every study, figure and data file in one folder, written whole or not
at all.

:func:`write_report` runs the Table II reconciliation, the claims (with the time responses of
Figs. 3–6), the FE ↔ AMM Campbell cross-check, the convergence / speed-vs-error studies, the
plant and the model-choice studies as tasks on two processes (:mod:`compare.report.sections`,
:mod:`compare.report.schedule`), each writing its figures and data into a temporary folder
beside ``out_dir``; then it writes ``REPORT.md`` and moves the folder into place.

Deterministic data (compared by the tests, reproducible run to run): ``table2.json``,
``claims.json``, ``converge.json``, ``crosscheck.json``, ``responses.json``, ``campbell.csv``,
``plant.json`` (Bode data, poles, DC gains, per-rev crossings), ``models.json`` (full model on
both routes, bases), ``responses/*.csv``. Wall times live only in ``converge_timings.json``,
``speed_vs_error.csv``, ``selection.json`` (the selection study's rows carry their times),
``run.json`` and the text of ``REPORT.md``.
"""

from __future__ import annotations

import os
import platform
import shutil
import time
from dataclasses import asdict, dataclass
from importlib import metadata
from pathlib import Path

from compare.output.files import to_json
from compare.output.progress import ProgressBar
from compare.output.provenance import provenance
from compare.report import markdown as md
from compare.report.folder import new_build_folder, prepare_target, swap_in, write_manifest
from compare.report.schedule import run_tasks
from compare.report.sections import (
    SECTION_ORDER,
    crosscheck_payload,
    report_tasks,
    responses_payload,
)
from compare.studies.settings import settings_for

__all__ = ["ReportSummary", "write_report", "DETERMINISTIC_FILES", "crosscheck_payload",
           "responses_payload"]

DETERMINISTIC_FILES = ("table2.json", "claims.json", "converge.json", "crosscheck.json",
                       "responses.json", "campbell.csv", "plant.json", "models.json")
"""Data files whose numbers do not depend on timing (the time-response CSVs also)."""

_PACKAGES = ("numpy", "scipy", "scikit-fem", "numba", "matplotlib")


@dataclass(frozen=True)
class ReportSummary:
    """What :func:`write_report` wrote.

    Attributes
    ----------
    out_dir : Path
        The report folder.
    files : tuple of str
        Paths relative to ``out_dir``, sorted.
    wall_s : float
        Total wall time (s).
    """

    out_dir: Path
    files: tuple[str, ...]
    wall_s: float


def _versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in _PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:  # pragma: no cover - all are dependencies
            versions[name] = "not installed"
    return versions


def _machine() -> dict:
    return {"platform": platform.platform(), "machine": platform.machine(),
            "processor": platform.processor(), "cpu_count": os.cpu_count()}


def _process_age_s() -> float | None:
    """Seconds since this process started (Python start-up and imports included), or None
    where /proc is not there."""
    try:
        stat = Path("/proc/self/stat").read_text()
        start_ticks = int(stat.rsplit(")", 1)[1].split()[19])
        uptime = float(Path("/proc/uptime").read_text().split()[0])
        return max(0.0, uptime - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return None


def write_report(out_dir: str | os.PathLike, quick: bool = False,
                 progress: bool | None = None) -> ReportSummary:
    """Run every study and write the report folder.

    Parameters
    ----------
    out_dir : str or PathLike
        The report folder: absent, empty or a previous report (anything else is refused, see
        :mod:`compare.report.folder`); replaced as a whole when the report is complete. Its
        parent must exist.
    quick : bool
        Fewer points, meshes and modes (same sections, same files); seconds instead of
        tens of seconds.
    progress : bool, optional
        Draw a progress bar on stderr; by default only when stderr is a terminal.

    Returns
    -------
    ReportSummary
    """
    start = time.perf_counter()
    before_start = _process_age_s()
    target = prepare_target(out_dir)
    settings = settings_for(quick)
    provenance()  # the git commit is looked up once, before the second process is forked
    tmp = new_build_folder(target)
    bar = None
    try:
        tasks = report_tasks(tmp, settings, quick)
        bar = ProgressBar(sum(t.ticks for t in tasks) + 2, enabled=progress)
        results, runs = run_tasks(tasks, bar)
        payloads, lines = {}, {}
        for name in SECTION_ORDER:
            payloads.update(results[name].payloads)
            lines.update(results[name].lines)
        for name, payload in payloads.items():
            (tmp / f"{name}.json").write_text(to_json(payload) + "\n")
        bar("data files")

        processes = 1 + max(r.process for r in runs.values())
        timings = {name: r.wall_s for name, r in runs.items()}
        timings["total"] = time.perf_counter() - start
        run = {"provenance": provenance(), "versions": _versions(), "machine": _machine(),
               "settings": asdict(settings), "timings_s": timings,
               "processes": processes,
               "process_start_to_report_s": (None if before_start is None
                                             else before_start + timings["total"]),
               "task_process": {name: r.process for name, r in runs.items()},
               "task_cpu_s": {name: r.cpu_s for name, r in runs.items()}}
        (tmp / "run.json").write_text(to_json(run) + "\n")
        text = ["# flexsat report", "",
                "Bai, Huang & Liu, *Dynamic Modeling and Simulation of a Flexible Satellite*, "
                "reproduced by two independent routes (assumed modes, finite elements). "
                + ("**Quick mode:** smaller studies than the full report. " if quick else "")
                + "Data: `table2.json`, `claims.json`, `converge.json` (times in "
                "`converge_timings.json`, `speed_vs_error.csv`), `crosscheck.json`, "
                "`campbell.csv`, `responses.json`, `responses/*.csv`, `plant.json`, "
                "`models.json`, `selection.json` (with times), `integrators.json` (with times), "
                "`run.json`.", ""]
        text += md.key_findings(payloads["table2"], payloads["claims"])
        for block in ("table2", "claims", "campbell", "convergence", "integrators", "responses",
                      "plant", "models"):
            text += lines[block]
        text += md.run_section(run)
        (tmp / "REPORT.md").write_text("\n".join(text), encoding="utf-8")
        bar("REPORT.md")
        written = write_manifest(tmp)
        swap_in(tmp, target, str(out_dir))
    finally:
        if bar is not None:
            bar.close()
        if tmp.exists():
            shutil.rmtree(tmp)
    return ReportSummary(target, written, time.perf_counter() - start)
