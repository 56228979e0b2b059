"""Proof that the selector works: chosen model, estimated and true error, cost, speed-up.

Scenes are built from dimensionless groups on a beam with ρA = 1 kg/m, EI = 1 N·m², L = 1 m
(so γ = Ω√(ρAL⁴/EI) = Ω in rad/s): slenderness s = L/r sets EA = s² EI/L², the tip mass
ratio m_t/(ρAL) and hub radius ratio r0/L set the rest. Maneuvers use the paper's and Kane's
beams. True errors are measured against over-resolved references:

- spectra: the mesh route (simplified or full, as chosen), Richardson-extrapolated from
  NE = max(640, 2 × the chosen NE) and half of it (the other route when the assumed modes
  were chosen, the same route at least twice finer when the mesh was);
- maneuvers: assumed modes with twice the chosen n (at least 16) at rtol 1e-11 (the default
  integrator, whose agreement with DOP853 the tests hold to the tolerance).

Costs are wall times of this process on a shared machine: the ratios, not the seconds,
are the result. See docs/guide/accuracy.md.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from compare.scenes.beam_scene import PAPER_SCENE, Scene, amm_satellite
from compare.selection.records import ROUNDOFF_FLOOR, SelectionError

__all__ = ["ValidationRow", "validation_cases", "validate_selection", "case_rows",
           "validation_summary", "validation_markdown", "FREQUENCY_TOLERANCES", "TIP_TOLERANCES"]

FREQUENCY_TOLERANCES = (1e-3, 1e-6, 1e-9)
TIP_TOLERANCES = (1e-3, 1e-6)
REFERENCE_ELEMENTS = 640
LARGEST_ELEMENTS = 640
"""The fixed "largest model" of the spectra: the reference mesh without extrapolation."""


@dataclass(frozen=True)
class SpectralCase:
    """A dimensionless spectral scene."""

    name: str
    slenderness: float
    gamma: float
    tip_ratio: float
    hub_ratio: float
    plane: str
    model: str = "foam"
    count: int = 3

    def scene(self) -> Scene:
        """The beam with ρA = EI = L = 1 (SI)."""
        ea = self.slenderness**2
        return Scene(length=1.0, area=1.0, second_moment=1.0 / ea, density=1.0,
                     youngs_modulus=ea, hub_radius=self.hub_ratio, tip_mass=self.tip_ratio,
                     plane=self.plane, hub_inertia=None)


@dataclass(frozen=True)
class ManeuverCase:
    """A spin-up or torque slew of a published beam."""

    name: str
    scene: Scene
    kind: str
    rate_or_torque: float
    duration_s: float
    t_end_s: float
    model: str = "foam"


@dataclass(frozen=True)
class ValidationRow:
    """One (case, tolerance): what was chosen, how good it was and what it cost."""

    case: str
    kind: str
    plane: str
    tolerance: float
    chosen: str | None
    estimated_error: float | None
    true_error: float | None
    reference: str
    time_s: float
    largest_time_s: float | None
    paper_n5_time_s: float | None
    paper_n5_error: float | None
    note: str = ""

    @property
    def within_tolerance(self) -> bool | None:
        """True error within the tolerance (None when not answered)."""
        return None if self.true_error is None else self.true_error <= self.tolerance

    @property
    def estimate_ratio(self) -> float | None:
        """estimated / true, None when either is at the roundoff floor or missing."""
        if self.estimated_error is None or self.true_error is None:
            return None
        if self.true_error <= 10 * ROUNDOFF_FLOOR:
            return None
        return self.estimated_error / self.true_error


def validation_cases(quick: bool = False) -> tuple[list[SpectralCase], list[ManeuverCase]]:
    """The validation set: 16 spectral scenes and 6 maneuvers (quick: 3 and 1)."""
    spectral = [
        SpectralCase("slender-rest", 1000, 0.0, 0.0, 0.0, "in", "natural"),
        SpectralCase("slender-slow-in", 1000, 2.0, 0.0, 0.1, "in"),
        SpectralCase("slender-slow-out", 1000, 2.0, 0.0, 0.1, "out"),
        SpectralCase("slender-fast-out", 1000, 20.0, 0.0, 0.5, "out"),
        SpectralCase("slender-50-out", 1000, 50.0, 0.0, 0.0, "out"),
        SpectralCase("slender-50-in", 1000, 50.0, 0.0, 0.0, "in"),
        SpectralCase("medium-tip1-out", 200, 5.0, 1.0, 0.2, "out"),
        SpectralCase("medium-tip2-in", 200, 5.0, 2.0, 1.0, "in"),
        SpectralCase("medium-hub2-out", 200, 10.0, 0.0, 2.0, "out"),
        SpectralCase("medium-hub2-in", 200, 10.0, 0.5, 2.0, "in"),
        SpectralCase("stubby-rest-in", 20, 0.0, 0.0, 0.0, "in", "natural", count=4),
        SpectralCase("stubby-fast-in", 20, 8.0, 0.0, 0.25, "in", count=4),
        SpectralCase("stubby-fast-out", 20, 8.0, 0.0, 0.25, "out", count=4),
        SpectralCase("stubby-tip-out", 50, 30.0, 1.5, 0.5, "out"),
        SpectralCase("tlam-soft-in", 500, 2.5, 0.0, 0.0, "in", "tlam"),
        SpectralCase("tlam-out", 500, 15.0, 0.2, 1.5, "out", "tlam"),
    ]
    kane = Scene(length=8.0, area=7.2968e-5, second_moment=8.2189e-9, density=2766.7,
                 youngs_modulus=6.8952e10, hub_radius=0.0)
    heavy = Scene(**{**PAPER_SCENE.__dict__, "tip_mass": 1.0})
    maneuvers = [
        ManeuverCase("paper-spin-up", PAPER_SCENE, "spin-up", 1.0, 20.0, 30.0),
        ManeuverCase("kane-spin-up", kane, "spin-up", 4.0, 15.0, 20.0),
        ManeuverCase("paper-spin-up-tlam", PAPER_SCENE, "spin-up", 1.0, 20.0, 30.0, "tlam"),
        ManeuverCase("paper-torque", PAPER_SCENE, "torque-slew", 300.0, 15.0, 20.0),
        ManeuverCase("paper-torque-small", PAPER_SCENE, "torque-slew", 30.0, 15.0, 20.0),
        ManeuverCase("tip-mass-torque", heavy, "torque-slew", 100.0, 15.0, 20.0),
    ]
    if quick:
        return [spectral[2], spectral[6], spectral[12]], [maneuvers[0]]
    return spectral, maneuvers


def _fe_reference(scene: Scene, plane: str, model: str, omega: float, count: int,
                  elements: int = REFERENCE_ELEMENTS, full: bool = False):
    """Mesh eigenvalues Richardson-extrapolated from ``elements`` and half of them."""
    import fem_beam
    from compare.scenes.beam_scene import fe_beam

    beam = fe_beam(scene, plane)
    extra = {"full": True} if full else {}
    fine = np.asarray(fem_beam.frequencies(beam, omega, model, count, elements,
                                           **extra).eigenvalues_rad2_s2)
    coarse = np.asarray(fem_beam.frequencies(beam, omega, model, count, elements // 2,
                                             **extra).eigenvalues_rad2_s2)
    return fine + (fine - coarse) / 15.0


def _short(exc: Exception) -> str:
    """The reason of a refusal without the per-route details."""
    text = str(exc).split(" (amm:")[0].split(", and no full model")[0]
    return text.split(": ", 1)[-1] if "plane" in text.split(": ", 1)[0] else text


def _timed(function):
    start = time.perf_counter()
    value = function()
    return value, time.perf_counter() - start


def _spectral_rows(case: SpectralCase, tolerances) -> list[ValidationRow]:
    import amm
    import fem_beam
    from compare.scenes.beam_scene import fe_beam
    from compare.selection.assembly import forget_assemblies
    from compare.selection.spectral import relative_gap, select_spectrum

    scene = case.scene()
    omega, scale = case.gamma, 1.0  # EI/(ρA L⁴) = 1
    references = {}

    def reference_of(full: bool, chosen_elements: int) -> tuple[np.ndarray, str]:
        # at least twice the chosen mesh, so the reference is finer than what it checks
        elements = max(REFERENCE_ELEMENTS, 2 * math.ceil(chosen_elements))
        if (full, elements) not in references:
            references[full, elements] = _fe_reference(scene, case.plane, case.model, omega,
                                                       case.count, elements, full)
        label = f"fe NE={elements}{' full' if full else ''} Richardson"
        return references[full, elements], label

    reference_fe, _ = reference_of(False, 0)
    _, largest_time = _timed(lambda: fem_beam.frequencies(
        fe_beam(scene, case.plane), omega, case.model, case.count, LARGEST_ELEMENTS))
    satellite = amm_satellite(scene, case.plane, hub="prescribed")
    paper, paper_time = _timed(lambda: amm.frequencies(satellite, omega, case.model, modes=5))
    paper_error = relative_gap(paper.eigenvalues_rad2_s2[:case.count], reference_fe, scale)
    rows = []
    for tol in tolerances:
        try:
            # each tolerance timed as a single command pays it: from cold assemblies
            forget_assemblies()
            answer, spent = _timed(lambda t=tol: select_spectrum(
                scene, case.plane, "prescribed", case.model, [omega], case.count, t))
        except SelectionError as exc:
            rows.append(ValidationRow(case.name, "frequencies", case.plane, tol, None, None,
                                      None, "-", 0.0, largest_time, paper_time, paper_error,
                                      f"cannot meet: {_short(exc)}"))
            continue
        lam = np.asarray(answer.value["eigenvalues_rad2_s2"][0])
        chosen_elements = answer.model.size if answer.model.route == "fe" else 0
        reference, label = reference_of(answer.model.full, chosen_elements)
        rows.append(ValidationRow(
            case.name, "frequencies", case.plane, tol, answer.model.label(),
            answer.estimated_error, max(relative_gap(lam, reference, scale), 0.0), label,
            spent, largest_time, paper_time, paper_error,
            "axial field included" if answer.model.full else ""))
    return rows


def _maneuver_rows(case: ManeuverCase, tolerances) -> list[ValidationRow]:
    from amm.maneuvers import SpinUp, TorqueSlew
    from amm.simulation import simulate
    from compare.selection.maneuvers import SAMPLES, select_maneuver

    maneuver = (SpinUp(case.rate_or_torque, case.duration_s) if case.kind == "spin-up"
                else TorqueSlew(case.rate_or_torque, case.duration_s))
    satellite = amm_satellite(case.scene, "in", hub=maneuver.hub)

    def fly(n, full=False, rtol=1e-8):
        return simulate(satellite, maneuver, case.model, case.t_end_s, modes=n, full=full,
                        rtol=rtol, atol=1e-2 * rtol, samples=SAMPLES)

    fly(2)  # compile outside the timings
    largest, largest_time = _timed(lambda: fly(24))
    paper, paper_time = _timed(lambda: fly(5))
    rows = []
    references: dict = {}
    for tol in tolerances:
        try:
            answer, spent = _timed(lambda t=tol: select_maneuver(
                case.scene, maneuver, case.model, case.t_end_s, t, kind=case.kind))
        except SelectionError as exc:
            rows.append(ValidationRow(case.name, case.kind, "in", tol, None, None, None, "-",
                                      0.0, largest_time, paper_time, None,
                                      f"cannot meet: {_short(exc)}"))
            continue
        n_ref = min(max(2 * answer.model.size, 16), 32)
        key = (n_ref, answer.model.full)
        if key not in references:
            references[key] = fly(n_ref, answer.model.full, 1e-11)
        reference = references[key]
        tip = np.asarray(answer.value["tip_deflection_m"])
        if answer.units.startswith("s"):  # divergence: compare the divergence times
            true = abs(answer.value["summary"]["t_end_s"] - reference.t_stop_s)
            paper_error = abs(paper.t_stop_s - reference.t_stop_s)
            tolerance = answer.tolerance
        else:
            true = float(np.max(np.abs(tip - reference.tip_deflection_m)))
            paper_error = float(np.max(np.abs(paper.tip_deflection_m
                                              - reference.tip_deflection_m)))
            tolerance = tol
        rows.append(ValidationRow(
            case.name, case.kind, "in", tolerance, answer.model.label(),
            answer.estimated_error, true,
            f"amm n={n_ref}{' full' if answer.model.full else ''} rtol 1e-11", spent,
            largest_time, paper_time, paper_error,
            "diverges: error in s" if answer.units.startswith("s") else ""))
    _ = largest
    return rows


def case_rows(case: SpectralCase | ManeuverCase) -> list[ValidationRow]:
    """The rows of one validation case, at every tolerance of its kind."""
    if isinstance(case, SpectralCase):
        return _spectral_rows(case, FREQUENCY_TOLERANCES)
    return _maneuver_rows(case, TIP_TOLERANCES)


def validate_selection(quick: bool = False, progress=None) -> list[ValidationRow]:
    """Run the validation set; ``progress(name)`` is called before each case."""
    spectral, maneuvers = validation_cases(quick)
    rows: list[ValidationRow] = []
    for case in spectral + maneuvers:
        if progress:
            progress(case.name)
        rows += case_rows(case)
    return rows


def validation_summary(rows: list[ValidationRow]) -> dict:
    """Counts against the targets and the geometric-mean speed-up over the largest model."""
    answered = [r for r in rows if r.true_error is not None]
    ratios = [r.estimate_ratio for r in answered if r.estimate_ratio is not None]
    speedups = [r.largest_time_s / r.time_s for r in answered
                if r.largest_time_s and r.time_s > 0]
    return {
        "cases": len({r.case for r in rows}), "rows": len(rows), "answered": len(answered),
        "cannot_meet": len(rows) - len(answered),
        "within_tolerance": sum(bool(r.within_tolerance) for r in answered),
        "estimate_within_10x": sum(0.1 <= q <= 10 for q in ratios),
        "estimate_compared": len(ratios),
        "estimate_ratio_min": min(ratios) if ratios else None,
        "estimate_ratio_max": max(ratios) if ratios else None,
        "geometric_mean_speedup_vs_largest": (math.exp(sum(map(math.log, speedups))
                                              / len(speedups)) if speedups else None),
    }


def _e(value) -> str:
    return "-" if value is None else f"{value:.1e}"


def validation_markdown(rows: list[ValidationRow]) -> str:
    """The table and its summary as Markdown."""
    s = validation_summary(rows)
    lines = [
        "| case | kind | plane | tol | chosen | estimated | true | est/true | reference | "
        "time (s) | largest (s) | n=5 (s) | n=5 error | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ratio = r.estimate_ratio
        lines.append(
            f"| {r.case} | {r.kind} | {r.plane} | {r.tolerance:.0e} | {r.chosen or '-'} | "
            f"{_e(r.estimated_error)} | {_e(r.true_error)} | "
            f"{'-' if ratio is None else f'{ratio:.2f}'} | {r.reference} | {r.time_s:.3f} | "
            f"{'-' if r.largest_time_s is None else f'{r.largest_time_s:.3f}'} | "
            f"{'-' if r.paper_n5_time_s is None else f'{r.paper_n5_time_s:.3f}'} | "
            f"{_e(r.paper_n5_error)} | {r.note} |")
    speed = s["geometric_mean_speedup_vs_largest"]
    lines += ["", f"{s['cases']} scenes, {s['rows']} (scene, tolerance) rows: {s['answered']} "
              f"answered, {s['cannot_meet']} reported as cannot meet; true error within "
              f"tolerance in {s['within_tolerance']}/{s['answered']}; estimate within a "
              f"factor 10 of the true error in {s['estimate_within_10x']}/"
              f"{s['estimate_compared']} (ratio {_e(s['estimate_ratio_min'])} to "
              f"{_e(s['estimate_ratio_max'])}; rows at the 1e-12 floor not compared); "
              "geometric-mean speed-up over the fixed largest model "
              + ("-" if speed is None else f"{speed:.2f}x") + " (selection cost included)."]
    return "\n".join(lines)
