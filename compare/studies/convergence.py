"""Convergence and speed against error: AMM in n, FE in NE, the integrators in tolerance.

Every point carries its measured wall time next to its error, so the same data draw both the
convergence plots and the speed-vs-error plots. Errors are deterministic; times are not, and
:func:`converge_payload` keeps them under a separate ``timings`` key.

- AMM: FOAM frequencies (prescribed hub, simplified) with n = 1 … N cantilever modes, error
  ``max_k |f_k/f_k,ref − 1|`` over the modes k <= min(n, 5), against FE on the reference mesh.
  Time: the assembly of the modal matrices plus the eigen-solve.
- FE: five lowest frequencies on log-spaced meshes, against the analytic cantilever values at
  Ω = 0 (``amm.cantilever_roots``, an independent root finder) and against the reference mesh
  at spin. Time: assembly (uncached) plus the eigen-solve. The observed order is the log-log
  slope on the asymptotic part (errors between 100× the floor and 1e-3); the floor is the
  smallest error reached, where round-off stops the h⁴ decrease.
- Integrators: the τ0 = 300 N·m FOAM slew with the compiled DOP853 and scipy's ``solve_ivp``
  DOP853 at several tolerances, error ``max_t |tip − tip_ref|`` against a compiled run at a
  much tighter tolerance. Time: the integration alone (``Trajectory.wall_s``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import amm
import fem_beam
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate
from compare.scenes.beam_scene import PAPER_SCENE, Scene, amm_satellite, fe_beam
from compare.studies.background import start_in_background
from compare.studies.settings import FULL, StudySettings, Tick, best_time, settings_for
from fem_beam.modal import frequencies_on
from fem_beam.operators import build_operators

__all__ = ["AmmPoint", "FePoint", "ObservedRate", "WorkPoint", "ConvergenceStudy",
           "convergence_study", "converge_payload", "FrequencyPoints", "WorkPoints",
           "frequency_points", "work_points", "assemble_study", "converge_text", "observed_order",
           "study_steps", "ASYMPTOTIC_CEILING", "FLOOR_MULTIPLE", "ROUND_OFF_EXCESS", "COUNT"]

COUNT = 5
"""Modes compared (those of Table II)."""
ASYMPTOTIC_CEILING = 1e-3
"""Errors above this are pre-asymptotic (the fifth mode barely resolved) and not fitted."""
FLOOR_MULTIPLE = 100.0
"""Errors below this multiple of the floor are round-off dominated and not fitted."""
ROUND_OFF_EXCESS = 10.0
"""A point this many times above the fitted rate's prediction has left the asymptotic range."""


@dataclass(frozen=True)
class AmmPoint:
    """AMM FOAM with ``modes`` assumed modes at one spin: error and time."""

    modes: int
    omega_rad_s: float
    error: float
    assemble_s: float
    solve_s: float


@dataclass(frozen=True)
class FePoint:
    """FE on ``elements`` elements at one spin: error, against what, and time."""

    elements: int
    omega_rad_s: float
    model: str
    reference: str
    error: float
    assemble_s: float
    solve_s: float


@dataclass(frozen=True)
class ObservedRate:
    """Observed algebraic rate of a study at one spin.

    Attributes
    ----------
    route : {"fe", "amm"}
        Sizes are elements NE (FE) or assumed modes n (AMM).
    omega_rad_s : float
        Spin.
    slope : float or None
        Log-log slope of error against size on the asymptotic part; None with fewer than two
        asymptotic points.
    fitted : tuple of int
        The sizes fitted: errors in ``[FLOOR_MULTIPLE · floor, ASYMPTOTIC_CEILING]``, no size
        beyond the smallest error (see :func:`observed_order` for the floor).
    smallest : float
        Smallest error reached.
    smallest_at : int
        Where.
    floor_reached : bool
        Whether some size beyond the fitted ones lies more than ``ROUND_OFF_EXCESS`` times
        above the fitted line, or every point is within ``FLOOR_MULTIPLE`` of the floor: the
        error has stopped following the rate (round-off, or the reference's own error).
    """

    route: str
    omega_rad_s: float
    slope: float | None
    fitted: tuple[int, ...]
    smallest: float
    smallest_at: int
    floor_reached: bool


