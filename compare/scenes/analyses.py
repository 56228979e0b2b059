"""The ``[[analysis]]`` tables of a scene file: one parser per kind, keys checked by name."""

from __future__ import annotations

import math

from compare.scenes.beam_scene import Scene, SceneError
from compare.scenes.case import (
    MIN_T_END_S,
    Accuracy,
    Analysis,
    Campbell,
    CriticalSpeed,
    Frequencies,
    SpinUpRun,
    StateSpace,
    TorqueSlewRun,
)

__all__ = ["parse_analysis", "MAX_COUNT", "MAX_POINTS"]

MAX_COUNT = 20
"""Most modes one analysis may ask for."""

MAX_POINTS = 2001
"""Most speeds one Campbell sweep may ask for."""

_RPM = 2 * math.pi / 60
_MODELS = ("natural", "tlam", "foam")
_COMMON = ("kind", "name")
MAX_NAME_BYTES = 200
"""Longest analysis name: ``flexsat run`` writes ``NAME.json``, and a file name has 255 bytes."""
_SPECTRAL = ("planes", "count", "model", "rtol", "hub")
_KEYS = {
    "frequencies": _COMMON + _SPECTRAL + ("speeds_rad_s", "speeds_rpm"),
    "campbell": _COMMON + _SPECTRAL + ("speeds_rad_s", "speeds_rpm", "omega_max_rad_s",
                                       "rpm_max", "points"),
    "critical-speed": _COMMON + ("planes", "model", "rtol", "hub"),
    "spin-up": _COMMON + ("final_rate_rad_s", "final_rpm", "duration_s", "t_end_s", "model",
                          "atol_tip_m"),
    "torque-slew": _COMMON + ("peak_torque_n_m", "period_s", "t_end_s", "model", "atol_tip_m"),
    "state-space": _COMMON + ("omega_rad_s", "model", "count", "rtol", "damping", "outputs"),
}


def parse_analysis(table: dict, index: int, where: str, scene: Scene, rotation: str,
                   accuracy: Accuracy) -> Analysis:
    """One validated analysis; ``where`` (``file: [[analysis]] i (kind)``) prefixes errors."""
    from compare.scenes.parse import RTOL_RANGE, check_keys, number

    kind = table["kind"]
    check_keys(table, _KEYS[kind], f"{where.rsplit(' [[', 1)[0]} [[analysis]] {index}")
    name = table.get("name", f"{index}-{kind}")
    if not isinstance(name, str) or not name or not all(c.isalnum() or c in "-_" for c in name):
        raise SceneError(f"{where} name must be letters, digits, '-' or '_', got {name!r}")
    if len(name.encode()) > MAX_NAME_BYTES:  # `flexsat run` writes NAME.json
        raise SceneError(f"{where} name must be at most {MAX_NAME_BYTES} bytes (it names a "
                         f"file), got {len(name.encode())}")

    def tolerance(key: str, default: float, low: float, high: float) -> float:
        return number(table, key, where, low=low, high=high) if key in table else default

    def choice(key: str, allowed: tuple[str, ...], default: str) -> str:
        value = table.get(key, default)
        if value not in allowed:
            raise SceneError(f"{where} {key} must be one of {allowed}, got {value!r}")
        return value

    if kind in ("spin-up", "torque-slew"):
        model = choice("model", ("foam", "tlam"), "foam")
        atol = tolerance("atol_tip_m", accuracy.atol_tip_m, 1e-12, scene.length)
        if kind == "spin-up":
            rate = _one_of(table, where, "final_rate_rad_s", "final_rpm", required=True)
            duration = number(table, "duration_s", where, low=MIN_T_END_S) \
                if "duration_s" in table else 20.0
            t_end = _end(table, where, duration)
            return SpinUpRun(name, rate, duration, t_end, model, atol)
        if scene.hub_inertia is None:
            raise SceneError(f"{where} needs [hub] inertia (kg·m², > 0): the torque turns a "
                             "free hub")
        for key in ("peak_torque_n_m", "period_s"):
            if key not in table:
                raise SceneError(f"{where} missing key {key}")
        torque = number(table, "peak_torque_n_m", where)
        period = number(table, "period_s", where, low=MIN_T_END_S)
        return TorqueSlewRun(name, torque, period, _end(table, where, period), model, atol)

    rtol = tolerance("rtol", accuracy.rtol, *RTOL_RANGE)
    if kind == "state-space":
        return _state_space(table, where, scene, name, rtol, choice("model", _MODELS, "foam"))
    planes = _planes(table, where, scene.plane)
    hub = choice("hub", ("prescribed", "free"), rotation)
    if hub == "free" and scene.hub_inertia is None:
        raise SceneError(f'{where} hub = "free" needs [hub] inertia (kg·m², > 0)')
    if kind == "critical-speed":
        return CriticalSpeed(name, planes, choice("model", _MODELS, "tlam"), rtol, hub)
    model = choice("model", _MODELS, "foam")
    count = 5
    if "count" in table:
        count = table["count"]
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_COUNT:
            raise SceneError(f"{where} count must be an integer in [1, {MAX_COUNT}], "
                             f"got {count!r}")
    if kind == "frequencies":
        speeds = _speed_list(table, where, required=False) or (0.0,)
        return Frequencies(name, speeds, planes, count, model, rtol, hub)
    return Campbell(name, _sweep(table, where), planes, count, model, rtol, hub)


