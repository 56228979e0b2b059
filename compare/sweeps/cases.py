"""One sweep case: what it runs, its identity on disk, and running it into a flat record.

A case is plain, picklable data (it travels to worker processes and Dask workers). Its key is
a hash of everything that decides its result, so a rerun recognises finished cases and a
changed setting is a new case.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import time
import traceback
from dataclasses import asdict, dataclass, field, replace

from compare.scenes.beam_scene import Scene

__all__ = ["Case", "make_case", "run_case", "run_cases", "SAMPLES"]

SAMPLES = 1001
"""Dense-output samples per maneuver, as ``flexsat simulate`` (peaks are taken over them)."""


@dataclass(frozen=True)
class Case:
    """One point of a sweep.

    Attributes
    ----------
    index : int
        Position in the grid (0-based), the row order of the results table.
    kind : {"torque", "slew", "frequencies"}
    model : {"foam", "tlam", "natural"}
    method : {"amm", "fe"}
        Route; maneuvers are assumed-mode only.
    full : bool or None
        Full model (axial field). None, as in ``flexsat frequencies``/``simulate`` without
        ``--full`` or ``--simplified``, builds the axial field when its measured effect
        exceeds the tolerance; False is the simplified model, the axial field's effect still
        measured and counted in the total estimated error.
    count : int
        Frequencies reported (frequency cases).
    scene : Scene
        The structure, varied fields already applied.
    settings : dict
        Case settings (``tau0``, ``period``, ``t_end`` ... in SI units; ``modes`` /
        ``elements`` None for "selected for the tolerance"; the tolerance ``rtol``
        (frequencies, relative) or ``atol_tip_m`` (maneuvers, m)).
    varied : dict
        The grid values of this case, by parameter name.
    """

    index: int
    kind: str
    model: str
    method: str
    full: bool | None
    count: int
    scene: Scene
    settings: dict = field(default_factory=dict)
    varied: dict = field(default_factory=dict)

    @functools.cached_property
    def key(self) -> str:
        """A hash of everything that decides the result (not the grid position)."""
        identity = {"kind": self.kind, "model": self.model, "method": self.method,
                    "full": self.full, "count": self.count, "scene": asdict(self.scene),
                    "settings": self.settings, "samples": SAMPLES}
        text = json.dumps(identity, sort_keys=True, allow_nan=False)
        return hashlib.sha256(text.encode()).hexdigest()[:20]


def make_case(index: int, kind: str, model: str, method: str, full: bool | None, count: int,
              scene: Scene, settings: dict, varied: dict) -> Case:
    """The case of one grid point: structure fields go into the scene, the rest into settings."""
    from compare.sweeps.grid import INTEGER_PARAMETERS, PARAMETERS

    varied = {k: int(v) if k in INTEGER_PARAMETERS else v for k, v in varied.items()}
    structure = {k: v for k, v in varied.items() if PARAMETERS[k] == "structure"}
    merged = dict(settings)
    merged.update({k: v for k, v in varied.items() if PARAMETERS[k] == "case"})
    return Case(index, kind, model, method, full, count, replace(scene, **structure), merged,
                dict(varied))


def _suffix(units: str) -> str:
    """Column suffix of an estimate's units: ``rel``, ``m`` or ``s`` (a divergence time)."""
    if units == "relative":
        return "rel"
    return units.split()[0]


def _accuracy(answer) -> tuple[dict, list[str]]:
    """The accuracy columns of one answer, and notes for what they cannot say.

    The estimate's units are in the column names (``_rel`` for spectra, ``_m`` for the tip,
    ``_s`` for a divergence time), so a table mixing diverged and finished maneuvers keeps
    the two apart. A non-finite estimate (an explicit model whose richer check ends
    differently) is written empty with a note: the table holds no inf or NaN.
    """
    suffix = _suffix(answer.units)
    record = answer.model
    notes: list[str] = []

    def finite(name: str, value):
        if value is not None and not math.isfinite(value):
            notes.append(f"{name}: the richer check ends differently (one run diverges), "
                         "no finite estimate")
            return None
        return value

    size_name = "model_modes" if record.route == "amm" else "model_elements"
    columns = {f"estimated_error_{suffix}": finite("estimated_error", answer.estimated_error),
               f"tolerance_{suffix}": answer.tolerance,
               f"total_estimated_error_{suffix}": finite("total_estimated_error",
                                                         answer.total_error),
               "met": answer.met}
    for what, effect in answer.budget.items():
        columns[f"{what}_effect_{suffix}"] = finite(f"{what} effect", effect)
    columns |= {"model_route": record.route, size_name: record.size,
                "model_full": record.full, "model_explicit": record.explicit}
    return columns, notes


def _maneuver_result(case: Case, start_modes: int | None = None) -> dict:
    from amm.maneuvers import SpinUp, TorqueSlew
    from compare.scenes.beam_scene import amm_satellite
    from compare.selection.maneuvers import select_maneuver

    s = case.settings
    if case.kind == "torque":
        maneuver, kind = TorqueSlew(s["tau0"], s["period"]), "torque-slew"
    else:
        maneuver, kind = SpinUp(s["wf"], s["tf"]), "spin-up"
    amm_satellite(case.scene, "in", hub=maneuver.hub)  # bad structure: an error, as above
    # the trajectory reported is the one the estimate was made on (the selector's run at the
    # chosen n, integrator tolerance tied to the tip tolerance)
    answer = select_maneuver(case.scene, maneuver, case.model, s["t_end"], s["atol_tip_m"],
                             modes=s["modes"], full=case.full, kind=kind, start_modes=start_modes)
    summary = answer.value["summary"]
    keep = ("peak_tip_deflection_m", "residual_tip_amplitude_m", "peak_omega_rad_s",
            "final_omega_rad_s", "energy_drift_rel", "steps", "diverged_at_s")
    accuracy, notes = _accuracy(answer)
    result = {k: summary[k] for k in keep} | accuracy
    if summary["status"] == "diverged":
        # the estimate is on the divergence time; the tip where the run stopped (past the
        # 100 L threshold) has none, so it is not written
        result["peak_tip_deflection_m"] = result["residual_tip_amplitude_m"] = None
    note = "; ".join(x for x in (summary["stop_reason"], *notes) if x) or None
    return {"status": summary["status"], "note": note, "result": result}


