"""Frequencies over a list of speeds with the smallest model meeting a relative tolerance.

Assumed modes first (dense, tiny): n is raised along a ladder and each n is checked against
the basis 2n from the same assembly. The basis is nested, so for the prescribed hub the
Rayleigh–Ritz eigenvalues converge from above and ``λ_n − λ_2n`` is a lower bound of the error
of n that is within ``1 − 2^−p`` of it for algebraic convergence of order p (p ≈ 3–4 measured
here); the observed order also predicts, after two rungs, whether the ladder can reach the
tolerance before ``MAX_MODES``. If not (or if the route refuses the structure), finite
elements: the mesh from :func:`fem_beam.choose_elements`, whose estimate is Richardson in NE
(Hermite eigenvalues converge as h⁴). Errors are relative in √|ω²| (frequency, or growth
rate of a divergence), with ω² measured against the beam's scale EI/(ρA L⁴) near zero.
"""

from __future__ import annotations

import math
import time

import numpy as np

from compare.scenes.beam_scene import Scene, SceneError, amm_satellite
from compare.selection.gaps import SAFETY, relative_gap
from compare.selection.gaps import spectrum_scale as _scale
from compare.selection.mesh_route import (
    MeshSolves,
    fe_estimate,
    fe_select,
    fe_spectrum,
    free_hub_refusal,
)
from compare.selection.records import ROUNDOFF_FLOOR, Answer, LeftOut, ModelRecord
from compare.selection.richardson import check_meshes

__all__ = ["select_spectrum", "amm_spectrum", "fe_spectrum", "relative_gap", "MAX_MODES",
           "SAFETY", "fe_supports_full"]

MAX_MODES = 32
"""Largest n answered with (checked against 2n = 64, where assembly still costs ~50 ms)."""

EXPLICIT_MODES = 200
"""The largest n an explicit request takes (``--modes``; compare.cli.common.MAX_MODES)."""

PREFER_MESH_ABOVE = 16
"""When the mesh route can answer too, the assumed modes give way once the observed order
predicts more than this many modes: beyond it the 2n check (a dense gyroscopic problem of
size 8n in the full model) costs more than a converged mesh (measured in the validation)."""

def fe_supports_full() -> bool:
    """Whether ``fem_beam.frequencies`` takes ``full`` (the extensible FE model)."""
    import inspect

    import fem_beam

    return "full" in inspect.signature(fem_beam.frequencies).parameters


def amm_spectrum(scene: Scene, plane: str, hub: str, model: str, speeds, count: int, n: int,
                 full: bool, richer: int | None = None):
    """Eigenvalues (speeds × count) with n modes, and with ``richer`` modes if asked.

    Returns the list of ``amm.FrequencyResult`` at n and the eigenvalue arrays at n and at
    ``richer`` (None when not asked); one assembly serves both.
    """
    import amm
    from compare.selection.assembly import modal_matrices

    satellite = amm_satellite(scene, plane, hub=hub)
    # the same structure's assemblies recur over a ladder, the axial check and a sweep
    matrices = modal_matrices(satellite, max(n, richer or n), full)
    small = matrices.truncated(n) if richer else matrices
    results = [amm.frequencies_from_matrices(small, w, model, hub=hub, full=full)
               for w in speeds]
    lam = np.array([r.eigenvalues_rad2_s2[:count] for r in results])
    lam_rich = None
    if richer:
        lam_rich = np.array([amm.frequencies_from_matrices(matrices, w, model, hub=hub,
                                                           full=full).eigenvalues_rad2_s2[:count]
                             for w in speeds])
    return results, lam, lam_rich


def _ladder(count: int, start: int = 4) -> list[int]:
    n, rungs = max(count, start), []
    while n <= MAX_MODES:
        rungs.append(n)
        n = math.ceil(1.5 * n)
    return rungs


