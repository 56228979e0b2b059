"""Audit of the accuracy printed by the code added after experiments/audit.py (not packaged;
see experiments/README.md).

Covers the free-hub mesh route (``compare/routes/fe_free_hub.py``), the selection's mesh
module (``compare/selection/mesh_route.py``), the axial-field decision when the mesh answers
(measured on assumed modes), ``campbell`` crossings and unstable edges, ``modes``,
``linearize``'s ``axial_field_effect``, many modes, high spin, stubby beams and heavy tips.
Each answer is compared with a truth that does not come from its own estimate:

- ``sparse-hub``: the free hub solved independently of ``compare.plant`` — fem_beam's
  operators with the hub eliminated (mass ``M − 2ccᵀ/J``, the arm integral ``c`` by its own
  Gauss rule), sparse shift-invert with the solves refined in fem_beam's factored form and a
  Rayleigh–Ritz pass in factored form, on 1600 and 3200 elements, Richardson h⁴;
- ``fe-ref`` (from experiments/audit.py): the prescribed-hub mesh over-resolved;
- ``amm-ref``: assumed modes at n = 120 (the full model on a free hub);
- ``analytic``: the non-rotating cantilever, the free-free rod.

The error measure is the product's (docs/guide/accuracy.md). Verdicts as in audit.py, plus
``FAIL axial`` when the printed axial effect is below the true one by more than 2× and that
flips the decision (or makes a ``met`` false).

Usage: ``python experiments/audit_fe.py [--only GROUP[,GROUP]]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "experiments"))

from audit import (  # noqa: E402
    PAPER,
    TMP,
    Row,
    amm_ref,
    cli,
    crashed,
    fe_ref,
    fmt,
    frequencies_case,
    gaps,
    judge,
    scale,
    write_scene,
)

from compare.scenes.beam_scene import Scene, fe_beam  # noqa: E402

# ----------------------------------------------------------------------------- free-hub truth

def _arm_coupling(ops) -> np.ndarray:
    """c = ∫ρA (r0 + x) N dx + m_t (r0 + L) N(L) by a 4-point Gauss rule per element."""
    beam, x = ops.beam, ops.node_x_m
    g, w = np.polynomial.legendre.leggauss(4)
    s = (g + 1.0) / 2.0
    c = np.zeros(2 * x.size)
    for e in range(x.size - 1):
        h = x[e + 1] - x[e]
        shapes = np.array([1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3),
                           3 * s**2 - 2 * s**3, h * (s**3 - s**2)])
        c[2 * e:2 * e + 4] += shapes @ (w / 2 * h * beam.mass_per_length
                                        * (beam.hub_radius + x[e] + s * h))
    c[2 * (x.size - 1)] += beam.tip_mass * (beam.hub_radius + beam.length)
    return c[ops.free_dofs]


def sparse_free_hub(beam, hub_inertia: float, omega: float, model: str, count: int,
                    ne: int) -> np.ndarray:
    """Lowest ``count`` ω² of the free-hub beam pair on ``ne`` elements (see module doc)."""
    import scipy.linalg as sl
    import scipy.sparse.linalg as sla

    import fem_beam
    from fem_beam.models import spin_terms

    ops = fem_beam.assemble(beam, ne)
    geo, soft = spin_terms(model, beam.plane, omega)
    stiff, mass = ops.stiffness(geo, soft).tocsc(), ops.mass.tocsc()
    r0, length = beam.hub_radius, beam.length
    total = hub_inertia + 2 * (beam.mass_per_length * ((r0 + length) ** 3 - r0**3) / 3
                               + beam.tip_mass * (r0 + length) ** 2)
    c = _arm_coupling(ops) if beam.plane == "in" else np.zeros(stiff.shape[0])
    a = c * math.sqrt(2.0 / total)  # the hub eliminated: M_eff = M − a aᵀ
    lowest = fem_beam.frequencies(beam, omega, model, 1, ne).eigenvalues_rad2_s2[0]
    sc = beam.bending_stiffness / (beam.mass_per_length * length**4)
    sigma = min(3 * min(lowest, 0.0) - 0.5 * min(abs(lowest), sc), -1e-3 * sc)
    lu = sla.splu((stiff - sigma * mass).tocsc())
    lu_a = lu.solve(a)
    den = 1 + sigma * a @ lu_a
    kform = ops.stiffness_form(geo, soft)

    def solve0(y):
        z = lu.solve(y)
        return z - lu_a * (sigma * (a @ z) / den)

    def solve(y):
        # iterative refinement, residual in factored form (the assembled K loses ε·NE⁴)
        z = solve0(y)
        for _ in range(4):
            z = z + solve0(y - (kform(z) - sigma * (ops.mass_form(z) - a * (a @ z))))
        return z

    n = stiff.shape[0]
    m_eff = sla.LinearOperator((n, n), matvec=lambda y: mass @ y - a * (a @ y), dtype=float)
    k = min(count + 4, n - 2)
    _, vecs = sla.eigsh(stiff, k=k, M=m_eff, sigma=sigma, which="LM", tol=1e-13,
                        OPinv=sla.LinearOperator((n, n), matvec=solve, dtype=float))
    bk, bg, bm = ops.curvature_rows, ops.slope_rows, ops.value_rows
    for _ in range(4):
        # inverse iteration, then Rayleigh–Ritz with the energies in factored form
        q, _ = np.linalg.qr(np.column_stack([solve(m_eff @ v) for v in vecs.T]))
        kr = (bk @ q).T @ (bk @ q)
        if geo:
            kr = kr + geo * (bg @ q).T @ (bg @ q)
        if soft:
            kr = kr - soft * (bm @ q).T @ (bm @ q)
        mr = q.T @ ops.mass_form(q) - np.outer(a @ q, a @ q)
        vals, y = sl.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T))
        vecs = q @ y
    return np.sort(vals)[:count]


def free_truth(scene: Scene, plane: str, model: str, omega: float, count: int) -> np.ndarray:
    """Richardson (h⁴) from 1600 and 3200 elements of :func:`sparse_free_hub`."""
    beam = fe_beam(scene, plane)
    a = sparse_free_hub(beam, scene.hub_inertia, omega, model, count, 1600)
    b = sparse_free_hub(beam, scene.hub_inertia, omega, model, count, 3200)
    return b + (b - a) / 15.0


# ----------------------------------------------------------------------------- free hub

def _run_json(args: list[str]):
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why:
        return None, "FAIL crash", why
    if rc != 0:
        return None, "refused", (err.strip().splitlines() or [f"rc={rc}"])[-1][:140]
    return json.loads(out), "", ""


def free_case(group: str, case: str, scene_file, scene: Scene, *, model="foam", omega=1.0,
              count=3, plane="in", rtol=1e-6, elements=None, extra=()) -> Row:
    args = ["frequencies", "--hub", "free", "--model", model, "--omega", repr(omega),
            "--count", str(count), "--plane", plane, "--rtol", repr(rtol), "--json",
            *extra]
    if scene_file:
        args += ["--scene", str(scene_file)]
    if elements is not None:
        args += ["--elements", str(elements)]
    command = "flexsat " + " ".join(a for a in args if a != "--json")
    d, verdict, why = _run_json(args)
    if d is None:
        return Row(group, case, command, None, None, rtol, None, "-", verdict, why)
    lam = np.array(d["eigenvalues_rad2_s2"])
    sc = scale(scene)
    full = d["model_record"]["full"]
    if full:
        disc = amm_ref(scene, plane, model, [omega], count, True, n=120)[0]
        truth = "amm-ref n=120 full"
    else:
        disc = free_truth(scene, plane, model, omega, count)
        truth = "sparse-hub NE=1600/3200"
    true_disc = gaps(lam, disc, sc)
    row = judge(Row(group, case, command, d["estimated_error"], true_disc, rtol, None, truth,
                    note=f"{d['method']} {d.get('elements') or d.get('modes')}"
                         f"{' full' if full else ''}"))
    if scene.axial_known and not full:
        tot_ref = amm_ref(scene, plane, model, [omega], count, True, n=120)[0]
        true_tot = gaps(lam, tot_ref, sc)
        true_axial = gaps(amm_ref(scene, plane, model, [omega], count, False, n=120)[0],
                          tot_ref, sc)
        tot = judge(Row(group, case, command, d["total_estimated_error"], true_tot, rtol,
                        d["met"], truth))
        if None in d["error_budget"].values() and not d["met"]:
            tot.verdict = "ok"  # a part left unmeasured, said so, and not met
        if tot.verdict != "ok" and row.verdict == "ok":
            row.verdict = tot.verdict + " (total)"
        printed = d["error_budget"].get("axial_field")
        row.note += (f"; axial printed {fmt(printed)} true {true_axial:.1e}; total est "
                     f"{fmt(d['total_estimated_error'])} true {true_tot:.1e}")
    row.met = d["met"]
    return row


def group_free() -> list[Row]:
    rows = []
    P = PAPER
    for model, omega in (("natural", 0.0), ("foam", 1.0), ("foam", 10.0), ("foam", 20.0),
                         ("foam", 50.0), ("tlam", 1.5), ("tlam", 2.5), ("tlam", 3.0)):
        for rtol in (1e-3, 1e-5, 1e-8):
            rows.append(free_case("free", f"paper {model} {omega:g} rtol {rtol:g}", *P,
                                  model=model, omega=omega, rtol=rtol))
    rows.append(free_case("free", "paper foam 5 out", *P, omega=5.0, plane="out", rtol=1e-5))
    for count in (10, 20, 50):
        rows.append(free_case("free", f"paper foam 5 count {count}", *P, omega=5.0,
                              count=count, rtol=1e-5))
    for ne in (1, 2, 4, 8, 400):
        rows.append(free_case("free", f"paper foam 10 --elements {ne}", *P, omega=10.0,
                              elements=ne, rtol=1e-3))
    path, scene = write_scene("free-tip2", tip=2.0, inertia=10.0)
    for omega in (1.0, 10.0, 30.0):
        for rtol in (1e-3, 1e-6):
            rows.append(free_case("free", f"tip2 J=10 γ={omega:g} rtol {rtol:g}", path, scene,
                                  omega=omega, count=4, rtol=rtol))
    path, scene = write_scene("free-tip2-hub1", tip=2.0, hub=1.0, inertia=1.0)
    rows.append(free_case("free", "tip2 r0=1 J=1 γ=10", path, scene, omega=10.0, count=4,
                          rtol=1e-5))
    rows.append(free_case("free", "tip2 r0=1 J=1 γ=10 tlam", path, scene, model="tlam",
                          omega=10.0, count=4, rtol=1e-5))
    # the simplified free hub in plane (the default refuses it where the axial field counts)
    for model, omega in (("foam", 10.0), ("foam", 50.0), ("tlam", 2.5)):
        for rtol in (1e-3, 1e-6, 1e-8):
            rows.append(free_case("free", f"paper {model} {omega:g} --simplified rtol {rtol:g}",
                                  *P, model=model, omega=omega, rtol=rtol,
                                  extra=("--simplified",)))
    rows.append(free_case("free", "paper foam 5 count 20 --simplified", *P, omega=5.0,
                          count=20, rtol=1e-4, extra=("--simplified",)))
    rows.append(free_case("free", "paper foam 5 count 40 --simplified", *P, omega=5.0,
                          count=40, rtol=1e-3, extra=("--simplified",)))
    path, scene = write_scene("free-tip2-s", tip=2.0, inertia=10.0)
    for omega in (10.0, 30.0):
        for rtol in (1e-3, 1e-6):
            rows.append(free_case("free", f"tip2 J=10 γ={omega:g} --simplified rtol {rtol:g}",
                                  path, scene, omega=omega, count=4, rtol=rtol,
                                  extra=("--simplified",)))
    path, scene = write_scene("free-stubby", slenderness=20, tip=0.5, inertia=1.0)
    rows.append(free_case("free", "stubby s=20 J=1 γ=20", path, scene, omega=20.0, count=4,
                          rtol=1e-4))
    return rows


# ----------------------------------------------------------------------------- campbell

def _fe_lam(scene, plane, model, full, omega, count, ne=640):
    """Richardson (h⁴) ω² from ne/2 and ne elements at one speed (sorted, lowest count)."""
    return fe_ref(scene, plane, model, [omega], count, full, ne // 2)[0]


def _root(fun, guess, lo, hi):
    from scipy.optimize import brentq

    try:
        if fun(lo) * fun(hi) < 0:
            return brentq(fun, lo, hi, xtol=1e-13, rtol=1e-14)
    except ValueError:
        return None
    return None


def campbell_crossings(group, case, scene_file, scene, *, model="foam", plane="in",
                       speeds=(0, 20), points=5, count=3, method=None, full=False,
                       simplified=False, rtol=1e-6, per_rev="1,2", elements=None,
                       modes=None, compare=False) -> list[Row]:
    """Each printed crossing against the root of ω_j²(Ω) = (kΩ)² of the true model, and
    each unstable edge against the root of the lowest ω²; the estimate of a crossing is its
    printed root-find + model error."""
    args = ["campbell", "--model", model, "--plane", plane, "--count", str(count),
            "--speeds", f"{speeds[0]}:{speeds[1]}:{points}", "--rtol", repr(rtol)]
    if per_rev:
        args += ["--per-rev", per_rev]
    if scene_file:
        args += ["--scene", str(scene_file)]
    for flag, value in (("--method", method), ("--elements", elements), ("--modes", modes)):
        if value is not None:
            args += [flag, str(value)]
    args += ["--full"] if full else []
    args += ["--simplified"] if simplified else []
    args += ["--compare"] if compare else []
    command = "flexsat " + " ".join(args)
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why or rc != 0:
        return [Row(group, case, command, None, None, rtol, None, "-",
                    "FAIL crash" if why else "refused",
                    why or (err.strip().splitlines() or [f"rc={rc}"])[-1][:140])]
    chosen_full = bool(re.search(r"model \S+ \S+ full", out)) or full
    # the truth of a simplified answer is the full model when the axial field exists
    truth_full = chosen_full or (scene.axial_known and plane == "in")
    met = "NOT MET" not in out
    rows = []
    for m in re.finditer(r"(\d+)P crossing: mode (\d+)(?: \(\w+\))? at ([0-9.e+-]+) rad/s.*?"
                         r"(?:root-find error <= ([0-9.e+-]+) rad/s)?(?:, model error <= "
                         r"([0-9.e+-]+) rad/s)?(?:; interpolated between grid speeds, error "
                         r"<= ([0-9.e+-]+) rad/s)?$", out, re.M):
        k, mode, at = int(m.group(1)), int(m.group(2)), float(m.group(3))
        bound = sum(float(g) for g in (m.group(4), m.group(5), m.group(6)) if g)
        best = None
        lo, hi = at * 0.9, at * 1.1
        lam_lo = _fe_lam(scene, plane, model, truth_full, lo, count + 2) - (k * lo) ** 2
        lam_hi = _fe_lam(scene, plane, model, truth_full, hi, count + 2) - (k * hi) ** 2
        for j in np.flatnonzero(lam_lo * lam_hi < 0):
            def f(w, j=j, k=k):
                return _fe_lam(scene, plane, model, truth_full, w, count + 2)[j] - (k * w) ** 2

            root = _root(f, at, lo, hi)
            if root is not None and (best is None or abs(root - at) < abs(best - at)):
                best = root
        if best is None:
            rows.append(Row(group, f"{case} {k}P mode {mode}", command, bound, None, None,
                            met, "-", "no truth", f"printed {at}"))
            continue
        err_abs = abs(at - best)
        row = Row(group, f"{case} {k}P mode {mode}", command, bound, err_abs, None, met,
                  "fe 320/640 root" + (" full" if truth_full else ""),
                  note=f"printed {at:.10g}, true {best:.10g} rad/s; model error "
                       f"{m.group(5) or '-'}")
        row = judge(row)
        rounding = 0.5 * 10 ** (math.floor(math.log10(abs(at))) - 9)  # 10 digits printed
        if err_abs > bound + rounding:
            row.verdict = "FAIL bound"
        elif row.verdict != "ok" and m.group(4) and float(m.group(4)) >= float(
                m.group(5) or 0.0):
            # the root-finder's bracket (1e-10 of the highest speed) dominates: not a model
            # estimate, and met
            row.verdict = "ok (root-find bound)"
        rows.append(row)
    for m in re.finditer(r"unstable: .*? for ([0-9.e+-]+) to ([0-9.e+-]+) rad/s(?: \(edges? "
                         r"root-found: error <= ([0-9.e+-]+) rad/s, model error <= "
                         r"([0-9.e+-]+) rad/s\))?", out):
        claimed = (float(m.group(3)) + float(m.group(4))) if m.group(3) else None
        for edge in (float(m.group(1)), float(m.group(2))):
            if edge in (float(speeds[0]), float(speeds[1])):
                continue

            def g(w):
                return _fe_lam(scene, plane, model, truth_full, w, 1)[0]

            root = _root(g, edge, edge * 0.95, edge * 1.05)
            true = abs(edge - root) if root else None
            row = Row(group, f"{case} unstable edge", command, claimed, true, None, met,
                      "fe 320/640 root of lowest ω²" + (" full" if truth_full else ""),
                      note=f"printed {edge:.10g}, true "
                           f"{root if root is None else f'{root:.10g}'} rad/s; model error "
                           f"{m.group(4) or 'not printed'}")
            row = judge(row)
            rounding = 0.5 * 10 ** (math.floor(math.log10(abs(edge))) - 9)
            if claimed is None:
                row.verdict = "no claim printed"
            elif true is not None and true > claimed + rounding:
                row.verdict = "FAIL bound"
            elif row.verdict != "ok" and float(m.group(3)) >= float(m.group(4)):
                row.verdict = "ok (root-find bound)"
            rows.append(row)
    return rows


def group_campbell() -> list[Row]:
    rows = []
    P = PAPER
    rows += campbell_crossings("campbell", "paper foam 0:20", *P)
    rows += campbell_crossings("campbell", "paper foam 0:20 rtol 1e-3", *P, rtol=1e-3)
    rows += campbell_crossings("campbell", "paper foam 0:20 --simplified", *P, simplified=True,
                               rtol=1e-4)
    rows += campbell_crossings("campbell", "paper tlam 0:20", *P, model="tlam", per_rev="1")
    rows += campbell_crossings("campbell", "paper tlam 0:20 rtol 1e-3", *P, model="tlam",
                               per_rev="1", rtol=1e-3)
    rows += campbell_crossings("campbell", "paper tlam 0:20 amm", *P, model="tlam",
                               per_rev="1", method="amm")
    rows += campbell_crossings("campbell", "paper tlam 0:20 out", *P, model="tlam",
                               per_rev="1", plane="out")
    rows += campbell_crossings("campbell", "paper foam 0:20 amm", *P, method="amm")
    rows += campbell_crossings("campbell", "paper foam 0:20 --compare", *P, compare=True)
    rows += campbell_crossings("campbell", "paper foam --elements 6", *P, elements=6,
                               rtol=1e-3)
    rows += campbell_crossings("campbell", "paper foam --modes 3", *P, modes=3, method="amm",
                               rtol=1e-3)
    path, scene = write_scene("camp4-tip2", tip=2.0)
    rows += campbell_crossings("campbell", "tip2 γ 0:50 out", path, scene, plane="out",
                               speeds=(0, 50), points=6, per_rev="1,2,3", rtol=1e-4)
    rows += campbell_crossings("campbell", "tip2 γ 0:50 in", path, scene,
                               speeds=(0, 50), points=6, per_rev="1,2,3", rtol=1e-4)
    rows += campbell_crossings("campbell", "tip2 tlam 0:10", path, scene, model="tlam",
                               speeds=(0, 10), points=6, per_rev="1", rtol=1e-5)
    path, scene = write_scene("camp4-s20", slenderness=20)
    rows += campbell_crossings("campbell", "s20 γ 0:50 in", path, scene, speeds=(0, 50),
                               points=6, rtol=1e-4, per_rev="1,2")
    return rows


# ----------------------------------------------------------------------------- mesh answers

def _capped_fe_ref(original):
    # the reference mesh of audit.frequencies_case is max(640, 4 NE); fem_beam verifies
    # meshes up to 12000 elements, so the pair NE_ref/2 NE_ref stops at 5000/10000
    def fe_ref_capped(scene, plane, model, speeds, count, full, ne=640):
        return original(scene, plane, model, speeds, count, full, min(ne, 5000))
    return fe_ref_capped


def group_mesh() -> list[Row]:
    import audit

    audit.fe_ref = _capped_fe_ref(fe_ref)
    rows = []
    P = PAPER
    fc = frequencies_case
    for count in (50, 100):
        for plane in ("in", "out"):
            rows.append(fc("mesh-count", f"paper count {count} {plane} 5 rad/s", *P,
                           omega=5.0, count=count, plane=plane, rtol=1e-4))
    rows.append(fc("mesh-count", "paper count 50 out --simplified", *P, omega=5.0, count=50,
                   plane="out", rtol=1e-6, simplified=True))
    rows.append(fc("mesh-count", "paper count 30 in", *P, omega=1.0, count=30, rtol=1e-3))
    for omega in (1.5, 1.9, 2.5, 3.0):
        for plane in ("in", "out"):
            rows.append(fc("mesh-tlam", f"paper tlam {omega:g} {plane}", *P, model="tlam",
                           omega=omega, count=3, plane=plane, rtol=1e-6))
    rows.append(fc("mesh-tlam", "paper tlam 1.9 --simplified", *P, model="tlam", omega=1.9,
                   count=3, rtol=1e-6, simplified=True))
    for omega in (10.0, 20.0, 50.0):
        for plane in ("in", "out"):
            for rtol in (1e-3, 1e-8):
                rows.append(fc("mesh-foam", f"paper foam {omega:g} {plane} rtol {rtol:g}", *P,
                               omega=omega, count=5, plane=plane, rtol=rtol))
    # stubby and fast: slenderness 20, γ = Ω/ω1 ≫ 1
    path, scene = write_scene("m-stubby", slenderness=20)
    for gamma in (20.0, 60.0):
        for plane in ("in", "out"):
            rows.append(fc("mesh-stubby", f"s20 γ={gamma:g} {plane}", path, scene,
                           omega=gamma, count=4, plane=plane, rtol=1e-4))
    rows.append(fc("mesh-stubby", "s20 γ=60 out --simplified", path, scene, omega=60.0,
                   count=4, plane="out", rtol=1e-4, simplified=True))
    path, scene = write_scene("m-tip2", tip=2.0)
    for gamma in (10.0, 50.0):
        for plane in ("in", "out"):
            for rtol in (1e-3, 1e-7):
                rows.append(fc("mesh-tip2", f"tip2 γ={gamma:g} {plane} rtol {rtol:g}", path,
                               scene, omega=gamma, count=4, plane=plane, rtol=rtol))
    rows.append(fc("mesh-tip2", "tip2 γ=10 count 20 in", path, scene, omega=10.0, count=20,
                   rtol=1e-4))
    rows.append(fc("mesh-tip2", "tip2 tlam γ=3 in", path, scene, model="tlam", omega=3.0,
                   count=3, rtol=1e-6))
    path, scene = write_scene("m-taper", sections=[(0.0, 1.5, 2.0), (0.5, 1.0, 1.0),
                                                    (1.0, 0.5, 0.3)])
    for gamma in (10.0, 50.0):
        for plane in ("in", "out"):
            rows.append(fc("mesh-taper", f"taper γ={gamma:g} {plane}", path, scene,
                           omega=gamma, count=6, plane=plane, rtol=1e-6))
    rows.append(fc("mesh-taper", "taper γ=10 count 30 out", path, scene, omega=10.0,
                   count=30, plane="out", rtol=1e-4))
    return rows


# ----------------------------------------------------------------------------- modes

def modes_case(group, case, scene_file, scene, *, model="foam", omega=5.0, count=3,
               plane="in", rtol=1e-6, extra=()) -> Row:
    vtu = TMP / "audit4-modes.vtu"
    args = ["modes", "--model", model, "--omega", repr(omega), "--count", str(count),
            "--plane", plane, "--rtol", repr(rtol), "--vtu", str(vtu), *extra]
    if scene_file:
        args += ["--scene", str(scene_file)]
    command = "flexsat " + " ".join(a for a in args if not a.startswith(str(TMP)))
    rc, out, err, _ = cli(args)
    why = crashed(rc, out, err)
    if why or rc != 0:
        return Row(group, case, command, None, None, rtol, None, "-",
                   "FAIL crash" if why else "refused",
                   why or (err.strip().splitlines() or [f"rc={rc}"])[-1][:140])
    first = out.splitlines()[0]
    hz = [float(x) for x in re.findall(r"([0-9.e+-]+) Hz", first.split(": ", 1)[1])]
    if "divergence" in first:
        return Row(group, case, command, None, None, rtol, None, "-", "not checked",
                   "divergent modes printed")
    est = float(re.search(r"estimated error ([0-9.e+-]+)", out).group(1))
    total = re.search(r"total estimated error ([0-9.e+-]+)", out)
    left = re.findall(r"left out \(([0-9.e+-]+)\)", out)
    met = "NOT MET" not in out
    full = "full-model" in first
    truth_full = full or (scene.axial_known and plane == "in")
    ref = fe_ref(scene, plane, model, [omega], count, truth_full, 640)[0]
    lam = (2 * math.pi * np.array(hz)) ** 2
    true = gaps(lam, ref, scale(scene))
    printed_total = float(total.group(1)) if total else est + sum(float(x) for x in left)
    digits = min(len(re.sub(r"[^0-9]", "", f"{h:.12g}").lstrip("0")) for h in hz)
    return judge(Row(group, case, command, printed_total, true, rtol, met,
                     "fe-ref NE=640/1280" + (" full" if truth_full else "")
                     + " (the printed Hz)",
                     note=f"{'full' if full else 'simplified'}; fewest significant digits "
                          f"printed {digits}"))


def group_modes() -> list[Row]:
    rows = []
    P = PAPER
    for rtol in (1e-3, 1e-6, 1e-8, 1e-10):
        rows.append(modes_case("modes", f"paper foam 5 rtol {rtol:g}", *P, rtol=rtol))
    rows.append(modes_case("modes", "paper foam 5 out rtol 1e-9", *P, plane="out", rtol=1e-9))
    rows.append(modes_case("modes", "paper foam 5 --elements 4", *P, rtol=1e-3,
                           extra=("--elements", "4")))
    rows.append(modes_case("modes", "paper foam 5 --simplified rtol 1e-4", *P, rtol=1e-4,
                           extra=("--simplified",)))
    rows.append(modes_case("modes", "paper natural 0 rtol 1e-9", *P, model="natural",
                           omega=0.0, rtol=1e-9, plane="out"))
    path, scene = write_scene("modes-tip2", tip=2.0)
    rows.append(modes_case("modes", "tip2 γ=10 rtol 1e-7", path, scene, omega=10.0,
                           rtol=1e-7, count=4))
    rows.append(modes_case("modes", "tip2 γ=10 count 20 rtol 1e-5", path, scene,
                           omega=10.0, rtol=1e-5, count=20, plane="out"))
    return rows


# ------------------------------------------------------------------------- flexsat run, free hub

def run_free_case(group, case, *, tip=2.0, inertia=10.0, hub=0.0, speeds=(0.0, 5.0, 10.0),
                  count=4, rtol=1e-6, model="foam", slenderness=None) -> Row:
    """A scene whose free-hub frequencies the assumed modes cannot reach (heavy tip): the
    mesh answers several speeds at once (``fe_select``'s free-hub loop)."""
    from compare.scenes.beam_scene import load_scene

    text = ("[beam]\nlength = 1.0\nmass_per_length_kg_m = 1.0\nbending_stiffness_n_m2 = 1.0\n"
            + (f"axial_stiffness_n = {slenderness**2!r}\n" if slenderness else "")
            + f"[tip]\nmass = {tip!r}\n[hub]\nradius = {hub!r}\ninertia = {inertia!r}\n"
            f"[accuracy]\nrtol = {rtol!r}\n[[analysis]]\nkind = \"frequencies\"\n"
            f"name = \"free\"\nspeeds_rad_s = {list(speeds)!r}\nplanes = [\"in\"]\n"
            f"count = {count}\nhub = \"free\"\nmodel = \"{model}\"\n")
    path = TMP / f"run-free-{abs(hash(case))}.toml"
    path.write_text(text)
    scene = load_scene(path)
    out_dir = TMP / f"run-free-out-{abs(hash(case))}"
    command = f"flexsat run {path.name}"
    rc, out, err, _ = cli(["run", str(path), "--out", str(out_dir)])
    why = crashed(rc, out, err)
    if why or rc not in (0, 1):
        return Row(group, case, command, None, None, rtol, None, "-", "FAIL crash", why or err)
    files = [f for f in out_dir.glob("*.json") if f.name != "summary.json"]
    res = json.loads(files[0].read_text())["results"][0] if files else None
    if res is None or "eigenvalues_rad2_s2" not in res:
        return Row(group, case, command, None, None, rtol, None, "-", "refused",
                   (out.strip().splitlines() or ["-"])[-1][:140])
    lam = np.array(res["eigenvalues_rad2_s2"])
    full = res["model"]["full"]
    if full or scene.axial_known:
        # the total of a simplified answer is judged against the full model
        ref = amm_ref(scene, "in", model, speeds, count, True, n=120)
        truth = "amm-ref n=120 full"
    else:
        ref = np.array([free_truth(scene, "in", model, w, count) for w in speeds])
        truth = "sparse-hub NE=1600/3200"
    true = max(gaps(lam[i], ref[i], scale(scene)) for i in range(len(speeds)))
    return judge(Row(group, case, command, res["total_estimated_error"], true, rtol,
                     res["met"], truth,
                     note=f"{res['model']['route']} "
                          f"{res['model'].get('NE') or res['model'].get('n')}"))


def group_run() -> list[Row]:
    rows = []
    for rtol in (1e-3, 1e-6, 1e-8):
        rows.append(run_free_case("run-free", f"tip2 J=10 γ 0,5,10 rtol {rtol:g}", rtol=rtol))
    rows.append(run_free_case("run-free", "tip2 J=1 r0=1 γ 0,10,30", inertia=1.0, hub=1.0,
                              speeds=(0.0, 10.0, 30.0)))
    rows.append(run_free_case("run-free", "tip2 J=10 tlam γ 0,2,5", model="tlam",
                              speeds=(0.0, 2.0, 5.0)))
    rows.append(run_free_case("run-free", "tip2 J=10 s=1000 γ 0,1", slenderness=1000.0,
                              speeds=(0.0, 1.0), rtol=1e-5))
    return rows


# ----------------------------------------------------------------------------- axial measure

def group_axial() -> list[Row]:
    """The axial field's effect as the selection measures it when the mesh answers (assumed
    modes, both models on n = max(8, count), rank by rank) against the converged effect (the
    mesh, simplified against full, 640/1280 elements); and ``linearize``'s, on the plant's own
    n, against assumed modes at n = 60 (each mode against its nearest full one)."""
    from compare.plant.plant import linearize_amm, relative_errors
    from compare.scenes.beam_scene import amm_satellite
    from compare.selection.spectral import amm_spectrum

    rows = []
    cases = [("paper", PAPER[1], "foam", w) for w in (1.0, 5.0, 20.0)]
    cases.append(("paper", PAPER[1], "tlam", 2.5))
    for name, spec in (("tip2", dict(tip=2.0)), ("tip2-s100", dict(tip=2.0, slenderness=100)),
                       ("s50", dict(slenderness=50)), ("hub2", dict(hub=2.0))):
        _, scene = write_scene("ax-" + name, **spec)
        cases += [(name, scene, "foam", w) for w in (1.0, 10.0, 30.0)]
    for name, scene, model, omega in cases:
        for count in (1, 3, 8, 16, 24):
            n = max(8, count)
            measured = gaps(*(amm_spectrum(scene, "in", "prescribed", model, [omega], count, n,
                                           full)[1] for full in (False, True)), scale(scene))
            true = gaps(fe_ref(scene, "in", model, [omega], count, False),
                        fe_ref(scene, "in", model, [omega], count, True), scale(scene))
            rows.append(judge(Row("axial", f"{name} {model} γ={omega:g} count {count}",
                                  "(selection's axial measure, n = max(8, count))", measured,
                                  true, None, None, "fe-ref 640/1280 full vs simplified")))
    for name, spec in (("paper", None), ("tip2", dict(tip=2.0, inertia=10.0)),
                       ("s50", dict(slenderness=50, inertia=10.0))):
        scene = PAPER[1] if spec is None else write_scene("lin-" + name, **spec)[1]
        satellite = amm_satellite(scene, "in", hub="free")
        for omega in (1.0, 10.0, 30.0):
            for modes in (1, 3, 10):
                plant = linearize_amm(satellite, omega, "foam", modes=modes)
                simplified = amm_ref(scene, "in", "foam", [omega], modes, False, n=60)[0]
                full = amm_ref(scene, "in", "foam", [omega], 2 * modes + 6, True, n=60)[0]
                true = float(np.max(relative_errors(simplified, full, nearest=True)))
                rows.append(judge(Row("linearize-axial", f"{name} γ={omega:g} modes {modes}",
                                      f"linearize --modes {modes} (axial_field_effect)",
                                      plant.axial_field_effect, true, None, None,
                                      "amm n=60 free hub, full vs simplified, nearest")))
    return rows


# ----------------------------------------------------------------------------- main

GROUPS = {"free": group_free, "campbell": group_campbell,
          "mesh": group_mesh, "modes": group_modes,
          "run": group_run, "axial": group_axial}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=None)
    args = parser.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    print("| group | case | command | estimate | true | tol | met | est/true | verdict | truth "
          "| note |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    failures = total = 0
    for name in (args.only or ",".join(GROUPS)).split(","):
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
