"""Tracked Campbell diagrams: MAC keeps identities through a true crossing, per-rev crossings,
divergence ranges, the dimensionless form and the CLI."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.optimize as so

import amm
import fem_beam
from compare.cli import main
from compare.output.campbell_plot import tracked_campbell_figure
from compare.studies.campbell import amm_campbell, fe_campbell, parse_speeds

# out of plane the axial field and the bending do not interact (no Coriolis coupling): the
# first axial mode (802 rad/s at rest, falling as ω² = ω0² − Ω²) truly crosses the third
# bending mode (630 rad/s, stiffening); a stocky section (r_g = 0.2 m) puts them close
CROSSING = replace(amm.PAPER_SATELLITE, second_moment=7.3025e-5 * 0.04, plane="out")


def test_sorting_swaps_identities_at_a_crossing_and_mac_tracking_does_not():
    speeds = np.linspace(0.0, 200.0, 41)  # beyond ~270 rad/s it also crosses bending 2
    data = amm_campbell(CROSSING, "foam", speeds, count=5, modes=5, full=True)
    assert data.labels[3] == "mode 4 (axial)" and data.labels[2] == "mode 3 (bending)"
    axial_law = data.eigenvalues_rad2_s2[0, 3] - speeds**2  # K1 − Ω²M1: exact
    # tracked: the axial identity follows its own law everywhere (to round-off) ...
    assert np.allclose(data.eigenvalues_rad2_s2[:, 3], axial_law, rtol=1e-10)
    assert np.all(np.diff(data.eigenvalues_rad2_s2[:, 2]) > 0)  # bending 3 keeps stiffening
    assert data.neighbour_mac.min() > 0.999
    # ... sorted: column 3 starts as bending 3 and ends as the axial mode (a swap)
    sorted_3 = data.sorted_eigenvalues_rad2_s2[:, 2]
    assert sorted_3[0] == pytest.approx(data.eigenvalues_rad2_s2[0, 2], rel=1e-12)
    assert sorted_3[-1] == pytest.approx(axial_law[-1], rel=1e-10)
    assert not np.allclose(sorted_3, data.eigenvalues_rad2_s2[:, 2], rtol=1e-3)


def test_tlam_divergence_range_starts_at_the_critical_speed():
    data = fe_campbell(fem_beam.PAPER_BEAM, "tlam", np.linspace(0.0, 20.0, 41), count=5)
    (start, end), = data.unstable_ranges_rad_s
    # ω² = ω0² − Ω² is linear in Ω², so the interpolated edge is exact up to the route
    ne = int(data.accuracy.split("NE = ")[1].split(",")[0])
    critical = fem_beam.critical_speed(fem_beam.PAPER_BEAM, elements=ne)
    assert start == pytest.approx(critical, rel=1e-9)
    assert end == 20.0 and data.divergence_label == "divergence (TLAM)"


def _root(order: int, mode: int, guess: float, elements: int) -> float:
    def gap(w):
        values = fem_beam.frequencies(fem_beam.PAPER_BEAM, w, "foam", 5, elements=elements)
        return values.eigenvalues_rad2_s2[mode - 1] - (order * w) ** 2

    return so.brentq(gap, 0.7 * guess, 1.3 * guess, xtol=1e-14)


def test_per_rev_crossings_are_within_their_error_estimates_and_converge():
    ne = 172
    errors = []
    for points in (21, 41):
        data = fe_campbell(fem_beam.PAPER_BEAM, "foam", np.linspace(0.0, 20.0, points),
                           count=3, per_rev=(1, 2, 3), elements=ne)
        assert [(c.order, c.mode) for c in data.crossings] == [(1, 1), (2, 1), (3, 1), (3, 2)]
        for c in data.crossings:
            exact = _root(c.order, c.mode, c.omega_rad_s, ne)
            assert abs(c.omega_rad_s - exact) <= c.error_estimate_rad_s
            assert c.frequency_hz == pytest.approx(c.order * c.omega_rad_s / (2 * math.pi),
                                                   rel=1e-14)
        first = data.crossings[0]
        errors.append(abs(first.omega_rad_s - _root(1, 1, first.omega_rad_s, ne)))
    # root-found on the model, not interpolated: the grid no longer matters (interpolated,
    # the error was 5.9e-4 → 1.1e-4 rad/s from 21 to 41 points); the bracket is 1e-10 × 20
    assert max(errors) < 1e-8  # rad/s at Ω ≈ 2.3 rad/s


def test_routes_agree_and_the_dimensionless_form_starts_at_beta_squared():
    speeds = np.linspace(0.0, 10.0, 11)
    fe = fe_campbell(fem_beam.PAPER_BEAM, "foam", speeds, count=5)
    am = amm_campbell(amm.PAPER_SATELLITE, "foam", speeds, count=5, modes=40)
    # the AMM's FOAM stiffening converges slowly in n (mode 1 at 10 rad/s: 1.3e-2 at n = 5,
    # 1.8e-6 at n = 40); the FE mesh is converged to 1e-6
    assert np.allclose(fe.eigenvalues_rad2_s2, am.eigenvalues_rad2_s2, rtol=1e-5)
    lam0 = 2 * math.pi * fe.frequencies_hz[0] * fe.scale_s
    assert np.allclose(lam0, fem_beam.cantilever_beta_l(5) ** 2, rtol=1e-6)
    figure = tracked_campbell_figure([fe, am], per_rev=(1, 2), dimensionless=True)
    labels = [t.get_text() for t in figure.axes[0].get_legend().get_texts()]
    assert "mode 1, FE foam" in labels and "mode 1, AMM foam" in labels


def test_parse_speeds():
    assert np.allclose(parse_speeds("0:60:3", "rpm"), [0.0, math.pi, 2 * math.pi])
    assert np.allclose(parse_speeds("1,2.5"), [1.0, 2.5])
    for bad in ("1", "0:1:1", "a,b", "2,2", "-1,2"):
        with pytest.raises(ValueError, match="--speeds"):
            parse_speeds(bad)


def test_campbell_cli_both_routes(tmp_path, capsys):
    png = tmp_path / "c.png"
    # ω0/√2 below is the simplified model's crossing
    assert main(["campbell", "--method", "amm", "--model", "tlam", "--speeds", "0:20:21",
                 "--simplified", "--per-rev", "1,2", "--plot", str(png),
                 "--dimensionless"]) == 0
    out = capsys.readouterr().out
    assert "unstable: divergence (TLAM) for 1.88326" in out
    # ω1(0)/√2 for the simplified TLAM (its ω² = ω1² − Ω²), printed to the root-finder's 4e-9
    crossing = next(line for line in out.splitlines() if line.startswith("1P crossing: mode 1"))
    speed = float(crossing.split(" at ")[1].split()[0])
    rest = amm.frequencies(amm.PAPER_SATELLITE, 0.0, "natural", modes=5)
    assert speed == pytest.approx(rest.circular_frequencies_rad_s[0] / np.sqrt(2), abs=1e-8)
    assert "root-find error <= " in crossing and "model error <= " in crossing
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["campbell", "--speeds", "0,100,200", "--unit", "rpm", "--count", "2"]) == 0
    assert "3 speeds on [0, 20.944] rad/s" in capsys.readouterr().out


def test_campbell_cli_warns_when_tracking_is_ambiguous(capsys):
    # in plane the full model's Coriolis coupling makes the modes veer strongly near
    # 290 rad/s; a 10 rad/s grid cannot resolve it, and the output says so
    assert main(["campbell", "--method", "amm", "--full", "--speeds", "0:300:31",
                 "--count", "6"]) == 0
    assert "warning: mode tracking is ambiguous between 290 and 300 rad/s" in \
        capsys.readouterr().out


def test_campbell_cli_compares_the_routes(tmp_path, capsys):
    png = tmp_path / "both.png"
    assert main(["campbell", "--speeds", "0:10:11", "--compare", "--modes", "10",
                 "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    # AMM's FOAM at n = 10 is off by 1.1e-3 at 10 rad/s (it converges slowly in n)
    difference = float(out.split("largest relative ω² difference ")[1].split()[0])
    assert 1e-4 < difference < 3e-3
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_campbell_cli_compares_the_full_models(capsys):
    # FE full (default mesh, 1e-6) against AMM full with 20 modes per field: measured 3.2e-6
    # at 5 rad/s (AMM's error grows with spin, 1.1e-7 with 40 modes)
    assert main(["campbell", "--full", "--compare", "--speeds", "0:5:6", "--count", "3",
                 "--modes", "20"]) == 0
    out = capsys.readouterr().out
    assert "FE full model" in out
    difference = float(out.split("largest relative ω² difference ")[1].split()[0])
    assert 1e-7 < difference < 1e-5


@pytest.mark.parametrize(("argv", "message"), [
    (["--speeds", "0:1:5", "--per-rev", "0"], "--per-rev must be a comma-separated list"),
    (["--speeds", "0:1:5", "--omega-max", "2", "--points", "3"], "either --speeds"),
    ([], "campbell needs --speeds"),
    (["--speeds", "0:1:5", "--elements", "9", "--method", "amm"],
     "--elements applies to --method fe only"),
])
def test_campbell_cli_refusals(capsys, argv, message):
    assert main(["campbell", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_an_amm_fallback_sweep_says_so_and_advises_the_mesh(capsys):
    # no assumed-mode basis reaches 1e-6 over 0–20 rad/s: the paper's n = 5 is drawn and
    # flagged. Its NOT MET once advised "drop --modes", an option the user had not given.
    assert main(["campbell", "--method", "amm", "--model", "foam", "--omega-max", "20",
                 "--points", "5", "--count", "3"]) == 0
    line = capsys.readouterr().out.splitlines()[1]
    # at 20 rad/s the axial field moves the lowest modes by 1.2e-3: the full model is drawn
    assert line.startswith("amm model amm n=5 full (fallback)") and "NOT MET" in line
    assert "--method fe" in line and "--modes" not in line


def test_compared_routes_draw_the_same_model(capsys):
    # the axial field moves the lowest modes by 7e-5 at 5 rad/s: the first route builds it,
    # and the second draws the full model too, or their difference would be the field's
    assert main(["campbell", "--compare", "--speeds", "0:5:6", "--count", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    models = [line for line in lines if " model " in line and "(chosen)" in line]
    assert len(models) == 2 and all(" full (chosen)" in line for line in models)
    difference = next(line for line in lines if line.startswith("AMM route on the same"))
    assert float(difference.split("difference ")[1].split()[0]) < 1e-6
