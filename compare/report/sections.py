"""The report as tasks: each computes one study, writes its figures and data files into the
build folder, and hands back its payloads and Markdown lines (small, picklable).

:func:`report_tasks` lists them for :func:`compare.report.schedule.run_tasks`; their costs are
single-threaded wall times measured on the 2-core development machine (full settings), used
only to queue the longest first. Studies that several sections show are computed once: the
convergence study's frequency and integrator halves run as two tasks and meet in a third,
and the selection study's spectral and maneuver cases run apart and meet in the models
section.

A new section is one more :class:`~compare.report.schedule.Task` in :func:`report_tasks`
(returning a :class:`Section`), its name in :data:`SECTION_ORDER` and its lines' place in
``compare.report.writer``; the two processes balance it with the rest by themselves.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

# every module a task needs is imported here, before the second process is forked, so that
# no module is imported twice (once in each process)
import amm.exponential  # noqa: F401 - the integrators section's stiff runs, in either process
import compare.output.campbell_plot  # noqa: F401 - used by plant_section in either process
import compare.plant.amm_route  # noqa: F401 - used by plant_section in either process
import compare.plant.fe_route  # noqa: F401 - used by plant_section in either process
import compare.plant.second_order  # noqa: F401 - used by plant_section in either process
import compare.selection.maneuvers  # noqa: F401 - used by case_rows in either process
import compare.selection.spectral  # noqa: F401 - used by case_rows in either process
from compare.output import plots
from compare.output.files import to_json
from compare.paper.claims import claims_payload, evaluate_claims
from compare.paper.responses import RESPONSE_COLUMNS, response_rows, run_responses
from compare.paper.table2 import reconcile_table2, table2_payload
from compare.report import figures as figs
from compare.report import markdown as md
from compare.report.integrators_section import (
    integrators_figure,
    integrators_lines,
    integrators_payload,
)
from compare.report.models_section import basis_study, cross_cases, models_layout
from compare.report.plant_section import plant_section
from compare.report.schedule import Task
from compare.selection.validation import case_rows, validation_cases
from compare.studies import full_model
from compare.studies.convergence import (
    ConvergenceStudy,
    assemble_study,
    converge_payload,
    frequency_points,
    study_steps,
    work_points,
)
from compare.studies.crosscheck import (
    CampbellComparison,
    ProjectionCheck,
    campbell_comparison,
    projection_check,
)
from compare.studies.integrators import REPORT_FAMILIES, fly_families
from compare.studies.settings import StudySettings

__all__ = ["Section", "report_tasks", "crosscheck_payload", "responses_payload",
           "SECTION_ORDER"]

Tick = Callable[[str], None]

SECTION_ORDER = ("paper", "campbell", "convergence", "integrators", "plant", "models")
"""The section tasks whose payloads and lines make ``REPORT.md`` (the blocks' order in the
text is the writer's)."""


@dataclass(frozen=True)
class Section:
    """What a section task hands back.

    Attributes
    ----------
    payloads : dict
        ``{file stem: payload}``, written as ``<stem>.json`` by the writer.
    lines : dict
        Named blocks of Markdown lines.
    files : tuple of str
        Files it wrote itself (relative to the build folder).
    """

    payloads: dict
    lines: dict
    files: tuple[str, ...] = ()


def crosscheck_payload(comparison: CampbellComparison, projection: ProjectionCheck) -> dict:
    """The cross-check's numbers: worst AMM − FE difference per model, n and mode; D vs K_g."""
    fe = comparison.fe[0]
    return {
        "campbell": {
            "omega_max_rad_s": float(fe.omega_rad_s[-1]), "points": int(fe.omega_rad_s.size),
            "fe_elements": fe.size, "fe_reduction_error": comparison.fe_reduction_error,
            "max_difference": [{"model": model, "modes": n,
                                "per_mode": [float(v) for v in diff.max(axis=0)]}
                               for (model, n), diff in sorted(comparison.differences.items())],
        },
        "projection": {"modes": projection.modes, "elements": list(projection.elements),
                       "gaps": {k: list(v) for k, v in projection.gaps.items()},
                       "orders": projection.orders},
    }


def responses_payload(responses) -> dict:
    """Each run's summary (``Trajectory.summary()``) without its wall time."""
    out = {}
    for r in responses:
        for model in ("foam", "tlam"):
            summary = r.run(model).summary()
            summary.pop("wall_s")
            out[f"{r.case.name}_{model}"] = summary
    return out


def _campbell_rows(comparison: CampbellComparison) -> list[list[str]]:
    rows = []
    for curve in comparison.fe + comparison.amm:
        for i, w in enumerate(curve.omega_rad_s):
            for k, lam in enumerate(curve.eigenvalues_rad2_s2[i], start=1):
                lam = float(lam)
                rows.append([curve.route, curve.model, str(curve.size), f"{w:.10g}", str(k),
                             f"{lam:.12g}",
                             f"{lam ** 0.5 / (2 * 3.141592653589793):.12g}" if lam >= 0 else "",
                             "" if lam >= 0 else f"{(-lam) ** 0.5:.12g}"])
    return rows


def _speed_rows(study: ConvergenceStudy) -> list[list[str]]:
    rows = [["amm", f"{p.omega_rad_s:g}", str(p.modes), f"{p.error:.6e}",
             f"{p.assemble_s:.6e}", f"{p.solve_s:.6e}", f"{p.assemble_s + p.solve_s:.6e}"]
            for p in study.amm]
    rows += [["fe", f"{p.omega_rad_s:g}", str(p.elements), f"{p.error:.6e}",
              f"{p.assemble_s:.6e}", f"{p.solve_s:.6e}", f"{p.assemble_s + p.solve_s:.6e}"]
             for p in study.fe]
    rows += [[f"integrator_{p.method}", "", f"{p.rtol:g}", f"{p.error_m:.6e}", "",
              f"{p.wall_s:.6e}", f"{p.wall_s:.6e}"] for p in study.work]
    return rows


def write_csv(path: Path, header, rows: list[list[str]]) -> None:
    """A plain CSV file (the values are already formatted)."""
    with open(path, "w", newline="", encoding="utf-8") as handle:
        handle.write(",".join(header) + "\n")
        handle.writelines(",".join(row) + "\n" for row in rows)


def _render(folder: Path, figures: dict, tick: Tick) -> None:
    for name, figure in figures.items():
        plots.save_figure(figure, folder / name)  # looked up here: tests replace it
        tick(name)


def _paper(folder: Path, tick: Tick) -> Section:
    table = reconcile_table2()
    tick("table II")
    responses = run_responses()
    tick("time responses")
    claims = evaluate_claims(responses)
    tick("claims")
    _render(folder, {
        "fig3_spin_up.png": figs.tip_response_figure(
            tuple(r for r in responses if r.case.name.startswith("spinup")),
            "Fig. 3: tip deflection during spin-ups"),
        "fig4_fig5_torque.png": figs.tip_response_figure(
            tuple(r for r in responses if r.case.name.startswith("torque")),
            "Figs. 4 and 5: tip deflection during torque slews"),
        "fig6_phase_plane.png": figs.phase_plane_figure(
            next(r for r in responses if r.case.name == "torque_300")),
    }, tick)
    (folder / "responses").mkdir(exist_ok=True)
    files = {}
    for r in responses:
        for model in ("foam", "tlam"):
            name = f"responses/{r.case.name}_{model}.csv"
            write_csv(folder / name, RESPONSE_COLUMNS, response_rows(r.run(model)))
            files[(r.case.name, model)] = name
    payloads = {"table2": table2_payload(table), "claims": claims_payload(claims),
                "responses": responses_payload(responses)}
    lines = {"table2": md.table2_section(payloads["table2"]),
             "claims": md.claims_section(payloads["claims"]),
             "responses": md.responses_section(
                 responses, {"Fig. 3": "fig3_spin_up.png", "Figs. 4 and 5": "fig4_fig5_torque.png",
                             "Fig. 6": "fig6_phase_plane.png"}, files)}
    return Section(payloads, lines, tuple(sorted(files.values())))


def _campbell(folder: Path, settings: StudySettings, tick: Tick) -> Section:
    comparison = campbell_comparison(settings=settings, tick=tick)
    projection = projection_check(settings=settings, tick=tick)
    _render(folder, {"campbell.png": figs.campbell_comparison_figure(comparison)}, tick)
    write_csv(folder / "campbell.csv", ("route", "model", "size", "omega_rad_s", "mode",
                                        "eigenvalue_rad2_s2", "frequency_hz",
                                        "growth_rate_1_s"), _campbell_rows(comparison))
    return Section({"crosscheck": crosscheck_payload(comparison, projection)},
                   {"campbell": md.campbell_section(comparison, projection, "campbell.png")})


def _convergence(folder: Path, settings: StudySettings, tick: Tick, points, work) -> Section:
    study = assemble_study(settings, points, work)
    converge = converge_payload(study=study)
    timings = converge.pop("timings")
    (folder / "converge_timings.json").write_text(to_json(timings) + "\n")
    write_csv(folder / "speed_vs_error.csv", ("study", "omega_rad_s", "size", "error",
                                              "assemble_s", "solve_s", "total_s"),
              _speed_rows(study))
    _render(folder, {"convergence_amm.png": figs.amm_convergence_figure(study),
                     "convergence_fe.png": figs.fe_convergence_figure(study),
                     "speed_vs_error.png": figs.speed_error_figure(study)}, tick)
    lines = (md.convergence_section(study, converge, ("convergence_amm.png",
                                                      "convergence_fe.png"))
             + md.speed_section(study, "speed_vs_error.png"))
    return Section({"converge": converge}, {"convergence": lines})


def _integrators(folder: Path, tick: Tick) -> Section:
    study = fly_families(REPORT_FAMILIES, repeat=3)
    tick("integrators: runs")
    _render(folder, {"integrators.png": integrators_figure(study)}, tick)
    return Section({"integrators": integrators_payload(study)},
                   {"integrators": integrators_lines(study, "integrators.png")})


def _plant(folder: Path, quick: bool, tick: Tick) -> Section:
    plant = plant_section(quick)
    tick("plant")
    _render(folder, plant.figures, tick)
    return Section({"plant": plant.payload}, {"plant": plant.lines})


def _models(quick: bool, tick: Tick, cross, correction, basis, spectral, maneuvers) -> Section:
    models = models_layout(quick, cross, correction, basis, spectral + maneuvers)
    tick("models")
    return Section({"models": models.payload, "selection": models.timed_payload},
                   {"models": models.lines})


def _ticked(label: str, run: Callable[[], object]) -> Callable[[Tick], object]:
    def task(tick: Tick) -> object:
        value = run()
        tick(label)
        return value

    return task


def report_tasks(folder: Path, settings: StudySettings, quick: bool) -> list[Task]:
    """The report's tasks (see :mod:`compare.report.schedule`); section tasks are named as in
    :data:`SECTION_ORDER` and return a :class:`Section`."""
    from PIL import Image

    Image.preinit()  # PIL's image plugins, loaded on the first PNG: once, before the fork
    spectral, maneuvers = validation_cases(quick=True)  # the report shows the quick subset
    work_ticks = len(settings.work_rtols_compiled) + len(settings.work_rtols_scipy)
    campbell_ticks = 2 + 2 * len(settings.campbell_modes) + len(settings.projection_elements)
    return [
        Task("paper", lambda tick: _paper(folder, tick), 0.8, 6),
        Task("campbell", lambda tick: _campbell(folder, settings, tick), 0.6,
             campbell_ticks + 1),
        Task("convergence.points",
             lambda tick: frequency_points(settings=settings, tick=tick), 2.3,
             study_steps(settings) - work_ticks),
        Task("convergence.work", lambda tick: work_points(settings=settings, tick=tick), 1.6,
             work_ticks),
        Task("convergence", lambda tick, points, work: _convergence(folder, settings, tick,
                                                                     points, work),
             0.6, 3, after=("convergence.points", "convergence.work")),
        Task("plant", lambda tick: _plant(folder, quick, tick), 0.8, 3),
        Task("integrators", lambda tick: _integrators(folder, tick), 1.6, 2),
        Task("models.cross", _ticked("full model cross-check", lambda: full_model
                                     .cross_check_rows(cross_cases(quick))), 1.8, 1),
        Task("models.correction", _ticked("full model correction",
                                          full_model.correction_rows), 0.2, 1),
        Task("models.basis", _ticked("bases", lambda: basis_study(quick)), 0.65, 1),
        Task("selection.spectral", _ticked("selection: spectra", lambda: [
            row for case in spectral for row in case_rows(case)]), 0.6, 1),
        Task("selection.maneuvers", _ticked("selection: maneuvers", lambda: [
            row for case in maneuvers for row in case_rows(case)]), 2.4, 1),
        Task("models", lambda tick, *parts: _models(quick, tick, *parts), 0.05, 1,
             after=("models.cross", "models.correction", "models.basis",
                    "selection.spectral", "selection.maneuvers")),
    ]
