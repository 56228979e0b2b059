"""Regressions found by the audit of the newer code (experiments/audit_fe.py): answers whose
printed accuracy was wrong. Each test failed before its fix; the truth is independent of the
answer's own estimate (named in each test)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from compare.cli import main
from compare.scenes.beam_scene import PAPER_SCENE

BETA_L = (1.8751040687119611, 4.6940911329741745, 7.8547574382376126)


def _cantilever_hz() -> np.ndarray:
    """The paper's beam at rest, clamped-free: f_k = β_k² √(EI/ρAL⁴) / 2π (analytic)."""
    s = PAPER_SCENE
    w0 = math.sqrt(s.youngs_modulus * s.second_moment / (s.density * s.area * s.length**4))
    return np.array([b**2 * w0 / (2 * math.pi) for b in BETA_L])


def _off(printed, exact) -> float:
    return float(np.max(np.abs(np.asarray(printed, float) - exact) / exact))


RTOL = 1e-9


def test_modes_prints_its_frequencies_to_the_accuracy_it_claims(tmp_path, capsys):
    # `modes` printed its frequencies to 6 significant digits ("0.29973 Hz", the trailing zero
    # dropped) beside "estimated error 2.4e-10 (tolerance 1e-9)": the numbers on the screen
    # were 5e-7 off the analytic cantilever, 500× the tolerance said met. The tolerance
    # holds the mesh's error (<= rtol/2 by the selection) plus the rounding (<= rtol/20
    # by compare.output.digits): within rtol.
    code = main(["modes", "--model", "natural", "--omega", "0", "--plane", "out", "--count",
                 "3", "--rtol", repr(RTOL), "--vtu", str(tmp_path / "m.vtu")])
    out = capsys.readouterr().out
    assert code == 0 and "NOT MET" not in out
    printed = [float(x) for x in re.findall(r"([0-9.e+-]+) Hz", out.splitlines()[0])]
    assert len(printed) == 3
    assert _off(printed, _cantilever_hz()) <= RTOL


def test_frequency_table_prints_to_the_accuracy_it_claims(capsys):
    # the `frequencies` text table had the same 6-digit f (Hz) column (ω² had 10 digits)
    code = main(["frequencies", "--model", "natural", "--omega", "0", "--plane", "out",
                 "--count", "3", "--rtol", repr(RTOL)])
    out = capsys.readouterr().out
    assert code == 0 and "NOT MET" not in out
    rows = [line.split() for line in out.splitlines() if re.match(r"\s+\d+\s", line)]
    hz = [float(r[2]) for r in rows]
    omega2 = [float(r[1]) for r in rows]
    exact = _cantilever_hz()
    assert _off(hz, exact) <= RTOL
    assert _off(np.sqrt(omega2) / (2 * math.pi), exact) <= RTOL


def test_run_text_prints_to_the_accuracy_it_claims():
    # `flexsat run` printed "0.29973, 1.87838, … Hz" with "(tolerance 1.0e-06) ok" for the
    # paper's satellite: 1.7e-6 off on the screen (its JSON was right)
    from compare.selection.report_text import answer_lines
    from compare.selection.spectral import select_spectrum

    answer = select_spectrum(PAPER_SCENE, "out", "prescribed", "natural", [0.0], 3, RTOL)
    assert answer.met
    line = next(x for x in answer_lines(answer) if x.strip().startswith("omega 0 rad/s"))
    printed = [float(x) for x in line.split(":", 1)[1].replace("Hz", "").split(",")]
    assert _off(printed, _cantilever_hz()) <= RTOL


@pytest.mark.parametrize(("tolerance", "digits"), [(1e-3, 6), (1e-6, 8), (1e-9, 11),
                                                    (1e-12, 14), (None, 6)])
def test_significant_digits_keep_the_rounding_within_a_twentieth(tolerance, digits):
    from compare.output.digits import significant_digits

    assert significant_digits(tolerance) == digits
    if tolerance is not None:
        # the worst rounding of d digits (leading digit 1) against the tolerance's share
        assert 5 * 10.0**-digits <= tolerance / 20 * (1 + 1e-12)


