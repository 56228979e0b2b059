"""Regressions found by the hostile CLI audit (experiments/audit_cli.py): inputs and
destinations that gave a traceback-like message, the wrong exit code, a silent default, a
clobbered result or a number with no meaning. Each test failed before its fix."""

from __future__ import annotations

import errno
import os
import time
from pathlib import Path

import numpy as np
import pytest
from scene_text import PAPER_BEAM_AND_HUB

import compare.scenes.parse as scene_parse
from compare.cli import main
from compare.errors import UsageError
from compare.output.files import atomic_path, check_destinations, remove_stale, write_csv

PAPER = PAPER_BEAM_AND_HUB
FREQ = ["frequencies", "--method", "amm", "--model", "foam", "--count", "1", "--modes", "3"]
CAMPBELL = ["campbell", "--method", "amm", "--count", "1", "--modes", "3", "--speeds",
            "0:1:2"]


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


def _refused(capsys, argv, message):
    code, _, err = _run(capsys, argv)
    assert code == 2, err
    assert message in err and err.count("\n") == 1, err


# ---------------------------------------------------------------- scene files


@pytest.mark.parametrize(("old", "new", "message"), [
    # TOML integers are unbounded: float() overflowed (exit 1 "numerical failure")
    ("length = 10.0", "length = 1" + "0" * 400, "[beam] length must be finite"),
    ("inertia = 500.0", "inertia = 1" + "0" * 400, "[hub] inertia must be finite and > 0"),
])
def test_an_integer_beyond_the_float_range_is_a_refused_scene_key(tmp_path, capsys, old, new,
                                                                  message):
    scene = tmp_path / "s.toml"
    scene.write_text(PAPER.replace(old, new))
    _refused(capsys, [*FREQ, "--scene", str(scene)], message)


def test_a_scene_nested_too_deeply_is_invalid_toml(tmp_path, capsys):
    # tomllib recurses per level: RecursionError was a "numerical failure" (exit 1)
    scene = tmp_path / "s.toml"
    scene.write_text("a = " + "[" * 5000 + "]" * 5000 + "\n")
    _refused(capsys, [*FREQ, "--scene", str(scene)], "not valid TOML (nested too deeply)")


def test_an_endless_scene_stream_is_refused(capsys, monkeypatch):
    # `--scene /dev/zero` read until the memory was full; the bound is lowered here so the
    # test reads 1 kB, not 64 MiB
    monkeypatch.setattr(scene_parse, "MAX_SCENE_BYTES", 1000)
    _refused(capsys, [*FREQ, "--scene", "/dev/zero"], "/dev/zero: larger than")


def test_an_empty_scene_name_is_refused_not_the_paper_satellite(capsys):
    # `--scene ""` silently ran the paper's satellite
    _refused(capsys, [*FREQ, "--scene", ""], "--scene needs a file name, got ''")


# ---------------------------------------------------------------- flexsat run

RUN_SCENE = PAPER + """[accuracy]
rtol = 1e-3
[[analysis]]
kind = "frequencies"
name = "{name}"
speeds_rad_s = [0.0]
count = 1
"""


def test_run_refuses_an_analysis_named_summary(tmp_path, capsys):
    # its summary.json was written, then replaced by the run's summary: the result was lost
    scene = tmp_path / "s.toml"
    scene.write_text(RUN_SCENE.format(name="summary"))
    out = tmp_path / "o"
    _refused(capsys, ["run", str(scene), "--out", str(out)], "name 'summary' is taken")
    assert not out.exists()


def test_run_refuses_an_unwritable_out_folder_before_computing(tmp_path, capsys,
                                                              monkeypatch):
    # it computed every analysis, then failed (exit 1) naming a temporary file
    import compare.selection.case_runner as runner

    scene = tmp_path / "s.toml"
    scene.write_text(RUN_SCENE.format(name="a"))
    frozen = tmp_path / "frozen"
    frozen.mkdir()
    real_access = os.access
    # root ignores permission bits: the answer of the check is what is simulated
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == frozen
                        else real_access(p, mode))
    monkeypatch.setattr(runner, "run_case", lambda case: pytest.fail("computed first"))
    for out in (frozen, frozen / "o"):
        _refused(capsys, ["run", str(scene), "--out", str(out)], "is not writable")
    assert list(frozen.iterdir()) == []