def _amm_select(scene, plane, hub, model, speeds, count, rtol, full, start=4,
                limit=MAX_MODES):
    """(n, estimate, results) of the smallest rung meeting rtol, or (None, reason, None)."""
    target = SAFETY * rtol
    history: list[tuple[int, float]] = []
    # a sweep climbs the ladder on its end speeds (where the spin terms are smallest and
    # largest) and is then checked at every speed; a miss there continues the climb
    probe = (speeds[0], speeds[-1]) if len(speeds) > 2 else speeds
    for n in _ladder(count, start):
        results, lam, rich = amm_spectrum(scene, plane, hub, model, probe, count, n, full,
                                          richer=2 * n)
        estimate = relative_gap(lam, rich, _scale(scene))
        if estimate <= max(target, ROUNDOFF_FLOOR) and probe is not speeds:
            results, lam, rich = amm_spectrum(scene, plane, hub, model, speeds, count, n,
                                              full, richer=2 * n)
            estimate = relative_gap(lam, rich, _scale(scene))
        if estimate <= max(target, ROUNDOFF_FLOOR):
            return n, max(estimate, ROUNDOFF_FLOOR), results
        if history:
            n_prev, e_prev = history[-1]
            order = math.log(e_prev / estimate) / math.log(n / n_prev) if estimate > 0 else 0
            predicted = n * (estimate / target) ** (1 / order) if order > 0.5 else math.inf
            if predicted > limit:
                if limit < MAX_MODES:
                    advice = " (the mesh is cheaper there)"
                elif predicted <= EXPLICIT_MODES:
                    advice = (f"; an explicit n (--modes N, at most {EXPLICIT_MODES}) goes "
                              "further, still estimated")
                else:
                    advice = ""
                need = (f"n ≈ {predicted:.2g}, beyond {limit}" if math.isfinite(predicted)
                        else "more modes than any basis holds")
                return None, (f"assumed modes converge at order {order:.1f} in n here: "
                              f"n = {n} gives {estimate:.1e}, reaching {rtol:g} would need "
                              f"{need}{advice}"), None
        history.append((n, estimate))
    return None, f"n = {MAX_MODES} does not reach {rtol:g}", None


def _value(results, speeds, plane, hub, model, count) -> dict:
    def rows(attr):
        return [list(getattr(r, attr))[:count] for r in results]

    return {"plane": plane, "hub": hub, "spin_model": model, "speeds_rad_s": list(speeds),
            "count": count,
            "eigenvalues_rad2_s2": [[float(x) for x in row] for row in rows(
                "eigenvalues_rad2_s2")],
            "frequencies_hz": rows("frequencies_hz"), "stable": rows("stable"),
            "growth_rate_1_s": rows("growth_rate_1_s")}


def _dofs(route: str, plane: str, hub: str, full: bool) -> tuple[str, ...]:
    bending = f"bending {plane}-plane"
    dofs = [bending, "axial stretch"] if full else [bending]
    if hub == "free":
        dofs.append("hub rotation (Routh-reduced)")
    return tuple(dofs)


def _structural_left_out(plane: str, hub: str) -> list[LeftOut]:
    out = []
    if hub == "prescribed":
        out.append(LeftOut("hub rotation", None, "hub rotation prescribed: given, not solved"))
    other = "in-plane" if plane == "out" else "out-of-plane"
    out.append(LeftOut(f"{other} bending", None,
                       "uncoupled from this plane in the linear model; built only if asked"))
    return out


