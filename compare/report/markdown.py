"""The sections of ``REPORT.md``, each built from a payload or a study result (text only)."""

from __future__ import annotations

from compare.paper.responses import CaseResponse
from compare.paper.verdicts import (
    CLOSE_RELATIVE,
    IDENTITY_RELATIVE,
    INSIGNIFICANT_FRACTION,
    MUCH_LARGER_RATIO,
    ORDER_RELATIVE,
    SUBSTANTIAL_FRACTION,
)
from compare.studies.convergence import COUNT, ConvergenceStudy
from compare.studies.crosscheck import CampbellComparison, ProjectionCheck
from compare.studies.settings import REPEAT_BUDGET_S

__all__ = ["table2_section", "claims_section", "campbell_section", "convergence_section",
           "speed_section", "responses_section", "run_section"]


def _table(header: list[str], rows: list[list[str]], align: str | None = None) -> list[str]:
    align = align or "-" * len(header)
    marks = ["---:" if a == "r" else "---" for a in align]
    return (["| " + " | ".join(header) + " |", "|" + "|".join(marks) + "|"]
            + ["| " + " | ".join(row) + " |" for row in rows])


def key_findings(table2: dict, claims: dict) -> list[str]:
    """The report's findings in a few lines, computed from the Table II and claims payloads."""
    rows = table2["rows"]
    devs = [r["amm_rel_dev"] for r in rows] + [r["fe_rel_dev"] for r in rows]
    route_gap = max(abs(r["amm_hz"] - r["fe_hz"]) / r["fe_hz"] for r in rows)
    primary = next(f for f in table2["systematic_cause"]["fits"]
                   if f["hypothesis"] == table2["systematic_cause"]["primary_hypothesis"])
    flagged = [r for r in rows if not r["consistent"]]
    verdicts = [c["verdict"] for c in claims["claims"]]
    missed = [c for c in claims["claims"] if c["verdict"] != "reproduced"]
    critical = next((c for c in claims["claims"] if c["id"] == "tlam-critical-speed"), None)
    lines = ["## Key findings", "",
             f"- The two independent routes agree on all {len(rows)} Table II entries to "
             f"{route_gap:.1e} (relative; the paper's n = 5 truncation). Both lie "
             f"{min(devs):+.2%} to {max(devs):+.2%} from the printed values.",
             f"- One common factor ({primary['hypothesis']}, s = {primary['factor']:.6f}) "
             f"reconciles {primary['consistent_count']} of {len(rows)} entries within their "
             "printed precision; flagged: "
             + ", ".join(f"{r['case']} mode {r['mode']} ({r['paper_text']} Hz)" for r in flagged)
             + "."]
    if critical is not None and critical["computed_number"] is not None:
        lines.append(f"- TLAM diverges past {critical['computed_number']:.5f} rad/s, the first "
                     "natural circular frequency (both routes).")
    lines.append(f"- {verdicts.count('reproduced')} of {len(verdicts)} claims of the text are "
                 "reproduced" + ("; not reproduced: " + ", ".join(f"`{c['id']}`" for c in missed)
                                 if missed else "") + " (reasons below).")
    return lines + [""]


