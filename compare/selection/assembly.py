"""Assumed-mode matrices kept while a process answers many cases of one structure.

The spectral selector solves each rung n of its ladder against the basis 2n of the same
assembly, then measures the axial field on the chosen basis; a sweep does that for every
case. Over a sweep of the spin, the model or the tolerance the structure does not change, so
the same assemblies recur: assembling was ~50–75 % of a selected frequency case
(docs/guide/performance.md). Here they are assembled once per process.

The cache is a pure function of hashable inputs (the frozen satellite, the number of modes,
the axial flag), bounded, and hands out read-only arrays, so one caller cannot change what
another gets: a hit returns exactly what a fresh assembly would (a test checks it bit for
bit). A structure that cannot be hashed is assembled each time.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import amm

__all__ = ["modal_matrices", "forget_assemblies", "CACHED_ASSEMBLIES"]

CACHED_ASSEMBLIES = 48
"""Entries kept. One selected case needs up to ~9 (five rungs at 2n, the axial measurement
at the chosen n with and without the rod modes, the answer's own n); a 64-mode axial
assembly is ~0.3 MB, so the bound is ~15 MB at worst."""


@functools.lru_cache(maxsize=CACHED_ASSEMBLIES)
def _assembled(satellite: amm.Satellite, modes: int, axial: bool) -> amm.ModalMatrices:
    import amm

    return amm.modal_matrices(satellite, modes, axial=axial)


def modal_matrices(satellite: amm.Satellite, modes: int, axial: bool) -> amm.ModalMatrices:
    """``amm.modal_matrices(satellite, modes, axial=axial)``, assembled once per process.

    Parameters
    ----------
    satellite : amm.Satellite
        The structure (frozen; equal satellites share an entry).
    modes : int
        Assumed modes per field.
    axial : bool
        Also assemble the axial matrices (the full model).

    Returns
    -------
    amm.ModalMatrices
        Read-only; the same object for the same inputs while the entry is kept.
    """
    try:
        hash(satellite)
    except TypeError:  # a structure holding arrays: assemble each time
        return _assembled.__wrapped__(satellite, modes, axial)
    return _assembled(satellite, int(modes), bool(axial))


def forget_assemblies() -> None:
    """Drop every kept assembly: the next selection pays its assemblies again, as a single
    command in a fresh process does (the validation times selections this way)."""
    _assembled.cache_clear()