def select_spectrum(scene: Scene, plane: str, hub: str, model: str, speeds, count: int,
                    rtol: float, *, route: str | None = None, modes: int | None = None,
                    elements: int | None = None, full: bool | None = None,
                    kind: str = "frequencies", measure_axial: bool = True) -> Answer:
    """The lowest ``count`` modes at each speed, from the smallest model meeting ``rtol``.

    Parameters
    ----------
    scene : Scene
        The structure.
    plane : {"in", "out"}
    hub : {"prescribed", "free"}
        The free hub: the assumed modes first, then the mesh with the hub row (simplified
        model, uniform beams with a point tip mass, :mod:`compare.routes.fe_free_hub`).
    model : {"natural", "tlam", "foam"}
    speeds : sequence of float
        Spin speeds (rad/s).
    count : int
        Modes asked for.
    rtol : float
        Relative tolerance on √|ω²|.
    route, modes, elements, full : optional
        Explicit choices; they win over the selection (the estimate is still made).
        ``full=None`` lets the selector decide on the axial field.
    kind : str
        Analysis name used in messages.
    measure_axial : bool
        With ``full=False``: still measure the axial field's effect and report it as left
        out (in ``budget``), so the total error says what the simplified model misses.

    Returns
    -------
    Answer

    Raises
    ------
    SelectionError
        When no route within reach meets ``rtol``; the message says why.
    """
    from compare.selection.records import SelectionError

    start = time.perf_counter()
    _check_request(speeds, count)
    if hub == "free" and scene.hub_inertia is None:
        # bad input on either route, not a tolerance no model meets
        raise SceneError("the scene has no [hub] inertia, which a free hub needs (kg·m², > 0)")
    speeds = tuple(float(w) for w in speeds)
    explicit = modes is not None or elements is not None
    if modes is not None and isinstance(modes, int) and modes >= 1:
        available = modes * (2 if full else 1)
        if count > available:
            raise ValueError(f"count must be an integer between 1 and {available} (the "
                             f"elastic modes of the {'full' if full else 'simplified'} model "
                             f"with modes={modes}), got {count!r}")
    if modes is not None:
        route = "amm"
    if elements is not None:
        route = "fe"
    reasons: list[str] = []
    wants_full = bool(full)
    solves = MeshSolves(scene, plane, model, count, hub)

    def attempt(use_full: bool, start: int = 4):
        reasons.clear()
        if route in (None, "amm"):
            try:
                if modes is not None:
                    results, lam, rich = amm_spectrum(scene, plane, hub, model, speeds, count,
                                                      modes, use_full, richer=2 * modes)
                    return "amm", modes, max(relative_gap(lam, rich, _scale(scene)),
                                             ROUNDOFF_FLOOR), results
                mesh_can = (route is None and hub == "prescribed"
                            and (not use_full or fe_supports_full()))
                n, estimate, results = _amm_select(
                    scene, plane, hub, model, speeds, count, rtol, use_full, start,
                    PREFER_MESH_ABOVE if mesh_can else MAX_MODES)
                if n is not None:
                    return "amm", n, estimate, results
                reasons.append(f"amm: {estimate}")
            except SceneError:
                raise
            except ValueError as exc:
                if modes is not None:
                    raise
                reasons.append(f"amm: {exc}")
        if route in (None, "fe"):
            if hub == "free" and use_full:
                reasons.append("fe: the free hub on the mesh route is the simplified model's "
                               "only (the full one: --method amm)")
            elif hub == "free" and (refusal := free_hub_refusal(scene, plane)) is not None:
                reasons.append(f"fe: {refusal}")
            elif use_full and not fe_supports_full():
                reasons.append("fe: no full (axial) finite-element model yet")
            else:
                try:
                    if elements is not None:
                        results, estimate = fe_estimate(solves, speeds,
                                                         elements, use_full)
                        return "fe", elements, estimate, results
                    ne, estimate, results = fe_select(solves, speeds,
                                                       rtol, use_full)
                    return "fe", ne, estimate, results
                except SceneError:
                    raise
                except ValueError as exc:
                    if elements is not None:
                        raise
                    reasons.append(f"fe: {exc}")
        return None

    chosen = attempt(wants_full)
    if chosen is None:
        raise SelectionError(f"{kind} plane {plane}: no model meets rtol {rtol:g} ("
                             + "; ".join(reasons) + ")")
    left_out = _structural_left_out(plane, hub)
    budget: dict = {}
    notes: list[str] = []
    if full is None and scene.axial_known:
        effect, detail = _axial_effect(solves, hub, speeds, chosen)
        if effect is None:
            notes.append("axial field effect could not be measured (assumed-mode route "
                         "refuses this structure); left out unbounded")
            budget["axial_field"] = None  # unknown: the answer cannot be called met
        elif effect > SAFETY * rtol:
            wants_full = True
            first = chosen
            # the bending part converges as in the simplified model: start the ladder there
            chosen = attempt(True, first[1] if first[0] == "amm" else 4)
            if chosen is None:
                raise SelectionError(
                    f"{kind} plane {plane}: the axial field changes the answer by "
                    f"{effect:.1e} > rtol {rtol:g}, and no full model meets it ("
                    + "; ".join(reasons) + ")")
            notes.append(f"axial field included: {detail} (simplified {first[0]} "
                         f"{first[1]} against full)")
        else:
            left_out.append(LeftOut("axial field (full model)", effect,
                                    f"measured: full against simplified, both with the chosen "
                                    f"basis: {detail} <= {SAFETY:g} rtol"))
            budget["axial_field"] = effect
    elif full is False and scene.axial_known and measure_axial:
        effect, detail = _axial_effect(solves, hub, speeds, chosen)
        left_out.append(LeftOut("axial field (full model)", effect,
                                "simplified model asked for; measured, full against "
                                "simplified: " + (detail or "an unknown amount")))
        budget["axial_field"] = effect  # None: unknown, so not met
    elif not scene.axial_known and not wants_full:
        left_out.append(LeftOut("axial field (full model)", None,
                                "the scene gives no axial stiffness: inextensible beam"))
    route_used, size, estimate, results = chosen
    estimator = (f"n against 2n = {2 * size} (nested Rayleigh-Ritz bases, same assembly)"
                 if route_used == "amm" else
                 "Richardson in NE against "
                 + ("NE/2 and NE/4" if check_meshes(size, count, limit=_dense_limit(hub))[0]
                    < size else "2 NE and 4 NE")
                 + " (h^p, p observed in [2, 4]), relative error of sqrt|omega^2|")
    record = ModelRecord(
        route=route_used, size=size,
        basis=("clamped-free cantilever modes" + (" + clamped-free rod modes" if wants_full
                                                  else "")) if route_used == "amm"
        else "cubic Hermite elements", full=wants_full, planes=(plane,),
        dofs=_dofs(route_used, plane, hub, wants_full), left_out=tuple(left_out),
        estimator=estimator, cost_s=time.perf_counter() - start, explicit=explicit,
        notes=tuple(notes + reasons if route_used == "fe" else notes))
    return Answer(kind=kind, value=_value(results, speeds, plane, hub, model, count),
                  estimated_error=estimate, tolerance=rtol, units="relative", model=record,
                  budget=budget, results=tuple(results),
                  solves=solves.solved(speeds, wants_full, size) if route_used == "fe" else ())


