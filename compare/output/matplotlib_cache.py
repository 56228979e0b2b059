"""Keep matplotlib's cache-folder warning off stderr while a ``flexsat`` command runs.

With no ``MPLCONFIGDIR`` and a home folder it cannot write (read-only, immutable, a file),
matplotlib falls back to a temporary folder of its own (removed at exit) and logs two
warnings ("mkdir -p failed ...", "Matplotlib created a temporary cache directory ...").
They are not flexsat's messages and say nothing about the answer, so they are dropped. A
``MPLCONFIGDIR`` the user set is theirs: a warning about it is kept
(docs/guide/files-and-errors.md). Importing this module is cheap (no matplotlib).

A home folder that does not exist is another matter: matplotlib then *creates* it, with its
``.config`` and ``.cache`` below (``mkdir -p``; as root anywhere, ``HOME=/nonexistent`` made
``/nonexistent/.config/matplotlib``), folders the user never asked for. There, and only
there, matplotlib is given a temporary ``MPLCONFIGDIR`` for the command, removed with it.
"""

from __future__ import annotations

import contextlib
import logging
import os
import tempfile
from collections.abc import Iterator

__all__ = ["quiet_cache_warning"]

_FOLDER_CHOICE = "_get_config_or_cache_dir"  # where matplotlib decides, and warns, once


class _DefaultFolderWarning(logging.Filter):
    """Drop the records matplotlib logs while choosing its config or cache folder."""

    def filter(self, record: logging.LogRecord) -> bool:
        return record.funcName != _FOLDER_CHOICE


def _would_create_folders() -> bool:
    """matplotlib's default config or cache folder lies below a folder that does not exist
    (its base, ``$XDG_CONFIG_HOME``/``$XDG_CACHE_HOME`` or the home folder): it would make it."""
    home = os.path.expanduser("~")
    bases = [os.environ.get("XDG_CONFIG_HOME") or home, os.environ.get("XDG_CACHE_HOME") or home]
    return any(not os.path.lexists(base) for base in bases)


@contextlib.contextmanager
def quiet_cache_warning() -> Iterator[None]:
    """For the duration of the block, matplotlib's warnings about an unwritable *default*
    config or cache folder are dropped, and where it would create a missing home folder it
    is given a temporary one; nothing else is changed, and nothing stays after."""
    if os.environ.get("MPLCONFIGDIR"):
        yield
        return
    logger = logging.getLogger("matplotlib")
    drop = _DefaultFolderWarning()
    logger.addFilter(drop)
    try:
        if _would_create_folders():
            with tempfile.TemporaryDirectory(prefix="flexsat-matplotlib-") as folder:
                os.environ["MPLCONFIGDIR"] = folder
                try:
                    yield
                finally:
                    os.environ.pop("MPLCONFIGDIR", None)
        else:
            yield
    finally:
        logger.removeFilter(drop)
