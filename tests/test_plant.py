"""The linear plant (compare.plant): poles, the nonlinear maneuver, FE against AMM, files."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import scipy.io
import scipy.signal as sig
import scipy.sparse.linalg as spla

import amm
import fem_beam
from amm.maneuvers import TorqueSlew
from amm.simulation import simulate
from compare.plant import linearize_amm, linearize_fe
from compare.plant.fe_route import beam_inertia, hub_coupling
from compare.plant.files import read_npz, write_plant

SAT = amm.PAPER_SATELLITE
BEAM = fem_beam.PAPER_BEAM


def _reference_eigenvalues(omega: float, model: str, modes: int, full: bool) -> np.ndarray:
    """The plant's elastic ω² on a rich basis, without its own (costlier) estimates."""
    from compare.plant.amm_route import amm_system
    from compare.plant.plant import DEFAULT_OUTPUTS
    from compare.plant.second_order import modal_state_space

    system = amm_system(amm.modal_matrices(SAT, modes, axial=full), omega, model, full,
                        DEFAULT_OUTPUTS)
    return modal_state_space(system, None, np.zeros((2 if full else 1) * modes)
                             ).eigenvalues_rad2_s2
ALL = ("hub_angle", "hub_rate", "tip_deflection", "root_moment")


def _positive_frequencies(plant):
    return np.sort(plant.poles.imag[plant.poles.imag > 0])


@pytest.mark.parametrize(("omega", "model", "full"), [
    (0.0, "natural", False), (1.5, "foam", False), (4.0, "foam", False),
    (1.0, "tlam", False), (0.0, "foam", True), (2.0, "foam", True)])
def test_poles_are_the_free_hub_frequencies(omega, model, full):
    plant = linearize_amm(SAT, omega, model, modes=5, full=full)
    free = amm.frequencies(SAT, omega, model, modes=5, hub="free", full=full)
    expected = np.array(free.circular_frequencies_rad_s, dtype=float)
    got = _positive_frequencies(plant)
    assert got.shape == expected.shape
    # eigvals of a matrix whose entries reach ω_max² lose ε ω_max²/ω_1 relative: 1e-10
    # holds for the simplified model (‖A‖ ~ 1e4) and the full one (axial ω ~ 7e3 rad/s,
    # entries ~ 5e7, ω_1 ~ 2: ~1e-8 would be the worst case; measured below 1e-12 since the
    # modal form is block-diagonal up to the Coriolis coupling)
    assert np.allclose(got, expected, rtol=1e-10, atol=0)
    assert np.all(np.abs(plant.poles.real) <= 1e-10 * np.abs(plant.poles).max())
    rigid = np.sort(np.abs(plant.poles))[:2]
    assert np.all(rigid <= 1e-10 * expected[0])
    assert plant.stable


def test_past_tlam_divergence_the_plant_says_unstable():
    critical = amm.tlam_critical_speed(SAT)
    plant = linearize_amm(SAT, 1.2 * critical, "tlam", modes=5)
    free = amm.frequencies(SAT, 1.2 * critical, "tlam", modes=5, hub="free")
    assert not plant.stable and "divergence (TLAM)" in plant.verdict
    assert plant.growth_rate_1_s == pytest.approx(free.growth_rate_1_s[0], rel=1e-10)
    assert np.all(np.isfinite(plant.A))


def test_damping_moves_the_poles_to_minus_zeta_omega():
    zeta = np.array([0.01, 0.02, 0.05, 0.1, 0.2])
    plant = linearize_amm(SAT, 1.0, "foam", modes=5, damping=zeta)
    w = np.sqrt(plant.elastic_eigenvalues_rad2_s2)
    upper = plant.poles[plant.poles.imag > 0]
    upper = upper[np.argsort(upper.imag)]
    assert np.allclose(upper.real, -zeta * w, rtol=1e-10)
    assert np.allclose(upper.imag, w * np.sqrt(1 - zeta**2), rtol=1e-10)