def table2_section(payload: dict) -> list[str]:
    """Table II reconciliation: rows, the systematic-cause fits, the table against itself."""
    lines = ["## Table II reconciliation", "",
             f"Source: {payload['source']}. AMM with n = {payload['amm_modes']} (the paper's "
             "n), FE on the default converged mesh (1e-6), prescribed hub, simplified model, "
             f"spin {payload['spin_rad_s']:g} rad/s. Deviations are (computed − paper)/paper; "
             "residual and allowed are those of the primary fit (below).", ""]
    rows = [[r["case"], str(r["mode"]), r["paper_text"], f"{r['amm_hz']:.6f}",
             f"{r['fe_hz']:.6f}", f"{r['amm_rel_dev']:+.2e}", f"{r['fe_rel_dev']:+.2e}",
             f"{r['residual']:+.2e}", f"{r['allowed']:.2e}",
             "yes" if r["consistent"] else "**no**"] for r in payload["rows"]]
    lines += _table(["case", "mode", "paper (Hz)", "AMM (Hz)", "FE (Hz)", "AMM dev", "FE dev",
                     "residual", "allowed", "consistent"], rows, "lrrrrrrrrl")
    cause = payload["systematic_cause"]
    lines += ["", f"**Systematic cause.** Rule: {cause['threshold']}. Primary hypothesis: "
                  f"`{cause['primary_hypothesis']}`.", ""]
    fit_rows = [[f["hypothesis"], f["reference"], f"{f['factor']:.7f}",
                 f"{f['factor_low']:.7f} – {f['factor_high']:.7f}",
                 f"{f['least_squares_factor']:.7f} ± {f['least_squares_log_std']:.1e}",
                 f"{f['consistent_count']}/{len(payload['rows'])}",
                 ", ".join(f"{x['case']} {x['mode']} ({x['excess_over_allowed']:.1f}×)"
                           for x in f["flagged"]) or "none"] for f in cause["fits"]]
    lines += _table(["hypothesis", "vs", "factor s", "consistent interval", "least squares",
                     "consistent", "flagged (residual / allowed)"], fit_rows, "llrrrrl")
    lines += [""] + [f"- `{f['hypothesis']}`: {f['description']}." for f in cause["fits"]
                     if f["reference"] == "amm"]
    for cand in cause["candidates"]:
        flagged = ", ".join(f"{f['case']} {f['mode']}" for f in cand["flagged"]) or "none"
        inside = "inside" if cand["inside_fitted_interval"] else "outside"
        lines.append(f"- Candidate `{cand['name']}` ({cand['description']}, s = "
                     f"{cand['factor']:.7f}): {inside} the fitted interval; "
                     f"{cand['consistent_count']}/{len(payload['rows'])} entries consistent "
                     f"with it exactly (flagged: {flagged}).")
    lines += [f"- The linear model in ln s differs from a re-solve with EI scaled by s² by "
              f"{cause['linearization_error']:.1e} (relative).",
              f"- Finding: {cause['finding']}.", ""]
    own = payload["self_consistency"]
    lines += [f"**The table against itself.** Rule: {own['threshold']}.", ""]
    lines += _table(["entry", "relation", "approx. error", "implied natural (Hz)",
                     "printed natural (Hz)", "consistent"],
                    [[f"{c['case']} {c['mode']}", c["relation"],
                      f"{c['approximation_error']:.1e}",
                      f"{c['implied_natural_low_hz']:.5f} – {c['implied_natural_high_hz']:.5f}",
                      f"{c['natural_low_hz']:.5f} – {c['natural_high_hz']:.5f}",
                      "yes" if c["consistent"] else "**no**"] for c in own["checks"]],
                    "llrrrl")
    worst = own["foam_first_order_error_max"]
    lines += ["", f"The FOAM relation is first order in Ω² with modal coupling neglected; on "
                  f"the computed model its error is at most {worst:.1e} (relative, in "
                  "frequency), which widens each FOAM interval.",
              f"Finding: {own['finding']}.", "",
              "Flagged entries:", ""]
    lines += [f"- {r['case']} {r['mode']}: {r['note']}" for r in payload["rows"]
              if not r["consistent"]]
    return lines + [""]


def claims_section(payload: dict) -> list[str]:
    """The claims with verdicts, then each reason."""
    lines = ["## Claims", "",
             f"Thresholds: insignificant <= {INSIGNIFICANT_FRACTION:.0%} and substantial >= "
             f"{SUBSTANTIAL_FRACTION:.0%} of the larger peak tip deflection (largest pointwise "
             f"difference of the two histories); much larger >= {MUCH_LARGER_RATIO:g}×; a "
             "printed number is reproduced within half a unit of its last digit, 'within X' up "
             f"to {CLOSE_RELATIVE:.0%} unless a bound excludes it; identities to "
             f"{IDENTITY_RELATIVE:.0e}, orderings by more than {ORDER_RELATIVE:.0e}.", ""]
    lines += _table(["claim", "paper", "computed", "verdict"],
                    [[f"`{c['id']}`", c["paper_value"], c["computed_value"],
                      f"**{c['verdict']}**"] for c in payload["claims"]])
    lines += ["", "Reasons:", ""]
    lines += [f"- `{c['id']}` ({c['source']}): {c['reason']}." for c in payload["claims"]]
    return lines + [""]


