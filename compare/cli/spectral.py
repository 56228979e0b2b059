"""``flexsat frequencies``, ``critical-speed``, ``campbell`` and ``modes``: spectra at spin."""

from __future__ import annotations

import argparse

from compare.cli.common import (
    MAX_FE_COUNT,
    MAX_POINTS,
    UsageError,
    amm_options,
    check_route_sizes,
    check_size,
    full_option,
    integer,
    only_for,
    real,
    route_options,
    scene_of,
)

__all__ = ["register"]

_MODELS = ["natural", "tlam", "foam"]


def _title(payload: dict) -> str:
    if payload["method"] == "fe":
        detail = (f"{payload['elements']} elements"
                  + (", hub free" if payload.get("hub") == "free" else "")
                  + (", full model" if payload["full"] else ""))
    else:
        detail = (f"{payload['modes']} assumed modes, hub {payload['hub']}, "
                  f"{'full' if payload['full'] else 'simplified'} model")
    return (f"{payload['method'].upper()} {payload['model']}, plane {payload['plane']}, "
            f"omega = {payload['omega_rad_s']:g} rad/s  ({detail})")


def _rtol(args: argparse.Namespace) -> float | None:
    """``--rtol`` checked against the range the selector can deliver."""
    from compare.scenes.parse import RTOL_RANGE

    low, high = RTOL_RANGE
    if args.rtol is not None and not low <= args.rtol <= high:
        raise UsageError(f"flexsat: error: --rtol must be in [{low:g}, {high:g}], "
                         f"got {args.rtol!r}")
    return args.rtol


def _spin_checked(args: argparse.Namespace, omega: float, flag: str):
    """The scene, after refusing a spin beyond what the beam's scales allow."""
    from compare.scenes.scales import check_spin

    scene = scene_of(args)
    check_spin(scene, omega, flag)
    return scene


def _frequencies(args: argparse.Namespace) -> str:
    from compare.output.files import frequency_table, to_json
    from compare.selection import commands

    only_for(args, "amm", {"--modes": args.modes})
    only_for(args, "fe", {"--elements": args.elements})
    check_route_sizes(args)
    payload = commands.frequencies_payload(
        _spin_checked(args, args.omega, "--omega"), args.method, args.plane, args.model,
        args.omega, args.count,
        rtol=_rtol(args), modes=args.modes, elements=args.elements, hub=args.hub,
        full=args.full)
    if args.json:
        return to_json(payload)
    return frequency_table(payload, _title) + "\n" + _accuracy_line(payload)


def _accuracy_line(payload: dict) -> str:
    record = payload["model_record"]
    left = [x for x in record["left_out"] if x["effect"] is not None]
    extra = "".join(f", {x['what']} left out ({x['effect']:.1e})" for x in left)
    line = (f"estimated error {payload['estimated_error']:.1e} ({payload['error_units']}, "
            f"tolerance {payload['tolerance']:.1e}{extra}); "
            f"{'explicit' if record['explicit'] else 'chosen'} model {record['route']} "
            f"{'n' if record['route'] == 'amm' else 'NE'} = "
            f"{record.get('n', record.get('NE'))}")
    # the user did not ask for the full model: say why it was built
    line += "".join(f"\n{note}" for note in record["notes"]
                    if note.startswith("axial field included"))
    if not payload["met"]:
        unmeasured = [k for k, v in payload["error_budget"].items() if v is None]
        total, tolerance = payload["total_estimated_error"], payload["tolerance"]
        if total is not None and total <= tolerance and unmeasured:
            line += (f"\nNOT MET: {', '.join(unmeasured)} not measured (the rest totals "
                     f"{total:.1e} <= {tolerance:.1e})")
        else:
            line += (f"\nNOT MET: total estimated error {total:.1e} > {tolerance:.1e}"
                     + _advice(payload["error_budget"], record["explicit"], record["route"]))
    return line


