"""How the kernels are compiled: numba's pipeline without the passes they do not need, and
intrinsics typed without numba's per-call-site refresh.

Both are for the functions :func:`amm.kernels.jit` compiles without reference counting (every
maneuver kernel and integrator). Measured on the cold start of every maneuver path
(``compare.bench.compile_time.PATHS_SCRIPT``, docs/guide/performance.md): 5.8 → 4.6 s of CPU
together with ``x ** 2`` as ``x * x`` (:mod:`amm._lean_ops`), the samples and step counts of
every path bit-identical, the kernels' machine code instruction for instruction the same.
"""

from __future__ import annotations

from types import MappingProxyType

from numba.core import typed_passes as _typed
from numba.core import types
from numba.core import untyped_passes as _untyped
from numba.core.compiler import CompilerBase
from numba.core.compiler_machinery import PassManager
from numba.core.extending import _Intrinsic
from numba.core.typing.templates import _IntrinsicTemplate, infer, infer_global

__all__ = ["intrinsic", "lean_pipeline"]


class _CachedTemplate(_IntrinsicTemplate):
    """numba's template of an intrinsic, with its cache of typed signatures read first.

    numba's own refreshes the target's registries of implementations before it looks in the
    cache (for targets that borrow another's implementations), at every call site the
    intrinsic is typed at: ~0.2 s of the cold start's ~0.6 s of typing, for the thousands
    of subscripts and operators of the kernels. A new signature still goes through numba's
    path, which registers its lowering; a lowering not found yet refreshes the registries
    then (numba's ``BaseContext.get_function``)."""

    def generic(self, args, kws):
        signature = self._impl_cache.get((self.context, args, tuple(kws.items())))
        return signature if signature is not None else super().generic(args, kws)


class _LeanIntrinsic(_Intrinsic):
    """``numba.extending.intrinsic``'s object, typed through :class:`_CachedTemplate`; called
    from Python (``NUMBA_DISABLE_JIT=1``), its ``python`` equivalent if it has one."""

    python = None

    def __call__(self, *args, **kwargs):
        if self.python is None:
            return super().__call__(*args, **kwargs)
        return self.python(*args, **kwargs)

    def _register(self):
        template = type(_CachedTemplate)(
            f"_IntrinsicTemplate_{self._name}", (_CachedTemplate,),
            dict(key=self, _definition_func=staticmethod(self._defn), _impl_cache={},
                 _overload_cache={}, prefer_literal=self._prefer_literal,
                 metadata=MappingProxyType(self._ctor_kwargs)))
        infer(template)
        infer_global(self, types.Function(template))


def intrinsic(typer=None, *, python=None):
    """``numba.extending.intrinsic`` (without its options), cheaper to type at each call site
    (:class:`_CachedTemplate`); ``python``: what a call from Python does (by default it
    raises, as numba's)."""
    if typer is None:
        return lambda typer: intrinsic(typer, python=python)
    result = _LeanIntrinsic(typer.__name__, typer)
    result.python = python
    result._register()
    return result


class _LeanCompiler(CompilerBase):
    """numba's nopython pipeline without what the kernels do not use (see
    :func:`lean_pipeline`)."""

    ssa = True

    def compile_extra(self, func):
        # the source is rewritten here, when numba compiles: a start whose code comes from
        # numba's cache neither parses the kernels' files nor rewrites them
        from ._lean_ops import lean_ops  # (which imports this module)

        return super().compile_extra(lean_ops(func, ssa=self.ssa))

    def define_pipelines(self):
        pm = PassManager("amm_lean")
        pm.add_pass(_untyped.TranslateByteCode, "analyzing bytecode")
        pm.add_pass(_untyped.FixupArgs, "fix up args")
        pm.add_pass(_untyped.IRProcessing, "processing IR")
        pm.add_pass(_untyped.InlineInlinables, "inline inlinable functions")
        if self.ssa:
            pm.add_pass(_untyped.ReconstructSSA, "ssa")
        pm.add_pass(_typed.NopythonTypeInference, "nopython frontend")
        if self.ssa:
            pm.add_pass(_typed.PreLowerStripPhis, "remove phis nodes")
        pm.add_pass(_typed.InlineOverloads, "inline overloaded functions")
        pm.add_pass(_typed.NoPythonSupportedFeatureValidation, "validate features")
        pm.add_pass(_typed.AnnotateTypes, "annotate types")
        pm.add_pass(_typed.NativeLowering, "native lowering")
        pm.add_pass(_typed.NoPythonBackend, "nopython mode backend")
        pm.finalize()
        return [pm]


class _LeanCompilerWithoutSSA(_LeanCompiler):
    ssa = False


def lean_pipeline(ssa: bool = True) -> type:
    """numba's nopython pipeline (a ``pipeline_class``) for a function compiled without
    reference counting, less the passes for what such a function does not contain; it
    rewrites the function (:func:`lean_ops`) when it compiles it, so a start that loads the
    code from numba's cache does not.

    Left out, with what they cost the cold start of every maneuver path (all compiled
    functions together, docs/guide/performance.md): the closure inliner (no closures,
    comprehensions or ``make_function`` here; it reruns numba's post-processor and a scope
    fix-up over every block, 0.23 s) and the legalization that adds ``del`` statements
    (they release references, and there are none to release: 0.12 s, and less to lower);
    with ``ssa=False`` also numba's SSA reconstruction and the removal of its phi nodes
    (0.35 + 0.13 s in all, the share of the SSA-free functions). Without SSA, numba's typing
    gives a variable one type for all its assignments in different blocks (an int and a
    float: a float), so ``ssa=False`` is for functions whose variables each keep one type;
    one used as an index or a loop bound after a float was assigned to it fails to compile.
    The kernels' machine code came out instruction for instruction the same (compared
    function by function).

    The rewrites (``no_rewrites``) and the passes for what the kernels do not use (``with``
    contexts, ``literally``, ``literal_unroll``, dynamic raises, parfors) are off as in
    numba's pipeline with these options."""
    return _LeanCompiler if ssa else _LeanCompilerWithoutSSA
