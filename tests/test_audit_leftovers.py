"""Regressions of the last hostile CLI audit (experiments/audit_cli.py): a run too short for
the integrators, a bench output refused only after the run, stdout that cannot be written,
matplotlib's cache warning, and a sweep too large to finish. Each test failed before its fix."""

from __future__ import annotations

import errno
import io
import os
import subprocess
import sys

import pytest
from scene_text import PAPER_BEAM_AND_HUB

from compare.cli import main


def _refused(capsys, argv, *messages):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2, err
    assert "Traceback" not in out + err and err.count("\n") == 1, err
    for message in messages:
        assert message in err, err
    return err


# ---------------------------------------------------------------- the shortest run


def test_the_shortest_run_is_one_constant():
    import amm.maneuvers
    import amm.simulation
    from compare.scenes.case import MIN_T_END_S

    assert MIN_T_END_S == amm.simulation.MIN_T_END_S == amm.maneuvers.MIN_DURATION_S


@pytest.mark.parametrize(("maneuver", "flag"), [("slew", "--tf"), ("torque", "--period")])
def test_simulate_refuses_a_maneuver_shorter_than_the_step_floor(capsys, maneuver, flag):
    # was exit 1 "step size collapsed ... at t = 0 s": the run is split at t_f or T
    _refused(capsys, ["simulate", maneuver, "--model", "foam", flag, "1e-308"],
             f"{flag} must be >= 1e-09 s", "got 1e-308")


def test_the_api_refuses_a_maneuver_shorter_than_the_step_floor_and_flies_the_shortest():
    import amm
    from amm.maneuvers import SpinUp, TorqueSlew
    from amm.simulation import simulate

    with pytest.raises(ValueError, match=r"duration_s must be >= 1e-09 s"):
        SpinUp(1.0, 1e-308)
    with pytest.raises(ValueError, match=r"period_s must be >= 1e-09 s"):
        TorqueSlew(300.0, 1e-10)
    run = simulate(amm.PAPER_SATELLITE, SpinUp(0.1, 1e-9), "foam", t_end_s=1e-3, modes=1,
                   samples=3)
    assert run.status == "ok" and run.t_stop_s == 1e-3, run.stop_reason


@pytest.mark.parametrize("t_end", ["1e-300", "1e-10", "0"])
def test_simulate_refuses_a_t_end_below_the_step_floor(capsys, t_end):
    # was exit 1 "step size collapsed", after ~10 s of selection runs
    _refused(capsys, ["simulate", "torque", "--model", "foam", "--t-end", t_end],
             "--t-end must be >= 1e-09 s", f"got {float(t_end)!r}")


def test_simulate_api_refuses_a_t_end_below_the_step_floor():
    import amm
    from amm.maneuvers import TorqueSlew
    from amm.simulation import simulate

    with pytest.raises(ValueError, match=r"t_end_s must be >= 1e-09 s"):
        simulate(amm.PAPER_SATELLITE, TorqueSlew(), "foam", t_end_s=1e-300, modes=1)


@pytest.mark.parametrize("method", ["compiled", "exponential"])
def test_the_shortest_run_and_a_tail_shorter_than_the_floor_are_flown(method):
    """1e-9 s is honoured by both adaptive integrators; a run ending 1e-12 s after the
    maneuver (its own segment, once "step size collapsed") is flown as one segment."""
    import amm
    from amm.maneuvers import TorqueSlew
    from amm.simulation import MIN_T_END_S, simulate

    slew = TorqueSlew(300.0, 1.0)
    for t_end in (MIN_T_END_S, 1.0 + 1e-12):
        run = simulate(amm.PAPER_SATELLITE, slew, "foam", t_end_s=t_end, modes=1,
                       method=method, samples=3)
        assert run.status == "ok", (t_end, run.stop_reason)
        assert run.t_s[-1] == t_end and run.t_stop_s == t_end


@pytest.mark.parametrize(("kind", "param"), [("torque", "t_end"), ("torque", "period"),
                                             ("slew", "tf")])
