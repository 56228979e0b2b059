"""The sweep journal: one JSON line per finished case, appended as cases finish.

Appending a line is the only write while a sweep runs, so an interruption loses at most the
cases in flight; a torn last line (killed mid-write) is ignored when the journal is read.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

__all__ = ["JOURNAL_NAME", "read_journal", "Journal", "is_sweep_journal"]

JOURNAL_NAME = "journal.jsonl"


def read_journal(directory: Path) -> dict[str, dict]:
    """Finished records by case key (a later record of a key replaces an earlier one)."""
    path = directory / JOURNAL_NAME
    records: dict[str, dict] = {}
    if not path.exists():
        return records
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line torn by an interruption: that case simply runs again
            if _whole(record):
                records[record["key"]] = record
    return records


def _whole(record: object) -> bool:
    """Whether a parsed line has every field the table is built from (a line edited by hand
    or cut at a point that still parses is not a finished case: it runs again)."""
    return (isinstance(record, dict) and isinstance(record.get("key"), str)
            and isinstance(record.get("status"), str) and isinstance(record.get("result"), dict)
            and "note" in record and isinstance(record.get("wall_s"), (int, float)))


def is_sweep_journal(path: Path) -> bool:
    """Whether ``path`` is empty or holds a sweep's record (every record starts ``{"key": "``,
    a torn one too): a file of the user's that only has the name must not be appended to."""
    try:
        with open(path, encoding="utf-8") as handle:
            lines = [line for line in handle if line.strip()]
    except (OSError, UnicodeDecodeError):
        return False
    return not lines or any(line.startswith('{"key": "') for line in lines)


class Journal:
    """Append records to ``directory/journal.jsonl``.

    Each record is flushed to the operating system when written, so a killed sweep keeps it;
    the file is synced to disk once, on close (a sync per millisecond case would cost more
    than the case).
    """

    def __init__(self, directory: Path) -> None:
        path = directory / JOURNAL_NAME
        torn = path.exists() and path.stat().st_size > 0 and not path.read_bytes().endswith(
            b"\n")
        self._handle = open(path, "a", encoding="utf-8")  # noqa: SIM115
        if torn:  # end the torn line, or the next record would be glued to it and lost
            self._handle.write("\n")

    def append(self, record: dict) -> None:
        """Write one finished case."""
        self._handle.write(json.dumps(record, allow_nan=False) + "\n")
        self._handle.flush()

    def close(self) -> None:
        """Sync and close the file."""
        os.fsync(self._handle.fileno())
        self._handle.close()

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
