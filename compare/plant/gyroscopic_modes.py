"""Modal truncation of a gyroscopic free-hub system in its right and left eigenvectors.

With ``X = (z, ż)`` the system ``M z̈ + G ż + K z = b τ`` is the pencil
``E Ẋ = Â X + B̂ τ``, ``E = diag(I, M)``, ``Â = [[0, I], [−K, −G]]``, ``B̂ = (0, b)``. Truncating
it in the ``(K, M)`` modes (as :mod:`compare.plant.second_order` does for the simplified
model) drops the Coriolis coupling of the kept modes to the dropped ones; here the exact
modes of the gyroscopic system are kept instead (docs/guide/linearize.md):

- **rigid body.** θ is cyclic, so 0 is a double eigenvalue with a Jordan chain:
  ``Â x1 = 0``, ``Â x2 = E x1`` (``x1 = (e_θ, 0)``, ``x2 = (z2, e_θ)``, ``K z2 = −G e_θ``: spinning
  up stretches the beams) and the left chain ``l2ᵀÂ = 0`` (``l2ᵀ E X`` is the angular momentum
  over ``J_eff = J* + gᵀ K⁻¹ g``), ``l1ᵀ Â = l2ᵀ E``, normalized ``lᵢᵀ E xⱼ = δᵢⱼ``. In
  ``p0 = √J_eff (α1 − κ α2)``, ``ṗ0 = √J_eff α2`` (``αᵢ = lᵢᵀ E X``, κ chosen so the torque
  enters the rate only) the rigid mode is ``p̈0 = τ / √J_eff``;
- **elastic modes.** Right vectors ``U = (z, λ z)`` with ``(λ² M + λ G + K) z = 0``; the left
  vector of λ is built from the right one of −λ (``Gᵀ = −G``): ``L = ((λM − G) w, w)``,
  ``(λ² M − λ G + K) w = 0``, normalized ``wᵀ (2λM + G) z = 1``. The amplitude ``ξ = Lᵀ E X``
  obeys ``ξ̇ = λ ξ + (wᵀ b) τ`` exactly, whatever the other modes do;
- **real block-diagonal realization.** A stable pair ``λ = ±iω`` with its phase chosen so
  that ``wᵀb`` is real becomes ``ξ = ṗ + iω p``, ``p̈ + ω² p = (wᵀb) τ``: one second-order
  modal coordinate, damped here as ``p̈ + 2ζω ṗ + ω² p``; a divergent pair ±σ becomes
  ``p̈ − σ² p`` (``p = (ξ₊ − ξ₋)/2σ``, ``ṗ = (ξ₊ + ξ₋)/2``); a flutter exponent its real
  rotation block, shifted by −ζ|λ|.

The eigenpairs come from ARPACK, shift-inverted near 0 on the θ-free pencil (sparse LU, the
zero eigenvalue simple there), and each exponent is polished with the Rayleigh functional
``zᴴ(λ²M + λG + K)z = 0`` (stationary at the eigenvectors of this self-adjoint problem) with
the stiffness as factored energies. The elastic DC gain of the unreduced system comes from
one bordered sparse solve, so what the truncation drops is measured, not estimated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from compare.plant.fe_full_route import FullSystem
from compare.plant.second_order import ModalStateSpace
from fem_beam.field_blocks import nearest_roots

__all__ = ["GyroscopicModes", "gyroscopic_modes", "modal_truncation", "unreduced_dc_gain",
           "unreduced_response"]

_DENSE_SIZE = 300
"""Below this first-order size (NE ≈ 37) a dense eigen-solve is cheaper than ARPACK."""

_REAL_TOLERANCE = 1e-8
"""|Re λ| (or |Im λ|) below this fraction of |λ| counts as zero: a stable (or real) exponent."""


@dataclass(frozen=True, eq=False)
class GyroscopicModes:
    """The lowest elastic modes of a free-hub gyroscopic system (module docstring).

    Attributes
    ----------
    exponents_1_s : ndarray
        One exponent λ per mode, complex: iω (stable), σ > 0 (divergence), σ + iω with
        Im > 0 (flutter; its mirror −σ + iω is another mode), ordered by ``Re(−λ²)``.
    eigenvalues_rad2_s2 : ndarray
        ``Re(−λ²)``: ω² for a stable mode, −σ² for a divergence.
    right, left : ndarray
        Configuration vectors ``z`` of λ and ``w`` of −λ per mode (N, modes), complex,
        normalized ``wᵀ(2λM + G)z = 1``.
    """

    exponents_1_s: np.ndarray
    eigenvalues_rad2_s2: np.ndarray
    right: np.ndarray
    left: np.ndarray


def _theta_free(system: FullSystem) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """``(Â_h, E_h)`` on ``(y, ż)``, θ left out: ``ẏ = P ż``, ``M z̈ = −Pᵀ K_yy y − G ż``."""
    n = system.size
    k_yy = system.stiffness[1:, 1:]
    select = sp.hstack([sp.csc_matrix((n - 1, 1)), sp.identity(n - 1, format="csc")])
    a = sp.bmat([[None, select], [-(select.T @ k_yy), -system.gyroscopic]], format="csc")
    e = sp.block_diag([sp.identity(n - 1), system.mass], format="csc")
    return a, e


def _shift(system: FullSystem) -> float:
    """A real shift near 0 that no exponent sits on: 0.3 √(EI/ρAL⁴), below the first elastic
    mode (3.5 times that clamped, more with the hub free and spinning). Not much closer to 0:
    the rigid exponent's 1/σ would dominate the operator, and ARPACK, whose residuals are
    relative to each Ritz value, then failed to converge now and then (1e-3 of it: ~1 run in
    5 at NE = 400, which then cost a dense solve)."""
    return 0.3 * math.sqrt(system.forms.ops.beam.frequency_scale_rad2_s2)


def _arpack(system: FullSystem, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Exponents nearest 0 and their configuration vectors (N, k), every sign."""
    a, e = _theta_free(system)
    size = a.shape[0]
    sigma = _shift(system)
    lu = spla.splu((a - sigma * e).tocsc())
    operator = spla.LinearOperator((size, size), matvec=lambda x: lu.solve(e @ x),
                                   dtype=float)
    wanted = 2 * count + 5
    nu = None
    if size > _DENSE_SIZE and wanted < size - 2:
        try:
            # a fixed start: the same plant on every run (the polish makes the exponents
            # exact to round-off whatever the Ritz vectors' last digits)
            start = np.random.default_rng(0).standard_normal(size)
            nu, vectors = spla.eigs(operator, k=wanted, which="LM", tol=1e-13, v0=start,
                                    ncv=min(size, max(2 * wanted + 1, 60)), maxiter=20 * size)
        except spla.ArpackNoConvergence:
            nu = None  # the dense solve below answers instead
    if nu is None:
        import scipy.linalg as la

        nu, vectors = la.eig(lu.solve(e.toarray()))
    lam = sigma + 1.0 / nu
    rates = vectors[system.size - 1:]  # ż = λ z
    keep = np.abs(lam) > 1e-9 * np.max(np.abs(lam))  # the rigid (zero) exponent
    return lam[keep], rates[:, keep] / lam[keep]