def test_a_temporary_file_that_cannot_be_made_is_reported_under_the_users_path(
        tmp_path, monkeypatch):
    real_open = os.open

    def refuse(path, flags, mode=0o777):
        if ".flexsat-tmp-" in str(path):
            raise PermissionError(errno.EPERM, "Operation not permitted", str(path))
        return real_open(path, flags, mode)

    monkeypatch.setattr(os, "open", refuse)
    target = tmp_path / "x.json"
    with pytest.raises(OSError) as info, atomic_path(target):
        pass
    assert info.value.filename == str(target)


# ---------------------------------------------------------------- destinations


def test_a_destination_under_a_file_is_refused_before_computing(tmp_path):
    # os.stat raised NotADirectoryError: the run computed, then failed with exit 1
    mine = tmp_path / "mine.txt"
    mine.write_text("mine\n")
    with pytest.raises(UsageError, match=r"output folder .*mine.txt' is not a folder"):
        check_destinations({"--csv": mine / "x.csv"})
    assert mine.read_text() == "mine\n"


def test_a_dangling_link_is_named_as_such(tmp_path):
    # the message read "output folder '' does not exist"
    (tmp_path / "dl.csv").symlink_to(tmp_path / "nowhere" / "x.csv")
    with pytest.raises(UsageError, match="is a symbolic link to .*nowhere/x.csv', whose "
                                         "folder does not exist"):
        check_destinations({"--csv": tmp_path / "dl.csv"})


def test_a_long_file_name_is_written(tmp_path):
    # the temporary sibling (".NAME.flexsat-tmp-PID-TOKEN.csv") exceeded the 255 bytes of a
    # file name: a name the file system takes failed with "File name too long"
    target = tmp_path / ("a" * 246 + ".csv")
    write_csv(target, ["x"], [[1.0]])
    assert target.read_bytes() == b"x\r\n1.0\r\n"  # the csv module ends rows with CRLF
    assert [p.name for p in tmp_path.iterdir()] == [target.name]


def test_the_leftovers_of_a_long_name_are_removed_by_the_next_run(tmp_path):
    from compare.output import files

    name = "b" * 236 + ".csv"  # a name of 240 bytes: its temporary sibling must be shorter
    stale = tmp_path / files.temp_name(name, suffix=".csv").replace(
        f"-{os.getpid()}-", "-999999999-")  # a process id that does not exist
    stale.write_text("half")
    other = tmp_path / files.temp_name("b" * 236 + ".txt").replace(f"-{os.getpid()}-",
                                                                   "-999999999-")
    other.write_text("another target's")
    assert len(stale.name.encode()) <= 255
    assert remove_stale(tmp_path, name) == [stale]
    assert other.exists()  # same head of name, another target: its hash differs


def test_validate_selection_checks_its_out_before_validating(tmp_path, capsys, monkeypatch):
    # `--out ''` ran the whole validation and wrote nothing; a folder was found at the end
    import compare.selection.validation as validation

    monkeypatch.setattr(validation, "validate_selection",
                        lambda quick=False: pytest.fail("validated first"))
    (tmp_path / "d.md").mkdir()
    _refused(capsys, ["validate-selection", "--quick", "--out", ""], "--out must name a .md")
    _refused(capsys, ["validate-selection", "--quick", "--out", str(tmp_path / "d.md")],
             "is a folder, not a file")


@pytest.mark.parametrize("name", ["c.pdf", "c.svg", "c"])
def test_a_plot_named_for_another_format_is_refused(tmp_path, capsys, name):
    # a PNG was written under the name c.pdf
    _refused(capsys, [*CAMPBELL, "--plot", str(tmp_path / name)], "--plot must name a .png")
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- Campbell options


def test_a_huge_per_rev_order_is_refused_naming_the_range(capsys):
    # 1e9 gave "flexsat: error: math domain error"; 1e30 a crossing "at 0 rad/s, 0 Hz"
    for orders in ("1000000000", "1," + "9" * 30):
        _refused(capsys, [*CAMPBELL, "--per-rev", orders], "integers in [1, 1000]")


def test_a_parabola_root_at_the_window_edge_stays_a_speed_squared():
    from compare.studies.mode_tracking import _quadratic_root

    u = np.array([0.0, 1.0, 2.0])
    root = _quadratic_root(u, u + 1e-13, 0.0, 1.0, 0.0)  # the root is Ω² = -1e-13
    assert root is not None and 0.0 <= root <= 1.0


