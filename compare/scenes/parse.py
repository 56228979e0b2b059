"""Reading scene files: TOML in SI units to a validated :class:`~compare.scenes.case.Case`.

Every refusal is a :class:`SceneError` whose one-line message names the file, the table, the
key (for ``[[beam.sections]]`` and ``[[analysis]]`` also the row, counted from 1) and what is
allowed. The format is documented in docs/guide/scenes.md.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from compare.scenes.analyses import parse_analysis
from compare.scenes.beam_scene import Scene, SceneError, SectionRows, amm_satellite, fe_beam
from compare.scenes.case import (
    ANALYSIS_KINDS,
    DEFAULT_ATOL_TIP_M,
    DEFAULT_RTOL,
    HUB_ROTATIONS,
    Accuracy,
    Analysis,
    Case,
)
from compare.scenes.scales import check_scene_scales

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["load_case", "parse_case", "RTOL_RANGE"]

MAX_SCENE_BYTES = 64 * 2**20
"""Largest scene file read (64 MiB): a long ``[[beam.sections]]`` table is well below it, and
an endless stream (``--scene /dev/zero``) is refused instead of filling the memory."""

RTOL_RANGE = (1e-12, 0.1)
"""Relative tolerances accepted: below 1e-12 double-precision eigenvalues cannot deliver it."""

_TOP = ("title", "beam", "tip", "hub", "accuracy", "analysis")
_MATERIAL = ("area", "second_moment", "density", "youngs_modulus")
_STIFFNESS = ("mass_per_length_kg_m", "bending_stiffness_n_m2", "axial_stiffness_n")
_BEAM = ("length",) + _MATERIAL + _STIFFNESS + ("sections", "hub_radius", "tip_mass", "plane")
_ROW = ("x_m", "mass_per_length_kg_m", "bending_stiffness_n_m2", "axial_stiffness_n")


def number(table: dict, key: str, where: str, *, low: float | None = None,
           strict: bool = False, high: float | None = None) -> float:
    """``table[key]`` as a finite float in range, or a SceneError naming ``where key``."""
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(f"{where} {key} must be a number, got {type(value).__name__} {value!r}")
    value = as_float(value)
    if not math.isfinite(value):
        raise SceneError(f"{where} {key} must be finite, got {value!r}")
    if low is not None and (value < low or (strict and value == low)):
        raise SceneError(f"{where} {key} must be {'>' if strict else '>='} {low:g}, "
                         f"got {value!r}")
    if high is not None and value > high:
        raise SceneError(f"{where} {key} must be <= {high:g}, got {value!r}")
    return value


def as_float(value: int | float) -> float:
    """``float(value)``, infinity for an integer beyond the float range (TOML integers are
    unbounded: ``length = 1`` followed by 400 digits must be refused as not finite)."""
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def table_of(data: dict, name: str, allowed: tuple[str, ...], where: str) -> dict:
    """``data[name]`` as a table with only ``allowed`` keys."""
    table = data.get(name, {})
    if not isinstance(table, dict):
        raise SceneError(f"{where}: [{name}] must be a table")
    check_keys(table, allowed, f"{where}: [{name}]")
    return table


def check_keys(table: dict, allowed: tuple[str, ...], where: str) -> None:
    """Refuse the first unknown key of ``table``, listing the allowed ones."""
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        prefix, _, name = where.rpartition(": ")
        lead = f"{prefix}: " if prefix else ""
        raise SceneError(f"{lead}unknown key {name} {unknown[0]} (allowed: {', '.join(allowed)})")


def load_case(path: str | Path) -> Case:
    """Read and validate a scene file.

    Parameters
    ----------
    path : str or Path
        TOML file (SI units) with ``[beam]`` and optional ``[tip]``, ``[hub]``,
        ``[accuracy]`` and ``[[analysis]]`` tables (docs/guide/scenes.md).

    Returns
    -------
    Case

    Raises
    ------
    SceneError
        On an unreadable file, invalid TOML, an unknown, missing or mistyped key, a value out
        of range or contradictory keys; the message names the key.
    """
    source = str(path)
    try:
        with open(path, "rb") as handle:
            raw = handle.read(MAX_SCENE_BYTES + 1)
        if len(raw) > MAX_SCENE_BYTES:
            raise SceneError(f"{source}: larger than {MAX_SCENE_BYTES // 2**20} MiB, "
                             "too large for a scene file")
        data = tomllib.loads(raw.decode())
    except OSError as exc:
        raise SceneError(f"{source}: cannot read scene file ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{source}: not valid TOML ({exc})") from None
    except RecursionError:  # tomllib recurses per nesting level of arrays and tables
        raise SceneError(f"{source}: not valid TOML (nested too deeply)") from None
    except UnicodeDecodeError as exc:
        raise SceneError(f"{source}: not UTF-8 text (byte {exc.start}); scene files are TOML, "
                         "which is UTF-8") from None
    return parse_case(data, source)


def parse_case(data: dict, source: str = "<scene>") -> Case:
    """Validate already-parsed TOML data (see :func:`load_case`)."""
    unknown = sorted(set(data) - set(_TOP))
    if unknown:
        raise SceneError(f"{source}: unknown table [{unknown[0]}] (allowed: {', '.join(_TOP)})")
    if "title" in data and not isinstance(data["title"], str):
        raise SceneError(f"{source}: title must be a string, got {data['title']!r}")
    if "beam" not in data:
        raise SceneError(f"{source}: missing table [beam]")
    hub = table_of(data, "hub", ("radius", "inertia", "rotation"), source)
    rotation = hub.get("rotation", "prescribed")
    if rotation not in HUB_ROTATIONS:
        raise SceneError(f"{source}: [hub] rotation must be one of {HUB_ROTATIONS}, "
                         f"got {rotation!r}")
    scene = _scene(data, hub, source)
    try:
        check_scene_scales(scene)
    except ValueError as exc:
        raise SceneError(f"{source}: {exc}") from None
    if rotation == "free" and scene.hub_inertia is None:
        raise SceneError(f'{source}: [hub] rotation = "free" needs [hub] inertia (kg·m², > 0)')
    accuracy = _accuracy(data, scene, source)
    analyses = data.get("analysis", [])
    if not isinstance(analyses, list) or not all(isinstance(a, dict) for a in analyses):
        raise SceneError(f"{source}: analysis must be written as [[analysis]] tables")
    parsed: list[Analysis] = []
    for index, table in enumerate(analyses, start=1):
        kind = table.get("kind")
        where = f"{source}: [[analysis]] {index}"
        if kind not in ANALYSIS_KINDS:
            raise SceneError(f"{where} kind must be one of {ANALYSIS_KINDS}, got {kind!r}")
        parsed.append(parse_analysis(table, index, f"{where} ({kind})", scene, rotation,
                                     accuracy))
    names = [a.name for a in parsed]
    for index, name in enumerate(names, start=1):
        if names.index(name) != index - 1:
            raise SceneError(f"{source}: [[analysis]] {index} name {name!r} is already used by "
                             f"[[analysis]] {names.index(name) + 1}")
    return Case(source=source, scene=scene, hub_rotation=rotation, accuracy=accuracy,
                analyses=tuple(parsed))


def _accuracy(data: dict, scene: Scene, source: str) -> Accuracy:
    table = table_of(data, "accuracy", ("rtol", "atol_tip_m"), source)
    where = f"{source}: [accuracy]"
    rtol = DEFAULT_RTOL
    if "rtol" in table:
        rtol = number(table, "rtol", where, low=RTOL_RANGE[0], high=RTOL_RANGE[1])
    atol = DEFAULT_ATOL_TIP_M
    if "atol_tip_m" in table:
        atol = number(table, "atol_tip_m", where, low=1e-12, high=scene.length)
    return Accuracy(rtol=rtol, atol_tip_m=atol)


def _scene(data: dict, hub: dict, source: str) -> Scene:
    beam = table_of(data, "beam", _BEAM, source)
    tip = table_of(data, "tip", ("mass", "rotary_inertia", "offset"), source)
    where = f"{source}: [beam]"
    if "length" not in beam:
        raise SceneError(f"{source}: missing key [beam] length")
    values: dict = {"length": number(beam, "length", where, low=0.0, strict=True)}
    values.update(_material(beam, where, values["length"]))
    values["hub_radius"] = _either(beam, "hub_radius", hub, "radius", "[hub]", source,
                                   required=True)
    values["tip_mass"] = _either(beam, "tip_mass", tip, "mass", "[tip]", source)
    for key, field in (("rotary_inertia", "tip_rotary_inertia"), ("offset", "tip_offset")):
        if key in tip:
            values[field] = number(tip, key, f"{source}: [tip]", low=0.0)
    if "inertia" in hub:
        inertia = hub["inertia"]
        if (isinstance(inertia, bool) or not isinstance(inertia, (int, float))
                or not (math.isfinite(as_float(inertia)) and inertia > 0)):
            raise SceneError(f"{source}: [hub] inertia must be finite and > 0, got {inertia!r}")
        values["hub_inertia"] = float(inertia)
    if "plane" in beam:
        if not isinstance(beam["plane"], str):
            raise SceneError(f"{where} plane must be a string, got {beam['plane']!r}")
        values["plane"] = beam["plane"]
    scene = Scene(**values)
    try:
        fe_beam(scene)
        amm_satellite(scene, hub="prescribed")
    except ValueError as exc:
        raise SceneError(f"{where} {exc}") from None
    return scene


def _either(beam: dict, beam_key: str, other: dict, other_key: str, other_name: str,
            source: str, required: bool = False) -> float:
    """A value that may sit in ``[beam]`` (the older layout) or in its own table, not both."""
    if beam_key in beam and other_key in other:
        raise SceneError(f"{source}: give {other_name} {other_key} or [beam] {beam_key}, "
                         "not both")
    if beam_key in beam:
        return number(beam, beam_key, f"{source}: [beam]", low=0.0)
    if other_key in other:
        return number(other, other_key, f"{source}: {other_name}", low=0.0)
    if required:
        raise SceneError(f"{source}: missing key {other_name} {other_key} "
                         f"(or [beam] {beam_key})")
    return 0.0


def _material(beam: dict, where: str, length: float) -> dict:
    """The beam's fields from one of its three forms: E/I/ρ/A, ρA/EI(/EA) or sections."""
    forms = {"material": [k for k in _MATERIAL if k in beam],
             "stiffness": [k for k in _STIFFNESS if k in beam],
             "sections": ["sections"] if "sections" in beam else []}
    used = [name for name, keys in forms.items() if keys]
    if len(used) > 1:
        first, second = (forms[name][0] for name in used[:2])
        raise SceneError(f"{where} give the beam one way: {first} and {second} cannot be "
                         "combined (E/I/ρ/A, ρA/EI/EA or [[beam.sections]])")
    if used == ["stiffness"]:
        for key in _STIFFNESS[:2]:
            if key not in beam:
                raise SceneError(f"{where.rsplit(': ', 1)[0]}: missing key [beam] {key}")
        mass = number(beam, _STIFFNESS[0], where, low=0.0, strict=True)
        bending = number(beam, _STIFFNESS[1], where, low=0.0, strict=True)
        axial = None
        if _STIFFNESS[2] in beam:
            axial = number(beam, _STIFFNESS[2], where, low=0.0, strict=True)
        # A = 1 m²: ρ = ρA, E = EA, I = EI/E; without EA any E keeps ρA and EI exact
        modulus = axial if axial is not None else bending
        return {"area": 1.0, "density": mass, "youngs_modulus": modulus,
                "second_moment": bending / modulus, "axial_known": axial is not None}
    if used == ["sections"]:
        return {"area": None, "second_moment": None, "density": None, "youngs_modulus": None,
                "sections": _sections(beam["sections"], where.rsplit(": ", 1)[0], length),
                "axial_known": "axial_stiffness_n" in beam["sections"][0]}
    for key in _MATERIAL:
        if key not in beam:
            raise SceneError(f"{where.rsplit(': ', 1)[0]}: missing key [beam] {key}")
    return {key: number(beam, key, where) for key in _MATERIAL}


