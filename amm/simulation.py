"""Time-domain maneuvers of the hub–beam satellite: FOAM or TLAM, simplified or full.

Four integrators (docs/theory/time-integration.md), chosen by ``method``:

- ``"compiled"``: the whole adaptive DOP853 loop compiled with numba (:mod:`amm.compiled`),
  in chunks of ~10 ms so that Ctrl-C is answered.
- ``"exponential"``: an exponential Runge–Kutta method (:mod:`amm.exponential`) that solves
  the oscillators of the structure at rest exactly and steps only the nonlinear rest, so
  its step is set by accuracy, not by the stability of the fastest mode.
- ``"scipy"``: ``scipy.integrate.solve_ivp`` with DOP853 on a straightforward numpy
  right-hand side built from :class:`amm.equations.EquationsOfMotion` (mass matrix, forces,
  ``np.linalg.solve``). It is the reference the compiled path is tested against.
- ``"residual"``: the compiled DOP853 on the bending modes below a cutoff, the higher
  ones held quasi-static (simplified model; accuracy set by the cutoff).

The default ``"auto"`` takes DOP853 while the highest elastic frequency is below 300 rad/s
(the paper's five modes) and the exponential method above, where DOP853 is bound by its
stability limit: many modes, and the full model, whose axial modes are hundreds to thousands
of rad/s. Forced onto DOP853 (``method="compiled"``), the full model has its step capped
below the stability limit of the highest axial mode, which stops the error control from
thrashing there; it costs ~30× the simplified model (measured 106 ms against 3.4 ms at n = 5).
The alternative
``axial="quasi-static"`` condenses the axial field onto its centrifugal stretch
``(K1 − θ̇²M1) q1 = θ̇² V1ᵀ`` (axial inertia, axial rate and the Coriolis/θ̈ axial loads
neglected) at the simplified model's cost; measured against the dynamic reference it is no
closer than the simplified model, because what the axial field does to the bending comes
through the Coriolis coupling that a static condensation drops.

Each run is split at the end of the maneuver (t_f or T), where the profile has a kink in a
higher derivative, so that no integrator steps across it.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import compiled, kernels
from ._checks import check_choice, check_finite, check_flag, check_modes
from .basis import cantilever_modes, rod_modes
from .kernels import rhs as kernel_rhs
from .maneuvers import Maneuver, SpinUp, TorqueSlew
from .matrices import ModalMatrices, modal_matrices, shape_integral
from .parameters import Satellite
from .reference import axial_stretch
from .runs import DIVERGENCE_MULTIPLE, run_compiled, run_scipy
from .systems import (
    ResidualBasis,
    axial_modes,
    bending_modes,
    compiled_system,
    residual_system,
)
from .trajectory import Trajectory, elastic_energy, invariants

__all__ = ["Trajectory", "simulate", "sweep", "DEFAULT_RTOL", "DEFAULT_ATOL",
           "DEFAULT_MAX_STEPS", "MIN_T_END_S", "StepBudgetError",
           "DIVERGENCE_MULTIPLE",
           "AXIAL_TREATMENTS", "COORDINATES", "METHODS"]

DEFAULT_RTOL = 1e-8
DEFAULT_ATOL = 1e-10
"""Chosen from the measured work-precision data (``flexsat bench --maneuvers``): on the
τ0 = 300 N·m FOAM slew, 0–40 s, n = 5, rtol = 1e-8 gives a tip error of 1.0e-9 m at 401 sample
times against a 1e-13 reference (rtol 1e-7: 1.7e-8 m; 1e-9: 1.6e-10 m) — a factor 10 inside
the 1e-8 m target. atol (m, m/s, rad, rad/s) is 1e-2 rtol: the coordinates are O(0.1–10)."""

DOP853_IMAGINARY_LIMIT = 5.96
"""|R(iy)| <= 1 for DOP853's stability function up to y ≈ 5.96 (computed from the tableau;
a test recomputes it)."""

STABILITY_FRACTION = 0.8
"""Steps are capped at 0.8 · 5.96/ω_max, ω_max the highest elastic frequency integrated. For
the full model's axial modes (≈ 7200 rad/s at n = 5) this is what bounds the step: without
the cap the error control thrashes at the stability limit (measured on the τ0 = 300 N·m slew,
0–15 s, rtol 1e-8: 25657 steps + 6487 rejected, against 21669 steps and none with the cap;
tip difference to a 1e-13 reference 1.8e-12 m either way)."""

DEFAULT_SAMPLES = 1001
MIN_T_END_S = 1e-9
"""Shortest run (s) :func:`simulate` takes. Both adaptive integrators stop as "step size
collapsed" once a step falls below 1e-14·max(1, t) s; the exponential method starts at
1e-3·t_end, so it fails below t_end = 1e-11 s (measured: 1e-11 s runs, 3e-12 s fails; DOP853
runs down to 1e-14 s). 1e-9 s keeps a factor 100 from that floor and is still far below any
period of the model (the paper's beam: the highest axial mode at n = 200 is ~3e5 rad/s, a
2e-5 s period)."""
DEFAULT_MAX_STEPS = 2_000_000
"""Step budget of one run: ~10 s of the full model at n = 5 (60 600 steps per 40 s of
flight), minutes at n = 40. A run whose estimate exceeds it is refused up front
(:class:`StepBudgetError`); one that uses it up stops with ``status = "failed"``."""


class StepBudgetError(ValueError):
    """The run's estimated step count exceeds ``max_steps``: refused before it starts."""

    def __init__(self, estimate: int, max_steps: int, t_end_s: float, step_s: float,
                 cap_reason: str = "the fastest mode's stability"):
        self.estimate, self.max_steps, self.t_end_s, self.step_s = (estimate, max_steps,
                                                                    t_end_s, step_s)
        self.cap_reason = cap_reason
        super().__init__(f"t_end_s = {t_end_s:g} s needs at least {estimate} steps (the step "
                         f"is capped at {step_s:.3g} s by {cap_reason}), "
                         f"beyond max_steps = {max_steps}; shorten t_end_s or raise max_steps")