@pytest.mark.parametrize("speeds", ["-1:1:3", "-2,2"])
def test_a_negative_speed_list_is_a_value_not_an_option(capsys, speeds):
    # argparse read "-1:1:3" as an option: "argument --speeds: expected one argument"
    _refused(capsys, [*CAMPBELL[:-2], "--speeds", speeds], "--speeds must be >= 0")



# ---------------------------------------------------------------- sweeps

SWEEP = ["sweep", "--kind", "frequencies", "--param", "omega=0,1", "--workers", "1"]


def test_sweep_workers_beyond_the_machine_are_refused_before_forking(tmp_path, capsys,
                                                                     monkeypatch):
    # --workers 1000000 forked a million processes for a 2-case sweep (a forking pool starts
    # every worker at once)
    from compare.sweeps import backends

    monkeypatch.setattr(backends, "run_processes", lambda *a: pytest.fail("forked"))
    out = tmp_path / "sw"
    argv = [a for a in SWEEP if a not in ("--workers", "1")]
    _refused(capsys, [*argv, "--workers", "1000000", "--out", str(out)],
             "--workers must be in [1, ")
    assert not out.exists()


def test_a_pool_is_no_larger_than_its_tasks(monkeypatch):
    from compare.scenes.beam_scene import PAPER_SCENE
    from compare.sweeps import backends
    from compare.sweeps.grid import parse_parameter
    from compare.sweeps.runner import SweepSpec, plan

    started = []

    class Pool:
        def __init__(self, workers, **kwargs):
            started.append(workers)
            raise RuntimeError("stop before forking")

    monkeypatch.setattr(backends, "ProcessPoolExecutor", Pool)
    cases = plan(SweepSpec("frequencies", (parse_parameter("omega=0,1", "frequencies"),),
                           PAPER_SCENE))
    with pytest.raises(RuntimeError, match="stop before forking"):
        list(backends.run_processes(cases, 64))
    assert started == [2]


@pytest.mark.parametrize(("name", "content"), [
    ("results.csv", "my,data\n1,2\n"),
    ("summary.json", "{}\n"),
    ("journal.jsonl", "my notes\n"),
    ("journal.jsonl", bytes(range(256))),
])
def test_sweep_refuses_a_folder_holding_files_no_sweep_wrote(tmp_path, capsys, name,
                                                             content):
    # they were replaced (results.csv, summary.json) or appended to (journal.jsonl), and a
    # binary journal gave "'utf-8' codec can't decode byte 0x80 ..." naming no file
    out = tmp_path / "sw"
    out.mkdir()
    path = out / name
    path.write_bytes(content.encode() if isinstance(content, str) else content)
    before = path.read_bytes()
    _refused(capsys, [*SWEEP, "--out", str(out)], f"holds {name}")
    assert path.read_bytes() == before and [p.name for p in out.iterdir()] == [name]


def test_a_previous_sweep_folder_is_still_resumed(tmp_path, capsys):
    out = tmp_path / "sw"
    assert main([*SWEEP, "--out", str(out)]) == 0
    code, report, _ = _run(capsys, [*SWEEP, "--out", str(out)])
    assert code == 0 and "ran 0, skipped 2 finished" in report


def test_sweep_refuses_an_unwritable_out_before_computing(tmp_path, capsys, monkeypatch):
    # it failed with exit 1 ("cannot write frozen/journal.jsonl") after loading the routes
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == tmp_path
                        else real_access(p, mode))
    for out in (tmp_path, tmp_path / "sw"):
        _refused(capsys, [*SWEEP, "--out", str(out)], "is not writable")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("argv", "message"), [
    # each case was "unanswered: no model meets rtol 1e-06 (amm: n = 32 does not reach)"
    ([*SWEEP, "--count", "1000"], "--count must be in [1, 32] when the assumed modes are chosen"),
    # each case an error record "MeshLimitError: the mesh needed ... (foam, 1000 modes)"
    ([*SWEEP, "--method", "fe", "--count", "1000"], "--count must be in [1, 100]"),
    # read as a tolerance the selection could not meet (exit 1)
    ([*FREQ[:-4], "--count", "1000"], "--count must be in [1, 32] when the assumed modes"),
])
def test_a_count_the_route_cannot_give_is_refused(tmp_path, capsys, argv, message):
    out = tmp_path / "sw"
    _refused(capsys, [*argv, "--out", str(out)] if argv[0] == "sweep" else argv, message)
    assert not out.exists()