def test_state_space_matches_the_complex_step_linearization_of_the_equations():
    """Independent route: differentiate amm.equations' nonlinear right-hand side."""
    omega, n = 2.0, 3
    eom = amm.equations_of_motion(SAT, modes=n, model="foam", full=True)
    m = eom.matrices
    q1_star = np.linalg.solve(m.K1 - omega**2 * m.M1, omega**2 * m.V1)
    state0 = np.zeros(2 * eom.dof)
    state0[1:1 + n] = q1_star
    state0[eom.dof] = omega
    h = 1e-30
    jac = np.array([(eom.state_derivative(state0 + 1j * h * e)).imag / h
                    for e in np.eye(2 * eom.dof)]).T
    plant = linearize_amm(SAT, omega, "foam", modes=n, full=True)
    exact = np.linalg.eigvals(jac)
    assert np.allclose(np.sort(exact.imag[exact.imag > 0]), _positive_frequencies(plant),
                       rtol=1e-10, atol=0)


def _lsim_against_simulate(tau):
    samples = 12001  # lsim's first-order hold errs as dt²: 7e-8 relative here
    plant = linearize_amm(SAT, 0.0, "foam", modes=5)
    maneuver = TorqueSlew(tau, 15.0)
    t = np.linspace(0.0, 30.0, samples)
    run = simulate(SAT, maneuver, "foam", t_end_s=30.0, modes=5, rtol=1e-12, atol=1e-15,
                   samples=samples)
    _, y, _ = sig.lsim((plant.A, plant.B, plant.C, plant.D), maneuver.torque(t), t)
    tip = np.max(np.abs(run.tip_deflection_m - y[:, 2])) / np.max(np.abs(y[:, 2]))
    angle = np.max(np.abs(run.theta_rad - y[:, 0])) / np.max(np.abs(y[:, 0]))
    return tip, angle


def test_small_torque_maneuver_agrees_with_lsim_and_departs_as_tau_squared():
    tip_1, angle_1 = _lsim_against_simulate(1.0)
    tip_4, _ = _lsim_against_simulate(4.0)
    assert tip_1 < 1e-3 and angle_1 < 1e-3  # measured 7.1e-6 and 1.1e-7
    # the equations are odd in (τ, θ, q2): the nonlinear part is O(τ0³), relative O(τ0²);
    # the next term (τ0⁴ relative) and lsim's 7e-8 floor each move the ratio by ~1%, i.e.
    # the exponent by < 0.01; ±0.1 is a 15% change of the ratio over a factor 4
    exponent = math.log(tip_4 / tip_1) / math.log(4.0)
    assert 1.9 < exponent < 2.1


def test_fe_and_amm_plants_agree_in_poles_and_dc_gain():
    fe = linearize_fe(BEAM, SAT.hub_inertia, 1.0, "foam", modes=5, outputs=ALL)
    am = linearize_amm(SAT, 1.0, "foam", modes=12, outputs=ALL)
    wf, wa = _positive_frequencies(fe), _positive_frequencies(am)[:5]
    # FE mesh converged to 1e-6 (fem_beam), AMM n = 12 converged further: measured 2.3e-7
    assert np.allclose(wf, wa, rtol=1e-6, atol=0)
    # DC gain with the rigid mode removed; each plant sums its own modes, so compare equal
    # numbers of modes (truncation residual measured 3.7e-6 at five, 1e-9 at twenty)
    for modes, tolerance in ((5, 1e-5), (20, 1e-7)):
        fe_n = linearize_fe(BEAM, SAT.hub_inertia, 1.0, "foam", modes=modes, elements=80,
                            outputs=ALL).dc_gain()
        am_n = linearize_amm(SAT, 1.0, "foam", modes=modes, outputs=ALL).dc_gain()
        for name in ("tip_deflection", "hub_angle"):
            assert fe_n[name] == pytest.approx(am_n[name], rel=tolerance)