AXIAL_TREATMENTS: tuple[str, ...] = ("quasi-static", "dynamic")
COORDINATES: tuple[str, ...] = ("modal", "assumed")
METHODS: tuple[str, ...] = ("auto", "compiled", "scipy", "residual", "exponential")
AUTO_EXPONENTIAL_ABOVE_RAD_S = 300.0
"""``method="auto"`` integrates with compiled DOP853 while the highest elastic frequency is at
most 300 rad/s, and with the exponential method above it. Measured at equal tip error (best of
5, one quiet run, against DOP853 at rtol 1e-12): n = 5 (ω_max = 107 rad/s) is even — on the
τ0 = 300 N·m slew the exponential method reaches 1.0e-9 m in 3.5 ms against DOP853's 3.9 ms,
on the 1 rad/s spin-up DOP853 reaches 2.9e-10 m in 1.6 ms against 3.6e-10 m in 2.1 ms — so
the paper's five modes keep the integrator its figures were checked with; from n = 8
(≈ 300 rad/s) the exponential method is 1.5–3× faster (slew 5.9e-10 m in 5.9 ms against
2.0e-10 m in 13.9 ms, spin-up 2.0e-9 m in 1.7 ms against 4.4e-12 m in 4.9 ms), and the more
so the more modes, since DOP853's step is bound by their stability. The full model's axial
modes (≥ 800 rad/s) always take the exponential method."""
DEFAULT_CUTOFF_RAD_S = 150.0
"""Residual method: bending modes above 150 rad/s are held quasi-static. It integrates the
modes of the n = 5 model's range (its fifth mode is 107 rad/s), so the step limit is that of
n = 5 whatever n is; the measured tip error it costs is in docs/guide/maneuvers.md."""
_VARIANT = {"none": kernels.VARIANT_SIMPLIFIED, "dynamic": kernels.VARIANT_FULL,
            "quasi-static": kernels.VARIANT_QUASI_STATIC}


