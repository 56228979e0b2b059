"""How many significant digits a printed number needs for the accuracy it claims.

A number rounded to d significant digits moves by at most 5·10⁻ᵈ of itself (a leading digit
1). The text outputs print every number with an estimated error and a tolerance; printed with
a fixed 6 digits, a frequency "met" at 1e-8 was 1.7e-6 off on the screen (the JSON carries
full precision). :func:`significant_digits` gives the digits that keep the rounding within a
twentieth of the tolerance.
"""

from __future__ import annotations

import math

__all__ = ["significant_digits", "ROUNDING_SHARE"]

ROUNDING_SHARE = 0.05
"""The fraction of the tolerance the printed rounding may use."""


def significant_digits(relative_tolerance: float | None, minimum: int = 6) -> int:
    """Digits d with 5·10⁻ᵈ <= :data:`ROUNDING_SHARE` × ``relative_tolerance``.

    Parameters
    ----------
    relative_tolerance : float or None
        Relative accuracy the printed number claims; None, zero or not finite: ``minimum``.
    minimum : int
        Fewest digits printed.

    Returns
    -------
    int
        Between ``minimum`` and 17 (all a double holds).

    Examples
    --------
    >>> significant_digits(1e-3), significant_digits(1e-6), significant_digits(1e-9)
    (6, 8, 11)
    """
    if relative_tolerance is None or not math.isfinite(relative_tolerance) \
            or relative_tolerance <= 0.0:
        return minimum
    needed = math.ceil(math.log10(5.0 / (ROUNDING_SHARE * relative_tolerance)) - 1e-9)
    return max(minimum, min(17, needed))
