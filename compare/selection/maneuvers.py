"""Maneuvers (spin-up, torque slew) with the fewest assumed modes meeting a tip tolerance.

The tip deflection is compared, sample by sample, between n modes and a richer n' = n +
max(2, n/4); the smallest n whose worst difference is within ``SAFETY · atol`` answers, and
that difference is its estimated error (modes above n are dropped, the n' run bounds what they
carry). With a tip body the error converges as n^-3 only and the difference is extrapolated
to the tail (:func:`tail_factor`). The integrator's own tolerance is set three orders below
the tip tolerance relative to the beam length, so time stepping does not mask the modal
truncation. The axial field is measured with the smallest basis (full against simplified,
n = 2) and built only when it changes the tip by more than the tolerance allows.
"""

from __future__ import annotations

import math
import time

import numpy as np

from compare.scenes.beam_scene import Scene, amm_satellite
from compare.selection.records import (
    Answer,
    LeftOut,
    ModelRecord,
    RunFailedError,
    SelectionError,
)
from compare.selection.spectral import SAFETY

__all__ = ["select_maneuver", "integrator_rtol", "MAX_MANEUVER_MODES", "richer_modes",
           "DIVERGENCE_TIME_RTOL", "SAMPLES"]

MAX_MANEUVER_MODES = 40
"""Largest n flown (its richer check has 50 modes). Above the paper's few modes the
exponential integrator flies them at a cost set by accuracy, not by the fastest mode: the
full model at n = 40 and 50 costs 0.8 and 1.2 s a run at the selector's rtol 1e-10 on the
paper's slew; a tip body's algebraic convergence is what needs them."""

DIVERGENCE_TIME_RTOL = 0.01
"""A diverging run is answered by its divergence time, to this relative tolerance."""

SAMPLES = 1001
_LADDER = (2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 32, 40)


