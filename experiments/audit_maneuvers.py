"""Hostile audit of the maneuvers' printed accuracy (not packaged; see experiments/README.md).

``flexsat simulate slew|torque``, ``flexsat sweep --kind torque|slew`` and the maneuver
analyses of ``flexsat run`` promise that the tip deflection they answer is within
``estimated_error`` of the truth and that ``met`` means the true error is within
``tolerance``. Each case here runs the command and compares its tip deflection, sample by
sample, with a TRUTH that does not come from the answer's own estimate:

- the same maneuver flown with many more modes, n_ref = max(30, 2 n + 6) up to 40 (n the
  answer's; 80 with a tip mass, where the tip error converges as n^-3 only),
- at a much tighter integrator tolerance (rtol 1e-11: the exponential integrator for the
  full model, DOP853 compiled for the simplified one),
- on the full model whenever the scene gives an axial stiffness (a simplified answer counts
  the axial field it leaves out in its total), on the same sample times.

A diverging truth is compared by its divergence time (s). ``simulate`` prints the run it
flew to ``--csv``; ``run`` writes the selector's trajectory; a sweep writes only a summary
row, so its trajectory is flown again with the row's n and the selector's tolerances and
checked against the row's peak deflection first.

    case | command | estimate | true | tol | met | est/true | verdict

Verdicts: ``ok``; ``FAIL met`` (met but the true error exceeds the tolerance); ``FAIL est``
(the total estimate below 0.1x or above 10x the true error, true error above 1e-11);
``FAIL crash`` (traceback, exit code outside 0/1/2/130/143, NaN/inf printed or written);
``FAIL diverged`` (a diverging truth not reported diverged with its time, or the reverse).

Usage: ``python experiments/audit_maneuvers.py [--only GROUP[,GROUP]] [--markdown]``;
groups: simulate, sweep, run.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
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

from compare.scenes.beam_scene import PAPER_SCENE, Scene, amm_satellite  # noqa: E402

FLOOR = 1e-11
TRUTH_RTOL = 1e-11
TMP = Path(tempfile.mkdtemp(prefix="flexsat-audit-maneuvers-"))
OK_CODES = (0, 1, 2, 130, 143)


@dataclass
class Row:
    group: str
    case: str
    command: str
    estimate: float | None
    true: float | None
    tol: float | None
    met: bool | None
    units: str = "m"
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
    row.verdict = "FAIL " + ",".join(bad) if bad else "ok"
    return row


# ----------------------------------------------------------------------------- truth

_TRUTHS: dict = {}


def truth(scene: Scene, maneuver, model: str, t_end: float, n: int, samples: int):
    """The reference trajectory: n_ref modes, rtol 1e-11, full model when the scene allows."""
    from amm.simulation import simulate

    # with a tip body the tip error falls as n^-3 only: n = 80 is within ~4e-7 m there
    n_ref = 80 if scene.tip_mass > 0 else min(40, max(30, 2 * n + 6))
    full = scene.axial_known
    key = (id(scene), repr(maneuver), model, t_end, n_ref, samples)
    if key not in _TRUTHS:
        satellite = amm_satellite(scene, "in", hub=maneuver.hub)
        method = "exponential" if full else "compiled"
        _TRUTHS[key] = simulate(satellite, maneuver, model, t_end, modes=n_ref, full=full,
                                method=method, rtol=TRUTH_RTOL, atol=1e-2 * TRUTH_RTOL,
                                samples=samples, max_steps=20_000_000)
    return _TRUTHS[key]


def true_error(tip: np.ndarray, status: str, t_stop: float | None, ref) -> tuple[float, str]:
    """(true error, units) of an answer against the reference trajectory."""
    if ref.status == "diverged" or status == "diverged":
        if ref.status == status == "diverged":
            return abs(float(t_stop) - float(ref.t_stop_s)), "s"
        return math.inf, "status"
    return float(np.max(np.abs(tip - ref.tip_deflection_m))), "m"


# ----------------------------------------------------------------------------- helpers

def cli(args: list[str]) -> tuple[int, str, str, float]:
    start = time.perf_counter()
    exe = Path(sys.executable).with_name("flexsat")
    proc = subprocess.run([str(exe), *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=900)
    return proc.returncode, proc.stdout, proc.stderr, time.perf_counter() - start


def crashed(rc: int, out: str, err: str, files=()) -> str | None:
    if "Traceback" in err or rc not in OK_CODES:
        return f"rc={rc}: {err.strip().splitlines()[-1] if err.strip() else ''}"
    for text in (out, *[Path(f).read_text() for f in files if Path(f).exists()]):
        if re.search(r"\b(nan|NaN|inf|Infinity)\b", text):
            return "NaN/inf printed or written"
    return None


def read_tip(path: Path) -> np.ndarray:
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return np.array([float(r["tip_deflection_m"]) for r in rows])


def scene_file(name: str) -> Scene:
    from compare.scenes.beam_scene import load_scene

    return load_scene(name if Path(name).is_absolute() else ROOT / "scenes" / name)


def tip_body_scene(key: str, value: str) -> str:
    """heavy_tip_mass.toml with one more [tip] key, written to the audit's folder."""
    text = (ROOT / "scenes" / "heavy_tip_mass.toml").read_text()
    path = TMP / f"heavy_tip_{key}.toml"
    path.write_text(text.replace("[tip]\n", f"[tip]\n{key} = {value}\n"))
    return str(path)