def _polish(system: FullSystem, lam: np.ndarray, z: np.ndarray) -> np.ndarray:
    mass = np.einsum("ik,ik->k", z.conj(), system.mass @ z)
    gyro = np.einsum("ik,ik->k", z.conj(), system.gyroscopic @ z)
    return nearest_roots(lam, mass, gyro, system.stiffness_energy(z))


def _classify(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    scale = np.maximum(np.abs(lam), 1e-300)
    imaginary = np.abs(lam.real) <= _REAL_TOLERANCE * scale
    real = np.abs(lam.imag) <= _REAL_TOLERANCE * scale
    return imaginary, real


def gyroscopic_modes(system: FullSystem, count: int) -> GyroscopicModes:
    """The ``count`` lowest elastic modes (by ``Re(−λ²)``) with right and left vectors.

    Parameters
    ----------
    system : FullSystem
        The linearized system.
    count : int
        Modes wanted, >= 1 (fewer come back only if the mesh has fewer).

    Returns
    -------
    GyroscopicModes
    """
    lam, z = _arpack(system, count)
    lam = _polish(system, lam, z)
    imaginary, real = _classify(lam)
    lam = np.where(imaginary, 1j * lam.imag, np.where(real, lam.real + 0j, lam))
    # one exponent per mode: Im λ > 0, or λ > 0 real; the partner −λ gives the left vector
    upper = np.flatnonzero((lam.imag > 0) & ~real | (real & (lam.real > 0)))
    order = upper[np.lexsort((np.abs(lam[upper]), (-(lam[upper] ** 2)).real))][:count]
    right, left, kept = [], [], []
    for j in order:
        if imaginary[j]:
            w = z[:, j].conj()  # −iω is the conjugate of iω
        else:
            k = int(np.argmin(np.abs(lam + lam[j])))
            if abs(lam[k] + lam[j]) > 1e-6 * abs(lam[j]):
                continue  # its partner −λ was not computed: this mode is not kept
            w = z[:, k].real if real[j] else z[:, k]
        zj = z[:, j].real if real[j] else z[:, j]
        norm = w @ ((2.0 * lam[j]) * (system.mass @ zj) + system.gyroscopic @ zj)
        # a real pair keeps real vectors (√norm may be imaginary); the others split it
        scale = norm if real[j] else np.sqrt(norm)
        right.append(zj / scale)
        left.append(w if real[j] else w / scale)
        kept.append(lam[j])
    exponents = np.array(kept)
    return GyroscopicModes(exponents_1_s=exponents,
                           eigenvalues_rad2_s2=(-(exponents**2)).real,
                           right=np.array(right).T, left=np.array(left).T)


def _rigid_chain(system: FullSystem) -> dict:
    """The Jordan chain of the rigid mode (module docstring), as full-state vectors."""
    n = system.size
    k_yy = system.stiffness[1:, 1:].tocsc()
    lu = spla.splu(k_yy)
    g_col = system.gyroscopic[:, [0]].toarray()[:, 0]  # G e_θ
    e_theta = np.zeros(n)
    e_theta[0] = 1.0
    z2 = np.concatenate([[0.0], lu.solve(-g_col[1:])])
    x1 = np.concatenate([e_theta, np.zeros(n)])
    x2 = np.concatenate([z2, e_theta])
    m_theta = system.mass @ e_theta
    j_eff = float(-g_col @ z2 + m_theta[0])
    l2 = np.concatenate([-g_col, e_theta]) / j_eff
    l1v = np.concatenate([[0.0], lu.solve(g_col[1:])]) / j_eff
    l1 = np.concatenate([-(system.gyroscopic @ l1v) + m_theta / j_eff, l1v])

    def energy(left, right):
        return float(left[:n] @ right[:n] + left[n:] @ (system.mass @ right[n:]))

    l1 = l1 - energy(l1, x2) * l2
    b_hat = np.concatenate([np.zeros(n), system.torque_vector])
    kappa = float(l1 @ b_hat) / float(l2 @ b_hat)
    return {"x1": x1, "x2": x2, "kappa": kappa, "l1": l1, "l2": l2, "inertia": j_eff}


def _blocks(lam: complex, beta: complex, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """2×2 block and input of one mode in the realization of the module docstring."""
    imaginary, real = _classify(np.array([lam]))
    omega = abs(lam)
    if imaginary[0]:
        return np.array([[0.0, 1.0], [-omega**2, -2.0 * zeta * omega]]), np.array([0.0, beta.real])
    if real[0]:
        raise AssertionError("real pairs are realized by _real_pair")
    sigma, w = lam.real, lam.imag
    block = np.array([[sigma, -w], [w, sigma]]) - zeta * omega * np.eye(2)
    return block, np.array([beta.real, beta.imag])


def modal_truncation(system: FullSystem, modes: GyroscopicModes,
                     damping: np.ndarray) -> ModalStateSpace:
    """The rigid mode and the given elastic modes as a real block-diagonal state space.

    The state is ``(p0, p1 … pm, ṗ0, ṗ1 … ṗm)`` as in :func:`compare.plant.second_order.
    modal_state_space` (so :class:`compare.plant.plant.Plant` reads it alike); each elastic
    mode's block sits on ``(p_k, ṗ_k)``.

    Parameters
    ----------
    system : FullSystem
        The linearized system.
    modes : GyroscopicModes
        The elastic modes kept.
    damping : ndarray
        ζ per kept mode, in [0, 1).

    Returns
    -------
    ModalStateSpace
        ``modal_gyroscopic`` is zero: the Coriolis coupling is inside the complex modes.
    """
    m = modes.exponents_1_s.size
    order = m + 1
    outputs = np.hstack([system.output_displacement, system.output_velocity])
    a = np.zeros((2 * order, 2 * order))
    b = np.zeros((2 * order, 1))
    c = np.zeros((outputs.shape[0], 2 * order))
    chain = _rigid_chain(system)
    root = math.sqrt(chain["inertia"])
    a[0, order] = 1.0
    b[order, 0] = 1.0 / root
    c[:, 0] = outputs @ chain["x1"] / root
    c[:, order] = outputs @ (chain["x2"] + chain["kappa"] * chain["x1"]) / root
    for k in range(m):
        lam = modes.exponents_1_s[k]
        z, w = modes.right[:, k], modes.left[:, k]
        beta = complex(w @ system.torque_vector)
        rows = (k + 1, order + k + 1)
        state = np.concatenate([z, lam * z])  # U
        imaginary, real = _classify(np.array([lam]))
        if imaginary[0] and abs(beta) > 0:
            phase = beta / abs(beta)  # U ξ unchanged with U → U·phase, ξ → ξ/phase
            state, beta = state * phase, complex(abs(beta))
        if real[0]:
            sigma = lam.real
            # U₋ = (w, −σ w) for −σ, whose left vector is (z, …) (the roles swap); scaled so
            # that the torque enters both amplitudes alike (then only the rate row)
            beta_minus = complex(z @ system.torque_vector)
            minus = -np.concatenate([w, -sigma * w])  # z'(−2σM + G)w = −1: the sign
            if abs(beta) > 0 and abs(beta_minus) > 0:
                minus, beta_minus = minus * (beta_minus / beta), beta
            block = np.array([[0.0, 1.0], [sigma**2, -2.0 * damping[k] * sigma]])
            inputs = np.array([(beta - beta_minus).real / (2 * sigma),
                               (beta + beta_minus).real / 2])
            shape_p = (sigma * (state - minus)).real
            shape_v = (state + minus).real
        else:
            block, inputs = _blocks(lam, beta, float(damping[k]))
            if imaginary[0]:
                # ξ = ṗ + iω p:  2 Re(U ξ) = 2 Re U ṗ − 2ω Im U p
                shape_p, shape_v = -2.0 * abs(lam) * state.imag, 2.0 * state.real
            else:
                # ξ = a + i b:  2 Re(U ξ) = 2 Re U a − 2 Im U b
                shape_p, shape_v = 2.0 * state.real, -2.0 * state.imag
        a[np.ix_(rows, rows)] = block
        b[list(rows), 0] = inputs
        c[:, rows[0]] = outputs @ shape_p
        c[:, rows[1]] = outputs @ shape_v
    return ModalStateSpace(A=a, B=b, C=c, D=np.zeros((c.shape[0], 1)),
                           eigenvalues_rad2_s2=modes.eigenvalues_rad2_s2,
                           damping=np.asarray(damping, float),
                           modal_gyroscopic=np.zeros((order, order)))


def unreduced_dc_gain(system: FullSystem) -> np.ndarray:
    """Elastic DC gain (rigid mode removed) of the unreduced system, per output.

    The elastic steady state ``Â X_e = −Q B̂`` (``Q`` removes the rigid chain's part of the
    input) with ``l1ᵀ E X_e = 0``, as one bordered sparse solve (``Â`` is singular along x1).
    """
    n = system.size
    chain = _rigid_chain(system)
    e = sp.block_diag([sp.identity(n), system.mass], format="csc")
    a = sp.bmat([[None, sp.identity(n)], [-system.stiffness, -system.gyroscopic]],
                format="csc")
    b_hat = np.concatenate([np.zeros(n), system.torque_vector])
    x1, x2, l1, l2 = chain["x1"], chain["x2"], chain["l1"], chain["l2"]
    projected = b_hat - (e @ x1) * float(l1 @ b_hat) - (e @ x2) * float(l2 @ b_hat)
    bordered = sp.bmat([[a, sp.csc_matrix((e @ x2)[:, None])],
                        [sp.csc_matrix((e.T @ l1)[None, :]), None]], format="csc")
    solution = spla.spsolve(bordered, np.concatenate([-projected, [0.0]]))
    outputs = np.hstack([system.output_displacement, system.output_velocity])
    return outputs @ solution[:2 * n]


def unreduced_response(system: FullSystem, omega_rad_s: np.ndarray) -> np.ndarray:
    """``G(iω)`` of the unreduced, undamped system by direct solves, (outputs, len(ω))."""
    columns = []
    for w in np.asarray(omega_rad_s, float):
        dynamic = (-w**2 * system.mass + 1j * w * system.gyroscopic + system.stiffness).tocsc()
        z = spla.spsolve(dynamic, system.torque_vector.astype(complex))
        columns.append(system.output_displacement @ z + 1j * w * (system.output_velocity @ z))
    return np.array(columns).T
