"""Compiled right-hand sides of the hub–beam maneuvers (numba), one fused loop per model.

Every constant of a run is precomputed once (:mod:`amm.systems`): the inverse mass blocks are
folded into the operators (M2⁻¹G, M2⁻¹K2, M1⁻¹R, …) and the constant part of the hub row's
Schur complement is a number. A call then does one pass over the rows of the stacked
operators, a handful of dot products and no allocation. The equations are those of
:mod:`amm.equations` (docs/theory/time-integration.md writes the algebra out).

All runs pass the same argument types — ``system = (ints, reals, ops, vecs)`` with an int64
vector, a float64 vector, a float64 (k, n, n) stack and a float64 (k, n) stack — so numba
compiles one specialization for every model. Each variant is a compiled function of its own
with :func:`rhs`'s signature, compiled without reference counting (:func:`jit`); the
integrators call the variant's entry directly (:func:`variant_entry`, :func:`call_rhs`), and
:func:`rhs` only dispatches to it, for Python and other callers. The loops carry no flags and
what a call costs is the algebra (measured, n = 5 through the address as the integrators call
it: 42 ns modal, 53 ns assumed-mode simplified, against 158 ns before any of this). The
variants used to be inlined into :func:`rhs` at numba's IR level, where numba's inliner
copies a callee's IR twice per call site: compiled apart they cost ~0.25 s less cold compile.
The hub motion's rates are written out in each variant (the same expressions as
:func:`hub_motion`'s): inlined, numba's inliner ran its front end over the helper again in
every variant, and a compiled helper called by symbol cost a compile of its own and, in
the modal and quasi-static variants, 2 % per call.

The default simplified variant, ``VARIANT_MODAL``, integrates the clamped modes q2 = Φη
(ΦᵀM2Φ = I, ΦᵀK2Φ = Λ): M2⁻¹K2 is diagonal there and M2⁻¹G becomes ΦᵀGΦ, so a call does
one n×n product instead of three. The residual variant is the same body with the high modes
held quasi-static.
"""

from __future__ import annotations

import inspect
import math

import llvmlite.binding as ll
import numba as nb
from numba.core import cgutils, types
from numba.core import cpu as _cpu

from ._lean_ops import lean_ops
from ._lean_pipeline import intrinsic, lean_pipeline

__all__ = ["hub_motion", "rhs", "PROFILE_SPIN_UP", "PROFILE_TORQUE", "VARIANT_SIMPLIFIED",
           "VARIANT_FULL", "VARIANT_QUASI_STATIC", "VARIANT_RESIDUAL", "VARIANT_MODAL",
           "WORK_ROWS", "jit", "inline", "call_rhs", "rhs_address", "by_symbol",
           "variant_entry"]

from ._codes import (
    I_FREE,
    I_HIGH,
    I_N,
    I_PROFILE,
    I_VARIANT,
    PROFILE_SPIN_UP,
    PROFILE_TORQUE,
    R_J0,
    R_P0,
    R_P1,
    R_SCHUR0,
    VARIANT_FULL,
    VARIANT_MODAL,
    VARIANT_QUASI_STATIC,
    VARIANT_RESIDUAL,
    VARIANT_SIMPLIFIED,
    WORK_ROWS,
)