@dataclass(frozen=True)
class WorkPoint:
    """One integrator run: tip error against the reference, time and steps."""

    method: str
    rtol: float
    error_m: float
    wall_s: float
    steps: int
    evaluations: int


@dataclass(frozen=True)
class ConvergenceStudy:
    """All three studies and the settings they ran with."""

    settings: StudySettings
    amm: tuple[AmmPoint, ...]
    fe: tuple[FePoint, ...]
    fe_orders: tuple[ObservedRate, ...]
    amm_orders: tuple[ObservedRate, ...]
    work: tuple[WorkPoint, ...]
    reference_wall_s: float


def _relative_error(values_rad2_s2: np.ndarray, reference_rad2_s2: np.ndarray) -> float:
    k = min(len(values_rad2_s2), len(reference_rad2_s2))
    return float(np.max(np.abs(np.sqrt(values_rad2_s2[:k] / reference_rad2_s2[:k]) - 1)))


def _reference(beam: fem_beam.Beam, omegas, elements: int) -> dict[float, np.ndarray]:
    ops = build_operators(beam, elements)  # uncached: not kept in fem_beam's cache
    return {w: frequencies_on(ops, w, "foam", COUNT).eigenvalues_rad2_s2 for w in omegas}


def _amm_points(satellite, settings, reference, tick) -> list[AmmPoint]:
    points = []
    for n in range(1, settings.amm_max_modes + 1):
        assemble_s, matrices = best_time(
            lambda n=n: amm.modal_matrices(satellite, n, axial=False), settings.repeat)
        for w in settings.amm_omegas_rad_s:
            solve_s, result = best_time(
                lambda w=w, m=matrices: amm.frequencies_from_matrices(m, float(w), "foam"),
                settings.repeat)
            points.append(AmmPoint(n, float(w),
                                   _relative_error(result.eigenvalues_rad2_s2, reference[w]),
                                   assemble_s, solve_s))
        if tick:
            tick(f"amm n={n}")
    return points


def _fe_points(beam, settings, reference, tick) -> list[FePoint]:
    analytic = amm.cantilever_roots(COUNT) ** 4 * beam.frequency_scale_rad2_s2
    points = []
    for ne in settings.fe_elements:
        assemble_s, ops = best_time(lambda ne=ne: build_operators(beam, ne),
                                    settings.repeat)
        for w in settings.fe_omegas_rad_s:
            model = "natural" if w == 0 else "foam"
            solve_s, result = best_time(lambda w=w, model=model, ops=ops: frequencies_on(
                ops, float(w), model, COUNT), settings.repeat)
            target = analytic if w == 0 else reference[w]
            points.append(FePoint(
                ne, float(w), model,
                "analytic" if w == 0 else f"FE NE={settings.reference_elements}",
                _relative_error(result.eigenvalues_rad2_s2, target), assemble_s, solve_s))
        if tick:
            tick(f"fe NE={ne}")
    return points


def observed_order(sizes, errors, route: str = "fe", omega_rad_s: float = 0.0,
                   floor: float | None = None) -> ObservedRate:
    """Log-log slope of error against size on the asymptotic part, and whether a floor shows.

    Parameters
    ----------
    sizes, errors : sequence
        Increasing sizes (NE or n) and their errors.
    route : {"fe", "amm"}
        Label of the result.
    omega_rad_s : float
        Label of the result (rad/s).
    floor : float, optional
        Error level below which points are not trusted. Default: the smallest error if a
        larger size has a larger error (the floor shows), else none.

    Returns
    -------
    ObservedRate

    Examples
    --------
    >>> ne = [10, 20, 40, 80, 160]
    >>> rate = observed_order(ne, [1e-4 * (10 / n) ** 4 for n in ne])
    >>> round(rate.slope, 6), rate.fitted, rate.floor_reached
    (-4.0, (10, 20, 40, 80, 160), False)
    >>> rising = [1e-4 * (10 / n) ** 4 for n in ne] + [1e-8]
    >>> observed_order(ne + [320], rising).floor_reached
    True
    """
    size, err = np.asarray(sizes, dtype=float), np.asarray(errors, dtype=float)
    at = int(np.argmin(err))
    if floor is not None:
        level = float(floor)
    else:  # a floor shows only where the error stops falling; none seen, none assumed
        level = float(err[at]) if at < err.size - 1 else 0.0
    use = (err <= ASYMPTOTIC_CEILING) & (err >= FLOOR_MULTIPLE * level) & (size <= size[at])
    fitted = tuple(int(n) for n in size[use])
    slope, reached = None, False
    if use.sum() >= 2:
        slope, intercept = (float(v) for v in np.polyfit(np.log(size[use]), np.log(err[use]), 1))
        beyond = size > size[use].max()
        predicted = np.exp(intercept + slope * np.log(size[beyond]))
        reached = bool(np.any(err[beyond] > ROUND_OFF_EXCESS * predicted))
    elif np.all(err < FLOOR_MULTIPLE * level):
        reached = True  # every point is already at the floor
    return ObservedRate(route, float(omega_rad_s), slope, fitted, float(err[at]), int(size[at]),
                        reached)


