"""What flexsat writes: whole or nothing, only over its own files, with the umask's modes.

Each test reproduces a way a user lost a file or got debris (issue 11, items 1–5).
"""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from compare.cli import main
from compare.errors import UsageError
from compare.output.files import atomic_path, atomic_paths, check_destinations, write_csv
from compare.report.folder import MANIFEST, new_build_folder, prepare_target, swap_in

DEAD_PID = 99_999_999  # beyond any pid_max: a process that cannot exist


@pytest.fixture
def umask_027():
    previous = os.umask(0o027)
    yield
    os.umask(previous)


def _build(parent: Path, name: str, marker: str) -> Path:
    """A finished report folder as the writer leaves it before the swap."""
    build = new_build_folder(parent / name)
    (build / "REPORT.md").write_text(marker)
    (build / "responses").mkdir()
    (build / "responses" / "a.csv").write_text(marker)
    (build / MANIFEST).write_text("flexsat report manifest v1\nREPORT.md\nresponses/a.csv\n")
    return build


# ---- 1. the report replaces only a previous report ------------------------------------------

def test_report_refuses_a_folder_with_a_users_file(tmp_path, capsys):
    folder = tmp_path / "d"
    folder.mkdir()
    (folder / "thesis.tex").write_text("x")
    assert main(["report", "--quick", "--out", str(folder)]) == 2
    err = capsys.readouterr().err
    assert "thesis.tex" in err and "--out" in err and err.count("\n") == 1
    assert (folder / "thesis.tex").read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]


def test_a_user_file_added_to_a_previous_report_is_kept(tmp_path):
    target = tmp_path / "rep"
    swap_in(_build(tmp_path, "rep", "one"), prepare_target(target), str(target))
    (target / "responses" / "notes.txt").write_text("mine")
    with pytest.raises(UsageError, match="notes.txt"):
        prepare_target(target)
    build = _build(tmp_path, "rep", "two")
    with pytest.raises(UsageError, match="notes.txt"):
        swap_in(build, target, str(target))
    assert (target / "responses" / "notes.txt").read_text() == "mine"
    assert (target / "REPORT.md").read_text() == "one"


def test_a_previous_report_is_replaced_whole(tmp_path):
    target = tmp_path / "rep"
    swap_in(_build(tmp_path, "rep", "one"), prepare_target(target), str(target))
    swap_in(_build(tmp_path, "rep", "two"), prepare_target(target), str(target))
    assert (target / "REPORT.md").read_text() == "two"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_the_current_folder_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(UsageError, match="current folder"):
        prepare_target(".")


def test_a_symlinked_report_folder_keeps_its_link(tmp_path):
    real = tmp_path / "real"
    link = tmp_path / "link"
    link.symlink_to(real, target_is_directory=True)
    target = prepare_target(link)
    swap_in(_build(tmp_path, "real", "one"), target, str(link))
    assert link.is_symlink() and (link / "REPORT.md").read_text() == "one"


# ---- 4. debris: stale temporary folders, killed swaps, signals, concurrency -----------------

def test_stale_debris_of_dead_processes_is_removed(tmp_path):
    stale = tmp_path / f".rep.flexsat-build-{DEAD_PID}-deadbeef"
    stale.mkdir()
    (stale / "half.png").write_text("")
    alive = tmp_path / f".rep.flexsat-build-{os.getpid()}-cafecafe"
    alive.mkdir()
    (tmp_path / f".x.csv.flexsat-tmp-{DEAD_PID}-deadbeef.csv").write_text("")
    build = new_build_folder(tmp_path / "rep")
    assert not stale.exists() and alive.exists() and build.exists()
    write_csv(tmp_path / "x.csv", ["a"], [[1.0]])
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".x")) == []


