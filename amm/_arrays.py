"""Small array helpers (private)."""

from __future__ import annotations

import numpy as np


def symmetric(matrix: np.ndarray) -> np.ndarray:
    """The symmetric part ``(A + Aᵀ)/2`` (removes round-off asymmetry of assembled matrices)."""
    return 0.5 * (matrix + matrix.T)


def frozen(array: np.ndarray, dtype: type = float) -> np.ndarray:
    """A read-only copy of ``array``."""
    array = np.array(array, dtype=dtype)
    array.setflags(write=False)
    return array
