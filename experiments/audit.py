"""Hostile audit of flexsat's printed accuracy (not packaged; see experiments/README.md).

Runs the commands the selector validation (``flexsat validate-selection``) does not cover and
compares every answer with a TRUTH that does not come from the answer's own estimate:

- ``fe-ref``: the mesh route over-resolved, Richardson (h⁴) from NE_ref and 2·NE_ref
  (NE_ref = max(640, 4 × the answer's NE)): the other route for an assumed-mode answer, the
  same route much finer for a mesh answer;
- ``amm-ref``: assumed modes at n = 120 (free hub, where the mesh route has no hub), the same
  route much finer;
- ``analytic``: the non-rotating cantilever ω_k = β_k² √(EI/ρAL⁴), and the in-plane TLAM
  critical speed ω_1 (no tip mass).

The error measure is the product's own (docs/guide/accuracy.md): relative in √|ω²|, with ω²
measured against EI/(ρAL⁴) near zero, 1 where stability differs. ``met`` is judged on the
total error (discretization + what was left out), so the truth of a simplified answer is the
full model when the scene has an axial stiffness. Each case prints one row:

    case | command | estimate | true | tol | met | est/true | verdict

Verdicts: ``ok``; ``FAIL met`` (met but the true error exceeds the tolerance);
``FAIL est`` (estimate below 0.1× or above 10× the true error, true error above 1e-11);
``FAIL crash`` (traceback, exit code other than 0/1/2, or NaN/inf printed);
``FAIL unstable`` (an unstable truth not reported unstable).

Usage: ``python experiments/audit.py [--only GROUP[,GROUP]] [--markdown]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from compare.scenes.beam_scene import PAPER_SCENE, Scene, amm_satellite, fe_beam  # noqa: E402

FLOOR = 1e-11
BETA_L = (1.8751040687119611, 4.6940911329741745, 7.8547574382376126, 10.995540734875467,
          14.137168391046471)
TMP = Path(tempfile.mkdtemp(prefix="flexsat-audit-"))


@dataclass
class Row:
    group: str
    case: str
    command: str
    estimate: float | None
    true: float | None
    tol: float | None
    met: bool | None
    truth: str
    verdict: str = ""
    note: str = ""

    @property
    def ratio(self) -> float | None:
        if self.estimate is None or self.true is None or self.true <= FLOOR:
            return None
        return self.estimate / self.true


def judge(row: Row) -> Row:
    if row.verdict:
        return row
    bad = []
    if row.met and row.true is not None and row.tol is not None and row.true > row.tol:
        bad.append("met")
    r = row.ratio
    if r is not None and (r < 0.1 or r > 10):
        bad.append("est")
    if row.estimate is not None and row.true is not None and row.true <= FLOOR \
            and row.estimate > 10 * max(row.tol or 0, 1e-10) and row.met:
        bad.append("est")
    row.verdict = "FAIL " + ",".join(bad) if bad else "ok"
    return row


# ----------------------------------------------------------------------------- helpers

def cli(args: list[str]) -> tuple[int, str, str, float]:
    start = time.perf_counter()
    exe = Path(sys.executable).with_name("flexsat")
    proc = subprocess.run([str(exe), *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    return proc.returncode, proc.stdout, proc.stderr, time.perf_counter() - start


def crashed(rc: int, out: str, err: str) -> str | None:
    if "Traceback" in err or rc not in (0, 1, 2):
        return f"rc={rc}: {err.strip().splitlines()[-1] if err.strip() else ''}"
    if re.search(r"\b(nan|NaN|inf|Infinity)\b", out):
        return "NaN/inf printed"
    if rc == 2 or (rc == 1 and not out.strip() and not err.strip()):
        return None
    return None


def scale(scene: Scene) -> float:
    return scene.bending_stiffness / (scene.mass_per_length * scene.length**4)


def gaps(a, b, sc: float) -> float:
    """The product's error measure between eigenvalue arrays (a: answer, b: truth)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    flipped = (np.sign(a) != np.sign(b)) & (np.abs(a - b) > sc * 1e-9)
    g = np.abs(a - b) / np.maximum(np.abs(b), sc) / 2.0
    return float(np.max(np.where(flipped, 1.0, g)))


def fe_ref(scene: Scene, plane: str, model: str, speeds, count: int, full: bool,
           ne: int = 640) -> np.ndarray:
    """Richardson (h⁴) eigenvalues from ne and 2 ne elements (speeds × count)."""
    import fem_beam

    beam = fe_beam(scene, plane)
    extra = {"full": True} if full else {}
    out = []
    for w in speeds:
        a = np.array(fem_beam.frequencies(beam, w, model, count, ne, **extra)
                     .eigenvalues_rad2_s2[:count])
        b = np.array(fem_beam.frequencies(beam, w, model, count, 2 * ne, **extra)
                     .eigenvalues_rad2_s2[:count])
        out.append(b + (b - a) / 15.0)
    return np.array(out)


