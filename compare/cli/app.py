"""``flexsat`` entry point: build the parser from the command modules, run, map errors to exits.

Exit codes (``docs/guide/files-and-errors.md``): 0 done; 2 a refused request (bad option,
scene key or destination: one line naming it, nothing written); 1 a valid request that could
not be answered honestly (numerical failure, write error, a stdout that cannot take the
output: one line); 130 interrupted (Ctrl-C), 141 stdout's reader exited (``| head``, no
message) and 143 terminated (SIGTERM), after removing temporary files. No exit prints a traceback,
unless ``FLEXSAT_DEBUG=1`` asks for one.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from collections.abc import Iterator, Sequence

import numpy as np

from compare.cli import maneuvers, modes, plant, run, spectral, studies, sweep
from compare.cli.common import (
    EXIT_FAILURE,
    EXIT_INTERRUPT,
    EXIT_USAGE,
    NumericalFailure,
    Parser,
    RunFailure,
    UsageError,
)
from compare.held_signals import raise_if_terminated
from compare.output.matplotlib_cache import quiet_cache_warning
from compare.selection.records import EXIT_NOT_MET, RunFailedError, SelectionError

__all__ = ["main", "build_parser", "EXIT_TERMINATED", "EXIT_READER_GONE"]

EXIT_TERMINATED = 128 + signal.SIGTERM
EXIT_READER_GONE = 128 + signal.SIGPIPE  # stdout's reader exited, as `yes | head -1` reports


class _Terminated(BaseException):
    """SIGTERM turned into an exception, so ``finally`` blocks remove temporary files."""


class _Version(argparse.Action):
    """``--version``: the installed distribution's version, looked up only when asked (the
    metadata import is not paid by every command)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="print flexsat's version and exit"):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from importlib import metadata

        try:
            version = metadata.version("flexsat")
        except metadata.PackageNotFoundError:  # run from a source tree, not installed
            version = "unknown (not installed)"
        sys.stdout.write(f"flexsat {version}\n")
        parser.exit()


def build_parser() -> Parser:
    """The argument parser of ``flexsat``."""
    parser = Parser(prog="flexsat", description="Dynamic stiffening of rotating flexible beams.")
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in (spectral, modes, maneuvers, studies, plant, sweep, run):
        module.register(sub)
    return parser


class _RaiseTerminated:
    """SIGTERM's handler: raises :class:`_Terminated`, and remembers it was called so that a
    lost exception is raised again before output is committed
    (:func:`compare.held_signals.raise_if_terminated`)."""

    def __init__(self) -> None:
        self.received = False

    def __call__(self, signum, frame) -> None:
        self.received = True
        raise _Terminated


@contextlib.contextmanager
def _sigterm_cleans_up() -> Iterator[None]:
    """Turn SIGTERM into an exception for the duration of the call (main thread only)."""
    try:
        previous = signal.signal(signal.SIGTERM, _RaiseTerminated())
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _one_line(text: str) -> str:
    text = " ".join(str(text).split())
    return text if text.startswith("flexsat") else f"flexsat: error: {text}"


def _fail(prefix: str, exc: BaseException) -> str:
    detail = str(exc) or type(exc).__name__
    return f"flexsat: {prefix}: {' '.join(detail.split())}"


_NUMERICAL_PACKAGES = {"numpy", "scipy", "skfem", "numba", "meshio", "matplotlib"}


def _raised_by_numerics(exc: BaseException) -> bool:
    """Whether ``exc`` was raised inside a numerical package rather than by a flexsat check:
    such a ValueError is a computation that went wrong, not an argument the user gave."""
    tb = exc.__traceback__
    last = None
    while tb is not None:
        last, tb = tb, tb.tb_next
    if last is None:
        return False
    module = str(last.tb_frame.f_globals.get("__name__", ""))
    return module.split(".")[0] in _NUMERICAL_PACKAGES


@contextlib.contextmanager
def _printable_stdout() -> Iterator[None]:
    """Escape what stdout's encoding cannot show (Ω, λ, γ in an ASCII or Latin-1 locale)
    instead of failing after the work is done and its files are written."""
    stream = sys.stdout
    errors = getattr(stream, "errors", None)
    try:
        stream.reconfigure(errors="backslashreplace")
    except (AttributeError, ValueError, OSError):  # not a text file (closed, replaced)
        yield
        return
    try:
        yield
    finally:
        with contextlib.suppress(AttributeError, ValueError, OSError):
            stream.reconfigure(errors=errors)


class _StdoutFailed(Exception):
    """stdout could not take the command's output (full, closed, an I/O error)."""

    def __init__(self, reason: str, before: bool = False) -> None:
        super().__init__(reason)
        self.before = before  # found before the command ran: nothing computed or written


class _ReaderGone(Exception):
    """stdout is a pipe whose reader has exited (``| head -1``)."""


def _write_stdout(text: str | None) -> None:
    """Write ``text`` and a newline to stdout and flush it now, so that a stdout that cannot
    take it is found here, not by the interpreter's exit (a traceback-like "Exception
    ignored" and exit 120)."""
    stream = sys.stdout
    if stream is None:  # started with fd 1 closed (`>&-`)
        raise _StdoutFailed("it is closed")
    try:
        if text is not None:
            stream.write(text + "\n")
        stream.flush()
    except ValueError:
        if not getattr(stream, "closed", False):  # an encoding error is not a closed stream
            raise
        raise _StdoutFailed("it is closed") from None
    except OSError as exc:
        raise _stdout_error(exc) from None


