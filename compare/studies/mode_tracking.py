"""Mode tracking by MAC, per-rev crossings and unstable ranges of a Campbell sweep.

The algorithms behind :mod:`compare.studies.campbell` (see its docstring and
``docs/guide/campbell.md``), independent of the route that produced the modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = ["PerRevCrossing", "mac_matrix", "track_by_mac", "per_rev_crossings",
           "unstable_ranges", "RPM"]

RPM = 2.0 * math.pi / 60.0
"""rad/s per rpm."""


@dataclass(frozen=True)
class PerRevCrossing:
    """Where a tracked mode meets the kP excitation line.

    ``omega_rad_s`` is root-found on the sweep's model where it can be (see
    :func:`per_rev_crossings`), ``error_estimate_rad_s`` then the root-finder's bound; else
    the root of a quadratic in Ω² through three neighbouring grid speeds (the linear root
    with only two), bounded by the grid interval that brackets it. Neither includes the
    model's own error: a relative error ε of the mode's frequency moves the crossing by
    ε × ``speed_per_relative_error_rad_s`` (``2(kΩ)² / |d(ω² − k²Ω²)/dΩ|``, None when the
    crossing was not root-found).
    """

    order: int
    mode: int
    omega_rad_s: float
    frequency_hz: float
    error_estimate_rad_s: float | None = None
    speed_per_relative_error_rad_s: float | None = None

    @property
    def speed_rpm(self) -> float:
        """The crossing speed in rpm."""
        return self.omega_rad_s / RPM


def mac_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC between the columns of ``a`` and ``b`` (mass-orthonormal coordinates)."""
    cross = np.abs(a.conj().T @ b) ** 2
    na = np.real(np.einsum("ij,ij->j", a.conj(), a))
    nb = np.real(np.einsum("ij,ij->j", b.conj(), b))
    return cross / np.outer(na, nb)


