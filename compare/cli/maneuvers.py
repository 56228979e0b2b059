"""``flexsat simulate``: spin-up and torque maneuvers of the assumed-mode model."""

from __future__ import annotations

import argparse
import dataclasses

from compare.cli.common import (
    MAX_MODES,
    MAX_SAMPLES,
    Parser,
    RunFailure,
    UsageError,
    check_size,
    full_option,
    integer,
    real,
    scene_of,
)

__all__ = ["register", "MIN_SAMPLES"]

MIN_SAMPLES = 400  # trajectories are written at no fewer dense-output samples


def _simulate(args: argparse.Namespace) -> str:
    from compare.output.progress import compile_notice
    from compare.scenes.case import MIN_T_END_S

    spans = {"--t-end": args.t_end, "--tf": getattr(args, "tf", None),
             "--period": getattr(args, "period", None)}
    for flag, span in spans.items():  # before any compile; the run is split at t_f or T
        if span is not None and not span >= MIN_T_END_S:
            raise UsageError(f"flexsat: error: {flag} must be >= {MIN_T_END_S:g} s (the "
                             f"integrators' step floor is 1e-14·max(1, t) s), got {span!r}")

    with compile_notice("the maneuver kernels and DOP853"):  # at import, on a cold cache
        from amm.simulation import DEFAULT_MAX_STEPS, StepBudgetError
    from amm.maneuvers import SpinUp, TorqueSlew
    from compare.output.files import atomic_paths, check_destinations, check_suffix, to_json
    from compare.routes import maneuver_runs
    from compare.scenes.beam_scene import amm_satellite
    from compare.scenes.scales import check_spin
    from compare.selection import commands

    check_destinations({"--csv": args.csv, "--plot": args.plot})
    check_suffix("--plot", args.plot, ".png")
    check_size("--samples", args.samples, MIN_SAMPLES, MAX_SAMPLES, " (memory)")
    check_size("--modes", args.modes, 1, MAX_MODES)
    scene = scene_of(args)
    if scene.plane != "in":
        # an in-plane slew does not excite flapwise bending: running it would ignore the key
        raise UsageError(f"{args.scene}: [beam] plane = {scene.plane!r}, but simulate models "
                         "in-plane (chordwise) bending only; use plane = 'in'")
    if args.maneuver == "slew":
        check_spin(scene, args.wf, "--wf")
    else:
        if scene.hub_inertia is None:
            raise UsageError(f"flexsat: error: {args.scene}: the torque slew turns a free hub, "
                             "whose [hub] inertia the scene does not give (kg·m², > 0)")
        rate = abs(args.tau0) * args.period / scene.hub_inertia
        check_spin(scene, rate, "--tau0 * --period / hub inertia (the hub rate it gives)")
    # the spin-up prescribes the hub: its inertia is not needed there
    satellite = amm_satellite(scene, "in", hub="prescribed" if args.maneuver == "slew"
                              else "free")
    if args.maneuver == "slew":
        maneuver = SpinUp(args.wf, args.tf)
        title = f"spin-up to w_f = {args.wf:g} rad/s in t_f = {args.tf:g} s"
    else:
        maneuver = TorqueSlew(args.tau0, args.period)
        title = f"torque slew, tau0 = {args.tau0:g} N m, T = {args.period:g} s"
    t_end = args.t_end if args.t_end is not None else (60.0 if args.maneuver == "slew" else 40.0)

    max_steps = DEFAULT_MAX_STEPS if args.max_steps is None else args.max_steps
    if args.cutoff is not None and args.integrator != "residual":
        raise UsageError("flexsat: error: --cutoff applies to --integrator residual only")
    if max_steps < 1:
        raise UsageError(f"flexsat: error: --max-steps must be >= 1, got {max_steps}")

    if args.atol_tip is not None and not 1e-12 <= args.atol_tip <= satellite.length:
        raise UsageError(f"flexsat: error: --atol-tip must be in [1e-12, {satellite.length:g}] "
                         f"m, got {args.atol_tip!r}")
    def refused(exc: StepBudgetError) -> UsageError:
        return UsageError(
            f"flexsat: error: --t-end {t_end:g} s needs at least {exc.estimate} steps "
            f"(step capped at {exc.step_s:.3g} s by {exc.cap_reason}), beyond "
            f"the budget of {max_steps}: shorten --t-end or raise --max-steps")

    full = args.full
    if args.integrator == "residual":
        if full:
            raise UsageError("flexsat: error: --integrator residual holds high bending modes "
                             "quasi-static in the simplified model: not with --full")
        full = False  # the method asked for is the simplified model's
    if args.integrator in ("auto", "exponential"):
        # the selection flies the full model and many modes with it: compiled here, where
        # the notice can say so, rather than silently inside the first run
        with compile_notice("the exponential integrator"):
            import amm.exponential  # noqa: F401
    try:
        selected = commands.maneuver_model(scene, maneuver, args.model, t_end,
                                           atol_tip_m=args.atol_tip, modes=args.modes,
                                           full=full,
                                           # the selection's check runs (richer basis, axial
                                           # field) get at least the default budget
                                           max_steps=max(max_steps, DEFAULT_MAX_STEPS))
    except StepBudgetError as exc:
        raise refused(exc) from None
    modes, full = selected.model.size, selected.model.full

    def fly(model: str):
        from compare.output.progress import TimeProgress

        progress = TimeProgress(t_end, f"{model.upper()} {args.maneuver}")  # a terminal only
        try:
            trajectory = maneuver_runs.run(satellite, maneuver, model, t_end, modes,
                                           full, args.integrator, args.samples, max_steps,
                                           args.cutoff, progress=progress)
        except StepBudgetError as exc:
            raise refused(exc) from None
        finally:
            progress.close()
        if trajectory.status == "failed":
            raise RunFailure(f"flexsat: error: {model.upper()} run failed: "
                             f"{trajectory.stop_reason}"
                             + ("; raise --max-steps" if "budget" in (trajectory.stop_reason
                                                                      or "") else ""))
        return trajectory

    trajectory = fly(args.model)
    share, share_warning = maneuver_runs.integrator_share(selected.value, selected.units,
                                                          trajectory)
    selected = dataclasses.replace(selected, budget={**selected.budget, "integrator": share})
    wanted = [p for p in (args.csv, args.plot) if p]
    with atomic_paths(wanted) as staged:  # every file appears, or none
        paths = dict(zip(wanted, staged, strict=True))
        if args.csv:
            maneuver_runs.write_trajectory_csv(paths[args.csv], trajectory)
        if args.plot:
            other = fly("tlam" if args.model == "foam" else "foam")
            pair = [trajectory, other] if args.model == "foam" else [other, trajectory]
            maneuver_runs.write_response_plot(paths[args.plot], pair, title)
    summary = trajectory.summary() | commands.accuracy_fields(selected)
    summary["warnings"] = maneuver_runs.deflection_warnings(trajectory, satellite.length)
    if share_warning:
        summary["warnings"].append(share_warning)
    if args.json:
        return to_json(summary)
    lines = [f"{args.model.upper()} {title}, {t_end:g} s, {modes} modes "
             f"({'explicit' if args.modes is not None else 'chosen'}), "
             f"{'full' if full else 'simplified'} model ({trajectory.method} "
             "integrator)"]
    lines += [f"  {key:<26} {value}" for key, value in summary.items()
              if key not in ("model_record", "error_budget", "warnings")]
    lines += [note for note in selected.model.notes if note.startswith("axial field included")]
    lines += [f"warning: {text}" for text in summary["warnings"]]
    if not summary["met"]:
        lines.append(_not_met(summary, args.integrator == "residual" and args.full is None))
    return "\n".join(lines)