def test_sweep_refuses_a_span_below_the_step_floor(tmp_path, capsys, kind, param):
    _refused(capsys, ["sweep", "--kind", kind, "--param", f"{param}=1e-12,1", "--out",
                      str(tmp_path / "s")],
             f"--param {param}: values must be >= 1e-09 s, got 1e-12")
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize(("period", "t_end", "key"), [("15.0", "1e-12", "t_end_s"),
                                                     ("1e-12", "1.0", "period_s")])
def test_a_scene_span_below_the_step_floor_is_refused(tmp_path, capsys, period, t_end, key):
    scene = tmp_path / "s.toml"
    scene.write_text(_SCENE.format(period=period, t_end=t_end))
    _refused(capsys, ["run", str(scene), "--out", str(tmp_path / "r")],
             f"{key} must be >= 1e-09, got 1e-12")
    assert not (tmp_path / "r").exists()


_SCENE = PAPER_BEAM_AND_HUB + """[[analysis]]
kind = "torque-slew"
name = "short"
peak_torque_n_m = 300.0
period_s = {period}
t_end_s = {t_end}
"""


# ---------------------------------------------------------------- outputs checked up front


def _no_bench(monkeypatch):
    import compare.bench.maneuvers
    import compare.bench.sweeps

    def ran():
        raise AssertionError("the benchmark ran before its --out was checked")

    for module in (compare.bench.maneuvers, compare.bench.sweeps):
        monkeypatch.setattr(module, "bench_markdown", ran)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.parametrize("suite", ["maneuvers", "sweep"])
def test_bench_refuses_a_device_that_takes_no_write_before_running(capsys, monkeypatch,
                                                                    suite):
    # was exit 1 "No space left on device" after the whole ~80 s run
    _no_bench(monkeypatch)
    _refused(capsys, ["bench", suite, "--out", "/dev/full"],
             "--out '/dev/full' cannot be written: No space left on device")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_every_file_option_refuses_dev_full_before_computing(tmp_path, capsys):
    _refused(capsys, ["simulate", "slew", "--model", "foam", "--t-end", "1", "--modes", "1",
                      "--csv", "/dev/full"], "--csv '/dev/full' cannot be written")


def test_a_zero_byte_probe_writes_nothing_to_a_device_or_a_reader(tmp_path):
    from compare.output.files import check_destinations

    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    check_destinations({"--out": str(fifo)})  # no reader yet: left alone, does not block
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    try:
        check_destinations({"--out": str(fifo)})
        assert os.read(reader, 1) == b""  # the probe's writer is gone, and wrote nothing
    finally:
        os.close(reader)
    check_destinations({"--out": os.devnull})


def test_bench_refuses_an_immutable_file_before_running(tmp_path, capsys, monkeypatch):
    target = tmp_path / "bench.md"
    target.write_text("the user's table\n")
    if subprocess.run(["chattr", "+i", str(target)], capture_output=True).returncode != 0:
        pytest.skip("needs chattr +i (root, a file system with attributes)")
    try:
        _no_bench(monkeypatch)
        _refused(capsys, ["bench", "maneuvers", "--out", str(target)],
                 f"--out {str(target)!r} is not writable")
        assert target.read_text() == "the user's table\n"
    finally:
        subprocess.run(["chattr", "-i", str(target)], capture_output=True)


# ---------------------------------------------------------------- stdout that cannot be written

_MAIN = "import sys; from compare.cli import main; sys.exit(main(sys.argv[1:]))"
_SIMULATE = ["simulate", "slew", "--model", "foam", "--t-end", "1", "--modes", "1",
             "--samples", "400"]
_FREQUENCIES = ["frequencies", "--method", "amm", "--model", "foam", "--count", "1",
                "--modes", "2"]


def _flexsat(argv, cwd, stdout, **options):
    return subprocess.run([sys.executable, "-c", _MAIN, *argv], cwd=cwd, stdout=stdout,
                          stderr=subprocess.PIPE, text=True, timeout=60, **options)


