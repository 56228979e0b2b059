"""The shifted coordinates the exponential integrator flies the free-hub full model in.

In the full model the hub and the axial field are coupled in the mass matrix through the
bending deflection: the hub row holds −Rq2 in the axial columns. The stiff axial force K1q1
(ω_a ≈ 800 rad/s on the paper's beam) therefore reaches the hub's acceleration, and through
the hub–bending coupling V2 the bending, with the factor Rq2. The exponential integrator
solves the axial oscillators exactly but evaluates the rest at stage states whose axial
positions carry errors of order g''/ω_a² (g the axial load); multiplied by K1 ~ ω_a², those
are O(1) in the hub's acceleration, whatever the step resolves. On the τ0 = 300 N·m slew this
made the full model's tip error 15–25× that of the simplified model at the same fixed step,
independent of the number of modes (measured with n = 1 and n = 5).

The change of variables

    θ = φ + c/Js,   q2 = q̃2 − c2 c/Js,   c = q1ᵀ R q̃2,

with c2 = M2⁻¹V2 and Js = J − V2ᵀM2⁻¹V2 (the hub's inertia with the bending attached), moves
that coupling off to second order: it is the shift ``M_SS⁻¹ M_S1`` of the slow coordinates
(θ, q2) along the first-order coupling column of q1, so the axial coordinates' mass coupling
to (φ, q̃2) starts at products such as (Rq2)(Rq2)ᵀ/Js. It is exact (invertible, no model
change): the integrator's load is the model's, written in these coordinates
(:mod:`amm.full_load`). The rest problem is unchanged (c = 0 at rest), so is the split.
The tip, the hub angle and rate are mapped back here for the samples
(docs/theory/exponential-integrator.md, "The shifted hub").
"""

from __future__ import annotations

import numpy as np

from ._codes import I_FREE, I_N, I_VARIANT, R_SCHUR0, VARIANT_FULL

__all__ = ["is_shifted", "to_model", "from_model"]


def is_shifted(system: tuple) -> bool:
    """Whether the exponential integrator flies ``system`` (:func:`amm.systems.compiled_system`)
    in shifted coordinates: the full model with a free hub."""
    ints = system[0]
    return bool(ints[I_FREE] != 0 and ints[I_VARIANT] == VARIANT_FULL)


def _parts(states: np.ndarray, system: tuple):
    ints, reals, ops, vecs = system
    n = int(ints[I_N])
    y = np.array(states, dtype=float, ndmin=2)
    q1, u1 = y[:, 2:2 + n], y[:, 2 + n:2 + 2 * n]
    q2, u2 = y[:, 2 + 2 * n:2 + 3 * n], y[:, 2 + 3 * n:2 + 4 * n]
    return y, n, q1, u1, q2, u2, ops[7], vecs[0], float(reals[R_SCHUR0])


def to_model(states: np.ndarray, system: tuple) -> np.ndarray:
    """States in the model's coordinates (θ, θ̇, q1, u1, q2, u2) from shifted ones.

    Parameters
    ----------
    states : ndarray, shape (k, size) or (size,)
        (φ, φ̇, q1, u1, q̃2, ũ2) per row: rad, rad/s, then generalized coordinates.
    system : tuple
        The run's :func:`amm.systems.compiled_system` (full variant, free hub).

    Returns
    -------
    ndarray
        Same shape as ``states``.
    """
    y, n, q1, u1, q2s, u2s, r, c2, js = _parts(states, system)
    c = np.einsum("ki,ij,kj->k", q1, r, q2s) / js
    rate = (np.einsum("ki,ij,kj->k", u1, r, q2s) + np.einsum("ki,ij,kj->k", q1, r, u2s)) / js
    out = y.copy()
    out[:, 0] += c
    out[:, 1] += rate
    out[:, 2 + 2 * n:2 + 3 * n] -= np.outer(c, c2)
    out[:, 2 + 3 * n:2 + 4 * n] -= np.outer(rate, c2)
    return out.reshape(np.shape(states))


def from_model(states: np.ndarray, system: tuple) -> np.ndarray:
    """Shifted states from the model's (the inverse of :func:`to_model`).

    With q̃2 = q2 + c2 c/Js, c = q1ᵀRq̃2 solves to c = q1ᵀRq2 / (1 − q1ᵀRc2/Js), and ċ
    likewise.
    """
    y, n, q1, u1, q2, u2, r, c2, js = _parts(states, system)
    scale = 1.0 - (q1 @ (r @ c2)) / js
    c = np.einsum("ki,ij,kj->k", q1, r, q2) / js / scale
    q2s = q2 + np.outer(c, c2)
    rate = (np.einsum("ki,ij,kj->k", u1, r, q2s) + np.einsum("ki,ij,kj->k", q1, r, u2)) / js
    rate /= scale
    out = y.copy()
    out[:, 0] -= c
    out[:, 1] -= rate
    out[:, 2 + 2 * n:2 + 3 * n] = q2s
    out[:, 2 + 3 * n:2 + 4 * n] += np.outer(rate, c2)
    return out.reshape(np.shape(states))