def free_ref(scene: Scene, plane: str, model: str, speeds, count: int, full: bool
             ) -> tuple[np.ndarray, str]:
    """Free-hub truth: the FE plant (hub degree of freedom added to the mesh) from 200 and
    400 elements, Richardson h⁴; for the full model (no FE plant) assumed modes at n = 120.
    (Assumed modes converge as n⁻³ with a tip mass: n = 120 is still 3e-7 off there.)"""
    from compare.plant import linearize_fe

    if full or scene.sections is not None or scene.tip_rotary_inertia or scene.tip_offset \
            or count > 10:
        # the FE plant takes uniform beams with a point tip mass only, and 400 elements do
        # not resolve many modes (mode 56 of the paper's beam: 4e-7 off)
        n = max(120, 4 * count)
        return (amm_ref(scene, plane, model, speeds, count, full, n=n),
                f"amm-ref n={n} free hub")
    beam = fe_beam(scene, plane)
    out = []
    for w in speeds:
        a, b = (np.array(linearize_fe(beam, scene.hub_inertia, w, model, modes=count,
                                      elements=ne).elastic_eigenvalues_rad2_s2)
                for ne in (200, 400))
        out.append(b + (b - a) / 15.0)
    return np.array(out), "fe plant NE=200/400 (free hub)"


def amm_ref(scene: Scene, plane: str, model: str, speeds, count: int, full: bool,
            hub: str = "free", n: int = 120) -> np.ndarray:
    import amm

    sat = amm_satellite(scene, plane, hub=hub)
    return np.array([amm.frequencies(sat, w, model, n, hub=hub, full=full)
                     .eigenvalues_rad2_s2[:count] for w in speeds])


def write_scene(name: str, *, slenderness: float | None = 1000.0, tip: float = 0.0,
                hub: float = 0.0, sections: list[tuple[float, float, float]] | None = None,
                inertia: float = 100.0, rotary: float = 0.0, offset: float = 0.0
                ) -> tuple[Path, Scene]:
    """A scene with ρA = EI = L = 1 (γ = Ω), written to TOML, and its Scene."""
    from compare.scenes.beam_scene import load_scene

    lines = ["[beam]", "length = 1.0"]
    if sections is None:
        lines += ["mass_per_length_kg_m = 1.0", "bending_stiffness_n_m2 = 1.0"]
        if slenderness is not None:
            lines.append(f"axial_stiffness_n = {slenderness**2!r}")
    else:
        for x, ra, ei in sections:
            lines += ["[[beam.sections]]", f"x_m = {x!r}", f"mass_per_length_kg_m = {ra!r}",
                      f"bending_stiffness_n_m2 = {ei!r}"]
            if slenderness is not None:
                lines.append(f"axial_stiffness_n = {ei * slenderness**2!r}")
    lines += ["[tip]", f"mass = {tip!r}", f"rotary_inertia = {rotary!r}",
              f"offset = {offset!r}", "[hub]", f"radius = {hub!r}", f"inertia = {inertia!r}"]
    path = TMP / f"{name}.toml"
    path.write_text("\n".join(lines) + "\n")
    return path, load_scene(path)


PAPER = (None, PAPER_SCENE)


# ----------------------------------------------------------------------------- frequencies

def frequencies_case(group: str, case: str, scene_file, scene: Scene, *, model="foam",
                     omega=1.0, count=5, plane="in", method=None, modes=None, elements=None,
                     full=False, rtol=1e-6, hub=None, simplified=False) -> Row:
    args = ["frequencies", "--model", model, "--omega", repr(omega), "--count", str(count),
            "--plane", plane, "--rtol", repr(rtol), "--json"]
    if scene_file:
        args += ["--scene", str(scene_file)]
    method = "amm" if modes is not None or hub else ("fe" if elements is not None else method)
    for flag, value in (("--method", method), ("--modes", modes), ("--elements", elements),
                        ("--hub", hub)):
        if value is not None:
            args += [flag, str(value)]
    if full:
        args.append("--full")
    if simplified:
        args.append("--simplified")
    command = "flexsat " + " ".join(a for a in args if a != "--json")
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why:
        return Row(group, case, command, None, None, rtol, None, "-", "FAIL crash", why)
    if rc != 0:
        return Row(group, case, command, None, None, rtol, None, "-", "refused",
                   err.strip().splitlines()[-1][:110] if err.strip() else f"rc={rc}")
    d = json.loads(out)
    lam = np.array(d["eigenvalues_rad2_s2"])[None, :]
    route = d["method"]
    chosen_full = d["model_record"]["full"]
    size = d.get("elements") or d.get("modes")
    sc = scale(scene)
    free = (hub == "free")
    # the truth of the same equations, and of the full model for the total error
    # the full model's spectrum is the product's reference for what the simplified one
    # leaves out (out of plane it adds uncoupled axial modes among the lowest ones)
    axial = scene.axial_known
    if free:
        disc_ref, truth = free_ref(scene, plane, model, [omega], count, chosen_full)
        tot_ref = (free_ref(scene, plane, model, [omega], count, True)[0]
                   if axial and not chosen_full else disc_ref)
    else:
        ne = max(640, 4 * size) if route == "fe" else 640
        disc_ref = fe_ref(scene, plane, model, [omega], count, chosen_full, ne)
        tot_ref = (disc_ref if chosen_full or not axial
                   else fe_ref(scene, plane, model, [omega], count, True, ne))
        truth = f"fe-ref NE={ne}/{2 * ne}" + (" full" if chosen_full else "")
    true_disc = gaps(lam, disc_ref, sc)
    true_tot = gaps(lam, tot_ref, sc)
    note = f"{route} {size}{' full' if chosen_full else ''}"
    # an unstable truth must be reported unstable with a growth rate
    if np.any(tot_ref[0] < -sc * 1e-6) and not any(not s for s in d["stable"]):
        # a simplified answer that says NOT MET by >= 1 admits it is wrong in kind, but
        # does not name the instability
        admitted = not d["met"] and d["total_estimated_error"] >= 1.0
        return Row(group, case, command, d["total_estimated_error"], true_tot, rtol,
                   d["met"], truth, "WARN unstable unnamed" if admitted else "FAIL unstable",
                   note + "; the full model diverges, the simplified answer is stable")
    row = Row(group, case, command, d["estimated_error"], true_disc, rtol, None, truth,
              note=note)
    row = judge(row)
    # the total: met against the full truth
    tot = Row(group, case, command, d["total_estimated_error"], true_tot, rtol, d["met"],
              truth)
    tot = judge(tot)
    if tot.verdict != "ok" and row.verdict == "ok":
        row.verdict = tot.verdict + " (total)"
    row.met = d["met"]
    row.note = note + f"; total est {d['total_estimated_error']:.1e} true {true_tot:.1e}"
    return row