def test_dc_gain_is_the_quasi_static_deflection_under_uniform_acceleration():
    """Independent: the beam in a frame spun up at α = τ/J, K_b v = −c α (static solve)."""
    ops = fem_beam.assemble(BEAM, 80)
    inertia = SAT.hub_inertia + beam_inertia(BEAM)
    static = ops.expand(-spla.spsolve(ops.bending.tocsc(), hub_coupling(ops)) / inertia)
    fe = linearize_fe(BEAM, SAT.hub_inertia, 0.0, "foam", modes=20, elements=80)
    am = linearize_amm(SAT, 0.0, "foam", modes=30)
    assert fe.dc_gain()["tip_deflection"] == pytest.approx(static[-2], rel=1e-7)
    assert am.dc_gain()["tip_deflection"] == pytest.approx(static[-2], rel=1e-7)
    assert am.rigid_inertia_kg_m2 == pytest.approx(inertia, rel=1e-14)
    assert fe.rigid_inertia_kg_m2 == pytest.approx(inertia, rel=1e-14)


def test_scipy_and_python_control_accept_the_plant(tmp_path):
    control = pytest.importorskip("control")
    plant = linearize_amm(SAT, 0.5, "foam", modes=4, damping=0.01)
    system = sig.StateSpace(plant.A, plant.B, plant.C, plant.D)
    model = control.ss(plant.A, plant.B, plant.C, plant.D, inputs=list(plant.input_names),
                       outputs=list(plant.output_names))
    w = np.array([0.3, 5.0])
    expected = plant.frequency_response(w)
    _, y, _ = sig.lsim(system, np.ones(50), np.linspace(0.0, 1.0, 50))
    assert np.all(np.isfinite(y))
    response = model(1j * w)  # (outputs, inputs, frequencies)
    assert np.allclose(response[:, 0, :], expected, rtol=1e-10)
    assert system.A.shape == plant.A.shape


@pytest.mark.parametrize("suffix", [".npz", ".mat", ".json"])
def test_files_round_trip(tmp_path, suffix):
    plant = linearize_fe(BEAM, SAT.hub_inertia, 0.5, "foam", modes=3, elements=24,
                         outputs=ALL, damping=0.02)
    path = write_plant(plant, tmp_path / f"plant{suffix}")
    if suffix == ".npz":
        data = read_npz(path)
        names = data["output_names"]
    elif suffix == ".mat":
        data = scipy.io.loadmat(path)
        names = tuple(str(c[0][0]) for c in data["output_names"])
    else:
        data = json.loads(path.read_text())
        names = tuple(data["output_names"])
    for key in "ABCD":
        assert np.array_equal(np.asarray(data[key], float), getattr(plant, key))
    assert names == ALL
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"outputs": ("tip_twist",)}, "unknown output 'tip_twist'"),
    ({"damping": -0.1}, r"damping ratio must be in \[0, 1\)"),
    ({"damping": 1.0}, r"damping ratio must be in \[0, 1\)"),
    ({"damping": [0.1, 0.2]}, "one value or 5 values"),
    ({"outputs": ("tip_axial",)}, "needs the full model"),
])
def test_bad_plant_requests(kwargs, message):
    with pytest.raises(ValueError, match=message):
        linearize_amm(SAT, 0.0, "foam", modes=5, **kwargs)


def test_bode_data_is_the_frequency_response_and_starts_at_the_dc_gain():
    from compare.report.plant_section import bode_data, bode_figure

    plant = linearize_amm(SAT, 1.0, "foam", modes=5, damping=0.01)
    data = bode_data(plant)
    tip = data.magnitude[0]
    # a decade below the first mode the tip follows its finite DC gain and the hub angle
    # 1/(J ω²), each to ~(ω/ω1)² = 1% (the next term of the low-frequency expansion)
    assert tip[0] == pytest.approx(abs(plant.dc_gain()["tip_deflection"]), rel=2e-2)
    w0 = data.omega_rad_s[0]
    assert data.magnitude[1][0] == pytest.approx(1 / (plant.rigid_inertia_kg_m2 * w0**2),
                                                 rel=2e-2)
    figure, drawn = bode_figure([("AMM", plant)])
    assert len(figure.axes) == 4 and np.array_equal(drawn["AMM"].magnitude, data.magnitude)