# ----------------------------------------------------------------------------- simulate

def simulate_case(case: str, args: list[str], scene: Scene = PAPER_SCENE) -> Row:
    from amm.maneuvers import SpinUp, TorqueSlew

    csv_path = TMP / f"{re.sub(r'[^a-z0-9]+', '_', case)}.csv"
    command = ["simulate", *args, "--json", "--csv", str(csv_path)]
    rc, out, err, wall = cli(command)
    shown = "flexsat " + " ".join(a for a in command if a != str(csv_path)
                                  and a != "--csv")
    bad = crashed(rc, out, err, [csv_path])
    if bad:
        return Row("simulate", case, shown, None, None, None, None, verdict="FAIL crash",
                   note=bad)
    if rc != 0:
        return Row("simulate", case, shown, None, None, None, None, verdict="refused",
                   note=err.strip().splitlines()[-1] if err.strip() else f"rc={rc}")
    data = json.loads(out)

    def option(name, default):
        return float(args[args.index(name) + 1]) if name in args else default

    model = args[args.index("--model") + 1]
    samples = int(option("--samples", 1001))
    if args[0] == "slew":
        maneuver = SpinUp(option("--wf", 1.0), option("--tf", 20.0))
        t_end = option("--t-end", 60.0)
    else:
        maneuver = TorqueSlew(option("--tau0", 300.0), option("--period", 15.0))
        t_end = option("--t-end", 40.0)
    ref = truth(scene, maneuver, model, t_end, data["modes"], samples)
    tip = read_tip(csv_path)
    true, units = true_error(tip, data["status"], data["diverged_at_s"], ref)
    note = (f"n={data['modes']} full={data['full']} {data['method']} status={data['status']}"
            f" truth={ref.status}" + (f"@{ref.t_stop_s:.3f}s" if ref.status != "ok" else "")
            + f" {wall:.1f}s")
    row = Row("simulate", case, shown, data["total_estimated_error"], true,
              data["tolerance"], data["met"], units=data["error_units"], note=note)
    if units == "status" or (ref.status == "diverged") != (data["status"] == "diverged"):
        row.verdict = "FAIL diverged"
    elif data["status"] == "diverged" and data["diverged_at_s"] is None:
        row.verdict = "FAIL diverged"
    return judge(row)


