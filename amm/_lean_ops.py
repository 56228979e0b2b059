"""The kernels' element access and scalar operators, rewritten to be cheaper for numba to compile.

numba types ``a[i, j]`` by trying every ``getitem`` implementation it knows (strings, typed
lists and dicts, literal lists, …, then arrays) and lowers it to ~55 LLVM instructions (a copy
of the whole array structure, the negative-index wraparound of each index, the strides), which
LLVM then has to clean up again. A binary operator on two floats is typed by trying, among
others, numpy's ufunc rules (which resolve a ufunc loop before finding no array), and its
lowering types it again up to four times. :func:`lean_ops` rewrites a compiled function's
source, before numba sees it, so that

- element subscripts of C-contiguous arrays (non-negative integer indices, as the kernels
  use) are intrinsics doing a multiply-add per index, a subscript with fewer indices than
  dimensions a view (``prop[0]`` of a 3-D array is its first 2-D block), a tuple's entry at
  a constant position (``a.shape[1]``) read directly;
- ``+ - * /`` and the six comparisons are intrinsics that, for float64 and int64 operands,
  call numba's own lowering of the operator on the type its typing picks (anything else is
  resolved as numba resolves it);
- two-argument ``min``/``max`` are numba's own code for them, without compiling the overload;
- ``x ** 2`` of a float is ``x * x`` (what numba's power computes), without compiling numba's
  integer-power function.

Measured (docs/guide/performance.md): 6.9 → 5.7 s of CPU for the cold start of every
maneuver path, the samples of every path bit-identical, the speed per call unchanged.

The intrinsics and the pipeline the kernels compile through are :mod:`amm._lean_pipeline`'s.

What changes against numpy indexing, on purpose: no wraparound (``a[-1]`` would read before
the array: the rewrite refuses a negative literal) and no bounds check even under
``NUMBA_BOUNDSCHECK=1``; slices are left to numba. numba's cache does not see this module:
after editing it, clear the caches (``NUMBA_CACHE_DIR`` or the ``__pycache__`` folders).
"""

from __future__ import annotations

import ast
import inspect
import linecache
import math
import operator

import numpy as np
from numba.core import types
from numba.core.imputils import impl_ret_borrowed
from numba.core.typing.templates import signature as signature_of
from numba.cpython.builtins import do_minmax
from numba.np.arrayobj import make_array, populate_array

from ._lean_pipeline import intrinsic

__all__ = ["lean_ops", "block", "blocks"]

_MAX_DIMENSIONS = 4
_ALIGN = 8  # float64 entries in 64 bytes


def _accepts(array, indices) -> bool:
    return (isinstance(array, types.Array) and array.layout == "C"
            and 0 < len(indices) <= array.ndim
            and all(isinstance(i, types.Integer) for i in indices))


class _Fields:
    """The fields of an array value the intrinsics use, read from the value itself (numba's
    array proxy stores the whole structure to the stack first: more to lower and for LLVM
    to clean up)."""

    __slots__ = ("data", "shape", "meminfo", "parent")

    def __init__(self, context, builder, arraytype, value):
        model = context.data_model_manager[arraytype]

        def field(name):
            return builder.extract_value(value, model.get_field_position(name))

        self.data, self.meminfo, self.parent = field("data"), field("meminfo"), field("parent")
        position = model.get_field_position("shape")
        self.shape = [builder.extract_value(value, [position, axis])
                      for axis in range(arraytype.ndim)]


def _pointer(context, builder, arraytype, array, indextypes, indices):
    """Address of a[indices] (a C-contiguous, every index in range) and the array's fields."""
    fields = _Fields(context, builder, arraytype, array)
    shape = fields.shape
    flat = None
    for axis, (value, kind) in enumerate(zip(indices, indextypes, strict=True)):
        value = context.cast(builder, value, kind, types.intp)
        flat = value if flat is None else builder.add(builder.mul(flat, shape[axis]), value)
    count = len(indices)
    for axis in range(count, arraytype.ndim):
        flat = builder.mul(flat, shape[axis])  # a view: the block's first element
    return builder.gep(fields.data, [flat]), fields, shape


def _view(context, builder, signature, fields, shape, pointer):
    count = signature.args[0].ndim - signature.return_type.ndim
    return _strided(context, builder, signature.return_type, pointer, shape[count:], fields)