def track_by_mac(values: np.ndarray, vectors: np.ndarray, count: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Follow ``count`` modes through the sweep by MAC between neighbouring speeds.

    Parameters
    ----------
    values : ndarray
        ω² sorted per speed, shape (P, K) with K >= count.
    vectors : ndarray
        Mode vectors in mass-orthonormal coordinates, shape (P, r, K).
    count : int
        Modes to track: the lowest ``count`` at the first speed.

    Returns
    -------
    tracked : ndarray
        ω² per identity, shape (P, count).
    mac : ndarray
        MAC of each identity between neighbouring speeds, shape (P − 1, count).
    """
    points = values.shape[0]
    index = np.arange(count)
    tracked = np.empty((points, count))
    mac = np.empty((points - 1, count))
    tracked[0] = values[0, index]
    for i in range(1, points):
        score = mac_matrix(vectors[i - 1][:, index], vectors[i])
        rows, cols = linear_sum_assignment(-score)
        new = np.empty(count, dtype=int)
        new[rows] = cols
        mac[i - 1] = score[rows, cols]
        index = new
        tracked[i] = values[i, index]
    return tracked, mac


def _quadratic_root(u: np.ndarray, g: np.ndarray, low: float, high: float,
                    guess: float) -> float | None:
    """Root in [low, high] of the parabola through (u, g), the one nearest ``guess``."""
    coefficients = np.polyfit(u - guess, g, 2)
    roots = np.roots(coefficients)
    roots = roots[np.isreal(roots)].real + guess
    span = high - low
    roots = roots[(roots >= low - 1e-12 * span) & (roots <= high + 1e-12 * span)]
    if roots.size == 0:
        return None
    # the window lets in a root 1e-12 span outside: at low = 0 it is a negative Ω²
    return float(np.clip(roots[np.argmin(np.abs(roots - guess))], low, high))


_ROOT_XTOL = 1e-10
"""Bracket (relative to the highest speed of the sweep) a root-found crossing is solved to."""

_EIGEN_ROUNDOFF = 1e-12
"""Relative round-off of one ω² of the routes' eigen-solvers (docs/guide/accuracy.md)."""


def _root_found(solve, sorted_values: np.ndarray, tracked_column: np.ndarray, order: int,
                speeds: np.ndarray, i: int) -> tuple[float, float, float | None] | None:
    """The crossing of one tracked mode with kP between speeds i and i + 1, root-found on
    the model itself, and its error; None when the mode is not one sorted branch there.

    The tracked mode must be the same sorted branch at both ends of the interval (j-th
    lowest): that branch's ω²(Ω) is continuous, and ω²_j − k²Ω² changes sign on the
    interval (the grid's own values), so a bracketing root-finder converges to its root.
    """
    from scipy.optimize import brentq

    branch = [int(np.argmin(np.abs(sorted_values[k] - tracked_column[k]))) for k in (i, i + 1)]
    if branch[0] != branch[1]:
        return None
    j = branch[0]
    low, high = float(speeds[i]), float(speeds[i + 1])

    def gap(w: float) -> float:
        return float(solve(w)[j]) - (order * w) ** 2

    g_low, g_high = gap(low), gap(high)
    if g_low * g_high > 0.0:
        return None
    xtol = _ROOT_XTOL * max(abs(float(speeds.max())), 1.0)
    root = (low if g_low == 0.0 else high if g_high == 0.0
            else float(brentq(gap, low, high, xtol=xtol)))
    # the slope of the gap at the root (central difference inside the bracket) turns an
    # error of ω² into one of the crossing speed
    step = 1e-4 * (high - low)
    a, b = max(low, root - step), min(high, root + step)
    slope = abs(gap(b) - gap(a)) / (b - a)
    if slope == 0.0:
        return root, 2.0 * xtol, None
    noise = _EIGEN_ROUNDOFF * (order * root) ** 2 / slope
    return root, 2.0 * xtol + noise, 2.0 * (order * root) ** 2 / slope


def _root_of_lowest(solve, a: float, b: float, fallback: float, top: float) -> float:
    """Where the model's lowest ω² crosses zero between speeds a and b (either order)."""
    from scipy.optimize import brentq

    low, high = min(a, b), max(a, b)

    def lowest(w: float) -> float:
        return float(np.min(solve(w)))

    f_low, f_high = lowest(low), lowest(high)
    if f_low == 0.0:
        return low
    if f_high == 0.0:
        return high
    if f_low * f_high > 0.0:
        return fallback
    return float(brentq(lowest, low, high, xtol=_ROOT_XTOL * max(top, 1.0)))


def per_rev_crossings(omegas: np.ndarray, tracked: np.ndarray, orders: tuple[int, ...],
                      solve=None, sorted_values: np.ndarray | None = None
                      ) -> tuple[PerRevCrossing, ...]:
    """Where each tracked mode meets each kP line ``ω = kΩ``.

    Parameters
    ----------
    omegas : ndarray
        The sweep's speeds (rad/s), shape (P,).
    tracked : ndarray
        ω² per tracked mode, shape (P, count).
    orders : tuple of int
        The per-rev orders k.
    solve : callable, optional
        ``solve(Ω)`` → the sorted ω² (rad²/s²) of the sweep's own model at one speed, at
        least as many as ``sorted_values`` has columns. Given, each crossing is root-found on
        the model (error: the root-finder's bracket and the eigen-solver's round-off);
        without it (or where the tracked mode changes sorted branch in the interval),
        interpolated by a parabola in Ω² through three grid speeds and bounded by the grid
        interval: the parabola's distance to the linear root, once the estimate, read
        0.07–0.44 of the true error on five- and six-point sweeps (paper's beam 0–20 rad/s, a
        tip mass of twice the beam's at γ 0–50).
    sorted_values : ndarray, optional
        The sweep's sorted ω², shape (P, K), with ``solve``: which sorted branch a tracked
        mode is at each speed.

    Returns
    -------
    tuple of PerRevCrossing
        Sorted by order, then speed.
    """
    found = []
    order_index = np.argsort(omegas)
    speeds = omegas[order_index]
    values = tracked[order_index]
    ranked = None if sorted_values is None else np.asarray(sorted_values)[order_index]
    square = speeds**2
    points = len(speeds)
    for order in orders:
        for mode in range(values.shape[1]):
            # ω² − (kΩ)² is close to linear in Ω² (exactly, for a single Rayleigh mode)
            gap = values[:, mode] - (order**2) * square
            for i in range(points - 1):
                g0, g1 = gap[i], gap[i + 1]
                if g0 == g1:  # (a divergent end is fine: ω² = k²Ω² > 0 at the crossing)
                    continue
                if not (g0 == 0.0 or g0 * g1 < 0.0):
                    continue
                t = g0 / (g0 - g1)
                linear = square[i] + t * (square[i + 1] - square[i])
                w_linear = math.sqrt(linear)
                w, error, per_relative = w_linear, None, None
                if points >= 3:
                    first = min(max(i - 1, 0), points - 3)
                    stencil = slice(first, first + 3)
                    if abs(gap[first] - gap[i]) > 0 and i - 1 >= 0 and i + 2 < points:
                        # both stencils exist: take the one centred on the nearer neighbour
                        first = i - 1 if t < 0.5 else i
                        stencil = slice(first, first + 3)
                    root = _quadratic_root(square[stencil], gap[stencil], square[i],
                                           square[i + 1], linear)
                    if root is not None:
                        w = math.sqrt(root)
                        error = abs(w - w_linear)
                refined = (None if solve is None or ranked is None else
                           _root_found(solve, ranked, values[:, mode], order, speeds, i))
                if refined is not None:
                    w, error, per_relative = refined
                else:
                    # the grid brackets the root: the only bound that holds (the distance
                    # between the parabola's and the line's roots read 0.07 of the error)
                    error = max(w - speeds[i], speeds[i + 1] - w, 0.0)
                found.append(PerRevCrossing(order, mode + 1, w, order * w / (2 * math.pi),
                                            error, per_relative))
    return tuple(sorted(found, key=lambda c: (c.order, c.omega_rad_s)))


def unstable_ranges(omegas: np.ndarray, tracked: np.ndarray, solve=None
                    ) -> tuple[tuple[float, float], ...]:
    """Speed ranges where a tracked mode has ω² < 0 (divergence), from the grid.

    Parameters
    ----------
    omegas, tracked
        As in :func:`per_rev_crossings`.
    solve : callable, optional
        As in :func:`per_rev_crossings`: each end inside the sweep is then root-found on the
        model's lowest ω² (Brent's method). Interpolated linearly in Ω² instead, the ends are
        exact for TLAM (ω0² − Ω²) only: the full model's axial divergence of a beam of
        slenderness 20 (at γ = 31.4) was printed at 32.9 from a 20 rad/s grid.
    """
    lowest = np.min(tracked, axis=1)
    bad = lowest < 0
    ranges = []
    i = 0
    while i < len(omegas):
        if not bad[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(omegas) and bad[j + 1]:
            j += 1

        def edge(a: int, b: int) -> float:
            # ω² is close to linear in Ω² (exactly so for TLAM: ω² = ω0² − Ω²)
            t = lowest[a] / (lowest[a] - lowest[b])
            linear = float(math.sqrt(omegas[a] ** 2 + t * (omegas[b] ** 2 - omegas[a] ** 2)))
            if solve is None:
                return linear
            return _root_of_lowest(solve, float(omegas[a]), float(omegas[b]), linear,
                                   float(np.max(np.abs(omegas))))

        start = edge(i - 1, i) if i > 0 else float(omegas[i])
        end = edge(j, j + 1) if j + 1 < len(omegas) else float(omegas[j])
        ranges.append((min(start, end), max(start, end)))
        i = j + 1
    return tuple(ranges)
