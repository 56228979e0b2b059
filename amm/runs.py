"""One prepared maneuver flown segment by segment: the compiled runs in chunks, the scipy run.

Each run is split at the end of the maneuver (t_f or T), where the profile has a kink in a
higher derivative, so that neither integrator steps across it. The compiled run goes in
chunks of ~10 ms of work that resume with the same step sequence, holding Ctrl-C until a
chunk ends (docs/theory/time-integration.md).
"""

from __future__ import annotations

import bisect
import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numpy as np

from . import compiled, kernels
from .maneuvers import Maneuver
from .reference import integrate_reference, numpy_rhs

__all__ = ["DIVERGENCE_MULTIPLE", "SMALL_DEFLECTION_LIMIT", "STATUS_BUDGET", "run_compiled",
           "run_scipy"]

DIVERGENCE_MULTIPLE = 100.0
"""A run is stopped as diverged once the tip deflection exceeds this multiple of L: far beyond
anything physical (the model assumes small deflection), yet well before overflow."""

SMALL_DEFLECTION_LIMIT = 0.3
"""Tip deflection, as a fraction of L, beyond which the linear-strain (small-deflection) beam
theory of both models is no longer a description of the beam."""

STATUS_BUDGET = -1  # the run's step budget is used up (decided here, between chunks)
_STATUS = {compiled.STATUS_OK: "ok", compiled.STATUS_BOUND: "diverged",
           compiled.STATUS_NONFINITE: "diverged", compiled.STATUS_STEP: "failed",
           STATUS_BUDGET: "failed"}


_SHORTEST_TAIL = 1e-9
"""A run ending less than 1e-9·max(1, t_f) s after the maneuver's end is flown as one
segment: a tail that short is below what the integrators can step (their floor is
1e-14·max(1, t), the exponential method starting at 1e-3 of the segment; measured with
t_f = 1 s: a 1e-12 s tail failed as "step size collapsed"), and the kink inside the last
step is 1e-9 of it."""


def _segments(maneuver: Maneuver, t_end: float,
              breaks: tuple[float, ...] = ()) -> list[tuple[float, float]]:
    """The pieces a run is flown in: split at the maneuver's end, and the maneuver itself at
    ``breaks`` (where the exponential method changes its split) a shortest tail clear of
    both ends."""
    pieces = [(0.0, t_end)]
    if maneuver.end_s + _SHORTEST_TAIL * max(1.0, maneuver.end_s) < t_end:
        pieces = [(0.0, maneuver.end_s), (maneuver.end_s, t_end)]
    a, b = pieces[0]
    inner = [x for x in sorted(breaks)
             if a + _SHORTEST_TAIL * max(1.0, x) < x < b - _SHORTEST_TAIL * max(1.0, b)]
    edges = [a, *inner, b]
    return list(zip(edges[:-1], edges[1:], strict=True)) + pieces[1:]


def _reason(status: int, t_stop: float, bound: float, max_steps: int,
            t_end: float | None = None) -> str | None:
    if status == compiled.STATUS_BOUND:
        return (f"tip deflection exceeded {bound:g} m ({DIVERGENCE_MULTIPLE:g} L) "
                f"at t = {t_stop:.6g} s")
    if status == compiled.STATUS_NONFINITE:
        return f"state became non-finite at t = {t_stop:.6g} s"
    if status == compiled.STATUS_STEP:
        return f"step size collapsed (below 1e-14 t) at t = {t_stop:.6g} s"
    if status == STATUS_BUDGET:
        text = f"step budget of {max_steps} steps exhausted at t = {t_stop:.6g} s"
        if t_end is not None and 0.0 < t_stop < t_end:
            # what the whole run would take at the pace so far: the budget to ask for
            text += (f" (at that pace the run to t = {t_end:.6g} s takes about "
                     f"{max_steps * t_end / t_stop:.2g} steps)")
        return text
    return None


