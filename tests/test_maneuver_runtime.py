"""Run-time behaviour of the compiled maneuvers: chunks, Ctrl-C, numba's cache when read-only."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from amm import PAPER_SATELLITE
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("method", ["compiled", "exponential"])
def test_chunked_integration_takes_the_same_steps(monkeypatch, method):
    # chunks of 7 steps resume with the step size and state the last chunk ended with: the
    # same step sequence and the same samples as one long call (DOP853: bit for bit; the
    # exponential method maps the state to the rest modes and back at each chunk, so
    # round-off: measured 0 steps apart and ~1e-15 m)
    from amm import runs

    whole = simulate(PAPER_SATELLITE, TorqueSlew(300.0, 15.0), "foam", 20.0, samples=401,
                     method=method)
    monkeypatch.setattr(runs, "_chunk_steps", lambda n_state: 7)
    chunked = simulate(PAPER_SATELLITE, TorqueSlew(300.0, 15.0), "foam", 20.0, samples=401,
                       method=method)
    assert chunked.steps == whole.steps and chunked.rejected == whole.rejected
    if method == "compiled":
        np.testing.assert_array_equal(chunked.tip_deflection_m, whole.tip_deflection_m)
    else:
        np.testing.assert_allclose(chunked.tip_deflection_m, whole.tip_deflection_m,
                                   rtol=0, atol=1e-12)


@pytest.mark.parametrize("method", ["compiled", "scipy", "exponential"])
def test_progress_is_told_the_time_reached_up_to_the_end(monkeypatch, method):
    from amm import runs

    monkeypatch.setattr(runs, "_chunk_steps", lambda n_state: 50)  # many chunks
    seen = []
    run = simulate(PAPER_SATELLITE, TorqueSlew(300.0, 15.0), "foam", 20.0, samples=401,
                   method=method, progress=seen.append)
    assert run.status == "ok" and len(seen) >= 2 and seen[-1] == 20.0
    assert all(b >= a for a, b in zip(seen, seen[1:], strict=False))


def test_the_scipy_reference_has_a_step_budget_too():
    # the up-front estimate (from the step cap) admits 1000 steps; the run needs ~2600
    run = simulate(PAPER_SATELLITE, TorqueSlew(300.0, 15.0), "foam", 40.0, method="scipy",
                   max_steps=1000)
    assert run.status == "failed" and "step budget of 1000 steps used up" in run.stop_reason
    assert run.t_s.size >= 1 and np.all(np.isfinite(run.tip_deflection_m))


@pytest.mark.parametrize("method", ["exponential", "compiled"])
def test_a_run_failing_past_small_deflection_theory_says_so(method):
    # 2e4 N·m swings the 10 m beam's tip through ~18 m before the full model's step collapses
    # (t ≈ 0.93 s): the reason must say the tip had left the theory, with the deflection
    run = simulate(PAPER_SATELLITE, TorqueSlew(2e4, 15.0), "foam", 2.0, full=True, modes=2,
                   method=method)
    assert run.status == "failed" and run.stop_reason.startswith("step size collapsed")
    peak = float(np.max(np.abs(run.tip_deflection_m)))
    assert peak > 0.3 * PAPER_SATELLITE.length
    assert f"the tip had reached {peak:.3g} m" in run.stop_reason
    assert "beyond small-deflection beam theory (0.3 L)" in run.stop_reason


def test_a_failure_within_small_deflection_theory_gives_only_its_reason():
    run = simulate(PAPER_SATELLITE, TorqueSlew(300.0, 15.0), "foam", 40.0, max_steps=1000)
    assert run.status == "failed"
    assert run.stop_reason.startswith("step budget of 1000 steps exhausted")
    assert "small-deflection" not in run.stop_reason


@pytest.mark.slow
@pytest.mark.parametrize("run", [
    ["--integrator", "compiled", "--modes", "40", "--t-end", "1000"],
    ["--integrator", "exponential", "--full", "--modes", "5", "--t-end", "20000"]],
    ids=["dop853", "exponential"])
def test_sigint_during_a_compiled_run_exits_130_without_traceback(run):
    # both runs last well over a minute: the signal lands inside the integration
    env = dict(os.environ)
    # a test run started in the background (`pytest &`) ignores SIGINT, and so would the
    # child it starts, which then ran to its end with exit 0: give it the default handling
    proc = subprocess.Popen(
        [sys.executable, "-m", "compare.cli.app", "simulate", "torque", "--model", "foam",
         *run, "--max-steps", "100000000"],
        cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(8.0)  # imports, cache load, then well inside the integration
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "Traceback" not in err and "interrupted" in err


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("unshare") is None or os.geteuid() != 0,
                    reason="needs root and unshare for a read-only bind mount")
def test_numba_cache_works_from_a_read_only_install(tmp_path):
    # a copy of the package on a read-only mount: numba falls back to its user-wide cache
    # ($XDG_CACHE_HOME/numba); the second process, flying a modal, a full and a residual
    # maneuver, loads every compiled function instead of compiling it, one specialization each
    package = tmp_path / "pkg"
    shutil.copytree(ROOT / "amm", package / "amm",
                    ignore=shutil.ignore_patterns("__pycache__"))
    cache_home = tmp_path / "cache"
    (tmp_path / "probe.py").write_text(
        "import amm\n"
        "from amm import compiled as c, kernels as k\n"
        "from amm.maneuvers import SpinUp, TorqueSlew\n"
        "from amm.simulation import simulate\n"
        "sat = amm.PAPER_SATELLITE\n"
        "simulate(sat, TorqueSlew(300.0, 15.0), 'foam', 0.5, samples=5)\n"
        "simulate(sat, SpinUp(1.0, 20.0), 'foam', 0.05, full=True, samples=5)\n"
        "simulate(sat, TorqueSlew(300.0, 15.0), 'foam', 0.5, modes=8, method='residual')\n"
        "fs = (k.rhs, c._to_assumed, c.integrate)\n"
        "print(sum(sum(f.stats.cache_hits.values()) for f in fs),\n"
        "      sum(sum(f.stats.cache_misses.values()) for f in fs),\n"
        "      c.integrate._cache._cache_path, max(len(f.signatures) for f in fs))\n")
    script = (f"mount --bind {package} {package} && mount -o remount,bind,ro {package} && "
              f"{sys.executable} {tmp_path / 'probe.py'}")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(package), XDG_CACHE_HOME=str(cache_home), HOME=str(tmp_path))
    runs = [subprocess.run(["unshare", "-m", "sh", "-c", script], env=env, cwd=tmp_path,
                           capture_output=True,
                           text=True, timeout=300, check=True).stdout.split()
            for _ in range(2)]
    (hits1, misses1, path1, kinds1), (hits2, misses2, path2, kinds2) = runs
    assert (hits1, misses1) == ("0", "3") and (hits2, misses2) == ("3", "0")
    assert kinds1 == kinds2 == "1"
    assert path1 == path2 and path1.startswith(str(cache_home))
    assert not list((package / "amm").glob("__pycache__/*.nbi"))


@pytest.mark.slow
def test_start_bench_measures_cold_and_warm_processes():
    # the bench's start rows: an empty cache compiles, the filled one loads (CPU seconds are
    # measured there, not asserted here beyond their order), one specialization per function
    from compare.bench.compile_time import start_timing

    start = start_timing(repeat=1)
    assert start.specializations == {"amm.kernels.rhs": 1, "amm.compiled.integrate": 1,
                                     "amm.exponential.integrate": 1}
    assert start.numpy_cpu_s < start.warm_cpu_s < start.cold_cpu_s


def test_ctrl_c_after_a_runs_last_chunk_is_not_swallowed():
    # the slow SIGINT test once ended with exit 0: a Ctrl-C landing after the last chunk's
    # delivery only set the flag, the handlers were restored, and the command ran on
    import amm.runs

    # Python's own SIGINT handling, whatever this test process inherited (`pytest &` ignores
    # SIGINT)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            with amm.runs._interrupts_between_chunks() as deliver:
                deliver()
                os.kill(os.getpid(), signal.SIGINT)  # the run's wrap-up, after its last chunk
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_sigterm_handler_that_returns_is_called_once():
    import amm.runs

    calls = []
    previous = signal.signal(signal.SIGTERM, lambda number, frame: calls.append(number))
    try:
        with amm.runs._interrupts_between_chunks() as deliver:
            os.kill(os.getpid(), signal.SIGTERM)
            deliver()
            deliver()  # the next chunk: nothing new arrived
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert calls == [signal.SIGTERM]