def _advice(budget: dict, explicit: bool, route: str) -> str:
    """What to change, for the largest part of a missed error budget ('' when unknown)."""
    parts = {k: v for k, v in budget.items() if v is not None}
    largest = max(parts, key=parts.get) if parts else None
    if largest == "axial_field":
        return " (the simplified model leaves out the axial field: drop --simplified)"
    if largest == "discretization" and explicit:
        flag = "--modes" if route == "amm" else "--elements"
        return f" (too coarse a model: drop {flag} and the tolerance chooses it, or give more)"
    return ""


def _critical(args: argparse.Namespace) -> str:
    from compare.output.files import to_json
    from compare.selection import commands

    only_for(args, "amm", {"--modes": args.modes})
    only_for(args, "fe", {"--elements": args.elements, "--full": args.full})
    check_route_sizes(args)
    if args.method == "amm" and args.model != "tlam":
        raise UsageError("flexsat: error: --method amm computes the tlam critical speed "
                         f"only, got --model {args.model}")
    payload = commands.critical_speed_payload(
        scene_of(args), args.method, args.plane, args.model, rtol=_rtol(args),
        modes=args.modes, elements=args.elements, full=args.full)
    if args.json:
        return to_json(payload)
    speed, plane = payload["critical_speed_rad_s"], payload["plane"]
    if speed is None:
        return (f"{args.model} (plane {plane}) has no critical speed: "
                "the lowest omega^2 stays positive at every spin speed")
    model = f"{args.model} full" if args.full else args.model
    return (f"{model} critical speed (plane {plane}, {args.method}): {speed:.12g} rad/s"
            f"\n{_accuracy_line(payload)}")


def _campbell_speeds(args: argparse.Namespace):
    import numpy as np

    from compare.studies.campbell import parse_speeds

    if args.speeds is not None:
        if args.omega_max is not None or args.points is not None:
            raise UsageError("flexsat: error: give either --speeds or --omega-max with "
                             "--points, not both")
        return parse_speeds(args.speeds, args.unit)
    if args.omega_max is None or args.points is None:
        raise UsageError("flexsat: error: campbell needs --speeds, or --omega-max with "
                         "--points")
    check_size("--points", args.points, 2, MAX_POINTS)
    factor = 2 * np.pi / 60 if args.unit == "rpm" else 1.0
    if not (np.isfinite(args.omega_max) and args.omega_max > 0):
        raise UsageError(f"flexsat: error: omega_max_rad_s must be > 0, got {args.omega_max!r}")
    if args.points < 2:
        raise UsageError(f"flexsat: error: points must be an integer >= 2, got {args.points!r}")
    return np.linspace(0.0, args.omega_max * factor, args.points)


MAX_PER_REV = 1000
"""Highest per-rev order: a kP line meets a mode of frequency ω at Ω = ω/k, and the crossing
speed is root-found to 1e-10 of the sweep's top speed, so an order of 1e9 or more gave a
crossing at "0 rad/s, 0 Hz" (or a math error) instead of one at ω/k."""


def _orders(text: str | None) -> tuple[int, ...]:
    if text is None:
        return ()
    try:
        orders = tuple(int(v) for v in text.split(",") if v.strip())
    except ValueError:
        orders = ()
    if not orders or any(not 1 <= k <= MAX_PER_REV for k in orders):
        raise UsageError("flexsat: error: --per-rev must be a comma-separated list of "
                         f"integers in [1, {MAX_PER_REV}] (e.g. 1,2,3), got {text!r}")
    return orders


