"""The mesh an FE answer is checked against, and how the gap becomes its error estimate.

Cubic Hermite eigenvalues (and the critical speed) converge as h⁴. An answer on NE elements is
checked against ⌊NE/2⌋ elements, r = NE/⌊NE/2⌋ ≥ 2, its error ≈ gap / (r⁴ − 1). A mesh too
coarse to halve — one element, or a half mesh holding fewer than the modes asked for (a
bending field has two per element) — is checked against 2·NE instead, its error then
≈ gap · 16/15. Comparing a mesh with itself would report round-off as the error
(docs/guide/accuracy.md).
"""

from __future__ import annotations

__all__ = ["richardson_mesh", "coarse_then_fine"]


def richardson_mesh(elements: int, modes: int = 1) -> tuple[int, float]:
    """The check mesh for an answer of ``modes`` modes on ``elements`` elements, and the
    divisor that turns the relative gap between the two into the answer's error estimate.

    Examples
    --------
    >>> richardson_mesh(104, 5)
    (52, 15.0)
    >>> richardson_mesh(1)
    (2, 0.9375)
    """
    half = elements // 2
    if half >= 1 and 2 * half >= modes:
        return half, (elements / half) ** 4 - 1.0
    return 2 * elements, 15.0 / 16.0


def coarse_then_fine(answer, check, elements: int, other: int):
    """``(coarser, finer)`` of an answer on ``elements`` and its check on ``other``
    elements: a relative gap is taken against the finer mesh, the nearer to the truth (the
    two differ in the normalization only, which matters on a coarse mesh: NE = 2 against 4,
    three modes, reads 0.24 normalized by NE = 4 and 0.17 by NE = 2, whose true error is 0.22).
    """
    return (check, answer) if other < elements else (answer, check)