SIMULATE_CASES = [
    ("torque 50 N m", ["torque", "--model", "foam", "--tau0", "50"]),
    ("torque 300 N m", ["torque", "--model", "foam"]),
    ("torque 1000 N m", ["torque", "--model", "foam", "--tau0", "1000"]),
    ("torque 300 tol 1e-3", ["torque", "--model", "foam", "--atol-tip", "1e-3"]),
    ("torque 300 tol 1e-5", ["torque", "--model", "foam", "--atol-tip", "1e-5"]),
    ("torque 300 --simplified", ["torque", "--model", "foam", "--simplified"]),
    ("torque 300 --full", ["torque", "--model", "foam", "--full"]),
    ("torque 300 --modes 3", ["torque", "--model", "foam", "--modes", "3"]),
    ("torque 300 tlam", ["torque", "--model", "tlam"]),
    ("torque exponential", ["torque", "--model", "foam", "--integrator", "exponential"]),
    ("torque compiled", ["torque", "--model", "foam", "--integrator", "compiled"]),
    ("torque residual", ["torque", "--model", "foam", "--integrator", "residual"]),
    ("torque --samples 401", ["torque", "--model", "foam", "--samples", "401"]),
    ("torque --samples 777", ["torque", "--model", "foam", "--samples", "777"]),
    ("spin-up 0.5", ["slew", "--model", "foam", "--wf", "0.5"]),
    ("spin-up 1", ["slew", "--model", "foam"]),
    ("spin-up 1.8", ["slew", "--model", "foam", "--wf", "1.8"]),
    ("spin-up 1 tol 1e-3", ["slew", "--model", "foam", "--atol-tip", "1e-3"]),
    ("spin-up 1 tol 1e-5", ["slew", "--model", "foam", "--atol-tip", "1e-5"]),
    ("spin-up 1 --modes 3", ["slew", "--model", "foam", "--modes", "3"]),
    ("spin-up 1 compiled", ["slew", "--model", "foam", "--integrator", "compiled"]),
    ("spin-up 1 residual", ["slew", "--model", "foam", "--integrator", "residual"]),
    ("spin-up 1 --samples 777", ["slew", "--model", "foam", "--samples", "777"]),
    ("tlam spin-up 1", ["slew", "--model", "tlam"]),
    ("tlam spin-up 2 (past 1.88)", ["slew", "--model", "tlam", "--wf", "2"]),
    ("tlam spin-up 2.5 (past 1.88)", ["slew", "--model", "tlam", "--wf", "2.5"]),
    ("tlam spin-up 2 --simplified", ["slew", "--model", "tlam", "--wf", "2",
                                     "--simplified"]),
    # hostile corners
    ("torque 0 N m", ["torque", "--model", "foam", "--tau0", "0"]),
    ("spin-up to 0", ["slew", "--model", "foam", "--wf", "0"]),
    ("torque -300 N m", ["torque", "--model", "foam", "--tau0", "-300"]),
    ("torque 1000 tlam", ["torque", "--model", "tlam", "--tau0", "1000", "--atol-tip",
                          "1e-4"]),
    ("tlam spin-up 1.9 (just past)", ["slew", "--model", "tlam", "--wf", "1.9"]),
    ("tlam spin-up 2 ends at 21 s", ["slew", "--model", "tlam", "--wf", "2", "--t-end",
                                     "21"]),
    ("tlam spin-up 2 --modes 3", ["slew", "--model", "tlam", "--wf", "2", "--modes", "3"]),
    ("torque t-end 5", ["torque", "--model", "foam", "--t-end", "5"]),
    ("torque period 3", ["torque", "--model", "foam", "--period", "3", "--tau0", "300"]),
    ("spin-up tf 2", ["slew", "--model", "foam", "--tf", "2"]),
]


SCENE_CASES = [
    ("heavy tip torque 100 tol 1e-4", "heavy_tip_mass.toml",
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "1e-4"]),
    ("heavy tip torque 100 tol 1e-5", "heavy_tip_mass.toml",
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "1e-5"]),
    ("heavy tip torque 100 tol 1e-6", "heavy_tip_mass.toml",
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "1e-6"]),
    ("heavy tip spin-up 1 tol 1e-5", "heavy_tip_mass.toml",
     ["slew", "--model", "foam", "--atol-tip", "1e-5"]),
    ("kane foam tol 1e-5", "kane_spin_up.toml",
     ["slew", "--model", "foam", "--wf", "4", "--tf", "15", "--t-end", "30",
      "--atol-tip", "1e-5"]),
    ("kane foam tol 1e-6", "kane_spin_up.toml",
     ["slew", "--model", "foam", "--wf", "4", "--tf", "15", "--t-end", "30"]),
    ("heavy tip + rotary 10 tol 3e-3", tip_body_scene("rotary_inertia", "10.0"),
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "3e-3"]),
    ("heavy tip offset 0.5 tol 3e-3", tip_body_scene("offset", "0.5"),
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "3e-3"]),
    ("heavy tip torque 100 tol 1.7e-5", "heavy_tip_mass.toml",
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "1.7e-5"]),
    ("heavy tip torque 100 tol 3e-5", "heavy_tip_mass.toml",
     ["torque", "--model", "foam", "--tau0", "100", "--t-end", "30", "--atol-tip", "3e-5"]),
    ("kane tlam (diverges)", "kane_spin_up.toml",
     ["slew", "--model", "tlam", "--wf", "4", "--tf", "15", "--t-end", "30"]),
]


