"""``flexsat sweep``: many maneuvers or frequency cases over a grid of parameters."""

from __future__ import annotations

import argparse
import os

from compare.cli.common import (
    MAX_FE_COUNT,
    RunFailure,
    UsageError,
    check_amm_count,
    check_size,
    full_option,
    integer,
    real,
)

__all__ = ["register"]


def _check_spins(kind: str, cases) -> None:
    """Refuse up front, as the single commands do, a grid point whose spin is beyond what the
    beam's scales allow (it would otherwise be recorded as an overflow error)."""
    from compare.scenes.scales import check_spin

    for case in cases:
        s = case.settings
        if kind == "frequencies":
            spin, flag = s["omega"], "--param omega"
        elif kind == "slew":
            spin, flag = s["wf"], "--param wf"
        else:
            if case.scene.hub_inertia is None:
                # a torque slew turns a free hub: every case would be the same error record
                raise UsageError("flexsat: error: a torque sweep turns a free hub, whose [hub] "
                                 "inertia the scene does not give (kg·m², > 0; or --param "
                                 "hub_inertia=...)")
            spin = abs(s["tau0"]) * s["period"] / case.scene.hub_inertia
            flag = "--param tau0 * period / hub inertia (the hub rate it gives)"
        try:
            check_spin(case.scene, spin, flag)
        except UsageError:
            raise
        except (ValueError, ArithmeticError):
            continue  # a structure out of its range: that case is recorded as an error


def _check_case_count(parameters, max_cases: int | None) -> None:
    """Refuse, before anything runs, a grid larger than ``--max-cases`` (default
    DEFAULT_MAX_CASES, chosen from the measured cost of a case; at most MAX_CASES, memory)."""
    from compare.sweeps.grid import DEFAULT_MAX_CASES, MAX_CASES, case_count

    check_size("--max-cases", max_cases, 1, MAX_CASES, " (the table is held in memory)")
    cap = DEFAULT_MAX_CASES if max_cases is None else max_cases
    total = case_count(list(parameters))
    if total <= cap:
        return
    if max_cases is None:
        raise UsageError(f"flexsat: error: --param values give {total} cases, more than the "
                         f"default cap of {cap} (0.2-1.5 s a maneuver case, 7-70 ms a "
                         "frequency case on one process); to run them give --max-cases "
                         f"{min(total, MAX_CASES)} (at most {MAX_CASES}), or split the sweep")
    raise UsageError(f"flexsat: error: --param values give {total} cases, more than "
                     f"--max-cases {cap}; raise it (at most {MAX_CASES}) or split the sweep")


def _check_out(out: str) -> None:
    """Refuse an output folder the sweep cannot write, or one holding a table, summary or
    journal no sweep wrote (it would be replaced, or appended to)."""
    from compare.sweeps.journal import JOURNAL_NAME, is_sweep_journal
    from compare.sweeps.runner import RESULTS_NAME, SUMMARY_NAME

    folder = out if os.path.isdir(out) else os.path.dirname(out) or "."
    if os.path.isdir(folder) and not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"flexsat: error: --out {out!r}: folder {folder!r} is not writable")
    if not os.path.isdir(out):
        return
    journal = os.path.join(out, JOURNAL_NAME)
    if os.path.lexists(journal):
        if not is_sweep_journal(journal):
            raise UsageError(f"flexsat: error: --out {out!r} holds {JOURNAL_NAME}, which is not "
                             "a flexsat sweep journal; refusing to append to it (name an "
                             "empty or new folder, or a previous sweep's)")
        return
    for name in (RESULTS_NAME, SUMMARY_NAME):
        if os.path.lexists(os.path.join(out, name)):
            raise UsageError(f"flexsat: error: --out {out!r} holds {name}, which no flexsat "
                             f"sweep wrote (there is no {JOURNAL_NAME} beside it); refusing "
                             "to replace it (name an empty or new folder)")