def _strided(context, builder, viewtype, pointer, shape, owner):
    """A C-contiguous array of ``viewtype`` at ``pointer`` with ``shape``, owned by ``owner``."""
    view = make_array(viewtype)(context, builder)
    itemsize = context.get_constant(types.intp, context.get_abi_sizeof(
        context.get_data_type(viewtype.dtype)))
    strides = []
    stride = itemsize
    for extent in reversed(shape):
        strides.insert(0, stride)
        stride = builder.mul(stride, extent)
    populate_array(view, data=pointer, shape=list(shape), strides=strides, itemsize=itemsize,
                   meminfo=owner.meminfo, parent=owner.parent)
    # a new reference to the owner's memory where numba counts references (a no-op in the
    # kernels, compiled without)
    return impl_ret_borrowed(context, builder, viewtype, view._getvalue())


def _python_block(buffer, layout, index, ndim):
    start, *extents = (int(v) for v in layout[index])
    shape = tuple(extents[:ndim])
    return buffer[start:start + math.prod(shape)].reshape(shape)


@intrinsic(python=_python_block)
def block(typingctx, buffer, layout, index, ndim):
    """Block ``index`` of the 1-D C-contiguous ``buffer`` as a C-contiguous ``ndim``-D array
    (a view): ``layout[index]`` = (start, extent 0, extent 1, …), as :func:`blocks` lays
    them out. One array argument instead of many: numba's Python wrapper of a function
    unboxes each array argument with its own error path (~5 ms of compile each)."""
    if not (isinstance(buffer, types.Array) and buffer.ndim == 1 and buffer.layout == "C"
            and isinstance(layout, types.Array) and layout.ndim == 2
            and layout.layout == "C" and isinstance(layout.dtype, types.Integer)
            and isinstance(index, types.Integer) and isinstance(ndim, types.IntegerLiteral)):
        return None
    count = ndim.literal_value
    result = buffer.copy(ndim=count, layout="C")

    def codegen(context, builder, signature, args):
        owner = _Fields(context, builder, signature.args[0], args[0])
        table = _Fields(context, builder, signature.args[1], args[1])
        row = builder.mul(context.cast(builder, args[2], signature.args[2], types.intp),
                          table.shape[1])

        def entry(column):
            pointer = builder.gep(table.data, [builder.add(
                row, context.get_constant(types.intp, column))])
            return context.cast(builder, builder.load(pointer), signature.args[1].dtype,
                                types.intp)

        shape = [entry(1 + axis) for axis in range(count)]
        pointer = builder.gep(owner.data, [entry(0)])
        return _strided(context, builder, signature.return_type, pointer, shape, owner)

    return result(buffer, layout, index, ndim), codegen


