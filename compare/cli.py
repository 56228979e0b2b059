"""``flexsat`` command line: argument parsing, dispatch and printing only.

Every user error (bad option value, bad scene file, impossible request) ends with one line on
stderr and exit code 2, and nothing written.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from . import amm_commands, fe_commands, maneuver_commands, plots
from .output import atomic_path, frequency_table, to_json, write_csv
from .scene import PAPER_SCENE, Scene, SceneError, amm_satellite, fe_beam, load_scene

__all__ = ["main", "build_parser"]

EXIT_USAGE = 2
MIN_SAMPLES = 400  # trajectories are written at no fewer dense-output samples


class UsageError(Exception):
    """A request the CLI refuses; the message is printed as is."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, no usage block
        raise UsageError(f"{self.prog}: error: {message}")


def _scene(args: argparse.Namespace) -> Scene:
    return load_scene(args.scene) if args.scene else PAPER_SCENE


def _title(payload: dict) -> str:
    if payload["method"] == "fe":
        detail = f"{payload['elements']} elements"
    else:
        detail = (f"{payload['modes']} assumed modes, hub {payload['hub']}, "
                  f"{'full' if payload['full'] else 'simplified'} model")
    return (f"{payload['method'].upper()} {payload['model']}, plane {payload['plane']}, "
            f"omega = {payload['omega_rad_s']:g} rad/s  ({detail})")


def _default(value, fallback):
    return fallback if value is None else value


def _only_for(args: argparse.Namespace, method: str, options: dict[str, object]) -> None:
    """Refuse options that belong to the other route rather than silently ignoring them."""
    for flag, value in options.items():
        given = value is not None and value is not False
        if given and args.method != method:
            raise UsageError(f"flexsat: error: {flag} applies to --method {method} only")


def _cmd_frequencies(args: argparse.Namespace) -> str:
    _only_for(args, "amm", {"--modes": args.modes, "--hub": args.hub, "--full": args.full})
    _only_for(args, "fe", {"--elements": args.elements})
    if args.method == "fe":
        payload = fe_commands.frequencies_payload(fe_beam(_scene(args), args.plane), args.model,
                                                  args.omega, args.count, args.elements)
    else:
        payload = amm_commands.frequencies_payload(
            amm_satellite(_scene(args), args.plane), args.model, args.omega, args.count,
            modes=_default(args.modes, 5), hub=_default(args.hub, "prescribed"), full=args.full)
    return to_json(payload) if args.json else frequency_table(payload, _title)


def _cmd_critical(args: argparse.Namespace) -> str:
    _only_for(args, "amm", {"--modes": args.modes})
    _only_for(args, "fe", {"--elements": args.elements})
    if args.method == "fe":
        beam = fe_beam(_scene(args), args.plane)
        payload = fe_commands.critical_speed_payload(beam, args.model, args.elements)
        plane = beam.plane
    else:
        if args.model != "tlam":
            raise UsageError("flexsat: error: --method amm computes the tlam critical speed "
                             f"only, got --model {args.model}")
        satellite = amm_satellite(_scene(args), args.plane)
        payload = amm_commands.critical_speed_payload(satellite, _default(args.modes, 5))
        plane = satellite.plane
    if args.json:
        return to_json(payload)
    speed = payload["critical_speed_rad_s"]
    if speed is None:
        return (f"{args.model} (plane {plane}) has no critical speed: "
                "the lowest omega^2 stays positive at every spin speed")
    return f"{args.model} critical speed (plane {plane}, {args.method}): {speed:.12g} rad/s"


def _cmd_campbell(args: argparse.Namespace) -> str:
    import fem_beam

    beam = fe_beam(_scene(args), args.plane)
    result = fem_beam.campbell(beam, args.model, args.omega_max, args.points, args.count,
                               args.elements)
    header, rows = fe_commands.campbell_rows(result)
    if args.plot:
        figure = plots.campbell_figure(
            result.omega_rad_s, {args.model: result.eigenvalues_rad2_s2},
            f"Campbell diagram, FE {args.model}, plane {beam.plane}")
        plots.save_figure(figure, args.plot)
    if args.csv:
        write_csv(args.csv, header, rows)
    summary = (f"FE {args.model} Campbell sweep: {args.points} speeds on [0, {args.omega_max:g}]"
               f" rad/s, {result.elements} elements, reduced basis from "
               f"{len(result.basis_speeds_rad_s)} speeds, checked error "
               f"{result.reduction_error:.2e}")
    if args.csv or args.plot:
        return summary
    lines = [summary, ",".join(header)]
    lines += [",".join("" if v is None else f"{v:.10g}" for v in row) for row in rows]
    return "\n".join(lines)


def _cmd_modes(args: argparse.Namespace) -> str:
    beam = fe_beam(_scene(args), args.plane)
    payload = fe_commands.write_modes(args.vtu, beam, args.omega, args.model, args.count,
                                      args.elements)
    return f"wrote {payload['count']} {args.model} mode shapes at {args.omega:g} rad/s to " \
           f"{payload['vtu']}"


