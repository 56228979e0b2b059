"""``flexsat frequencies``, ``critical-speed`` and ``campbell``: spectra at spin."""

from __future__ import annotations

import argparse

from compare.cli.common import (
    MAX_FE_COUNT,
    MAX_POINTS,
    MODELS,
    UsageError,
    accuracy_line,
    advice,
    amm_options,
    check_route_sizes,
    check_size,
    checked_rtol,
    full_option,
    integer,
    only_for,
    real,
    route_options,
    rtol_option,
    scene_of,
    spin_checked,
)

__all__ = ["register"]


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


def _frequencies(args: argparse.Namespace) -> str:
    from compare.output.files import frequency_table, to_json
    from compare.selection import commands

    only_for(args, "amm", {"--modes": args.modes})
    only_for(args, "fe", {"--elements": args.elements})
    check_route_sizes(args)
    payload = commands.frequencies_payload(
        spin_checked(args, args.omega, "--omega"), args.method, args.plane, args.model,
        args.omega, args.count,
        rtol=checked_rtol(args), modes=args.modes, elements=args.elements, hub=args.hub,
        full=args.full)
    if args.json:
        return to_json(payload)
    return frequency_table(payload, _title) + "\n" + accuracy_line(payload)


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
        scene_of(args), args.method, args.plane, args.model, rtol=checked_rtol(args),
        modes=args.modes, elements=args.elements, full=args.full)
    if args.json:
        return to_json(payload)
    speed, plane = payload["critical_speed_rad_s"], payload["plane"]
    if speed is None:
        return (f"{args.model} (plane {plane}) has no critical speed: "
                "the lowest omega^2 stays positive at every spin speed")
    model = f"{args.model} full" if args.full else args.model
    return (f"{model} critical speed (plane {plane}, {args.method}): {speed:.12g} rad/s"
            f"\n{accuracy_line(payload)}")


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
    spin_checked(args, float(np.max(np.abs(speeds))), "the highest campbell speed")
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
                [float(speeds.min()), float(speeds.max())], args.count, checked_rtol(args),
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
                         else advice({"discretization": answer.estimated_error,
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


def register(sub: argparse._SubParsersAction) -> None:
    """Add the three spectral commands to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("frequencies", help="lowest frequencies at a spin speed")
    route_options(p, methods=("fe", "amm"))
    amm_options(p, hub=True)
    p.add_argument("--model", choices=MODELS, required=True)
    p.add_argument("--omega", type=real, default=0.0, metavar="W", help="spin speed (rad/s)")
    p.add_argument("--count", type=integer, default=5, metavar="K", help="number of modes")
    rtol_option(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_frequencies)

    p = sub.add_parser("critical-speed", help="spin speed where the lowest omega^2 reaches 0")
    route_options(p, methods=("fe", "amm"))
    amm_options(p, hub=False)
    # the axial field does not move the critical speed: nothing to measure
    full_option(p, measured=False)
    p.add_argument("--model", choices=MODELS, default="tlam")
    rtol_option(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_critical)

    p = sub.add_parser("campbell", help="Campbell diagram: modes tracked by MAC over spin "
                       "speeds, per-rev crossings, unstable ranges")
    route_options(p, methods=("fe", "amm"))
    amm_options(p, hub=False)
    full_option(p, "both routes")
    p.add_argument("--model", choices=MODELS, default="foam")
    p.add_argument("--speeds", metavar="SPEC",
                   help="speeds as START:STOP:POINTS or a comma-separated list (see --unit)")
    p.add_argument("--omega-max", type=real, metavar="W",
                   help="highest speed of an even sweep from 0 (with --points)")
    p.add_argument("--points", type=integer, metavar="N",
                   help="number of speeds (with --omega-max)")
    p.add_argument("--unit", choices=["rad/s", "rpm"], default="rad/s",
                   help="unit of the speeds given and of the plot axis (default rad/s)")
    p.add_argument("--count", type=integer, default=5, metavar="K")
    rtol_option(p)
    p.add_argument("--compare", action="store_true",
                   help="also run the other route and draw both (legend names mode and route)")
    p.add_argument("--per-rev", metavar="LIST",
                   help="per-rev excitation orders to draw and intersect, e.g. 1,2,3")
    p.add_argument("--dimensionless", action="store_true",
                   help="plot λ = ω√(ρAL⁴/EI) against γ = Ω√(ρAL⁴/EI)")
    p.add_argument("--csv", metavar="FILE", help="write the tracked sweep as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="write the Campbell diagram")
    p.set_defaults(run=_campbell)