@dataclass(frozen=True)
class _Model:
    """What one run needs: matrices, tip vectors and the compiled system tuple."""

    matrices: ModalMatrices
    axial: str
    free: bool
    foam: float
    tip2: np.ndarray
    tip1: np.ndarray | None
    s_tip: np.ndarray
    n_state: int
    max_step_s: float
    i2: int
    tip_check: np.ndarray
    basis: ResidualBasis | None = None
    phi: np.ndarray | None = None
    split: tuple | None = None
    method: str = "compiled"
    split_plan: tuple | None = None


def _prepare(satellite: Satellite, maneuver: Maneuver, model: str, modes: int,
             axial: str, cutoff_rad_s: float | None = None,
             coordinates: str = "assumed", method: str = "compiled",
             rtol: float = DEFAULT_RTOL, spin_splits: bool = True) -> tuple[_Model, tuple]:
    if satellite.plane != "in":
        raise ValueError("maneuvers are modelled for in-plane bending only (plane='in'), "
                         f"got plane={satellite.plane!r}")
    matrices = modal_matrices(satellite, modes, axial=axial != "none")
    n = modes
    free = maneuver.hub == "free"
    foam = 1.0 if model == "foam" else 0.0
    length = satellite.length
    tip2 = cantilever_modes(np.array([length]), length, n)[0]
    tip1 = rod_modes(np.array([length]), length, n)[0] if axial != "none" else None
    s_tip = shape_integral(satellite, n, np.array([length]))[0]
    hub = 2 if free else 0
    if cutoff_rad_s is not None:
        system, basis = residual_system(matrices, free, foam, maneuver.kernel_code,
                                        cutoff_rad_s)
        return (_Model(matrices, axial, free, foam, tip2, tip1, s_tip, hub + 2 * basis.kept,
                       STABILITY_FRACTION * DOP853_IMAGINARY_LIMIT / basis.omega_kept_rad_s,
                       hub, np.ascontiguousarray(basis.phi_low.T @ tip2), basis,
                       method="residual"), system)
    n1 = n if axial == "dynamic" else 0
    n_state = hub + 2 * n1 + 2 * n
    variant = _VARIANT[axial]
    if method == "auto":
        omega_max = _highest_frequency(matrices, axial == "dynamic")
        method = ("exponential" if omega_max > AUTO_EXPONENTIAL_ABOVE_RAD_S
                  and axial != "quasi-static" else "compiled")
    # the exponential method's kernel path maps its own modes to the assumed-mode state
    modal = axial == "none" and coordinates == "modal" and method == "compiled"
    if modal:
        variant = kernels.VARIANT_MODAL
    system = compiled_system(matrices, variant, free, foam, maneuver.kernel_code)
    if method == "exponential":
        from .exponential import AXIAL_STEP_LIMIT, rest_split

        # no stability cap: the oscillators of the rest problem are integrated exactly (the
        # full model's axial modes damped where a step does not resolve them, its free hub
        # flown in the shifted coordinates of amm.shifted_hub)
        split = rest_split(matrices, axial == "dynamic", free, tip2, foam).as_tuple()
        plan = None
        if axial == "none" and not free and spin_splits:
            plan = _spin_plan(matrices, maneuver, tip2, foam, split)
        cap = np.inf
        if axial == "dynamic":
            cap = AXIAL_STEP_LIMIT / float(np.sqrt(np.min(axial_modes(matrices)[0])))
        return (_Model(matrices, axial, free, foam, tip2, tip1, s_tip, n_state, cap,
                       n_state - 2 * n, tip2, split=split, method=method,
                       split_plan=plan), system)
    omega_max = _highest_frequency(matrices, axial == "dynamic")
    phi = system[2][1] if modal else None
    return (_Model(matrices, axial, free, foam, tip2, tip1, s_tip, n_state,
                   STABILITY_FRACTION * DOP853_IMAGINARY_LIMIT / omega_max,
                   n_state - 2 * n, tip2 if phi is None else np.ascontiguousarray(phi.T @ tip2),
                   phi=phi, method=method), system)


SPIN_SPLITS_MAX = 16
"""At most this many splits about the spin rate over a spin-up's ramp (:func:`_spin_plan`)."""