def _cmd_simulate(args: argparse.Namespace) -> str:
    from amm.maneuvers import SpinUp, TorqueSlew

    if args.samples < MIN_SAMPLES:
        raise UsageError(f"flexsat: error: --samples must be >= {MIN_SAMPLES}, got {args.samples}")
    satellite = amm_satellite(_scene(args), "in")
    if args.maneuver == "slew":
        maneuver = SpinUp(args.wf, args.tf)
        title = f"spin-up to w_f = {args.wf:g} rad/s in t_f = {args.tf:g} s"
    else:
        maneuver = TorqueSlew(args.tau0, args.period)
        title = f"torque slew, tau0 = {args.tau0:g} N m, T = {args.period:g} s"
    t_end = args.t_end if args.t_end is not None else (60.0 if args.maneuver == "slew" else 40.0)

    def fly(model: str):
        return maneuver_commands.run(satellite, maneuver, model, t_end, args.modes, args.full,
                                     args.integrator, args.samples)

    trajectory = fly(args.model)
    if args.csv:
        maneuver_commands.write_trajectory_csv(args.csv, trajectory)
    if args.plot:
        other = fly("tlam" if args.model == "foam" else "foam")
        pair = [trajectory, other] if args.model == "foam" else [other, trajectory]
        maneuver_commands.write_response_plot(args.plot, pair, title)
    summary = trajectory.summary()
    if args.json:
        return to_json(summary)
    lines = [f"{args.model.upper()} {title}, {t_end:g} s, {args.modes} modes, "
             f"{'full' if args.full else 'simplified'} model ({args.integrator})"]
    lines += [f"  {key:<26} {value}" for key, value in summary.items()]
    return "\n".join(lines)


def _cmd_table2(args: argparse.Namespace) -> str:
    from .table2 import table2_payload, table2_text

    payload = table2_payload()
    return to_json(payload) if args.json else table2_text(payload)


def _cmd_claims(args: argparse.Namespace) -> str:
    from .claims import claims_payload, claims_text

    payload = claims_payload()
    return to_json(payload) if args.json else claims_text(payload)


def _cmd_converge(args: argparse.Namespace) -> str:
    from .convergence import converge_payload, converge_text

    payload = converge_payload(quick=args.quick)
    return to_json(payload) if args.json else converge_text(payload)


def _cmd_report(args: argparse.Namespace) -> str:
    from .report import write_report

    summary = write_report(args.out, quick=args.quick)
    return (f"wrote {summary.out_dir}/REPORT.md and {len(summary.files)} files "
            f"in {summary.wall_s:.1f} s")


def _cmd_bench(args: argparse.Namespace) -> str:
    if args.suite == "fe":
        from . import fe_bench

        text = fe_bench.bench_markdown(fe_beam(_scene(args), args.plane))
    else:
        if args.scene or args.plane:
            raise UsageError("flexsat: error: bench maneuvers runs the paper's satellite only")
        from . import maneuver_bench

        text = maneuver_bench.bench_markdown()
    if args.out:
        with atomic_path(args.out) as tmp:
            tmp.write_text(text + "\n")
        return f"wrote {args.out}"
    return text


def _common(parser: argparse.ArgumentParser, elements: bool = True,
            methods: tuple[str, ...] = ("fe",)) -> None:
    parser.add_argument("--method", choices=list(methods), default="fe",
                        help="computation route: fe (finite elements, default)"
                        + (" or amm (assumed modes)" if "amm" in methods else ""))
    parser.add_argument("--scene", metavar="FILE.toml",
                        help="scene file (default: the paper's Table I)")
    parser.add_argument("--plane", choices=["in", "out"],
                        help="bending plane, overrides the scene (default in)")
    if elements:
        parser.add_argument("--elements", type=int, metavar="NE",
                            help="mesh size (default: converged to 1e-6 for what is asked)")