def simulate_rows(only_scenes: bool = False) -> list[Row]:
    rows = [] if only_scenes else [simulate_case(case, args) for case, args in SIMULATE_CASES]
    for case, name, args in SCENE_CASES:
        path = name if Path(name).is_absolute() else f"scenes/{name}"
        rows.append(simulate_case(case, [*args, "--scene", path], scene_file(name)))
    return rows


# ----------------------------------------------------------------------------- sweep

def sweep_rows() -> list[Row]:
    from amm.maneuvers import SpinUp, TorqueSlew
    from amm.simulation import simulate
    from compare.selection.maneuvers import SAMPLES, integrator_rtol

    rows = []
    for case, kind, param, extra in (
            ("sweep torque tau0 50,300,1000", "torque", "tau0=50,300,1000", []),
            ("sweep torque modes=3", "torque", "modes=3", []),
            ("sweep torque tol 1e-5 --simplified", "torque", "tau0=300",
             ["--atol-tip", "1e-5", "--simplified"]),
            ("sweep slew wf 0.5,1,1.8", "slew", "wf=0.5,1,1.8", []),
            ("sweep slew tlam wf 2", "slew", "wf=2", ["--model", "tlam"])):
        out = TMP / re.sub(r"[^a-z0-9]+", "_", case)
        command = ["sweep", "--kind", kind, "--param", param, "--out", str(out),
                   "--workers", "1", *extra]
        if "--model" not in extra:
            command += ["--model", "foam"]
        rc, stdout, err, wall = cli(command)
        shown = "flexsat " + " ".join(command).replace(str(out), "DIR")
        bad = crashed(rc, stdout, err, [out / "results.csv"])
        if bad or not (out / "results.csv").exists():
            rows.append(Row("sweep", case, shown, None, None, None, None,
                            verdict="FAIL crash", note=bad or "no results.csv"))
            continue
        with open(out / "results.csv", newline="") as handle:
            table = list(csv.DictReader(handle))
        for record in table:
            model = record.get("model") or ("tlam" if "tlam" in extra else "foam")
            if kind == "torque":
                maneuver = TorqueSlew(float(record.get("tau0") or 300.0),
                                      float(record.get("period") or 15.0))
                t_end = float(record.get("t_end") or 40.0)
            else:
                maneuver = SpinUp(float(record.get("wf") or 1.0),
                                  float(record.get("tf") or 20.0))
                t_end = float(record.get("t_end") or 60.0)
            label = f"{case} [{param.split('=')[0]}={record.get(param.split('=')[0])}]"
            if record.get("status") not in ("ok", "diverged"):
                rows.append(Row("sweep", label, shown, None, None, None, None,
                                verdict="refused", note=str(record.get("error"))[:80]))
                continue
            n = int(record["model_modes"])
            full = record.get("model_full") in ("True", "true", "1")
            suffix = "s" if record.get("status") == "diverged" else "m"
            tol = float(record[f"tolerance_{suffix}"])
            estimate = float(record[f"total_estimated_error_{suffix}"])
            met = record.get("met") in ("True", "true", "1")
            atol = float(extra[extra.index("--atol-tip") + 1]) if "--atol-tip" in extra \
                else 1e-6
            rtol = integrator_rtol(atol, PAPER_SCENE.length)
            satellite = amm_satellite(PAPER_SCENE, "in", hub=maneuver.hub)
            ref = truth(PAPER_SCENE, maneuver, model, t_end, n, SAMPLES)
            status = record["status"]
            if status == "diverged":
                true, units = true_error(np.empty(0), status, float(record["diverged_at_s"]),
                                         ref)
                replay = "-"
            else:
                # the row holds no trajectory: fly it again as the selector did (same n, model
                # and tolerances) and check the replay against the row's peak
                again = simulate(satellite, maneuver, model, t_end, modes=n, full=full,
                                 rtol=rtol, atol=1e-2 * rtol, samples=SAMPLES)
                true, units = true_error(again.tip_deflection_m, again.status, None, ref)
                peak = float(record["peak_tip_deflection_m"])
                replay = f"{abs(peak - float(np.max(np.abs(again.tip_deflection_m)))):.1e}"
            row = Row("sweep", label, shown, estimate, true, tol, met, units=units,
                      note=f"n={n} full={full} status={status} truth={ref.status} "
                           f"replay {replay}")
            if (ref.status == "diverged") != (status == "diverged"):
                row.verdict = "FAIL diverged"
            rows.append(judge(row))
    return rows