def _sections(rows: object, source: str, length: float) -> SectionRows:
    if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
        raise SceneError(f"{source}: [beam] sections must be [[beam.sections]] tables")
    if len(rows) < 2:
        raise SceneError(f"{source}: [[beam.sections]] needs at least 2 rows (root and tip), "
                         f"got {len(rows)}")
    columns: dict[str, list[float]] = {key: [] for key in _ROW}
    has_axial = "axial_stiffness_n" in rows[0]
    for index, row in enumerate(rows, start=1):
        where = f"{source}: [[beam.sections]] row {index}"
        unknown = sorted(set(row) - set(_ROW))
        if unknown:
            raise SceneError(f"{where} unknown key {unknown[0]} (allowed: {', '.join(_ROW)})")
        for key in _ROW[:3]:
            if key not in row:
                raise SceneError(f"{where} missing key {key}")
        if ("axial_stiffness_n" in row) != has_axial:
            raise SceneError(f"{where} axial_stiffness_n must be given in every row or in "
                             "none (row 1 " + ("has" if has_axial else "has not") + " it)")
        columns["x_m"].append(number(row, "x_m", where, low=0.0))
        for key in _ROW[1:]:
            if key in row:
                columns[key].append(number(row, key, where, low=0.0, strict=True))
        if index == 1 and columns["x_m"][0] != 0.0:
            raise SceneError(f"{where} x_m must be 0 (the root), got {columns['x_m'][0]!r}")
        if index > 1 and not columns["x_m"][-1] > columns["x_m"][-2]:
            raise SceneError(f"{where} x_m must be > row {index - 1} x_m "
                             f"({columns['x_m'][-2]!r}), got {columns['x_m'][-1]!r}")
    if abs(columns["x_m"][-1] - length) > 1e-9 * length:
        raise SceneError(f"{source}: [[beam.sections]] row {len(rows)} x_m must equal [beam] "
                         f"length {length!r} (the tip), got {columns['x_m'][-1]!r}")
    return SectionRows(x_m=tuple(columns["x_m"]),
                       mass_per_length_kg_m=tuple(columns["mass_per_length_kg_m"]),
                       bending_stiffness_n_m2=tuple(columns["bending_stiffness_n_m2"]),
                       axial_stiffness_n=tuple(columns["axial_stiffness_n"]) if has_axial
                       else None)
