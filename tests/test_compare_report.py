"""The quick report: every file exists, and its numbers are those of the payload functions."""

from __future__ import annotations

import csv
import io
import json
import re
import shutil
from importlib import metadata

import numpy as np
import pytest

import compare.output.plots
import compare.report.writer
from compare.errors import UsageError
from compare.output.files import to_json
from compare.output.progress import ProgressBar
from compare.paper.claims import claims_payload
from compare.paper.responses import RESPONSE_COLUMNS
from compare.paper.table2 import table2_payload
from compare.report.folder import MANIFEST, swap_in
from compare.report.writer import DETERMINISTIC_FILES, write_report
from compare.studies.convergence import converge_payload
from compare.studies.settings import QUICK

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class _CountingBar:
    """A progress bar that counts its steps (the report's two processes both tick it)."""

    made: list = []

    def __init__(self, total, enabled=None):
        self.total, self.done = total, 0
        _CountingBar.made.append(self)

    def __call__(self, label=""):
        self.done += 1

    def close(self):
        pass


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    parent = tmp_path_factory.mktemp("out")
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(compare.report.writer, "ProgressBar", _CountingBar)
        summary = write_report(parent / "report", quick=True, progress=False)
    return parent, summary


def test_the_progress_bar_counts_every_step_of_both_processes(report):
    bar = _CountingBar.made[-1]
    assert bar.done == bar.total > 40


def load(summary, name):
    return json.loads((summary.out_dir / name).read_text())


def as_json(payload):
    """The payload as it reads back from a JSON file (tuples become lists)."""
    return json.loads(to_json(payload))


def test_the_integrators_section_measures_what_it_says(report):
    # every family's error falls as its tolerance tightens, and the exponential method's step
    # count does not grow with the number of modes (n = 40 against n = 5, same rtol)
    _, summary = report
    runs = load(summary, "integrators.json")["runs"]
    families = {r["family"] for r in runs}
    assert {"DOP853, simplified n = 5", "exponential, simplified n = 40",
            "exponential, full n = 5"} <= families
    for family in families:
        errors = [r["tip_error_m"] for r in sorted((r for r in runs if r["family"] == family),
                                                   key=lambda r: -r["rtol"])]
        assert all(b < a for a, b in zip(errors, errors[1:], strict=False)), family
    steps = {(r["family"], r["rtol"]): r["steps"] for r in runs}
    assert steps["exponential, simplified n = 40", 1e-8] < \
        1.5 * steps["exponential, simplified n = 5", 1e-8]


def test_every_file_is_there_and_nothing_else_is_left(report):
    parent, summary = report
    assert [p.name for p in parent.iterdir()] == ["report"]  # no temporary folder left
    for name in DETERMINISTIC_FILES + ("REPORT.md", "run.json", "converge_timings.json",
                                       "speed_vs_error.csv", "integrators.json"):
        assert name in summary.files
    text = (summary.out_dir / "REPORT.md").read_text()
    for section in ("## Table II reconciliation", "## Claims", "## Campbell diagram",
                    "## Convergence", "## Speed against error",
                    "## Maneuver integrators: stiff models", "## Time responses",
                    "## The plant for controller design", "## How much model an answer needs",
                    "### The full (extensible) model on both routes", "### Assumed-mode bases",
                    "### Model selection", "## What was run"):
        assert section in text
    links = re.findall(r"\]\(([^)]+)\)", text)
    figures = [link for link in links if link.endswith(".png")]
    assert len(figures) == 10
    for link in links:
        path = summary.out_dir / link
        assert path.is_file(), link
        if link.endswith(".png"):
            assert path.read_bytes()[:8] == PNG_MAGIC and path.stat().st_size > 10_000