def _stdout_error(exc: OSError, before: bool = False) -> Exception:
    if isinstance(exc, BrokenPipeError):
        return _ReaderGone()
    return _StdoutFailed(exc.strerror or str(exc), before)


def _probe_stdout() -> None:
    """Before any work, a zero-byte write to the process's stdout: a device that takes no
    write (``> /dev/full``) or a closed stdout (``>&-``) is found before the command computes
    or writes anything. (A disk that fills up, a reader that leaves, are found at the end.)"""
    stream = sys.stdout
    if stream is None:
        raise _StdoutFailed("it is closed", before=True)
    if stream is not sys.__stdout__:  # a caller's or a test's stream: not ours to probe
        return
    try:
        fd = stream.fileno()
    except (AttributeError, ValueError, OSError):
        return
    try:
        os.write(fd, b"")
    except OSError as exc:
        raise _stdout_error(exc, before=True) from None


def _silence_stdout() -> None:
    """Point the process's stdout at /dev/null, so that what is still buffered for it is not
    tried again at exit; only the real stdout (a test's captured stream is left alone)."""
    stream = sys.stdout
    if stream is None or stream is not sys.__stdout__:
        return
    with contextlib.suppress(AttributeError, ValueError, OSError):
        fd = stream.fileno()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``flexsat``; returns the exit code (0, 1, 2, 130, 141 or 143)."""
    debug = os.environ.get("FLEXSAT_DEBUG") == "1"
    try:
        with (_sigterm_cleans_up(), np.errstate(all="ignore"), _printable_stdout(),
              quiet_cache_warning()):
            _probe_stdout()
            try:
                args = build_parser().parse_args(argv)
            except SystemExit as exc:
                if exc.code in (0, None) and sys.stdout is not None:
                    _write_stdout(None)  # --help, --version: their text must reach stdout
                raise
            except OSError as exc:  # parsing opens no file: --help or --version's stdout
                raise _stdout_error(exc) from None
            output = args.run(args)
            raise_if_terminated()  # a SIGTERM whose exception a finalizer swallowed
            _write_stdout(str(output))
    except _ReaderGone:
        # the reader went away (e.g. `| head`): stop quietly with the status a Unix tool
        # killed by SIGPIPE has (files the command wrote are complete)
        _silence_stdout()
        return EXIT_READER_GONE
    except _StdoutFailed as exc:
        _silence_stdout()
        what = ("nothing computed or written" if exc.before
                else "files the command wrote are complete")
        print(f"flexsat: error: cannot write to stdout: {exc} ({what})", file=sys.stderr)
        return EXIT_FAILURE
    except UsageError as exc:
        print(_one_line(exc), file=sys.stderr)
        return EXIT_USAGE
    except RunFailedError as exc:  # a run the answer needed stopped before its end
        print(_one_line(f"flexsat: error: {exc}"), file=sys.stderr)
        return EXIT_NOT_MET
    except SelectionError as exc:  # no model within reach meets the tolerance asked for
        print(_one_line(f"flexsat: cannot meet the tolerance: {exc}"), file=sys.stderr)
        return EXIT_NOT_MET
    except KeyboardInterrupt:
        print("flexsat: interrupted", file=sys.stderr)
        return EXIT_INTERRUPT
    except _Terminated:
        print("flexsat: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except RunFailure as exc:  # a failed maneuver run: its message says what and where
        print(_one_line(exc), file=sys.stderr)
        return EXIT_FAILURE
    except NumericalFailure as exc:
        print(_fail("numerical failure", exc), file=sys.stderr)
        return EXIT_FAILURE
    except np.linalg.LinAlgError as exc:  # a ValueError subclass, but not the user's fault
        if debug:
            raise
        print(_fail("numerical failure (linear algebra)", exc), file=sys.stderr)
        return EXIT_FAILURE
    except ValueError as exc:
        if debug:
            raise
        if _raised_by_numerics(exc):  # e.g. scipy's "array must not contain infs or NaNs"
            print(_fail("numerical failure", exc), file=sys.stderr)
            return EXIT_FAILURE
        # library argument checks (SceneError included): the message names the parameter
        print(_one_line(exc), file=sys.stderr)
        return EXIT_USAGE
    except OSError as exc:
        where = exc.filename if exc.filename is not None else "output"
        print(f"flexsat: error: cannot write {where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_FAILURE
    except (ArithmeticError, RuntimeError, MemoryError) as exc:
        if debug:
            raise
        print(_fail("numerical failure", exc), file=sys.stderr)
        return EXIT_FAILURE
    except Exception as exc:  # a bug: say so in one line rather than a traceback
        if debug:
            raise
        print(f"flexsat: internal error ({type(exc).__name__}: {' '.join(str(exc).split())});"
              " rerun with FLEXSAT_DEBUG=1 for the traceback", file=sys.stderr)
        return EXIT_FAILURE
    return getattr(output, "exit_code", 0)  # `flexsat run`: 1 when a tolerance was not met


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