def test_tip_mass_enters_the_fe_hub_row():
    """The FE hub coupling c carries m_t (r0 + L) N(L); the AMM carries it in V2."""
    from dataclasses import replace

    sat, beam = replace(SAT, tip_mass=2.0), replace(BEAM, tip_mass=2.0)
    fe = linearize_fe(beam, sat.hub_inertia, 1.0, "foam", modes=5)
    gaps = []
    for n in (5, 12, 20):
        am = linearize_amm(sat, 1.0, "foam", modes=n)
        gaps.append(np.abs(_positive_frequencies(fe) / _positive_frequencies(am)[:5] - 1))
    # the clamped-free assumed modes ignore the tip mass, so the AMM converges slowly to the
    # FE values (mode 5: 2.0e-2, 1.3e-3, 2.8e-4 measured); without the tip term in c the
    # first mode alone would be off by percent
    assert np.all(gaps[1] < gaps[0]) and np.all(gaps[2] < gaps[1])
    assert gaps[2][0] < 1e-6 and gaps[2].max() < 5e-4


@pytest.mark.parametrize("full", [False, True], ids=["simplified", "full"])
@pytest.mark.parametrize("model, omega", [("foam", 1.0), ("foam", 5.0), ("tlam", 3.0)])
@pytest.mark.parametrize("modes", [3, 5])
def test_each_amm_pole_carries_an_estimate_that_brackets_its_error(full, model, omega, modes):
    # truth: the same plant on 40 modes per field (measured estimate/true 0.98–1.13 with the
    # tail summed; 0.90–1.00 from the first gap alone). The full model's axial modes are
    # matched by frequency: by rank, n = 10 puts bending modes 6–10 where n = 5 has its axial
    # ones, and the estimate once read 14 for an exact rod mode.
    from compare.plant.plant import relative_errors

    plant = linearize_amm(SAT, omega, model, modes=modes, full=full)
    reference = _reference_eigenvalues(omega, model, 40, full)
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2, reference,
                                    nearest=full))
    estimate = np.array(plant.eigenvalue_errors)
    assert estimate.size == plant.modes
    resolved = true > 1e-10  # the exact rod modes: both at round-off
    assert np.all(estimate[resolved] <= 2 * true[resolved])
    assert np.all(estimate[resolved] >= true[resolved] / 2)
    assert np.all(estimate[~resolved] <= 1e-10)
    assert f"{max(estimate):.1e}" in plant.accuracy


@pytest.mark.parametrize("full", [False, True], ids=["simplified", "full"])
@pytest.mark.parametrize("omega, modes", [(40.0, 2), (40.0, 3), (20.0, 2)])
def test_a_coarse_plant_at_high_spin_is_not_underestimated(full, omega, modes):
    # the modes converge slowly here: the gap to 2n alone read 0.53–0.64 of the true error at
    # n = 2 and 40 rad/s (successive gaps shrink by 0.37–0.53 only). Summing the tail from
    # n, 2n and 4n measured 0.98–1.13 against n = 80 on 1–40 rad/s, n = 2–10.
    from compare.plant.plant import relative_errors

    plant = linearize_amm(SAT, omega, "foam", modes=modes, full=full)
    reference = _reference_eigenvalues(omega, "foam", 80, full)
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2, reference,
                                    nearest=full))
    estimate = np.array(plant.eigenvalue_errors)
    resolved = true > 1e-10
    ratio = estimate[resolved] / true[resolved]
    assert np.all(ratio >= 0.9) and np.all(ratio <= 1.3)
    assert "checked against n = " + f"{2 * modes} and {4 * modes}" in plant.accuracy


def test_gaps_that_do_not_shrink_are_summed_with_the_cap_and_said():
    from compare.plant.plant import TAIL_RATIO_CAP, tail_errors

    # ω² = 100, 400: the first mode's gaps 1e-2 then 5e-3 (ratio 1/2, estimate 2e-2); the
    # second's 1e-3 then 2e-3 (growing: summed with the cap, 1e-2, and flagged)
    values = np.array([100.0, 400.0])
    richer = values / np.array([1.01, 1.001]) ** 2
    richest = richer / np.array([1.005, 1.002]) ** 2
    errors, shrinking = tail_errors(values, richer, richest)
    assert errors[0] == pytest.approx(2 * (1.01 - 1) / 1.0, rel=1e-2)
    assert errors[1] == pytest.approx(1e-3 / (1 - TAIL_RATIO_CAP), rel=1e-2)
    assert not shrinking
    assert tail_errors(values, richer, richer)[1]