def test_campbell_crossing_model_error_is_that_modes_own():
    # The crossings' "model error <=" was the sweep's worst estimate (every mode, both ends)
    # times the crossing's sensitivity: on the paper's beam 80-3.8e5 × the true error
    # (experiments/audit_fe.py), useless as a bound. TLAM out of plane is the natural beam,
    # so its 1P crossings are the cantilever's ω_k exactly (analytic truth); the model's own
    # part of the error is its root, found tightly on the chosen mesh, against ω_k.
    import scipy.optimize as so

    import fem_beam
    from compare.scenes.beam_scene import fe_beam

    code_out = _campbell(["--model", "tlam", "--plane", "out", "--speeds", "0:20:5",
                          "--count", "3", "--per-rev", "1"])
    ne = int(re.search(r"NE = (\d+)", code_out).group(1))
    lines = re.findall(r"1P crossing: mode (\d) at ([0-9.]+) rad/s.*model error <= "
                       r"([0-9.e+-]+) rad/s", code_out)
    assert [int(m) for m, _, _ in lines] == [1, 2]
    omega_k = 2 * math.pi * _cantilever_hz()
    beam = fe_beam(PAPER_SCENE, "out")
    for mode, _, printed in lines:
        k = int(mode) - 1

        def gap(w, k=k):
            return fem_beam.frequencies(beam, w, "tlam", 3, ne).eigenvalues_rad2_s2[k] - w**2

        root = so.brentq(gap, 0.9 * omega_k[k], 1.1 * omega_k[k], xtol=1e-14, rtol=1e-15)
        true = abs(root - omega_k[k])
        # the selection's mesh estimates read 0.73-2.9 of the true error; 0.5 is its safety
        # margin, 20 the audit's line for a uselessly pessimistic estimate
        assert 0.5 * true <= float(printed) <= 20.0 * true


def _campbell(extra: list[str]) -> str:
    import contextlib
    import io

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        assert main(["campbell", *extra]) == 0
    return buffer.getvalue()


def test_campbell_unstable_edge_says_how_accurate_it_is():
    # The edges of an unstable range were printed to 10 digits with no accuracy at all. In
    # plane the simplified TLAM diverges exactly at the cantilever's ω_1 (analytic truth);
    # the model's own part is the root of the mesh's lowest ω², found tightly, against ω_1.
    import scipy.optimize as so

    import fem_beam
    from compare.scenes.beam_scene import fe_beam

    ne = 8
    out = _campbell(["--model", "tlam", "--speeds", "0:20:5", "--count", "3",
                     "--simplified", "--elements", str(ne)])
    found = re.search(r"unstable: .* for ([0-9.]+) to 20 rad/s \(edge root-found: error <= "
                      r"([0-9.e+-]+) rad/s, model error <= ([0-9.e+-]+) rad/s\)", out)
    assert found is not None
    edge, root_find, model_error = (float(x) for x in found.groups())
    omega_1 = 2 * math.pi * _cantilever_hz()[0]
    beam = fe_beam(PAPER_SCENE, "in")
    root = so.brentq(lambda w: fem_beam.frequencies(beam, w, "tlam", 1, ne)
                     .eigenvalues_rad2_s2[0], 1.8, 2.0, xtol=1e-14, rtol=1e-15)
    true = abs(root - omega_1)
    # as the crossings: within [0.5, 20] of the model's true error, and the printed edge
    # within the two bounds and the 10-digit print's rounding
    assert 0.5 * true <= model_error <= 20.0 * true
    assert abs(edge - omega_1) <= root_find + model_error + 5e-10 * edge


def test_free_hub_record_names_the_meshes_it_was_checked_against():
    # The free hub's dense solve stops at 400 elements, so 150 elements for 50 modes are
    # checked against NE/2 and NE/4 (check_meshes with the limit); the record said "2 NE and
    # 4 NE" (the prescribed hub's rule). The truth: the meshes the estimate used.
    from compare.routes.fe_free_hub import DENSE_ELEMENT_LIMIT
    from compare.selection.richardson import check_meshes
    from compare.selection.spectral import select_spectrum

    assert check_meshes(150, 50, limit=DENSE_ELEMENT_LIMIT) == (75, 37)
    answer = select_spectrum(PAPER_SCENE, "in", "free", "foam", [5.0], 50, 1e-3,
                             elements=150, full=False)
    assert "against NE/2 and NE/4" in answer.model.estimator


def test_free_hub_mesh_names_the_count_it_cannot_give(capsys):
    # it said "modes must be between 1 and 2 for this model", an option the user never gave
    code = main(["frequencies", "--model", "foam", "--omega", "1", "--hub", "free",
                 "--elements", "1", "--count", "3"])
    assert code == 2
    assert "count must be in [1, 2] on 1 elements, got 3" in capsys.readouterr().err


def test_campbell_table_prints_the_digits_a_tight_tolerance_needs(capsys):
    # it printed 10 digits whatever the tolerance: at rtol 1e-11 their rounding (up to 5e-10)
    # was 50 times the tolerance; a twentieth of it needs 13 (compare.output.digits)
    code = main(["campbell", "--model", "foam", "--omega-max", "2", "--points", "3",
                 "--rtol", "1e-11"])
    out = capsys.readouterr().out
    assert code == 0
    row = out.strip().splitlines()[-1].split(",")
    mantissa = row[1].split("e")[0].replace(".", "").lstrip("0")
    assert len(mantissa) >= 12  # 13 significant digits, a trailing zero dropped at most
