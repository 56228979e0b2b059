"""``flexsat sweep``: grid parsing, results equal to single runs, resume, failures, backends."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import replace

import pytest

import amm
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate
from compare.cli import main
from compare.scenes.beam_scene import PAPER_SCENE, amm_satellite
from compare.selection.maneuvers import integrator_rtol
from compare.sweeps.backends import default_workers
from compare.sweeps.cases import SAMPLES
from compare.sweeps.grid import grid, parse_parameter
from compare.sweeps.journal import JOURNAL_NAME
from compare.sweeps.runner import SweepSpec, run_sweep


def _rows(folder):
    with open(folder / "results.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def _summary(folder):
    return json.loads((folder / "summary.json").read_text())


def test_range_and_list_values():
    assert parse_parameter("omega=0:1:5", "frequencies").values == (0.0, 0.25, 0.5, 0.75, 1.0)
    assert parse_parameter("tip_mass=0,2.5", "torque").values == (0.0, 2.5)
    assert parse_parameter("tau0=7:7:1", "torque").values == (7.0,)
    points = grid([parse_parameter("tau0=1,2", "torque"), parse_parameter("modes=3,4,5",
                                                                          "torque")])
    assert len(points) == 6 and points[1] == {"tau0": 1.0, "modes": 4.0}


@pytest.mark.parametrize("text, kind, message", [
    ("omega=0:1:5", "torque", "not a torque sweep parameter"),
    ("tau0", "torque", "NAME=start:stop:count"),
    ("tau0=1:x:3", "torque", "'x' is not a number"),
    ("tau0=1:2:0", "torque", "count must be an integer >= 1"),
    ("tau0=1:2:2.5", "torque", "count must be an integer >= 1"),
    ("modes=3.5", "torque", "must be integers"),
    ("tau0=1:2", "torque", "start:stop:count"),
    ("tau0=1:2:1", "torque", "count of 1 needs start == stop"),
    ("tau0=nan", "torque", "finite"),
    ("tau0=1:10:1e9", "torque", "count must be <= 100000"),
    ("modes=0,5", "torque", "modes: values must be in \\[1, 200\\], got 0"),
    ("modes=300", "frequencies", "in \\[1, 200\\]"),
    ("elements=20000", "frequencies", "in \\[1, 12000\\]"),
    ("t_end=-1", "torque", "t_end: values must be >= 1e-09 s"),
    ("period=0", "torque", "period: values must be >= 1e-09 s"),
    ("tf=0:1:2", "slew", "tf: values must be >= 1e-09 s"),
])
def test_bad_parameters_are_refused(text, kind, message):
    with pytest.raises(ValueError, match=message):
        parse_parameter(text, kind)


def test_a_grid_beyond_the_case_limit_is_refused_before_it_is_built():
    big = [parse_parameter("tau0=1:2:1000", "torque"),
           parse_parameter("period=1:2:1000", "torque")]
    with pytest.raises(ValueError, match="1000000 cases, more than 100000"):
        grid(big)


def test_cli_refuses_bad_param_without_writing(tmp_path, capsys):
    out = tmp_path / "s"
    code = main(["sweep", "--kind", "frequencies", "--param", "speed=1,2", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "--param 'speed'" in err and "omega" in err and "\n" == err[-1:]
    assert err.count("\n") == 1 and not out.exists()


ACCURACY_REL = ("estimated_error_rel", "tolerance_rel", "total_estimated_error_rel")


def test_frequency_sweep_equals_single_calls(tmp_path, capsys):
    """Each row is what ``amm.frequencies`` gives with the selected modes, to round-off."""
    out = tmp_path / "f"
    assert main(["sweep", "--kind", "frequencies", "--model", "foam", "--param",
                 "omega=0:3:4", "--param", "tip_mass=0,5", "--count", "3", "--rtol", "1e-4",
                 "--full", "--out", str(out)]) == 0
    assert "8 cases (8 ok); all 8 answers within their tolerance; ran 8" in \
        capsys.readouterr().out
    rows = _rows(out)
    assert [float(r["omega"]) for r in rows[:2]] == [0.0, 0.0]
    for row in rows:
        # every answer says how accurate it is, and the full model chosen meets 1e-4
        assert all(math.isfinite(float(row[k])) for k in ACCURACY_REL)
        assert float(row["estimated_error_rel"]) <= float(row["tolerance_rel"]) == 1e-4
        assert row["met"] == "True" and row["model_explicit"] == "False"
        assert row["model_route"] == "amm" and row["model_full"] == "True"
        satellite = amm_satellite(replace(PAPER_SCENE, tip_mass=float(row["tip_mass"])),
                                  hub="prescribed")
        direct = amm.frequencies(satellite, float(row["omega"]), "foam",
                                 modes=int(row["model_modes"]), full=True)
        for k in range(3):
            got = float(row[f"mode{k + 1}_frequency_hz"])
            assert got == pytest.approx(direct.frequencies_hz[k], rel=1e-12)
    # the tip mass slows the cantilever basis down: more modes for the same tolerance
    assert int(rows[1]["model_modes"]) > int(rows[0]["model_modes"])
    summary = _summary(out)
    assert summary["cases"] == 8 and summary["statuses"] == {"ok": 8}
    assert summary["not_met"] == 0 and summary["settings"]["rtol"] == 1e-4
    # a selected case costs tens of ms: the pool is the default for frequency cases too
    parallel = default_workers() > 1
    assert summary["backend"] == ("processes" if parallel else "serial")
    assert summary["cases_per_s"] > 0


def test_selected_frequencies_equal_flexsat_frequencies(tmp_path, capsys):
    """A row and ``flexsat frequencies --json`` on the same case: the same model, the same
    numbers and the same estimate (the simplified model's axial effect included)."""
    out = tmp_path / "f"
    assert main(["sweep", "--kind", "frequencies", "--param", "omega=1.5", "--count", "3",
                 "--simplified", "--out", str(out)]) == 0
    report = capsys.readouterr().out
    assert "1 of 1 answers not meeting their tolerance (met = False, 1 by the axial" in report
    assert main(["frequencies", "--method", "amm", "--model", "foam", "--omega", "1.5",
                 "--count", "3", "--simplified", "--json"]) == 0
    single = json.loads(capsys.readouterr().out)
    row = _rows(out)[0]
    assert int(row["model_modes"]) == single["modes"] == single["model_record"]["n"]
    for k in range(3):
        assert float(row[f"mode{k + 1}_frequency_hz"]) == single["frequencies_hz"][k]
    assert float(row["estimated_error_rel"]) == single["estimated_error"]
    assert float(row["tolerance_rel"]) == single["tolerance"] == 1e-6
    assert float(row["axial_field_effect_rel"]) == single["error_budget"]["axial_field"]
    assert float(row["total_estimated_error_rel"]) == single["total_estimated_error"]
    assert row["met"] == str(single["met"]) == "False"
    assert _summary(out)["not_met"] == 1 and _summary(out)["not_met_cases"] == [0]
    # without --simplified the case builds the axial field, as the command does
    auto = tmp_path / "auto"
    assert main(["sweep", "--kind", "frequencies", "--param", "omega=1.5", "--count", "3",
                 "--out", str(auto)]) == 0
    capsys.readouterr()
    assert main(["frequencies", "--method", "amm", "--model", "foam", "--omega", "1.5",
                 "--count", "3", "--json"]) == 0
    single = json.loads(capsys.readouterr().out)
    row = _rows(auto)[0]
    assert row["model_full"] == "True" and single["full"] is True and row["met"] == "True"
    for k in range(3):
        assert float(row[f"mode{k + 1}_frequency_hz"]) == single["frequencies_hz"][k]


def _stubby():
    """Table I's beam with slenderness 70 on a zero-radius hub (docs/theory/full-model.md)."""
    return replace(PAPER_SCENE, second_moment=PAPER_SCENE.area * 10.0**2 / 70.0**2,
                   hub_radius=0.0)


def test_stubby_fast_beam_at_five_modes_says_it_misses(tmp_path):
    """γ = 10 on the stubby beam: n = 5 given explicitly is answered but says it misses
    1e-4 (by about 10x), the selected n meets it; the n = 5 estimate is the real error."""
    scene = _stubby()
    omega = 10.0 * math.sqrt(scene.bending_stiffness / (scene.mass_per_length * 10.0**4))
    parameters = (parse_parameter(f"omega={omega!r}", "frequencies"),)
    rows = {}
    for name, settings in (("explicit", {"modes": 5}), ("selected", {})):
        spec = SweepSpec("frequencies", parameters, scene, full=True, count=3, rtol=1e-4,
                         settings=settings)
        summary = run_sweep(spec, tmp_path / name, progress=False).payload
        assert summary["not_met"] == (1 if name == "explicit" else 0)
        rows[name] = _rows(tmp_path / name)[0]
    explicit, selected = rows["explicit"], rows["selected"]
    assert explicit["status"] == "ok" and explicit["met"] == "False"
    assert explicit["model_modes"] == "5" and explicit["model_explicit"] == "True"
    estimate = float(explicit["estimated_error_rel"])
    assert estimate > 5 * float(explicit["tolerance_rel"])
    assert selected["met"] == "True" and int(selected["model_modes"]) > 5
    assert float(selected["estimated_error_rel"]) <= 1e-4
    # the independent check: n = 5 is off from the selected model by what it said, within
    # the lower-bound estimator's measured range (docs/guide/accuracy.md)
    actual = max(abs(float(explicit[f"mode{k}_frequency_hz"])
                     / float(selected[f"mode{k}_frequency_hz"]) - 1) for k in (1, 2, 3))
    assert 0.8 * estimate <= actual <= 2.0 * estimate


def test_a_case_no_model_can_answer_is_unanswered_and_exits_1(tmp_path, capsys):
    """A tip mass of 5 kg needs more than 32 cantilever modes for 1e-6: no answer, no
    number, and the sweep's exit code says so after writing its table."""
    out = tmp_path / "u"
    code = main(["sweep", "--kind", "frequencies", "--param", "tip_mass=0,5", "--out",
                 str(out)])
    err = capsys.readouterr().err
    assert code == 1 and "1 of 2 cases failed or were unanswered" in err
    assert err.count("\n") == 1
    rows = _rows(out)
    assert [r["status"] for r in rows] == ["ok", "unanswered"]
    assert rows[1]["mode1_frequency_hz"] == "" and rows[1]["met"] == ""
    assert "no model meets rtol 1e-06" in rows[1]["note"]
    errors = _summary(out)["errors"]
    assert [(e["case"], e["status"]) for e in errors] == [(1, "unanswered")]


def test_unstable_case_is_reported_with_growth_rate(tmp_path):
    spec = SweepSpec("frequencies", (parse_parameter("omega=1,2.5", "frequencies"),),
                     PAPER_SCENE, model="tlam", count=2)
    run_sweep(spec, tmp_path / "u", progress=False)
    rows = _rows(tmp_path / "u")
    assert [r["status"] for r in rows] == ["ok", "unstable"]
    # TLAM past its critical speed 1.8833 rad/s diverges: no frequency, a growth rate instead
    assert rows[1]["mode1_frequency_hz"] == "" and float(rows[1]["mode1_growth_rate_1_s"]) > 0


def test_resume_skips_finished_and_keeps_failures(tmp_path):
    """Interrupted (journal cut, last line torn), then rerun: only the missing cases run."""
    out = tmp_path / "r"
    spec = SweepSpec("frequencies", (parse_parameter("length=-1,8,10,12", "frequencies"),),
                     PAPER_SCENE)
    first = run_sweep(spec, out, progress=False).payload
    assert first["ran_now"] == 4 and first["statuses"] == {"error": 1, "ok": 3}
    error = first["errors"][0]
    assert error["case"] == 0 and "length" in error["error"]
    before = _rows(out)
    lines = (out / JOURNAL_NAME).read_text().splitlines(keepends=True)
    (out / JOURNAL_NAME).write_text("".join(lines[:2]) + lines[2][:15])
    again = run_sweep(spec, out, progress=False).payload
    assert again["ran_now"] == 2 and again["skipped_finished"] == 2
    after = _rows(out)
    assert [r["key"] for r in after] == [r["key"] for r in before]
    assert [r["mode1_frequency_hz"] for r in after] == [r["mode1_frequency_hz"] for r in before]
    assert run_sweep(spec, out, progress=False).payload["ran_now"] == 0
    retried = run_sweep(spec, out, retry_failed=True, progress=False).payload
    assert retried["ran_now"] == 1 and retried["statuses"]["error"] == 1


def test_torque_sweep_in_worker_processes_equals_simulate(tmp_path, capsys):
    """Each row is the selector's run at the chosen n: ``simulate`` with those modes and the
    integrator tolerance tied to the tip tolerance gives the same numbers."""
    out = tmp_path / "t"
    assert main(["sweep", "--param", "tau0=100,300", "--param", "t_end=5", "--workers", "2",
                 "--full", "--out", str(out)]) == 0
    assert "processes backend" in capsys.readouterr().out
    rtol = integrator_rtol(1e-6, PAPER_SCENE.length)
    for row in _rows(out):
        assert row["status"] == "ok" and row["met"] == "True" and row["model_full"] == "True"
        assert float(row["estimated_error_m"]) <= 0.5 * float(row["tolerance_m"]) == 5e-7
        assert float(row["total_estimated_error_m"]) == float(row["estimated_error_m"])
        direct = simulate(amm.PAPER_SATELLITE, TorqueSlew(float(row["tau0"]), 15.0), "foam",
                          5.0, modes=int(row["model_modes"]), full=True, rtol=rtol,
                          atol=1e-2 * rtol, samples=SAMPLES).summary()
        # the same compiled algorithm on the same input: bit-for-bit up to summation order
        assert float(row["peak_tip_deflection_m"]) == pytest.approx(
            direct["peak_tip_deflection_m"], rel=1e-12)
        assert int(row["steps"]) == direct["steps"]
    summary = _summary(out)
    assert summary["workers"] == 2 and summary["settings"]["atol_tip_m"] == 1e-6


def test_resume_reruns_the_cases_whose_tolerance_changed(tmp_path):
    """The tolerance is part of a case's identity: the same one skips, a new one reruns."""
    out = tmp_path / "r"
    parameters = (parse_parameter("omega=0.5,1.5", "frequencies"),)

    def run(rtol):
        spec = SweepSpec("frequencies", parameters, PAPER_SCENE, count=2, full=True,
                         rtol=rtol)
        return run_sweep(spec, out, progress=False).payload

    assert run(None)["ran_now"] == 2
    again = run(1e-6)  # the default, given: the same cases
    assert again["ran_now"] == 0 and again["skipped_finished"] == 2
    loose = run(1e-3)
    assert loose["ran_now"] == 2 and loose["journal_records_not_in_grid"] == 2
    rows = _rows(out)
    assert {r["tolerance_rel"] for r in rows} == {"0.001"}
    assert all(int(r["model_modes"]) <= 5 for r in rows)  # a looser tolerance, fewer modes


@pytest.mark.parametrize("argv, message", [
    (["--kind", "frequencies", "--param", "omega=1", "--rtol", "0.5"],
     "--rtol must be in [1e-12, 0.1], got 0.5"),
    (["--kind", "frequencies", "--param", "omega=1", "--rtol", "nan"],
     "argument --rtol: must be a finite number"),
    (["--param", "tau0=1", "--atol-tip", "20"], "--atol-tip must be in [1e-12, 10] m, got 20"),
    (["--param", "tau0=1", "--param", "length=4,8", "--atol-tip", "5"],
     "--atol-tip must be in [1e-12, 4] m"),
    (["--param", "tau0=1", "--atol-tip", "0"], "--atol-tip must be in [1e-12, 10] m"),
    (["--param", "tau0=1", "--rtol", "1e-3"], "--rtol applies to --kind frequencies only"),
    (["--kind", "frequencies", "--param", "omega=1", "--atol-tip", "1e-3"],
     "--atol-tip applies to --kind torque or slew only"),
    (["--kind", "frequencies", "--method", "fe", "--param", "modes=5"],
     "--param modes applies to --method amm only"),
    (["--kind", "frequencies", "--param", "elements=40"],
     "--param elements applies to --method fe only"),
    # spins beyond the beam's scales, as the single commands refuse them (they were recorded
    # as overflow errors)
    (["--kind", "frequencies", "--param", "omega=0,1e300"], "--param omega 1e+300 rad/s"),
    (["--kind", "slew", "--param", "wf=1e12"], "--param wf 1e+12 rad/s"),
    (["--param", "tau0=1e300"], "--param tau0 * period / hub inertia"),
    # a torque slew on a scene without hub inertia: every case was the same error record
    (["scenes/stubby_fast_beam.toml", "--param", "tau0=1,2"],
     "a torque sweep turns a free hub, whose [hub] inertia the scene does not give"),
])
def test_cli_refuses_bad_tolerances(argv, message, tmp_path, capsys):
    out = tmp_path / "s"
    assert main(["sweep", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not out.exists()


def test_an_out_path_that_is_a_file_is_refused_and_kept(tmp_path, capsys):
    out = tmp_path / "results"
    out.write_text("someone's file")
    assert main(["sweep", "--kind", "frequencies", "--param", "omega=1", "--out",
                 str(out)]) == 2
    err = capsys.readouterr().err
    assert "exists and is not a folder" in err and err.count("\n") == 1
    assert out.read_text() == "someone's file"


def test_a_non_finite_result_is_an_error_record_not_a_crash(tmp_path, monkeypatch):
    """The journal and the table take no inf or NaN: such a case is recorded as an error."""
    from compare.sweeps import cases

    monkeypatch.setattr(cases, "_frequency_result", lambda case: {
        "status": "ok", "note": None, "result": {"estimated_error_rel": math.inf}})
    spec = SweepSpec("frequencies", (parse_parameter("omega=1", "frequencies"),), PAPER_SCENE)
    summary = run_sweep(spec, tmp_path / "n", workers=1, progress=False).payload
    assert summary["statuses"] == {"error": 1}
    assert "non-finite result in estimated_error_rel" in _rows(tmp_path / "n")[0]["note"]


def test_dask_cluster_runs_the_same_cases(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = SweepSpec("frequencies", (parse_parameter("omega=0:2:3", "frequencies"),),
                     PAPER_SCENE, count=2)
    run_sweep(spec, tmp_path / "local", progress=False)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        summary = run_sweep(spec, tmp_path / "dask", scheduler=cluster.scheduler_address,
                            progress=False).payload
    assert summary["backend"] == "dask" and summary["statuses"] == {"ok": 3}
    local, remote = _rows(tmp_path / "local"), _rows(tmp_path / "dask")
    assert [r["mode2_frequency_hz"] for r in remote] == [r["mode2_frequency_hz"] for r in local]


@pytest.mark.slow  # the client waits its 10 s connection timeout
def test_unreachable_scheduler_is_a_clear_error(tmp_path, capsys):
    pytest.importorskip("distributed")
    code = main(["sweep", "--kind", "frequencies", "--param", "omega=1", "--scheduler",
                 "tcp://127.0.0.1:9", "--out", str(tmp_path / "x")])
    assert code == 2 and "--scheduler tcp://127.0.0.1:9" in capsys.readouterr().err


@pytest.mark.parametrize("argv, message", [
    (["--param", "tau0=1", "--method", "fe"], "--method fe applies to --kind frequencies only"),
    (["--param", "tau0=1", "--model", "natural"], "--model natural applies to --kind freq"),
    (["--kind", "frequencies", "--param", "omega=1", "--count", "0"], "--count must be >= 1"),
    (["--param", "tau0=1", "--workers", "0"], "--workers must be >= 1"),
    (["--param", "tau0=1", "--workers", "2", "--scheduler", "tcp://x:1"], "exclude each other"),
    (["--param", "tau0=1,2", "--param", "tau0=3"], "names must be distinct"),
])
def test_cli_refusals(argv, message, tmp_path, capsys):
    out = tmp_path / "s"
    assert main(["sweep", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not out.exists()


def test_progress_bar_only_when_asked(tmp_path, capsys):
    spec = SweepSpec("frequencies", (parse_parameter("omega=0,1", "frequencies"),),
                     PAPER_SCENE, count=1)
    run_sweep(spec, tmp_path / "quiet")
    assert capsys.readouterr().err == ""  # stderr is not a terminal under pytest
    run_sweep(spec, tmp_path / "drawn", progress=True)
    assert "2/2" in capsys.readouterr().err


def test_a_sweep_with_failed_cases_writes_its_table_and_exits_1(tmp_path, capsys):
    # the failure is recorded (table, summary) and the exit code says so; a script must not
    # read the sweep as a success
    out = tmp_path / "s"
    code = main(["sweep", "--kind", "frequencies", "--param", "length=-1,8", "--out", str(out)])
    assert code == 1
    err = capsys.readouterr().err
    assert "1 of 2 cases failed" in err and "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["statuses"] == {"error": 1, "ok": 1}
    assert (out / "results.csv").is_file()


def test_case_ranges_are_the_single_commands_limits():
    # grid.py writes the limits out (importing the CLI or fem_beam there would invert the
    # layering or load scikit-fem for an amm sweep): they must stay the commands' own
    import fem_beam.operators
    from compare.cli.common import MAX_MODES
    from compare.sweeps.grid import _CASE_RANGES

    assert _CASE_RANGES["modes"][:2] == (1, MAX_MODES)
    assert _CASE_RANGES["elements"][:2] == (1, fem_beam.operators.MAX_ELEMENTS)