@pytest.mark.parametrize("elements", [1, 2, 5, 16])
def test_each_fe_pole_carries_a_richardson_estimate(elements):
    # truth: NE = 200; NE = 1 cannot be halved and is checked against 2 elements
    from compare.plant.plant import relative_errors

    modes = min(5, 2 * elements)
    plant = linearize_fe(BEAM, SAT.hub_inertia, 1.0, "foam", modes=modes, elements=elements)
    reference = linearize_fe(BEAM, SAT.hub_inertia, 1.0, "foam", modes=5, elements=200)
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2,
                                    reference.elastic_eigenvalues_rad2_s2))
    estimate = np.array(plant.eigenvalue_errors)
    assert np.all(estimate <= 2 * true) and np.all(estimate >= true / 2)


@pytest.mark.parametrize("elements", [7, 12, 16])
def test_fe_poles_at_high_spin_are_estimated_from_the_observed_order(elements):
    # at 20 rad/s the h⁴ Richardson estimate read 0.18-0.56 of the true error on 6-16
    # elements (the root layer of the tensioned beam is not resolved there); checked against
    # 2 NE and 4 NE with the order they show, measured 0.6-1.43 on 1-80 elements, 1-20 rad/s
    from compare.plant.plant import relative_errors

    plant = linearize_fe(BEAM, SAT.hub_inertia, 20.0, "foam", modes=5, elements=elements)
    reference = linearize_fe(BEAM, SAT.hub_inertia, 20.0, "foam", modes=5, elements=400)
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2,
                                    reference.elastic_eigenvalues_rad2_s2))
    ratio = np.array(plant.eigenvalue_errors) / true
    assert np.all(ratio >= 0.75) and np.all(ratio <= 2.0)


def test_plant_files_hold_the_pole_estimates(tmp_path):
    plant = linearize_amm(SAT, 1.0, "foam", modes=4)
    path = write_plant(plant, tmp_path / "p.json")
    data = json.loads(path.read_text())
    assert data["eigenvalue_errors_rel"] == list(plant.eigenvalue_errors)
    meta = json.loads(str(read_npz(write_plant(plant, tmp_path / "p.npz"))["metadata"]))
    assert meta["eigenvalue_errors_rel"] == list(plant.eigenvalue_errors)


@pytest.mark.parametrize("suffix", [".json", ".npz", ".mat"])
def test_a_pole_whose_stability_the_richer_model_contradicts_is_unresolved(tmp_path, suffix):
    # one element puts the TLAM critical speed at 1.8922 rad/s, two at 1.8842: at 1.888 the
    # plant is stable and its check divergent. The JSON writer once raised on the inf.
    plant = linearize_fe(BEAM, SAT.hub_inertia, 1.888, "tlam", modes=1, elements=1)
    assert plant.stable and plant.eigenvalue_errors == (math.inf,)
    assert "mode 1 is stable on one model and divergent on the other" in plant.accuracy
    path = write_plant(plant, tmp_path / f"p{suffix}")
    if suffix == ".json":
        assert json.loads(path.read_text())["eigenvalue_errors_rel"] == [None]
    elif suffix == ".npz":
        assert json.loads(str(read_npz(path)["metadata"]))["eigenvalue_errors_rel"] == [None]
    else:
        assert np.isinf(scipy.io.loadmat(path)["eigenvalue_errors_rel"]).all()


