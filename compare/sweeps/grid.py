"""The sweep grid: ``NAME=start:stop:count`` or ``NAME=v1,v2,...`` values and their product.

The names a sweep may vary are listed in :data:`PARAMETERS`, each mapped onto where it acts:
the structure (a scene field) or the case (the maneuver or the spin). That table is the only
place that knows the scene's field names, so a new scene format changes it and nothing else.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from compare.scenes.case import MIN_T_END_S

__all__ = ["PARAMETERS", "KINDS", "Parameter", "parse_parameter", "grid", "case_defaults",
           "MAX_CASES", "DEFAULT_MAX_CASES", "case_count"]

MAX_CASES = 100_000
"""Cases one sweep takes: its journal, CSV and summary are held in memory at the end."""

DEFAULT_MAX_CASES = 10_000
"""Cases a sweep takes unless ``--max-cases`` allows more (up to :data:`MAX_CASES`). From the
measured cost of a case on one process (``flexsat bench sweep``, docs/guide/sweeps.md): a
40 s torque slew 0.17–1.5 s (quiet machine to load 3 on 2 cores), a 60 s spin-up ~0.35 s,
an AMM frequency case 7–30 ms, an FE one ~70 ms. 10 000 cases are then 0.5–4 h of maneuvers
and 1–12 min of frequencies on one process: beyond it, a typo in a count (``0:5:100000``
for ``0:5:100``) is far likelier than a study, and the sweep is refused before it starts."""

KINDS: tuple[str, ...] = ("torque", "slew", "frequencies")

STRUCTURE_FIELDS: tuple[str, ...] = ("length", "area", "second_moment", "density",
                                     "youngs_modulus", "hub_radius", "tip_mass", "hub_inertia")
"""Scene fields a sweep may vary (SI units, as in the scene file)."""

_CASE_FIELDS: dict[str, tuple[str, ...]] = {
    "torque": ("tau0", "period", "t_end", "modes"),
    "slew": ("wf", "tf", "t_end", "modes"),
    "frequencies": ("omega", "modes", "elements"),
}
INTEGER_PARAMETERS: tuple[str, ...] = ("modes", "elements")
_CASE_RANGES: dict[str, tuple[float, float, str]] = {
    "modes": (1, 200, "in [1, 200]"),             # as flexsat simulate/frequencies --modes
    "elements": (1, 12000, "in [1, 12000]"),      # fem_beam.operators.MAX_ELEMENTS
    "t_end": (MIN_T_END_S, math.inf, f">= {MIN_T_END_S:g} s"),  # the integrators' floor
    "period": (MIN_T_END_S, math.inf, f">= {MIN_T_END_S:g} s"),  # the run is split at T
    "tf": (MIN_T_END_S, math.inf, f">= {MIN_T_END_S:g} s"),
}
"""Case settings refused at parse time, as the single commands refuse them (a structure field
out of its range is one case's error, recorded with its message)."""

PARAMETERS: dict[str, str] = {
    **{name: "structure" for name in STRUCTURE_FIELDS},
    **{name: "case" for names in _CASE_FIELDS.values() for name in names},
}
"""Every name a sweep may vary, mapped to ``"structure"`` (a scene field) or ``"case"``."""


def case_defaults(kind: str) -> dict[str, float | int | None]:
    """The case settings of ``kind`` when a sweep does not vary them (as ``flexsat simulate``
    and ``flexsat frequencies``): ``modes``/``elements`` None, selected per case for the
    tolerance (``atol_tip_m`` in m for maneuvers, ``rtol`` relative for frequencies)."""
    from compare.scenes.case import DEFAULT_ATOL_TIP_M, DEFAULT_RTOL

    if kind == "torque":
        return {"tau0": 300.0, "period": 15.0, "t_end": 40.0, "modes": None,
                "atol_tip_m": DEFAULT_ATOL_TIP_M}
    if kind == "slew":
        return {"wf": 1.0, "tf": 20.0, "t_end": 60.0, "modes": None,
                "atol_tip_m": DEFAULT_ATOL_TIP_M}
    return {"omega": 0.0, "modes": None, "elements": None, "rtol": DEFAULT_RTOL}


@dataclass(frozen=True)
class Parameter:
    """One varied name and its values, in the order given."""

    name: str
    values: tuple[float, ...]


def _number(text: str, option: str) -> float:
    try:
        if "_" in text:  # float("1_0") is 10: digit grouping would hide a typo
            raise ValueError(text)
        value = float(text)
    except ValueError:
        raise ValueError(f"--param {option}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"--param {option}: values must be finite, got {text!r}")
    return value


def parse_parameter(text: str, kind: str) -> Parameter:
    """Read ``NAME=start:stop:count`` (evenly spaced, ends included) or ``NAME=v1,v2,...``.

    Parameters
    ----------
    text : str
        The ``--param`` value.
    kind : {"torque", "slew", "frequencies"}
        What the sweep runs; it decides which case names exist.

    Raises
    ------
    ValueError
        Unknown name (the message lists the allowed ones), bad number, count < 1, or a
        non-integer value for an integer setting.

    Examples
    --------
    >>> parse_parameter("tau0=100:300:3", "torque").values
    (100.0, 200.0, 300.0)
    >>> parse_parameter("modes=3,5", "torque").values
    (3.0, 5.0)
    """
    name, sep, spec = text.partition("=")
    name = name.strip()
    allowed = list(STRUCTURE_FIELDS) + list(_CASE_FIELDS[kind])
    if not sep or not spec.strip():
        raise ValueError(f"--param must be NAME=start:stop:count or NAME=v1,v2,..., got {text!r}")
    if name not in allowed:
        raise ValueError(f"--param {name!r} is not a {kind} sweep parameter "
                         f"(allowed: {', '.join(allowed)})")
    parts = spec.split(":")
    if len(parts) == 3:
        start, stop = _number(parts[0], name), _number(parts[1], name)
        count = _number(parts[2], name)
        if count != int(count) or count < 1:
            raise ValueError(f"--param {name}: count must be an integer >= 1, got {parts[2]!r}")
        if count > MAX_CASES:
            raise ValueError(f"--param {name}: count must be <= {MAX_CASES} (the largest sweep "
                             f"one run takes), got {parts[2]!r}")
        count = int(count)
        if count == 1 and start != stop:
            raise ValueError(f"--param {name}: a count of 1 needs start == stop, got {spec!r}")
        step = (stop - start) / (count - 1) if count > 1 else 0.0
        values = tuple(stop if k == count - 1 else start + k * step for k in range(count))
    elif len(parts) == 1:
        values = tuple(_number(v, name) for v in spec.split(","))
    else:
        raise ValueError(f"--param {name}: use start:stop:count or v1,v2,..., got {spec!r}")
    if name in INTEGER_PARAMETERS and any(v != int(v) for v in values):
        raise ValueError(f"--param {name}: values must be integers, got {spec!r}")
    low, high, what = _CASE_RANGES.get(name, (-math.inf, math.inf, ""))
    bad = [v for v in values if not (low < v <= high if what == "> 0" else low <= v <= high)]
    if bad:
        raise ValueError(f"--param {name}: values must be {what}, got {bad[0]:g}")
    return Parameter(name, values)


def case_count(parameters: list[Parameter]) -> int:
    """Number of grid points: the product of the parameters' value counts."""
    return math.prod(len(p.values) for p in parameters)


def grid(parameters: list[Parameter]) -> list[dict[str, float]]:
    """Every combination of the parameters' values, the last parameter varying fastest.

    Examples
    --------
    >>> grid([Parameter("a", (1.0, 2.0)), Parameter("b", (3.0,))])
    [{'a': 1.0, 'b': 3.0}, {'a': 2.0, 'b': 3.0}]
    """
    names = [p.name for p in parameters]
    if len(set(names)) != len(names):
        raise ValueError(f"--param names must be distinct, got {', '.join(names)}")
    total = case_count(parameters)
    if total > MAX_CASES:
        raise ValueError(f"--param values give {total} cases, more than {MAX_CASES} (the largest "
                         "sweep one run takes): split the sweep")
    return [dict(zip(names, combo, strict=True))
            for combo in itertools.product(*(p.values for p in parameters))]
