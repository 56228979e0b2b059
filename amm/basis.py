"""Admissible functions: clamped-free beam and rod modes with their derivatives.

Transverse field ``w2``: the eigenfunctions of the uniform clamped-free (cantilever)
Euler–Bernoulli beam, in the textbook normalisation (docs/theory/model.md §2)

    φ_k(ξ) = cosh β_k ξ − cos β_k ξ − σ_k (sinh β_k ξ − sin β_k ξ),   ξ = x / L,

with ``β_k`` the k-th root of ``cos β cosh β = −1`` and ``σ_k = (cosh β + cos β)/(sinh β +
sin β)``, so that ``∫_0^L φ_k φ_j dx = L δ_kj`` and ``|φ_k(L)| = 2``. As written this form
subtracts numbers of size ``e^{β}`` (≈ 1e16 at k = 12) and loses every digit; here the
growing exponentials are rewritten so that only ``e^{−β ξ}``, ``e^{−β(1−ξ)}`` and
``e^{−β(1+ξ)}`` appear:

    cosh βξ − σ sinh βξ = e^{−βξ} + (1 − σ) sinh βξ,
    (1 − σ) sinh βξ = c (e^{−β(1−ξ)} − e^{−β(1+ξ)}) / d,
    c = sin β − cos β − e^{−β},   d = 1 − e^{−2β} + 2 e^{−β} sin β,
    σ = (1 + e^{−2β} + 2 e^{−β} cos β) / d.

Every term is bounded by a small constant, so values and derivatives keep full relative
accuracy for any k (checked to k = 60 by the tests). The roots are found from the bounded
form ``cos β + 1 / cosh β = 0`` by Newton's method started at the asymptote ``(2k − 1)π/2``.

Axial field ``w1``: clamped-free rod modes ``√2 sin((2k − 1)π x / 2L)``, normalised the
same way (``∫_0^L φ² dx = L``).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ._checks import check_modes

__all__ = ["cantilever_modes", "cantilever_roots", "rod_modes", "rod_wavenumbers"]

_MAX_DERIVATIVE = 2


def cantilever_roots(count: int) -> np.ndarray:
    """First ``count`` roots ``β_k`` of ``cos β cosh β = −1`` (dimensionless, ``β_k = κ_k L``).

    Solved in the overflow-free form ``f(β) = cos β + sech β = 0`` by Newton's method from
    the asymptote ``(2k − 1)π/2``; for ``k >= 12`` the asymptote and the root agree to machine
    precision (``sech β < 1e-16``).

    Parameters
    ----------
    count : int
        Number of roots, >= 1.

    Returns
    -------
    numpy.ndarray
        Shape ``(count,)``, increasing.

    Examples
    --------
    >>> cantilever_roots(3).round(4).tolist()
    [1.8751, 4.6941, 7.8548]
    """
    return _roots(check_modes(count)).copy()


@functools.lru_cache(maxsize=64)
def _roots(count: int) -> np.ndarray:
    """The Newton solve of :func:`cantilever_roots`, kept per count: every shape evaluation of
    an assembly asks for the same roots (read-only; callers get a copy)."""
    roots = np.empty(count)
    eps = float(np.finfo(float).eps)  # looked up once: ~15 ms per assembly inside the loop
    for index in range(count):
        beta = (2 * index + 1) * math.pi / 2
        for _ in range(50):
            # sech β = 2e^{−β}/(1 + e^{−2β}): 1/cosh β overflows past β ≈ 710 (n ≈ 226)
            sech = 2.0 * math.exp(-beta) / (1.0 + math.exp(-2.0 * beta))
            step = (math.cos(beta) + sech) / (-math.sin(beta) - sech * math.tanh(beta))
            beta -= step
            if abs(step) <= 4 * eps * beta:
                break
        else:  # pragma: no cover - Newton converges quadratically from the asymptote
            raise RuntimeError(f"Newton iteration for root {index + 1} did not converge")
        roots[index] = beta
    roots.flags.writeable = False
    return roots


def cantilever_modes(
    x_m: np.ndarray, length: float, count: int, derivative: int = 0
) -> np.ndarray:
    """Cantilever eigenfunctions ``φ_k`` or their x-derivatives at points ``x_m``.

    Parameters
    ----------
    x_m : array_like
        Distances from the clamped root (m), in ``[0, length]``.
    length : float
        Beam length ``L`` (m).
    count : int
        Number of modes n, >= 1.
    derivative : {0, 1, 2}, optional
        Order of the derivative with respect to ``x`` (units 1, 1/m, 1/m²).

    Returns
    -------
    numpy.ndarray
        Shape ``x_m.shape + (count,)``; column k is mode k + 1.

    Examples
    --------
    >>> tip = cantilever_modes([10.0], 10.0, 3)[0]
    >>> tip.round(12).tolist()
    [2.0, -2.0, 2.0]
    """
    count = check_modes(count)
    derivative = _check_derivative(derivative)
    xi = np.asarray(x_m, dtype=float)[..., np.newaxis] / length
    beta = cantilever_roots(count)
    decay_root = np.exp(-beta * xi)  # e^{−βξ}
    decay_tip = np.exp(-beta * (1.0 - xi))  # e^{−β(1−ξ)}
    decay_far = np.exp(-beta * (1.0 + xi))  # e^{−β(1+ξ)}
    e_beta = np.exp(-beta)
    denominator = 1.0 - e_beta**2 + 2.0 * e_beta * np.sin(beta)
    sigma = (1.0 + e_beta**2 + 2.0 * e_beta * np.cos(beta)) / denominator
    c = (np.sin(beta) - np.cos(beta) - e_beta) / denominator
    bx = beta * xi
    if derivative == 0:
        values = decay_root - np.cos(bx) + sigma * np.sin(bx) + c * (decay_tip - decay_far)
    elif derivative == 1:
        values = -decay_root + np.sin(bx) + sigma * np.cos(bx) + c * (decay_tip + decay_far)
    else:
        values = decay_root + np.cos(bx) - sigma * np.sin(bx) + c * (decay_tip - decay_far)
    return values * (beta / length) ** derivative


def rod_wavenumbers(count: int) -> np.ndarray:
    """Dimensionless wavenumbers ``(2k − 1)π/2`` of the clamped-free rod, k = 1 … count.

    Parameters
    ----------
    count : int
        Number of modes, >= 1.

    Returns
    -------
    numpy.ndarray
        Shape ``(count,)``.
    """
    count = check_modes(count)
    return (2.0 * np.arange(1, count + 1) - 1.0) * math.pi / 2.0


def rod_modes(x_m: np.ndarray, length: float, count: int, derivative: int = 0) -> np.ndarray:
    """Clamped-free rod modes ``√2 sin(γ_k x / L)``, ``γ_k = (2k − 1)π/2``, or derivatives.

    Parameters
    ----------
    x_m : array_like
        Distances from the clamped root (m), in ``[0, length]``.
    length : float
        Rod length ``L`` (m).
    count : int
        Number of modes n, >= 1.
    derivative : {0, 1, 2}, optional
        Order of the derivative with respect to ``x`` (units 1, 1/m, 1/m²).

    Returns
    -------
    numpy.ndarray
        Shape ``x_m.shape + (count,)``.
    """
    count = check_modes(count)
    derivative = _check_derivative(derivative)
    gamma = rod_wavenumbers(count)
    phase = gamma * np.asarray(x_m, dtype=float)[..., np.newaxis] / length
    scale = math.sqrt(2.0) * (gamma / length) ** derivative
    if derivative == 0:
        return scale * np.sin(phase)
    if derivative == 1:
        return scale * np.cos(phase)
    return -scale * np.sin(phase)


def _check_derivative(derivative: int) -> int:
    if derivative not in range(_MAX_DERIVATIVE + 1) or isinstance(derivative, bool):
        raise ValueError(f"derivative must be 0, 1 or 2, got {derivative!r}")
    return int(derivative)