def _campbell(args: argparse.Namespace) -> str:
    import numpy as np

    from compare.output.files import atomic_paths, check_destinations, check_suffix, write_csv
    from compare.scenes.beam_scene import amm_satellite, fe_beam
    from compare.selection import commands
    from compare.selection.records import SelectionError
    from compare.studies import campbell as study

    # the edges are root-found to this bracket (relative to the highest speed), as crossings
    from compare.studies.mode_tracking import _ROOT_XTOL as ROOT_XTOL

    check_destinations({"--plot": args.plot, "--csv": args.csv})
    check_suffix("--plot", args.plot, ".png")
    check_route_sizes(args)
    if args.compare:  # both routes run: both bounds apply
        check_size("--count", args.count, 1, MAX_FE_COUNT)
    if not args.compare:
        only_for(args, "amm", {"--modes": args.modes})
        only_for(args, "fe", {"--elements": args.elements})
    speeds = _campbell_speeds(args)
    if speeds.size > MAX_POINTS:
        raise UsageError(f"--speeds gives {speeds.size} speeds, more than {MAX_POINTS}")
    _spin_checked(args, float(np.max(np.abs(speeds))), "the highest campbell speed")
    orders = _orders(args.per_rev)
    if args.count < 1:
        raise UsageError(f"flexsat: error: count must be an integer >= 1, got {args.count}")

    chosen, fallback = {}, {}

    def run(method: str, full: bool | None):
        # the model is chosen for --rtol at both ends of the sweep (explicit sizes win);
        # without --rtol a sweep the selector cannot converge falls back to the paper's
        # n = 5, estimated and flagged, rather than refusing a diagram
        def choose(modes):
            return commands.campbell_model(
                scene_of(args), method, args.plane, args.model,
                [float(speeds.min()), float(speeds.max())], args.count, _rtol(args),
                modes=modes, elements=args.elements if method == "fe" else None,
                full=full)

        try:
            answer = choose(args.modes if method == "amm" else None)
        except SelectionError as exc:
            if args.rtol is not None or method != "amm":
                raise
            answer = choose(5)
            fallback[method] = str(exc)
        chosen[method] = answer
        if method == "fe":
            beam = fe_beam(scene_of(args), args.plane)
            return study.fe_campbell(beam, args.model, speeds, args.count, answer.model.size,
                                     orders, full=answer.model.full)
        satellite = amm_satellite(scene_of(args), args.plane)
        return study.amm_campbell(satellite, args.model, speeds, args.count,
                                  answer.model.size, answer.model.full, orders)

    data = run(args.method, args.full)
    # the other route draws the model the first one chose: a comparison of two models would
    # print their modelling difference as the routes' disagreement
    others = [run("amm" if args.method == "fe" else "fe", data.full)] if args.compare else []
    header, rows = study.campbell_rows(data)
    wanted = [p for p in (args.plot, args.csv) if p]
    with atomic_paths(wanted) as staged:  # both files appear, or neither
        paths = dict(zip(wanted, staged, strict=True))
        if args.plot:
            from compare.output import plots
            from compare.output.campbell_plot import tracked_campbell_figure

            figure = tracked_campbell_figure(
                [data, *others], orders, dimensionless=args.dimensionless, unit=args.unit,
                title=(f"Campbell diagram, "
                       f"{' and '.join(d.route.upper() for d in [data, *others])} "
                       f"{args.model}, plane "
                       f"{data.plane}{', full model' if data.full else ''} (tracked by MAC)"))
            plots.save_figure(figure, paths[args.plot])
        if args.csv:
            write_csv(paths[args.csv], header, rows)
    lines = [f"{args.method.upper()} {args.model} Campbell sweep: {len(speeds)} speeds on "
             f"[{speeds.min():g}, {speeds.max():g}] rad/s, modes tracked by MAC (lowest "
             f"neighbour MAC {data.neighbour_mac.min():.4f}); {data.accuracy}"]
    for method, answer in chosen.items():
        how = ("fallback" if method in fallback
               else "explicit" if answer.model.explicit else "chosen")
        lines.append(f"{method} model {answer.model.label()} ({how}): estimated error "
                     f"{answer.estimated_error:.1e} relative at the ends of the sweep "
                     f"(tolerance {answer.tolerance:.1e})"
                     + ("" if answer.met else " NOT MET" + (
                         " (no assumed-mode basis reaches the tolerance over this sweep, so "
                         "the paper's n = 5 is drawn: --method fe)" if method in fallback
                         else _advice({"discretization": answer.estimated_error,
                                       **answer.budget},
                                      answer.model.explicit, answer.model.route))))
        lines += [f"{method} {note}" for note in answer.model.notes
                  if note.startswith("axial field included")]
    if data.neighbour_mac.min() < 0.9:
        step, mode = np.unravel_index(np.argmin(data.neighbour_mac), data.neighbour_mac.shape)
        lines.append(f"warning: mode tracking is ambiguous between {data.omega_rad_s[step]:.6g} "
                     f"and {data.omega_rad_s[step + 1]:.6g} rad/s ({data.labels[mode]}, MAC "
                     f"{data.neighbour_mac[step, mode]:.3f}): refine the speeds there")
    answer = chosen[args.method]
    from compare.output.digits import significant_digits

    # 10 digits unless the tolerance needs more (below rtol ~1e-9 their rounding would not
    # be within a twentieth of it)
    d = significant_digits(answer.tolerance, minimum=10)
    for start, end in data.unstable_ranges_rad_s:
        edges = [w for w in (start, end) if speeds.min() < w < speeds.max()]
        errors = [_edge_model_error(args, answer, w) for w in edges]
        lines.append(f"unstable: {data.divergence_label} for {start:.{d}g} to {end:.{d}g} rad/s"
                     + ("" if not edges or None in errors else
                        f" ({'edges' if len(edges) > 1 else 'edge'} root-found: error <= "
                        f"{2.0 * ROOT_XTOL * max(float(np.max(np.abs(speeds))), 1.0):.1e} "
                        f"rad/s, model error <= {max(errors):.1e} rad/s)"))
    for c in data.crossings:
        lines.append(f"{c.order}P crossing: {data.labels[c.mode - 1]} at {c.omega_rad_s:.{d}g} "
                     f"rad/s ({c.speed_rpm:.{d}g} rpm), {c.frequency_hz:.{d}g} Hz"
                     + _crossing_error(c, _crossing_model_error(args, answer, c)))
    if orders and not data.crossings:
        lines.append("no per-rev crossing in the speed range")
    for other in others:
        worst = float(np.max(np.abs(other.eigenvalues_rad2_s2 - data.eigenvalues_rad2_s2)
                             / np.maximum(np.abs(data.eigenvalues_rad2_s2), 1e-300)))
        lines.append(f"{other.route.upper()} route on the same speeds: largest relative ω² "
                     f"difference {worst:.2e} ({other.accuracy})")
    if not (args.csv or args.plot):
        lines.append(",".join(header))
        lines += [",".join("" if v is None else f"{v:.{d}g}" for v in row) for row in rows]
    return "\n".join(lines)