def _sweep(args: argparse.Namespace) -> str:
    from compare.cli.common import scene_of
    from compare.sweeps.grid import parse_parameter
    from compare.sweeps.runner import SweepSpec, run_sweep

    kind = args.kind
    if kind != "frequencies":
        if args.method == "fe":
            raise UsageError("flexsat: error: --method fe applies to --kind frequencies only")
        if args.model == "natural":
            raise UsageError("flexsat: error: --model natural applies to --kind frequencies only")
    if args.count < 1:
        raise UsageError(f"flexsat: error: --count must be >= 1, got {args.count}")
    if kind == "frequencies":  # as `flexsat frequencies` bounds it, not one error per case
        if args.method == "fe":
            check_size("--count", args.count, 1, MAX_FE_COUNT)
        else:
            check_amm_count(args.count, any(p.partition("=")[0].strip() == "modes"
                                            for p in args.param))
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"flexsat: error: --workers must be >= 1, got {args.workers}")
    if args.scheduler and args.workers is not None:
        raise UsageError("flexsat: error: --workers and --scheduler exclude each other "
                         "(the cluster's workers are used)")
    try:
        parameters = tuple(parse_parameter(text, kind) for text in args.param)
    except ValueError as exc:
        raise UsageError(f"flexsat: error: {exc}") from None
    _check_case_count(parameters, args.max_cases)
    args.scene = args.scene_file
    if kind == "frequencies" and args.atol_tip is not None:
        raise UsageError("flexsat: error: --atol-tip applies to --kind torque or slew only "
                         "(frequency cases take --rtol)")
    if kind != "frequencies" and args.rtol is not None:
        raise UsageError("flexsat: error: --rtol applies to --kind frequencies only "
                         "(maneuver cases take --atol-tip)")
    spec = SweepSpec(kind=kind, parameters=parameters, scene=scene_of(args),
                     scene_source=args.scene_file, model=args.model, method=args.method,
                     full=args.full, count=args.count, rtol=args.rtol,
                     atol_tip_m=args.atol_tip)
    try:
        from compare.sweeps.grid import grid
        from compare.sweeps.runner import plan

        grid(list(parameters))
        cases = plan(spec)  # tolerance ranges and route sizes, before the folder is made
    except ValueError as exc:
        raise UsageError(f"flexsat: error: {exc}") from None
    if kind != "frequencies" and spec.scene.plane != "in":
        raise UsageError(f"flexsat: error: {args.scene_file}: [beam] plane = "
                         f"{spec.scene.plane!r}, but maneuvers are modelled for in-plane "
                         "(chordwise) bending only; use plane = 'in'")
    _check_spins(kind, cases)
    if os.path.lexists(args.out) and not os.path.isdir(args.out):
        raise UsageError(f"flexsat: error: --out {args.out!r} exists and is not a folder")
    _check_out(args.out)
    summary = run_sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler,
                        retry_failed=args.retry_failed).payload
    statuses = ", ".join(f"{n} {s}" for s, n in sorted(summary["statuses"].items()))
    rate = summary["cases_per_s"]
    speed = f", {rate:.1f} cases/s" if rate else ""
    accuracy, answered = "", summary["answered"]
    if summary["not_met"]:
        left_out = summary["not_met_by_left_out"]
        hint = (f", {left_out} by the axial field the simplified model leaves out: --full"
                if left_out else "")
        accuracy = (f"{summary['not_met']} of {answered} answers not meeting their tolerance "
                    f"(met = False{hint}); ")
    elif answered:
        accuracy = (f"all {answered} answers within their tolerance; " if answered > 1
                    else "the answer within its tolerance; ")
    report = (f"{summary['cases']} cases ({statuses}); {accuracy}ran {summary['ran_now']}, "
              f"skipped {summary['skipped_finished']} finished, {summary['backend']} backend, "
              f"{summary['wall_s']:.2f} s{speed}; wrote {args.out}/results.csv and "
              f"{args.out}/summary.json")
    failed = sum(summary["statuses"].get(s, 0) for s in ("error", "failed", "unanswered"))
    if failed:
        # the table and the summary are written (each failure with its message), but a
        # script running the sweep must not read a failure (or a case no model could
        # answer to its tolerance) as success
        raise RunFailure(f"flexsat: error: {failed} of {summary['cases']} cases failed or "
                         f"were unanswered, their messages are in {args.out}/summary.json "
                         f"(--retry-failed reruns the errors); {report}")
    return report.replace("; wrote ", "\nwrote ")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``sweep`` to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("sweep", help="run a grid of maneuvers or frequency cases (resumable)")
    p.add_argument("scene_file", nargs="?", metavar="SCENE.toml",
                   help="scene file (default: the paper's Table I)")
    p.add_argument("--kind", choices=["torque", "slew", "frequencies"], default="torque",
                   help="what each case runs (default torque)")
    p.add_argument("--param", action="append", required=True, metavar="NAME=SPEC",
                   help="varied parameter: NAME=start:stop:count or NAME=v1,v2,... "
                   "(repeat for a product grid); names: tau0 period t_end modes (torque), "
                   "wf tf t_end modes (slew), omega modes elements (frequencies), and the "
                   "scene fields length area second_moment density youngs_modulus "
                   "hub_radius tip_mass hub_inertia")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output folder: results.csv, summary.json, journal.jsonl")
    p.add_argument("--model", choices=["foam", "tlam", "natural"], default="foam")
    p.add_argument("--method", choices=["amm", "fe"], default="amm",
                   help="route of frequency cases (maneuvers are amm)")
    full_option(p, "amm and fe")
    p.add_argument("--rtol", type=real, metavar="R",
                   help="frequency cases: relative tolerance the chosen model must meet "
                   "(default 1e-6); a swept or given modes/elements wins and is still "
                   "estimated")
    p.add_argument("--atol-tip", type=real, dest="atol_tip", metavar="M",
                   help="maneuver cases: tip-deflection tolerance in metres the chosen modes "
                   "must meet (default 1e-6); a swept or given modes wins and is still "
                   "estimated")
    p.add_argument("--count", type=integer, default=5, metavar="K",
                   help="frequencies per case (frequency sweeps)")
    p.add_argument("--workers", type=integer, metavar="N",
                   help="worker processes (default: all processors; 1 = this process)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on the Dask cluster at this scheduler address (flexsat[dask])")
    p.add_argument("--max-cases", type=integer, dest="max_cases", metavar="N",
                   help="largest grid the sweep runs (1-100000, default 10000: about 0.2-1.5 "
                   "s a maneuver case, 7-70 ms a frequency case on one process)")
    p.add_argument("--retry-failed", action="store_true",
                   help="run again the cases recorded with status error")
    p.set_defaults(run=_sweep)
