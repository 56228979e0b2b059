"""Hostile audit of the ``flexsat`` CLI as a user sees it (not packaged; see README.md).

Every case runs ``flexsat`` in a subprocess, in a fresh temporary folder that also holds the
files the case points at (a user's file, a symlink's target, a scene, a read-only folder),
and records:

- the exit code and the last line of stderr, whether a traceback or ``internal error``
  appears, and whether stderr has more than one line on a failure;
- whether stdout prints ``nan`` or ``inf`` (a number with no meaning);
- what changed in the folder, recursively (files created, modified, removed; hidden
  temporary files left behind), snapshotted before and after;
- for the Ctrl-C cases, the seconds from SIGINT to the exit.

Each row gets a verdict: ``ok``, or ``FLAG`` with the reasons (traceback, an exit code the
case does not allow, output files on a failure, a temporary file left, a file the case marks
as untouchable changed, ``nan``/``inf`` printed, slow to stop on Ctrl-C). A FLAG is a thing
to triage, not necessarily a bug.

Usage: ``python experiments/audit_cli.py [--only GROUP[,GROUP]] [--case SUBSTRING]``;
groups: numbers, scenes, outputs, sweep, signals, env, run. About 10 minutes for all on a
shared core (the signal group dominates).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

FLEXSAT = str(Path(sys.executable).with_name("flexsat"))
NON_FINITE = re.compile(r"(?<![A-Za-z_])(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)
PAPER = """[beam]
length = 10.0
area = 7.3025e-5
second_moment = 8.0265e-9
density = 2653.8
youngs_modulus = 6.9268e10
[hub]
radius = 1.0
inertia = 500.0
"""
FREQ = ["frequencies", "--model", "foam", "--count", "2", "--method", "amm"]
SLEW = ["simulate", "slew", "--model", "foam", "--t-end", "1", "--modes", "2"]
CAMP = ["campbell", "--method", "amm", "--count", "2", "--modes", "4", "--speeds", "0:2:3"]


@dataclass
class Case:
    group: str
    name: str
    argv: list[str]
    codes: tuple[int, ...] = (0, 2)
    setup: Callable[[Path], None] | None = None
    env: dict = field(default_factory=dict)
    keep: tuple[str, ...] = ()        # paths (relative) that must not change
    sigint_after: float | None = None
    stdout: str = "pipe"              # pipe | closed | head | devfull
    timeout: float = 300.0
    shell_prefix: str = ""            # e.g. "unshare -m ..." wrappers are not used
    after: Callable[[Path, dict], list[str]] | None = None  # extra checks -> flags


def _snapshot(root: Path) -> dict[str, tuple]:
    state: dict[str, tuple] = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        for name in dirnames + filenames:
            path = Path(dirpath) / name
            rel = str(path.relative_to(root))
            if path.is_symlink():
                state[rel] = ("link", os.readlink(path))
            elif path.is_dir():
                state[rel] = ("dir",)
            elif path.is_file():
                digest = hashlib.sha1(path.read_bytes()).hexdigest()
                state[rel] = ("file", digest, path.stat().st_mode & 0o7777)
            else:
                state[rel] = ("other",)
    return state


def _diff(before: dict, after: dict) -> dict[str, list[str]]:
    return {"created": sorted(set(after) - set(before)),
            "removed": sorted(set(before) - set(after)),
            "modified": sorted(k for k in set(before) & set(after) if before[k] != after[k])}


def run_case(case: Case) -> dict:
    root = Path(tempfile.mkdtemp(prefix="flexsat-cli-audit-"))
    try:
        (root / "paper.toml").write_text(PAPER)
        (root / "mine.txt").write_text("a user's file\n")
        if case.setup:
            case.setup(root)
        before = _snapshot(root)
        argv = [a.replace("{d}", str(root)) for a in case.argv]
        env = dict(os.environ, **{k: v.replace("{d}", str(root)) for k, v in case.env.items()})
        for key in [k for k, v in env.items() if v == "<unset>"]:
            del env[key]
        start = time.perf_counter()
        stdout_target = {"pipe": subprocess.PIPE, "closed": None, "devfull": None,
                         "head": subprocess.PIPE}[case.stdout]
        if case.stdout == "head":
            cmd = " ".join(_quote(a) for a in [FLEXSAT, *argv]) + " | head -1"
            proc = subprocess.Popen(["bash", "-c", cmd + "; exit ${PIPESTATUS[0]}"],
                                    cwd=root, env=env, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, errors="replace")
        elif case.stdout == "closed":
            cmd = " ".join(_quote(a) for a in [FLEXSAT, *argv]) + " >&-"
            proc = subprocess.Popen(["bash", "-c", cmd], cwd=root, env=env,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                    errors="replace")
        elif case.stdout == "devfull":
            cmd = " ".join(_quote(a) for a in [FLEXSAT, *argv]) + " >/dev/full"
            proc = subprocess.Popen(["bash", "-c", cmd], cwd=root, env=env,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                    errors="replace")
        else:
            proc = subprocess.Popen([FLEXSAT, *argv], cwd=root, env=env,
                                    stdout=stdout_target, stderr=subprocess.PIPE, text=True,
                                    errors="replace", stdin=subprocess.DEVNULL)
        stop_s = None
        try:
            if case.sigint_after is not None:
                try:
                    proc.wait(case.sigint_after)
                except subprocess.TimeoutExpired:
                    proc.send_signal(signal.SIGINT)
                    sent = time.perf_counter()
                    out, err = proc.communicate(timeout=case.timeout)
                    stop_s = time.perf_counter() - sent
                else:
                    out, err = proc.communicate()
                    err = "(finished before SIGINT) " + err
            else:
                out, err = proc.communicate(timeout=case.timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = proc.communicate()
            err += "\n<TIMEOUT>"
        wall = time.perf_counter() - start
        _unfreeze(root)
        after = _snapshot(root)
        diff = _diff(before, after)
        row = {"group": case.group, "case": case.name, "argv": argv, "code": proc.returncode,
               "stderr_last": (err.strip().splitlines() or [""])[-1][:300],
               "stderr_lines": len(err.strip().splitlines()), "stdout": out or "",
               "stderr": err, "diff": diff, "wall_s": wall, "stop_s": stop_s}
        row["flags"] = _flags(case, row, root)
        if case.after:
            row["flags"] += case.after(root, row)
        return row
    finally:
        _unfreeze(root)
        shutil.rmtree(root, ignore_errors=True)


def _quote(text: str) -> str:
    return "'" + text.replace("'", "'\\''") + "'"


def _unfreeze(root: Path) -> None:
    for path in root.rglob("*"):
        if path.name.startswith("frozen") and not path.is_symlink():
            subprocess.run(["chattr", "-i", str(path)], capture_output=True)


def _flags(case: Case, row: dict, root: Path) -> list[str]:
    flags = []
    err, out, code = row["stderr"], row["stdout"], row["code"]
    if "Traceback" in err or "Traceback" in out:
        flags.append("traceback")
    if "internal error" in err:
        flags.append("internal error")
    if "<TIMEOUT>" in err:
        flags.append("timeout")
    if code not in case.codes:
        flags.append(f"exit {code} not in {case.codes}")
    if code not in (0,) and row["stderr_lines"] > 1:
        flags.append(f"{row['stderr_lines']} stderr lines")
    if NON_FINITE.search(out):
        flags.append("nan/inf printed")
    changed = row["diff"]["created"] + row["diff"]["modified"] + row["diff"]["removed"]
    # a sweep that ran keeps its journal (and, exit 1, its table): documented
    allowed = ("sw", "sw/journal.jsonl") if code == 130 else ("sw",) if code == 1 else ()
    bad = [p for p in changed if not (p in allowed or (code == 1 and p.startswith("sw/")))]
    if code != 0 and bad:
        flags.append(f"files changed on failure: {bad[:4]}")
    hidden = [p for p in row["diff"]["created"] if Path(p).name.startswith(".")
              and "flexsat-tmp" in p]
    if hidden:
        flags.append(f"temporary left: {hidden[:3]}")
    touched = [k for k in case.keep if k in changed]
    if touched:
        flags.append(f"untouchable changed: {touched}")
    if row["stop_s"] is not None and row["stop_s"] > 5:
        flags.append(f"stopped {row['stop_s']:.1f} s after SIGINT")
    return flags


# ---------------------------------------------------------------------------- the cases


def _write(name: str, content: bytes | str, mode: int | None = None):
    def setup(root: Path) -> None:
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(content.encode() if isinstance(content, str) else content)
        if mode is not None:
            path.chmod(mode)
    return setup


def _chain(*steps):
    def setup(root: Path) -> None:
        for step in steps:
            step(root)
    return setup


def _dir(name: str):
    return lambda root: (root / name).mkdir(parents=True, exist_ok=True)


def _link(name: str, target: str):
    return lambda root: os.symlink(target.replace("{d}", str(root)), root / name)


def _frozen(root: Path) -> None:
    (root / "frozen").mkdir()
    subprocess.run(["chattr", "+i", str(root / "frozen")], check=True)


def number_cases() -> list[Case]:
    cases = []
    for bad in ["nan", "inf", "-inf", "1e308", "1e309", "abc", "1,5", "0x10", "", " ", "1_0"]:
        cases.append(Case("numbers", f"--omega {bad!r}", [*FREQ, "--omega", bad]))
    for good in ["-0", "1e-308", "-1e-3"]:
        cases.append(Case("numbers", f"--omega {good!r}", [*FREQ, "--omega", good]))
    for bad in ["1000000000", "0", "-1", "abc", "", "2.0", "1e3", str(10**40)]:
        cases.append(Case("numbers", f"--count {bad!r}", [*FREQ[:-2], "--count", bad]))
    cases += [
        Case("numbers", "--elements 10**8", ["frequencies", "--model", "foam", "--elements",
                                             "100000000"]),
        Case("numbers", "--modes 10**6", [*FREQ, "--modes", "1000000"]),
        Case("numbers", "--modes 0", [*FREQ, "--modes", "0"]),
        Case("numbers", "--modes -0", [*FREQ, "--modes", "-0"]),
        Case("numbers", "repeated --omega", [*FREQ, "--omega", "1", "--omega", "2"]),
        Case("numbers", "--full --simplified", [*FREQ, "--full", "--simplified"]),
        Case("numbers", "--modes with fe", ["frequencies", "--model", "foam", "--modes", "3"]),
        Case("numbers", "--elements with amm", [*FREQ, "--elements", "3"]),
        Case("numbers", "--hub free fe tlam", ["frequencies", "--model", "tlam", "--hub", "free",
                                                "--count", "2"]),
    ]
    for bad in ["nan", "0", "-1", "1", "1e-308", "inf"]:
        cases.append(Case("numbers", f"--rtol {bad}", [*FREQ, "--rtol", bad]))
    for flag, bad in [("--t-end", "nan"), ("--t-end", "0"), ("--t-end", "-1"),
                      ("--t-end", "1e308"), ("--tf", "0"), ("--tf", "-0"), ("--tf", "1e-308"),
                      ("--wf", "-0"), ("--wf", "1e-308"), ("--wf", "-1"),
                      ("--samples", "1000000000"), ("--samples", "399"),
                      ("--modes", "1000000"), ("--max-steps", "0"), ("--max-steps", "1"),
                      ("--max-steps", str(10**30)), ("--atol-tip", "nan"),
                      ("--atol-tip", "0"), ("--atol-tip", "inf"), ("--atol-tip", "1e308")]:
        cases.append(Case("numbers", f"simulate slew {flag} {bad}",
                          [*SLEW, flag, bad], codes=(0, 1, 2)))
    for bad in ["nan", "-1", "0", "inf", "1e308"]:
        cases.append(Case("numbers", f"simulate --cutoff {bad}",
                          [*SLEW, "--integrator", "residual", "--cutoff", bad], codes=(0, 2)))
    for flag, bad in [("--tau0", "0"), ("--tau0", "-0"), ("--period", "0"),
                      ("--period", "1e-308"), ("--tau0", "1e308"), ("--period", "nan")]:
        cases.append(Case("numbers", f"simulate torque {flag} {bad}",
                          ["simulate", "torque", "--model", "foam", "--t-end", "1", "--modes",
                           "2", flag, bad], codes=(0, 1, 2)))
    for spec in ["0:1:0", "1:0:3", "", "nan", "0:5:10000000", ",,", "0:5:2.5", "5",
                 "1e308:1e308:2", "0:0:2", "0:2:1", "-1:1:3", "0:1e-308:2", "0x1:2:3", "1,1",
                 "2,1,0"]:
        cases.append(Case("numbers", f"campbell --speeds {spec!r}",
                          [*CAMP[:-2], "--speeds", spec], codes=(0, 1, 2)))
    for rev in ["", "0", "1000000000", "9" * 30, "1.5", "1,,2", "-1"]:
        cases.append(Case("numbers", f"campbell --per-rev {rev!r}", [*CAMP, "--per-rev", rev]))
    for pts in ["0", "1", "1000000000"]:
        cases.append(Case("numbers", f"campbell --points {pts}",
                          [*CAMP[:-2], "--omega-max", "2", "--points", pts]))
    cases += [
        Case("numbers", "campbell --omega-max -0", [*CAMP[:-2], "--omega-max", "-0",
                                                      "--points", "3"]),
        Case("numbers", "campbell --omega-max 1e-308", [*CAMP[:-2], "--omega-max", "1e-308",
                                                          "--points", "3"], codes=(0, 1, 2)),
        Case("numbers", "campbell --omega-max + --speeds", [*CAMP, "--omega-max", "2"]),
        Case("numbers", "campbell --count 10**9 amm", [*CAMP[:3], "--modes", "4", "--count",
                                                       "1000000000", "--speeds", "0:2:3"]),
        Case("numbers", "campbell rpm huge", [*CAMP[:-2], "--unit", "rpm", "--speeds",
                                              "0:1e12:3"]),
    ]
    LIN = ["linearize", "--modes", "3", "--out", "p.json"]
    for damp in ["nan", "inf", "1", "-0", "-0.1", "0.1,0.2", "0,0,0,0,0,0,0", "", ",", "abc"]:
        cases.append(Case("numbers", f"linearize --damping {damp!r}", [*LIN, "--damping", damp]))
    for outs in ["", "x", "hub_angle,hub_angle", "tip_axial", ",", " hub_angle "]:
        cases.append(Case("numbers", f"linearize --outputs {outs!r}", [*LIN, "--outputs", outs]))
    for name in ["p.txt", "p.NPZ", ".npz", "p", "p.json.tmp"]:
        cases.append(Case("numbers", f"linearize --out {name}", ["linearize", "--modes", "3",
                                                                 "--out", name]))
    cases += [
        Case("numbers", "linearize --modes 10**6", [*LIN[:1], "--modes", "1000000", "--out",
                                                    "p.json"]),
        Case("numbers", "linearize --omega 1e308", [*LIN, "--omega", "1e308"]),
        Case("numbers", "linearize fe --elements 10**8", ["linearize", "--method", "fe",
                                                          "--elements", "100000000", "--out",
                                                          "p.json"]),
        Case("numbers", "modes --vtu x.txt", ["modes", "--count", "2", "--vtu", "x.txt"]),
        Case("numbers", "modes --count 10**9", ["modes", "--count", "1000000000", "--vtu",
                                                "m.vtu"]),
        Case("numbers", "critical-speed amm foam", ["critical-speed", "--method", "amm",
                                                    "--model", "foam"]),
        Case("numbers", "critical-speed natural", ["critical-speed", "--model", "natural",
                                                   "--method", "amm"]),
        Case("numbers", "critical-speed fe foam", ["critical-speed", "--model", "foam"]),
        Case("numbers", "critical-speed --rtol nan", ["critical-speed", "--rtol", "nan"]),
        Case("numbers", "bench unknown suite", ["bench", "gpu"]),
        Case("numbers", "no command", []),
        Case("numbers", "unknown command", ["fly"]),
        Case("numbers", "abbreviated option", [*FREQ[:1], "--mod", "foam", "--count", "1"]),
    ]
    return cases


def _scene_cases() -> list[Case]:
    scenes = {
        "empty": b"",
        "binary": bytes(range(256)) * 4,
        "latin-1": "[beam]\nlength = 10.0 # caf\xe9\n".encode("latin-1"),
        "huge": (PAPER + "# " + "x" * 50_000_000 + "\n").encode(),
        "unknown key": PAPER + "colour = 'red'\n",
        "unknown table": PAPER + "[wings]\nspan = 3\n",
        "wrong type": PAPER.replace("length = 10.0", "length = '10'"),
        "bool value": PAPER.replace("length = 10.0", "length = true"),
        "nan value": PAPER.replace("density = 2653.8", "density = nan"),
        "inf value": PAPER.replace("density = 2653.8", "density = inf"),
        "negative": PAPER.replace("density = 2653.8", "density = -2653.8"),
        "zero length": PAPER.replace("length = 10.0", "length = 0.0"),
        "missing key": PAPER.replace("density = 2653.8\n", ""),
        "duplicate key": PAPER + "[beam]\nlength = 11.0\n",
        "duplicate key 2": PAPER.replace("length = 10.0", "length = 10.0\nlength = 11.0"),
        "beam not table": "beam = 3\n",
        "array of beams": "[[beam]]\nlength = 1\n",
        "int huge": PAPER.replace("length = 10.0", "length = " + "9" * 400),
        "tip mass nan": PAPER.replace("[hub]", "tip_mass = nan\n[hub]"),
        "hub inertia 0": PAPER.replace("inertia = 500.0", "inertia = 0.0"),
        "hub rotation bad": PAPER + "rotation = 'sideways'\n",
        "plane bad": PAPER.replace("[hub]", "plane = 'up'\n[hub]"),
        "bom": "\ufeff" + PAPER,
        "crlf": PAPER.replace("\n", "\r\n"),
        "nul byte": PAPER + "\x00",
        "sections 1 row": PAPER.replace("area = 7.3025e-5\nsecond_moment = 8.0265e-9\n"
                                        "density = 2653.8\nyoungs_modulus = 6.9268e10\n",
                                        "[[beam.sections]]\nx_m = 0.0\nmass_per_length_kg_m"
                                        " = 0.19\nbending_stiffness_n_m2 = 556.0\n"),
        "sections unsorted": PAPER.replace(
            "area = 7.3025e-5\nsecond_moment = 8.0265e-9\ndensity = 2653.8\n"
            "youngs_modulus = 6.9268e10\n",
            "[[beam.sections]]\nx_m = 10.0\nmass_per_length_kg_m = 0.19\n"
            "bending_stiffness_n_m2 = 556.0\n[[beam.sections]]\nx_m = 0.0\n"
            "mass_per_length_kg_m = 0.19\nbending_stiffness_n_m2 = 556.0\n"),
        "accuracy rtol nan": PAPER + "[accuracy]\nrtol = nan\n",
        "deep nesting": "a = " + "[" * 5000 + "]" * 5000 + "\n",
    }
    cases = [Case("scenes", f"scene {name}", [*FREQ, "--scene", "s.toml"],
                  setup=_write("s.toml", text)) for name, text in scenes.items()]
    cases += [
        Case("scenes", "scene is a folder", [*FREQ, "--scene", "d.toml"], setup=_dir("d.toml")),
        Case("scenes", "scene missing", [*FREQ, "--scene", "nope.toml"]),
        Case("scenes", "scene empty name", [*FREQ, "--scene", ""]),
        Case("scenes", "scene unreadable mode 000", [*FREQ, "--scene", "s.toml"],
             setup=_write("s.toml", PAPER, 0o000)),  # root reads it anyway
        Case("scenes", "scene dangling link", [*FREQ, "--scene", "s.toml"],
             setup=_link("s.toml", "{d}/gone.toml")),
        Case("scenes", "scene link loop", [*FREQ, "--scene", "s.toml"],
             setup=_chain(_link("s.toml", "{d}/t.toml"), _link("t.toml", "{d}/s.toml"))),
        Case("scenes", "scene /dev/zero", [*FREQ, "--scene", "/dev/zero"], timeout=60),
        Case("scenes", "scene /dev/null", [*FREQ, "--scene", "/dev/null"]),
        Case("scenes", "scene parent is a file", [*FREQ, "--scene", "mine.txt/s.toml"]),
        Case("scenes", "run: scene without analyses", ["run", "paper.toml", "--out", "o"]),
        Case("scenes", "sweep: binary scene", ["sweep", "s.toml", "--kind", "frequencies",
                                               "--param", "omega=0,1", "--out", "sw",
                                               "--workers", "1"],
             setup=_write("s.toml", b"\xff\xfe\x00")),
        Case("scenes", "simulate: scene nan", [*SLEW, "--scene", "s.toml"],
             setup=_write("s.toml", PAPER.replace("area = 7.3025e-5", "area = nan"))),
        Case("scenes", "linearize: scene without hub inertia", ["linearize", "--scene",
                                                                "s.toml", "--out", "p.json"],
             setup=_write("s.toml", PAPER.replace("inertia = 500.0\n", ""))),
    ]
    return cases


RUN_SCENE = PAPER + """
[accuracy]
rtol = 1e-4
[[analysis]]
kind = "frequencies"
name = "{name}"
speeds_rad_s = [0.0]
count = 2
"""


def run_cases() -> list[Case]:
    two = (RUN_SCENE.format(name="a") + '[[analysis]]\nkind = "frequencies"\nname = "a"\n'
           "speeds_rad_s = [1.0]\ncount = 2\n")
    return [
        Case("run", "analysis named summary", ["run", "s.toml", "--out", "o"],
             setup=_write("s.toml", RUN_SCENE.format(name="summary"))),
        Case("run", "analysis named ../x", ["run", "s.toml", "--out", "o"],
             setup=_write("s.toml", RUN_SCENE.format(name="../x"))),
        Case("run", "analysis name empty", ["run", "s.toml", "--out", "o"],
             setup=_write("s.toml", RUN_SCENE.format(name=""))),
        Case("run", "two analyses same name", ["run", "s.toml", "--out", "o"],
             setup=_write("s.toml", two)),
        Case("run", "analysis name very long", ["run", "s.toml", "--out", "o"],
             setup=_write("s.toml", RUN_SCENE.format(name="a" * 300))),
        Case("run", "--out holds a user's a.json", ["run", "s.toml", "--out", "o"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")),
                          _write("o/a.json", "{}")), keep=("o/a.json",)),
        Case("run", "--out holds a fake summary", ["run", "s.toml", "--out", "o"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")),
                          _write("o/summary.json", '{"written_by": "flexsat run", "files":'
                                 ' ["a.json", "../mine.txt"]}'),
                          _write("o/a.json", "{}"))),
        Case("run", "--out is a file", ["run", "s.toml", "--out", "mine.txt"],
             setup=_write("s.toml", RUN_SCENE.format(name="a")), keep=("mine.txt",)),
        Case("run", "--out parent is a file", ["run", "s.toml", "--out", "mine.txt/o"],
             setup=_write("s.toml", RUN_SCENE.format(name="a")), keep=("mine.txt",)),
        Case("run", "--out in a missing folder", ["run", "s.toml", "--out", "no/o"],
             setup=_write("s.toml", RUN_SCENE.format(name="a"))),
        Case("run", "--out a frozen folder", ["run", "s.toml", "--out", "frozen"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")), _frozen)),
        Case("run", "--out inside a frozen folder", ["run", "s.toml", "--out", "frozen/o"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")), _frozen)),
        Case("run", "--out a symlink to a folder", ["run", "s.toml", "--out", "l"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")), _dir("real"),
                          _link("l", "{d}/real"))),
        Case("run", "--out /dev/null", ["run", "s.toml", "--out", "/dev/null"],
             setup=_write("s.toml", RUN_SCENE.format(name="a"))),
        Case("run", "default out, runs is a file", ["run", "s.toml"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")), _write("runs", "x")),
             keep=("runs",)),
        Case("run", "a.json is a symlink to mine.txt", ["run", "s.toml", "--out", "o"],
             setup=_chain(_write("s.toml", RUN_SCENE.format(name="a")), _dir("o"),
                          _link("o/a.json", "{d}/mine.txt")), keep=("mine.txt",)),
    ]


def _destinations(group: str, label: str, build: Callable[[str], list[str]],
                  suffix: str = ".csv", codes=(0, 2), writes: bool = True) -> list[Case]:
    """One command against every awkward destination (``build(path)`` gives its argv);
    ``writes=False`` leaves out the destinations it would write (a slow command)."""
    def outside(root: Path) -> None:
        (root / "outside").mkdir()
        (root / "outside" / f"theirs{suffix}").write_text("theirs\n")
        (root / f"mine{suffix}").write_text("a user's file\n")

    def with_outside(step=None):
        return _chain(outside, step) if step else outside

    cases = [
        Case(group, f"{label} -> folder", build(f"d{suffix}"), setup=with_outside(
            _dir(f"d{suffix}"))),
        Case(group, f"{label} -> /dev/full", build("/dev/full"), codes=(1, 2)),
        Case(group, f"{label} -> dangling link", build(f"dl{suffix}"), codes=codes,
             setup=with_outside(_link(f"dl{suffix}", "{d}/nowhere/x"))),
        Case(group, f"{label} -> link to a folder", build(f"ld{suffix}"), codes=codes,
             setup=with_outside(_chain(_dir("real"), _link(f"ld{suffix}", "{d}/real")))),
        Case(group, f"{label} -> missing folder", build(f"no/x{suffix}")),
        Case(group, f"{label} -> frozen folder", build(f"frozen/x{suffix}"), setup=_frozen),
        Case(group, f"{label} -> parent is a file", build(f"mine.txt/x{suffix}"),
             keep=("mine.txt",)),
        Case(group, f"{label} -> empty name", build("")),
        Case(group, f"{label} -> 250-char name", build("a" * (250 - len(suffix)) + suffix),
             codes=codes),
    ]
    if writes:
        cases += [
            Case(group, f"{label} -> /dev/null", build("/dev/null"), codes=codes),
            Case(group, f"{label} -> /dev/zero", build("/dev/zero"), codes=(0, 1, 2)),
            Case(group, f"{label} -> user's file", build(f"mine{suffix}"), codes=codes,
                 setup=with_outside()),
            Case(group, f"{label} -> link to user's file", build(f"l{suffix}"), codes=codes,
                 setup=with_outside(_link(f"l{suffix}", f"{{d}}/outside/theirs{suffix}"))),
            Case(group, f"{label} -> hard link to user's file", build(f"h{suffix}"),
                 codes=codes, setup=with_outside(lambda root: os.link(
                     root / "outside" / f"theirs{suffix}", root / f"h{suffix}"))),
        ]
    return cases


def output_cases() -> list[Case]:
    cases = []
    cases += _destinations("outputs", "simulate --csv", lambda p: [*SLEW, "--csv", p])
    cases += _destinations("outputs", "simulate --plot", lambda p: [*SLEW, "--plot", p],
                           suffix=".png")
    cases += _destinations("outputs", "campbell --csv", lambda p: [*CAMP, "--csv", p])
    cases += _destinations("outputs", "campbell --plot", lambda p: [*CAMP, "--plot", p],
                           suffix=".png")
    cases += _destinations("outputs", "modes --vtu", lambda p: ["modes", "--count", "2",
                                                                "--elements", "20", "--vtu",
                                                                p], suffix=".vtu")
    for ext in (".json", ".npz", ".mat"):
        cases += _destinations("outputs", f"linearize --out {ext}",
                               lambda p: ["linearize", "--modes", "3", "--out", p], suffix=ext)
    cases += _destinations("outputs", "validate-selection --out",
                           lambda p: ["validate-selection", "--quick", "--out", p],
                           suffix=".md", writes=False)
    cases += _destinations("outputs", "bench --out", lambda p: ["bench", "sweep", "--out", p],
                           suffix=".md", writes=False)
    cases += [
        Case("outputs", "simulate --csv and --plot same file", [*SLEW, "--csv", "a",
                                                                "--plot", "a"]),
        Case("outputs", "simulate --csv via ./ and abs", [*SLEW, "--csv", "a.csv", "--plot",
                                                          "{d}/a.csv"]),
        Case("outputs", "campbell --plot a.pdf", [*CAMP, "--plot", "c.pdf"]),
        Case("outputs", "campbell --plot a.xyz", [*CAMP, "--plot", "c.xyz"]),
        Case("outputs", "campbell --plot no suffix", [*CAMP, "--plot", "c"]),
        Case("outputs", "linearize --out x.mat", ["linearize", "--modes", "3", "--out", "p.mat"]),
        Case("outputs", "linearize --out x.npz", ["linearize", "--modes", "3", "--out", "p.npz"]),
        Case("outputs", "report --out a file", ["report", "--quick", "--out", "mine.txt"],
             keep=("mine.txt",)),
        Case("outputs", "report --out parent is a file", ["report", "--quick", "--out",
                                                          "mine.txt/r"], keep=("mine.txt",)),
        Case("outputs", "report --out /dev/null", ["report", "--quick", "--out", "/dev/null"]),
        Case("outputs", "report --out frozen", ["report", "--quick", "--out", "frozen/r"],
             setup=_frozen),
        Case("outputs", "report --out missing parent", ["report", "--quick", "--out",
                                                        "no/r"]),
        Case("outputs", "report --out /", ["report", "--quick", "--out", "/"]),
        Case("outputs", "report --out ..", ["report", "--quick", "--out", ".."]),
        Case("outputs", "report --out ''", ["report", "--quick", "--out", ""]),
    ]
    return cases


SW = ["sweep", "--kind", "frequencies", "--workers", "1", "--out", "sw"]


def sweep_cases() -> list[Case]:
    specs = ["omega", "omega=", "=1:2:3", "omega=1:2", "omega=1:2:3:4", "omega=1:2:0",
             "omega=1:2:-1", "omega=1:2:2.5", "omega=1:2:nan", "omega=0:1:10000000",
             "omega=nan,1", "omega=1,,2", "omega=1,", "colour=1,2", "modes=1.5",
             "modes=0:3:4", "omega=1:1:1", "omega=1:2:1", "omega = 1,2", "OMEGA=1",
             "tau0=1,2", "omega=1e308,1", "omega=0x10", "elements=5"]
    cases = [Case("sweep", f"--param {s!r}", [*SW, "--param", s], codes=(0, 1, 2))
             for s in specs]
    cases += [
        Case("sweep", "10**7 cases by product", [*SW, "--param", "omega=0:1:10000",
                                                 "--param", "length=1:2:1000"]),
        Case("sweep", "same name twice", [*SW, "--param", "omega=1,2", "--param",
                                          "omega=3"]),
        Case("sweep", "--count 0", [*SW, "--param", "omega=0,1", "--count", "0"]),
        Case("sweep", "--count 10**9", [*SW, "--param", "omega=0,1", "--count",
                                        "1000000000"], codes=(0, 1, 2)),
        Case("sweep", "--workers 0", [*SW[:-4], "--workers", "0", "--param", "omega=0",
                                      "--out", "sw"]),
        Case("sweep", "--workers 10**6", [*SW[:-4], "--workers", "1000000", "--param",
                                          "omega=0,1", "--out", "sw"], codes=(0, 1, 2),
             timeout=120),
        Case("sweep", "--rtol nan", [*SW, "--param", "omega=0", "--rtol", "nan"]),
        Case("sweep", "--atol-tip nan torque", ["sweep", "--param", "tau0=1", "--out", "sw",
                                                "--atol-tip", "nan", "--workers", "1"]),
        Case("sweep", "--out is a file", [*SW[:-1], "mine.txt", "--param", "omega=0"],
             keep=("mine.txt",)),
        Case("sweep", "--out parent missing", [*SW[:-1], "no/sw", "--param", "omega=0"]),
        Case("sweep", "--out parent is a file", [*SW[:-1], "mine.txt/sw", "--param",
                                                 "omega=0"], keep=("mine.txt",)),
        Case("sweep", "--out frozen", [*SW[:-1], "frozen", "--param", "omega=0"],
             setup=_frozen, codes=(1, 2)),
        Case("sweep", "--out /dev/null", [*SW[:-1], "/dev/null", "--param", "omega=0"]),
        Case("sweep", "--out holds a user's results.csv", [*SW, "--param", "omega=0"],
             setup=_write("sw/results.csv", "my,data\n1,2\n"), keep=("sw/results.csv",)),
        Case("sweep", "--out holds a user's summary.json", [*SW, "--param", "omega=0"],
             setup=_write("sw/summary.json", "{}\n"), keep=("sw/summary.json",)),
        Case("sweep", "results.csv is a link to a user's file", [*SW, "--param", "omega=0"],
             setup=_chain(_dir("sw"), _link("sw/results.csv", "{d}/mine.txt")),
             keep=("mine.txt",)),
        Case("sweep", "journal.jsonl is a folder", [*SW, "--param", "omega=0"],
             setup=_dir("sw/journal.jsonl"), codes=(1, 2)),
        Case("sweep", "journal binary", [*SW, "--param", "omega=0,1"],
             setup=_write("sw/journal.jsonl", bytes(range(256)))),
        Case("sweep", "journal truncated mid-line", [*SW, "--param", "omega=0,1"],
             setup=_write("sw/journal.jsonl", '{"key": "abc", "status": "ok", "res')),
        Case("sweep", "journal record without status", [*SW, "--param", "omega=0,1"],
             setup=_write("sw/journal.jsonl", '{"key": "abc"}\n')),
        Case("sweep", "journal record with NaN", [*SW, "--param", "omega=0,1"],
             setup=_write("sw/journal.jsonl", '{"key": "abc", "x": NaN}\n')),
        Case("sweep", "journal a JSON list line", [*SW, "--param", "omega=0,1"],
             setup=_write("sw/journal.jsonl", '[1, 2]\n"str"\n')),
        Case("sweep", "journal is a link to a user's file", [*SW, "--param", "omega=0"],
             setup=_chain(_dir("sw"), _link("sw/journal.jsonl", "{d}/mine.txt")),
             keep=("mine.txt",)),
        Case("sweep", "torque sweep, scene without hub inertia",
             ["sweep", "s.toml", "--param", "tau0=1,2", "--out", "sw", "--workers", "1"],
             setup=_write("s.toml", PAPER.replace("inertia = 500.0\n", ""))),
        Case("sweep", "--scheduler bad address", ["sweep", "--kind", "frequencies", "--out", "sw",
                                                  "--param", "omega=0", "--scheduler",
                                                  "tcp://256.0.0.1:1"], codes=(1, 2),
             timeout=120),
        Case("sweep", "--scheduler and --workers", ["sweep", "--kind", "frequencies",
                                                    "--param", "omega=0", "--out", "sw",
                                                    "--scheduler", "x", "--workers", "1"]),
    ]
    cases += _resume_cases()
    return cases


def _resume_cases() -> list[Case]:
    def first_run(params: list[str]):
        def setup(root: Path) -> None:
            subprocess.run([FLEXSAT, *SW, *params], cwd=root, capture_output=True, check=True)
        return setup

    def corrupt_csv(root: Path) -> None:
        text = (root / "sw" / "results.csv").read_text()
        (root / "sw" / "results.csv").write_text(text[: len(text) // 2])

    def truncate_journal(root: Path) -> None:
        data = (root / "sw" / "journal.jsonl").read_bytes()
        (root / "sw" / "journal.jsonl").write_bytes(data[: len(data) - 20])

    def resumed(root: Path, row: dict) -> list[str]:
        text = row["stdout"] + row["stderr"]
        match = re.search(r"ran (\d+), skipped (\d+)", text)
        return [] if match else ["no 'ran N, skipped M' in the output"]

    p1 = ["--param", "omega=0:2:3"]
    return [
        Case("sweep", "resume: same grid", [*SW, *p1], setup=first_run(p1), after=resumed),
        Case("sweep", "resume: other parameter set", [*SW, "--param", "omega=0:2:5"],
             setup=first_run(p1), after=resumed),
        Case("sweep", "resume: other parameter name", [*SW, "--param", "length=9,10"],
             setup=first_run(p1), after=resumed),
        Case("sweep", "resume: other kind", ["sweep", "--kind", "slew", "--param",
                                             "wf=1", "--param", "t_end=1", "--param",
                                             "modes=2", "--out", "sw", "--workers", "1"],
             setup=first_run(p1), after=resumed),
        Case("sweep", "resume: results.csv truncated", [*SW, *p1],
             setup=_chain(first_run(p1), corrupt_csv), after=resumed),
        Case("sweep", "resume: journal truncated", [*SW, *p1],
             setup=_chain(first_run(p1), truncate_journal), after=resumed),
        Case("sweep", "resume: --retry-failed with none", [*SW, *p1, "--retry-failed"],
             setup=first_run(p1), after=resumed),
    ]


def signal_cases() -> list[Case]:
    def no_partial(root: Path, row: dict) -> list[str]:
        flags = []
        if row["code"] != 130:
            flags.append(f"exit {row['code']} after SIGINT")
        if "interrupted" not in row["stderr"]:
            flags.append("no 'interrupted' message")
        return flags

    def resumes(root: Path, row: dict) -> list[str]:
        flags = no_partial(root, row)
        again = subprocess.run([FLEXSAT, *SW, "--param", "omega=0:5:3000", "--workers", "1"],
                               cwd=root, capture_output=True, text=True, timeout=600)
        match = re.search(r"ran (\d+), skipped (\d+)", again.stdout + again.stderr)
        if again.returncode != 0 or match is None:
            flags.append(f"rerun exit {again.returncode}: {again.stderr.strip()[-200:]}")
        elif int(match.group(2)) == 0:
            flags.append("rerun skipped nothing (journal lost?)")
        row["stderr_last"] += f" | rerun: {match.group(0) if match else '?'}"
        return flags

    return [
        # (400 s: the default 40 s now finishes within the 4 s before the signal)
        Case("signals", "simulate 40 modes, SIGINT", ["simulate", "torque", "--model",
                                                      "foam", "--modes", "40", "--t-end",
                                                      "400", "--csv", "t.csv", "--plot",
                                                      "t.png"],
             codes=(130,), sigint_after=4.0, after=no_partial),
        Case("signals", "sweep, SIGINT then resume", [*SW[:-2], "--out", "sw", "--param",
                                                      "omega=0:5:3000"],
             codes=(130,), sigint_after=4.0, after=resumes),
        Case("signals", "sweep processes, SIGINT", ["sweep", "--kind", "torque", "--param",
                                                    "tau0=100:300:40", "--out", "sw",
                                                    "--workers", "2"],
             codes=(130,), sigint_after=6.0, after=no_partial),
        Case("signals", "report, SIGINT", ["report", "--quick", "--out", "r"], codes=(130,),
             sigint_after=5.0, after=no_partial),
        Case("signals", "bench fe, SIGINT", ["bench", "--out", "b.md"], codes=(130,),
             sigint_after=5.0, after=no_partial),
        Case("signals", "validate-selection, SIGINT", ["validate-selection", "--out", "v.md"],
             codes=(130,), sigint_after=4.0, after=no_partial),
        Case("signals", "campbell fe 400 speeds, SIGINT", ["campbell", "--speeds", "0:5:3000",
                                                           "--csv", "c.csv"], codes=(130,),
             sigint_after=4.0, after=no_partial),
        Case("signals", "run paper scene, SIGINT", ["run", "s.toml", "--out", "o"],
             setup=lambda root: shutil.copy(Path(__file__).parents[1] / "scenes"
                                            / "paper_satellite.toml", root / "s.toml"),
             codes=(130,), sigint_after=1.5, after=no_partial),
    ]


def env_cases() -> list[Case]:
    return [
        Case("env", "LANG=C LC_ALL=C, non-ASCII message", ["linearize", "--scene", "s.toml",
                                                           "--out", "p.json"],
             env={"LANG": "C", "LC_ALL": "C"},
             setup=_write("s.toml", PAPER.replace("inertia = 500.0\n", ""))),
        Case("env", "PYTHONIOENCODING=ascii, non-ASCII message",
             ["linearize", "--scene", "s.toml", "--out", "p.json"],
             env={"PYTHONIOENCODING": "ascii", "LANG": "C", "LC_ALL": "C",
                  "PYTHONUTF8": "0"},
             setup=_write("s.toml", PAPER.replace("inertia = 500.0\n", ""))),
        Case("env", "PYTHONIOENCODING=ascii, campbell text", [*CAMP],
             env={"PYTHONIOENCODING": "ascii"}),
        Case("env", "PYTHONIOENCODING=ascii, campbell --help", ["campbell", "--help"],
             env={"PYTHONIOENCODING": "ascii"}),
        Case("env", "LANG=C, non-UTF-8 scene path", [*FREQ, "--scene", "caf\udce9.toml"],
             env={"LANG": "C", "LC_ALL": "C"}),
        Case("env", "HOME read-only", [*SLEW], env={"HOME": "{d}/frozen"}, setup=_frozen),
        Case("env", "HOME is a file", [*CAMP, "--plot", "c.png"], env={"HOME": "{d}/mine.txt",
                                                                      "MPLCONFIGDIR": "<unset>",
                                                                      "XDG_CACHE_HOME":
                                                                      "<unset>"}),
        Case("env", "MPLCONFIGDIR is a file", [*CAMP, "--plot", "c.png"],
             env={"MPLCONFIGDIR": "{d}/mine.txt"}),
        Case("env", "MPLCONFIGDIR frozen", [*CAMP, "--plot", "c.png"],
             env={"MPLCONFIGDIR": "{d}/frozen"}, setup=_frozen),
        Case("env", "NUMBA_CACHE_DIR a file", [*SLEW], env={"NUMBA_CACHE_DIR": "{d}/mine.txt"}),
        Case("env", "NUMBA_CACHE_DIR frozen", [*SLEW], env={"NUMBA_CACHE_DIR": "{d}/frozen"},
             setup=_frozen),
        Case("env", "NUMBA_CACHE_DIR empty string", [*SLEW], env={"NUMBA_CACHE_DIR": ""}),
        Case("env", "cwd frozen, simulate (no file)", [*SLEW], setup=_frozen),
        Case("env", "stdout closed: frequencies", [*FREQ], stdout="closed", codes=(0, 1)),
        Case("env", "stdout closed: simulate --csv", [*SLEW, "--csv", "t.csv"],
             stdout="closed", codes=(0, 1)),
        Case("env", "stdout /dev/full: frequencies", [*FREQ], stdout="devfull", codes=(1,)),
        Case("env", "stdout /dev/full: simulate --csv", [*SLEW, "--csv", "t.csv"],
             stdout="devfull", codes=(1,)),
        Case("env", "| head -1: campbell table", [*CAMP[:-2], "--speeds", "0:2:200"],
             stdout="head", codes=(0, 141)),
        Case("env", "| head -1: --help", ["--help"], stdout="head", codes=(0, 141)),
        Case("env", "| head -1: validate-selection --json", ["table2", "--json"],
             stdout="head", codes=(0, 141)),
        Case("env", "OMP_NUM_THREADS=abc", [*FREQ], env={"OMP_NUM_THREADS": "abc"}),
        Case("env", "FLEXSAT_DEBUG=1 on a usage error", [*FREQ, "--count", "0"],
             env={"FLEXSAT_DEBUG": "1"}),
        Case("env", "TMPDIR missing", [*SLEW, "--csv", "t.csv"], env={"TMPDIR": "/nonexist"}),
    ]


GROUPS = {"numbers": number_cases, "scenes": _scene_cases, "run": run_cases,
          "outputs": output_cases, "sweep": sweep_cases, "signals": signal_cases,
          "env": env_cases}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help="comma-separated groups: " + ", ".join(GROUPS))
    parser.add_argument("--case", help="run only cases whose name contains this text")
    parser.add_argument("--verbose", action="store_true", help="print each case's stdout")
    args = parser.parse_args()
    groups = args.only.split(",") if args.only else list(GROUPS)
    flagged = total = 0
    for group in groups:
        for case in GROUPS[group]():
            if args.case and args.case not in case.name:
                continue
            try:
                row = run_case(case)
            except Exception as exc:  # the case's own setup failed: say so, go on
                print(f"{group:8} | {case.name:45} | SETUP FAILED {exc!r}", flush=True)
                continue
            total += 1
            verdict = "FLAG " + "; ".join(row["flags"]) if row["flags"] else "ok"
            flagged += bool(row["flags"])
            changed = {k: v for k, v in row["diff"].items() if v}
            stop = f" stop {row['stop_s']:.1f}s" if row["stop_s"] is not None else ""
            print(f"{group:8} | {case.name:45} | exit {row['code']:>3} | {row['wall_s']:5.1f}s"
                  f"{stop} | {verdict} | {row['stderr_last'][:160]}"
                  + (f" | {changed}" if changed else ""), flush=True)
            if args.verbose:
                print(row["stdout"][:2000])
    print(f"{total} cases, {flagged} flagged")


if __name__ == "__main__":
    main()
