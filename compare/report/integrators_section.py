"""The report's section on the maneuver integrators: work-precision of DOP853 and the
exponential method on n = 5, n = 40 and the full model, read at equal tip error.

The runs are :func:`compare.studies.integrators.fly_families` on
:data:`~compare.studies.integrators.REPORT_FAMILIES`; the bench (``flexsat bench
maneuvers``) flies more tolerances and more repeats of the same study.
"""

from __future__ import annotations

import math

from matplotlib.figure import Figure

from compare.studies.integrators import IntegratorStudy, target_ratios

__all__ = ["integrators_figure", "integrators_lines", "integrators_payload"]

_STYLE = {"DOP853, simplified n = 5": ("o-", "C0"),
          "exponential, simplified n = 5": ("s-", "C1"),
          "exponential, simplified n = 40": ("^-", "C2"),
          "exponential, full n = 5": ("D-", "C3")}


def _decade(rtol: float) -> bool:
    return abs(math.log10(rtol) - round(math.log10(rtol))) < 1e-9


def integrators_figure(study: IntegratorStudy) -> Figure:
    """Tip error against wall time, one curve per family; the DOP853 references of the stiff
    models as single points (their cost is the same at any tolerance)."""
    figure = Figure(figsize=(6.4, 4.6), layout="constrained")
    axes = figure.subplots()
    for label, (marker, color) in _STYLE.items():
        runs = [r for r in study.runs if r.family == label]
        if runs:
            axes.loglog([r.wall_s * 1e3 for r in runs], [max(r.tip_error_m, 1e-14) for r in runs],
                        marker, color=color, ms=4, label=label)
            for r in (r for r in runs if _decade(r.rtol)):
                axes.annotate(f"{r.rtol:.0e}", (r.wall_s * 1e3, max(r.tip_error_m, 1e-14)),
                              fontsize=6, xytext=(3, 3), textcoords="offset points")
    for reference in study.references:
        if "n = 5" in reference.family and "simplified" in reference.family:
            continue
        axes.axvline(reference.wall_s * 1e3, color="0.5", ls=":", lw=1)
        # x in data, y in axes fraction: the label stays inside whatever the error range
        axes.text(reference.wall_s * 1e3, 0.03, f"{reference.family.replace(' reference', '')}"
                  f": {reference.steps} steps at any rtol (stability)", rotation=90,
                  fontsize=6, color="0.3", ha="right", va="bottom",
                  transform=axes.get_xaxis_transform())
    axes.set_xlabel("wall time of the integration (ms)")
    axes.set_ylabel("max tip error against DOP853 at rtol 1e-11 (m)")
    axes.set_title("Maneuver integrators: FOAM slew τ0 = 300 N·m, 0–40 s")
    axes.grid(True, which="major", alpha=0.3)
    axes.legend(fontsize=7, loc="upper right")
    return figure


def integrators_payload(study: IntegratorStudy) -> dict:
    """Every run and reference (timings included) and the ratios at equal tip error."""
    def row(r):
        return {"family": r.family, "rtol": r.rtol,
                "tip_error_m": None if math.isnan(r.tip_error_m) else r.tip_error_m,
                "steps": r.steps, "wall_s": r.wall_s}

    return {"runs": [row(r) for r in study.runs],
            "references": [row(r) for r in study.references],
            "at_equal_tip_error": [
                {"tip_error_at_most_m": level, "comparison": name,
                 "run": None if run is None else run.family,
                 "baseline": None if base is None else base.family,
                 "ratio": None if math.isnan(ratio) else ratio}
                for level, name, run, base, ratio in target_ratios(list(study.runs))]}


def _describe(run) -> str:
    if run is None:
        return "none meets it"
    return f"{run.family}, rtol {run.rtol:.0e} ({run.wall_s * 1e3:.1f} ms)"


def integrators_lines(study: IntegratorStudy, figure: str) -> list[str]:
    """The section's Markdown."""
    lines = ["## Maneuver integrators: stiff models", "",
             "Many modes and the full model make the explicit DOP853 pay for the stability of "
             "their fastest mode, whatever the tolerance. The exponential integrator solves the "
             "structure's modes at rest exactly and steps only the nonlinear rest "
             "(docs/theory/exponential-integrator.md); `method=\"auto\"` takes it above "
             "300 rad/s. Tip error: max difference at 401 samples against DOP853 at rtol 1e-11 "
             "on the same model (best of 3: times vary from run to run, errors do not). Every "
             "family is flown on one ladder, three rungs a decade from rtol 1e-5 to 1e-9; the "
             "table shows the decade rungs, the ratios below use every rung "
             "(`integrators.json` holds them all).", "",
             f"![Maneuver integrators]({figure})", "",
             "| model | integrator | rtol | tip error (m) | steps | time (ms) |",
             "|---|---|---:|---:|---:|---:|"]
    for r in study.runs:
        if not _decade(r.rtol):
            continue
        integrator, model = r.family.split(", ", 1)
        lines.append(f"| {model} | {integrator} | {r.rtol:.0e} | {r.tip_error_m:.1e} | "
                     f"{r.steps} | {r.wall_s * 1e3:.1f} |")
    for r in study.references:
        model = r.family.split(", ", 1)[1]
        lines.append(f"| {model} | DOP853 (the reference) | 1e-11 | — | {r.steps} | "
                     f"{r.wall_s * 1e3:.1f} |")
    lines += ["", "At equal tip error (the cheapest run meeting each level against the cheapest "
              "simplified n = 5 run; the targets set for this tool: n = 40 within 10×, the "
              "full model within 3×):", "",
              "| tip error ≤ (m) | comparison | run | baseline | ratio |",
              "|---:|---|---|---|---:|"]
    for level, name, run, base, ratio in target_ratios(list(study.runs)):
        text = "—" if math.isnan(ratio) else f"{ratio:.1f}×"
        lines.append(f"| {level:.0e} | {name} | {_describe(run)} | {_describe(base)} | "
                     f"{text} |")
    return lines + [""]