def _crossing_model_error(args: argparse.Namespace, answer, crossing) -> float | None:
    """The relative error of the crossing mode's frequency at the crossing speed: that mode's
    own estimate there on the sweep's model, plus (a simplified model) what the axial field
    changes that mode by there; None when the model left a part unmeasured.

    The sweep's estimate is the worst over every mode at both ends of the sweep (and the
    axial field's effect at the fast end): printed with it, the crossings read 80–3.8e5 ×
    their true error (experiments/audit_fe.py).
    """
    import numpy as np

    from compare.scenes.beam_scene import SceneError
    from compare.selection.gaps import SAFETY
    from compare.selection.mode_errors import mode_errors_at

    if crossing.speed_per_relative_error_rad_s is None or answer.total_error is None:
        return None
    scene = scene_of(args)
    left_out = {k: v for k, v in answer.budget.items() if k != "discretization"}
    if set(left_out) - {"axial_field"}:
        return answer.total_error  # a part this measure does not know: the sweep's total
    omega = crossing.omega_rad_s
    try:
        lam, errors, effects = mode_errors_at(
            scene, args.plane or scene.plane, args.model, answer.model.route,
            answer.model.size, answer.model.full, omega, args.count + 3,
            axial="axial_field" in left_out)
    except (ValueError, SceneError):
        return answer.total_error  # the sweep's worst, which bounds it
    # the crossing's sorted branch: the mode whose ω² is (kΩ)² there
    branch = int(np.argmin(np.abs(lam - (crossing.order * omega) ** 2)))
    estimate = float(errors[branch]) + (0.0 if effects is None else float(effects[branch]))
    # a bound, as the selection trusts its estimates: with the margin of SAFETY (an explicit
    # 6-element mesh's crossing read 0.99 of its true error, n = 3 assumed modes 0.94)
    return estimate / SAFETY


