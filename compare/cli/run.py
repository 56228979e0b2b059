"""``flexsat run SCENE.toml``: every analysis of a scene, each with a model chosen to meet its
tolerance, one JSON file per analysis plus ``summary.json`` (docs/guide/scenes.md)."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from compare.cli.common import UsageError
from compare.selection.records import EXIT_NOT_MET

__all__ = ["register", "Outcome", "EXIT_NOT_MET", "SUMMARY"]

SUMMARY = "summary.json"


class Outcome(str):
    """Command output that also carries the exit status (1 when a tolerance was not met)."""

    exit_code: int = 0

    def __new__(cls, text: str, exit_code: int = 0) -> Outcome:
        obj = super().__new__(cls, text)
        obj.exit_code = exit_code
        return obj


def _owned(directory: Path) -> set[str]:
    """Files a previous ``flexsat run`` wrote into ``directory`` (its summary lists them)."""
    summary = directory / SUMMARY
    if not summary.exists():
        return set()
    try:
        data = json.loads(summary.read_text())
    except (OSError, ValueError):
        return set()
    if not isinstance(data, dict) or data.get("written_by") != "flexsat run":
        return set()
    files = data.get("files", [])
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return set()  # not a summary flexsat wrote: nothing in the folder is ours
    return set(files) | {SUMMARY}


def _check_writable(folder: Path, directory: Path) -> None:
    """Refuse before anything is computed a folder the result files cannot be written in."""
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"flexsat: error: --out {directory}: folder {str(folder)!r} is not "
                         "writable")


def _check_out(directory: Path, names: list[str], default: bool) -> None:
    if directory.exists() and not directory.is_dir():
        raise UsageError(f"flexsat: error: --out {directory} exists and is not a folder")
    if not directory.exists():
        # the documented default runs/<scene> may create runs/; a folder the user names must
        # have a parent already (a typo should not create a tree)
        if default and not directory.parent.exists():
            _check_writable(directory.parent.parent, directory)
            return
        if not directory.parent.is_dir():
            raise UsageError(f"flexsat: error: --out {directory}: parent folder does not exist")
        _check_writable(directory.parent, directory)
        return
    _check_writable(directory, directory)
    owned = _owned(directory)
    for name in names + [SUMMARY]:
        if (directory / name).exists() and name not in owned:
            raise UsageError(f"flexsat: error: --out {directory}: refusing to overwrite "
                             f"{name}, which flexsat run did not write")


def _run(args: argparse.Namespace) -> Outcome:
    from compare.output.files import atomic_paths, to_json
    from compare.scenes.beam_scene import SceneError
    from compare.scenes.parse import load_case
    from compare.selection.case_runner import run_case
    from compare.selection.report_text import summary_payload, summary_text

    case = load_case(args.scene)
    if not case.analyses:
        raise SceneError(f"{case.source}: no [[analysis]] tables: nothing to run")
    stem = Path(args.scene).stem
    out = Path(args.out) if args.out else Path("runs") / stem
    names = [f"{a.name}.json" for a in case.analyses]
    if SUMMARY in names:  # its result would be written, then replaced by the summary
        row = names.index(SUMMARY) + 1
        raise UsageError(f"flexsat: error: {case.source}: [[analysis]] {row} name 'summary' "
                         f"is taken by the run's {SUMMARY}; choose another name")
    _check_out(out, names, default=args.out is None)
    results = run_case(case)
    title = f"{stem}: {len(results)} analyses"
    out.mkdir(parents=args.out is None, exist_ok=True)
    texts = {name: to_json({"scene": case.source, **result.to_dict()})
             for result, name in zip(results, names, strict=True)}
    files = {result.name: name for result, name in zip(results, names, strict=True)}
    summary = summary_payload(case.source, title, results, files)
    summary_json = to_json(summary)
    texts[SUMMARY] = summary_json
    # every file of the run appears, or none: an interruption midway left a mix of this
    # run's files and the previous run's
    with atomic_paths([out / name for name in texts]) as staged:
        for tmp, text in zip(staged, texts.values(), strict=True):
            tmp.write_text(text)
    code = 0 if summary["met"] else EXIT_NOT_MET
    if args.json:
        return Outcome(summary_json, code)
    return Outcome(summary_text(title, results) + f"\nwrote {len(files) + 1} files to {out}",
                   code)


def _validate(args: argparse.Namespace) -> str:
    from dataclasses import asdict

    from compare.output.files import atomic_path, check_destinations, to_json
    from compare.selection.validation import (
        validate_selection,
        validation_markdown,
        validation_summary,
    )

    if args.out is not None and not args.out.endswith(".md"):
        raise UsageError(f"flexsat: error: --out must name a .md file, got {args.out!r}")
    # before the minutes of validation: a folder, an unwritable or missing folder
    check_destinations({"--out": args.out})
    rows = validate_selection(quick=args.quick)
    text = validation_markdown(rows)
    if args.out:
        with atomic_path(args.out) as tmp:
            tmp.write_text("# Model selection: validation\n\n" + text + "\n", encoding="utf-8")
    if args.json:
        return to_json({"summary": validation_summary(rows),
                        "rows": [asdict(r) for r in rows]})
    return text


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``flexsat run`` and ``flexsat validate-selection`` to the sub-parsers."""
    p = sub.add_parser("validate-selection",
                       help="check the model selector against over-resolved references")
    p.add_argument("--quick", action="store_true", help="4 scenes instead of 22")
    p.add_argument("--out", metavar="FILE.md", help="also write the table as Markdown")
    p.add_argument("--json", action="store_true", help="print rows and summary as JSON")
    p.set_defaults(run=_validate)

    p = sub.add_parser("run", help="run every analysis of a scene file, each with the "
                       "smallest model that meets its tolerance")
    p.add_argument("scene", metavar="SCENE.toml", help="scene file (docs/guide/scenes.md)")
    p.add_argument("--out", metavar="DIR",
                   help="folder for the result files (default runs/<scene name>)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=_run)