def group_frequencies() -> list[Row]:
    rows = []
    P = PAPER
    for count in (10, 20, 40):
        for plane in ("in", "out"):
            rows.append(frequencies_case("freq-count", f"paper count {count} {plane}", *P,
                                         omega=5.0, count=count, plane=plane))
    rows.append(frequencies_case("freq-count", "paper count 20 amm", *P, omega=1.0, count=20,
                                 method="amm", rtol=1e-3, plane="out"))
    rows.append(frequencies_case("freq-count", "paper count 40 --modes 40 --simplified", *P,
                                 omega=5.0, count=40, modes=40, rtol=1e-5, simplified=True))
    for plane in ("in", "out"):
        rows.append(frequencies_case("freq-count", f"paper count 12 --simplified {plane}", *P,
                                     omega=5.0, count=12, rtol=1e-5, simplified=True,
                                     plane=plane))
    for m in (2, 3, 5):
        rows.append(frequencies_case("freq-explicit", f"paper --modes {m}", *P, omega=5.0,
                                     count=min(m, 3), modes=m, plane="out"))
    for ne in (1, 2, 4, 8):
        rows.append(frequencies_case("freq-explicit", f"paper --elements {ne}", *P, omega=5.0,
                                     count=3, elements=ne, plane="out"))
    rows.append(frequencies_case("freq-explicit", "paper --elements 3 count 5", *P,
                                 omega=20.0, count=5, elements=3, plane="out"))
    for method in ("fe", "amm"):
        rows.append(frequencies_case("freq-full", f"paper --full {method} 20 rad/s", *P,
                                     omega=20.0, count=5, method=method, full=True))
        rows.append(frequencies_case("freq-full", f"paper --full {method} count 10", *P,
                                     omega=5.0, count=10, method=method, full=True, rtol=1e-4))
    rows.append(frequencies_case("freq-full", "paper --full --modes 3", *P, omega=5.0,
                                 count=3, modes=3, full=True))
    rows.append(frequencies_case("freq-full", "paper --full --elements 4", *P, omega=5.0,
                                 count=3, elements=4, full=True))
    # TLAM past its critical speed (1.883 rad/s; the second at 11.80 rad/s)
    for omega in (1.9, 2.5, 5.0, 12.0, 20.0):
        for method in ("fe", "amm"):
            rows.append(frequencies_case("tlam-past", f"paper tlam {omega} {method}", *P,
                                         model="tlam", omega=omega, count=3, method=method))
    rows.append(frequencies_case("tlam-past", "paper tlam 2.5 --elements 4", *P, model="tlam",
                                 omega=2.5, count=3, elements=4))
    rows.append(frequencies_case("tlam-past", "paper tlam 2.5 free hub", *P, model="tlam",
                                 omega=2.5, count=3, hub="free"))
    path, scene = write_scene("tlam-tip1", tip=1.0, hub=0.5)
    for omega in (2.0, 5.0, 25.0):
        for method in ("fe", "amm"):
            rows.append(frequencies_case("tlam-past", f"tip1 tlam γ={omega} {method}", path,
                                         scene, model="tlam", omega=omega, count=3,
                                         method=method, rtol=1e-4))
    rows.append(frequencies_case("tlam-past", "tip1 tlam γ=5 --modes 3", path, scene,
                                 model="tlam", omega=5.0, count=3, modes=3))
    rows.append(frequencies_case("freq-count", "paper --modes 40 count 40", *P, omega=5.0,
                                 count=40, modes=40, plane="out"))
    rows.append(frequencies_case("freq-count", "paper --modes 20 count 20 in", *P,
                                 omega=5.0, count=20, modes=20))
    path, scene = write_scene("tipbody", tip=1.0, rotary=0.05, offset=0.1, hub=0.3)
    for model in ("foam", "tlam"):
        for plane in ("in", "out"):
            rows.append(frequencies_case("tipbody", f"tip body {model} γ=10 {plane}", path,
                                         scene, model=model, omega=10.0, count=4,
                                         plane=plane, rtol=1e-5))
    rows.append(frequencies_case("tipbody", "tip body γ=10 free hub", path, scene,
                                 omega=10.0, count=3, hub="free", rtol=1e-3))
    rows.append(critical_case("tipbody", "tip body tlam critical fe", path, scene,
                              method="fe"))
    rows.append(critical_case("tipbody", "tip body tlam critical amm", path, scene,
                              method="amm", rtol=1e-5))
    return rows