@pytest.mark.parametrize("elements", [104, 400])
def test_fe_poles_agree_with_the_amm_plant_within_both_estimates(elements):
    # the Rayleigh quotients once took the energy from the assembled stiffness, whose entries
    # EI/h³ cancel: at NE = 400 the lowest pole was 1.5e-6 off against a Richardson estimate
    # of 5e-12. Factored energies and the ε·NE² round-off term (measured 7.8e-11 there).
    fe = linearize_fe(BEAM, SAT.hub_inertia, 1.0, "foam", modes=5, elements=elements)
    am = linearize_amm(SAT, 1.0, "foam", modes=60)
    gap = np.abs(np.sqrt(np.array(fe.elastic_eigenvalues_rad2_s2))
                 / np.sqrt(np.array(am.elastic_eigenvalues_rad2_s2[:5])) - 1.0)
    # Richardson is an estimate, asymptotically exact: at NE = 104 the true error of modes 3
    # and 5 exceeds it by 0.04 % and 0.3 %
    bound = np.array(fe.eigenvalue_errors) + np.array(am.eigenvalue_errors[:5])
    assert np.all(gap <= 1.1 * bound)


def test_fe_poles_do_not_depend_on_the_blas_thread_count():
    # they moved by 7e-9 (mode 1, NE = 104) between one and two OpenBLAS threads
    from threadpoolctl import threadpool_limits

    poles = []
    for threads in (1, 2):
        with threadpool_limits(threads, user_api="blas"):
            plant = linearize_fe(BEAM, SAT.hub_inertia, 1.0, "foam", modes=5, elements=104)
        poles.append(np.array(plant.elastic_eigenvalues_rad2_s2))
    assert np.allclose(poles[0], poles[1], rtol=1e-12, atol=0)


@pytest.mark.parametrize(("omega", "model"), [(1.0, "foam"), (3.0, "foam"), (1.5, "tlam")])
def test_a_simplified_plant_says_what_the_axial_field_would_change(omega, model):
    # the effect, checked against the free-hub frequencies of amm.frequencies (another path
    # to the same two eigenproblems), full against simplified, mode by mode: the lowest
    # five full modes are the bending ones here (the first axial one is at ~800 rad/s)
    plant = linearize_amm(SAT, omega, model, modes=5)
    simplified = amm.frequencies(SAT, omega, model, modes=5, hub="free")
    full = amm.frequencies(SAT, omega, model, modes=5, hub="free", full=True)
    a = np.sqrt(np.abs(simplified.eigenvalues_rad2_s2))
    b = np.sqrt(np.abs(full.eigenvalues_rad2_s2[:5]))
    expected = float(np.max(np.abs(a - b) / b))
    assert plant.axial_field_effect == pytest.approx(expected, rel=1e-4)
    assert expected > 1e-8  # a real effect, not round-off, so the comparison means something
    assert f"axial field left out: with it (--full) these modes move by up to " \
           f"{expected:.1e}" in plant.accuracy
    assert linearize_amm(SAT, omega, model, modes=5, full=True).axial_field_effect is None


@pytest.mark.parametrize(("omega", "modes"), [(1.0, 10), (5.0, 20)])
def test_the_full_plant_poles_agree_with_an_independent_fe_free_hub_model(omega, modes):
    # the second route for the full plant: the FE beam with its axial field and the hub freed
    # (tests/full_plant_reference.py, assembled apart from compare.plant). Allowed: twice the
    # plant's own estimate plus the FE gap from NE = 40 to 80 (an over-estimate of the finer
    # mesh's error, which converges like h⁴). The simplified plant misses by 1.8e-6 at 1 rad/s
    # and 4.7e-5 at 5 rad/s, above these bounds (2e-7, 3.4e-6): a full plant without its
    # hub–axial coupling or its stretch would fail here.
    from full_plant_reference import full_free_hub_poles

    coarse, fine = (full_free_hub_poles(BEAM, SAT.hub_inertia, omega, "foam", ne)[:3]
                    for ne in (40, 80))
    plant = linearize_amm(SAT, omega, "foam", modes=modes, full=True)
    got = _positive_frequencies(plant)[:3]
    allowed = 2.0 * max(plant.eigenvalue_errors[:3]) + np.abs(fine - coarse) / fine
    assert np.all(np.abs(got - fine) / fine <= allowed)
    simplified = _positive_frequencies(linearize_amm(SAT, omega, "foam", modes=modes))[:3]
    assert np.abs(simplified[0] - fine[0]) / fine[0] > allowed[0]
