"""Report sections on choosing the model: the full model on both routes, bases, selection.

Three studies, each a function of its own module, shown together because they answer one
question: how much model does an answer need, and how do we know?

- the extensible (full) model on both routes (:mod:`compare.studies.full_model`);
- assumed-mode bases: cantilever modes against FE-derived ones (:mod:`compare.studies.fe_basis`);
- model selection: chosen model, estimated and true error, time
  (:mod:`compare.selection.validation`; the report runs its quick subset, the full study is
  ``flexsat validate-selection``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from compare.selection.validation import (
    ValidationRow,
    validate_selection,
    validation_markdown,
    validation_summary,
)
from compare.studies import full_model
from compare.studies.fe_basis import FeBasisStudy, fe_basis_rows, fe_basis_study

__all__ = ["ModelsSection", "models_section", "models_layout", "cross_cases", "basis_study",
           "QUICK_CROSS_CASES"]

QUICK_CROSS_CASES = (
    # the acceptance pairs only: 1e-8 at 1 rad/s, 1e-6 at γ = 50 (docs/theory/full-model.md)
    ("Table I, Ω = 1 rad/s", "paper", None, 1.0, (500, 1000), (20,)),
    ("α = 70, γ = 50", "stubby", 50.0, None, (400, 800), (120,)),
)


@dataclass(frozen=True)
class ModelsSection:
    """Markdown lines and the data files of the three studies.

    ``payload`` holds numbers that do not depend on timing (``models.json``);
    ``timed_payload`` the selection study, whose rows carry wall times (``selection.json``).
    """

    lines: list[str]
    payload: dict
    timed_payload: dict


def _fmt(value: float | None) -> str:
    return "–" if value is None else f"{value:.1e}"


def cross_cases(quick: bool = False) -> tuple:
    """The full-model cross-check cases of the report (the acceptance pairs in quick mode)."""
    return QUICK_CROSS_CASES if quick else full_model.CROSS_CASES


def basis_study(quick: bool = False) -> FeBasisStudy:
    """The bases study at the report's size."""
    return fe_basis_study(max_modes=20 if quick else 40, speeds=3 if quick else 5)


def models_section(quick: bool = False) -> ModelsSection:
    """Run the three studies (smaller in ``quick`` mode) and lay them out."""
    return models_layout(quick, full_model.cross_check_rows(cross_cases(quick)),
                         full_model.correction_rows(), basis_study(quick),
                         validate_selection(quick=True))


def models_layout(quick: bool, cross: list[full_model.CrossRow],
                  correction: list[full_model.CorrectionRow], basis: FeBasisStudy,
                  selection: list[ValidationRow]) -> ModelsSection:
    """Lay out the three studies' results (computed apart: :func:`models_section` or the
    report's tasks)."""
    basis_rows = fe_basis_rows(basis, shown=(5, 10, 20) if quick else (5, 10, 20, 40))
    lines = ["## How much model an answer needs", "",
             "### The full (extensible) model on both routes", "",
             "FE full (quadratic axial elements beside the Hermite bending ones, Coriolis "
             "coupling, gyroscopic solve) against AMM full (cantilever and rod modes), worst "
             "relative difference of the five lowest frequencies. The stubby beam is Table I "
             "with slenderness α = 70 on a hub of radius 0, spun at γ = Ω√(ρAL⁴/EI) = 50.", "",
             "| case | AMM modes | FE NE | FE mesh error | max rel. difference |",
             "|---|---:|---:|---:|---:|"]
    lines += [f"| {r.case} | {r.amm_modes} | {r.fe_elements} | {r.fe_mesh_error:.1e} | "
              f"{r.max_relative_difference:.2e} |" for r in cross]
    lines += ["", "The full model's correction to `foam` (first chordwise mode) against γ²/α²:",
              "", "| α | γ | correction | local exponent | correction·α²/γ² |",
              "|---:|---:|---:|---:|---:|"]
    lines += [f"| {r.slenderness:g} | {r.gamma:g} | {r.correction:.3e} | "
              f"{'' if r.local_exponent is None else f'{r.local_exponent:.3f}'} | "
              f"{r.scaled:.4f} |" for r in correction]
    shown = [k for k in basis_rows[0] if k.startswith("error_n")]
    lines += ["", "### Assumed-mode bases", "",
              f"FOAM in plane on the paper's beam, five lowest frequencies against FE on "
              f"{basis.elements} elements (its own error {basis.reference_error:.1e}); shapes "
              f"needed for {basis.tolerance:.0e}, and the error at a few basis sizes. A basis of "
              "FE modes at both ends of the speed range is good at every speed between; a "
              "basis from one speed is good only there.", "",
              "| basis | Ω (rad/s) | shapes for the tolerance | "
              + " | ".join(f"n = {k[7:]}" for k in shown) + " |",
              "|---|---:|---:|" + "---:|" * len(shown)]
    lines += [f"| {r['basis']} | {r['omega_rad_s']:g} | "
              f"{'not reached' if r['modes_needed'] is None else r['modes_needed']} | "
              + " | ".join(_fmt(r.get(k)) for k in shown) + " |" for r in basis_rows]
    lines += ["", "### Model selection: the quick validation subset", "",
              "Each answer of `flexsat run` and of the commands given `--rtol`/`--atol-tip` "
              "comes from the smallest model the selector finds to meet the tolerance, with "
              "an estimated error. Here the estimate is held against the true error from an "
              "over-resolved reference of the other route. The full study (22 scenes) is "
              "`flexsat validate-selection`.", "", validation_markdown(selection), ""]
    payload = {
        "full_model_cross_check": [asdict(r) for r in cross],
        "full_model_correction": [asdict(r) for r in correction],
        "bases": {"model": basis.model, "count": basis.count, "tolerance": basis.tolerance,
                  "elements": basis.elements, "reference_error": basis.reference_error,
                  "rows": basis_rows},
    }
    timed = {"selection_rows": [asdict(r) for r in selection],
             "selection_summary": validation_summary(selection)}
    return ModelsSection(lines, payload, timed)