def _state_space(table: dict, where: str, scene: Scene, name: str, rtol: float,
                 model: str) -> StateSpace:
    from compare.scenes.parse import number

    if scene.hub_inertia is None:
        raise SceneError(f"{where} needs [hub] inertia (kg·m², > 0): the plant's hub is free")
    omega = number(table, "omega_rad_s", where) if "omega_rad_s" in table else 0.0
    count = table.get("count", 5)
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_COUNT:
        raise SceneError(f"{where} count must be an integer in [1, {MAX_COUNT}], got {count!r}")
    damping = table.get("damping", 0.0)
    values = damping if isinstance(damping, list) else [damping]
    ratios = []
    for k, value in enumerate(values):
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not 0 <= value < 1:
            entry = f" entry {k + 1}" if isinstance(damping, list) else ""
            raise SceneError(f"{where} damping{entry} must be a number in [0, 1), "
                             f"got {value!r}")
        ratios.append(float(value))
    outputs = table.get("outputs")
    if outputs is not None:
        if not isinstance(outputs, list) or not outputs \
                or not all(isinstance(o, str) for o in outputs):
            raise SceneError(f"{where} outputs must be a list of output names, got {outputs!r}")
        from compare.plant.plant import check_outputs

        try:
            check_outputs(outputs, full=True)
        except ValueError as exc:
            raise SceneError(f"{where} outputs: {exc}") from None
    return StateSpace(name, omega, model, count, rtol, tuple(ratios),
                      None if outputs is None else tuple(outputs))


def _end(table: dict, where: str, maneuver_s: float) -> float:
    """``t_end_s``, by default three maneuver durations (the paper: 20 s spin-up, 60 s run)."""
    from compare.scenes.parse import number

    if "t_end_s" not in table:
        return 3.0 * maneuver_s
    return number(table, "t_end_s", where, low=MIN_T_END_S)


def _one_of(table: dict, where: str, rad_key: str, rpm_key: str, required: bool) -> float | None:
    from compare.scenes.parse import number

    if rad_key in table and rpm_key in table:
        raise SceneError(f"{where} give {rad_key} or {rpm_key}, not both")
    if rad_key in table:
        return number(table, rad_key, where)
    if rpm_key in table:
        return number(table, rpm_key, where) * _RPM
    if required:
        raise SceneError(f"{where} missing key {rad_key} (or {rpm_key})")
    return None


def _planes(table: dict, where: str, default: str) -> tuple[str, ...]:
    planes = table.get("planes", [default])
    if not isinstance(planes, list) or not planes:
        raise SceneError(f"{where} planes must be a non-empty list of \"in\"/\"out\", "
                         f"got {planes!r}")
    for plane in planes:
        if plane not in ("in", "out"):
            raise SceneError(f"{where} planes entries must be \"in\" or \"out\", got {plane!r}")
    if len(set(planes)) != len(planes):
        raise SceneError(f"{where} planes lists a plane twice: {planes!r}")
    return tuple(planes)


def _speed_list(table: dict, where: str, required: bool) -> tuple[float, ...] | None:
    from compare.scenes.parse import number

    keys = [k for k in ("speeds_rad_s", "speeds_rpm") if k in table]
    if len(keys) > 1:
        raise SceneError(f"{where} give speeds_rad_s or speeds_rpm, not both")
    if not keys:
        return None
    key = keys[0]
    values = table[key]
    if not isinstance(values, list) or not values or len(values) > MAX_POINTS:
        raise SceneError(f"{where} {key} must be a list of 1 to {MAX_POINTS} numbers, "
                         f"got {values!r}")
    scale = _RPM if key == "speeds_rpm" else 1.0
    return tuple(number({key: v}, key, where, low=0.0) * scale for v in values)


def _sweep(table: dict, where: str) -> tuple[float, ...]:
    """Campbell speeds: a list, or ``omega_max_rad_s``/``rpm_max`` with ``points``."""
    from compare.scenes.parse import number

    listed = _speed_list(table, where, required=False)
    top = _one_of(table, where, "omega_max_rad_s", "rpm_max", required=False)
    if listed is not None and (top is not None or "points" in table):
        raise SceneError(f"{where} give a speed list or a range (omega_max_rad_s/rpm_max and "
                         "points), not both")
    if listed is not None:
        if len(listed) < 2:
            raise SceneError(f"{where} a Campbell sweep needs at least 2 speeds")
        return tuple(sorted(listed))
    if top is None:
        raise SceneError(f"{where} missing key omega_max_rad_s (or rpm_max, or speeds_rad_s)")
    if top <= 0:
        raise SceneError(f"{where} the sweep's top speed must be > 0, got {top!r}")
    points = table.get("points", 21)
    if isinstance(points, bool) or not isinstance(points, int) or not 2 <= points <= MAX_POINTS:
        raise SceneError(f"{where} points must be an integer in [2, {MAX_POINTS}], "
                         f"got {points!r}")
    _ = number
    return tuple(top * k / (points - 1) for k in range(points))
