"""The notice a cold first maneuver prints while numba compiles (compare.output.progress)."""

from __future__ import annotations

import io
import threading

import pytest

from compare.output.progress import compile_notice


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def _wait_for(stream: io.StringIO, text: str, timeout_s: float = 10.0) -> bool:
    done = threading.Event()
    for _ in range(int(timeout_s / 0.01)):
        if text in stream.getvalue():
            return True
        done.wait(0.01)
    return False


def test_a_block_still_running_gets_one_line_before_and_one_after():
    out = _Terminal()
    with compile_notice("the kernels", after_s=0.0, stream=out):
        # the block outlives the delay: wait until the timer thread has written
        assert _wait_for(out, "compiling the kernels with numba")
    lines = out.getvalue().splitlines()
    assert len(lines) == 2
    assert lines[1].startswith("compiled in ") and lines[1].endswith(" s")


def test_a_block_done_before_the_delay_prints_nothing():
    out = _Terminal()
    with compile_notice(after_s=3600.0, stream=out):
        pass
    assert out.getvalue() == ""


def test_nothing_off_a_terminal_unless_asked():
    quiet = io.StringIO()  # isatty() is False: a pipe or a file
    with compile_notice(after_s=0.0, stream=quiet):
        assert not _wait_for(quiet, "compiling", timeout_s=0.2)
    assert quiet.getvalue() == ""
    forced = io.StringIO()
    with compile_notice(after_s=0.0, stream=forced, enabled=True):
        assert _wait_for(forced, "compiling")


def test_an_exception_in_the_block_passes_through_and_stops_the_timer():
    out = _Terminal()
    with pytest.raises(KeyboardInterrupt):
        with compile_notice(after_s=3600.0, stream=out):
            raise KeyboardInterrupt
    assert out.getvalue() == ""
    assert not any(isinstance(t, threading.Timer) and t.is_alive()
                   for t in threading.enumerate())
