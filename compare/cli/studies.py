"""``flexsat table2``, ``claims``, ``converge``, ``report`` and ``bench``: paper and studies."""

from __future__ import annotations

import argparse

from compare.cli.common import UsageError, route_options, scene_of

__all__ = ["register"]


def _table2(args: argparse.Namespace) -> str:
    from compare.output.files import to_json
    from compare.paper.table2 import table2_payload, table2_text

    payload = table2_payload()
    return to_json(payload) if args.json else table2_text(payload)


def _claims(args: argparse.Namespace) -> str:
    from compare.output.files import to_json
    from compare.paper.claims import claims_payload, claims_text

    payload = claims_payload()
    return to_json(payload) if args.json else claims_text(payload)


def _converge(args: argparse.Namespace) -> str:
    from compare.output.files import to_json
    from compare.studies.convergence import converge_payload, converge_text

    payload = converge_payload(quick=args.quick)
    return to_json(payload) if args.json else converge_text(payload)


def _report(args: argparse.Namespace) -> str:
    from compare.report.writer import write_report

    summary = write_report(args.out, quick=args.quick)
    return (f"wrote {summary.out_dir}/REPORT.md and {len(summary.files)} files "
            f"in {summary.wall_s:.1f} s")


def _bench(args: argparse.Namespace) -> str:
    from compare.output.files import atomic_path, check_destinations

    check_destinations({"--out": args.out})

    if args.suite == "fe":
        from compare.bench import fe as fe_bench
        from compare.scenes.beam_scene import fe_beam

        text = fe_bench.bench_markdown(fe_beam(scene_of(args), args.plane))
    elif args.suite == "sweep":
        if args.scene or args.plane:
            raise UsageError("flexsat: error: bench sweep runs the paper's satellite only")
        from compare.bench import sweeps as sweep_bench

        text = sweep_bench.bench_markdown()
    else:
        if args.scene or args.plane:
            raise UsageError("flexsat: error: bench maneuvers runs the paper's satellite only")
        from compare.bench import maneuvers as maneuver_bench

        text = maneuver_bench.bench_markdown()
    if args.out:
        with atomic_path(args.out) as tmp:
            tmp.write_text(text + "\n", encoding="utf-8")
        return f"wrote {args.out}"
    return text


def register(sub: argparse._SubParsersAction) -> None:
    """Add the paper, study, report and bench commands to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("table2", help="reconcile the paper's Table II with AMM and FE")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_table2)

    p = sub.add_parser("claims", help="the paper's claims with computed verdicts")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_claims)

    p = sub.add_parser("converge", help="mode-count and mesh convergence, speed vs error")
    p.add_argument("--quick", action="store_true", help="fewer points (seconds)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_converge)

    p = sub.add_parser("report", help="write REPORT.md, figures and data (default reports/)")
    p.add_argument("--out", default="reports", metavar="DIR", help="report folder")
    p.add_argument("--quick", action="store_true", help="fewer points (a few seconds)")
    p.set_defaults(run=_report)

    p = sub.add_parser("bench", help="measured speed and accuracy tables")
    p.add_argument("suite", nargs="?", choices=["fe", "maneuvers", "sweep"], default="fe",
                   help="fe: eigen-solver and Campbell; maneuvers: integrators; "
                   "sweep: cases/s of flexsat sweep (default fe)")
    route_options(p, elements=False)
    p.add_argument("--out", metavar="FILE.md", help="write the tables to a file")
    p.set_defaults(run=_bench)
