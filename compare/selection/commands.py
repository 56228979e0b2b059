"""The selector behind the older commands (``frequencies``, ``critical-speed``,
``campbell``, ``simulate``): the same JSON as before plus ``estimated_error``, ``tolerance``,
``error_budget`` and a ``model`` object. Explicit ``--modes``/``--elements``/``--full``/
``--simplified`` win; without ``--full`` or ``--simplified`` the axial field is built when its
measured effect exceeds the tolerance, as in ``flexsat run``."""

from __future__ import annotations

from compare.scenes.beam_scene import Scene, amm_satellite, fe_beam
from compare.scenes.case import DEFAULT_ATOL_TIP_M, DEFAULT_RTOL
from compare.selection.records import Answer

__all__ = ["frequencies_payload", "critical_speed_payload", "campbell_model", "maneuver_model",
           "accuracy_fields"]


def accuracy_fields(answer: Answer) -> dict:
    """The keys every selected ``--json`` result gains."""
    return {"estimated_error": answer.estimated_error, "error_units": answer.units,
            "tolerance": answer.tolerance,
            "error_budget": {"discretization": answer.estimated_error, **answer.budget},
            "total_estimated_error": answer.total_error, "met": answer.met,
            "model_record": answer.model.to_dict()}


def frequencies_payload(scene: Scene, method: str, plane: str | None, model: str,
                        omega_rad_s: float, count: int, *, rtol: float | None,
                        modes: int | None, elements: int | None, hub: str | None,
                        full: bool | None) -> dict:
    """``flexsat frequencies --json`` with the model chosen for ``rtol`` (default 1e-6).

    ``full=None`` includes the axial field when its measured effect exceeds the tolerance.
    """
    from compare.selection.spectral import select_spectrum

    plane = plane or scene.plane
    hub = hub or "prescribed"
    answer = select_spectrum(scene, plane, hub, model, [omega_rad_s], count,
                             rtol or DEFAULT_RTOL, route=method, modes=modes,
                             elements=elements, full=full)
    if answer.model.route == "fe":
        from compare.routes import fe_payloads

        # the selector's solve of the chosen mesh is this request exactly
        solved = answer.results[0] if len(answer.results) == 1 else None
        payload = fe_payloads.frequencies_payload(fe_beam(scene, plane), model, omega_rad_s,
                                                  count, answer.model.size,
                                                  full=answer.model.full, result=solved,
                                                  hub=hub)
    else:
        from compare.routes import amm_payloads
        from compare.selection.assembly import modal_matrices

        satellite = amm_satellite(scene, plane, hub=hub)
        # the selector's axial check often assembled this very basis already
        payload = amm_payloads.frequencies_payload(
            satellite, model, omega_rad_s, count, modes=answer.model.size, hub=hub,
            full=answer.model.full,
            matrices=modal_matrices(satellite, answer.model.size, answer.model.full))
    return payload | accuracy_fields(answer)


def critical_speed_payload(scene: Scene, method: str, plane: str | None, model: str, *,
                           rtol: float | None, modes: int | None,
                           elements: int | None, full: bool | None = False) -> dict:
    """``flexsat critical-speed --json`` with the model chosen for ``rtol``."""
    from compare.selection.critical import select_critical_speed

    plane = plane or scene.plane
    # None (not asked): the simplified model, which has the same critical speed
    answer = select_critical_speed(scene, plane, model, rtol or DEFAULT_RTOL, route=method,
                                   modes=modes, elements=elements, full=bool(full))
    size = {"modes": answer.model.size} if answer.model.route == "amm" else {
        "elements": answer.model.size}
    return {"critical_speed_rad_s": answer.value["critical_speed_rad_s"], "method": method,
            "model": model, "plane": plane, **size} | accuracy_fields(answer)


def campbell_model(scene: Scene, method: str, plane: str | None, model: str, ends,
                   count: int, rtol: float | None, *, modes: int | None,
                   elements: int | None, full: bool | None) -> Answer:
    """The model of a Campbell sweep on ``method``'s route, chosen at both ends of the sweep.

    Explicit ``modes``/``elements`` win and are still estimated. The axial field's effect is
    measured at both ends (the Coriolis coupling grows with the spin, so the fast end
    bounds it): ``full=None`` includes the field when the effect exceeds the tolerance,
    ``full=False`` leaves it out and counts it in the total error.
    """
    from compare.selection.spectral import select_spectrum

    return select_spectrum(scene, plane or scene.plane, "prescribed", model, list(ends), count,
                           rtol or DEFAULT_RTOL, route=method, modes=modes, elements=elements,
                           full=full, kind="campbell")


def maneuver_model(scene: Scene, maneuver, model: str, t_end_s: float, *,
                   atol_tip_m: float | None, modes: int | None, full: bool | None,
                   max_steps: int | None = None) -> Answer:
    """The selected (or explicit) number of modes for a maneuver and its estimate.

    ``full=None`` includes the axial field when its measured effect on the tip exceeds the
    tolerance.
    """
    from compare.selection.maneuvers import select_maneuver

    kind = "spin-up" if maneuver.hub == "prescribed" else "torque-slew"
    return select_maneuver(scene, maneuver, model, t_end_s, atol_tip_m or DEFAULT_ATOL_TIP_M,
                           modes=modes, full=full, kind=kind,
                           max_steps=max_steps)