def jit(signature, refcounts: bool = True, wrapper: bool = True, ssa: bool = True):
    """``numba.njit`` as the maneuver kernels use it: eager (explicit signature), cached.

    ``error_model="numpy"``: a float division by zero gives inf/nan, which the integrator's
    finiteness check reports, instead of a raise path in the compiled code.
    ``refcounts=False`` compiles without the runtime's reference counting, for a function
    that neither allocates nor keeps an array: numba's pruning pass cannot remove the
    incref/decref pair of each array argument once a function dispatches between several
    inlined bodies, and those 14 atomic operations cost ~50 ns per call (measured on the
    n = 5 modal right-hand side: 31 ns without, 86 ns with). Where numba no longer offers
    the option (private ``_nrt``), the function is compiled as usual. ``wrapper=False``: no
    CPython wrapper, for a function only compiled code calls (less to compile). No C-callable
    wrapper either: nothing here takes a function's C address (:func:`call_rhs` calls numba's
    own entry point), and each wrapper is code to lower, optimize and emit. No rewrites
    (``no_rewrites``): the kernels have none of what numba's IR rewrites are for (array
    expressions, constant subscripts, prints, raises; their element subscripts are
    :mod:`amm._lean_ops`' already), and the passes cost ~0.15 s of a cold start. The
    function's subscripts and scalar operators are rewritten first
    (:func:`amm._lean_ops.lean_ops`). Without reference counting, numba's pipeline is
    compiled without the passes these functions do not need
    (:func:`amm._lean_pipeline.lean_pipeline`); ``ssa=False`` drops numba's SSA form too, for a
    function none of whose variables changes type.
    """
    options = dict(cache=True, error_model="numpy", no_cpython_wrapper=not wrapper,
                   no_cfunc_wrapper=True, no_rewrites=True)
    lean = not refcounts and hasattr(_cpu.CPUTargetOptions, "_nrt")
    if lean:
        options["_nrt"] = False
        options["pipeline_class"] = lean_pipeline(ssa)
    compile_ = nb.njit(signature, **options)
    if nb.config.DISABLE_JIT or lean:
        return compile_  # (the lean pipeline rewrites the function when it compiles it)
    return lambda function: compile_(lean_ops(function))


inline = nb.njit(inline="always", error_model="numpy")
"""For helpers inlined into their compiled callers at numba's IR level: nothing of their own to
compile or cache (they are typed inside the caller; a Python call compiles one lazily), and no
call between compiled functions, whose error-status check would keep reference counting."""


# Explicit signatures: one specialization each, whatever literal a caller passes (a literal
# row index would otherwise compile a specialization of its own).
_VEC, _MAT = nb.float64[::1], nb.float64[:, ::1]
SYSTEM_TYPES = (nb.int64[::1], _VEC, nb.float64[:, :, ::1], _MAT)
RHS_SIG = nb.void(nb.float64, _MAT, nb.int64, _MAT, nb.int64, *SYSTEM_TYPES, _MAT)


