"""Keep matplotlib's cache-folder warning off stderr while a ``flexsat`` command runs.

With no ``MPLCONFIGDIR`` and a home folder it cannot write (read-only, immutable, a file),
matplotlib falls back to a temporary folder of its own (removed at exit) and logs two
warnings ("mkdir -p failed ...", "Matplotlib created a temporary cache directory ...").
They are not flexsat's messages and say nothing about the answer, so they are dropped. A
``MPLCONFIGDIR`` the user set is theirs: a warning about it is kept
(docs/guide/files-and-errors.md). Importing this module is cheap (no matplotlib).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator

__all__ = ["quiet_cache_warning"]

_FOLDER_CHOICE = "_get_config_or_cache_dir"  # where matplotlib decides, and warns, once


class _DefaultFolderWarning(logging.Filter):
    """Drop the records matplotlib logs while choosing its config or cache folder."""

    def filter(self, record: logging.LogRecord) -> bool:
        return record.funcName != _FOLDER_CHOICE


@contextlib.contextmanager
def quiet_cache_warning() -> Iterator[None]:
    """For the duration of the block, matplotlib's warnings about an unwritable *default*
    config or cache folder are dropped; nothing else is changed, and nothing stays after."""
    if os.environ.get("MPLCONFIGDIR"):
        yield
        return
    logger = logging.getLogger("matplotlib")
    drop = _DefaultFolderWarning()
    logger.addFilter(drop)
    try:
        yield
    finally:
        logger.removeFilter(drop)
