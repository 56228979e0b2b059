"""Input checks shared by the public entry points (messages name the argument)."""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable

import numpy as np


def check_modes(modes: object, name: str = "modes") -> int:
    """Return ``modes`` as an int, or raise ValueError unless it is an integer >= 1."""
    if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) or modes < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {modes!r}")
    return int(modes)


def check_finite(value: object, name: str) -> float:
    """Return ``value`` as a float, or raise ValueError unless it is a finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    return float(value)


def check_choice(value: object, name: str, allowed: Iterable[str]) -> str:
    """Return ``value``, or raise ValueError unless it is one of ``allowed``."""
    allowed = tuple(allowed)
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def check_flag(value: object, name: str) -> bool:
    """Return ``value``, or raise ValueError unless it is a bool."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)