# ----------------------------------------------------------------------------- run

def run_rows() -> list[Row]:
    from amm.maneuvers import SpinUp, TorqueSlew

    rows = []
    for name in ("kane_spin_up.toml", "heavy_tip_mass.toml", "paper_satellite.toml"):
        scene = scene_file(name)
        out = TMP / name.replace(".toml", "")
        command = ["run", f"scenes/{name}", "--out", str(out), "--json"]
        rc, stdout, err, wall = cli(command)
        shown = f"flexsat run scenes/{name}"
        files = list(out.glob("*.json")) if out.exists() else []
        bad = crashed(rc, stdout, err, files)
        if bad:
            rows.append(Row("run", name, shown, None, None, None, None, verdict="FAIL crash",
                            note=bad))
            continue
        for path in sorted(files):
            data = json.loads(path.read_text())
            if data.get("kind") not in ("spin-up", "torque-slew"):
                continue
            for result in data["results"]:
                described = result["maneuver"]
                if described["kind"] == "spin-up":
                    maneuver = SpinUp(described["final_rate_rad_s"], described["duration_s"])
                else:
                    maneuver = TorqueSlew(described["peak_torque_n_m"], described["period_s"])
                summary = result["summary"]
                samples = len(result["t_s"])
                ref = truth(scene, maneuver, result["spin_model"], result["t_end_s"],
                            summary["modes"], samples)
                true, units = true_error(np.asarray(result["tip_deflection_m"]),
                                         summary["status"], summary["diverged_at_s"], ref)
                row = Row("run", f"{name}:{data['name']}", shown,
                          result["total_estimated_error"], true, result["tolerance"],
                          result["met"], units=result["error_units"],
                          note=f"n={summary['modes']} full={summary['full']} "
                               f"{summary['method']} status={summary['status']} "
                               f"truth={ref.status}"
                               + (f"@{ref.t_stop_s:.3f}s" if ref.status != "ok" else ""))
                if units == "status":
                    row.verdict = "FAIL diverged"
                rows.append(judge(row))
    return rows


# ----------------------------------------------------------------------------- table

def fmt(x) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return str(x)
    return f"{x:.2e}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="simulate,sweep,run")
    parser.add_argument("--markdown", action="store_true")
    args = parser.parse_args()
    groups = {"simulate": simulate_rows, "scenes": lambda: simulate_rows(True),
              "sweep": sweep_rows, "run": run_rows}
    rows: list[Row] = []
    for name in args.only.split(","):
        for row in groups[name]():
            rows.append(row)
            ratio = fmt(row.ratio)
            if args.markdown:
                print(f"| {row.case} | `{row.command}` | {fmt(row.estimate)} | "
                      f"{fmt(row.true)} | {fmt(row.tol)} | {fmt(row.met)} | {ratio} | "
                      f"{row.verdict} | {row.note} |", flush=True)
            else:
                print(f"{row.case:<36} {fmt(row.estimate):>9} {fmt(row.true):>9} "
                      f"{fmt(row.tol):>9} {fmt(row.met):>5} {ratio:>9} {row.verdict:<14} "
                      f"{row.note} :: {row.command}", flush=True)
    failures = [r for r in rows if r.verdict.startswith("FAIL")]
    print(f"\n{len(rows)} cases, {len(failures)} failures")


if __name__ == "__main__":
    main()