@intrinsic
def call_rhs(typingctx, address, t, ys, yr, out, row, ints, reals, ops, vecs, work):
    """``rhs(t, ys, yr, out, row, ints, reals, ops, vecs, work)`` through ``address``, the
    one :func:`rhs_address` or :func:`variant_entry` returns: how the integrators call the
    right-hand side.

    A compiled caller of :func:`rhs` itself links a copy of its code, which LLVM optimizes
    and emits again in every caller (0.3–0.5 s of cold compile each, three callers); through
    the address the code exists once. The call is the one numba makes directly (its own
    calling convention and status check; JIT code calls through a register either way).
    """
    if (t, ys, yr, out, row, ints, reals, ops, vecs, work) != RHS_SIG.args:
        return None
    if not isinstance(address, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        fnty = context.call_conv.get_function_type(types.void, RHS_SIG.args)
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        status, _ = context.call_conv.call_function(builder, fn, types.void, RHS_SIG.args,
                                                    args[1:])
        with cgutils.if_unlikely(builder, status.is_error):
            context.call_conv.return_status_propagate(builder, status)
        return context.get_dummy_value()

    return types.void(address, *RHS_SIG.args), codegen


def by_symbol(function, name: str):
    """An intrinsic that calls the compiled ``function`` (one explicit signature) by the symbol
    ``name``, which this registers in the process for the function's code.

    A compiled caller of ``function`` itself links a copy of its code (and of everything it
    links in turn), which LLVM optimizes and emits again in the caller's module: every helper
    of an integrator was compiled twice or three times. Called by a symbol, the code exists
    once. The symbol is resolved when the caller's code is loaded (compiled or from numba's
    cache), as numba resolves its own runtime's functions, so ``function`` must be compiled,
    and this called, before any caller is; both live in one file, so numba's cache keeps or
    drops them together and a caller never meets a callee of another signature.
    """
    if not hasattr(function, "overloads"):
        return function  # NUMBA_DISABLE_JIT: plain Python calls
    (sig,) = function.nopython_signatures
    result = function.overloads[sig.args]
    ll.add_symbol(name, result.library.get_pointer_to_function(result.fndesc.llvm_func_name))
    restype, argtypes = sig.return_type, sig.args

    def typer(typingctx, *args):
        # literal or narrower arguments are cast as a direct call would cast them
        if len(args) != len(argtypes) or any(
                typingctx.can_convert(a, b) is None for a, b in zip(args, argtypes, strict=True)):
            return None

        def codegen(context, builder, signature, llargs):
            fnty = context.call_conv.get_function_type(restype, argtypes)
            fn = cgutils.get_or_insert_function(builder.module, fnty, name)
            llargs = [context.cast(builder, v, a, b)
                      for v, a, b in zip(llargs, signature.args, argtypes, strict=True)]
            status, value = context.call_conv.call_function(builder, fn, restype, argtypes,
                                                            llargs)
            with cgutils.if_unlikely(builder, status.is_error):
                context.call_conv.return_status_propagate(builder, status)
            return context.get_dummy_value() if restype == types.void else value

        return restype(*args), codegen

    # numba folds an intrinsic's arguments by its Python signature: one parameter each
    parameters = [inspect.Parameter(p, inspect.Parameter.POSITIONAL_OR_KEYWORD)
                  for p in ["typingctx"] + [f"a{i}" for i in range(len(argtypes))]]
    typer.__signature__ = inspect.Signature(parameters)
    typer.__name__ = f"call_{function.__name__}"
    return intrinsic(typer)


@inline
def hub_motion(kind: int, p0: float, p1: float, t: float):
    """(θ, θ̇, θ̈) of the prescribed spin-up, or (0, 0, torque) for the torque slew."""
    if kind == PROFILE_SPIN_UP:
        wf, tf = p0, p1
        if t <= tf:
            arg = 2.0 * math.pi * t / tf
            # (π·π: what numba's power of π by 2 computes, without compiling its power)
            theta = (wf * t * t / (2.0 * tf)
                     + wf * tf / (4.0 * math.pi * math.pi) * (math.cos(arg) - 1.0))
            rate = wf * t / tf - wf / (2.0 * math.pi) * math.sin(arg)
            return theta, rate, wf / tf * (1.0 - math.cos(arg))
        return wf * tf / 2.0 + wf * (t - tf), wf, 0.0
    tau0, period = p0, p1
    if t <= period:
        return 0.0, 0.0, tau0 * math.sin(2.0 * math.pi * t / period)
    return 0.0, 0.0, 0.0




@jit(RHS_SIG, refcounts=False, wrapper=False, ssa=False)
def _simplified(t, ys, yr, out, row, ints, reals, ops, vecs, work):
    """ops = (M2⁻¹G, M2⁻¹K2, G), vecs = (c2 = M2⁻¹V2ᵀ, K2 c2); G = M2 − cD."""
    free, n = ints[I_FREE] != 0, ints[I_N]
    # (wf, tf: the spin-up's final rate and duration, or the slew's torque and period)
    kind, wf, tf = ints[I_PROFILE], reals[R_P0], reals[R_P1]
    rate = third = 0.0
    if kind == PROFILE_SPIN_UP:
        if t <= tf:
            arg = 2.0 * math.pi * t / tf
            rate = wf * t / tf - wf / (2.0 * math.pi) * math.sin(arg)
            third = wf / tf * (1.0 - math.cos(arg))
        else:
            rate = wf
    elif t <= tf:
        third = wf * math.sin(2.0 * math.pi * t / tf)
    h = 0
    if free:
        rate = ys[yr, 1]
        h = 2
    q0, u0 = h, h + n
    w2 = rate * rate
    qw = wu = cw = 0.0
    for i in range(n):
        sa = sb = sw = 0.0
        for j in range(n):
            qj = ys[yr, q0 + j]
            sa += ops[0, i, j] * qj
            sb += ops[1, i, j] * qj
            sw += ops[2, i, j] * qj
        work[0, i] = w2 * sa - sb
        qw += ys[yr, q0 + i] * sw
        wu += sw * ys[yr, u0 + i]
        cw += vecs[0, i] * sw
    accel = third
    if free:
        kq = 0.0
        for i in range(n):
            kq += vecs[1, i] * ys[yr, q0 + i]
        accel = (third - 2.0 * rate * wu - w2 * cw + kq) / (reals[R_SCHUR0] + qw)
        out[row, 0] = rate
        out[row, 1] = accel
    for i in range(n):
        out[row, q0 + i] = ys[yr, u0 + i]
        out[row, u0 + i] = work[0, i] - vecs[0, i] * accel


@jit(RHS_SIG, refcounts=False, wrapper=False, ssa=False)
def _full(t, ys, yr, out, row, ints, reals, ops, vecs, work):
    """ops = (G, M1, M1⁻¹R, M1⁻¹K1, M2⁻¹G, M2⁻¹K2, M2⁻¹Rᵀ, R, Rᵀ); vecs = (c2, M1⁻¹V1ᵀ, V1, V2)."""
    free, n = ints[I_FREE] != 0, ints[I_N]
    # (wf, tf: the spin-up's final rate and duration, or the slew's torque and period)
    kind, wf, tf = ints[I_PROFILE], reals[R_P0], reals[R_P1]
    rate = third = 0.0
    if kind == PROFILE_SPIN_UP:
        if t <= tf:
            arg = 2.0 * math.pi * t / tf
            rate = wf * t / tf - wf / (2.0 * math.pi) * math.sin(arg)
            third = wf / tf * (1.0 - math.cos(arg))
        else:
            rate = wf
    elif t <= tf:
        third = wf * math.sin(2.0 * math.pi * t / tf)
    h = 0
    if free:
        rate = ys[yr, 1]
        h = 2
    p0, v0, q0, u0 = h, h + n, h + 2 * n, h + 3 * n
    for i in range(n):
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = s8 = s9 = s10 = 0.0
        for j in range(n):
            q1j = ys[yr, p0 + j]
            u1j = ys[yr, v0 + j]
            q2j = ys[yr, q0 + j]
            u2j = ys[yr, u0 + j]
            s0 += ops[0, i, j] * q2j
            s1 += ops[1, i, j] * q1j
            s2 += ops[2, i, j] * u2j
            s3 += ops[2, i, j] * q2j
            s4 += ops[3, i, j] * q1j
            s5 += ops[4, i, j] * q2j
            s6 += ops[5, i, j] * q2j
            s7 += ops[6, i, j] * u1j
            s8 += ops[6, i, j] * q1j
            s9 += ops[7, i, j] * q2j
            s10 += ops[8, i, j] * q1j
        work[0, i] = s0
        work[1, i] = s1
        work[2, i] = s2
        work[3, i] = s3
        work[4, i] = s4
        work[5, i] = s5
        work[6, i] = s6
        work[7, i] = s7
        work[8, i] = s8
        work[9, i] = s9
        work[10, i] = s10
    w2 = rate * rate
    accel = third
    # a1 = M1⁻¹f1 (in k1q), g1 = M1⁻¹b1 = −M1⁻¹Rq2; a2 = M2⁻¹f2, g2 = M2⁻¹b2 = c2 + M2⁻¹Rᵀq1
    for i in range(n):
        work[4, i] = w2 * (vecs[1, i] + ys[yr, p0 + i]) + 2.0 * rate * work[2, i] - work[4, i]
        work[5, i] = w2 * work[5, i] - 2.0 * rate * work[7, i] - work[6, i]
        work[8, i] += vecs[0, i]
    if free:
        inertia = reals[R_J0]
        hub = 0.0
        schur = 0.0
        for i in range(n):
            q1i = ys[yr, p0 + i]
            u1i = ys[yr, v0 + i]
            inertia += 2.0 * vecs[2, i] * q1i + q1i * work[1, i] + ys[yr, q0 + i] * work[0, i]
            hub += vecs[2, i] * u1i + work[1, i] * u1i + work[0, i] * ys[yr, u0 + i]
            b2i = vecs[3, i] + work[10, i]
            schur += work[9, i] * work[3, i] + b2i * work[8, i]
            # b1·a1 = −Rq2·a1
            hub_load = -work[9, i] * work[4, i] + b2i * work[5, i]
            third -= hub_load
        accel = (third - 2.0 * rate * hub) / (inertia - schur)
        out[row, 0] = rate
        out[row, 1] = accel
    for i in range(n):
        out[row, p0 + i] = ys[yr, v0 + i]
        out[row, v0 + i] = work[4, i] + work[3, i] * accel
        out[row, q0 + i] = ys[yr, u0 + i]
        out[row, u0 + i] = work[5, i] - work[8, i] * accel


@jit(RHS_SIG, refcounts=False, wrapper=False, ssa=False)
def _quasi_static(t, ys, yr, out, row, ints, reals, ops, vecs, work):
    """q1 = θ̇² Φ diag(1/(λ − θ̇²)) ΦᵀV1ᵀ (the centrifugal stretch), u1 = 0.

    ops = (G, M2⁻¹G, M2⁻¹K2, M2⁻¹Rᵀ, Rᵀ, M1, Φ); vecs = (c2, V1, V2, ΦᵀV1ᵀ, λ).
    """
    # the hub motion written out (see the module's docstring): a compiled helper called by
    # symbol measured 96 against 98 ns per call (n = 5)
    free, n = ints[I_FREE] != 0, ints[I_N]
    # (wf, tf: the spin-up's final rate and duration, or the slew's torque and period)
    kind, wf, tf = ints[I_PROFILE], reals[R_P0], reals[R_P1]
    rate = third = 0.0
    if kind == PROFILE_SPIN_UP:
        if t <= tf:
            arg = 2.0 * math.pi * t / tf
            rate = wf * t / tf - wf / (2.0 * math.pi) * math.sin(arg)
            third = wf / tf * (1.0 - math.cos(arg))
        else:
            rate = wf
    elif t <= tf:
        third = wf * math.sin(2.0 * math.pi * t / tf)
    h = 0
    if free:
        rate = ys[yr, 1]
        h = 2
    q0, u0 = h, h + n
    w2 = rate * rate
    for k in range(n):
        work[12, k] = w2 * vecs[3, k] / (vecs[4, k] - w2)
    for i in range(n):
        s = 0.0
        for k in range(n):
            s += ops[6, i, k] * work[12, k]
        work[11, i] = s
    for i in range(n):
        sw = sa = sb = sr = st = sm = 0.0
        for j in range(n):
            q2j = ys[yr, q0 + j]
            q1j = work[11, j]
            sw += ops[0, i, j] * q2j
            sa += ops[1, i, j] * q2j
            sb += ops[2, i, j] * q2j
            sr += ops[3, i, j] * q1j
            st += ops[4, i, j] * q1j
            sm += ops[5, i, j] * q1j
        work[0, i], work[1, i], work[2, i] = sw, sa, sb
        work[3, i], work[4, i], work[5, i] = sr, st, sm
    for i in range(n):
        work[1, i] = w2 * work[1, i] - work[2, i]
        work[3, i] += vecs[0, i]
    accel = third
    if free:
        inertia = reals[R_J0]
        hub = 0.0
        schur = 0.0
        for i in range(n):
            q1i = work[11, i]
            inertia += 2.0 * vecs[1, i] * q1i + q1i * work[5, i] + ys[yr, q0 + i] * work[0, i]
            hub += work[0, i] * ys[yr, u0 + i]
            b2i = vecs[2, i] + work[4, i]
            schur += b2i * work[3, i]
            third -= b2i * work[1, i]
        accel = (third - 2.0 * rate * hub) / (inertia - schur)
        out[row, 0] = rate
        out[row, 1] = accel
    for i in range(n):
        out[row, q0 + i] = ys[yr, u0 + i]
        out[row, u0 + i] = work[1, i] - work[3, i] * accel


@jit(RHS_SIG, refcounts=False, wrapper=False, ssa=False)
def _modal(t, ys, yr, out, row, ints, reals, ops, vecs, work):
    """The simplified model in clamped-mode coordinates, the k lowest modes integrated and the
    nh above them held quasi-static (nh = 0: VARIANT_MODAL; nh > 0: VARIANT_RESIDUAL).

    Coordinates: η (modes of K2φ = λM2φ, ΦᵀM2Φ = I), q2 = Φη; G̃ = Φᵀ(M2 − cD)Φ, v = ΦᵀV2ᵀ.
    The integrated modes follow η̈ = θ̇²G̃ₗₗη − Λₗη − vₗθ̈, the hub
    (J0 − vₗ·vₗ + ηᵀG̃ₗₗη) θ̈ = τ − 2θ̇ (G̃ₗₗη)·η̇ − vₗ·(θ̇²G̃ₗₗη − Λₗη): one k×k product per call.
    ops = (G̃ₗₗ, Φ for VARIANT_MODAL or G̃ₕₗ for the residual), vecs = (λₗ, vₗ, λₕ, vₕ).

    The high modes follow η_h = (θ̇² G̃ₕₗηₗ − vₕθ̈)/λₕ (docs/theory/time-integration.md); they
    enter the hub row through Mθθ and the Coriolis term, solved by two fixed-point passes
    (their weight there is ~1e-6 of J, so the second pass is at round-off).
    """
    # the hub motion written out, as in _quasi_static (measured: DOP853 n = 5 1.8 % slower
    # with a compiled helper called)
    free, k = ints[I_FREE] != 0, ints[I_N]
    # (wf, tf: the spin-up's final rate and duration, or the slew's torque and period)
    kind, wf, tf = ints[I_PROFILE], reals[R_P0], reals[R_P1]
    rate = third = 0.0
    if kind == PROFILE_SPIN_UP:
        if t <= tf:
            arg = 2.0 * math.pi * t / tf
            rate = wf * t / tf - wf / (2.0 * math.pi) * math.sin(arg)
            third = wf / tf * (1.0 - math.cos(arg))
        else:
            rate = wf
    elif t <= tf:
        third = wf * math.sin(2.0 * math.pi * t / tf)
    h = 0
    if free:
        rate = ys[yr, 1]
        h = 2
    nh = ints[I_HIGH]
    q0, u0 = h, h + k
    w2 = rate * rate
    inertia = reals[R_SCHUR0]
    coriolis = load = 0.0
    for i in range(k):
        s = 0.0
        for j in range(k):
            s += ops[0, i, j] * ys[yr, q0 + j]
        a = w2 * s - vecs[0, i] * ys[yr, q0 + i]
        work[0, i] = a
        inertia += ys[yr, q0 + i] * s
        coriolis += s * ys[yr, u0 + i]
        load += vecs[1, i] * a
    accel = third
    if free:
        accel = (third - 2.0 * rate * coriolis - load) / inertia
        if nh > 0:
            for i in range(nh):
                sq = su = 0.0
                for j in range(k):
                    sq += ops[1, i, j] * ys[yr, q0 + j]
                    su += ops[1, i, j] * ys[yr, u0 + j]
                work[1, i] = sq
                work[2, i] = su
            for _ in range(2):
                static = 0.0
                static_rate = 0.0
                for i in range(nh):
                    eta = (w2 * work[1, i] - vecs[3, i] * accel) / vecs[2, i]
                    static += eta * work[1, i]
                    static_rate += eta * work[2, i]
                accel = ((third - 2.0 * rate * (coriolis + static_rate) - load)
                         / (inertia + 2.0 * static))
        out[row, 0] = rate
        out[row, 1] = accel
    for i in range(k):
        out[row, q0 + i] = ys[yr, u0 + i]
        out[row, u0 + i] = work[0, i] - vecs[1, i] * accel


_call_modal = by_symbol(_modal, "amm.kernels._modal")
_call_simplified = by_symbol(_simplified, "amm.kernels._simplified")
_call_full = by_symbol(_full, "amm.kernels._full")
_call_quasi_static = by_symbol(_quasi_static, "amm.kernels._quasi_static")


@jit(RHS_SIG, refcounts=False, ssa=False)
def rhs(t, ys, yr, out, row, ints, reals, ops, vecs, work):
    """State derivative ``out[row] = f(t, ys[yr])``; ``work`` is (WORK_ROWS, n) scratch.

    States and derivatives are rows of 2-D buffers, so no array view is made per call.
    """
    variant = ints[I_VARIANT]
    if variant == VARIANT_MODAL or variant == VARIANT_RESIDUAL:
        _call_modal(t, ys, yr, out, row, ints, reals, ops, vecs, work)
    elif variant == VARIANT_SIMPLIFIED:
        _call_simplified(t, ys, yr, out, row, ints, reals, ops, vecs, work)
    elif variant == VARIANT_FULL:
        _call_full(t, ys, yr, out, row, ints, reals, ops, vecs, work)
    elif variant == VARIANT_QUASI_STATIC:
        _call_quasi_static(t, ys, yr, out, row, ints, reals, ops, vecs, work)


by_symbol(rhs, "amm.kernels.rhs")


_ENTRIES = ((VARIANT_MODAL, "amm.kernels._modal"), (VARIANT_RESIDUAL, "amm.kernels._modal"),
            (VARIANT_SIMPLIFIED, "amm.kernels._simplified"), (VARIANT_FULL, "amm.kernels._full"),
            (VARIANT_QUASI_STATIC, "amm.kernels._quasi_static"))


@intrinsic
def variant_entry(typingctx, variant):
    """The address of the compiled right-hand side of ``variant`` (``ints[I_VARIANT]``), for
    :func:`call_rhs`: the integrators call the variant's own entry, not :func:`rhs`, which
    only dispatches to it (one call per evaluation, as before the variants were compiled
    apart). Unknown variants give :func:`rhs`'s address (which writes nothing)."""
    if not isinstance(variant, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        fnty = context.call_conv.get_function_type(types.void, RHS_SIG.args)
        i64 = context.get_value_type(types.int64)
        value = context.cast(builder, args[0], signature.args[0], types.int64)
        address = builder.ptrtoint(
            cgutils.get_or_insert_function(builder.module, fnty, "amm.kernels.rhs"), i64)
        for code, name in _ENTRIES:
            entry = builder.ptrtoint(cgutils.get_or_insert_function(builder.module, fnty, name),
                                     i64)
            address = builder.select(builder.icmp_signed("==", value, i64(code)), entry,
                                     address)
        return address

    return types.int64(variant), codegen


def rhs_address() -> int:
    """Where the compiled :func:`rhs` starts in this process (numba's calling convention), for
    :func:`call_rhs`: the integrators' ``kernel`` argument (they call the variant's own entry,
    :func:`variant_entry`, which :func:`rhs` dispatches to). Valid for the life of the process
    only: ask again in each process, never store it with a system. 0 under
    ``NUMBA_DISABLE_JIT=1``, where nothing is compiled (the integrators do not use it)."""
    if nb.config.DISABLE_JIT:
        return 0
    result = rhs.overloads[rhs.signatures[0]]
    return result.library.get_pointer_to_function(result.fndesc.llvm_func_name)


if nb.config.DISABLE_JIT:
    # NUMBA_DISABLE_JIT=1 (stepping through the kernels in Python): an intrinsic is not
    # callable from Python, so the integrators get the variant's Python function as its
    # "address" and call it
    _PYTHON_ENTRIES = {VARIANT_MODAL: _modal, VARIANT_RESIDUAL: _modal,
                       VARIANT_SIMPLIFIED: _simplified, VARIANT_FULL: _full,
                       VARIANT_QUASI_STATIC: _quasi_static}

    def variant_entry(variant):  # noqa: F811
        return _PYTHON_ENTRIES.get(int(variant), rhs)

    def call_rhs(address, t, ys, yr, out, row, ints, reals, ops, vecs, work):  # noqa: F811
        address(t, ys, yr, out, row, ints, reals, ops, vecs, work)
