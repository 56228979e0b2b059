"""The FE full plant (compare.plant.fe_full_plant): the second route to the full free-hub plant.

Checked against the assumed-mode full plant (another discretization of the same physics),
against the Ω = 0 decoupling into the simplified FE plant and the analytic clamped–free rod,
against its own unreduced system (the reduction) and against tests/full_plant_reference.py
(the same expansion assembled apart: assembly, solvers and realization). Every check at
Ω > 0 fails when the gyroscopic terms (g, the hub–axial coupling, and R, the Coriolis
coupling of the fields) are dropped: the numbers in each comment say by how much.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

import amm
import fem_beam
from compare.cli.app import main
from compare.plant import linearize_amm, linearize_fe
from compare.plant.fe_full_route import fe_full_system
from compare.plant.gyroscopic_modes import gyroscopic_modes, unreduced_dc_gain
from compare.plant.plant import FE_ROUNDOFF_FACTOR

SAT = amm.PAPER_SATELLITE
BEAM = fem_beam.PAPER_BEAM
ALL = ("hub_angle", "hub_rate", "tip_deflection", "tip_axial", "root_moment")


def _frequencies(plant) -> np.ndarray:
    return np.sqrt(np.abs(np.array(plant.elastic_eigenvalues_rad2_s2)))


def _fe_full(omega, modes=5, elements=None, outputs=None, damping=0.0):
    return linearize_fe(BEAM, SAT.hub_inertia, omega, "foam", modes=modes, elements=elements,
                        full=True, outputs=outputs, damping=damping)


@pytest.mark.parametrize(("omega", "n"), [(1.0, 20), (5.0, 20)])
def test_poles_agree_with_the_amm_full_plant_within_both_estimates(omega, n):
    # measured gap / (sum of both estimates): 0.24–0.98 at 1 rad/s, 0.59–0.99 at 5 rad/s;
    # without g and R the FE poles move by 2.1e-6 (1 rad/s) and 5.5e-5 (5 rad/s) on mode 1,
    # 1100 and 35 times the allowed 1.9e-9 and 1.6e-6
    fe = _fe_full(omega)
    am = linearize_amm(SAT, omega, "foam", modes=n, full=True)
    a, b = _frequencies(fe), _frequencies(am)[:fe.modes]
    allowed = np.array(fe.eigenvalue_errors) + np.array(am.eigenvalue_errors[:fe.modes])
    assert np.all(np.abs(a - b) / b <= allowed)
    assert fe.full and fe.route == "fe" and fe.stable


def test_amm_full_plant_converges_to_the_fe_one_as_n_grows():
    # the assumed-mode plant at n = 5, 10, 20 against the FE one (NE = 104, error ≤ 2.4e-7):
    # mode 1's gap shrinks 2.6e-4 → 4.0e-5 → 1.6e-6 at 5 rad/s, to the FE estimate's level
    fe = _frequencies(_fe_full(5.0))
    gaps = [abs(_frequencies(linearize_amm(SAT, 5.0, "foam", modes=n, full=True))[0] - fe[0])
            / fe[0] for n in (5, 10, 20)]
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < 5e-6


def test_at_rest_the_full_plant_is_the_simplified_one_plus_the_clamped_free_rod():
    # Ω = 0: g = 0, no stretch, no Coriolis, so the bending poles are the simplified FE
    # plant's on the same mesh (same matrices: to the two solvers' round-off, 2 × 4ε·NE²)
    # and the axial ones the clamped–free rod's, ω_k = (2k − 1)π/2L √(EA/ρA) (the hub is
    # rigid and both beams stretch alike, so the root does not move; no tip mass here)
    elements, modes = 104, 15
    full = _fe_full(0.0, modes=modes, elements=elements)
    simplified = linearize_fe(BEAM, SAT.hub_inertia, 0.0, "foam", modes=modes,
                              elements=elements)
    bending = _frequencies(simplified)
    speed = math.sqrt(BEAM.youngs_modulus / BEAM.density)
    rod = np.array([(2 * k - 1) * math.pi / (2 * BEAM.length) * speed for k in (1, 2)])
    roundoff = 2 * FE_ROUNDOFF_FACTOR * np.finfo(float).eps * elements**2 + 1e-12
    matched_axial = 0
    for w, error in zip(_frequencies(full), full.eigenvalue_errors, strict=True):
        near_bending = np.min(np.abs(bending - w)) / w
        near_rod = np.min(np.abs(rod - w)) / w
        if near_rod < 1e-3:
            assert near_rod <= error  # the plant's own estimate bounds the mesh error
            matched_axial += 1
        else:
            assert near_bending <= roundoff
    assert matched_axial == 1  # 802.5 rad/s is the 13th mode, between bending modes 12 and 13


def _true_errors(plant, truth) -> np.ndarray:
    a, b = _frequencies(plant), _frequencies(truth)
    partners = np.array([b[int(np.argmin(np.abs(b - w)))] for w in a])
    return np.abs(a - partners) / partners


@pytest.mark.parametrize(("omega", "meshes"), [
    (1.0, (12, 40)),
    pytest.param(1.0, (24, 60), marks=pytest.mark.slow),
    pytest.param(5.0, (12, 24, 40, 60), marks=pytest.mark.slow),
    pytest.param(20.0, (12, 24, 40, 60, 104), marks=pytest.mark.slow),
    pytest.param(1.0, (80, 104, 160), marks=pytest.mark.slow),
])
def test_the_printed_pole_estimates_bound_the_true_error_and_are_not_pessimistic(omega,
                                                                                 meshes):
    # true error: against NE = 400, whose own estimate (≤ 1.4e-10, its round-off) is
    # allowed for. Measured estimate/true 1.00 on NE = 12 and 24 (checked against 2NE and 4NE)
    # and 0.92–1.07 on 40, 60 (against NE/2, NE/4; 0.92 where NE = 400's own error is 10 %
    # of the truth), 1.2–1.43 at 20 rad/s
    truth = _fe_full(omega, modes=8, elements=400)
    slack = np.array(truth.eigenvalue_errors[:5])
    # and the truth is the physics': the assumed-mode full plant agrees within both estimates
    # (without g and R the FE poles move by 2.1e-6 / 5.5e-5, far beyond)
    am = linearize_amm(SAT, omega, "foam", modes=20, full=True)
    gap = np.abs(_frequencies(truth)[:5] - _frequencies(am)[:5]) / _frequencies(am)[:5]
    assert np.all(gap <= slack + np.array(am.eigenvalue_errors[:5]))
    for elements in meshes:
        plant = _fe_full(omega, elements=elements)
        true = _true_errors(plant, truth)
        estimate = np.array(plant.eigenvalue_errors)
        assert np.all(estimate + slack >= true)
        assert np.all(estimate <= 10.0 * (true + slack))


def _reference_response(omega, elements, frequencies):
    from full_plant_reference import full_free_hub_response

    return full_free_hub_response(BEAM, SAT.hub_inertia, omega, "foam", elements, frequencies)


@pytest.mark.parametrize("omega", [1.0, 5.0])
def test_the_reduced_response_matches_the_unreduced_system_within_its_truncation(omega):
    # G(iω) below the first mode (2.3 and 3.8 rad/s), 10 modes kept, NE = 40: against the
    # unreduced system of tests/full_plant_reference.py (dense solves, no modes). The gap is
    # the dropped modes' share, ≤ the stated DC-gain error (measured 1.1e-7 of the tip
    # deflection at 1 rad/s); without g and R the tip response moves by 4.7e-6 (1 rad/s),
    # 1.2e-4 (5 rad/s), and the tip stretch, which only g drives, vanishes
    elements, frequencies = 40, np.array([0.3, 1.0])
    plant = _fe_full(omega, modes=10, elements=elements, outputs=ALL)
    got = plant.frequency_response(frequencies)
    reference = _reference_response(omega, elements, frequencies)
    dc = plant.dc_gain()
    for name in ("tip_deflection", "hub_angle"):
        gap = np.abs(got[plant.output_index(name)] - reference[name])
        assert np.all(gap <= 1.01 * plant.dc_gain_errors[name] * abs(dc[name]))
    # the tip stretch has no elastic static part; its response is the rigid spin-up's
    # stretch (a 1/s pole) and the kept modes': 1e-9 relative here, measured 1.6e-10
    axial = got[plant.output_index("tip_axial")]
    assert np.all(np.abs(axial - reference["tip_axial"]) <= 1e-8 * np.abs(reference["tip_axial"]))


@pytest.mark.parametrize(("omega", "meshes"), [
    (1.0, (12, 40)),
    pytest.param(1.0, (24, 60), marks=pytest.mark.slow),
    pytest.param(5.0, (12, 24, 40, 60), marks=pytest.mark.slow),
])
def test_the_printed_dc_gain_estimates_bound_the_true_error(omega, meshes):
    # truth: the hub-angle and tip gains as 40-mode modal sums on NE = 104 (allowed 1e-9:
    # their mesh gap 52 → 104 is 2e-11 / 5e-10, the modes beyond 30 add < 1e-10; the
    # unreduced solve drifts like ε·NE⁴ there and is not used), the root moment unreduced on
    # NE = 400 (allowed 1e-5: its h² mesh error ~3e-6 and round-off ~3e-6). Measured
    # (estimate + allowed) / true 1.00–7.1 on NE = 12–60 with 5 and 10 modes at 1 and 5
    # rad/s; with the orders clipped at 2, as for the poles, the root moment's read 0.95
    names = ("hub_angle", "tip_deflection", "root_moment")
    modal = _fe_full(omega, modes=40, elements=104, outputs=names).dc_gain()
    unreduced = unreduced_dc_gain(fe_full_system(fem_beam.assemble_full(BEAM, 400),
                                                 SAT.hub_inertia, omega, "foam", names))
    truth = np.array([modal["hub_angle"], modal["tip_deflection"], unreduced[2]])
    allowed = np.array([1e-9, 1e-9, 1e-5])
    for elements in meshes:
        for modes in (5, 10):
            plant = _fe_full(omega, modes=modes, elements=elements, outputs=names)
            gain = np.array([plant.dc_gain()[n] for n in names])
            estimate = np.array([plant.dc_gain_errors[n] for n in names])
            true = np.abs(gain - truth) / np.abs(truth)
            assert np.all(estimate + allowed >= true)
            assert np.all(estimate <= 10.0 * (true + allowed))


def test_dc_gain_truncation_shrinks_with_the_kept_modes_and_is_measured():
    # the tip deflection's DC share of the dropped modes: 4.1e-6 (5 modes), 1.1e-7 (10)
    system = fe_full_system(fem_beam.assemble_full(BEAM, 40), SAT.hub_inertia, 1.0, "foam",
                            ("tip_deflection",))
    exact = unreduced_dc_gain(system)[0]
    shares = []
    for modes in (5, 10):
        plant = _fe_full(1.0, modes=modes, elements=40, outputs=("tip_deflection",))
        shares.append(abs(plant.dc_gain()["tip_deflection"] - exact) / abs(exact))
        assert shares[-1] <= plant.dc_gain_errors["tip_deflection"]
    assert shares[1] < shares[0] / 10
    assert "dropped modes' share of the DC gain" in plant.accuracy


def _amm_static_limit(omega: float, n: int) -> float:
    """lim_{s→0} of the assumed-mode plant's torque → tip deflection, from G(iω) at ω = 1e-4
    rad/s (its O(ω²/ω₁²) = 2e-9 below every gap used here). Not ``Plant.dc_gain``: in the
    spinning full model that one holds the hub rate, leaving out the Coriolis force of the
    stretch rate a steady spin-up has (4.5e-6 of the gain at 1 rad/s, 1.1e-4 at 5)."""
    plant = linearize_amm(SAT, omega, "foam", modes=n, full=True, outputs=("tip_deflection",))
    return float(plant.frequency_response(np.array([1e-4]))[0, 0].real)


@pytest.mark.parametrize(("omega", "n", "n_check"), [
    (1.0, 10, 20),
    pytest.param(5.0, 20, 40, marks=pytest.mark.slow),
])
def test_the_dc_gain_is_the_static_limit_of_the_amm_full_plant(omega, n, n_check):
    # FE full plant on 20 modes, NE = 104 (stated error 4.4e-9 / 1.8e-8) against the
    # assumed-mode plant's static limit on n_check modes, allowed its gap to n: measured
    # 2.5e-8 of 6.9e-7 allowed at 1 rad/s, 1.3e-7 of 3.6e-6 at 5. Without g and R the FE gain
    # moves by 4.5e-6 / 1.1e-4
    plant = _fe_full(omega, modes=20, elements=104, outputs=("tip_deflection",))
    got = plant.dc_gain()["tip_deflection"]
    reference, coarser = _amm_static_limit(omega, n_check), _amm_static_limit(omega, n)
    allowed = plant.dc_gain_errors["tip_deflection"] + abs(reference - coarser) / abs(reference)
    assert abs(got - reference) / abs(reference) <= allowed


def test_the_independent_reference_poles_at_the_same_mesh():
    # same expansion, assembled apart, solved by one dense first-order eigvals: measured
    # ≤ 4e-9 relative (the dense solve's round-off on ‖M⁻¹K‖); without g and R: 2.1e-6
    from full_plant_reference import full_free_hub_poles

    elements = 40
    reference = full_free_hub_poles(BEAM, SAT.hub_inertia, 1.0, "foam", elements)[:6]
    got = _frequencies(_fe_full(1.0, modes=6, elements=elements))
    assert np.allclose(got, reference, rtol=1e-7, atol=0)


def test_damped_modes_and_the_rigid_pair():
    plant = _fe_full(1.0, damping=0.02, elements=40)
    poles = plant.poles
    rigid = np.sort(np.abs(poles))[:2]
    assert np.all(rigid < 1e-10)
    omega = _frequencies(plant)
    for w in omega:
        expected = complex(-0.02 * w, w * math.sqrt(1 - 0.02**2))
        assert np.min(np.abs(poles - expected)) < 1e-9 * w
    # the rigid mode: θ → 1/(J s²) with J = J* + gᵀK⁻¹g, the stretch of spinning up
    # included; the assumed-mode model's axial field gives the same from its own matrices
    # (measured 1.0e-12 relative at n = 10; without g it is J*, 1.6e-6 below)
    m = amm.modal_matrices(SAT, 10, axial=True)
    stiffness = m.K1 - m.M1
    stretch = np.linalg.solve(stiffness, m.V1)
    g = 2.0 * (m.V1 + m.M1 @ stretch)
    inertia = (m.rigid_inertia + 2 * m.V1 @ stretch + stretch @ m.M1 @ stretch
               + g @ np.linalg.solve(stiffness, g))
    assert plant.rigid_inertia_kg_m2 == pytest.approx(inertia, rel=1e-9)


def test_gyroscopic_modes_are_exact_eigenpairs():
    # right and left vectors: (λ²M + λG + K) z = 0 and (λ²M − λG + K) w = 0, normalized
    system = fe_full_system(fem_beam.assemble_full(BEAM, 24), SAT.hub_inertia, 5.0, "foam",
                            ("hub_angle",))
    found = gyroscopic_modes(system, 4)
    m, g, k = system.mass, system.gyroscopic, system.stiffness
    for lam, z, w in zip(found.exponents_1_s, found.right.T, found.left.T, strict=True):
        # normwise backward error (Tisseur): ‖P(λ)v‖ / ((|λ|²‖M‖ + |λ|‖G‖ + ‖K‖)‖v‖), 1-norms;
        # measured ≤ 4e-13 (round-off on the stiff rotation DOFs' ‖K‖ ~ 1e7)
        norms = [spla.norm(x, 1) for x in (m, g, k)]
        for v, sign in ((z, 1.0), (w, -1.0)):
            residual = lam**2 * (m @ v) + sign * lam * (g @ v) + k @ v
            scale = (abs(lam) ** 2 * norms[0] + abs(lam) * norms[1] + norms[2]) \
                * np.linalg.norm(v, 1)
            assert np.linalg.norm(residual, 1) < 1e-11 * scale
        assert abs(w @ (2 * lam * (m @ z) + g @ z) - 1) < 1e-10


def test_cli_writes_the_fe_full_plant(tmp_path, capsys):
    path = tmp_path / "p.json"
    assert main(["linearize", "--method", "fe", "--full", "--omega", "1", "--elements", "24",
                 "--outputs", ",".join(ALL), "--out", str(path)]) == 0
    out = capsys.readouterr().out
    assert "FE foam plant, plane in, full model" in out
    assert "est. rel. error" in out and "tip_axial 0 (no elastic static response)" in out
    doc = json.loads(path.read_text())
    assert doc["route"] == "fe" and doc["full"] is True
    assert doc["dc_gain_errors_rel"]["tip_deflection"] > 0
    assert doc["dc_gain_errors_rel"]["hub_rate"] is None


@pytest.mark.parametrize(("argv", "message"), [
    (["--method", "fe", "--outputs", "tip_axial"], "needs the full model"),
    (["--method", "fe", "--full", "--elements", "0"], "--elements must be"),
    (["--method", "fe", "--full", "--modes", "0"], "--modes must be"),
])
def test_fe_full_refusals(tmp_path, capsys, argv, message):
    path = tmp_path / "p.npz"
    assert main(["linearize", *argv, "--out", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_tip_bodies_stay_refused_on_the_fe_full_plant(tmp_path, capsys):
    from dataclasses import replace

    with pytest.raises(ValueError, match="uniform beams with a point tip mass only"):
        linearize_fe(replace(BEAM, tip_mass=1.0, tip_offset=0.1), SAT.hub_inertia, 1.0,
                     "foam", modes=3, elements=12, full=True)


@pytest.mark.slow
def test_the_out_of_plane_plant_agrees_with_the_amm_one():
    # out of plane only g couples the hub (to the axial field); FE against AMM n = 40 within
    # both estimates (measured gap / bound ≤ 0.99)
    from dataclasses import replace

    fe = linearize_fe(replace(BEAM, plane="out"), SAT.hub_inertia, 3.0, "foam", modes=5,
                      full=True)
    am = linearize_amm(replace(SAT, plane="out"), 3.0, "foam", modes=40, full=True)
    a, b = _frequencies(fe), _frequencies(am)[:5]
    allowed = np.array(fe.eigenvalue_errors) + np.array(am.eigenvalue_errors[:5])
    assert np.all(np.abs(a - b) / b <= allowed)


@pytest.mark.slow
@pytest.mark.parametrize("plane", ["in", "out"])
def test_with_a_point_tip_mass_the_amm_plant_converges_to_the_fe_one(plane):
    # the tip mass enters c, f, C and J on both routes. The FE plant is the more accurate
    # here (its estimates ≤ 1.5e-7); the assumed-mode plant's gap to it is its error, and its
    # own estimate reads 0.92–0.99 of that gap at n = 20 and 40 (measured), inside the
    # [0.8, 1.25] asserted; the gap falls ≥ 8× from n = 20 to 40 (axial modes converge slowly
    # towards a point load)
    from dataclasses import replace

    changes = {"tip_mass": 2.0, "plane": plane}
    fe = linearize_fe(replace(BEAM, **changes), SAT.hub_inertia, 3.0, "foam", modes=5,
                      full=True)
    truth, truth_error = _frequencies(fe), np.array(fe.eigenvalue_errors)
    gaps = []
    for n in (20, 40):
        am = linearize_amm(replace(SAT, **changes), 3.0, "foam", modes=n, full=True)
        b = _frequencies(am)[:5]
        gap = np.abs(b - truth) / truth
        resolved = gap > 10 * truth_error
        assert np.all(resolved[1:])
        ratio = np.array(am.eigenvalue_errors[:5])[resolved] / gap[resolved]
        assert np.all((ratio >= 0.8) & (ratio <= 1.25))
        gaps.append(gap)
    assert np.all(gaps[1][1:] <= gaps[0][1:] / 8)


def test_past_the_tlam_critical_speed_the_divergent_pair_is_realized_and_reported():
    # TLAM at 2.5 rad/s: mode 1 diverges (±σ real). Its real pair becomes p̈ − σ²p; the
    # plant says unstable with the growth rate, which the assumed-mode plant (n = 12)
    # shares within both estimates, and the response matches the unreduced reference
    # (measured 8e-8 of the tip response at 0.3 and 1 rad/s, 10 modes, NE = 40)
    from full_plant_reference import full_free_hub_response

    plant = linearize_fe(BEAM, SAT.hub_inertia, 2.5, "tlam", modes=10, elements=40,
                         full=True, outputs=("hub_angle", "tip_deflection", "tip_axial"))
    assert not plant.stable and "divergence (TLAM)" in plant.verdict
    am = linearize_amm(SAT, 2.5, "tlam", modes=12, full=True)
    sigma, sigma_amm = plant.growth_rate_1_s, am.growth_rate_1_s
    allowed = plant.eigenvalue_errors[0] + am.eigenvalue_errors[0]
    assert abs(sigma - sigma_amm) / sigma_amm <= allowed
    frequencies = np.array([0.3, 1.0])
    got = plant.frequency_response(frequencies)
    reference = full_free_hub_response(BEAM, SAT.hub_inertia, 2.5, "tlam", 40, frequencies)
    dc = plant.dc_gain()
    gap = np.abs(got[plant.output_index("tip_deflection")] - reference["tip_deflection"])
    assert np.all(gap <= 1.01 * plant.dc_gain_errors["tip_deflection"]
                  * abs(dc["tip_deflection"]))