# ---------------------------------------------------------------- a non-UTF-8 locale


def test_an_ascii_stdout_escapes_what_it_cannot_show(tmp_path, capsys, monkeypatch):
    # "Ω0 = 0 rad/s" failed to print (UnicodeEncodeError, exit 2) after the plant file was
    # written: a refusal's exit code with the output on disk
    import io
    import sys

    buffer = io.BytesIO()
    monkeypatch.setattr(sys, "stdout", io.TextIOWrapper(buffer, encoding="ascii"))
    out = tmp_path / "p.json"
    assert main(["linearize", "--modes", "2", "--out", str(out)]) == 0
    sys.stdout.flush()
    assert b"\\u03a90 = 0 rad/s" in buffer.getvalue() and out.exists()


def test_text_files_are_utf8_in_an_ascii_locale(tmp_path):
    # open() took the locale's encoding: `flexsat report` and `bench --out` failed with
    # "'ascii' codec can't encode character" under LC_ALL=C, PYTHONUTF8=0
    import subprocess
    import sys

    # escapes, not the characters: the command line is decoded in the locale too
    script = """
import compare.bench.fe
from compare.cli import main
from compare.output.files import write_csv
compare.bench.fe.bench_markdown = lambda beam: "| \\u03a9 | \\u03bb |"
write_csv("t.csv", ["\\u03a9"], [["\\u03b3"]])
raise SystemExit(main(["bench", "--out", "b.md"]))
"""
    env = dict(os.environ, LC_ALL="C", LANG="C", PYTHONUTF8="0", PYTHONCOERCECLOCALE="0")
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "t.csv").read_bytes() == "Ω\r\nγ\r\n".encode()
    assert (tmp_path / "b.md").read_bytes() == "| Ω | λ |\n".encode()


def test_simulate_without_a_plot_does_not_load_matplotlib(tmp_path):
    # matplotlib was imported by every `simulate`; with a home folder it cannot write, its
    # "created a temporary cache directory" warning reached stderr of a run that plots nothing
    import subprocess
    import sys

    script = ("import sys\nfrom compare.cli import main\n"
              "code = main(['simulate', 'slew', '--model', 'foam', '--t-end', '1', "
              "'--modes', '2', '--json'])\n"
              "print(code, 'matplotlib' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert done.stdout.strip().splitlines()[-1] == "0 False", done.stderr


def test_a_journal_record_missing_fields_is_run_again(tmp_path, capsys):
    # a line that parses but lacks "result" (or has a status that is not a word) ended in
    # "internal error (KeyError: 'result')"
    import json

    out = tmp_path / "sw"
    assert main([*SWEEP, "--out", str(out)]) == 0
    journal = out / "journal.jsonl"
    lines = [json.loads(line) for line in journal.read_text().splitlines()]
    del lines[0]["result"]
    lines[1]["status"] = 5
    journal.write_text("".join(json.dumps(r) + "\n" for r in lines))
    capsys.readouterr()
    code, report, err = _run(capsys, [*SWEEP, "--out", str(out)])
    assert code == 0, err
    assert "ran 2, skipped 0 finished" in report


def test_run_refuses_a_summary_whose_file_list_is_not_one(tmp_path, capsys):
    # '"files": 5' in the folder's summary.json ended in "internal error (TypeError: 'int'
    # object is not iterable)"
    scene = tmp_path / "s.toml"
    scene.write_text(RUN_SCENE.format(name="a"))
    out = tmp_path / "o"
    out.mkdir()
    (out / "summary.json").write_text('{"written_by": "flexsat run", "files": 5}')
    _refused(capsys, ["run", str(scene), "--out", str(out)],
             "refusing to overwrite summary.json, which flexsat run did not write")


def test_an_unreachable_scheduler_leaves_no_folder(tmp_path, capsys, monkeypatch):
    # the refusal (exit 2) left the new --out folder behind with an empty journal.jsonl
    from compare.sweeps import backends

    def unreachable(cases, address):
        raise ValueError(f"--scheduler {address}: cannot reach the Dask scheduler")
        yield  # a generator, as the real one

    monkeypatch.setattr(backends, "run_dask", unreachable)
    out = tmp_path / "sw"
    argv = [a for a in SWEEP if a not in ("--workers", "1")]
    _refused(capsys, [*argv, "--out", str(out), "--scheduler", "tcp://127.0.0.1:1"],
             "cannot reach the Dask scheduler")
    assert not out.exists()


def test_run_refuses_an_analysis_name_too_long_for_a_file(tmp_path, capsys):
    # a 300-letter name computed, then failed "File name too long" (exit 1), leaving --out
    scene = tmp_path / "s.toml"
    scene.write_text(RUN_SCENE.format(name="a" * 300))
    out = tmp_path / "o"
    _refused(capsys, ["run", str(scene), "--out", str(out)], "name must be at most 200 bytes")
    assert not out.exists()


def _a_long_task(cases):
    time.sleep(30)
    return []


def test_an_interrupted_pool_ends_its_workers(monkeypatch):
    # Ctrl-C printed "flexsat: interrupted", then the interpreter's exit waited 12-16 s for the
    # workers to finish tasks no one would read (shutdown had forgotten them)
    import multiprocessing
    import signal

    from compare.scenes.beam_scene import PAPER_SCENE
    from compare.sweeps import backends
    from compare.sweeps.grid import parse_parameter
    from compare.sweeps.runner import SweepSpec, plan

    monkeypatch.setattr(backends, "run_cases", _a_long_task)
    cases = plan(SweepSpec("frequencies", (parse_parameter("omega=0,1", "frequencies"),),
                           PAPER_SCENE))

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, 1.0)
    try:
        with pytest.raises(KeyboardInterrupt):
            list(backends.run_processes(cases, 2))
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    deadline = time.perf_counter() + 5.0
    while multiprocessing.active_children() and time.perf_counter() < deadline:
        time.sleep(0.05)
    assert multiprocessing.active_children() == []