def test_a_report_set_aside_by_a_killed_swap_is_put_back(tmp_path):
    target = tmp_path / "rep"
    swap_in(_build(tmp_path, "rep", "one"), prepare_target(target), str(target))
    aside = tmp_path / f".rep.flexsat-old-{DEAD_PID}-deadbeef"
    os.rename(target, aside)  # what a SIGKILL between the two renames leaves
    swap_in(_build(tmp_path, "rep", "two"), prepare_target(target), str(target))
    assert (target / "REPORT.md").read_text() == "two"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_concurrent_swaps_onto_one_folder_leave_one_whole_report(tmp_path):
    target = tmp_path / "rep"
    errors = []

    def one(k: int) -> None:
        try:
            for j in range(10):
                build = _build(tmp_path, "rep", f"{k}-{j}")
                swap_in(build, prepare_target(target), str(target))
        except Exception as exc:  # noqa: BLE001 - collected and asserted below
            errors.append(exc)

    threads = [threading.Thread(target=one, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    marker = (target / "REPORT.md").read_text()
    assert (target / "responses" / "a.csv").read_text() == marker  # one run's files, whole


def test_sigterm_during_a_report_removes_its_temporary_folder(tmp_path):
    code = ("import sys; from compare.cli import main; "
            f"sys.exit(main(['report', '--quick', '--out', {str(tmp_path / 'rep')!r}]))")
    proc = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not any(p.name.startswith(".rep.") for p in tmp_path.iterdir()):
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM
    assert "Traceback" not in err and "terminated" in err
    assert list(tmp_path.iterdir()) == []


class _SignalledOnFinalize:
    """Sends this process SIGTERM from ``__del__`` and runs bytecode there, so the handler
    runs inside the finalizer, where Python ignores the exception it raises."""

    def __del__(self):
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(50):
            time.sleep(0.001)


def test_a_sigterm_lost_in_a_finalizer_commits_nothing(tmp_path, monkeypatch):
    # the CI met a report that ran on to exit 0 after SIGTERM (fresh clone, numba's first
    # compile freeing llvmlite objects): the handler's exception was raised inside a finalizer
    # and ignored. The handler remembers it ran, and the commit raises it again.
    from compare.cli.app import _sigterm_cleans_up, _Terminated

    lost = []
    monkeypatch.setattr(sys, "unraisablehook", lambda unraisable: lost.append(unraisable))
    with _sigterm_cleans_up(), pytest.raises(_Terminated):
        with atomic_path(tmp_path / "out.csv") as tmp:
            tmp.write_text("x")
            finalized = _SignalledOnFinalize()
            del finalized  # the SIGTERM is handled in __del__: its exception is lost there
    assert [u.exc_type for u in lost] == [_Terminated]  # the case this is about
    assert list(tmp_path.iterdir()) == []


def test_a_sigterm_lost_in_a_finalizer_swaps_no_report_in(tmp_path, monkeypatch):
    from compare.cli.app import _sigterm_cleans_up, _Terminated

    lost = []
    monkeypatch.setattr(sys, "unraisablehook", lambda unraisable: lost.append(unraisable))
    build = _build(tmp_path, "rep", "new")
    with _sigterm_cleans_up(), pytest.raises(_Terminated):
        finalized = _SignalledOnFinalize()
        del finalized
        swap_in(build, prepare_target(tmp_path / "rep"), "rep")
    assert [u.exc_type for u in lost] == [_Terminated]
    assert not (tmp_path / "rep").exists()


# ---- 2. links, devices, write errors --------------------------------------------------------

def test_a_symlink_is_followed_and_kept(tmp_path):
    real = tmp_path / "data.csv"
    real.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    write_csv(link, ["a"], [[1.0]])
    assert link.is_symlink() and real.read_text() == "a\n1.0\n"


def test_a_character_device_is_written_not_replaced():
    with atomic_path("/dev/null") as tmp:
        assert str(tmp) == "/dev/null"
        Path(tmp).write_text("x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_dev_full_stays_a_device_and_the_error_names_it(capsys):
    # refused up front (a zero-byte write fails there), not after the computation
    assert main(["campbell", "--omega-max", "20", "--points", "11", "--elements", "20",
                 "--csv", "/dev/full"]) == 2
    err = capsys.readouterr().err
    assert "--csv '/dev/full' cannot be written" in err and err.count("\n") == 1
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)
    with pytest.raises(OSError) as info:  # and a write that fails later names it too
        write_csv("/dev/full", ["a"], [[1.0]])
    assert info.value.filename == "/dev/full"
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


def test_a_write_error_names_the_users_path(tmp_path):
    target = tmp_path / "x.csv"
    with pytest.raises(OSError) as info, atomic_path(target) as tmp:
        raise OSError(28, "No space left on device", str(tmp))
    assert info.value.filename == str(target)
    assert list(tmp_path.iterdir()) == []


def test_a_folder_as_output_file_is_refused(tmp_path):
    with pytest.raises(UsageError, match="--csv .* is a folder"):
        check_destinations({"--csv": tmp_path})


# ---- 3. every destination is checked before any is written ----------------------------------

def test_one_bad_destination_writes_nothing(tmp_path, capsys):
    png = tmp_path / "p.png"
    assert main(["campbell", "--omega-max", "20", "--points", "11", "--plot", str(png),
                 "--csv", str(tmp_path / "no" / "x.csv")]) == 2
    assert "--csv" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_failure_while_writing_the_second_file_leaves_neither(tmp_path):
    first, second = tmp_path / "a.csv", tmp_path / "b.csv"
    with pytest.raises(RuntimeError), atomic_paths([first, second]) as (t1, t2):
        t1.write_text("complete")
        raise RuntimeError("the second one failed")
    assert list(tmp_path.iterdir()) == []


def test_the_same_file_twice_is_refused(tmp_path):
    with pytest.raises(UsageError, match="--plot and --csv name the same file"):
        check_destinations({"--plot": tmp_path / "x", "--csv": tmp_path / "x"})


# ---- 5. modes as a plain open() would give them ---------------------------------------------

def test_new_files_and_folders_follow_the_umask(tmp_path, umask_027):
    write_csv(tmp_path / "x.csv", ["a"], [[1.0]])
    assert stat.S_IMODE(os.stat(tmp_path / "x.csv").st_mode) == 0o640
    build = new_build_folder(tmp_path / "rep")
    assert stat.S_IMODE(os.stat(build).st_mode) == 0o750


def test_a_replaced_file_keeps_its_mode(tmp_path, umask_027):
    target = tmp_path / "x.csv"
    target.write_text("old")
    os.chmod(target, 0o604)
    write_csv(target, ["a"], [[1.0]])
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o604


def test_vtu_and_png_outputs_follow_the_umask(tmp_path, umask_027, capsys):
    vtu, png = tmp_path / "m.vtu", tmp_path / "c.png"
    assert main(["modes", "--vtu", str(vtu), "--elements", "20", "--count", "2"]) == 0
    assert main(["campbell", "--omega-max", "5", "--points", "3", "--elements", "20",
                 "--plot", str(png)]) == 0
    for path in (vtu, png):
        assert stat.S_IMODE(os.stat(path).st_mode) == 0o640, path
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png", "m.vtu"]


def test_a_folder_that_cannot_be_written_is_refused(tmp_path, monkeypatch):
    # root ignores permission bits, so the check's answer is what is simulated here
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == tmp_path
                        else real_access(p, mode))
    with pytest.raises(UsageError, match="--csv: output folder .* is not writable"):
        check_destinations({"--csv": tmp_path / "x.csv"})
    with pytest.raises(UsageError, match="--out: .* is not writable"):
        prepare_target(tmp_path / "rep")


def test_dev_stdout_is_written_as_named(capfd):
    # /dev/stdout is a link to /proc/self/fd/1, which may be a pipe: written, not replaced
    write_csv("/dev/stdout", ["a"], [[1.0]])
    assert "a\r\n1.0\r\n" in capfd.readouterr().out  # the csv module ends rows with CRLF
