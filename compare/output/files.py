"""Writing at the edge: JSON without NaN, tables, files that appear whole or not at all.

A regular file is written to a temporary file beside it and renamed into place, so a reader
never sees half of it and a failed run leaves the old file (or nothing). The temporary file
is created with mode 0o666 and the umask applies, as for a plain ``open()``; replacing an
existing file keeps that file's mode. A symbolic link is followed: the file it points to is
replaced, the link stays. A character device or FIFO (``/dev/null``, a pipe) is written
directly — renaming onto it would replace the device by a file; anything else that is not a
regular file is refused. Temporary files are named after the process that made them, so the
next run removes those a killed run left (``docs/guide/files-and-errors.md``).
"""

from __future__ import annotations

import contextlib
import csv
import errno
import hashlib
import json
import math
import os
import re
import secrets
import shutil
import stat
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path

from compare.errors import NumericalFailure, UsageError
from compare.held_signals import raise_if_terminated
from compare.output.provenance import provenance

__all__ = ["to_json", "atomic_path", "atomic_paths", "check_destinations", "check_suffix",
           "write_csv",
           "frequency_table", "remove_stale", "process_alive"]

_TMP_TAG = "flexsat-tmp"


def to_json(payload: dict) -> str:
    """Serialize with ``allow_nan=False``: a NaN reaching output is a bug, not a value.

    A dict payload gets a ``provenance`` entry (flexsat version, git commit or null) unless
    it has one.
    """
    if isinstance(payload, dict) and "provenance" not in payload:
        payload = {**payload, "provenance": provenance()}
    return json.dumps(payload, indent=2, allow_nan=False)


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` exists (a process of another user counts as alive)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True
    return True


_STEM_CHARS = 120
"""Longest target name kept whole in a temporary name: with the dot, tag, process id, token
and suffix the temporary name stays within the 255 bytes of a file name."""


def temp_stem(name: str) -> str:
    """``name``, or for a long one its head and a hash of the whole (unique per name)."""
    raw = os.fsencode(name)  # bytes, as the file system counts them (and undecodable ones)
    if len(raw) <= _STEM_CHARS:
        return name
    return os.fsdecode(raw[:_STEM_CHARS - 17]) + "~" + hashlib.sha1(raw).hexdigest()[:16]


def temp_name(name: str, kind: str = _TMP_TAG, suffix: str = "") -> str:
    """A hidden sibling name that says which process made it."""
    suffix = suffix if len(os.fsencode(suffix)) <= 16 else ""  # a writer may pick its format by it
    return f".{temp_stem(name)}.{kind}-{os.getpid()}-{secrets.token_hex(4)}{suffix}"


def remove_stale(directory: Path, name: str, kind: str = _TMP_TAG) -> list[Path]:
    """Remove ``name``'s temporary siblings whose process is gone; return what was removed."""
    pattern = re.compile(rf"^\.{re.escape(temp_stem(name))}\.{re.escape(kind)}-(\d+)-"
                         r"[0-9a-f]{8}")
    removed = []
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return removed
    for entry in entries:
        match = pattern.match(entry.name)
        if match is None or process_alive(int(match.group(1))):
            continue
        path = Path(entry.path)
        with contextlib.suppress(OSError):
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(path)
            else:
                path.unlink()
            removed.append(path)
    return removed


def _kind(path: Path) -> str | None:
    """``None`` (absent), ``file``, ``direct`` (char device, FIFO), ``folder`` or ``other``."""
    try:
        mode = os.stat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):  # absent, or under a file (x.txt/y)
        return None
    if stat.S_ISREG(mode):
        return "file"
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return "direct"
    return "folder" if stat.S_ISDIR(mode) else "other"


def _written_directly(path: str | os.PathLike) -> bool:
    """A device, a FIFO, or a stream named through /dev or /proc (``/dev/stdout`` may be a
    link to a regular file that fd 1 has open: renaming onto it would bypass the stream)."""
    kind = _kind(Path(path))
    if kind == "direct":
        return True
    text = str(path)
    return kind == "file" and (text.startswith(("/dev/", "/proc/"))
                               or os.path.realpath(text).startswith("/proc/"))


def _probe_device(flag: str, path: str) -> None:
    """Write zero bytes to a device or FIFO: a device that refuses every write (``/dev/full``:
    "No space left on device") is refused now rather than after the work, and nothing reaches
    a device that takes writes. A FIFO with no reader yet is left alone (it may get one)."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK | os.O_NOCTTY)
    except OSError as exc:
        if exc.errno == errno.ENXIO:  # a FIFO nobody reads yet: opening it later blocks
            return
        raise UsageError(f"{flag} {path!r} cannot be opened: {exc.strerror or exc}") from None
    try:
        os.write(fd, b"")
    except BlockingIOError:
        pass
    except OSError as exc:
        raise UsageError(f"{flag} {path!r} cannot be written: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


def check_destinations(destinations: Mapping[str, str | os.PathLike | None]) -> None:
    """Refuse, before anything is computed or written, any destination that cannot be written.

    Parameters
    ----------
    destinations : mapping
        Option name (``"--csv"``) to path, or None when the option was not given.

    Raises
    ------
    UsageError
        Naming the option: a missing output folder, a folder or non-regular file as target,
        a folder or file that is not writable, a device that refuses a (zero-byte) write
        (``/dev/full``), or two options naming the same file.
    """
    seen: dict[str, str] = {}
    for flag, path in destinations.items():
        if path is None:
            continue
        if str(path) == "":
            raise UsageError(f"{flag} needs a file name, got ''")
        # a device or pipe reached through a link (/dev/stdout) is written as named
        direct = _written_directly(path)
        real = str(path) if direct else os.path.realpath(path)
        if real in seen:
            raise UsageError(f"{seen[real]} and {flag} name the same file {str(path)!r}")
        seen[real] = flag
        kind = "direct" if direct else _kind(Path(real))
        if kind == "folder":
            raise UsageError(f"{flag} {str(path)!r} is a folder, not a file")
        if kind == "other":
            raise UsageError(f"{flag} {str(path)!r} is not a regular file, a character device "
                             "or a FIFO")
        if kind == "direct":
            if not os.access(real, os.W_OK):
                raise UsageError(f"{flag} {str(path)!r} is not writable")
            _probe_device(flag, real)
            continue
        if kind == "file" and not os.access(real, os.W_OK):
            # root passes every permission check: this is an immutable file (chattr +i) or a
            # read-only file system, where the rename onto it fails after the work
            raise UsageError(f"{flag} {str(path)!r} is not writable")
        parent = os.path.dirname(real) or "."
        if not os.path.isdir(parent):
            if os.path.islink(path):  # the user's folder exists: the link's target's does not
                raise UsageError(f"{flag} {str(path)!r} is a symbolic link to {real!r}, "
                                 "whose folder does not exist")
            what = "is not a folder" if os.path.lexists(parent) else "does not exist"
            raise UsageError(f"{flag}: output folder {os.path.dirname(str(path))!r} {what}")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise UsageError(f"{flag}: output folder {os.path.dirname(str(path)) or '.'!r} "
                             "is not writable")


def check_suffix(flag: str, path: str | os.PathLike | None, suffix: str) -> None:
    """Refuse a file name whose extension promises another format than the one written
    (``--plot c.pdf`` would be a PNG named .pdf); a device or FIFO takes any name."""
    if path is None or str(path) == "" or _written_directly(path):
        return
    if not str(path).lower().endswith(suffix):
        raise UsageError(f"{flag} must name a {suffix} file (the format written), "
                         f"got {str(path)!r}")


class _Staged:
    """One destination: a temporary sibling to fill, or the target itself for a device."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.user_path = str(path)
        direct = _written_directly(path)
        self.target = Path(path) if direct else Path(os.path.realpath(path))
        kind = "direct" if direct else _kind(self.target)
        if kind in ("folder", "other"):
            raise UsageError(f"{self.user_path!r} is not a regular file")
        self.direct = kind == "direct"
        self.mode = None if kind is None or self.direct else os.stat(self.target)
        if self.direct:
            self.tmp = self.target
            return
        directory = self.target.parent
        if not directory.is_dir():
            raise UsageError(f"output folder {os.path.dirname(self.user_path)!r} does not exist")
        remove_stale(directory, self.target.name)
        self.tmp = directory / temp_name(self.target.name, suffix=self.target.suffix)
        # 0o666 and the umask, exactly what a plain open() would give a new file; remembered,
        # since a writer may replace the temporary file by one of its own (mkstemp: 0o600)
        os.close(os.open(self.tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        self.new_mode = stat.S_IMODE(os.stat(self.tmp).st_mode)

    def finish(self) -> None:
        if self.direct:
            return
        if self.mode is None:
            os.chmod(self.tmp, self.new_mode)
            return
        os.chmod(self.tmp, stat.S_IMODE(self.mode.st_mode))
        with contextlib.suppress(OSError):  # keep the owner where we may (root)
            os.chown(self.tmp, self.mode.st_uid, self.mode.st_gid)

    def commit(self) -> None:
        if not self.direct:
            os.replace(self.tmp, self.target)

    def discard(self) -> None:
        if not self.direct:
            with contextlib.suppress(FileNotFoundError):
                os.remove(self.tmp)


def _named(exc: OSError, staged: Sequence[_Staged]) -> OSError:
    """The error with the user's path in place of a temporary one."""
    for s in staged:
        if exc.filename is None or str(exc.filename) in (str(s.tmp), str(s.target)):
            if exc.filename is None and len(staged) > 1:
                continue
            return OSError(exc.errno, exc.strerror or str(exc), s.user_path)
    return exc


@contextlib.contextmanager
def atomic_paths(paths: Sequence[str | os.PathLike]) -> Iterator[list[Path]]:
    """Yield one path to write per destination; all of them appear only if the block succeeds.

    The renames happen together at the end, after every file is complete, so a failure while
    writing any of them leaves none (devices and FIFOs, written directly, excepted).

    Raises
    ------
    OSError
        A write error, with ``filename`` the user's path (not the temporary one).
    """
    staged: list[_Staged] = []
    try:
        for path in paths:
            try:
                staged.append(_Staged(path))
            except OSError as exc:  # the temporary file could not be made: name the user's
                raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
        yield [s.tmp for s in staged]
        for s in staged:
            s.finish()
        raise_if_terminated()  # a SIGTERM whose exception was lost commits nothing
        for s in staged:
            s.commit()
    except OSError as exc:
        raise _named(exc, staged) from None
    finally:
        for s in staged:
            s.discard()


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it into place only if the block succeeds."""
    with atomic_paths([path]) as (tmp,):
        yield tmp


def check_finite_rows(path: str | os.PathLike, rows: Sequence[Sequence]) -> None:
    """Refuse a table with NaN or infinity: a non-finite number reaching output is a failure."""
    for row in rows:
        for value in row:
            if isinstance(value, float) and not math.isfinite(value):
                raise NumericalFailure(f"refusing to write non-finite value {value!r} to {path}")


def write_csv(path: str | os.PathLike, header: Sequence[str],
              rows: Sequence[Sequence[float | str | None]]) -> None:
    """Write a CSV file atomically; ``None`` becomes an empty field, never the text "nan"."""
    check_finite_rows(path, rows)
    with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows([["" if v is None else v for v in row] for row in rows])


def frequency_table(payload: dict, title: Callable[[dict], str]) -> str:
    """Readable table of a ``frequencies`` payload (see the CLI's JSON contract), each number
    with the digits its ``tolerance`` needs (:func:`compare.output.digits.significant_digits`;
    ω² twice as many in relative terms as the frequency)."""
    from compare.output.digits import significant_digits

    tolerance = payload.get("tolerance")
    d = significant_digits(tolerance)
    d2 = significant_digits(None if tolerance is None else 2.0 * tolerance, minimum=10)
    width = max(12, d + 7)
    lines = [title(payload),
             f"{'mode':>4}  {'omega^2 (rad^2/s^2)':>20}  {'f (Hz)':>{width}}  status"]
    kinds = payload.get("instability") or [None] * len(payload["stable"])
    flutter = payload.get("flutter_frequency_hz") or [None] * len(payload["stable"])
    for k, (lam, f, ok, g, kind, ff) in enumerate(
            zip(payload["eigenvalues_rad2_s2"], payload["frequencies_hz"], payload["stable"],
                payload["growth_rate_1_s"], kinds, flutter, strict=True), start=1):
        freq = f"{f:{width}.{d}g}" if ok else f"{'-':>{width}}"
        if ok:
            status = "stable"
        elif kind == "flutter":
            status = (f"UNSTABLE (flutter at {ff:.{d}g} Hz, growth rate {g:.{d}g} 1/s)")
        else:
            status = f"UNSTABLE (divergence, growth rate {g:.{d}g} 1/s)"
        lines.append(f"{k:>4}  {lam:20.{d2}g}  {freq}  {status}")
    for warning in payload.get("warnings", []):
        lines.append(f"warning: {warning}")
    return "\n".join(lines)