def _work_points(satellite, settings, tick) -> tuple[list[WorkPoint], float]:
    slew = TorqueSlew(300.0, 15.0)

    def run(method: str, rtol: float):
        return simulate(satellite, slew, "foam", t_end_s=settings.work_t_end_s, rtol=rtol,
                        atol=rtol * 1e-2, samples=settings.work_samples, method=method)

    reference = run("compiled", settings.work_reference_rtol)
    points = []
    for method, rtols in (("compiled", settings.work_rtols_compiled),
                          ("scipy", settings.work_rtols_scipy)):
        for rtol in rtols:
            trajectory = run(method, rtol)
            error = float(np.max(np.abs(trajectory.tip_deflection_m
                                        - reference.tip_deflection_m)))
            points.append(WorkPoint(method, rtol, error, trajectory.wall_s, trajectory.steps,
                                    trajectory.evaluations))
            if tick:
                tick(f"{method} rtol={rtol:g}")
    return points, reference.wall_s


def _finish_work_points(pending, satellite, settings: StudySettings, tick: Tick | None):
    if pending is None:
        return _work_points(satellite, settings, tick)
    work, reference_wall = pending.result()
    if tick:
        for point in work:
            tick(f"{point.method} rtol={point.rtol:g}")
    return work, reference_wall


@dataclass(frozen=True)
class FrequencyPoints:
    """The AMM and FE halves of the study (everything but the integrator runs)."""

    amm: tuple[AmmPoint, ...]
    fe: tuple[FePoint, ...]
    fe_orders: tuple[ObservedRate, ...]
    amm_orders: tuple[ObservedRate, ...]


@dataclass(frozen=True)
class WorkPoints:
    """The integrator half of the study."""

    work: tuple[WorkPoint, ...]
    reference_wall_s: float


def frequency_points(scene: Scene = PAPER_SCENE, settings: StudySettings = FULL,
                     tick: Tick | None = None) -> FrequencyPoints:
    """The AMM and FE convergence points against the FE reference mesh, and their rates.

    Ticks ``1 + amm_max_modes + len(fe_elements)`` times (reference, each n, each mesh).
    """
    beam, satellite = fe_beam(scene), amm_satellite(scene)
    spins = sorted(set(settings.amm_omegas_rad_s) | set(settings.fe_omegas_rad_s))
    reference = _reference(beam, spins, settings.reference_elements)
    if tick:
        tick("fe reference")
    amm_points = _amm_points(satellite, settings, reference, tick)
    fe_points = _fe_points(beam, settings, reference, tick)
    orders = tuple(observed_order([p.elements for p in fe_points if p.omega_rad_s == w],
                                  [p.error for p in fe_points if p.omega_rad_s == w],
                                  "fe", w) for w in settings.fe_omegas_rad_s)
    # the FE reference is trusted down to the smallest error the FE study reached
    trusted = max(o.smallest for o in orders)
    amm_orders = tuple(observed_order(
        [p.modes for p in amm_points if p.omega_rad_s == w and p.modes >= COUNT],
        [p.error for p in amm_points if p.omega_rad_s == w and p.modes >= COUNT],
        "amm", w, floor=trusted) for w in settings.amm_omegas_rad_s)
    return FrequencyPoints(tuple(amm_points), tuple(fe_points), orders, amm_orders)