def _dense_limit(hub: str) -> int | None:
    """The largest check mesh of a free hub's dense solve (None: the prescribed hub's)."""
    if hub != "free":
        return None
    from compare.routes.fe_free_hub import DENSE_ELEMENT_LIMIT

    return DENSE_ELEMENT_LIMIT


def _check_request(speeds, count) -> None:
    """Bad requests are the caller's error (ValueError), not a tolerance that cannot be met."""
    for omega in speeds:
        if isinstance(omega, bool) or not isinstance(omega, (int, float, np.floating)) \
                or not math.isfinite(omega):
            raise ValueError(f"omega_rad_s must be a finite real number, got {omega!r}")
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise ValueError(f"count must be an integer >= 1, got {count!r}")


def _axial_effect(solves: MeshSolves, hub: str, speeds, chosen) -> tuple[float | None, str]:
    """Relative change of the lowest ``count`` modes when the axial field is added, and what
    it is in words (:func:`_axial_detail`; empty when it could not be measured).

    Measured with assumed modes on the chosen basis size (at least 8 modes so the rod basis
    resolves the low axial modes), full against simplified; for a sweep at its end speeds. More
    modes than :data:`MAX_MODES` are measured on the chosen explicit basis (which holds them)
    or on the chosen mesh.
    """
    scene, plane, model, count = solves.scene, solves.plane, solves.model, solves.count
    # the Coriolis coupling grows with the spin: a sweep is measured at its end speeds
    ends = [0, len(speeds) - 1] if len(speeds) > 2 else list(range(len(speeds)))
    speeds = tuple(speeds[i] for i in ends)
    if count > MAX_MODES and chosen[0] == "amm":
        # an explicit basis larger than the ladder's: measured on it, which holds the modes
        # (left unmeasured, a 40-mode answer in plane was "met" at 1e-5 while the axial field
        # moved its modes by 0.29)
        try:
            _, simplified, _ = amm_spectrum(scene, plane, hub, model, speeds, count,
                                            chosen[1], False)
            results, full, _ = amm_spectrum(scene, plane, hub, model, speeds, count,
                                            chosen[1], True)
        except ValueError:
            return None, ""
    elif count > MAX_MODES:
        # more modes than an assumed-mode basis here holds: on the chosen mesh (prescribed
        # hub), which has them all
        if chosen[0] != "fe" or hub != "prescribed" or not fe_supports_full():
            return None, ""
        chosen_results = [chosen[3][i] for i in ends]
        if all(not getattr(r, "full", False) and r.elements == chosen[1] and r.count >= count
               for r in chosen_results):
            # the simplified spectrum on this mesh is the chosen answer itself: not solved
            # twice (at 100 modes on 2270 elements that is a second or two)
            simplified = np.array([r.eigenvalues_rad2_s2[:count] for r in chosen_results])
        else:
            _, simplified = solves.spectrum(speeds, chosen[1], False)
        # only the lowest `count` full modes (twice as many cost ~10x here): the words then
        # give the rank-wise change without naming the axial modes among them
        results, full = solves.spectrum(speeds, chosen[1], True)
    else:
        n = min(max(chosen[1] if chosen[0] == "amm" else 8, 8, count), MAX_MODES)
        try:
            _, simplified, _ = amm_spectrum(scene, plane, hub, model, speeds, count, n, False)
            results, full, _ = amm_spectrum(scene, plane, hub, model, speeds, count, n, True)
        except ValueError:
            return None, ""
    effect = relative_gap(simplified, full, _scale(scene))
    every = [r.eigenvalues_rad2_s2 for r in results]
    return effect, _axial_detail(simplified, every, speeds, count, effect)


