"""``flexsat modes``: mode shapes written to a VTU file, each field with its estimated error."""

from __future__ import annotations

import argparse

from compare.cli.common import (
    MODELS,
    UsageError,
    accuracy_line,
    check_route_sizes,
    checked_rtol,
    full_option,
    integer,
    real,
    route_options,
    rtol_option,
    spin_checked,
)

__all__ = ["register"]


def _modes(args: argparse.Namespace) -> str:
    from compare.output.files import atomic_path, check_destinations
    from compare.routes import fe_payloads
    from compare.scenes.beam_scene import fe_beam

    check_destinations({"--vtu": args.vtu})
    check_route_sizes(args)
    scene = spin_checked(args, args.omega, "--omega")
    beam = fe_beam(scene, args.plane)
    if not str(args.vtu).endswith(".vtu"):
        raise UsageError(f"--vtu must name a .vtu file, got {str(args.vtu)!r}")
    # the mesh the tolerance chooses (or the one given), with the estimate of its frequencies
    spectrum, solved, others = _modes_spectrum(args, scene)
    full = spectrum["model_record"]["full"]
    with atomic_path(args.vtu) as tmp:
        payload = fe_payloads.write_modes(tmp, beam, args.omega, args.model, args.count,
                                          spectrum["model_record"]["NE"], full=full,
                                          result=solved, solved=others)
        # the message is built before the file is renamed into place: a failure here leaves
        # no file behind
        model = f"{args.model} full-model" if full else args.model
        text = (f"wrote {payload['count']} {model} mode shapes at {args.omega:g} rad/s to "
                f"{args.vtu}: {_mode_list(spectrum)}\n{accuracy_line(spectrum)}\n"
                f"{_shape_line(payload, spectrum['tolerance'], spectrum['met'])}")
    return text


def _modes_spectrum(args: argparse.Namespace, scene):
    """``frequencies --method fe --json`` of the request, the selector's own solve of the
    chosen mesh (None when it made several) and its solves of other meshes, so neither the
    shapes nor the check meshes of their estimate that it solved are solved again."""
    from compare.routes import fe_payloads
    from compare.scenes.beam_scene import fe_beam
    from compare.scenes.case import DEFAULT_RTOL
    from compare.selection.commands import accuracy_fields
    from compare.selection.spectral import select_spectrum

    plane = args.plane or scene.plane
    answer = select_spectrum(scene, plane, "prescribed", args.model, [args.omega], args.count,
                             checked_rtol(args) or DEFAULT_RTOL, route="fe",
                             elements=args.elements, full=args.full)
    solved = answer.results[0] if len(answer.results) == 1 else None
    payload = fe_payloads.frequencies_payload(fe_beam(scene, plane), args.model, args.omega,
                                              args.count, answer.model.size,
                                              full=answer.model.full, result=solved)
    return payload | accuracy_fields(answer), solved, answer.solves


def _shape_line(payload: dict, tolerance: float, frequencies_met: bool) -> str:
    """The largest shape estimate (which field), and whether the shapes meet the tolerance.

    An estimate is good to its measured band (estimate/true 1.4–2.1, docs/guide/commands.md),
    so it is printed with the digits a relative accuracy of 1 needs (two).
    """
    from compare.output.digits import significant_digits

    largest = payload["largest_shape_error"]
    if largest is None:
        return "shape error: no shapes written"
    d = significant_digits(1.0, minimum=2)
    if largest["error"] is None:
        return (f"shape error of {largest['field']} not estimated: {largest['note']}; the "
                f"shapes are written but their accuracy is unknown")
    line = (f"shape error <= {largest['error']:.{d - 1}e} (max-norm, relative to each "
            f"field's largest displacement; largest: {largest['field']}, checked on NE = "
            f"{' and '.join(str(n) for n in payload['shape_check_elements'])})")
    if largest["error"] > tolerance:
        line += (f"\nSHAPES NOT MET: {largest['field']} estimated {largest['error']:.{d - 1}e}"
                 f" > {tolerance:.1e}")
        if largest["roundoff"] >= largest["error"] / 2:
            line += (" (round-off of the solve: the field is a small part of its mode, and "
                     "a finer mesh only raises it)")
        else:
            suggested = _elements_for(payload["elements"], largest["error"], tolerance)
            line += (" (the shapes converge more slowly than the frequencies)" if
                     frequencies_met else "") + f"; --elements {suggested} should meet it"
    return line


def _elements_for(elements: int, error: float, tolerance: float) -> int:
    """The mesh (a multiple of 4) on which an h⁴ error ``error`` on ``elements`` elements
    falls to half of ``tolerance``."""
    import math

    return 4 * math.ceil(elements * (2 * error / tolerance) ** 0.25 / 4)


def _mode_list(spectrum: dict) -> str:
    """Each mode's frequency, or its instability and growth rate (past a critical speed), with
    the digits the tolerance needs (printed to 6, a frequency met at 1e-8 read 1.7e-6 off)."""
    from compare.output.digits import significant_digits

    d = significant_digits(spectrum.get("tolerance"))
    items = []
    for f, kind, growth, flutter in zip(spectrum["frequencies_hz"], spectrum["instability"],
                                        spectrum["growth_rate_1_s"],
                                        spectrum["flutter_frequency_hz"], strict=True):
        if f is not None:
            items.append(f"{f:.{d}g} Hz")
        elif kind == "flutter":
            items.append(f"flutter at {flutter:.{d}g} Hz (growth rate {growth:.{d}g} 1/s)")
        else:
            items.append(f"divergence (growth rate {growth:.{d}g} 1/s)")
    return ", ".join(items)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``modes`` to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("modes", help="write mode shapes to a VTU file (ParaView)")
    route_options(p)
    p.add_argument("--model", choices=MODELS, default="foam")
    p.add_argument("--omega", type=real, default=0.0, metavar="W")
    p.add_argument("--count", type=integer, default=5, metavar="K")
    p.add_argument("--vtu", required=True, metavar="FILE.vtu")
    full_option(p)
    rtol_option(p)
    p.set_defaults(run=_modes)