def _beyond_theory(y_out: np.ndarray, prepared, bound: float) -> str:
    """Why a failed run may have failed: its tip had left small-deflection theory (empty when
    it had not). A step collapse there is the model's, not the maneuver's, so say so."""
    length = bound / DIVERGENCE_MULTIPLE
    size = prepared.tip_check.size
    if y_out.shape[0] == 0:
        return ""
    peak = float(np.max(np.abs(y_out[:, prepared.i2:prepared.i2 + size] @ prepared.tip_check)))
    if not peak > SMALL_DEFLECTION_LIMIT * length:
        return ""
    return (f"; by then the tip had reached {peak:.3g} m ({peak / length:.2g} L), beyond "
            f"small-deflection beam theory ({SMALL_DEFLECTION_LIMIT:g} L): the models do not "
            "describe this maneuver")


def _chunk_steps(n_state: int) -> int:
    """Steps per compiled call: ~10 ms of work, so Ctrl-C is answered promptly."""
    return max(200, 3_000_000 // (13 * n_state * n_state))


@contextmanager
def _interrupts_between_chunks() -> Iterator[Callable[[], None]]:
    """Hold Ctrl-C (and a Python SIGTERM handler) while a compiled chunk runs; the caller
    calls the yielded function between chunks, which delivers what arrived.

    An exception raised inside numba's call machinery surfaces as a SystemError, so for the
    run only, SIGINT and a SIGTERM that Python handles set a flag instead: between chunks a
    SIGINT becomes KeyboardInterrupt and a SIGTERM is handed to the handler it was meant for
    (the CLI's turns it into an exception that cleans up). Nothing changes off the main
    thread; SIGINT is held only while it has Python's default handler, SIGTERM only while a
    Python function handles it. The previous handlers are restored.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: None
        return
    received: list[int] = []
    held = {}
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        held[signal.SIGINT] = signal.default_int_handler
    if callable(signal.getsignal(signal.SIGTERM)):
        held[signal.SIGTERM] = signal.getsignal(signal.SIGTERM)
    for signum in held:
        signal.signal(signum, lambda number, frame: received.append(number))

    def deliver() -> None:
        # each signal is delivered once: a SIGTERM handler that returns is not called again
        pending = list(received)
        received.clear()
        if signal.SIGINT in pending:
            raise KeyboardInterrupt
        if signal.SIGTERM in pending:
            held[signal.SIGTERM](signal.SIGTERM, None)

    try:
        yield deliver
    finally:
        for signum, handler in held.items():
            signal.signal(signum, handler)
    # a signal that arrived after the last chunk's delivery (the run's own wrap-up) would
    # otherwise be lost with the flag: Ctrl-C there was swallowed and the command ran on
    deliver()


def run_compiled(prepared, system, maneuver, t_end, t_out, rtol, atol, bound, model, fixed,
                  max_steps, progress=None):
    """DOP853 (:mod:`amm.compiled`), or the exponential integrator when the prepared run
    carries a modal split (:mod:`amm.exponential`)."""
    to_model = None
    breaks: tuple[float, ...] = ()
    if prepared.split is not None:
        from . import exponential, shifted_hub

        arrays = exponential.workspace(prepared.n_state, prepared.split, system)
        plan = prepared.split_plan or ((0.0, prepared.split),)
        starts = [start for start, _ in plan]
        # each split flies its own piece of the run (a spin-up's bands of θ̇², its coast)
        breaks = tuple(starts[1:])

        def integrator(y, t, b, samples, rtol, atol, allowance, tip, i2, bound, system, *rest):
            # by the piece's end, so every chunk of a piece takes the same split
            split = plan[max(bisect.bisect_left(starts, b) - 1, 0)][1]
            return exponential.integrate(y, t, b, samples, rtol, atol, allowance, tip, i2,
                                         bound, system, split, *rest, arrays)
        if shifted_hub.is_shifted(system):
            # the run's states stay shifted from chunk to chunk; its samples are mapped back
            def to_model(states):
                return shifted_hub.to_model(states, system)
    else:
        arrays = compiled.workspace(prepared.n_state, system)

        def integrator(*args):
            return compiled.integrate(*args, arrays)
    with _interrupts_between_chunks() as deliver_signals:
        return _chunks(prepared, system, maneuver, t_end, t_out, rtol, atol, bound, fixed,
                       max_steps, deliver_signals, progress, integrator, to_model, breaks)


def _chunks(prepared, system, maneuver, t_end, t_out, rtol, atol, bound, fixed, max_steps,
            deliver_signals, progress, integrator, to_model=None, breaks=()):
    # from rest: zero in the model's coordinates and in shifted ones alike
    y = np.zeros(prepared.n_state)
    y_stop = np.zeros(prepared.n_state)
    rows = []
    stop_time = None
    steps = rejected = evaluations = 0
    status, t_stop = compiled.STATUS_OK, 0.0
    chunk = _chunk_steps(prepared.n_state)
    kernel = kernels.rhs_address()  # this process's compiled right-hand side
    rtol, atol, fixed = float(rtol), float(atol), float(fixed)
    for index, (a, b) in enumerate(_segments(maneuver, t_end, breaks)):
        # a sample on a segment boundary belongs to the first segment
        lo = 0 if index == 0 else np.searchsorted(t_out, a, side="right")
        hi = np.searchsorted(t_out, b, side="right")
        samples = t_out[lo:hi]
        t, rejected_last = a, False
        if fixed > 0.0:
            h = fixed
        elif prepared.split is not None:
            # the exponential method's error control settles within a few steps from 1e-3
            # of the segment (measured: 3–6 rejections per run)
            h = min(1e-3 * (b - a), prepared.max_step_s)
        else:
            h = compiled.initial_step(y, a, b, rtol, atol, system)
            evaluations += 2
        while True:
            allowance = min(chunk, max_steps - steps)
            y_seg = np.zeros((samples.size, prepared.n_state))
            filled, status, t_stop, s, r, e, h, rejected_last = integrator(
                y, t, b, samples, rtol, atol, allowance, prepared.tip_check, prepared.i2, bound,
                system, fixed, prepared.max_step_s, h, rejected_last, kernel, y_seg, y_stop)
            deliver_signals()
            if progress is not None:
                progress(float(t_stop))
            steps, rejected, evaluations = steps + s, rejected + r, evaluations + e
            rows.append(y_seg[:filled])
            samples = samples[filled:]
            y, t = y_stop.copy(), t_stop
            if status != compiled.STATUS_CHUNK:
                break
            if steps >= max_steps:
                status = STATUS_BUDGET
                break
        if status != compiled.STATUS_OK:
            if np.all(np.isfinite(y_stop)):
                rows.append(y_stop[None, :])  # where it stopped, so peaks include that state
                stop_time = t_stop
            break
    y_out = np.vstack(rows) if rows else np.zeros((0, prepared.n_state))
    if to_model is not None and len(y_out):
        y_out = to_model(y_out)
    reason = _reason(status, t_stop, bound, max_steps, t_end)
    if _STATUS[status] == "failed":
        reason += _beyond_theory(y_out, prepared, bound)
    return (y_out, len(y_out), _STATUS[status], t_stop, (steps, rejected, evaluations),
            reason, stop_time)


def run_scipy(prepared, system, maneuver, t_end, t_out, rtol, atol, bound, model, fixed,
              max_steps, progress=None):
    rhs = numpy_rhs(prepared.matrices, model, prepared.axial, maneuver, prepared.free)
    y_out, status, t_stop, steps, evaluations, stop_time, message = integrate_reference(
        rhs, prepared.n_state, _segments(maneuver, t_end), t_out, rtol, atol, prepared.tip2,
        bound, prepared.max_step_s, max_steps=max_steps, progress=progress)
    reason = message
    if status == "diverged" and stop_time is not None:
        reason = _reason(compiled.STATUS_BOUND, t_stop, bound, 0)
    return y_out, len(y_out), status, t_stop, (steps, 0, evaluations), reason, stop_time