def _one_stdout_line(done):
    assert done.returncode == 1, done.stderr
    assert done.stderr.count("\n") == 1, done.stderr
    assert "Traceback" not in done.stderr and "Exception ignored" not in done.stderr
    assert "cannot write to stdout" in done.stderr, done.stderr


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_stdout_is_found_before_the_work(tmp_path):
    # was exit 1 "cannot write output" after the run, its CSV written: it read as if the
    # CSV had failed; a zero-byte write to stdout now finds it before anything runs
    with open("/dev/full", "w") as full:
        done = _flexsat([*_SIMULATE, "--csv", "t.csv"], tmp_path, full)
    _one_stdout_line(done)
    assert "No space left on device (nothing computed or written)" in done.stderr
    assert list(tmp_path.iterdir()) == []


class _FullLater(io.RawIOBase):
    """A stdout that passes the zero-byte probe and fails when the output comes."""

    def writable(self) -> bool:
        return True

    def write(self, data) -> int:
        raise OSError(errno.ENOSPC, "No space left on device")


def test_a_stdout_that_fails_at_the_end_leaves_the_csv_whole(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "stdout", io.TextIOWrapper(io.BufferedWriter(_FullLater())))
    code = main([*_SIMULATE, "--csv", "t.csv"])
    err = capsys.readouterr().err
    assert code == 1 and err.count("\n") == 1, err
    assert ("cannot write to stdout: No space left on device (files the command wrote are "
            "complete)") in err
    rows = (tmp_path / "t.csv").read_text().splitlines()
    assert len(rows) == 401 and rows[-1].split(",")[0] == "1.0"  # every sample, to t_end
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]  # no temporary left


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["simulate", "--help"]])
def test_help_and_version_to_a_full_stdout_fail(tmp_path, argv):
    # argparse dropped the failed write of --help: exit 0 with nothing shown
    with open("/dev/full", "w") as full:
        _one_stdout_line(_flexsat(argv, tmp_path, full))


def test_a_closed_stdout_is_one_line_not_a_silent_success(tmp_path):
    # was exit 0 with the answer lost
    _one_stdout_line(_flexsat(_FREQUENCIES, tmp_path, None,
                              preexec_fn=lambda: os.close(1)))


def test_a_reader_that_left_ends_quietly_as_a_sigpipe(tmp_path):
    """`flexsat ... | head -1` with the reader gone before the output: no message, no
    "Exception ignored" from the interpreter's exit, the status of a tool killed by SIGPIPE."""
    read, write = os.pipe()
    os.close(read)
    try:
        done = _flexsat(_FREQUENCIES, tmp_path, write)
    finally:
        os.close(write)
    assert done.returncode == 141 and done.stderr == "", done.stderr


# ---------------------------------------------------------------- matplotlib's cache warning

_CAMPBELL_PLOT = ["campbell", "--method", "amm", "--count", "1", "--modes", "2", "--speeds",
                  "0:1:2", "--plot", "c.png"]