def _spin_plan(matrices: ModalMatrices, maneuver: Maneuver, tip2: np.ndarray, foam: float,
               rest: tuple) -> tuple | None:
    """The exponential method's splits of a prescribed spin-up, simplified model: ((t_start,
    split), …) from t = 0, each split about the structure spinning at a rate of its own, so
    that the spin stiffening is in the oscillators and N holds only (θ̇² − Ω²)S̃ξ
    (docs/theory/exponential-integrator.md, "Spinning: splits about the spin rate").

    About the structure at rest, N = θ̇²S̃ξ oscillates with the stiffened modes and the steps
    resolve it: spun to 20 rad/s, 10 601 steps (n = 5) where DOP853 takes 1 289. The ramp
    is cut where θ̇² crosses multiples of μ1 (the clamped beam's lowest bending μ, so a stiff
    beam is cut less), at most :data:`SPIN_SPLITS_MAX` pieces, each split about the middle of its
    band of θ̇²; the coast after t_f about w_f, where N = 0 and the free vibration is exact.
    A band where the structure has no oscillating modes (TLAM past its divergence speed)
    keeps the rest split. None when nothing spins."""
    from .exponential import rest_split

    if maneuver.hub != "prescribed" or maneuver.final_rate_rad_s == 0.0:
        return None
    wf, tf = maneuver.final_rate_rad_s, maneuver.duration_s
    if not np.isfinite(wf * wf):
        return None  # (w_f² overflows: the run is non-finite from its first step either way)
    mu1 = float(bending_modes(matrices)[0][0])
    pieces = int(min(SPIN_SPLITS_MAX, max(1, np.ceil(wf * wf / mu1))))
    # θ̇(t) rises monotonically from 0 to w_f over the ramp: the cuts from a fine table of it
    grid = np.linspace(0.0, tf, 4001)
    bands = np.linspace(0.0, wf * wf, pieces + 1)
    cuts = np.interp(bands, maneuver.rate(grid) ** 2, grid)

    def about(rate2: float) -> tuple:
        try:
            return rest_split(matrices, False, False, tip2, foam,
                              spin_rate_rad_s=float(np.sqrt(rate2))).as_tuple()
        except ValueError:
            return rest

    plan = [(0.0 if k == 0 else float(cuts[k]), about(0.5 * (bands[k] + bands[k + 1])))
            for k in range(pieces)]
    plan.append((float(tf), about(wf * wf)))
    return tuple(plan)


def _from_modal(prepared: _Model, y: np.ndarray) -> np.ndarray:
    """Modal-variant samples (θ, θ̇, η, η̇) back to (θ, θ̇, q2, u2): q2 = Φη, u2 = Φη̇."""
    hub, n, phi = prepared.i2, prepared.phi.shape[0], prepared.phi
    return np.hstack([y[:, :hub], y[:, hub:hub + n] @ phi.T, y[:, hub + n:] @ phi.T])


def _expand_residual(prepared: _Model, system: tuple, maneuver: Maneuver, t: np.ndarray,
                     y: np.ndarray) -> np.ndarray:
    """Residual-variant samples (θ, θ̇, ηₗ, η̇ₗ) back to the simplified layout (θ, θ̇, q2, u2).

    q2 = Φₗηₗ + Φₕηₕ with the quasi-static ηₕ at each sample; u2 = Φₗη̇ₗ (the static part's
    rate is neglected, as in the integration).
    """
    basis = prepared.basis
    hub, k = prepared.i2, basis.kept
    eta, eta_rate = y[:, hub:hub + k], y[:, hub + k:hub + 2 * k]
    if prepared.free:
        rate = y[:, 1]
        derivative = np.zeros((1, y.shape[1]))
        work = np.zeros((kernels.WORK_ROWS, int(system[0][5])))
        accel = np.empty(len(t))
        for i, (time_s, row) in enumerate(zip(t, y, strict=True)):
            kernel_rhs(float(time_s), row[None, :].copy(), 0, derivative, 0, *system, work)
            accel[i] = derivative[0, 1]
    else:
        rate, accel = maneuver.rate(t), maneuver.acceleration(t)
    high = basis.high_coordinates(rate, eta, accel)
    q2 = eta @ basis.phi_low.T + high @ basis.phi_high.T
    u2 = eta_rate @ basis.phi_low.T
    return np.hstack([y[:, :hub], q2, u2])


