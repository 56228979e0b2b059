"""Where sweep cases run: this process, a pool of worker processes, or a Dask cluster.

Each backend takes the pending cases and yields lists of finished records as they come, so the
caller journals them at once whatever the order.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import signal
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed

from compare.held_signals import HeldSignals
from compare.sweeps.cases import Case, run_case, run_cases

__all__ = ["BACKENDS", "run_serial", "run_processes", "run_dask", "chunks", "default_workers"]

BACKENDS: tuple[str, ...] = ("serial", "processes", "dask")


def default_workers() -> int:
    """The processors this process may use."""
    from compare.processors import available_processors

    return available_processors()


def chunks(cases: list[Case], workers: int, most: int = 16) -> list[list[Case]]:
    """Split into tasks: about four per worker, at most ``most`` cases each.

    Several cases per task keep the pool's per-task cost (pickling, a round trip) small
    against millisecond frequency cases; four tasks per worker keep the load balanced.

    Examples
    --------
    >>> [len(c) for c in chunks(list(range(10)), 2)]
    [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
    >>> [len(c) for c in chunks(list(range(100)), 2)]
    [12, 12, 12, 12, 12, 12, 12, 12, 4]
    """
    size = max(1, min(most, len(cases) // (4 * max(workers, 1))))
    return [cases[i:i + size] for i in range(0, len(cases), size)]


def run_serial(cases: list[Case]) -> Iterator[list[dict]]:
    """One case after the other in this process, each maneuver's ladder starting at the n
    of the case before (as :func:`compare.sweeps.cases.run_cases`)."""
    start_modes = None
    for case in cases:
        record = run_case(case, start_modes)
        start_modes = record["result"].get("model_modes", start_modes)
        yield [record]


def _one_blas_thread() -> None:
    # a forked worker inherits the parent's recording handlers (compare.held_signals): it is
    # ended by the parent's pool shutdown, so SIGTERM ends it and Ctrl-C is the parent's
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # the pool already uses every core: BLAS threads inside each worker would only contend
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        return
    threadpool_limits(1)


def run_processes(cases: list[Case], workers: int) -> Iterator[list[dict]]:
    """A pool of ``workers`` processes, forked where the platform allows.

    A forked worker inherits what this process has loaded (the compiled integrator among it),
    so it starts working at once instead of importing and loading the kernel again.
    """
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    context = multiprocessing.get_context(method)
    tasks = chunks(cases, workers)
    # a forking pool starts all its workers at once: none beyond the tasks there are
    with ProcessPoolExecutor(max(1, min(workers, len(tasks))), mp_context=context,
                             initializer=_one_blas_thread) as pool:
        # a signal arriving while the workers are forked is recorded and delivered after, in
        # this try (compare.held_signals: raised inside an at-fork callback it was ignored)
        held = HeldSignals()
        try:
            with held:  # the workers are forked on the first submissions
                futures = {pool.submit(run_cases, task): task for task in tasks}
            held.deliver()
            for future in as_completed(futures):
                yield _records(future, futures[future])
        except BaseException:
            workers_running = _processes(pool)  # shutdown forgets them
            pool.shutdown(wait=False, cancel_futures=True)
            for process in workers_running:
                with contextlib.suppress(OSError, ValueError, AttributeError):
                    process.terminate()
            held.deliver()
            raise


def _processes(pool: ProcessPoolExecutor) -> list:
    """The pool's worker processes (CPython's private pid -> Process map), to be ended on an
    interruption: the interpreter's exit waits for the tasks they run (they ignore SIGINT, and
    their SIGTERM is the default), so Ctrl-C printed 'interrupted' and the process lived on
    12-16 s, its workers finishing maneuvers no one would read. Their cases are not journaled:
    a rerun runs them."""
    return list((getattr(pool, "_processes", None) or {}).values())


def run_dask(cases: list[Case], address: str) -> Iterator[list[dict]]:
    """Tasks on the Dask cluster whose scheduler listens at ``address``."""
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise ValueError("--scheduler needs Dask distributed: pip install 'flexsat[dask]'") \
            from None
    try:
        client = Client(address, timeout="10s")
    except OSError as exc:
        raise ValueError(f"--scheduler {address}: cannot reach the Dask scheduler ({exc})") \
            from None
    with client:
        workers = max(1, sum(client.nthreads().values()))
        tasks = chunks(cases, workers)
        futures = client.map(run_cases, tasks, pure=False)
        owner = {future.key: task for future, task in zip(futures, tasks, strict=True)}
        try:
            for future in dask_completed(futures):
                yield _records(future, owner[future.key])
        except BaseException:
            client.cancel(futures)
            raise


def _records(future, task: list[Case]) -> list[dict]:
    """The task's records, or an error record per case when the task itself died."""
    try:
        return future.result()
    except Exception as exc:  # noqa: BLE001 - a lost worker must not lose the cases' fate
        return [{"key": c.key, "index": c.index, "varied": c.varied, "status": "error",
                 "note": f"worker failed: {type(exc).__name__}: {exc}", "result": {},
                 "wall_s": 0.0} for c in task]