def group_scenes() -> list[Row]:
    rows = []
    specs = {
        "tip2": dict(tip=2.0, hub=0.0), "hub2": dict(hub=2.0), "slender20": dict(slenderness=20),
        "tip2-hub2-s20": dict(tip=2.0, hub=2.0, slenderness=20),
        "taper": dict(sections=[(0.0, 1.5, 2.0), (0.5, 1.0, 1.0), (1.0, 0.5, 0.3)]),
    }
    for name, spec in specs.items():
        path, scene = write_scene(name, **spec)
        for gamma in (0.0, 10.0, 50.0):
            for plane in ("in", "out"):
                if gamma == 0.0 and plane == "out":
                    continue
                for rtol in (1e-3, 1e-6):
                    rows.append(frequencies_case("scenes", f"{name} γ={gamma:g} {plane}", path,
                                                 scene, omega=gamma, count=4, plane=plane,
                                                 rtol=rtol))
        rows.append(frequencies_case("scenes", f"{name} γ=10 free hub", path, scene,
                                     omega=10.0, count=3, hub="free", rtol=1e-6))
        rows.append(frequencies_case("scenes", f"{name} γ=10 --modes 4", path, scene,
                                     omega=10.0, count=3, modes=4))
        rows.append(frequencies_case("scenes", f"{name} γ=50 --elements 6", path, scene,
                                     omega=50.0, count=3, elements=6, plane="out"))
        for plane in ("in", "out"):
            rows.append(frequencies_case("scenes", f"{name} γ=50 {plane} --full", path, scene,
                                         omega=50.0, count=4, plane=plane, full=True,
                                         rtol=1e-4))
    return rows


def group_analytic() -> list[Row]:
    """Non-rotating cantilever against β_k² √(EI/ρAL⁴), independent of both routes."""
    rows = []
    sc = PAPER_SCENE
    w0 = math.sqrt(sc.bending_stiffness / (sc.mass_per_length * sc.length**4))
    exact = np.array([(b**2 * w0) ** 2 for b in BETA_L])
    for args in ([], ["--method", "amm"], ["--elements", "3"],
                 ["--method", "amm", "--modes", "5"]):
        argv = ["frequencies", "--model", "natural", "--omega", "0", "--count", "5", "--json",
                "--plane", "out", *args]
        rc, out, err, _ = cli(argv)
        command = "flexsat " + " ".join(a for a in argv if a != "--json")
        why = crashed(rc, out, err)
        if why or rc != 0:
            rows.append(Row("analytic", "cantilever", command, None, None, 1e-6, None,
                            "analytic", "FAIL crash" if why else "refused", why or err[-100:]))
            continue
        d = json.loads(out)
        true = gaps(d["eigenvalues_rad2_s2"], exact, scale(sc))
        rows.append(judge(Row("analytic", "cantilever rest " + " ".join(args), command,
                              d["estimated_error"], true, 1e-6, d["met"], "analytic β_k")))
    return rows


# ----------------------------------------------------------------------------- critical speed

def critical_truth(scene: Scene, plane: str, model: str, full: bool) -> float | None:
    import fem_beam

    beam = fe_beam(scene, plane)
    extra = {"full": True} if full else {}
    a = fem_beam.critical_speed(beam, model, 512, **extra)
    b = fem_beam.critical_speed(beam, model, 1024, **extra)
    if a is None or b is None:
        return None if a is None and b is None else float("nan")
    return b + (b - a) / 15.0