def _axial_detail(simplified, full_all, speeds, count: int, effect: float) -> str:
    """What the axial field does to the lowest ``count`` modes, in words.

    The effect compares the k-th lowest frequencies, which is the error of the simplified
    answer; but when the full model has an axial mode among its lowest ``count``, that number
    is a different mode's frequency, not a shift. Each simplified mode is therefore matched to
    the nearest unused full one (√|ω²|): full modes left over are modes the simplified model
    lacks, and the matched pairs give the shift of the others.
    """
    # a full model that diverges where the simplified one is stable makes the answer wrong in
    # kind: said first, with the growth rate (slenderness 20 at γ = 50 is past the first
    # axial natural frequency, and the words named a "frequency" of the divergent mode)
    for omega, lows, every in zip(speeds, simplified, full_all, strict=True):
        lowest = np.asarray(every, float)[:count]
        if np.min(lowest) < 0.0 and np.min(np.asarray(lows, float)) >= 0.0:
            rate = math.sqrt(-float(np.min(lowest)))
            # the measuring model may be coarse: the rate to two digits only
            return (f"the full model diverges at {omega:g} rad/s (growth rate about "
                    f"{rate:.2g} 1/s) where the simplified one is stable: the simplified "
                    f"answer is wrong in kind (difference {effect:.1e})")
    extra, moved = [], 0.0
    for omega, lows, every in zip(speeds, simplified, full_all, strict=True):
        roots = np.sqrt(np.abs(np.asarray(every, float)))
        used: set[int] = set()
        for value in lows:
            root = math.sqrt(abs(value))
            free = [j for j in range(roots.size) if j not in used]
            j = min(free, key=lambda i: abs(roots[i] - root))
            used.add(j)
            moved = max(moved, abs(roots[j] - root) / max(roots[j], np.finfo(float).tiny))
        extra += [(roots[j] / (2 * math.pi), omega) for j in range(min(count, roots.size))
                  if j not in used]
    if not extra:
        return f"it changes the lowest {count} modes by {effect:.1e}"
    hz, omega = min(extra)
    return (f"the full model's lowest {count} modes include axial ones the simplified model "
            f"lacks (the lowest at {hz:.6g} Hz, {omega:g} rad/s), so the k-th frequencies "
            f"differ by {effect:.1e}; the modes both have move by {moved:.1e}")