def test_key_findings_come_first_and_follow_the_payloads(report):
    _, summary = report
    text = (summary.out_dir / "REPORT.md").read_text()
    assert text.index("## Key findings") < text.index("## Table II reconciliation")
    claims = load(summary, "claims.json")["claims"]
    reproduced = sum(c["verdict"] == "reproduced" for c in claims)
    assert f"{reproduced} of {len(claims)} claims of the text are reproduced" in text
    flagged = [r for r in load(summary, "table2.json")["rows"] if not r["consistent"]]
    for row in flagged:
        assert f"{row['case']} mode {row['mode']} ({row['paper_text']} Hz)" in text


def test_table2_and_claims_files_match_the_payloads(report):
    _, summary = report
    assert load(summary, "table2.json") == as_json(table2_payload())
    assert load(summary, "claims.json") == as_json(claims_payload())


def test_converge_file_matches_the_payload_without_times(report):
    _, summary = report
    payload = as_json(converge_payload(quick=True))
    timings = payload.pop("timings")
    assert load(summary, "converge.json") == payload
    written = load(summary, "converge_timings.json")
    assert set(written.pop("provenance")) == {"flexsat_version", "git_commit"}
    assert set(written) == set(timings)
    assert len(written["fe"]) == len(timings["fe"])


def test_time_response_files_hold_the_runs(report):
    _, summary = report
    summaries = load(summary, "responses.json")
    summaries.pop("provenance")
    assert len(summaries) == 10
    for key, run in summaries.items():
        with open(summary.out_dir / "responses" / f"{key}.csv", newline="") as handle:
            rows = list(csv.reader(handle))
        assert tuple(rows[0]) == RESPONSE_COLUMNS
        data = np.array(rows[1:], dtype=float)
        assert np.all(np.isfinite(data))
        # 10 significant digits in the file: the peak read back agrees to 1e-9 relative
        peak = np.abs(data[:, RESPONSE_COLUMNS.index("tip_deflection_m")]).max()
        assert peak == pytest.approx(run["peak_tip_deflection_m"], rel=1e-9)
        assert data[-1, 0] == pytest.approx(run["t_end_s"], abs=0.1)