def richer_modes(n: int) -> int:
    """The basis each n is checked against."""
    return n + max(2, n // 4)


def integrator_rtol(atol_tip_m: float, length_m: float) -> float:
    """Integrator relative tolerance for a tip tolerance: 1e-3 atol/L, within [1e-12, 1e-8]
    (both integrators' tip error is at most ~L · rtol: docs/guide/maneuvers.md)."""
    return min(1e-8, max(1e-12, 1e-3 * atol_tip_m / length_m))


def _fly(satellite, maneuver, model, t_end, n, full, rtol, max_steps=None):
    from amm.simulation import simulate

    budget = {} if max_steps is None else {"max_steps": max_steps}
    return simulate(satellite, maneuver, model, t_end, modes=n, full=full, rtol=rtol,
                    atol=1e-2 * rtol, samples=SAMPLES, **budget)


def _first_rung(start_modes: int | None) -> int:
    """Index of the ladder rung a climb starts from: the largest rung <= ``start_modes``."""
    if start_modes is None:
        return 0
    if isinstance(start_modes, bool) or not isinstance(start_modes, (int, np.integer)) \
            or start_modes < 1:
        raise ValueError(f"start_modes must be an integer >= 1, got {start_modes!r}")
    return max(i for i, n in enumerate(_LADDER) if n <= max(start_modes, _LADDER[0]))


TAIL_ORDER = 3.0
"""Algebraic order e(n) ~ n^-p the tip error of n modes converges at with a tip body: the
clamped-free modes miss the shear a tip mass puts on the free end, and with the heaviest
shipped tip mass (scenes/heavy_tip_mass.toml) the tip error falls as n^-3.0 from n = 20 to 40
(against n = 80)."""

TAIL_ORDER_ROTARY = 1.0
"""The same with a tip rotary inertia: the modes miss the moment it puts on the free end, and
the tip error falls as n^-1 (heavy_tip_mass with a 10 kg·m² tip body: the gaps to n = 80 at
n = 30, 40, 60 fall in the ratios 1/n gives to 2 %; the same with the tip mass 0.5 m off
the end)."""

TAIL_BUDGET = 0.9
"""Share of the tolerance the extrapolated tail and the axial field left out may fill
together; the rest is for the printed run's integrator (docs/guide/maneuvers.md)."""


def tail_factor(n: int, scene: Scene) -> float:
    """How much the tip error of n modes may exceed its gap to n' = richer(n).

    The gap d = |e(n) - e(n')| misses the error n' itself still carries. Without a tip body
    the clamped-free modes meet the free end's conditions and the tip error falls fast: the
    gap was measured at 0.6-1 of the error (the selector's SAFETY covers that), factor 1. A
    tip mass loads the free end with a shear the modes cannot carry and the error falls as
    n^-3 (:data:`TAIL_ORDER`): e(n) = d / (1 - (n/n')^p), 1.95 at n' = 1.25 n, where the gap
    alone was measured at half the error of n = 14 ... 24 modes; a tip rotary inertia or a tip
    mass off the beam's end loads it with a moment too and the order drops to 1
    (:data:`TAIL_ORDER_ROTARY`: 5 at 1.25 n).
    """
    if scene.tip_rotary_inertia > 0.0 or (scene.tip_mass > 0.0 and scene.tip_offset != 0.0):
        order = TAIL_ORDER_ROTARY
    elif scene.tip_mass > 0.0:
        order = TAIL_ORDER
    else:
        return 1.0
    return 1.0 / (1.0 - (n / richer_modes(n)) ** order)


def _difference(a, b) -> float:
    if a.status != "ok" or b.status != "ok":
        if a.status == b.status == "diverged":
            return abs(a.t_stop_s - b.t_stop_s)
        return math.inf
    return float(np.max(np.abs(a.tip_deflection_m - b.tip_deflection_m)))


def select_maneuver(scene: Scene, maneuver, model: str, t_end_s: float, atol_tip_m: float,
                    *, modes: int | None = None, full: bool | None = None,
                    kind: str = "spin-up", measure_axial: bool = True,
                    max_steps: int | None = None,
                    start_modes: int | None = None) -> Answer:
    """Fly ``maneuver`` with the fewest modes whose tip deflection is within ``atol_tip_m``.

    Parameters
    ----------
    scene : Scene
    maneuver : amm.maneuvers.SpinUp or TorqueSlew
    model : {"foam", "tlam"}
    t_end_s : float
        End time (s).
    atol_tip_m : float
        Absolute tolerance of the tip deflection at every sample time (m).
    modes, full : optional
        Explicit choices; they win (the n' estimate is still made). ``full=None`` lets the
        selector decide on the axial field.
    kind : str
        Analysis name used in messages.
    measure_axial : bool
        With ``full=False``: still measure the axial field's effect (n = 2) and report it.
    max_steps : int, optional
        Step budget of each run (amm's default when None).
    start_modes : int, optional
        Where the ladder starts (a sweep passes the n of the case before; default its
        bottom, n = 2). From a rung that meets the tolerance the ladder steps down while
        the rung below meets it too, from one that does not it climbs, so the answer is the
        fewest n meeting the tolerance whenever the estimates fall with n along the ladder,
        as measured (docs/guide/sweeps.md); only the cost changes. A run above the answer
        that fails or exceeds its budget hands the choice back to the climb from n = 2.

    Returns
    -------
    Answer
        ``value`` holds the trajectory summary and the sampled tip deflection; a run that
        diverges is answered by its divergence time (estimated error in s).

    Raises
    ------
    SelectionError
        When n = MAX_MANEUVER_MODES does not meet the tolerance, or a run fails.
    amm.simulation.StepBudgetError
        When a run would need more steps than its budget (refused before it starts).
    """
    start = time.perf_counter()
    first = _first_rung(start_modes)
    satellite = amm_satellite(scene, "in", hub=maneuver.hub)
    rtol = integrator_rtol(atol_tip_m, scene.length)
    runs: dict[tuple[int, bool], object] = {}

    def fly(n: int, use_full: bool):
        # a run refused up front for its step budget raises amm's StepBudgetError (a
        # ValueError: the request is too long); one that fails on the way cannot answer
        if (n, use_full) not in runs:
            run = _fly(satellite, maneuver, model, t_end_s, n, use_full, rtol, max_steps)
            if run.status == "failed":
                raise RunFailedError(f"{kind}: the run with n = {n}"
                                     f"{' (full model)' if use_full else ''} failed: "
                                     f"{run.stop_reason}")
            runs[n, use_full] = run
        return runs[n, use_full]

    left_out: list[LeftOut] = []
    budget: dict = {}
    use_full = bool(full)
    notes: list[str] = []
    if full is not True and scene.axial_known and (full is None or measure_axial):
        with_axial, without = fly(2, True), fly(2, False)
        effect = _difference(with_axial, without)
        if with_axial.status == without.status == "diverged":
            # both diverge: the axial field matters only if it moves the divergence time
            limit = SAFETY * DIVERGENCE_TIME_RTOL * without.t_stop_s
            effect = 0.0 if effect <= limit else math.inf
        if full is None and effect > SAFETY * atol_tip_m:
            use_full = True
            notes.append(f"axial field included: it changes the tip by {effect:.1e} m at n = 2")
        elif math.isfinite(effect):
            bound = f" <= {SAFETY:g} atol" if full is None else " (simplified model asked for)"
            left_out.append(LeftOut("axial field (full model)", effect,
                                    f"measured at n = 2: full against simplified changes the "
                                    f"tip by {effect:.1e} m{bound}"))
            budget["axial_field"] = effect
        else:
            left_out.append(LeftOut("axial field (full model)", None,
                                    "simplified model asked for; with the axial field the run "
                                    "ends differently (one diverges, the other does not)"))
            budget["axial_field"] = None  # unbounded: the answer cannot be called met
    elif not scene.axial_known:
        left_out.append(LeftOut("axial field (full model)", None,
                                "the scene gives no axial stiffness: inextensible beam"))

    def rung(n: int) -> tuple[bool, float, bool]:
        estimate = _difference(fly(n, use_full), fly(richer_modes(n), use_full))
        diverged = runs[n, use_full].status == "diverged"
        if diverged:
            return (estimate <= DIVERGENCE_TIME_RTOL * runs[n, use_full].t_stop_s, estimate,
                    True)
        meets = estimate <= SAFETY * atol_tip_m
        if math.isfinite(estimate):
            # the gap to n' misses what n' itself carries: extrapolate the tail; the axial
            # field counts when the selector left it out, not when it was asked to (no n
            # brings that part down)
            estimate *= tail_factor(n, scene)
            axial = (budget.get("axial_field") or 0.0) if full is None else 0.0
            meets = meets and estimate + axial <= TAIL_BUDGET * atol_tip_m
        return meets, estimate, False

    def climb(i: int) -> tuple[int | None, float, bool]:
        """The ladder from rung ``i``: (n, estimate, diverged) of the answer, n None when
        even the top rung misses the tolerance (its estimate then)."""
        meets, estimate, diverged = rung(_LADDER[i])
        if meets:
            # started above the bottom: step down while the rung below meets it too
            while i > 0:
                lower = rung(_LADDER[i - 1])
                if not lower[0]:
                    break
                i, (meets, estimate, diverged) = i - 1, lower
            return _LADDER[i], estimate, diverged
        for n in _LADDER[i + 1:]:
            meets, estimate, diverged = rung(n)
            if meets:
                return n, estimate, diverged
        return None, estimate, diverged

    if modes is not None:
        _, estimate, diverged = rung(modes)
        chosen = (modes, estimate, diverged)
    elif first == 0:
        chosen = climb(0)
    else:
        try:
            chosen = climb(first)
        except (SelectionError, ValueError):
            # a started ladder may fly rungs above the answer that the climb from n = 2
            # never needs: when one of those runs fails or exceeds its step budget, the climb
            # from the bottom decides (reusing the runs made)
            chosen = climb(0)
    n, estimate, diverged = chosen
    if n is None:
        raise SelectionError(f"{kind}: n = {MAX_MANEUVER_MODES} modes leave the tip an "
                             f"estimated {estimate:.3g} m off (their gap to n = "
                             f"{richer_modes(_LADDER[-1])} extrapolated at order "
                             f"{TAIL_ORDER:g}), above what atol_tip_m {atol_tip_m:g} "
                             "allows")
    trajectory = runs[n, use_full]
    left_out.append(LeftOut(f"bending modes above n = {n}", None if diverged else estimate,
                            f"dropped; the n = {richer_modes(n)} run bounds what they carry"))
    if maneuver.hub == "prescribed":
        left_out.append(LeftOut("hub rotation", None, "the spin-up prescribes the hub rate"))
    left_out.append(LeftOut("out-of-plane bending", None, "not excited by a spin about the "
                            "axis normal to the plane of rotation"))
    dofs = ["bending in-plane"] + (["axial"] if use_full else [])
    if maneuver.hub == "free":
        dofs.insert(0, "hub rotation")
    record = ModelRecord(
        route="amm", size=n, basis="clamped-free cantilever modes"
        + (" + rod modes" if use_full else ""), full=use_full, planes=("in",), dofs=tuple(dofs),
        left_out=tuple(left_out),
        estimator=f"tip deflection against n' = {richer_modes(n)} at every sample "
                  f"({trajectory.method} integrator, rtol {rtol:g})",
        cost_s=time.perf_counter() - start, explicit=modes is not None,
        notes=tuple(notes))
    value = {"maneuver": _describe(maneuver), "spin_model": model, "t_end_s": t_end_s,
             "summary": trajectory.summary(),
             "t_s": [float(t) for t in trajectory.t_s],
             "tip_deflection_m": [float(v) for v in trajectory.tip_deflection_m]}
    if diverged:
        return Answer(kind=kind, value=value, estimated_error=estimate,
                      tolerance=DIVERGENCE_TIME_RTOL * trajectory.t_stop_s,
                      units="s (divergence time)", model=record)
    return Answer(kind=kind, value=value, estimated_error=estimate, tolerance=atol_tip_m,
                  units="m", model=record, budget=budget)


def _describe(maneuver) -> dict:
    from amm.maneuvers import SpinUp

    if isinstance(maneuver, SpinUp):
        return {"kind": "spin-up", "final_rate_rad_s": maneuver.final_rate_rad_s,
                "duration_s": maneuver.duration_s}
    return {"kind": "torque-slew", "peak_torque_n_m": maneuver.peak_torque_n_m,
            "period_s": maneuver.period_s}