def campbell_section(comparison: CampbellComparison, projection: ProjectionCheck,
                     figure: str) -> list[str]:
    """Campbell diagrams of both routes, their difference, and D vs the projected FE K_g."""
    fe = comparison.fe[0]
    lines = ["## Campbell diagram: FE and AMM", "",
             f"0–{fe.omega_rad_s[-1]:g} rad/s at {fe.omega_rad_s.size} speeds, five modes; FE "
             f"on {fe.size} elements (reduced-basis sweep, checked reduction error: "
             + ", ".join(f"{m} {e:.1e}" for m, e in comparison.fe_reduction_error.items())
             + "). Difference: |ω²_AMM − ω²_FE| / max(|ω²_FE|, EI/ρAL⁴).", "",
             f"![Campbell diagram]({figure})", ""]
    rows = []
    for (model, n), diff in sorted(comparison.differences.items()):
        rows.append([model.upper(), str(n)] + [f"{v:.1e}" for v in diff.max(axis=0)]
                    + [f"{diff[-1].max():.1e}"])
    lines += _table(["model", "AMM n"] + [f"mode {k}" for k in range(1, COUNT + 1)]
                    + [f"all modes at {fe.omega_rad_s[-1]:g} rad/s"], rows, "lr" + "r" * 6)
    lines += ["", "TLAM is exact on the cantilever modes at any n (its spin term is −Ω²M), so "
                  "its difference is the FE mesh error; FOAM's stiffened shapes need more modes "
                  "as the spin grows.", "",
              f"**D against the projected FE geometric stiffness** (n = {projection.modes}; "
              "2ΦᵀAΦ with Φ the Hermite interpolant of the cantilever modes, relative to the AMM "
              "matrix):", ""]
    rows = [[name] + [f"{g:.2e}" for g in projection.gaps[name]]
            + [f"{projection.orders[name]:.2f}"] for name in ("D", "M2", "K2")]
    lines += _table(["matrix"] + [f"NE {n}" for n in projection.elements] + ["observed order"],
                    rows, "l" + "r" * (len(projection.elements) + 1))
    return lines + [""]


def convergence_section(study: ConvergenceStudy, payload: dict, figures: tuple[str, str]
                        ) -> list[str]:
    """AMM error in n and FE error in NE, with the observed rates and floors."""
    s = study.settings
    shown = [n for n in (1, 2, 3, 5, 8, 10, 15, 20, 30, 40) if n <= s.amm_max_modes]
    if s.amm_max_modes not in shown:
        shown.append(s.amm_max_modes)
    error = {(p.modes, p.omega_rad_s): p.error for p in study.amm}
    lines = ["## Convergence", "",
             f"AMM FOAM (prescribed hub, simplified) against FE on {s.reference_elements} "
             f"elements: worst relative frequency error of modes 1 … min(n, {COUNT}).", "",
             f"![AMM convergence]({figures[0]})", ""]
    lines += _table(["n"] + [f"Ω = {w:g}" for w in s.amm_omegas_rad_s],
                    [[str(n)] + [f"{error[(n, w)]:.2e}" for w in s.amm_omegas_rad_s]
                     for n in shown], "r" * (1 + len(s.amm_omegas_rad_s)))
    lines += ["", "Observed rate in n (log-log slope, n >= 5, errors between 100× the FE "
                  "floor and 1e-3):", ""]
    lines += [_rate_item(r, "n") for r in payload["amm_order"]]
    lines += ["", "FE (cubic Hermite): worst relative error of the five lowest frequencies "
                  "against the analytic cantilever values at Ω = 0 and against the reference "
                  f"mesh (NE {s.reference_elements}) at spin.", "",
              f"![FE convergence]({figures[1]})", ""]
    fe_error = {(p.elements, p.omega_rad_s): p.error for p in study.fe}
    lines += _table(["NE"] + [f"Ω = {w:g}" for w in s.fe_omegas_rad_s],
                    [[str(ne)] + [f"{fe_error[(ne, w)]:.2e}" for w in s.fe_omegas_rad_s]
                     for ne in s.fe_elements], "r" * (1 + len(s.fe_omegas_rad_s)))
    lines += ["", "Observed order in NE (errors between 100× the floor — the smallest error, "
                  "when finer meshes do worse — and 1e-3; "
                  "floor reached when a finer mesh lies 10× above the fitted line):", ""]
    lines += [_rate_item(r, "NE") for r in payload["fe_order"]]
    return lines + [""]


def _rate_item(rate: dict, size: str) -> str:
    slope = "n/a" if rate["slope"] is None else f"{rate['slope']:.2f}"
    fitted = (f"{size} {rate['fitted'][0]}–{rate['fitted'][-1]}" if rate["fitted"]
              else "no asymptotic points")
    floor = "floor reached" if rate["floor_reached"] else "no floor yet"
    return (f"- Ω = {rate['omega_rad_s']:g} rad/s: slope {slope} ({fitted}); smallest error "
            f"{rate['smallest']:.1e} at {size} {rate['smallest_at']} ({floor}).")