def test_a_plot_with_an_unwritable_home_prints_no_matplotlib_warning(tmp_path):
    # was two lines on stderr: "mkdir -p failed for path ..." and "Matplotlib created a
    # temporary cache directory ..."; a home that is a file is unwritable even for root
    home = tmp_path / "home"
    home.write_text("not a folder\n")
    env = {k: v for k, v in os.environ.items()
           if k not in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME")}
    done = _flexsat(_CAMPBELL_PLOT, tmp_path, subprocess.PIPE, env={**env, "HOME": str(home)})
    assert done.returncode == 0, done.stderr
    assert "atplotlib" not in done.stderr and "mkdir" not in done.stderr, done.stderr
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_plot_with_a_missing_home_creates_no_folder_there(tmp_path):
    # matplotlib makes a missing home folder with its .config and .cache below (as root:
    # HOME=<missing> left <missing>/.config/matplotlib and <missing>/.cache/matplotlib)
    home, scratch = tmp_path / "no-such-home", tmp_path / "tmp"
    scratch.mkdir()
    env = {k: v for k, v in os.environ.items()
           if k not in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME")}
    done = _flexsat(_CAMPBELL_PLOT, tmp_path, subprocess.PIPE,
                    env={**env, "HOME": str(home), "TMPDIR": str(scratch)})
    assert done.returncode == 0, done.stderr
    assert not home.exists()
    assert "atplotlib" not in done.stderr, done.stderr
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert list(scratch.iterdir()) == []  # the temporary config folder went with the command


def test_the_filter_is_scoped_and_drops_only_the_folder_warning(tmp_path, capsys,
                                                                monkeypatch):
    import logging

    from compare.output.matplotlib_cache import quiet_cache_warning

    logger = logging.getLogger("matplotlib")
    before = list(logger.filters)
    monkeypatch.chdir(tmp_path)
    assert main(_CAMPBELL_PLOT) == 0
    assert logger.filters == before  # nothing stays after the command

    def record(func):
        return logging.LogRecord("matplotlib", logging.WARNING, "x.py", 1, "m", (), None, func)

    with quiet_cache_warning():
        (drop,) = [f for f in logger.filters if f not in before]
        assert not drop.filter(record("_get_config_or_cache_dir"))
        assert drop.filter(record("other"))  # any other matplotlib warning is kept
    monkeypatch.setenv("MPLCONFIGDIR", str(tmp_path))
    with quiet_cache_warning():  # the user's own MPLCONFIGDIR: its warning is theirs
        assert logger.filters == before


# ---------------------------------------------------------------- the size of a sweep


_REACHED = "reached the sweep runner"


def _no_sweep(monkeypatch):
    """Stop a sweep where it would start running its cases (one line, exit 2)."""
    import compare.sweeps.runner
    from compare.errors import UsageError

    def ran(*args, **kwargs):
        raise UsageError(_REACHED)

    monkeypatch.setattr(compare.sweeps.runner, "run_sweep", ran)


@pytest.mark.parametrize(("params", "count"), [
    (["omega=0:5:100000"], 100000),                      # was accepted: > 10 min of cases
    (["omega=0:5:200", "modes=1:60:60"], 12000),         # a product beyond the cap
])
def test_a_sweep_beyond_the_default_cap_is_refused_naming_the_way_on(tmp_path, capsys,
                                                                     monkeypatch, params,
                                                                     count):
    _no_sweep(monkeypatch)
    argv = ["sweep", "--kind", "frequencies", "--out", str(tmp_path / "s")]
    for p in params:
        argv += ["--param", p]
    _refused(capsys, argv, f"--param values give {count} cases, more than the default cap "
             "of 10000", f"give --max-cases {count} (at most 100000)")
    assert not (tmp_path / "s").exists()


def test_max_cases_raises_or_lowers_the_cap_within_its_range(tmp_path, capsys, monkeypatch):
    from compare.sweeps.grid import DEFAULT_MAX_CASES, MAX_CASES

    assert DEFAULT_MAX_CASES < MAX_CASES
    base = ["sweep", "--kind", "frequencies", "--param", "omega=0:1:3", "--count", "1",
            "--out", str(tmp_path / "s")]
    for bad in ("0", str(MAX_CASES + 1)):
        _refused(capsys, [*base, "--max-cases", bad],
                 f"--max-cases must be in [1, {MAX_CASES}]", f"got {bad}")
    _refused(capsys, [*base, "--max-cases", "2"],
             "--param values give 3 cases, more than --max-cases 2")
    assert not (tmp_path / "s").exists()
    assert main([*base, "--max-cases", "3", "--workers", "1"]) == 0, capsys.readouterr().err
    assert len((tmp_path / "s" / "results.csv").read_text().splitlines()) == 4
    monkeypatch.undo()
    _no_sweep(monkeypatch)  # an explicit cap above the default lets 12 000 cases through
    _refused(capsys, ["sweep", "--kind", "frequencies", "--param", "omega=0:5:12000",
                      "--max-cases", "12000", "--out", str(tmp_path / "big")], _REACHED)
