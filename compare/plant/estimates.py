"""How accurate a plant's poles are: gaps to richer models, made into error estimates.

Shared by the assumed-mode plant (nested bases, the gaps' tail summed) and the FE plants
(Richardson on meshes, plus round-off); see docs/guide/linearize.md.
"""

from __future__ import annotations

import math

import numpy as np

from compare.selection.records import ROUNDOFF_FLOOR

__all__ = ["FE_ROUNDOFF_FACTOR", "TAIL_RATIO_CAP", "relative_errors", "tail_errors", "worst",
           "gain_tail_errors", "gain_note"]


FE_ROUNDOFF_FACTOR = 4.0
"""Round-off of the FE plant's poles, relative √ω², as a multiple of ε·NE²: the energies are
evaluated in factored form (error ~ε·NE²), the vectors come from a dense solve. Measured against
the assumed-mode plant on 60 modes at 1 rad/s: 3.3e-12 at NE = 200, 7.8e-11 at NE = 400
(ε·NE² = 8.9e-12 and 3.6e-11)."""


def _matched(values: np.ndarray, reference: np.ndarray, nearest: bool) -> np.ndarray:
    """The reference's entry for each value: the same rank, or the closest √|ω²|."""
    if not nearest:
        return reference[:values.size]
    roots = np.sqrt(np.abs(reference))
    return reference[[int(np.argmin(np.abs(roots - math.sqrt(abs(v))))) for v in values]]


def relative_errors(values, reference, divisor: float = 1.0,
                    nearest: bool = False) -> tuple[float, ...]:
    """|√|a| − √|b|| / √|b| mode by mode, divided by ``divisor``: a plant's error estimate
    against a richer one.

    Ranks are matched (mode k against the reference's mode k), which is right for nested
    bases of one field. With ``nearest`` each mode is matched to the reference's closest
    √|ω²| instead: the full model interleaves bending and axial modes, and a richer basis
    adds bending modes below the axial ones, so rank k is a different mode there.
    """
    values = np.asarray(values, float)
    reference = _matched(values, np.asarray(reference, float), nearest)
    a, b = np.sqrt(np.abs(values)), np.sqrt(np.abs(reference))
    flipped = np.sign(values) != np.sign(reference)
    gap = np.abs(a - b) / np.maximum(b, np.finfo(float).tiny) / divisor
    # no estimate below the eigen-solvers' round-off is claimed; a mode that changes between
    # stable and divergent is wrong in kind, not in digits
    return tuple(float(g) for g in np.where(flipped, np.inf, np.maximum(gap, ROUNDOFF_FLOOR)))


TAIL_RATIO_CAP = 0.9
"""Largest ratio of successive gaps the geometric tail is summed with (estimate ≤ 10× the
first gap); a larger one means the gaps do not shrink and the accuracy line says so."""


def tail_errors(values, richer, richest, nearest: bool = False
                ) -> tuple[tuple[float, ...], bool]:
    """Each mode's relative error from three nested bases n < n' < n'': the gaps
    d1 = |λ_n − λ_n'| and d2 = |λ_n' − λ_n''| summed as a geometric tail, d1 / (1 − d2/d1).

    The gap d1 alone leaves out the richer basis' own error: where the modes converge slowly
    (coarse bases at high spin) it read 0.53 of the true error. Returns the estimates and
    whether every resolved mode's gaps shrank (ratio ≤ :data:`TAIL_RATIO_CAP`).
    """
    values = np.asarray(values, float)
    richer = np.asarray(richer, float)
    first = np.array(relative_errors(values, richer, nearest=nearest))
    partner = _matched(values, richer, nearest)
    second = np.array(relative_errors(partner, richest, nearest=nearest))
    resolved = first > ROUNDOFF_FLOOR
    ratio = np.where(resolved, second / np.where(resolved, first, 1.0), 0.0)
    shrinking = bool(np.all(ratio[resolved & np.isfinite(first)] <= TAIL_RATIO_CAP))
    estimate = first / (1.0 - np.minimum(ratio, TAIL_RATIO_CAP))
    # a mode whose stability the richest basis contradicts is not resolved either
    estimate = np.where(np.isinf(second) & resolved, np.inf, estimate)
    estimate = np.where(np.isinf(first), np.inf, np.maximum(estimate, ROUNDOFF_FLOOR))
    return tuple(float(e) for e in estimate), shrinking


def worst(errors: tuple[float, ...]) -> str:
    """The accuracy line's phrase for the worst of a plant's pole estimates."""
    k = int(np.argmax(errors))
    if math.isinf(errors[k]):
        return (f"mode {k + 1} is stable on one model and divergent on the other: its "
                "stability is not resolved")
    return f"worst estimated relative error of √|ω²| {errors[k]:.1e} (mode {k + 1})"


def gain_tail_errors(names: tuple[str, ...], gains, richer, richest
                     ) -> dict[str, float | None]:
    """Each output's relative DC-gain error from three nested bases, the gaps summed as a
    geometric tail as :func:`tail_errors` sums the poles' (exact for a power law in n with n
    doubled); None for an output with no elastic static response (zero on every basis to
    round-off: the hub rate), inf where a basis has no static gain (a critical speed).

    Parameters
    ----------
    names : tuple of str
        Output names, in the order of the gains.
    gains, richer, richest : ndarray or None
        The DC gains (output unit per N·m) on n, n′ and n″ modes; None at a critical speed.
    """
    if gains is None or richer is None or richest is None:
        return dict.fromkeys(names, math.inf)
    out: dict[str, float | None] = {}
    for k, name in enumerate(names):
        a, b, c = float(gains[k]), float(richer[k]), float(richest[k])
        scale = max(abs(a), abs(b), abs(c))
        # no elastic static part: what is left is round-off of the solves (1e-19 against
        # gains of 1e-4 on the paper's hub rate)
        if scale == 0.0 or scale <= 1e-12 * _largest(gains, richer, richest):
            out[name] = None
            continue
        first = abs(a - b) / max(abs(b), np.finfo(float).tiny)
        second = abs(b - c) / max(abs(c), np.finfo(float).tiny)
        ratio = min(second / first, TAIL_RATIO_CAP) if first > ROUNDOFF_FLOOR else 0.0
        out[name] = float(max(first / (1.0 - ratio), ROUNDOFF_FLOOR))
    return out


def _largest(*gains) -> float:
    return float(max(np.max(np.abs(g)) for g in gains))


def gain_note(errors: dict[str, float | None] | None) -> str:
    """The accuracy line's phrase for the DC gains' estimates ('' when there are none)."""
    if not errors:
        return ""
    known = {k: v for k, v in errors.items() if v is not None}
    zero = [k for k, v in errors.items() if v is None]
    text = ""
    if known:
        name = max(known, key=known.get)
        text = (f"; DC gains: worst estimated relative error "
                f"{known[name]:.1e} ({name})" if math.isfinite(known[name]) else
                f"; the DC gain of {name} is not resolved (a basis has no static gain)")
    if zero:
        text += f"; no elastic static response in {', '.join(zero)}"
    return text