def _highest_frequency(matrices: ModalMatrices, axial: bool) -> float:
    """Largest natural circular frequency of the integrated elastic modes (rad/s)."""
    def top(k, m):
        return float(np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(m, k)).real)))

    highest = top(matrices.K2, matrices.M2)
    return max(highest, top(matrices.K1, matrices.M1)) if axial else highest


def _check(maneuver: object, model: object, t_end_s: object, modes: object, full: object,
           axial: object, method: object, rtol: object, atol: object, samples: object) -> None:
    if not isinstance(maneuver, (SpinUp, TorqueSlew)):
        raise ValueError(f"maneuver must be a SpinUp or a TorqueSlew, got {maneuver!r}")
    check_choice(model, "model", ("foam", "tlam"))
    t_end = check_finite(t_end_s, "t_end_s")
    if not t_end >= MIN_T_END_S:  # below it the step floor stops the run as "collapsed"
        raise ValueError(f"t_end_s must be >= {MIN_T_END_S:g} s (the integrators' step floor "
                         f"is 1e-14·max(1, t) s), got {t_end_s!r}")
    check_modes(modes)
    check_flag(full, "full")
    check_choice(axial, "axial", AXIAL_TREATMENTS)
    check_choice(method, "method", METHODS)
    for value, name in ((rtol, "rtol"), (atol, "atol")):
        v = check_finite(value, name)
        if not 0 < v < 1:
            raise ValueError(f"{name} must be in (0, 1), got {value!r}")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")


