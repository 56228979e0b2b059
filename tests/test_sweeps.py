"""``flexsat sweep``: grid parsing, results equal to single runs, resume, failures, backends."""

from __future__ import annotations

import csv
import json
from dataclasses import replace

import pytest

import amm
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate
from compare.cli import main
from compare.scenes.beam_scene import PAPER_SCENE, amm_satellite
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


def test_frequency_sweep_equals_single_calls(tmp_path, capsys):
    """Each row is what ``amm.frequencies`` gives for that speed and tip mass, to round-off."""
    out = tmp_path / "f"
    assert main(["sweep", "--kind", "frequencies", "--model", "foam", "--param",
                 "omega=0:3:4", "--param", "tip_mass=0,5", "--count", "3", "--out",
                 str(out)]) == 0
    assert "8 cases (8 ok)" in capsys.readouterr().out
    rows = _rows(out)
    assert [float(r["omega"]) for r in rows[:2]] == [0.0, 0.0]
    for row in rows:
        satellite = amm_satellite(replace(PAPER_SCENE, tip_mass=float(row["tip_mass"])))
        direct = amm.frequencies(satellite, float(row["omega"]), "foam")
        for k in range(3):
            got = float(row[f"mode{k + 1}_frequency_hz"])
            assert got == pytest.approx(direct.frequencies_hz[k], rel=1e-12)
    summary = _summary(out)
    assert summary["cases"] == 8 and summary["statuses"] == {"ok": 8}
    assert summary["backend"] == "serial" and summary["cases_per_s"] > 0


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
    out = tmp_path / "t"
    assert main(["sweep", "--param", "tau0=100,300", "--param", "t_end=5", "--workers", "2",
                 "--out", str(out)]) == 0
    assert "processes backend" in capsys.readouterr().out
    for row in _rows(out):
        direct = simulate(amm.PAPER_SATELLITE, TorqueSlew(float(row["tau0"]), 15.0), "foam",
                          5.0, samples=SAMPLES).summary()
        # the same compiled algorithm on the same input: bit-for-bit up to summation order
        assert float(row["peak_tip_deflection_m"]) == pytest.approx(
            direct["peak_tip_deflection_m"], rel=1e-12)
        assert int(row["steps"]) == direct["steps"]
    assert _summary(out)["workers"] == 2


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
