"""Readable text and JSON files of a scene run."""

from __future__ import annotations

from compare.output.digits import significant_digits
from compare.selection.case_runner import AnalysisResult
from compare.selection.records import Answer

__all__ = ["answer_lines", "summary_text", "summary_payload"]


def _fmt(value, digits: int = 6) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def _metres(value, atol_m: float) -> str:
    """A length to within a twentieth of the absolute tolerance."""
    if value is None:
        return "-"
    relative = atol_m / abs(value) if value else None
    return _fmt(value, significant_digits(relative))


def _value_lines(answer: Answer) -> list[str]:
    # the digits the tolerance needs: printed to 6, the paper's 0.29973 Hz "met" at 1e-6 was
    # 1.7e-6 off on the screen
    v = answer.value
    digits = significant_digits(answer.tolerance) if answer.units == "relative" else 6
    if answer.kind in ("frequencies", "campbell", "state-space"):  # a plant: its poles
        rows = list(zip(v["speeds_rad_s"], v["frequencies_hz"], v["growth_rate_1_s"],
                        strict=True))
        if answer.kind == "campbell" and len(rows) > 3:
            rows = [rows[0], rows[len(rows) // 2], rows[-1]]
        lines = []
        for omega, freqs, growth in rows:
            parts = [_fmt(f, digits) if f is not None else f"UNSTABLE(growth {g:.{digits}g}/s)"
                     for f, g in zip(freqs, growth, strict=True)]
            lines.append(f"    omega {omega:g} rad/s: " + ", ".join(parts) + " Hz")
        return lines
    if answer.kind == "critical-speed":
        speed = v["critical_speed_rad_s"]
        return ["    " + ("none: the lowest omega^2 stays positive" if speed is None
                         else f"{speed:.{max(10, digits)}g} rad/s")]
    s = v["summary"]
    if s["status"] != "ok":
        return [f"    {s['status'].upper()}: {s['stop_reason']}"]
    atol = answer.tolerance
    return [f"    peak tip deflection {_metres(s['peak_tip_deflection_m'], atol)} m, residual "
            f"{_metres(s['residual_tip_amplitude_m'], atol)} m, final rate "
            f"{s['final_omega_rad_s']:.6g} rad/s"]


def answer_lines(answer: Answer) -> list[str]:
    """Value, estimated error and model of one answer."""
    plane = answer.value.get("plane", "in")
    head = f"  plane {plane}" if answer.kind not in ("spin-up", "torque-slew") else "  in-plane"
    model = answer.model
    left = ", ".join(x.what + ("" if x.effect is None else f" ({x.effect:.1e})")
                     for x in model.left_out)
    return ([head] + _value_lines(answer) + [
        f"    model {model.label()}{' (explicit)' if model.explicit else ''}; estimated error "
        f"{answer.estimated_error:.1e} {answer.units}, total {answer.total_error:.1e} "
        f"(tolerance {answer.tolerance:.1e}) {'ok' if answer.met else 'NOT MET'}; "
        f"cost {model.cost_s:.3g} s",
        f"    left out: {left or 'nothing'}"] + [f"    note: {n}" for n in model.notes])


def summary_text(title: str, results: tuple[AnalysisResult, ...]) -> str:
    """The run as readable text."""
    lines = [title]
    for result in results:
        lines.append(f"[{result.name}] {result.kind}: {'met' if result.met else 'NOT MET'}")
        for answer in result.answers:
            lines += answer_lines(answer)
        lines += [f"  CANNOT MEET: {f}" for f in result.failures]
    unmet = [r.name for r in results if not r.met]
    lines.append("all analyses met their tolerance" if not unmet
                 else f"not met: {', '.join(unmet)}")
    return "\n".join(lines)


def summary_payload(source: str, title: str, results: tuple[AnalysisResult, ...],
                    files: dict[str, str]) -> dict:
    """The summary JSON: per analysis the verdict, file and each answer's error and model."""
    return {
        "written_by": "flexsat run", "scene": source, "title": title,
        "met": all(r.met for r in results), "files": sorted(files.values()),
        "analyses": [{
            "name": r.name, "kind": r.kind, "met": r.met, "file": files.get(r.name),
            "failures": list(r.failures), "cost_s": r.cost_s,
            "answers": [{"plane": a.value.get("plane", "in"),
                         "estimated_error": a.estimated_error, "error_units": a.units,
                         "total_estimated_error": a.total_error, "tolerance": a.tolerance,
                         "met": a.met, "model": a.model.to_dict()} for a in r.answers],
        } for r in results],
    }