@pytest.mark.parametrize("argv", [
    ["frequencies", "--model", "foam", "--omega", "1_0", "--method", "amm"],
    ["sweep", "--kind", "frequencies", "--param", "omega=1_0,2", "--out", "sweep", "--workers",
     "1"]])
def test_digit_grouping_is_not_a_number(capsys, tmp_path, monkeypatch, argv):
    # float("1_0") is 10: the typo ran a case at 10 rad/s
    monkeypatch.chdir(tmp_path)
    code = main(argv)
    assert code == 2 and "'1_0'" in capsys.readouterr().err
    assert not (tmp_path / "sweep").exists()


@pytest.mark.parametrize("argv", [
    ["sweep", "--kind", "frequencies", "--param", "omega=1,2", "--out", "mine.txt/sub",
     "--workers", "1"],
    ["report", "--out", "mine.txt/sub"]])
def test_a_parent_that_is_a_file_is_called_so(capsys, tmp_path, monkeypatch, argv):
    # it said "folder 'mine.txt' does not exist" of the user's existing file
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.txt").write_text("keep")
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2 and "'mine.txt' is not a folder" in err
    assert (tmp_path / "mine.txt").read_text() == "keep"


@pytest.mark.parametrize("argv", [
    ["frequencies", "--model", "foam", "--count", "1_0"],
    ["simulate", "torque", "--model", "foam", "--modes", "1_0"]])
def test_digit_grouping_is_not_an_integer(capsys, argv):
    code = main(argv)
    assert code == 2 and "must be an integer, got '1_0'" in capsys.readouterr().err


def test_an_interrupted_run_leaves_the_previous_runs_files_as_they_were(tmp_path, capsys,
                                                                        monkeypatch):
    # flexsat run wrote its JSON files one by one: Ctrl-C after the first left this run's
    # f.json beside the previous run's c.json and summary.json
    from tests.test_selection import SMALL

    scene = tmp_path / "small.toml"
    scene.write_text(SMALL.format(rtol=1e-3))
    out = tmp_path / "out"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    scene.write_text(SMALL.format(rtol=1e-6))  # another answer in every file
    written = []
    original = Path.write_text

    def interrupted(self, text, *args, **kwargs):
        if written:
            raise KeyboardInterrupt
        written.append(self)
        return original(self, text, *args, **kwargs)

    monkeypatch.setattr(Path, "write_text", interrupted)
    assert main(["run", str(scene), "--out", str(out)]) == 130
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
