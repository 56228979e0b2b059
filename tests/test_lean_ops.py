"""amm._lean_ops: the rewritten kernels compute what numba's own subscripts and operators do."""

import math

import numba as nb
import numpy as np
import pytest

from amm._lean_ops import lean_ops

_MAT = nb.float64[:, ::1]


def _mixed(a, b, out, n, x):
    # subscripts (element, view, tuple entry), aug-assignment, tuple targets, min/max, int and
    # float arithmetic and comparisons, int / int (resolved as numba resolves it)
    rows = a.shape[0]
    first = a[0]
    total = 0.0
    count = 0
    for i in range(n):
        out[0, i] = a[1, i] * x - first[i] / 3.0
        out[1, i] += 2 * i + 1
        out[2, i], out[3, i] = max(a[0, i], b[i]), min(a[1, i], x)
        total += out[0, i] if a[0, i] >= b[i] else -out[0, i]
        if i != 1 and i < n - 1:
            count += 1
    return total + count / 2 + rows - (count > 2) * 0.5


def _compiled(function, rewrite):
    signature = nb.float64(_MAT, nb.float64[::1], _MAT, nb.int64, nb.float64)
    source = lean_ops(function) if rewrite else function
    return nb.njit(signature, error_model="numpy")(source)


def test_rewritten_function_computes_what_numba_computes():
    rng = np.random.default_rng(3)
    a = rng.standard_normal((2, 6))
    b = rng.standard_normal(6)
    a[0, 2] = b[2] = np.nan  # max/min of a NaN: Python's choice, as numba makes it
    a[1, 4] = 0.25
    results = []
    for rewrite in (False, True):
        out = np.ones((4, 6))
        value = _compiled(_mixed, rewrite)(a, b, out, 6, 0.25)
        results.append((value, out))
    (plain, plain_out), (lean, lean_out) = results
    names = lean_ops(_mixed).__code__.co_names
    assert {"_amm_get2", "_amm_get1", "_amm_set2", "_amm_mul", "_amm_lt", "_amm_max"} <= set(names)
    assert lean == plain or (math.isnan(lean) and math.isnan(plain))
    np.testing.assert_array_equal(lean_out, plain_out)  # NaN where numba has NaN


def test_a_negative_literal_index_is_refused():
    def last(a):
        return a[-1]

    with pytest.raises(ValueError, match="negative index"):
        lean_ops(last)


def test_blocks_are_disjoint_views_of_one_buffer_with_their_shapes():
    from amm._lean_ops import block, blocks

    @nb.njit(nb.float64(nb.float64[::1], nb.int64[:, ::1]))
    def fill(buffer, layout):
        first, second, third = block(buffer, layout, 0, 1), block(buffer, layout, 1, 2), \
            block(buffer, layout, 2, 3)
        for i in range(first.shape[0]):
            first[i] = 1.0 + i
        for i in range(second.shape[0]):
            for j in range(second.shape[1]):
                second[i, j] = 10.0 * (i + 1) + j
        third[1, 2, 3] = 7.0
        return float(third.shape[0] * 100 + third.shape[1] * 10 + third.shape[2])

    shapes = [(3,), (2, 5), (2, 3, 4)]
    buffer, layout = blocks(shapes)
    assert fill(buffer, layout) == 234.0
    views = [buffer[start:start + int(np.prod(shape))].reshape(shape)
             for start, shape in zip(layout[:, 0], shapes, strict=True)]
    np.testing.assert_array_equal(views[0], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(views[1], 10.0 * np.arange(1, 3)[:, None] + np.arange(5))
    assert views[2][1, 2, 3] == 7.0 and np.count_nonzero(views[2]) == 1
    assert buffer.ctypes.data % 64 == 0 and np.all(layout[:, 0] % 8 == 0)
    assert np.count_nonzero(buffer) == 3 + 10 + 1  # nothing written outside the blocks
