"""A one-line progress bar for long studies: drawn on a terminal, silent everywhere else."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

__all__ = ["ProgressBar", "TimeProgress", "compile_notice"]


class ProgressBar:
    """Count finished steps and redraw ``[#####.....] 12/40 label`` in place.

    Parameters
    ----------
    total : int
        Expected number of steps (>= 1); more steps are counted but the bar stays full.
    stream : text stream, optional
        Where to draw; default ``sys.stderr`` at construction time.
    enabled : bool, optional
        Force drawing on or off; by default only when ``stream.isatty()``.
    width : int
        Characters of the bar.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> bar = ProgressBar(2, stream=out, enabled=True, width=4)
    >>> bar("one"); bar("two"); bar.close()
    >>> out.getvalue().split("\\r")[-1].strip().startswith("[####] 2/2")
    True
    """

    def __init__(self, total: int, stream: TextIO | None = None, enabled: bool | None = None,
                 width: int = 30) -> None:
        if isinstance(total, bool) or not isinstance(total, int) or total < 1:
            raise ValueError(f"total must be an integer >= 1, got {total!r}")
        self._stream = sys.stderr if stream is None else stream
        isatty = getattr(self._stream, "isatty", None)
        self._enabled = bool(isatty and isatty()) if enabled is None else bool(enabled)
        self._total, self._width, self._done = total, width, 0
        self._start = time.perf_counter()

    @property
    def enabled(self) -> bool:
        """Whether anything is drawn."""
        return self._enabled

    def __call__(self, label: str = "") -> None:
        """One step done; redraw."""
        self._done += 1
        if not self._enabled:
            return
        filled = min(self._width, self._width * self._done // self._total)
        bar = "#" * filled + "." * (self._width - filled)
        elapsed = time.perf_counter() - self._start
        line = f"[{bar}] {self._done}/{self._total} {elapsed:5.1f} s {label}"
        self._stream.write("\r" + line[:100].ljust(100))
        self._stream.flush()

    def close(self) -> None:
        """End the line."""
        if self._enabled:
            self._stream.write("\n")
            self._stream.flush()


class TimeProgress:
    """Feed a :class:`ProgressBar` of 100 steps from the simulated time of a run.

    Calling it with the time reached (s) advances the bar to that share of ``t_end_s``; a
    run shorter than ``quiet_s`` of wall time draws nothing (a bar that flashes is noise).

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> progress = TimeProgress(10.0, "torque slew", ProgressBar(100, stream=out, enabled=True),
    ...                         quiet_s=0.0)
    >>> progress(5.0); progress(10.0); progress.close()
    >>> "100/100" in out.getvalue()
    True
    """

    def __init__(self, t_end_s: float, label: str, bar: ProgressBar | None = None,
                 quiet_s: float = 1.0) -> None:
        self._bar = ProgressBar(100) if bar is None else bar
        self._t_end, self._label, self._done = float(t_end_s), label, 0
        self._start, self._quiet = time.perf_counter(), quiet_s

    def __call__(self, t_s: float) -> None:
        """The run has reached ``t_s`` seconds of simulated time."""
        if time.perf_counter() - self._start < self._quiet:
            return
        target = min(100, int(100 * t_s / self._t_end)) if self._t_end > 0 else 100
        while self._done < target:
            self._done += 1
            self._bar(f"{self._label}: t = {t_s:.4g} of {self._t_end:.4g} s")

    def close(self) -> None:
        """End the bar's line if anything was drawn."""
        if self._done:
            self._bar.close()


@contextmanager
def compile_notice(what: str = "the maneuver kernels", after_s: float = 1.0,
                   stream: TextIO | None = None, enabled: bool | None = None) -> Iterator[None]:
    """Say that numba is compiling when the block is still running after ``after_s`` seconds.

    A cold first maneuver compiles its kernels for several seconds of CPU before anything
    else happens (docs/guide/performance.md); loaded from numba's cache the same imports take
    a fraction of a second, so a block still busy after ``after_s`` is compiling, and a user
    left without a word would take the tool for hung. One line when that happens, one when the
    block ends; nothing otherwise, and nothing off a terminal (like :class:`ProgressBar`).

    Parameters
    ----------
    what : str
        What is compiled, for the message.
    after_s : float
        Seconds of wall time before the first line is written.
    stream : text stream, optional
        Where to write; default ``sys.stderr`` at entry.
    enabled : bool, optional
        Force the notice on or off; by default only when ``stream.isatty()``.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> with compile_notice(stream=out, enabled=True, after_s=60.0):
    ...     pass
    >>> out.getvalue()
    ''
    """
    stream = sys.stderr if stream is None else stream
    isatty = getattr(stream, "isatty", None)
    if not (bool(isatty and isatty()) if enabled is None else enabled):
        yield
        return
    start = time.perf_counter()
    shown = threading.Event()

    def show() -> None:
        stream.write(f"compiling {what} with numba (a first run; later runs load the "
                     "compiled code from numba's cache) ...\n")
        stream.flush()
        shown.set()

    timer = threading.Timer(after_s, show)
    timer.daemon = True  # never keeps an interrupted process alive
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        timer.join()
        if shown.is_set():
            stream.write(f"compiled in {time.perf_counter() - start:.1f} s\n")
            stream.flush()
