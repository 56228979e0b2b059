"""The report folder: built aside, swapped in whole, and only ever replacing a report.

``flexsat report --out DIR`` writes into a temporary sibling of ``DIR`` and renames it into
place when complete. ``DIR`` may be absent, empty, or a previous report; a previous report
is recognised by its manifest (:data:`MANIFEST`, the list of files it wrote) and is replaced
only if it holds nothing else — a folder with any other content is refused, so a user's file
is never deleted. The swap runs under an exclusive lock on the parent folder, so concurrent
runs onto one folder take turns and each leaves a whole report. Temporary folders carry the
process id; the next run removes those of processes that are gone (a SIGKILL), and puts back
a previous report that a killed swap had set aside.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import re
import shutil
import stat
from collections.abc import Iterator
from pathlib import Path

from compare.errors import UsageError
from compare.held_signals import raise_if_terminated
from compare.output.files import process_alive, remove_stale, temp_name, temp_stem

__all__ = ["MANIFEST", "prepare_target", "new_build_folder", "write_manifest", "swap_in"]

MANIFEST = ".flexsat-report"
"""File listing, one per line after a header, the files a report wrote (paths relative)."""

_HEADER = "flexsat report manifest v1"
_BUILD = "flexsat-build"
_OLD = "flexsat-old"


def _manifest(folder: Path) -> set[str] | None:
    """The files a previous report listed, or None if ``folder`` holds no manifest."""
    try:
        lines = (folder / MANIFEST).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return None
    if not lines or lines[0] != _HEADER:
        return None
    return set(lines[1:])


def _foreign(folder: Path) -> str | None:
    """The first entry of ``folder`` that no manifest accounts for, or None.

    Outside the lock another run may be swapping the folder while it is read: an entry that is
    gone by the time it would be named is such a swap, not a user's file, and a refusal is
    confirmed by a second read. Under the lock (:func:`swap_in`) nothing moves.
    """
    first = _foreign_once(folder)
    return None if first is None else _foreign_once(folder)


def _foreign_once(folder: Path) -> str | None:
    try:
        entries = sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))
    except FileNotFoundError:
        return None
    if not entries:
        return None
    listed = _manifest(folder)
    if listed is None:
        return None if _vanished(folder, entries[0]) else entries[0]
    folders = {str(Path(f).parent) for f in listed} | {
        str(parent) for f in listed for parent in Path(f).parents}
    for entry in entries:
        path = folder / entry
        if entry == MANIFEST or entry in listed and not path.is_dir():
            continue
        if path.is_dir() and not path.is_symlink() and entry in folders:
            continue
        return None if _vanished(folder, entry) else entry
    return None


def _vanished(folder: Path, entry: str) -> bool:
    """Whether ``entry`` disappeared while the folder was being read."""
    return not os.path.lexists(folder / entry)


def _restore_or_remove_old(parent: Path, name: str, target: Path) -> None:
    """A killed swap may have left the previous report aside: put it back, or remove it."""
    pattern = re.compile(rf"^\.{re.escape(temp_stem(name))}\.{_OLD}-(\d+)-[0-9a-f]{{8}}$")
    for entry in sorted(os.scandir(parent), key=lambda e: e.name):
        match = pattern.match(entry.name)
        if match is None or process_alive(int(match.group(1))):
            continue
        with contextlib.suppress(OSError):
            if not target.exists():
                os.rename(entry.path, target)
            else:
                shutil.rmtree(entry.path)


def prepare_target(out_dir: str | os.PathLike) -> Path:
    """Check ``--out`` and return the real folder path to swap a report into.

    A symbolic link is followed (its target folder is replaced, the link stays).

    Raises
    ------
    UsageError
        Parent missing or not writable, a non-folder in the way, or a folder that is not
        empty and not a previous flexsat report.
    """
    user = str(out_dir)
    target = Path(os.path.realpath(out_dir))
    parent = target.parent
    if target == parent:
        raise UsageError(f"--out {user!r} is the file-system root; name a folder for the report")
    if not parent.is_dir():
        raise UsageError(f"--out: the output folder's parent {str(Path(user).parent)!r} "
                         + ("is not a folder" if parent.exists() else "does not exist"))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"--out: the output folder's parent {str(Path(user).parent)!r} "
                         "is not writable")
    # one stat, not exists() then is_dir(): outside the lock another run may rename the
    # folder away between two calls, which is a swap in progress, not a file in the way
    try:
        is_folder = stat.S_ISDIR(os.stat(target).st_mode)
    except FileNotFoundError:
        is_folder = None
        if os.path.islink(target):
            raise UsageError(f"--out {user!r} is a broken symbolic link") from None
    if is_folder is not None:
        if not is_folder:
            raise UsageError(f"--out {user!r} exists and is not a folder")
        if Path.cwd().resolve() == target or target in Path.cwd().resolve().parents:
            raise UsageError(f"--out {user!r} is the current folder or holds it; the report "
                             "replaces its folder as a whole, name another one")
        foreign = _foreign(target)
        if foreign is not None:
            raise UsageError(f"--out {user!r} holds {foreign!r}, which no previous flexsat "
                             "report wrote; refusing to replace it (name an empty or new "
                             "folder)")
    return target


def new_build_folder(target: Path) -> Path:
    """A fresh temporary folder beside ``target`` (mode 0o777 less the umask)."""
    remove_stale(target.parent, target.name, _BUILD)
    build = target.parent / temp_name(target.name, _BUILD)
    os.mkdir(build, 0o777)
    return build


def write_manifest(build: Path) -> tuple[str, ...]:
    """List every file of ``build`` in its manifest; return the sorted list."""
    files = tuple(sorted(str(p.relative_to(build)) for p in build.rglob("*") if p.is_file()))
    (build / MANIFEST).write_text("\n".join((_HEADER,) + files) + "\n", encoding="utf-8")
    return files


@contextlib.contextmanager
def _locked(folder: Path) -> Iterator[None]:
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def swap_in(build: Path, target: Path, user: str) -> None:
    """Move the finished ``build`` folder to ``target`` (replacing a previous report).

    Under the parent's lock the target is checked again (another run may have written it),
    the previous report is set aside, the new one renamed in and the old one removed; if the
    second rename fails, the previous report is put back.
    """
    parent = target.parent
    raise_if_terminated()  # a SIGTERM whose exception was lost swaps nothing in
    with _locked(parent):
        _restore_or_remove_old(parent, target.name, target)
        prepare_target(target)
        old = None
        if target.exists():
            old = parent / temp_name(target.name, _OLD)
            os.rename(target, old)
        try:
            os.rename(build, target)
        except OSError as exc:
            if old is not None:
                os.rename(old, target)
            raise OSError(exc.errno, exc.strerror, user) from None
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