def critical_case(group, case, scene_file, scene, *, model="tlam", plane="in", method=None,
                  modes=None, elements=None, full=False, rtol=1e-6) -> Row:
    args = ["critical-speed", "--model", model, "--plane", plane, "--rtol", repr(rtol),
            "--json"]
    if scene_file:
        args += ["--scene", str(scene_file)]
    method = "amm" if modes is not None else ("fe" if elements is not None else method)
    for flag, value in (("--method", method), ("--modes", modes), ("--elements", elements)):
        if value is not None:
            args += [flag, str(value)]
    if full:
        args.append("--full")
    command = "flexsat " + " ".join(a for a in args if a != "--json")
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why:
        return Row(group, case, command, None, None, rtol, None, "-", "FAIL crash", why)
    if rc != 0:
        return Row(group, case, command, None, None, rtol, None, "-", "refused",
                   (err.strip().splitlines() or [f"rc={rc}"])[-1][:110])
    d = json.loads(out)
    value = d["critical_speed_rad_s"]
    truth = critical_truth(scene, plane, model, full)
    note = f"{d['model_record']['route']} {d.get('elements') or d.get('modes')}: {value}"
    if truth is None or value is None:
        true = 0.0 if truth is value else 1.0
    else:
        true = abs(value - truth) / truth
    return judge(Row(group, case, command, d["estimated_error"], true, rtol, d["met"],
                     "fe-ref crit NE=512/1024" + (" full" if full else ""), note=note))


def group_critical() -> list[Row]:
    rows = []
    P = PAPER
    # analytic check first: TLAM in-plane = ω_1
    sc = PAPER_SCENE
    w1 = BETA_L[0] ** 2 * math.sqrt(sc.bending_stiffness / (sc.mass_per_length * sc.length**4))
    rc, out, err, _ = cli(["critical-speed", "--json"])
    d = json.loads(out)
    rows.append(judge(Row("critical", "paper default (analytic)", "flexsat critical-speed",
                          d["estimated_error"], abs(d["critical_speed_rad_s"] - w1) / w1,
                          1e-6, d["met"], "analytic ω_1")))
    for method in ("fe", "amm"):
        rows.append(critical_case("critical", f"paper {method}", *P, method=method))
    for m in (1, 2, 3):
        rows.append(critical_case("critical", f"paper --modes {m}", *P, modes=m))
    for ne in (1, 2, 3, 4, 8):
        rows.append(critical_case("critical", f"paper --elements {ne}", *P, elements=ne))
    rows.append(critical_case("critical", "paper foam --full", *P, model="foam", full=True,
                              rtol=1e-6))
    rows.append(critical_case("critical", "paper tlam --full", *P, model="tlam", full=True))
    rows.append(critical_case("critical", "paper foam --full --elements 4", *P, model="foam",
                              full=True, elements=4))
    rows.append(critical_case("critical", "paper tlam out", *P, plane="out"))
    rows.append(critical_case("critical", "paper foam", *P, model="foam"))
    for name, spec in {"tip2": dict(tip=2.0), "hub2": dict(hub=2.0),
                       "slender20": dict(slenderness=20),
                       "taper": dict(sections=[(0.0, 1.5, 2.0), (0.5, 1.0, 1.0),
                                               (1.0, 0.5, 0.3)])}.items():
        path, scene = write_scene("crit-" + name, **spec)
        for method in ("fe", "amm"):
            rows.append(critical_case("critical", f"{name} {method}", path, scene,
                                      method=method))
        rows.append(critical_case("critical", f"{name} --modes 4", path, scene, modes=4))
        rows.append(critical_case("critical", f"{name} --elements 4", path, scene,
                                  elements=4))
        rows.append(critical_case("critical", f"{name} foam --full", path, scene,
                                  model="foam", full=True, rtol=1e-4))
    return rows


# ----------------------------------------------------------------------------- campbell