def _edge_model_error(args: argparse.Namespace, answer, edge: float) -> float | None:
    """What the model's estimated error moves an unstable edge by (rad/s): the error of the
    mode whose ω² is zero there (the product's measure near zero, against EI/(ρA L⁴)),
    divided by that ω²'s slope in Ω, with the selection's safety margin; None unknown.

    The edges were printed to 10 digits with no accuracy at all."""
    import numpy as np

    from compare.scenes.beam_scene import SceneError
    from compare.selection.gaps import SAFETY, spectrum_scale
    from compare.selection.mode_errors import chosen_spectrum, mode_errors_at

    if answer.total_error is None:
        return None
    scene = scene_of(args)
    plane, record = args.plane or scene.plane, answer.model
    left_out = {k: v for k, v in answer.budget.items() if k != "discretization"}
    if set(left_out) - {"axial_field"}:
        return None
    try:
        lam, errors, effects = mode_errors_at(scene, plane, args.model, record.route,
                                              record.size, record.full, edge, args.count + 3,
                                              axial="axial_field" in left_out,
                                              at_zero=True)
        branch = int(np.argmin(np.abs(lam)))
        step = 1e-4 * max(abs(edge), 1.0)
        above, below = (chosen_spectrum(scene, plane, args.model, record.route, record.size,
                                        record.full, edge + sign * step,
                                        args.count + 3)[branch] for sign in (1.0, -1.0))
    except (ValueError, SceneError):
        return None
    if above * below > 0.0:
        return None  # not a root of this model here (an interpolated edge): no claim
    slope = abs(above - below) / (2.0 * step)
    if slope == 0.0:
        return None
    relative = float(errors[branch]) + (0.0 if effects is None else float(effects[branch]))
    # relative of √|ω²| near zero is half the ω² error against the beam's scale
    return 2.0 * relative * max(abs(float(lam[branch])), spectrum_scale(scene)) / slope / SAFETY


def _crossing_error(crossing, model_error: float | None) -> str:
    """How far a printed crossing may be off: the root-finder's (or the grid's) bound, and
    what the model's estimated relative error of the frequencies moves it by."""
    if crossing.speed_per_relative_error_rad_s is None:
        bound = crossing.error_estimate_rad_s
        return "" if bound is None else (f"; interpolated between grid speeds, error <= "
                                         f"{bound:.1e} rad/s")
    text = f"; root-find error <= {crossing.error_estimate_rad_s:.1e} rad/s"
    if model_error is not None:
        text += (f", model error <= {model_error * crossing.speed_per_relative_error_rad_s:.1e}"
                 " rad/s")
    return text


def _modes(args: argparse.Namespace) -> str:
    from compare.output.files import atomic_path, check_destinations
    from compare.routes import fe_payloads
    from compare.scenes.beam_scene import fe_beam

    check_destinations({"--vtu": args.vtu})
    check_route_sizes(args)
    scene = _spin_checked(args, args.omega, "--omega")
    beam = fe_beam(scene, args.plane)
    if not str(args.vtu).endswith(".vtu"):
        raise UsageError(f"--vtu must name a .vtu file, got {str(args.vtu)!r}")
    # the mesh the tolerance chooses (or the one given), with the estimate of its frequencies
    spectrum, solved = _modes_spectrum(args, scene)
    full = spectrum["model_record"]["full"]
    with atomic_path(args.vtu) as tmp:
        payload = fe_payloads.write_modes(tmp, beam, args.omega, args.model, args.count,
                                          spectrum["model_record"]["NE"], full=full,
                                          result=solved)
        # the message is built before the file is renamed into place: a failure here leaves
        # no file behind
        model = f"{args.model} full-model" if full else args.model
        text = (f"wrote {payload['count']} {model} mode shapes at {args.omega:g} rad/s to "
                f"{args.vtu}: {_mode_list(spectrum)}\n{_accuracy_line(spectrum)}\n"
                f"{_shape_line(payload, spectrum['tolerance'], spectrum['met'])}")
    return text


