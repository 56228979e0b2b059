"""Divergence and flutter told apart, with growth rates checked against a direct eigen-solve;
results whose conditioning makes them meaningless are refused (issue 11, item 7)."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from amm import PAPER_SATELLITE, frequencies, tlam_critical_speed
from amm.frequencies import MEANINGLESS_ERROR
from amm.linearization import linearize
from amm.matrices import modal_matrices
from compare.cli import main
from compare.routes.amm_payloads import frequencies_payload

SOFT = replace(PAPER_SATELLITE, youngs_modulus=1.0)  # E = 1 Pa: spin dominates, flutter


def _exponents(satellite, omega, model, modes):
    """Right-half-plane exponents of M ẍ + G ẋ + K x = 0 by a plain first-order eig."""
    system = linearize(modal_matrices(satellite, modes, axial=True), omega, model, full=True)
    m, g, k = system.mass, system.gyroscopic, system.stiffness
    size = len(m)
    a = np.block([[np.zeros((size, size)), np.eye(size)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, g)]])
    s = np.linalg.eigvals(a)
    return s[s.real > 1e-9 * np.abs(s)]


def test_flutter_is_labelled_flutter_with_its_rate_and_frequency():
    result = frequencies(SOFT, 1.0, "tlam", modes=5, full=True)
    flutter = [k for k, kind in enumerate(result.instability) if kind == "flutter"]
    assert flutter, result.instability
    direct = _exponents(SOFT, 1.0, "tlam", 5)
    direct_flutter = direct[np.abs(direct.imag) > 1e-9 * np.abs(direct)]
    for k in flutter:
        rate, freq = result.growth_rate_1_s[k], result.flutter_frequency_hz[k]
        assert result.frequencies_hz[k] is None and not result.stable[k]
        match = np.min(np.abs(direct_flutter - (rate + 2j * math.pi * freq)))
        assert match < 1e-6 * abs(rate + 2j * math.pi * freq)
    # every right-half-plane oscillating exponent is reported
    reported = {round(result.growth_rate_1_s[k], 8) for k in flutter}
    assert reported == {round(float(s.real), 8) for s in direct_flutter}


def test_divergence_is_labelled_divergence():
    result = frequencies(PAPER_SATELLITE, 2.5, "tlam", modes=5)
    assert result.instability[0] == "divergence" and result.flutter_frequency_hz[0] is None
    assert result.growth_rate_1_s[0] == pytest.approx(math.sqrt(-result.eigenvalues_rad2_s2[0]))
    assert result.instability[1:] == (None,) * 4


@pytest.mark.parametrize("change", [{"area": 7e-300}, {"density": 1e300}])
def test_meaningless_conditioning_is_refused(change):
    with pytest.raises(ArithmeticError), np.errstate(all="ignore"):
        frequencies_payload(replace(PAPER_SATELLITE, **change), "foam", 1.0, 5, 5, full=True)


def test_an_eigenvalue_crossing_zero_is_reported_not_refused():
    # at the TLAM critical speed ω₁² is ~0: its error is small against the beam's scale
    # (measured bounds 2e-9 simplified, 4e-9 full: the rounding of K = K(0) − Ω²(…), whose
    # summands cancel there)
    omega = tlam_critical_speed(PAPER_SATELLITE)
    for full, bound in ((False, 1e-5), (True, MEANINGLESS_ERROR)):
        result = frequencies(PAPER_SATELLITE, omega, "tlam", modes=5, full=full)
        assert abs(result.eigenvalues_rad2_s2[0]) < 1e-9 and result.error_bound_rel[0] < bound


def test_well_conditioned_results_carry_small_error_bounds():
    result = frequencies(PAPER_SATELLITE, 1.0, "foam", modes=5, full=True)
    assert max(result.error_bound_rel) < 1e-8  # measured 3e-9


SCENE = """[beam]
length = 10.0
area = {area}
second_moment = 8.0265e-9
density = {density}
youngs_modulus = {modulus}
hub_radius = 1.0
[hub]
inertia = 500.0
"""


def _scene(tmp_path, area=7.3025e-5, density=2653.8, modulus=6.9268e10):
    path = tmp_path / "s.toml"
    path.write_text(SCENE.format(area=area, density=density, modulus=modulus))
    return str(path)


def test_cli_reports_flutter_in_text_and_json(tmp_path, capsys):
    # explicit n = 5 (the paper's): the selector cannot converge this flutter case, and the
    # classification is what is tested here
    argv = ["frequencies", "--method", "amm", "--model", "tlam", "--full", "--omega", "1",
            "--count", "4", "--modes", "5", "--scene", _scene(tmp_path, modulus=1.0)]
    assert main(argv) == 0
    assert "UNSTABLE (flutter at" in capsys.readouterr().out
    assert main(argv + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert "flutter" in out["instability"]
    k = out["instability"].index("flutter")
    assert out["flutter_frequency_hz"][k] > 0 and out["growth_rate_1_s"][k] > 0


@pytest.mark.parametrize(("values", "message"), [
    ({"density": 1e300}, "frequency scale"),
    ({"area": 7e-300}, "slenderness"),
    ({"modulus": 1e200}, "frequency scale"),
])
def test_cli_refuses_scenes_out_of_scale(tmp_path, capsys, values, message):
    argv = ["frequencies", "--method", "amm", "--full", "--model", "foam",
            "--scene", _scene(tmp_path, **values)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "s.toml" in err and err.count("\n") == 1


def test_simulate_warns_beyond_small_deflections(capsys):
    # the paper's TLAM torque slew: 12 m at the tip of a 10 m beam
    assert main(["simulate", "torque", "--model", "tlam", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["peak_tip_deflection_m"] > 3.0
    assert len(out["warnings"]) == 1 and "beyond 0.3 L" in out["warnings"][0]
    assert main(["simulate", "torque", "--model", "foam", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["warnings"] == []


# slenderness L/√(I/A) = 1e5, the top of the range scenes accept: the full model's axial
# stiffness makes ‖K‖ ~1e8 times the lowest bending eigenvalue at n = 120
SLENDER = replace(PAPER_SATELLITE, second_moment=7.3025e-13)


def test_many_modes_on_a_slender_beam_are_answered_and_agree_with_the_mesh():
    # the dense solver's norm bound, applied to the refined eigenvalues, once said 2.4e-2 at
    # n = 120 (6.7e-2 at 200) and the result was refused as meaningless; it agrees with the
    # FE route to 1e-13 (mode 1) and 2e-10 (mode 3, the mesh's own error)
    import fem_beam

    payload = frequencies_payload(SLENDER, "foam", 0.01, 3, 120, full=True)
    assert max(payload["error_bound_rel"]) < 1e-11 and payload["warnings"] == []
    beam = fem_beam.Beam(length=10.0, area=7.3025e-5, second_moment=7.3025e-13,
                         density=2653.8, youngs_modulus=6.9268e10, hub_radius=1.0)
    mesh = fem_beam.frequencies(beam, 0.01, "foam", 3, 400, full=True).eigenvalues_rad2_s2
    assert np.allclose(payload["eigenvalues_rad2_s2"], mesh, rtol=1e-9, atol=0)


@pytest.mark.parametrize("satellite, modes", [(PAPER_SATELLITE, 60), (SLENDER, 60)],
                         ids=["paper", "slender"])
def test_the_round_off_bound_covers_componentwise_perturbations(satellite, modes):
    # round-off is a componentwise perturbation of the matrices: perturbing every entry by up
    # to 4ε must move the lowest ω² by less than the bound (measured: 17–70× less)
    from amm.frequencies import _error_bounds, _gyroscopic_modes, _lowest_field_scale

    matrices = modal_matrices(satellite, modes, axial=True)
    system = linearize(matrices, 1.0, "foam", full=True)
    s, x = _gyroscopic_modes(system)
    omega2 = -(s**2).real[:5]
    bound = _error_bounds(system, s, x, _lowest_field_scale(matrices, True))[:5]
    rng = np.random.default_rng(7)

    def perturbed(a, skew=False):
        p = a * (1.0 + 4.0 * np.finfo(float).eps * rng.uniform(-1.0, 1.0, a.shape))
        return 0.5 * (p - p.T) if skew else 0.5 * (p + p.T)

    for _ in range(4):
        other = replace(system, mass=perturbed(system.mass),
                        stiffness=perturbed(system.stiffness),
                        gyroscopic=perturbed(system.gyroscopic, skew=True))
        s2, _ = _gyroscopic_modes(other)
        assert np.all(np.abs(-(s2**2).real[:5] / omega2 - 1.0) <= bound)
    assert np.all(bound < 1e-12)
