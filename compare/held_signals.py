"""SIGTERM and Ctrl-C recorded across a fork, and delivered where the caller can clean up;
and a check, before output is committed, for a SIGTERM whose exception was lost.

``os.fork`` runs Python's at-fork callbacks (logging's lock handling among them). A signal
handler that raises — the CLI turns SIGTERM into an exception so that temporary files are
removed — and runs inside such a callback has its exception ignored by Python, and the command
went on to exit 0. Blocking the signals in the forking thread is not enough: the kernel then
delivers a process-directed signal to another thread (OpenBLAS keeps one), Python's C handler
marks it pending, and the main thread still runs the handler at the next bytecode, inside the
callback. So for the duration of the fork the handlers only record what arrives, and
:meth:`HeldSignals.deliver` raises it again afterwards, inside the caller's cleanup scope.

Forks are not the only place: Python also ignores an exception raised in a finalizer
(``__del__``, weakref callbacks), and a handler can run inside one wherever garbage is
collected (numba's first compile frees many llvmlite objects). A SIGTERM handler that also
remembers it was called (``received``) lets :func:`raise_if_terminated` raise it again where
output is about to be committed, so a lost exception cannot end in a written file and exit 0.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterable

__all__ = ["HeldSignals", "FORK_SIGNALS", "raise_if_terminated"]

FORK_SIGNALS = (signal.SIGTERM, signal.SIGINT)
"""The signals a command turns into exceptions (SIGTERM by the CLI, SIGINT by Python)."""


class HeldSignals:
    """A context during which ``signals`` are recorded instead of handled.

    Handlers are only changed in the main thread (elsewhere Python refuses, and signals are
    not handled there anyway); a process forked inside the context inherits the recording
    handlers and must install its own.

    Examples
    --------
    (Python's own SIGINT handler first: a process started with SIGINT ignored, as a shell's
    background job is, would keep ignoring it, and ``deliver`` does what that handler does.)

    >>> inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    >>> held = HeldSignals()
    >>> with held:
    ...     signal.raise_signal(signal.SIGINT)   # recorded, not raised here
    >>> held.arrived
    [<Signals.SIGINT: 2>]
    >>> try:
    ...     held.deliver()
    ... except KeyboardInterrupt:
    ...     print("delivered")
    delivered
    >>> _ = signal.signal(signal.SIGINT, inherited)
    """

    def __init__(self, signals: Iterable[int] = FORK_SIGNALS) -> None:
        self.signals = tuple(signals)
        self.arrived: list[signal.Signals] = []
        self._previous: dict[int, object] = {}

    def _record(self, number: int, frame) -> None:
        self.arrived.append(signal.Signals(number))

    def __enter__(self) -> HeldSignals:
        if threading.current_thread() is threading.main_thread():
            self._previous = {s: signal.signal(s, self._record) for s in self.signals}
        return self

    def __exit__(self, *exc_info) -> bool:
        for number, handler in self._previous.items():
            signal.signal(number, handler)
        self._previous = {}
        return False

    def deliver(self) -> None:
        """Raise each recorded signal again, once, with the handlers now in place."""
        arrived, self.arrived = list(dict.fromkeys(self.arrived)), []
        for number in arrived:
            signal.raise_signal(number)


def raise_if_terminated() -> None:
    """Call the SIGTERM handler again if it says it was called (``received``): a handler
    that raises then raises here, before anything is committed. No-op otherwise."""
    handler = signal.getsignal(signal.SIGTERM)
    if getattr(handler, "received", False):
        handler(signal.SIGTERM, None)