def _modes_spectrum(args: argparse.Namespace, scene):
    """``frequencies --method fe --json`` of the request and the selector's own solve of the
    chosen mesh (None when it made several), so the shapes are not solved again."""
    from compare.routes import fe_payloads
    from compare.scenes.beam_scene import fe_beam
    from compare.scenes.case import DEFAULT_RTOL
    from compare.selection.commands import accuracy_fields
    from compare.selection.spectral import select_spectrum

    plane = args.plane or scene.plane
    answer = select_spectrum(scene, plane, "prescribed", args.model, [args.omega], args.count,
                             _rtol(args) or DEFAULT_RTOL, route="fe", elements=args.elements,
                             full=args.full)
    solved = answer.results[0] if len(answer.results) == 1 else None
    payload = fe_payloads.frequencies_payload(fe_beam(scene, plane), args.model, args.omega,
                                              args.count, answer.model.size,
                                              full=answer.model.full, result=solved)
    return payload | accuracy_fields(answer), solved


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


def _rtol_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--rtol", type=real, metavar="R",
                        help="relative tolerance the chosen model must meet (default 1e-6); "
                        "explicit --modes/--elements win and are still estimated")


def register(sub: argparse._SubParsersAction) -> None:
    """Add the four spectral commands to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("frequencies", help="lowest frequencies at a spin speed")
    route_options(p, methods=("fe", "amm"))
    amm_options(p, hub=True)
    p.add_argument("--model", choices=_MODELS, required=True)
    p.add_argument("--omega", type=real, default=0.0, metavar="W", help="spin speed (rad/s)")
    p.add_argument("--count", type=integer, default=5, metavar="K", help="number of modes")
    _rtol_option(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_frequencies)

    p = sub.add_parser("critical-speed", help="spin speed where the lowest omega^2 reaches 0")
    route_options(p, methods=("fe", "amm"))
    amm_options(p, hub=False)
    # the axial field does not move the critical speed: nothing to measure
    full_option(p, measured=False)
    p.add_argument("--model", choices=_MODELS, default="tlam")
    _rtol_option(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_critical)

    p = sub.add_parser("campbell", help="Campbell diagram: modes tracked by MAC over spin "
                       "speeds, per-rev crossings, unstable ranges")
    route_options(p, methods=("fe", "amm"))
    amm_options(p, hub=False)
    full_option(p, "both routes")
    p.add_argument("--model", choices=_MODELS, default="foam")
    p.add_argument("--speeds", metavar="SPEC",
                   help="speeds as START:STOP:POINTS or a comma-separated list (see --unit)")
    p.add_argument("--omega-max", type=real, metavar="W",
                   help="highest speed of an even sweep from 0 (with --points)")
    p.add_argument("--points", type=integer, metavar="N",
                   help="number of speeds (with --omega-max)")
    p.add_argument("--unit", choices=["rad/s", "rpm"], default="rad/s",
                   help="unit of the speeds given and of the plot axis (default rad/s)")
    p.add_argument("--count", type=integer, default=5, metavar="K")
    _rtol_option(p)
    p.add_argument("--compare", action="store_true",
                   help="also run the other route and draw both (legend names mode and route)")
    p.add_argument("--per-rev", metavar="LIST",
                   help="per-rev excitation orders to draw and intersect, e.g. 1,2,3")
    p.add_argument("--dimensionless", action="store_true",
                   help="plot λ = ω√(ρAL⁴/EI) against γ = Ω√(ρAL⁴/EI)")
    p.add_argument("--csv", metavar="FILE", help="write the tracked sweep as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="write the Campbell diagram")
    p.set_defaults(run=_campbell)

    p = sub.add_parser("modes", help="write mode shapes to a VTU file (ParaView)")
    route_options(p)
    p.add_argument("--model", choices=_MODELS, default="foam")
    p.add_argument("--omega", type=real, default=0.0, metavar="W")
    p.add_argument("--count", type=integer, default=5, metavar="K")
    p.add_argument("--vtu", required=True, metavar="FILE.vtu")
    full_option(p)
    _rtol_option(p)
    p.set_defaults(run=_modes)
