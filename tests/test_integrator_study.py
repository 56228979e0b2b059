"""The integrator study's reading at equal tip error (compare.studies.integrators): pure
logic on given runs, no timing."""

from __future__ import annotations

import math

from compare.studies.integrators import StiffRun, cheapest, target_ratios

RUNS = [
    StiffRun("DOP853, simplified n = 5", 1e-6, 1e-7, 100, 0.002),
    StiffRun("DOP853, simplified n = 5", 1e-8, 1e-9, 200, 0.004),
    StiffRun("exponential, simplified n = 5", 1e-8, 8e-9, 150, 0.003),
    StiffRun("exponential, simplified n = 40", 1e-7, 9e-8, 150, 0.010),
    StiffRun("exponential, simplified n = 40", 1e-8, 1e-8, 160, 0.020),
    StiffRun("exponential, full n = 5", 1e-7, 5e-9, 800, 0.030),
]


def test_cheapest_meets_the_level_and_is_the_fastest():
    assert cheapest(RUNS, ("DOP853, simplified n = 5",), 1e-6).wall_s == 0.002
    assert cheapest(RUNS, ("DOP853, simplified n = 5",), 1e-8).wall_s == 0.004
    both = ("DOP853, simplified n = 5", "exponential, simplified n = 5")
    assert cheapest(RUNS, both, 1e-8).family == "exponential, simplified n = 5"
    assert cheapest(RUNS, both, 1e-10) is None


def test_ratios_at_each_level():
    rows = {(level, name): ratio for level, name, _, _, ratio in target_ratios(RUNS)}
    # 1e-7 m: n = 40 at 10 ms; the fastest n = 5 meeting it is DOP853 at rtol 1e-6 (1e-7 m,
    # 2 ms); at 1e-8 m DOP853 needs rtol 1e-8 (4 ms) and the exponential n = 5 run is faster
    assert rows[1e-7, "n = 40 / n = 5 (vs fastest n = 5)"] == 0.010 / 0.002
    assert rows[1e-8, "n = 40 / n = 5 (vs fastest n = 5)"] == 0.020 / 0.003
    assert rows[1e-8, "n = 40 / n = 5 (vs DOP853 n = 5)"] == 0.020 / 0.004
    assert rows[1e-8, "full / simplified (vs fastest n = 5)"] == 0.030 / 0.003


def test_a_family_that_meets_nothing_gives_nan():
    runs = [r for r in RUNS if "full" not in r.family]
    rows = {(level, name): ratio for level, name, _, _, ratio in target_ratios(runs)}
    assert math.isnan(rows[1e-6, "full / simplified (vs fastest n = 5)"])