def blocks(shapes) -> tuple[np.ndarray, np.ndarray]:
    """One zero buffer for arrays of the given ``shapes`` (at most 4-D) and its layout for
    :func:`block`: row k = (start, extents of shape k, 1 for the axes it lacks)."""
    rows = []
    start = 0
    for shape in shapes:
        rows.append((start, *shape) + (1,) * (_MAX_DIMENSIONS - len(shape)))
        # every block on a 64-byte boundary (a cache line): the vectorized loops see their
        # arrays at least as aligned as separately allocated ones
        start += -(-math.prod(shape) // _ALIGN) * _ALIGN
    raw = np.zeros(start + _ALIGN)
    skip = (-raw.ctypes.data // raw.itemsize) % _ALIGN
    return raw[skip:skip + max(start, 1)], np.array(rows, dtype=np.int64)


def _getter(count: int):
    def typer(typingctx, array, *indices):
        if (count == 1 and isinstance(array, types.UniTuple)
                and isinstance(indices[0], types.IntegerLiteral)):
            # a.shape[1]: the tuple's entry (numba's own getitem compiles an overload for it)
            position = indices[0].literal_value

            def entry(context, builder, signature, args):
                return builder.extract_value(args[0], position)

            return array.dtype(array, indices[0]), entry
        if len(indices) != count or not _accepts(array, indices):
            return None
        if count == array.ndim:
            result = array.dtype
        else:
            result = array.copy(ndim=array.ndim - count, layout="C")

        def codegen(context, builder, signature, args):
            pointer, ary, shape = _pointer(context, builder, signature.args[0], args[0],
                                           signature.args[1:], args[1:])
            if count == signature.args[0].ndim:
                return builder.load(pointer)
            return _view(context, builder, signature, ary, shape, pointer)

        return result(array, *indices), codegen

    return _intrinsic(typer, ["array"] + [f"i{k}" for k in range(count)], f"get{count}")


def _setter(count: int):
    def typer(typingctx, array, *rest):
        indices, value = rest[:-1], rest[-1]
        if (len(indices) != count or not _accepts(array, indices) or count != array.ndim
                or not array.mutable or typingctx.can_convert(value, array.dtype) is None):
            return None

        def codegen(context, builder, signature, args):
            pointer, _, _ = _pointer(context, builder, signature.args[0], args[0],
                                     signature.args[1:-1], args[1:-1])
            value = context.cast(builder, args[-1], signature.args[-1], signature.args[0].dtype)
            builder.store(value, pointer)
            return context.get_dummy_value()

        return types.void(array, *indices, value), codegen

    return _intrinsic(typer, ["array"] + [f"i{k}" for k in range(count)] + ["value"],
                      f"set{count}")


def _intrinsic(typer, names, name):
    # numba folds an intrinsic's arguments by its Python signature: one parameter each
    parameters = [inspect.Parameter(p, inspect.Parameter.POSITIONAL_OR_KEYWORD)
                  for p in ["typingctx", *names]]
    typer.__signature__ = inspect.Signature(parameters)
    typer.__name__ = name
    return intrinsic(typer)


def _extremum(compare, name):
    def typer(typingctx, first, second):
        if not (isinstance(first, types.Number) and isinstance(second, types.Number)):
            return None
        result = typingctx.unify_types(first, second)

        def codegen(context, builder, signature, args):
            return do_minmax(context, builder, list(signature.args), list(args), compare)

        return result(first, second), codegen

    return _intrinsic(typer, ["first", "second"], name)


_FAST = (types.float64, types.int64)


def _operator(op, name, comparison: bool):
    """``op(left, right)``: for float64 and int64 operands numba's own lowering of the operator
    on the unified type (what its typing picks for them), without its search of every
    implementation of the operator (numba's lowering of a binary operator searches again,
    up to four times); anything else resolved as numba resolves it."""

    def typer(typingctx, left, right):
        fast = left in _FAST and right in _FAST and (
            op is not operator.truediv or left == right == types.float64)
        if fast:
            common = typingctx.unify_types(left, right)
            operands, result, key = (common, common), (types.boolean if comparison else common), op
        else:
            signature = typingctx.resolve_function_type(op, (left, right), {})
            if signature is None:
                return None
            operands, result = signature.args, signature.return_type
            key = typingctx.resolve_value_type(op)

        def codegen(context, builder, signature, args):
            impl = context.get_function(key, signature_of(result, *operands))
            values = [context.cast(builder, v, t, o)
                      for v, t, o in zip(args, signature.args, operands, strict=True)]
            return impl(builder, values)

        return result(left, right), codegen

    return _intrinsic(typer, ["left", "right"], name)


def _square_typer(typingctx, value):
    """``value ** 2``: for a float64 ``value * value``, what numba's power of a float by the
    integer 2 computes (its loop multiplies 1.0 by value², exactly value²), without compiling
    numba's integer-power function (a whole compile of its own, ~0.1 s of the first kernel
    that squares); anything else resolved as numba resolves ``value ** 2``."""
    two = types.literal(2)
    if value == types.float64:
        operands, result, key = (value, value), value, operator.mul
    else:
        signature = typingctx.resolve_function_type(operator.pow, (value, two), {})
        if signature is None:
            return None
        operands, result = signature.args, signature.return_type
        key = typingctx.resolve_value_type(operator.pow)

    def codegen(context, builder, signature, args):
        impl = context.get_function(key, signature_of(result, *operands))
        value = context.cast(builder, args[0], signature.args[0], operands[0])
        if key is operator.mul:
            return impl(builder, [value, value])
        exponent = context.get_constant_generic(builder, operands[1], 2)
        return impl(builder, [value, exponent])

    return result(value), codegen


def _plain_typer(typingctx, value):
    """A module constant as a plain value (an int as int64, not the literal type numba gives
    a global): without SSA (:func:`lean_pipeline`) a variable assigned two global constants
    (``status = STATUS_OK`` … ``status = STATUS_CHUNK``) would be two literal types, which
    numba's typing refuses to unify (it locks a global's type)."""
    result = types.unliteral(value)

    def codegen(context, builder, signature, args):
        return context.cast(builder, args[0], signature.args[0], signature.return_type)

    return result(value), codegen


_ARITHMETIC = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
               ast.Div: operator.truediv}
_COMPARISONS = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt,
                ast.GtE: operator.ge, ast.Eq: operator.eq, ast.NotEq: operator.ne}
_OPERATORS = {kind: (f"_amm_{op.__name__}", op, kind in _COMPARISONS)
              for kind, op in {**_ARITHMETIC, **_COMPARISONS}.items()}