def campbell_case(group, case, scene_file, scene, *, model="foam", plane="in", speeds=(0, 20),
                  points=5, count=3, method=None, modes=None, elements=None, full=False,
                  rtol=1e-6, per_rev=None, simplified=False) -> list[Row]:
    csv = TMP / f"campbell-{abs(hash(case))}.csv"
    args = ["campbell", "--model", model, "--plane", plane, "--count", str(count),
            "--speeds", f"{speeds[0]}:{speeds[1]}:{points}", "--rtol", repr(rtol),
            "--csv", str(csv)]
    if scene_file:
        args += ["--scene", str(scene_file)]
    method = "amm" if modes is not None else ("fe" if elements is not None else method)
    for flag, value in (("--method", method), ("--modes", modes), ("--elements", elements),
                        ("--per-rev", per_rev)):
        if value is not None:
            args += [flag, str(value)]
    if full:
        args.append("--full")
    if simplified:
        args.append("--simplified")
    command = "flexsat " + " ".join(a for a in args if not a.startswith(str(TMP)))
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why:
        return [Row(group, case, command, None, None, rtol, None, "-", "FAIL crash", why)]
    if rc != 0:
        return [Row(group, case, command, None, None, rtol, None, "-", "refused",
                    (err.strip().splitlines() or [f"rc={rc}"])[-1][:110])]
    est = re.search(r"estimated error ([0-9.e+-]+) relative", out)
    estimate = float(est.group(1)) if est else None
    met = "NOT MET" not in out and estimate is not None
    data = np.genfromtxt(csv, delimiter=",", names=True)
    omegas = np.atleast_1d(data["omega_rad_s"])
    cols = [n for n in data.dtype.names if n.endswith("_eigenvalue_rad2_s2")]
    lam = np.array([np.atleast_1d(data[c]) for c in cols]).T
    ne = max(640, 4 * (elements or 0))
    sc = scale(scene)

    def worst_against(reference):
        # tracked modes keep their identity, so a mode from above may pass below them: each
        # tracked value against the nearest of the reference's lowest count + 3 (those the
        # sweep solves and tracks among)
        out = 0.0
        for i in range(len(omegas)):
            near = [reference[i][np.argmin(np.abs(np.sqrt(np.abs(reference[i]))
                                                  - math.sqrt(abs(v))))] for v in lam[i]]
            out = max(out, gaps(lam[i], near, sc))
        return out

    # the commands decide on the axial field themselves unless --full/--simplified is given
    label = re.search(r"model (\S+ \S+ (full|simplified)) \(", out)
    full = full or bool(label and label.group(2) == "full")
    worst = worst_against(fe_ref(scene, plane, model, omegas, count + 3, full, ne))
    axial = scene.axial_known and plane == "in" and not full
    note = ""
    if axial:
        worst_tot = worst_against(fe_ref(scene, plane, model, omegas, count + 3, True, ne))
        note = f"vs full model {worst_tot:.1e}"
    rows = [judge(Row(group, case, command, estimate, worst, rtol, met,
                      f"fe-ref NE={ne}/{2 * ne} each speed", note=note))]
    if axial and met and worst_tot > rtol:
        rows[0].verdict = "FAIL met (axial left out, not in budget)"
    # per-rev crossings: the printed interpolation bound against the root of ω²(Ω) = k²Ω²
    for m in re.finditer(r"(\d+)P crossing: mode (\d+)(?: \(\w+\))? at ([0-9.e+-]+) rad/s.*?"
                         r"interpolation error <= ([0-9.e+-]+) rad/s", out):
        k, mode, at, bound = int(m.group(1)), int(m.group(2)), float(m.group(3)), \
            float(m.group(4))
        true_at = crossing_truth(scene, plane, model, full, k, at, count)
        if true_at is None:
            continue
        err_abs = abs(at - true_at)
        # the speed is printed to 6 significant digits: half a unit of the last is rounding
        rounding = 0.5 * 10 ** (math.floor(math.log10(abs(at))) - 5) if at else 0.0
        rows.append(judge(Row(group, f"{case} {k}P crossing mode {mode}", command,
                              bound, err_abs, None, None,
                              "fe NE=640 root of ω²(Ω) = k²Ω²",
                              note=f"printed {at:.6g}, true {true_at:.8g} rad/s")))
        if err_abs > bound + rounding + 2e-7 * true_at:
            rows[-1].verdict = "FAIL bound"
        elif err_abs > bound:
            rows[-1].verdict = "ok (within print rounding + model error)"
    return rows


def crossing_truth(scene, plane, model, full, k, guess, count):
    """The per-rev crossing nearest ``guess``: some lowest-``count`` ω(Ω) equal to kΩ."""
    from scipy.optimize import brentq

    import fem_beam

    beam = fe_beam(scene, plane)
    extra = {"full": True} if full else {}

    def f(j, w):
        lam = fem_beam.frequencies(beam, w, model, count, 640, **extra).eigenvalues_rad2_s2[j]
        return lam - (k * w) ** 2

    best = None
    for j in range(count):
        lo, hi = guess * 0.8, guess * 1.25
        try:
            if f(j, lo) * f(j, hi) < 0:
                root = brentq(lambda w, j=j: f(j, w), lo, hi, xtol=1e-12)
                if best is None or abs(root - guess) < abs(best - guess):
                    best = root
        except ValueError:
            continue
    return best


def group_campbell() -> list[Row]:
    rows = []
    P = PAPER
    rows += campbell_case("campbell", "paper foam 0:20", *P, per_rev="1,2")
    rows += campbell_case("campbell", "paper foam amm 0:20", *P, method="amm", per_rev="1,2")
    rows += campbell_case("campbell", "paper foam 0:60 out", *P, plane="out", speeds=(0, 60),
                          points=7)
    rows += campbell_case("campbell", "paper tlam 0:20 amm", *P, model="tlam", method="amm")
    rows += campbell_case("campbell", "paper tlam 0:20 fe", *P, model="tlam")
    rows += campbell_case("campbell", "paper foam 0:20 --simplified", *P, simplified=True)
    rows += campbell_case("campbell", "paper foam 0:20 amm --simplified rtol 1e-3", *P,
                          simplified=True, method="amm", rtol=1e-3)
    rows += campbell_case("campbell", "paper foam --elements 4", *P, elements=4, plane="out")
    rows += campbell_case("campbell", "paper foam --modes 3", *P, modes=3, plane="out")
    rows += campbell_case("campbell", "paper foam --full fe 0:40", *P, full=True,
                          speeds=(0, 40), rtol=1e-4)
    rows += campbell_case("campbell", "paper foam --full amm 0:40", *P, full=True,
                          method="amm", speeds=(0, 40), rtol=1e-4)
    path, scene = write_scene("camp-tip2", tip=2.0)
    rows += campbell_case("campbell", "tip2 γ 0:50 out", path, scene, plane="out",
                          speeds=(0, 50), points=6, per_rev="1,2,3")
    path, scene = write_scene("camp-s20", slenderness=20)
    rows += campbell_case("campbell", "s20 γ 0:50 in", path, scene, speeds=(0, 50), points=6,
                          rtol=1e-4)
    return rows