def test_campbell_file_has_every_curve(report):
    _, summary = report
    with open(summary.out_dir / "campbell.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    curves = 2 + 2 * len(QUICK.campbell_modes)
    assert len(rows) == curves * QUICK.campbell_points * 5
    for row in rows:
        # exactly one of frequency and growth rate is given, matching the sign of ω²
        lam = float(row["eigenvalue_rad2_s2"])
        assert (row["frequency_hz"] != "") == (lam >= 0) != (row["growth_rate_1_s"] != "")
    crosscheck = load(summary, "crosscheck.json")
    assert len(crosscheck["campbell"]["max_difference"]) == 2 * len(QUICK.campbell_modes)


def _old_report(target, *names):
    """A folder as a previous report leaves it: its files and its manifest."""
    target.mkdir()
    for name in names:
        (target / name).write_text("old")
    (target / MANIFEST).write_text("flexsat report manifest v1\n" + "\n".join(names) + "\n")


def test_a_failed_report_leaves_the_old_one_untouched(tmp_path, monkeypatch):
    target = tmp_path / "report"
    _old_report(target, "REPORT.md")

    def broken(figure, path):
        raise RuntimeError("disk full")

    monkeypatch.setattr(compare.output.plots, "save_figure", broken)
    with pytest.raises(RuntimeError, match="disk full"):
        write_report(target, quick=True, progress=False)
    assert [p.name for p in tmp_path.iterdir()] == ["report"]
    assert sorted(p.name for p in target.iterdir()) == [MANIFEST, "REPORT.md"]
    assert (target / "REPORT.md").read_text() == "old"


def test_a_finished_report_replaces_the_old_one(report, tmp_path):
    # moving a finished folder over an old one drops the old files
    _, summary = report
    target = tmp_path / "report"
    _old_report(target, "stale.txt")
    fresh = shutil.copytree(summary.out_dir, tmp_path / ".new")
    swap_in(fresh, target, str(target))
    assert not (target / "stale.txt").exists() and (target / "REPORT.md").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["report"]


def test_progress_bar_draws_only_on_a_terminal():
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    quiet, loud = io.StringIO(), Terminal()
    for stream in (quiet, loud):
        bar = ProgressBar(3, stream=stream)
        for label in ("a", "b", "c"):
            bar(label)
        bar.close()
    assert quiet.getvalue() == ""
    assert "3/3" in loud.getvalue() and loud.getvalue().endswith("\n")


def test_bad_output_folder_is_refused(tmp_path):
    with pytest.raises(UsageError, match="does not exist"):
        write_report(tmp_path / "missing" / "report", quick=True)
    (tmp_path / "file").write_text("")
    with pytest.raises(UsageError, match="not a folder"):
        write_report(tmp_path / "file", quick=True)


def test_run_json_and_every_payload_say_where_they_came_from(report):
    _, summary = report
    for name in ("run.json",) + tuple(f for f in DETERMINISTIC_FILES if f.endswith(".json")):
        origin = load(summary, name)["provenance"]
        assert origin["flexsat_version"] == metadata.version("flexsat")
        commit = origin["git_commit"]
        assert commit is None or re.fullmatch(r"[0-9a-f]{40}", commit)
    listed = (summary.out_dir / MANIFEST).read_text().splitlines()
    assert listed[0] == "flexsat report manifest v1" and tuple(listed[1:]) == summary.files


def test_a_figure_failing_in_the_worker_process_fails_the_report(tmp_path, monkeypatch):
    import os

    from matplotlib.figure import Figure

    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("one processor: every figure is rendered in this process")
    real = compare.output.plots.save_figure

    def broken_b(figure, path):
        if str(path).endswith("b.png"):
            raise RuntimeError("disk full")
        real(figure, path)

    monkeypatch.setattr(compare.output.plots, "save_figure", broken_b)
    figures = {"a.png": Figure(), "b.png": Figure()}
    with pytest.raises(RuntimeError, match=r"rendering b\.png failed in the worker process"):
        compare.output.plots.save_figures(figures, tmp_path)
    assert (tmp_path / "a.png").exists() and not (tmp_path / "b.png").exists()


def test_model_studies_meet_their_targets_in_the_report(report):
    # the acceptance pairs of the full model and the selection study, as the report shows them
    _, summary = report
    models = load(summary, "models.json")
    cross = {(r["case"], r["amm_modes"]): r["max_relative_difference"]
             for r in models["full_model_cross_check"]}
    assert cross[("Table I, Ω = 1 rad/s", 20)] <= 1e-8
    assert cross[("α = 70, γ = 50", 120)] <= 1e-6
    exponents = [r["local_exponent"] for r in models["full_model_correction"]
                 if r["local_exponent"] is not None]
    assert all(abs(e - 2) < 0.01 for e in exponents)
    selection = load(summary, "selection.json")["selection_summary"]
    assert selection["within_tolerance"] == selection["answered"] > 0


@pytest.mark.slow
def test_model_studies_split_into_tasks_equal_the_section_computed_whole(report):
    # the report runs the full-model, bases and selection studies as separate tasks (in two
    # processes) and lays them out together: the numbers must be those of one serial call
    # with the same BLAS threads (one: other thread counts sum in another order and move the
    # last digits)
    from compare.report.models_section import models_section
    from compare.report.schedule import single_blas_thread

    _, summary = report
    with single_blas_thread():
        whole = models_section(quick=True)
    assert load(summary, "models.json") == {**as_json(whole.payload),
                                            "provenance": load(summary, "models.json")
                                            ["provenance"]}
    untimed = ("time_s", "largest_time_s", "paper_n5_time_s")
    written = load(summary, "selection.json")["selection_rows"]
    expected = as_json(whole.timed_payload)["selection_rows"]
    assert [{k: v for k, v in r.items() if k not in untimed} for r in written] == \
        [{k: v for k, v in r.items() if k not in untimed} for r in expected]