_ACCESS = {f"_amm_get{k}": _getter(k) for k in range(1, _MAX_DIMENSIONS + 1)}
_ACCESS.update({f"_amm_set{k}": _setter(k) for k in range(1, _MAX_DIMENSIONS + 1)})
# min(a, b) and max(a, b) of two numbers: numba's own code for them (Python's choice between
# equal values and NaN kept), without compiling its overload of the builtins
_ACCESS.update(_amm_min=_extremum(operator.lt, "min2"), _amm_max=_extremum(operator.gt, "max2"))
_EXTREMA = {"min": "_amm_min", "max": "_amm_max"}
_ACCESS.update(_amm_square=_intrinsic(_square_typer, ["value"], "square"),
               _amm_plain=_intrinsic(_plain_typer, ["value"], "plain"))
_ACCESS.update({name: _operator(op, name, comparison)
                for name, op, comparison in _OPERATORS.values()})


class _Rewrite(ast.NodeTransformer):
    """``a[i, j]`` → ``_amm_get2(a, i, j)``, ``a[i] = v`` → ``_amm_set1(a, i, v)``,
    ``x * y`` → ``_amm_mul(x, y)``, ``x < y`` → ``_amm_lt(x, y)``, ``min(a, b)`` →
    ``_amm_min(a, b)``, ``a[i] += v`` → ``_amm_set1(a, i, _amm_add(_amm_get1(a, i), v))``
    and ``x += v`` → ``x = _amm_add(x, v)`` (what numba computes for a number),
    ``a[i], b[j] = u, v`` → temporaries first, then the stores in order, ``x ** 2`` →
    ``_amm_square(x)``; with ``constants`` (names of module constants, for a function
    compiled without SSA), ``x = CONSTANT`` → ``x = _amm_plain(CONSTANT)``, also in either
    branch of a conditional expression."""

    def __init__(self, constants=frozenset()):
        self.temporaries = 0
        self.constants = constants

    def _plain(self, node):
        if isinstance(node, ast.Name) and node.id in self.constants:
            return self._call("_amm_plain", [node], node)
        if isinstance(node, ast.IfExp):
            node.body, node.orelse = self._plain(node.body), self._plain(node.orelse)
        return node

    @staticmethod
    def _indices(node: ast.Subscript) -> list[ast.expr] | None:
        index = node.slice
        indices = list(index.elts) if isinstance(index, ast.Tuple) else [index]
        if any(isinstance(i, (ast.Slice, ast.Starred)) for i in indices):
            return None
        for i in indices:
            if (isinstance(i, ast.UnaryOp) and isinstance(i.op, ast.USub)
                    and isinstance(i.operand, ast.Constant)):
                raise ValueError(f"line {i.lineno}: a negative index has no wraparound in "
                                 "the compiled kernels")
        if len(indices) > _MAX_DIMENSIONS:
            return None
        return indices

    @staticmethod
    def _name(name, context, like):
        return ast.copy_location(ast.Name(name, context), like)

    def _call(self, name, args, like):
        return ast.copy_location(ast.Call(self._name(name, ast.Load(), like), args, []), like)

    def _binary(self, kind, left, right, like):
        if (isinstance(kind, ast.Pow) and isinstance(right, ast.Constant)
                and type(right.value) is int and right.value == 2):
            return self._call("_amm_square", [left], like)
        if type(kind) in _OPERATORS:
            return self._call(_OPERATORS[type(kind)][0], [left, right], like)
        return ast.copy_location(ast.BinOp(left, kind, right), like)

    def visit_BinOp(self, node):
        self.generic_visit(node)
        return self._binary(node.op, node.left, node.right, node)

    def visit_Compare(self, node):
        self.generic_visit(node)
        if len(node.ops) != 1 or type(node.ops[0]) not in _OPERATORS:
            return node
        return self._call(_OPERATORS[type(node.ops[0])][0], [node.left, node.comparators[0]],
                          node)

    def visit_Call(self, node):
        self.generic_visit(node)
        if (isinstance(node.func, ast.Name) and node.func.id in _EXTREMA
                and len(node.args) == 2 and not node.keywords
                and not any(isinstance(a, ast.Starred) for a in node.args)):
            return self._call(_EXTREMA[node.func.id], node.args, node)
        return node

    def visit_Subscript(self, node):
        self.generic_visit(node)
        indices = self._indices(node)
        if not isinstance(node.ctx, ast.Load) or indices is None:
            return node
        return self._call(f"_amm_get{len(indices)}", [node.value, *indices], node)

    def _store(self, target, value, like):
        indices = self._indices(target)
        if indices is None:
            return None
        call = self._call(f"_amm_set{len(indices)}", [target.value, *indices, value], like)
        return ast.copy_location(ast.Expr(call), like)

    def visit_Assign(self, node):
        self.generic_visit(node)
        if len(node.targets) != 1:
            return node
        (target,) = node.targets
        if isinstance(target, ast.Name):
            node.value = self._plain(node.value)
        if isinstance(target, ast.Subscript):
            return self._store(target, node.value, node) or node
        if (isinstance(target, ast.Tuple) and isinstance(node.value, ast.Tuple)
                and any(isinstance(t, ast.Subscript) for t in target.elts)
                and len(target.elts) == len(node.value.elts)):
            names = []
            statements = []
            for value in node.value.elts:
                name = f"_amm_value{self.temporaries}"
                self.temporaries += 1
                names.append(name)
                statements.append(ast.copy_location(
                    ast.Assign([self._name(name, ast.Store(), node)], value), node))
            for t, name in zip(target.elts, names, strict=True):
                load = self._name(name, ast.Load(), node)
                if isinstance(t, ast.Subscript):
                    store = self._store(t, load, node)
                    if store is None:
                        return node
                    statements.append(store)
                else:
                    statements.append(ast.copy_location(ast.Assign([t], load), node))
            return statements
        return node

    def visit_AugAssign(self, node):
        self.generic_visit(node)
        if isinstance(node.target, ast.Name):
            if type(node.op) not in _OPERATORS:
                return node
            # x += y of a number: x = x + y, what numba does for an immutable value
            current = self._name(node.target.id, ast.Load(), node)
            value = self._binary(node.op, current, node.value, node)
            return ast.copy_location(
                ast.Assign([self._name(node.target.id, ast.Store(), node)], value), node)
        if not isinstance(node.target, ast.Subscript):
            return node
        indices = self._indices(node.target)
        if indices is None:
            return node
        current = self._call(f"_amm_get{len(indices)}", [node.target.value, *indices], node)
        value = self._binary(node.op, current, node.value, node)
        return self._store(node.target, value, node)