def simulate(satellite: Satellite, maneuver: Maneuver, model: str = "foam",
             t_end_s: float = 60.0, modes: int = 5, full: bool = False,
             axial: str = "dynamic", method: str = "auto",
             rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
             samples: int = DEFAULT_SAMPLES, fixed_step_s: float | None = None,
             max_steps: int = DEFAULT_MAX_STEPS,
             residual_cutoff_rad_s: float = DEFAULT_CUTOFF_RAD_S,
             progress: Callable[[float], None] | None = None,
             coordinates: str = "modal", spin_splits: bool = True) -> Trajectory:
    """Fly a maneuver from rest and return the sampled trajectory.

    Parameters
    ----------
    satellite : Satellite
        Physical parameters (in-plane bending).
    maneuver : SpinUp or TorqueSlew
        Prescribed hub rate, or torque on a free hub.
    model : {"foam", "tlam"}
        FOAM keeps the foreshortening (centrifugal stiffening); TLAM drops it.
    t_end_s : float
        End time (s), >= :data:`MIN_T_END_S` (1e-9 s).
    modes : int
        Assumed modes per field, >= 1.
    full : bool
        Include the axial field (see ``axial``); default simplified (paper eq. 30).
    axial : {"dynamic", "quasi-static"}
        Treatment of the axial field in the full model: integrated (default; steps capped at
        the explicit stability limit of the axial modes) or condensed onto its centrifugal
        stretch (cheaper, but measured no closer to the full model than the simplified one).
    method : {"auto", "compiled", "scipy", "residual", "exponential"}
        Integrator. ``auto`` (default): compiled DOP853 while the highest elastic frequency
        is below 300 rad/s (the paper's n = 5), the exponential method above it — many
        modes, the full model — where DOP853's step would be bound by stability
        (:data:`AUTO_EXPONENTIAL_ABOVE_RAD_S`). ``compiled``: DOP853; ``scipy``: scipy's
        ``solve_ivp`` DOP853 (reference); ``residual``: compiled DOP853 on the bending modes
        up to ``residual_cutoff_rad_s``, the higher ones held quasi-static (simplified model
        only); ``exponential``: the rest problem's oscillators solved exactly, the step set
        by accuracy (:mod:`amm.exponential`). The trajectory's ``method`` records the one
        used.
    rtol, atol : float
        Integrator tolerances (relative; absolute in m, m/s, rad, rad/s).
    samples : int
        Number of evenly spaced sample times on [0, t_end_s] (dense output), >= 2.
    fixed_step_s : float, optional
        Compiled method only: constant steps of this size (s) with the error control off,
        for order-of-accuracy studies.
    max_steps : int
        Step budget (>= 1). A run estimated to need more (``t_end_s`` over the stability cap
        of the step) raises :class:`StepBudgetError` before starting; one that uses it up
        returns ``status = "failed"`` (both integrators).
    progress : callable, optional
        Called with the simulated time reached (s) between chunks of the compiled run and
        at the segment ends of the scipy one, e.g. to draw a progress bar.
    residual_cutoff_rad_s : float
        ``method="residual"`` only: modes of the non-rotating clamped beam above this
        frequency (rad/s) are quasi-static; default 150.
    coordinates : {"modal", "assumed"}
        Compiled simplified model only: integrate in the beam's clamped modes (q2 = Φη,
        default: one n×n product per right-hand side instead of three) or in the assumed-mode
        coordinates q2 themselves. Either way the error is measured on (θ, θ̇, q2, u2), so the
        step sequence and the outputs agree to round-off (docs/theory/time-integration.md).
    spin_splits : bool
        Exponential method, prescribed spin-up, simplified model: fly the ramp in pieces and
        the coast, each split about the beam spinning at a rate of its own (default; at 20
        rad/s 3.6× fewer steps on n = 5, 7.8× on n = 40). False splits every piece about the
        beam at rest, which is what the pieces are measured against (`flexsat bench
        maneuvers`; docs/theory/exponential-integrator.md).

    Returns
    -------
    Trajectory
        Samples up to where the run stopped; ``status`` says whether it reached ``t_end_s``
        (``ok``), diverged (tip beyond 100 L, or a non-finite state: a physical answer, e.g.
        TLAM past its critical speed) or failed (step size collapsed, step budget used up: a
        numerical failure, the trajectory is not an answer).
    """
    _check(maneuver, model, t_end_s, modes, full, axial, method, rtol, atol, samples)
    check_choice(coordinates, "coordinates", COORDINATES)
    check_flag(spin_splits, "spin_splits")
    if fixed_step_s is not None:
        if method == "scipy":
            raise ValueError("fixed_step_s needs method='compiled' or 'residual'")
        if not check_finite(fixed_step_s, "fixed_step_s") > 0:
            raise ValueError(f"fixed_step_s must be > 0, got {fixed_step_s!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) \
            or max_steps < 1:
        raise ValueError(f"max_steps must be an integer >= 1, got {max_steps!r}")
    if method == "residual" and full:
        raise ValueError("method='residual' holds high bending modes quasi-static in the "
                         "simplified model; use full=False (or method='compiled' for full)")
    cutoff = None
    if method == "residual":
        cutoff = check_finite(residual_cutoff_rad_s, "residual_cutoff_rad_s")
        if not cutoff > 0:
            raise ValueError(f"residual_cutoff_rad_s must be > 0, got {residual_cutoff_rad_s!r}")
    treatment = axial if full else "none"
    if method == "exponential" and treatment == "quasi-static":
        raise ValueError("method='exponential' integrates the axial field; use "
                         "axial='dynamic' (or method='compiled' for axial='quasi-static')")
    # scipy's reference and the exponential method's kernel path work in q2 itself
    prepared, system = _prepare(satellite, maneuver, model, modes, treatment, cutoff,
                                coordinates if method in ("compiled", "auto") else "assumed",
                                method=method, rtol=float(rtol), spin_splits=spin_splits)
    method = prepared.method
    t_end = float(t_end_s)
    # (bounded: a t_end near the float range over a small cap overflows to inf)
    estimate = int(min(np.ceil(t_end / prepared.max_step_s), 1e18))
    if fixed_step_s is None and estimate > max_steps:
        reason = ("twenty periods of the lowest axial mode" if prepared.split is not None
                  else "the fastest mode's stability")
        raise StepBudgetError(estimate, int(max_steps), t_end, prepared.max_step_s, reason)
    t_out = np.linspace(0.0, t_end, int(samples))
    bound = DIVERGENCE_MULTIPLE * satellite.length
    runner = run_scipy if method == "scipy" else run_compiled
    if method == "exponential":
        from . import exponential

        # (with its own controller memory: the run's starts fresh)
        split = prepared.split[:-1] + (np.ones(1),)
        exponential.integrate(np.zeros(prepared.n_state), 0.0, 1e-9, t_out[:1], float(rtol),
                              float(atol), 1, prepared.tip_check, prepared.i2, bound, system,
                              split, 0.0, 1.0, 0.0, False, kernels.rhs_address(),
                              np.zeros((1, prepared.n_state)), np.zeros(prepared.n_state),
                              exponential.workspace(prepared.n_state, split, system))
    elif method != "scipy":
        # load (or compile) the kernel outside the timed part: wall_s is the integration only
        compiled.integrate(np.zeros(prepared.n_state), 0.0, 1e-9, t_out[:1], float(rtol),
                           float(atol), 1, prepared.tip_check, prepared.i2, bound, system, 0.0,
                           prepared.max_step_s, 1e-9, False, kernels.rhs_address(),
                           np.zeros((1, prepared.n_state)), np.zeros(prepared.n_state),
                           compiled.workspace(prepared.n_state, system))
    start = time.perf_counter()
    y_out, filled, status, t_stop, counts, reason, stop_time = runner(
        prepared, system, maneuver, t_end, t_out, rtol, atol, bound, model,
        fixed_step_s or 0.0, int(max_steps), progress)
    wall = time.perf_counter() - start
    times = t_out[:filled] if stop_time is None else np.append(t_out[:filled - 1], stop_time)
    y_out = y_out[:filled]
    if prepared.basis is not None:
        y_out = _expand_residual(prepared, system, maneuver, times, y_out)
    if prepared.phi is not None:
        y_out = _from_modal(prepared, y_out)
    return _trajectory(satellite, prepared, maneuver, model, full, treatment, modes,
                       times, y_out, status, reason, t_stop, counts, wall, method)


def sweep(satellite: Satellite, maneuvers: list[Maneuver], **options) -> list[Trajectory]:
    """Fly many maneuvers with the same options (keyword arguments of :func:`simulate`).

    Each case is one compiled call, so the cost per case is that of a single run (measured:
    64 torque amplitudes, 15.6 ms per case in all against 13.7 ms of integration).
    """
    return [simulate(satellite, maneuver, **options) for maneuver in maneuvers]


def _trajectory(satellite, prepared, maneuver, model, full, treatment, modes, t, y, status,
                reason, t_stop, counts, wall, method) -> Trajectory:
    m = prepared.matrices
    n = modes
    off = 2 if prepared.free else 0
    n1 = n if treatment == "dynamic" else 0
    q2 = y[:, off + 2 * n1:off + 2 * n1 + n]
    u2 = y[:, off + 2 * n1 + n:]
    if prepared.free:
        theta, rate = y[:, 0], y[:, 1]
    else:
        theta, rate = maneuver.angle(t), maneuver.rate(t)
    if treatment == "dynamic":
        q1, u1 = y[:, off:off + n], y[:, off + n:off + 2 * n]
    elif treatment == "quasi-static":
        q1 = np.array([axial_stretch(m, float(w)) for w in rate]).reshape(-1, n)
        u1 = np.zeros_like(q1)
    else:
        q1 = u1 = None
    energy, momentum, jacobi = invariants(m, prepared.foam, rate, q1, u1, q2, u2)
    tip = q2 @ prepared.tip2
    tip_axial = None
    if q1 is not None:
        tip_axial = q1 @ prepared.tip1 - prepared.foam * 0.5 * np.einsum(
            "ta,ab,tb->t", q2, prepared.s_tip, q2)
    return Trajectory(maneuver=maneuver, model=model, full=full, axial=treatment, modes=n,
                      t_s=t, theta_rad=np.asarray(theta, float),
                      omega_rad_s=np.asarray(rate, float),
                      q2=q2, q1=q1, tip_deflection_m=tip, tip_axial_m=tip_axial,
                      energy_j=energy, momentum_kg_m2_s=momentum, jacobi_j=jacobi,
                      status=status, stop_reason=reason, t_stop_s=float(t_stop),
                      steps=counts[0], rejected=counts[1], evaluations=counts[2], wall_s=wall,
                      method=method, elastic_energy_j=elastic_energy(m, q1, u1, q2, u2))


