"""The plants' static part: the elastic DC gain from the rigid mode's Jordan pair, its
estimated error, and the effective inertia (compare.plant.static_gain)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from compare.plant import linearize_amm, linearize_fe
from compare.plant.static_gain import rigid_pair
from compare.scenes.beam_scene import PAPER_SCENE, amm_satellite, fe_beam

SAT = amm_satellite(PAPER_SCENE, "in", hub="free")
OUTPUTS = ("hub_angle", "hub_rate", "tip_deflection")


@functools.cache
def _fe_full(omega: float):
    # the reference: the FE full plant on 200 elements (its DC gains within ~1e-6, stated)
    return linearize_fe(fe_beam(PAPER_SCENE, "in"), PAPER_SCENE.hub_inertia, omega, "foam",
                        modes=10, full=True, elements=200, outputs=OUTPUTS)


@pytest.mark.parametrize("omega", [1.0, 5.0])
def test_the_full_plants_tip_gain_is_the_limit_of_its_own_transfer_function(omega):
    # G_tip(s) has no pole at 0 (the rigid mode does not bend the beam): G(iω) → G₀ with a
    # real part O(ω²/ω₁²) ~ 2e-9 off at ω = 1e-4. Holding the (K, M) rigid states at zero
    # instead was 1.1e-4 off at 5 rad/s.
    plant = linearize_amm(SAT, omega, "foam", modes=5, full=True, outputs=OUTPUTS)
    k = plant.output_names.index("tip_deflection")
    limit = plant.frequency_response(np.array([1e-4]))[k, 0].real
    assert plant.dc_gain()["tip_deflection"] == pytest.approx(limit, rel=1e-7)


def test_jordan_pair_is_one():
    plant = linearize_amm(SAT, 5.0, "foam", modes=4, full=True, outputs=OUTPUTS)
    pair = rigid_pair(np.asarray(plant.A))
    a = np.asarray(plant.A)
    scale = np.linalg.norm(a)
    assert np.linalg.norm(a @ pair.x1) == 0.0
    assert np.linalg.norm(a @ pair.x2 - pair.x1) <= 1e-12 * scale
    assert np.linalg.norm(pair.l2 @ a) <= 1e-12 * scale * np.linalg.norm(pair.l2)
    assert np.linalg.norm(pair.l1 @ a - pair.l2) <= 1e-12 * scale * np.linalg.norm(pair.l1)
    products = np.array([[pair.l1 @ pair.x1, pair.l1 @ pair.x2],
                         [pair.l2 @ pair.x1, pair.l2 @ pair.x2]])
    np.testing.assert_allclose(products, np.eye(2), atol=1e-12)


@pytest.mark.parametrize("omega", [1.0, 5.0])
def test_amm_and_fe_full_plants_agree_on_the_effective_inertia(omega):
    # J_eff = J* + gᵀK⁻¹g on both routes: 1e-12 apart at n = 20 (the stretch converges
    # fast); the (K, M) rigid mode's J* was 5.9e-5 short at 5 rad/s
    amm_plant = linearize_amm(SAT, omega, "foam", modes=20, full=True, outputs=OUTPUTS)
    assert amm_plant.rigid_inertia_kg_m2 == pytest.approx(_fe_full(omega).rigid_inertia_kg_m2,
                                                          rel=1e-10)


@pytest.mark.parametrize("omega, modes", [(1.0, 5), (5.0, 5), (5.0, 10)])
def test_amm_dc_gain_estimates_cover_their_error_and_are_not_loose(omega, modes):
    plant = linearize_amm(SAT, omega, "foam", modes=modes, full=True, outputs=OUTPUTS)
    reference = _fe_full(omega)
    assert plant.dc_gain_errors["hub_rate"] is None  # no elastic static response
    for name in ("hub_angle", "tip_deflection"):
        truth = reference.dc_gain()[name]
        true_error = abs(plant.dc_gain()[name] / truth - 1.0)
        # the reference's own error (stated, ~1e-6) is far below these true errors (>= 1e-5)
        assert true_error > 10 * reference.dc_gain_errors[name]
        ratio = plant.dc_gain_errors[name] / true_error
        assert 1.0 <= ratio <= 10.0, (name, ratio)


def test_both_full_routes_agree_on_the_dc_gain_within_their_estimates():
    plant = linearize_amm(SAT, 5.0, "foam", modes=40, full=True, outputs=OUTPUTS)
    reference = _fe_full(5.0)
    for name in ("hub_angle", "tip_deflection"):
        gap = abs(plant.dc_gain()[name] / reference.dc_gain()[name] - 1.0)
        assert gap <= plant.dc_gain_errors[name] + reference.dc_gain_errors[name]


def test_simplified_plant_gains_carry_estimates_too():
    plant = linearize_amm(SAT, 1.0, "foam", modes=5, outputs=OUTPUTS)
    fine = linearize_amm(SAT, 1.0, "foam", modes=40, outputs=OUTPUTS)
    for name in ("hub_angle", "tip_deflection"):
        true_error = abs(plant.dc_gain()[name] / fine.dc_gain()[name] - 1.0)
        assert plant.dc_gain_errors[name] >= true_error
    assert "DC gains: worst estimated relative error" in plant.accuracy


@functools.cache
def _amm_reference(omega: float):
    # assumed modes on n = 60: hub-angle and tip gains within 2e-8 (their own estimates)
    return linearize_amm(SAT, omega, "foam", modes=60, outputs=OUTPUTS)


@pytest.mark.parametrize("omega, elements, modes", [(1.0, 12, 5), (1.0, 104, 5),
                                                    (5.0, 24, 5), (5.0, 104, 5)])
def test_fe_simplified_dc_gain_estimates_cover_mesh_and_truncation(omega, elements, modes):
    # measured: estimate/true 1.0–2.3 (the dropped modes' share is measured, so a
    # truncation-dominated estimate sits at 1.0 plus the mesh part)
    plant = linearize_fe(fe_beam(PAPER_SCENE, "in"), PAPER_SCENE.hub_inertia, omega, "foam",
                         modes=modes, elements=elements, outputs=OUTPUTS)
    reference = _amm_reference(omega)
    assert plant.dc_gain_errors["hub_rate"] is None
    for name in ("hub_angle", "tip_deflection"):
        true_error = abs(plant.dc_gain()[name] / reference.dc_gain()[name] - 1.0)
        known = reference.dc_gain_errors[name]  # the truth is known to this
        assert true_error > 10 * known
        assert true_error - known <= plant.dc_gain_errors[name] <= 10.0 * true_error