def work_points(scene: Scene = PAPER_SCENE, settings: StudySettings = FULL,
                tick: Tick | None = None) -> WorkPoints:
    """The integrators' work-precision runs; ticks once per tolerance."""
    work, reference_wall = _work_points(amm_satellite(scene), settings, tick)
    return WorkPoints(tuple(work), reference_wall)


def assemble_study(settings: StudySettings, points: FrequencyPoints,
                   work: WorkPoints) -> ConvergenceStudy:
    """The study from its two halves (computed apart, e.g. in two processes)."""
    return ConvergenceStudy(settings, points.amm, points.fe, points.fe_orders,
                            points.amm_orders, work.work, work.reference_wall_s)


def convergence_study(scene: Scene = PAPER_SCENE, settings: StudySettings = FULL,
                      tick: Tick | None = None) -> ConvergenceStudy:
    """Run the AMM, FE and integrator studies.

    Parameters
    ----------
    scene : Scene
        The structure (default: Table I).
    settings : StudySettings
        Sizes (``FULL`` or ``QUICK``).
    tick : callable, optional
        Called after each unit of work (see :func:`study_steps`).

    Returns
    -------
    ConvergenceStudy
    """
    satellite = amm_satellite(scene)
    # the integrator runs overlap the FE and AMM points in a second process when there is a
    # second processor; each side stays single-threaded
    pending_work = start_in_background(_work_points, satellite, settings, None)
    points = frequency_points(scene, settings, tick)
    work, reference_wall = _finish_work_points(pending_work, satellite, settings, tick)
    return assemble_study(settings, points, WorkPoints(tuple(work), reference_wall))


def study_steps(settings: StudySettings) -> int:
    """How many times :func:`convergence_study` calls ``tick``."""
    return (1 + settings.amm_max_modes + len(settings.fe_elements)
            + len(settings.work_rtols_compiled) + len(settings.work_rtols_scipy))


def _rate(rate: ObservedRate) -> dict:
    return {"omega_rad_s": rate.omega_rad_s, "slope": rate.slope, "fitted": list(rate.fitted),
            "smallest": rate.smallest, "smallest_at": rate.smallest_at,
            "floor_reached": rate.floor_reached}


def converge_payload(quick: bool = False, study: ConvergenceStudy | None = None) -> dict:
    """``flexsat converge --json``: errors by study, wall times apart under ``timings``.

    Parameters
    ----------
    quick : bool
        Run the quick settings (ignored when ``study`` is given).
    study : ConvergenceStudy, optional
        An already computed study.

    Returns
    -------
    dict
        ``settings``, ``amm`` (modes, omega_rad_s, error), ``fe`` (elements, omega_rad_s,
        model, reference, error), ``fe_order`` and ``amm_order`` (omega_rad_s, slope, fitted
        sizes, smallest error, where, floor_reached),
        ``integrators`` (method, rtol, error_m, steps, evaluations) and
        ``timings`` with the same points' wall times (s) in the same order.
    """
    study = convergence_study(settings=settings_for(quick)) if study is None else study
    s = study.settings
    return {
        "settings": {"name": s.name, "amm_max_modes": s.amm_max_modes,
                     "amm_omegas_rad_s": list(s.amm_omegas_rad_s),
                     "fe_elements": list(s.fe_elements),
                     "fe_omegas_rad_s": list(s.fe_omegas_rad_s),
                     "reference_elements": s.reference_elements,
                     "asymptotic_ceiling": ASYMPTOTIC_CEILING, "floor_multiple": FLOOR_MULTIPLE,
                     "work_reference_rtol": s.work_reference_rtol,
                     "work_maneuver": "FOAM torque slew tau0 = 300 N m, T = 15 s",
                     "work_t_end_s": s.work_t_end_s, "work_samples": s.work_samples},
        "amm": [{"modes": p.modes, "omega_rad_s": p.omega_rad_s, "error": p.error}
                for p in study.amm],
        "fe": [{"elements": p.elements, "omega_rad_s": p.omega_rad_s, "model": p.model,
                "reference": p.reference, "error": p.error} for p in study.fe],
        "fe_order": [_rate(o) for o in study.fe_orders],
        "amm_order": [_rate(o) for o in study.amm_orders],
        "integrators": [{"method": p.method, "rtol": p.rtol, "error_m": p.error_m,
                         "steps": p.steps, "evaluations": p.evaluations} for p in study.work],
        "timings": {
            "amm": [{"modes": p.modes, "omega_rad_s": p.omega_rad_s,
                     "assemble_s": p.assemble_s, "solve_s": p.solve_s} for p in study.amm],
            "fe": [{"elements": p.elements, "omega_rad_s": p.omega_rad_s,
                    "assemble_s": p.assemble_s, "solve_s": p.solve_s} for p in study.fe],
            "integrators": [{"method": p.method, "rtol": p.rtol, "wall_s": p.wall_s}
                            for p in study.work],
            "integrator_reference_wall_s": study.reference_wall_s,
        },
    }