def _amm_options(parser: argparse.ArgumentParser, hub: bool) -> None:
    parser.add_argument("--modes", type=int, metavar="N",
                        help="assumed modes per field, amm only (default 5, the paper's n)")
    if hub:
        parser.add_argument("--hub", choices=["prescribed", "free"],
                            help="hub rotation prescribed (default) or free, amm only")
        parser.add_argument("--full", action="store_true",
                            help="full model with the axial field, amm only")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``flexsat``."""
    parser = _Parser(prog="flexsat", description="Dynamic stiffening of rotating flexible beams.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("frequencies", help="lowest frequencies at a spin speed")
    _common(p, methods=("fe", "amm"))
    _amm_options(p, hub=True)
    p.add_argument("--model", choices=["natural", "tlam", "foam"], required=True)
    p.add_argument("--omega", type=float, default=0.0, metavar="W", help="spin speed (rad/s)")
    p.add_argument("--count", type=int, default=5, metavar="K", help="number of modes")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_cmd_frequencies)

    p = sub.add_parser("critical-speed", help="spin speed where the lowest omega^2 reaches 0")
    _common(p, methods=("fe", "amm"))
    _amm_options(p, hub=False)
    p.add_argument("--model", choices=["natural", "tlam", "foam"], default="tlam")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_cmd_critical)

    p = sub.add_parser("campbell", help="frequencies over a range of spin speeds")
    _common(p)
    p.add_argument("--model", choices=["natural", "tlam", "foam"], default="foam")
    p.add_argument("--omega-max", type=float, required=True, metavar="W")
    p.add_argument("--points", type=int, required=True, metavar="N")
    p.add_argument("--count", type=int, default=5, metavar="K")
    p.add_argument("--csv", metavar="FILE", help="write the sweep as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="write the Campbell diagram")
    p.set_defaults(run=_cmd_campbell)

    p = sub.add_parser("modes", help="write mode shapes to a VTU file (ParaView)")
    _common(p)
    p.add_argument("--model", choices=["natural", "tlam", "foam"], default="foam")
    p.add_argument("--omega", type=float, default=0.0, metavar="W")
    p.add_argument("--count", type=int, default=5, metavar="K")
    p.add_argument("--vtu", required=True, metavar="FILE.vtu")
    p.set_defaults(run=_cmd_modes)

    p = sub.add_parser("simulate", help="fly a maneuver: spin-up (slew) or torque slew")
    maneuvers = p.add_subparsers(dest="maneuver", required=True, parser_class=_Parser)
    for name, help_text in (("slew", "prescribed spin-up of the hub (paper eq. 31)"),
                            ("torque", "torque on a free hub (paper eq. 32)")):
        q = maneuvers.add_parser(name, help=help_text)
        q.add_argument("--model", choices=["foam", "tlam"], required=True)
        if name == "slew":
            q.add_argument("--wf", type=float, default=1.0, help="final hub rate (rad/s)")
            q.add_argument("--tf", type=float, default=20.0, help="spin-up time (s)")
        else:
            q.add_argument("--tau0", type=float, default=300.0, help="peak torque (N m)")
            q.add_argument("--period", type=float, default=15.0, help="torque period T (s)")
        q.add_argument("--t-end", type=float, dest="t_end",
                       help="end time (s); default 60 (slew) or 40 (torque)")
        q.add_argument("--modes", type=int, default=5, metavar="N")
        q.add_argument("--full", action="store_true", help="include the axial field")
        q.add_argument("--integrator", choices=["compiled", "scipy"], default="compiled",
                       help="compiled DOP853 (default) or scipy's solve_ivp DOP853 (reference)")
        q.add_argument("--samples", type=int, default=1001, help="output samples (>= 400)")
        q.add_argument("--scene", metavar="FILE.toml")
        q.add_argument("--csv", metavar="FILE", help="write the trajectory as CSV")
        q.add_argument("--plot", metavar="FILE.png",
                       help="tip deflection (FOAM and TLAM overlaid) and phase plane")
        q.add_argument("--json", action="store_true", help="print the summary as JSON")
        q.set_defaults(run=_cmd_simulate)

    p = sub.add_parser("table2", help="reconcile the paper's Table II with AMM and FE")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_cmd_table2)

    p = sub.add_parser("claims", help="the paper's claims with computed verdicts")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_cmd_claims)

    p = sub.add_parser("converge", help="mode-count and mesh convergence, speed vs error")
    p.add_argument("--quick", action="store_true", help="fewer points (seconds)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_cmd_converge)

    p = sub.add_parser("report", help="write REPORT.md, figures and data (default reports/)")
    p.add_argument("--out", default="reports", metavar="DIR", help="report folder")
    p.add_argument("--quick", action="store_true", help="fewer points (a few seconds)")
    p.set_defaults(run=_cmd_report)

    p = sub.add_parser("bench", help="measured speed and accuracy tables")
    p.add_argument("suite", nargs="?", choices=["fe", "maneuvers"], default="fe",
                   help="fe: eigen-solver and Campbell; maneuvers: integrators (default fe)")
    _common(p, elements=False)
    p.add_argument("--out", metavar="FILE.md", help="write the tables to a file")
    p.set_defaults(run=_cmd_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``flexsat``; returns the exit code (0, or 2 for a refused request)."""
    try:
        args = build_parser().parse_args(argv)
        print(args.run(args))
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_USAGE
    except SceneError as exc:
        print(f"flexsat: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ValueError as exc:
        print(f"flexsat: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        # the reader went away (e.g. `| head`): stop quietly, like other Unix tools
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - closing is left to exit
        return 0
    except OSError as exc:
        print(f"flexsat: error: cannot write {exc.filename}: {exc.strerror}", file=sys.stderr)
        return EXIT_USAGE
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