def _not_met(summary: dict, residual: bool = False) -> str:
    """One line: by how much the answer misses its tolerance, and what to change
    (``residual``: the simplified model came with ``--integrator residual``)."""
    parts = {k: v for k, v in summary["error_budget"].items() if v is not None}
    largest = max(parts, key=parts.get) if parts else None
    advice = {"axial_field": "the simplified model leaves out the axial field: "
                             + ("--integrator residual flies the simplified model only; "
                                "--integrator auto" if residual else "drop --simplified"),
              "discretization": "too few modes: drop --modes (or give more)",
              "integrator": "the integrator asked for: --integrator auto"}.get(largest, "")
    total = summary["total_estimated_error"]
    units = summary["error_units"]
    unmeasured = [k for k, v in summary["error_budget"].items() if v is None]
    if total is None:
        text = "NOT MET: the error could not be estimated"
    elif total <= summary["tolerance"] and unmeasured:
        return (f"NOT MET: {', '.join(unmeasured)} not measured (the rest totals {total:.1e} "
                f"<= tolerance {summary['tolerance']:.1e} {units}; see the warnings)")
    else:
        text = (f"NOT MET: total estimated error {total:.1e} > tolerance "
                f"{summary['tolerance']:.1e} ({units})")
    if largest is not None:
        text += f"; largest part: {largest} {parts[largest]:.1e}"
    return text + (f" ({advice})" if advice else "")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``simulate slew`` and ``simulate torque`` to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("simulate", help="fly a maneuver: spin-up (slew) or torque slew")
    maneuvers = p.add_subparsers(dest="maneuver", required=True, parser_class=Parser)
    for name, help_text in (("slew", "prescribed spin-up of the hub (paper eq. 31)"),
                            ("torque", "torque on a free hub (paper eq. 32)")):
        q = maneuvers.add_parser(name, help=help_text)
        q.add_argument("--model", choices=["foam", "tlam"], required=True)
        if name == "slew":
            q.add_argument("--wf", type=real, default=1.0, help="final hub rate (rad/s)")
            q.add_argument("--tf", type=real, default=20.0, help="spin-up time (s, >= 1e-9)")
        else:
            q.add_argument("--tau0", type=real, default=300.0, help="peak torque (N m)")
            q.add_argument("--period", type=real, default=15.0,
                           help="torque period T (s, >= 1e-9)")
        q.add_argument("--t-end", type=real, dest="t_end",
                       help="end time (s, >= 1e-9); default 60 (slew) or 40 (torque)")
        q.add_argument("--modes", type=integer, metavar="N",
                       help="assumed modes (default: the fewest meeting --atol-tip)")
        q.add_argument("--atol-tip", type=real, dest="atol_tip", metavar="M",
                       help="tip-deflection tolerance in metres the chosen modes must meet "
                       "(default 1e-6); explicit --modes win and are still estimated")
        full_option(q, "amm")
        q.add_argument("--integrator",
                       choices=["auto", "exponential", "compiled", "scipy", "residual"],
                       default="auto",
                       help="auto (default): exponential, or compiled DOP853 for the "
                       "quasi-static axial treatment; exponential: the elastic modes solved "
                       "exactly, the step set by accuracy, not by the fastest mode; compiled: "
                       "DOP853; scipy: solve_ivp's DOP853 (reference); residual: modes above "
                       "--cutoff held quasi-static (simplified model)")
        q.add_argument("--cutoff", type=real, metavar="RAD_S",
                       help="--integrator residual: highest integrated mode frequency "
                       "(rad/s, default 150)")
        q.add_argument("--max-steps", type=integer, dest="max_steps", metavar="N",
                       help="step budget of a run (default 2000000); a run estimated to "
                       "need more is refused, one that uses it up fails (exit 1)")
        q.add_argument("--samples", type=integer, default=1001, help="output samples (>= 400)")
        q.add_argument("--scene", metavar="FILE.toml")
        q.add_argument("--csv", metavar="FILE", help="write the trajectory as CSV")
        q.add_argument("--plot", metavar="FILE.png",
                       help="tip deflection (FOAM and TLAM overlaid) and phase plane")
        q.add_argument("--json", action="store_true", help="print the summary as JSON")
        q.set_defaults(run=_simulate)
