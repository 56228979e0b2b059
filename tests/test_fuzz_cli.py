"""Hypothesis over the CLI and scene files: whatever the input, flexsat ends with a known exit
code, one line and no traceback on failure, no NaN or infinity printed as a result, and no
file left behind when it refuses or fails.

The fast variant (default run) draws few, derandomized examples from value ranges that stay
cheap; the slow one (``-m slow``) draws many more from the full range, magnitudes 1e-300 to
1e300 for every number. Simulations keep ``--t-end`` short in both (long runs are budgeted by
the simulate command itself).
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compare.cli import main

EXITS = {0, 1, 2, 130}
NON_FINITE = re.compile(r"(?<![A-Za-z])(nan|inf|infinity)(?![A-Za-z])", re.IGNORECASE)

BAD_TEXT = ["nan", "inf", "-inf", "", "x", "1e400", "0x10", "1_0", "--", "-", "1,5"]
GOOD_FLOAT = ["0", "1", "-1", "2.5", "0.3", "20"]


def _magnitude(low: int, high: int) -> st.SearchStrategy[str]:
    return st.builds(lambda m, e, sign: f"{sign}{m}e{e}", st.integers(1, 9),
                     st.integers(low, high), st.sampled_from(["", "-"]))


def _mostly(valid: st.SearchStrategy[str], other: st.SearchStrategy[str]):
    """Three draws in four from ``valid``: most invocations then get past the parser."""
    return st.one_of(valid, valid, valid, other)


def _floats(fast: bool) -> st.SearchStrategy[str]:
    # spins between ~1e1 and ~1e8 rad/s need fine meshes (seconds each): slow variant only
    huge = _magnitude(9, 300) if fast else _magnitude(-300, 300)
    return _mostly(st.one_of(st.sampled_from(GOOD_FLOAT), _magnitude(-300, -1)),
                   st.one_of(st.sampled_from(BAD_TEXT), huge))


def _ints(fast: bool, valid: tuple[str, ...] = ("1", "2", "3")) -> st.SearchStrategy[str]:
    small = st.integers(-3, 4 if fast else 40).map(str)
    return _mostly(st.sampled_from(valid),
                   st.one_of(small, st.sampled_from(["12001", "1000000000", str(2**63), "1e3",
                                                     "2.5", "x", "", "-0", "1" * 40])))


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return str(value)


PAPER = {"length": 10.0, "area": 7.3025e-5, "second_moment": 8.0265e-9, "density": 2653.8,
         "youngs_modulus": 6.9268e10, "hub_radius": 1.0}

scene_values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.builds(lambda m, e: m * 10.0**e, st.floats(0.1, 10), st.integers(-300, 300)),
    st.integers(-(10**30), 10**30), st.booleans(), st.text(max_size=5),
    st.lists(st.integers(0, 3), max_size=2))


@st.composite
def scenes(draw) -> bytes:
    if draw(st.integers(0, 19)) == 0:
        return draw(st.binary(max_size=40))
    beam = dict(PAPER)
    for key in draw(st.lists(st.sampled_from(sorted(PAPER) + ["tip_mass", "plane", "colour"]),
                             max_size=3, unique=True)):
        choice = draw(st.integers(0, 3))
        if choice == 0:
            beam.pop(key, None)
        elif key == "plane":
            beam[key] = draw(st.sampled_from(["in", "out", "up", 3]))
        else:
            beam[key] = draw(scene_values)
    lines = ["[beam]"] + [f"{k} = {_toml_value(v)}" for k, v in beam.items()]
    if draw(st.booleans()):
        inertia = draw(st.one_of(st.just(500.0), scene_values))
        lines += ["[hub]", f"inertia = {_toml_value(inertia)}"]
    return ("\n".join(lines) + "\n").encode()


def _commands(fast: bool):
    floats, ints = _floats(fast), _ints(fast)
    elements, points = _ints(fast, ("8", "20", "40")), _ints(fast, ("2", "3", "11"))
    t_end = st.sampled_from(["0.5", "2", "0", "-1", "nan", "1e-300"])
    return {
        "frequencies": {"--model": st.sampled_from(["natural", "tlam", "foam", "x"]),
                        "--method": st.sampled_from(["fe", "amm"]), "--omega": floats,
                        "--count": ints, "--elements": elements, "--modes": ints,
                        "--hub": st.sampled_from(["prescribed", "free"]), "--full": None,
                        "--simplified": None, "--plane": st.sampled_from(["in", "out"]),
                        "--json": None},
        "critical-speed": {"--model": st.sampled_from(["natural", "tlam", "foam"]),
                           "--method": st.sampled_from(["fe", "amm"]), "--modes": ints,
                           "--elements": elements, "--json": None},
        "campbell": {"--model": st.sampled_from(["natural", "tlam", "foam"]),
                     "--method": st.sampled_from(["fe", "amm"]),
                     "--omega-max": floats, "--points": points, "--count": ints,
                     "--speeds": st.sampled_from(["0:20:5", "1,2,x", "0:1e300:3", "5:5:2",
                                                  "nan:1:3", "0:3:100001", "-2,2"]),
                     "--per-rev": st.sampled_from(["1,2", "0", "x"]),
                     "--elements": elements, "--simplified": None, "--csv": "file.csv",
                     "--plot": "file.png"},
        "linearize": {"--model": st.sampled_from(["natural", "tlam", "foam"]),
                      "--method": st.sampled_from(["fe", "amm"]), "--omega": floats,
                      "--modes": ints, "--full": None,
                      "--damping": st.sampled_from(["0.01", "1", "-1", "nan", "0,0.1"]),
                      "--out": st.sampled_from(["file.npz", "file.json", "file.mat"])},
        "modes": {"--model": st.sampled_from(["natural", "tlam", "foam"]), "--omega": floats,
                  "--count": ints, "--elements": elements, "--vtu": "file.vtu"},
        "simulate slew": {"--model": st.sampled_from(["foam", "tlam"]), "--wf": floats,
                          "--tf": floats, "--t-end": t_end, "--modes": ints, "--full": None,
                          "--simplified": None,
                          "--samples": st.sampled_from(["400", "401", "50", "x", "2e6"]),
                          "--csv": "file.csv", "--json": None},
        "simulate torque": {"--model": st.sampled_from(["foam", "tlam"]), "--tau0": floats,
                            "--period": floats, "--t-end": t_end, "--modes": ints,
                            "--csv": "file.csv", "--plot": "file.png", "--json": None},
    }


REQUIRED = {"frequencies": ["--model"], "campbell": ["--omega-max", "--points"],
            "modes": ["--vtu"], "linearize": ["--out"], "simulate slew": ["--model"],
            "simulate torque": ["--model"]}


@st.composite
def invocations(draw, fast: bool):
    commands = _commands(fast)
    name = draw(st.sampled_from(sorted(commands)))
    options = commands[name]
    chosen = set(draw(st.lists(st.sampled_from(sorted(options)), max_size=5, unique=True)))
    if draw(st.integers(0, 9)) < 9:  # mostly well-formed: the required options present
        chosen |= set(REQUIRED.get(name, []))
    argv, outputs = name.split(), []
    for flag in sorted(chosen):
        spec = options[flag]
        if spec is None:
            argv.append(flag)
        elif isinstance(spec, str):
            argv += [flag, spec]
            outputs.append(spec)
        elif flag == "--out":
            name = draw(spec)
            argv += [flag, name]
            outputs.append(name)
        else:
            argv += [flag, draw(spec)]
    scene = draw(scenes()) if draw(st.integers(0, 2)) == 0 else None
    return argv, outputs, scene


def _check(argv, outputs, scene) -> None:
    with tempfile.TemporaryDirectory() as folder:
        root = Path(folder)
        argv = [str(root / a) if a in outputs else a for a in argv]
        if scene is not None:
            (root / "scene.toml").write_bytes(scene)
            argv += ["--scene", str(root / "scene.toml")]
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
        stdout, stderr = out.getvalue(), err.getvalue()
        context = f"argv={argv!r}\nstderr={stderr!r}"
        assert code in EXITS, context
        assert "Traceback" not in stderr + stdout, context
        assert NON_FINITE.search(stdout) is None, context + f"\nstdout={stdout[:2000]!r}"
        if code != 0:
            assert stderr.count("\n") == 1, context
            left = sorted(p.name for p in root.iterdir() if p.name != "scene.toml")
            assert left == [], context
        else:
            assert not [p for p in root.iterdir() if p.name.startswith(".")], context


@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(invocations(fast=True))
def test_fuzz_cli_fast(case):
    _check(*case)


@pytest.mark.slow
@settings(max_examples=400, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(invocations(fast=False))
def test_fuzz_cli_long(case):
    _check(*case)
