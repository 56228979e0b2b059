"""The finite-element route behind the CLI: results as JSON-ready payloads."""

from __future__ import annotations

import os

import fem_beam

__all__ = ["frequencies_payload", "critical_speed_payload", "campbell_rows"]


def frequencies_payload(beam: fem_beam.Beam, model: str, omega_rad_s: float, count: int,
                        elements: int | None = None, full: bool = False,
                        result=None, hub: str = "prescribed") -> dict:
    """``flexsat frequencies --method fe --json`` as a dict.

    ``instability`` per mode: null, ``divergence`` or (full model only) ``flutter``; a
    flutter mode has a growth rate and a ``flutter_frequency_hz`` (its ``frequencies_hz`` is
    null, as for every unstable mode of either route). ``result``: the
    ``fem_beam.frequencies`` result of exactly this request when the caller has it (the
    selector solved it), else it is solved here; for ``hub="free"`` it must be given (a
    :class:`compare.routes.fe_free_hub.FreeHubSpectrum`).
    """
    if result is None and hub == "free":
        raise ValueError("the free-hub FE spectrum needs its solved result")
    if result is None:
        result = fem_beam.frequencies(beam, omega_rad_s, model, count, elements, full=full)
    instability = (list(result.instability) if full else
                   ["none" if ok else "divergence" for ok in result.stable])
    frequencies = list(result.frequencies_hz)
    return {
        "method": "fe",
        "model": model,
        "plane": beam.plane,
        "hub": hub,
        "omega_rad_s": result.omega_rad_s,
        "count": result.count,
        "elements": result.elements,
        "eigenvalues_rad2_s2": [float(v) for v in result.eigenvalues_rad2_s2],
        # the JSON contract of both routes: a frequency only for a stable mode; a flutter
        # mode's oscillation is in flutter_frequency_hz (docs/guide/instability.md)
        "frequencies_hz": [f if ok else None for f, ok in zip(frequencies, result.stable,
                                                                strict=True)],
        "stable": list(result.stable),
        "growth_rate_1_s": list(result.growth_rate_1_s),
        "full": full,
        "instability": [None if kind == "none" else kind for kind in instability],
        "flutter_frequency_hz": [f if kind == "flutter" else None
                                 for f, kind in zip(frequencies, instability, strict=True)],
        "warnings": [],
    }


def critical_speed_payload(beam: fem_beam.Beam, model: str = "tlam",
                           elements: int | None = None, full: bool = False) -> dict:
    """``flexsat critical-speed --method fe --json`` as a dict (null when stable at any speed)."""
    return {"critical_speed_rad_s": fem_beam.critical_speed(beam, model, elements, full=full),
            "method": "fe", "model": model, "plane": beam.plane, "full": full}


def campbell_rows(result: fem_beam.CampbellResult) -> tuple[list[str], list[list]]:
    """CSV header and rows: per mode ω², frequency (empty if unstable), growth (empty if not)."""
    count = result.eigenvalues_rad2_s2.shape[1]
    header = ["omega_rad_s"]
    for k in range(1, count + 1):
        header += [f"mode{k}_eigenvalue_rad2_s2", f"mode{k}_frequency_hz",
                   f"mode{k}_growth_rate_1_s"]
    rows = []
    for i, omega in enumerate(result.omega_rad_s):
        row: list = [float(omega)]
        for k in range(count):
            ok = bool(result.stable[i, k])
            frequency = float(result.frequencies_hz[i, k])
            # a flutter mode (full model) oscillates while it grows: it keeps its frequency
            row += [float(result.eigenvalues_rad2_s2[i, k]),
                    frequency if ok or frequency > 0 else None,
                    None if ok else float(result.growth_rate_1_s[i, k])]
        rows.append(row)
    return header, rows


def write_modes(path: str | os.PathLike, beam: fem_beam.Beam, omega_rad_s: float, model: str,
                count: int, elements: int | None, full: bool = False, result=None,
                solved: tuple = ()) -> dict:
    """Write the VTU file (fields and their error estimates) and return a summary payload.

    ``result``: the solve of exactly this request when the caller has it (the selector
    solved it), else it is solved here; ``solved``: the selector's solves of this request
    on other meshes, which the shape estimate uses where they are its check meshes.
    ``shape_errors``: per written field, the estimate of :mod:`fem_beam.shape_errors`
    (``error`` None when not meaningful, with its ``note``); ``largest_shape_error``: the
    field with the largest (a field without one first).
    """
    from fem_beam.shape_errors import mode_shapes
    from fem_beam.solve import write_mode_shapes_vtu

    if not str(path).endswith(".vtu"):
        raise ValueError(f"--vtu must name a .vtu file, got {str(path)!r}")
    if elements is None:
        if result is None:
            result = fem_beam.frequencies(beam, omega_rad_s, model, count, full=full)
        elements = result.elements
    shapes = mode_shapes(beam, omega_rad_s, model, count, elements, full=full, result=result,
                         solved=solved)
    written = write_mode_shapes_vtu(path, beam, shapes)
    largest = shapes.largest()
    return {"vtu": str(written), "model": model, "omega_rad_s": omega_rad_s, "count": count,
            "full": full, "elements": elements,
            "shape_check_elements": list(shapes.check_elements),
            "shape_errors": {name: e.to_dict() for name, e in shapes.estimates.items()},
            "largest_shape_error": None if largest is None else
            {"field": largest.name, **largest.to_dict()}}