def speed_section(study: ConvergenceStudy, figure: str) -> list[str]:
    """Speed against error: the smallest model of each route that reaches a few accuracies."""
    lines = ["## Speed against error", "",
             "Same points as above with their measured wall time (best of "
             f"{study.settings.repeat}, or one run for calls over "
             f"{REPEAT_BUDGET_S:g} s; times vary from run to run, errors do not). Time is "
             "assembly + eigen-solve for frequencies, the integration alone for maneuvers. "
             f"AMM counts from n = {COUNT}, where all five modes are compared, as with FE. The "
             "table gives the smallest n or NE that reaches each error, and its time.", "",
             f"![Speed against error]({figure})", ""]
    targets = (1e-3, 1e-6, 1e-9)
    rows = []
    spins = sorted(set(study.settings.amm_omegas_rad_s) & set(study.settings.fe_omegas_rad_s))
    for w in spins:
        amm_points = [p for p in study.amm if p.omega_rad_s == w and p.modes >= COUNT]
        for route, points, size in (("AMM", amm_points, "n"),
                                    ("FE", [p for p in study.fe if p.omega_rad_s == w], "NE")):
            cells = []
            for target in targets:
                # the smallest model that reaches the target (times are too noisy to pick by)
                best = next((p for p in points if p.error <= target), None)
                cells.append("—" if best is None else
                             f"{(best.assemble_s + best.solve_s) * 1e3:.2f} ms "
                             f"({size} {getattr(best, 'modes', None) or best.elements})")
            rows.append([f"{w:g}", route] + cells)
    lines += _table(["Ω", "route"] + [f"error <= {t:.0e}" for t in targets], rows, "rllll")
    lines += ["", "Integrators (FOAM slew τ0 = 300 N·m, error: max tip difference against a "
                  f"compiled run at rtol {study.settings.work_reference_rtol:g}):", ""]
    lines += _table(["method", "rtol", "max tip error (m)", "steps", "time (ms)"],
                    [[p.method, f"{p.rtol:.0e}", f"{p.error_m:.2e}", str(p.steps),
                      f"{p.wall_s * 1e3:.1f}"] for p in study.work], "lrrrr")
    return lines + [""]


def responses_section(responses: tuple[CaseResponse, ...], figures: dict[str, str],
                      files: dict[str, str]) -> list[str]:
    """Time responses like Figs. 3–6 with a summary table."""
    lines = ["## Time responses (Figs. 3–6)", "",
             "Simplified model, n = 5, compiled DOP853 at the default tolerances, 1001 samples; "
             "spin-ups (eq. 31, t_f = 20 s) to 60 s, torque slews (eq. 32, T = 15 s, free hub) "
             "to 40 s. A run is stopped as diverged once the tip passes 100 L.", ""]
    lines += [f"![{name}]({path})" for name, path in figures.items()] + [""]
    rows = []
    for r in responses:
        for model in ("foam", "tlam"):
            s = r.run(model).summary()
            residual = s["residual_tip_amplitude_m"]
            rows.append([r.case.figure, r.case.label, model.upper(), s["status"],
                         f"{s['peak_tip_deflection_m']:.4g}",
                         "—" if residual is None else f"{residual:.4g}",
                         f"{s['peak_omega_rad_s']:.4f}", f"[csv]({files[(r.case.name, model)]})"])
    lines += _table(["figure", "case", "model", "status", "peak tip (m)",
                     "residual tip (m)", "peak rate (rad/s)", "data"], rows, "llllrrrl")
    return lines + [""]


def run_section(run: dict) -> list[str]:
    """What was run: versions, machine, settings, section times."""
    lines = ["## What was run", ""]
    lines += [f"- {name}: {version}" for name, version in run["versions"].items()]
    lines += [f"- machine: {run['machine']['platform']}, {run['machine']['cpu_count']} CPUs "
              f"({run['machine']['processor'] or run['machine']['machine']})",
              f"- settings: `{run['settings']['name']}` — "
              + ", ".join(f"{k} = {v}" for k, v in run["settings"].items() if k != "name"),
              _wall_line(run),
              "- wall time by task (s"
              + ("; * in the second process" if run.get("processes", 1) > 1 else "") + "): "
              + ", ".join(f"{k}{'*' if run.get('task_process', {}).get(k) else ''} {v:.2f}"
                          for k, v in run["timings_s"].items() if k != "total"), ""]
    return lines


def _wall_line(run: dict) -> str:
    total = run["timings_s"]["total"]
    since = run.get("process_start_to_report_s")
    processes = run.get("processes", 1)
    return (f"- wall time of this report: {total:.2f} s for the studies, figures and data on "
            f"{processes} process{'es' if processes > 1 else ''}"
            + ("" if since is None else
               f"; {since:.2f} s from the start of the process (Python start-up and imports "
               "included)") + ".")
