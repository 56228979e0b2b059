"""The kernels' cheaper compile: numba's pipeline without SSA, the rewrites it needs, and the
kernels in pure Python (NUMBA_DISABLE_JIT=1) computing what the compiled kernels compute."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numba as nb
import numpy as np
import pytest
from numba.core.errors import TypingError

from amm import compiled, kernels
from amm._lean_ops import lean_ops
from amm._lean_pipeline import lean_pipeline

_FIRST, _SECOND = 3, 7  # module constants: numba types a global int as its literal


def _squares(x, out):
    for i in range(x.shape[0]):
        out[i] = x[i] ** 2


def test_a_square_is_what_numbas_power_of_two_computes_bit_for_bit():
    # the rewrite turns x ** 2 into x * x (numba's power would compile a function of its own)
    assert "_amm_square" in lean_ops(_squares).__code__.co_names
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.standard_normal(200) * 10.0 ** rng.integers(-300, 300, 200),
                        [0.0, -0.0, 5e-324, -2.2e-308, 1.4e154, 1.5e154, 1e300, np.inf,
                         -np.inf, np.nan]])
    signature = nb.void(nb.float64[::1], nb.float64[::1])
    expected, lean = np.empty_like(x), np.empty_like(x)
    nb.njit(signature, error_model="numpy")(_squares)(x, expected)
    nb.njit(signature, error_model="numpy")(lean_ops(_squares))(x, lean)
    np.testing.assert_array_equal(lean.view(np.int64), expected.view(np.int64))
    assert np.isinf(lean[x.size - 4])  # 1e300² overflows as numba's does


def _integer_square(n):
    total = 0
    for i in range(n):
        total += i ** 2
    return total


def test_a_square_of_an_integer_stays_an_integer():
    function = nb.njit(nb.int64(nb.int64))(lean_ops(_integer_square))
    assert function(10) == 285


def _status(count, limit):
    status = _FIRST
    step = 0
    while step < count:
        if step >= limit:
            status = _SECOND
            break
        step += 1
    row = _SECOND if status == _FIRST else _FIRST
    return status * 10 + row


def _changes_type(a, flag):
    k = 0.5
    if flag:
        k = 1  # another block: without SSA the same variable, float64, an index it cannot be
        return a[k]
    return a[0] * k


def _lean(signature, ssa: bool):
    # kernels.jit's options, without its cache (a test's function is compiled afresh)
    options = dict(error_model="numpy", no_rewrites=True, _nrt=False,
                   pipeline_class=lean_pipeline(ssa))
    return nb.njit(signature, **options)


def test_without_ssa_module_constants_are_values_and_a_type_change_fails_loudly():
    status = _lean(nb.int64(nb.int64, nb.int64), ssa=False)(_status)
    assert status(5, 10) == 37 and status(5, 2) == 73
    (result,) = status.overloads.values()
    # the pipeline ran neither numba's SSA reconstruction nor its closure inliner, nor the
    # legalization that adds del statements
    passes = {name for times in result.metadata["pipeline_times"].values() for name in times}
    assert any("type_inference" in p for p in passes)
    assert not {p for p in passes if "ssa" in p or "closure" in p or "legaliz" in p}
    vector = nb.float64(nb.float64[::1], nb.boolean)
    with pytest.raises(TypingError):
        _lean(vector, ssa=False)(_changes_type)
    # with SSA (numba's own) the same function compiles
    assert _lean(vector, ssa=True)(_changes_type)(np.array([2.0, 3.0]), True) == 3.0


def test_the_integrator_and_the_kernels_are_compiled_without_ssa():
    for function in (compiled.integrate, compiled._to_assumed, kernels._modal,
                     kernels._simplified, kernels._full, kernels._quasi_static, kernels.rhs):
        assert function._compiler.pipeline_class is lean_pipeline(ssa=False)


_RUNS = """
import json, sys
import amm
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import simulate
out = []
for maneuver in (TorqueSlew(300.0, 15.0), SpinUp(1.0, 20.0)):
    for options in ({}, {"coordinates": "assumed"}, {"modes": 12, "method": "exponential"},
                    {"full": True, "method": "compiled", "t_end_s": 0.05},
                    {"full": True, "method": "exponential", "t_end_s": 0.05}):
        options = {"t_end_s": 0.5, **options}
        run = simulate(amm.PAPER_SATELLITE, maneuver, "foam", samples=5, **options)
        out.append([run.steps, run.rejected, run.evaluations, run.q2.tolist(),
                    run.tip_deflection_m.tolist()])
print(json.dumps(out))
"""


def _fly(env: dict) -> list:
    done = subprocess.run([sys.executable, "-c", _RUNS], env=env, capture_output=True,
                          text=True, timeout=600, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_kernels_in_pure_python_compute_what_the_compiled_ones_do(tmp_path):
    # NUMBA_DISABLE_JIT=1 runs every kernel and both integrators as Python (to step through
    # them): the same operations in the same order, so the same bits and the same steps
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    python = _fly(dict(env, NUMBA_DISABLE_JIT="1"))
    jitted = _fly(dict(env, NUMBA_CACHE_DIR=str(tmp_path)))
    assert len(python) == len(jitted) == 10
    for a, b in zip(python, jitted, strict=True):
        assert a[:3] == b[:3]  # steps, rejected steps, evaluations
        assert a[3] == b[3] and a[4] == b[4]