def _code_lines(code) -> int:
    """The last source line of ``code`` and the code objects inside it."""
    last = code.co_firstlineno
    for _, end, _, _ in code.co_positions():
        if end is not None:
            last = max(last, end)
    for constant in code.co_consts:
        if hasattr(constant, "co_positions"):
            last = max(last, _code_lines(constant))
    return last


def _definition(function):
    """The definition of ``function`` (a module-level one) parsed from its own lines of its
    file, its decorators included: parsing each kernel file whole cost ~60 ms of a cold
    start. Whatever this cannot slice (an indented definition, lines that do not parse on
    their own) comes from the whole file."""
    code = function.__code__
    lines = linecache.getlines(code.co_filename)
    first = code.co_firstlineno
    if lines and first <= len(lines) and not lines[first - 1][:1].isspace():
        try:
            tree = ast.parse("".join(lines[first - 1:_code_lines(code)]), code.co_filename)
        except SyntaxError:
            tree = None
        if tree is not None and len(tree.body) == 1 and isinstance(tree.body[0], ast.FunctionDef):
            ast.increment_lineno(tree, first - 1)
            return tree.body[0]
    with open(code.co_filename, encoding="utf-8") as source:
        tree = ast.parse(source.read(), code.co_filename)
    for node in ast.walk(tree):
        if (isinstance(node, ast.FunctionDef)
                and (node.decorator_list[0].lineno if node.decorator_list else node.lineno)
                == first):
            return node
    return None


def lean_ops(function, ssa: bool = True):
    """``function`` with its subscripts and operators rewritten (module docstring), compiled
    from its own file and lines so that numba's cache and its error messages point there.
    Without its source (a frozen install), ``function`` itself. ``ssa=False``: for the
    pipeline without SSA (:func:`lean_pipeline`), module constants assigned to a variable
    are plain values."""
    filename = function.__code__.co_filename
    try:
        definition = _definition(function)
    except (OSError, SyntaxError):
        definition = None
    if definition is None or definition.name != function.__name__:
        return function
    definition.decorator_list = []
    # (every node the rewrite makes has its statement's location)
    constants = frozenset()
    if not ssa:
        local = {node.id for node in ast.walk(definition)
                 if isinstance(node, ast.Name) and not isinstance(node.ctx, ast.Load)}
        local.update(a.arg for a in definition.args.args)
        constants = frozenset(name for name, value in function.__globals__.items()
                              if name not in local and type(value) in (int, bool, float))
    tree = _Rewrite(constants).visit(ast.Module([definition], []))
    namespace = dict(function.__globals__)
    namespace.update(_ACCESS)
    exec(compile(tree, filename, "exec"), namespace)
    rewritten = namespace[function.__name__]
    rewritten.__qualname__ = function.__qualname__
    rewritten.__module__ = function.__module__
    return rewritten