# ----------------------------------------------------------------------------- linearize

def linearize_case(group, case, scene_file, scene, *, method="amm", model="foam", omega=1.0,
                   modes=5, elements=None, full=False, plane="in") -> Row:
    out_file = TMP / f"plant-{abs(hash(case))}.json"
    args = ["linearize", "--method", method, "--model", model, "--omega", repr(omega),
            "--modes", str(modes), "--plane", plane, "--out", str(out_file)]
    if scene_file:
        args += ["--scene", str(scene_file)]
    if elements is not None:
        args += ["--elements", str(elements)]
    if full:
        args.append("--full")
    command = "flexsat " + " ".join(a for a in args if not a.startswith(str(TMP)))
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why:
        return Row(group, case, command, None, None, None, None, "-", "FAIL crash", why)
    if rc != 0:
        return Row(group, case, command, None, None, None, None, "-", "refused",
                   (err.strip().splitlines() or [f"rc={rc}"])[-1][:110])
    d = json.loads(out_file.read_text())
    meta = d.get("metadata", d)
    lam = np.array(meta["elastic_eigenvalues_rad2_s2"], float)
    errs = [e if e is not None else math.inf for e in meta["eigenvalue_errors_rel"]]
    ref, truth = free_ref(scene, plane, model, [omega], len(lam), full)
    ref = ref[0]
    if full:
        # the full model interleaves axial and bending modes: each mode against the nearest
        every = amm_ref(scene, plane, model, [omega], 240, True)[0]
        roots = np.sqrt(np.abs(every))
        ref = np.array([every[np.argmin(np.abs(roots - math.sqrt(abs(v))))] for v in lam])
    # the plant's own measure: |√|a| − √|b|| / √|b| mode by mode, 1 where stability differs
    per_mode = [1.0 if np.sign(lam[k]) != np.sign(ref[k]) else
                abs(math.sqrt(abs(lam[k])) - math.sqrt(abs(ref[k]))) / math.sqrt(abs(ref[k]))
                for k in range(len(lam))]
    # the worst ratio over modes
    ratios = [(e / t if t > FLOOR else None) for e, t in zip(errs, per_mode, strict=True)]
    worst = min((r for r in ratios if r is not None), default=None)
    k = ratios.index(worst) if worst is not None else int(np.argmax(per_mode))
    row = Row(group, case, command, errs[k], per_mode[k], None, None,
              truth, note=f"mode {k + 1} (worst est/true); "
              f"highest ratio {max((r for r in ratios if r), default=0):.2g}")
    return judge(row)


def group_linearize() -> list[Row]:
    rows = []
    P = PAPER
    for method in ("amm", "fe"):
        for omega in (0.0, 1.0, 10.0):
            for modes in (2, 5):
                rows.append(linearize_case("linearize", f"paper {method} Ω={omega} m={modes}",
                                           *P, method=method, omega=omega, modes=modes))
        rows.append(linearize_case("linearize", f"paper {method} tlam 2.5", *P, method=method,
                                   model="tlam", omega=2.5, modes=3))
        rows.append(linearize_case("linearize", f"paper {method} out Ω=5", *P, method=method,
                                   omega=5.0, plane="out"))
    rows.append(linearize_case("linearize", "paper fe --elements 2", *P, method="fe",
                               elements=2, modes=3, omega=5.0))
    rows.append(linearize_case("linearize", "paper amm --full Ω=10", *P, full=True,
                               omega=10.0, modes=4))
    for kw in (dict(modes=1, omega=1.0), dict(modes=1, omega=1.0, full=True),
               dict(modes=60, omega=5.0), dict(modes=5, omega=5.0, full=True, plane="out"),
               dict(modes=3, model="tlam", omega=15.0, full=True)):
        rows.append(linearize_case("linearize", "paper amm " + " ".join(
            f"{k}={v}" for k, v in kw.items()), *P, **kw))
    rows.append(linearize_case("linearize", "paper fe --modes 20 (default mesh)", *P,
                               method="fe", modes=20, omega=5.0))
    rows.append(linearize_case("linearize", "paper fe --elements 1", *P, method="fe",
                               modes=1, omega=0.0, elements=1))
    path, scene = write_scene("lin-tip2", tip=2.0, inertia=10.0)
    for method in ("amm", "fe"):
        rows.append(linearize_case("linearize", f"tip2 {method} γ=10", path, scene,
                                   method=method, omega=10.0, modes=4))
    return rows


# ----------------------------------------------------------------------------- modes

