"""BLAS threads: bounded inside the small dense eigen-work, restored outside it."""

from __future__ import annotations

import pytest
from threadpoolctl import threadpool_info, threadpool_limits

import amm._threads
import fem_beam._threads
from amm import frequencies_from_matrices, modal_matrices, tlam_critical_speed
from fem_beam.campbell import campbell_on
from fem_beam.full_model import (
    choose_full_elements,
    full_campbell_at,
    full_campbell_on,
    full_critical_speed_on,
)
from fem_beam.gyroscopic import full_frequencies_on
from fem_beam.modal import lowest_modes


def _blas_threads() -> list[int]:
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


@pytest.mark.parametrize("module", [amm._threads, fem_beam._threads])
def test_bound_inside_restored_outside(module):
    with threadpool_limits(2, user_api="blas"):
        outside = _blas_threads()
        if not outside or max(outside) < 2:
            pytest.skip("a single-threaded BLAS: nothing to bound")
        inside = module.bounded_threads(_blas_threads)()
        assert inside and set(inside) == {module.SMALL_PROBLEM_THREADS}
        assert _blas_threads() == outside


# the full model's gyroscopic solves were left out once: on 2 busy cores its NE = 104
# frequencies took 0.8–1.1 s with the default threads against 20 ms on one, a 11-speed Campbell
# sweep 3.7 s against 0.08 s; and the assumed-mode assembly's tall products took the report's
# full-model cross-check from 2.2 to 4.4 s
@pytest.mark.parametrize("function", [lowest_modes, campbell_on, frequencies_from_matrices,
                                      tlam_critical_speed, full_frequencies_on,
                                      choose_full_elements, full_critical_speed_on,
                                      full_campbell_on, full_campbell_at, modal_matrices])
def test_eigen_work_runs_bounded(function):
    assert function.__wrapped__.__name__ == function.__name__
    assert function.__code__.co_name == "bounded"