def _frequency_result(case: Case) -> dict:
    from compare.scenes.beam_scene import amm_satellite, fe_beam
    from compare.selection.spectral import select_spectrum

    s, scene = case.settings, case.scene
    # build the route's structure first: a varied field out of its range (a negative length)
    # is bad input, an error naming the field, not a tolerance no model meets
    if case.method == "fe":
        beam = fe_beam(scene, scene.plane)
    else:
        satellite = amm_satellite(scene, scene.plane, hub="prescribed")
    # as ``flexsat frequencies``: the selector picks the model (explicit modes/elements win
    # and are still estimated), then the route solves that model for the reported numbers
    size = {"modes": s["modes"]} if case.method == "amm" else {"elements": s["elements"]}
    answer = select_spectrum(scene, scene.plane, "prescribed", case.model, [s["omega"]],
                             case.count, s["rtol"], route=case.method, full=case.full,
                             **size)
    chosen = answer.model
    if chosen.route == "fe":
        from compare.routes import fe_payloads

        payload = fe_payloads.frequencies_payload(beam, case.model, s["omega"], case.count,
                                                  chosen.size, full=chosen.full)
    else:
        from compare.routes import amm_payloads

        payload = amm_payloads.frequencies_payload(
            satellite, case.model, s["omega"], case.count, modes=chosen.size,
            hub="prescribed", full=chosen.full,
            matrices=_cached_matrices(satellite, chosen.size, chosen.full))
    result: dict = {}
    for k, (lam, f, g) in enumerate(zip(payload["eigenvalues_rad2_s2"],
                                        payload["frequencies_hz"], payload["growth_rate_1_s"],
                                        strict=True), start=1):
        result[f"mode{k}_eigenvalue_rad2_s2"] = lam
        result[f"mode{k}_frequency_hz"] = f
        result[f"mode{k}_growth_rate_1_s"] = g
    accuracy, notes = _accuracy(answer)
    result |= accuracy
    stable = all(payload["stable"])
    kinds = sorted({k for k in payload.get("instability") or () if k})
    if not stable:
        notes.insert(0, f"unstable ({', '.join(kinds) or 'divergence'}): see the growth rates")
    notes += payload.get("warnings", [])
    return {"status": "ok" if stable else "unstable", "note": "; ".join(notes) or None,
            "result": result}


def _cached_matrices(satellite, modes: int, axial: bool):
    """Modal matrices, kept while a process runs cases of the same structure (shared with
    the selector, which assembled most of them already)."""
    from compare.selection.assembly import modal_matrices

    return modal_matrices(satellite, modes, axial)


def run_case(case: Case, start_modes: int | None = None) -> dict:
    """Run one case; never raises for the case's own failure, which is recorded instead.

    ``start_modes`` (maneuvers) is where the selector's ladder starts: the n of a neighbouring
    case, which only saves the runs below it (:func:`compare.selection.maneuvers.
    select_maneuver`).

    Returns
    -------
    dict
        ``key``, ``index``, ``varied``, ``status`` (``ok``, ``diverged`` or ``unstable``
        from the physics; ``unanswered`` when no model within reach meets the tolerance, a
        run that fails during the selection included; ``error`` for an exception),
        ``note`` (why it stopped, or the message), ``result`` (the case's numbers and their
        accuracy columns) and ``wall_s`` (s).
    """
    from compare.selection.records import SelectionError

    start = time.perf_counter()
    try:
        if case.kind == "frequencies":
            outcome = _frequency_result(case)
        else:
            outcome = _maneuver_result(case, start_modes)
    except SelectionError as exc:  # no model within reach meets the tolerance: no answer
        outcome = {"status": "unanswered", "result": {}, "note": str(exc)}
    except Exception as exc:  # noqa: BLE001 - a failed case is data, not a crash of the sweep
        last = traceback.extract_tb(exc.__traceback__)[-1]
        outcome = {"status": "error", "result": {},
                   "note": f"{type(exc).__name__}: {exc} ({last.filename}:{last.lineno})"}
    try:  # the journal and the table take finite numbers only: check here, per case
        json.dumps(outcome, allow_nan=False)
    except ValueError:
        bad = sorted(k for k, v in outcome["result"].items()
                     if isinstance(v, float) and not math.isfinite(v))
        outcome = {"status": "error", "result": {},
                   "note": f"non-finite result in {', '.join(bad) or 'the record'}: not written"}
    return {"key": case.key, "index": case.index, "varied": case.varied,
            **outcome, "wall_s": time.perf_counter() - start}


def run_cases(cases: list[Case]) -> list[dict]:
    """:func:`run_case` on each (one task of a pool or a cluster).

    A task holds neighbouring grid points, so each maneuver's ladder starts at the n the
    case before chose: the runs below it, which the answer does not need, are not flown.
    """
    records, start_modes = [], None
    for case in cases:
        record = run_case(case, start_modes)
        records.append(record)
        start_modes = record["result"].get("model_modes", start_modes)
    return records