def _rate_line(rate: dict, size: str) -> str:
    slope = "n/a" if rate["slope"] is None else f"{rate['slope']:.2f}"
    fitted = (f"{size} = {rate['fitted'][0]}..{rate['fitted'][-1]}" if rate["fitted"]
              else "no asymptotic points")
    # a floor is where the error stops falling: round-off, or the reference's own error
    floor = ("floor reached: round-off or the reference's error" if rate["floor_reached"]
             else "no floor yet")
    return (f"  Omega = {rate['omega_rad_s']:g}: log-log slope {slope} ({fitted}); smallest "
            f"error {rate['smallest']:.1e} at {size} = {rate['smallest_at']} ({floor})")


def converge_text(payload: dict) -> str:
    """Readable form of :func:`converge_payload` (``flexsat converge``)."""
    s = payload["settings"]
    omegas = s["amm_omegas_rad_s"]
    lines = [f"AMM FOAM: worst relative frequency error of modes 1..min(n, {COUNT}) vs FE "
             f"NE={s['reference_elements']}",
             "   n  " + "  ".join(f"{f'Omega={w:g}':>10}" for w in omegas)]
    by_n: dict[int, dict[float, float]] = {}
    for p in payload["amm"]:
        by_n.setdefault(p["modes"], {})[p["omega_rad_s"]] = p["error"]
    for n, row in by_n.items():
        lines.append(f"{n:>4}  " + "  ".join(f"{row[w]:10.2e}" for w in omegas))
    lines += [_rate_line(o, "n") for o in payload["amm_order"]]
    times = {(t["elements"], t["omega_rad_s"]): t for t in payload["timings"]["fe"]}
    lines += ["", "FE: worst relative error of the five lowest frequencies (time = assembly "
                  "+ solve)",
              f"{'NE':>6}  {'Omega':>6}  {'model':<8}{'reference':<14}{'error':>10}  "
              f"{'time (ms)':>9}"]
    for p in payload["fe"]:
        t = times[(p["elements"], p["omega_rad_s"])]
        lines.append(f"{p['elements']:>6}  {p['omega_rad_s']:6g}  {p['model']:<8}"
                     f"{p['reference']:<14}{p['error']:10.2e}  "
                     f"{(t['assemble_s'] + t['solve_s']) * 1e3:9.1f}")
    lines += [_rate_line(o, "NE") for o in payload["fe_order"]]
    wall = {(t["method"], t["rtol"]): t["wall_s"] for t in payload["timings"]["integrators"]}
    lines += ["", f"Integrators on the {s['work_maneuver']}, 0-{s['work_t_end_s']:g} s: max "
                  f"tip error vs compiled rtol={s['work_reference_rtol']:g}",
              f"{'method':<10}{'rtol':>8}  {'error (m)':>10}  {'steps':>7}  {'time (ms)':>9}"]
    for p in payload["integrators"]:
        lines.append(f"{p['method']:<10}{p['rtol']:8.0e}  {p['error_m']:10.2e}  "
                     f"{p['steps']:>7}  {wall[(p['method'], p['rtol'])] * 1e3:9.1f}")
    return "\n".join(lines)