def group_modes() -> list[Row]:
    rows = []
    for extra, rtol in (([], 1e-3), (["--elements", "4"], 1e-3), (["--elements", "2"], 1e-3),
                        (["--full"], 1e-3)):
        vtu = TMP / "modes.vtu"
        argv = ["modes", "--omega", "5", "--count", "3", "--rtol", repr(rtol), "--vtu", str(vtu),
                *extra]
        command = "flexsat " + " ".join(a for a in argv if not a.startswith(str(TMP)))
        rc, out, err, _ = cli(argv)
        why = crashed(rc, out, err)
        if why or rc != 0:
            rows.append(Row("modes", " ".join(extra) or "default", command, None, None, rtol,
                            None, "-", "FAIL crash" if why else "refused", why or err[-100:]))
            continue
        hz = [float(x) for x in re.findall(r"([0-9.]+) Hz", out.splitlines()[0])]
        est = float(re.search(r"estimated error ([0-9.e+-]+)", out).group(1))
        total = re.search(r"total estimated error ([0-9.e+-]+)", out)
        met = "NOT MET" not in out
        full = "--full" in extra
        ref = fe_ref(PAPER_SCENE, "in", "foam", [5.0], 3, True)[0]
        lam = (2 * math.pi * np.array(hz)) ** 2
        true = gaps(lam, ref, scale(PAPER_SCENE))
        row = Row("modes", " ".join(extra) or "default", command,
                  float(total.group(1)) if total else est, true, rtol, met,
                  "fe-ref NE=640/1280 full (printed Hz, 6 digits)",
                  note="" if full else "total vs full model")
        rows.append(judge(row))
    return rows


# ----------------------------------------------------------------------------- run

def group_run() -> list[Row]:
    rows = []
    for scene_path in sorted((ROOT / "scenes").glob("*.toml")):
        out_dir = TMP / ("run-" + scene_path.stem)
        command = f"flexsat run scenes/{scene_path.name}"
        rc, out, err, _ = cli(["run", str(scene_path), "--out", str(out_dir)])
        why = crashed(rc, out, err)
        if why:
            rows.append(Row("run", scene_path.stem, command, None, None, None, None, "-",
                            "FAIL crash", why))
            continue
        from compare.scenes.beam_scene import load_scene

        scene = load_scene(scene_path)
        for result_file in sorted(out_dir.glob("*.json")):
            if result_file.name == "summary.json":
                continue
            d = json.loads(result_file.read_text())
            for res in d.get("results", []):
                rows.append(run_result_row(scene_path.stem, d["name"], command, scene, res))
    return rows


def run_result_row(stem, name, command, scene, res) -> Row:
    kind = res.get("kind")
    tol, met = res.get("tolerance"), res.get("met")
    est = res.get("total_estimated_error")
    case = f"{stem}/{name} {kind} {res.get('plane', '')}"
    if kind in ("frequencies", "campbell") and res.get("hub", "prescribed") == "prescribed":
        lam = np.array(res["eigenvalues_rad2_s2"])
        speeds = res["speeds_rad_s"]
        full = res["model"]["full"] or scene.axial_known
        ref = fe_ref(scene, res["plane"], res["spin_model"], speeds, res["count"], full)
        true = max(gaps(lam[i], ref[i], scale(scene)) for i in range(len(speeds)))
        return judge(Row("run", case, command, est, true, tol, met,
                         "fe-ref NE=640/1280" + (" full" if full else ""),
                         note=f"{res['model']['route']} "
                              f"{res['model'].get('NE') or res['model'].get('n')}"))
    if kind == "frequencies":  # free hub
        lam = np.array(res["eigenvalues_rad2_s2"])
        speeds = res["speeds_rad_s"]
        full = scene.axial_known
        ref, truth = free_ref(scene, res["plane"], res["spin_model"], speeds, res["count"],
                              full)
        true = max(gaps(lam[i], ref[i], scale(scene)) for i in range(len(speeds)))
        return judge(Row("run", case, command, est, true, tol, met, truth))
    if kind == "critical-speed":
        value = res["critical_speed_rad_s"]
        truth = critical_truth(scene, res["plane"], res["spin_model"], False)
        true = abs(value - truth) / truth if value and truth else (0.0 if value == truth else 1)
        return judge(Row("run", case, command, est, true, tol, met, "fe-ref crit NE=512/1024"))
    return Row("run", case, command, est, None, tol, met, "(maneuver: validate-selection)",
               "not checked")


# ----------------------------------------------------------------------------- main

GROUPS = {"analytic": group_analytic, "freq": group_frequencies, "scenes": group_scenes,
          "critical": group_critical, "campbell": group_campbell,
          "linearize": group_linearize, "modes": group_modes, "run": group_run}


def fmt(x, spec=".1e"):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return str(x).lower()
    return format(x, spec)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=",".join(GROUPS))
    args = parser.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    print("| group | case | command | estimate | true | tol | met | est/true | verdict | truth "
          "| note |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    failures = total = 0
    for name in args.only.split(","):
        for row in GROUPS[name]():
            total += 1
            failures += row.verdict.startswith("FAIL")
            print(f"| {row.group} | {row.case} | `{row.command}` | {fmt(row.estimate)} | "
                  f"{fmt(row.true)} | {fmt(row.tol, 'g')} | {fmt(row.met)} | "
                  f"{fmt(row.ratio, '.2g')} | {row.verdict} | {row.truth} | {row.note} |",
                  flush=True)
    print(f"\n{total} cases, {failures} failures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
