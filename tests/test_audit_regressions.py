"""Regressions found by the accuracy audit (experiments/audit.py): answers whose printed
accuracy was wrong. Each test failed before its fix; the truth is independent of the
answer's own estimate (named in each test)."""

from __future__ import annotations

import numpy as np

import amm
from compare.plant.plant import linearize_amm, relative_errors

SAT = amm.PAPER_SATELLITE


def _positive_frequencies(plant) -> np.ndarray:
    upper = plant.poles.imag[plant.poles.imag > 0]
    return np.sort(upper)


def test_spinning_full_plant_reports_the_frequencies_of_its_poles():
    # The full model spinning is gyroscopic (hub and Coriolis coupling of the axial field):
    # the plant printed the ω² of (K, M) instead, 2.2e-4 from its own first pole and 3.1e-4
    # from the first axial one at 10 rad/s with n = 4, the axial ones "estimated" at 1e-12.
    plant = linearize_amm(SAT, 10.0, "foam", modes=4, full=True)
    printed = np.sqrt(np.abs(plant.elastic_eigenvalues_rad2_s2))
    assert np.allclose(printed, _positive_frequencies(plant), rtol=1e-9, atol=0)
    # truth: the free-hub gyroscopic spectrum on 40 modes per field (amm.frequencies), each
    # mode against the nearest (the axial and bending modes interleave)
    reference = amm.frequencies(SAT, 10.0, "foam", 40, hub="free", full=True)
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2,
                                    reference.eigenvalues_rad2_s2, nearest=True))
    estimate = np.array(plant.eigenvalue_errors)
    resolved = true > 1e-10
    assert resolved.all()  # the rod modes are not exact once the Coriolis coupling acts
    assert np.all(estimate >= 0.5 * true) and np.all(estimate <= 2.0 * true)


def _crossing_root(beam, model: str, order: int, mode: int, guess: float, elements: int):
    import scipy.optimize as so

    import fem_beam

    def gap(w):
        values = fem_beam.frequencies(beam, w, model, 3, elements=elements)
        return values.eigenvalues_rad2_s2[mode - 1] - (order * w) ** 2

    return so.brentq(gap, 0.8 * guess, 1.25 * guess, xtol=1e-14)


def test_campbell_crossings_on_a_coarse_grid_are_within_their_printed_error():
    # Interpolated in Ω² through three grid speeds, the crossings of a five-point sweep of
    # the paper's beam (0–20 rad/s) were 2.3–2.7× further off than the "interpolation error
    # <=" printed, and 15× with a tip mass of twice the beam's (γ 0–50, six points).
    # Truth: the same mesh's eigenvalues, root-found (brentq) on ω² − k²Ω².
    import fem_beam
    from compare.studies.campbell import fe_campbell

    ne = 40
    data = fe_campbell(fem_beam.PAPER_BEAM, "foam", np.linspace(0.0, 20.0, 5), count=3,
                       per_rev=(1, 2), elements=ne)
    assert [(c.order, c.mode) for c in data.crossings] == [(1, 1), (2, 1)]
    for c in data.crossings:
        exact = _crossing_root(fem_beam.PAPER_BEAM, "foam", c.order, c.mode, c.omega_rad_s, ne)
        assert abs(c.omega_rad_s - exact) <= c.error_estimate_rad_s
    # the model's own error moves the crossing by ε × speed_per_relative_error: the mesh's
    # relative error of ω1 there (against NE = 640) predicts the crossing's shift to 10 %
    first = data.crossings[0]
    fine = _crossing_root(fem_beam.PAPER_BEAM, "foam", 1, 1, first.omega_rad_s, 640)
    coarse_w2, fine_w2 = (fem_beam.frequencies(fem_beam.PAPER_BEAM, fine, "foam", 1, m)
                          .eigenvalues_rad2_s2[0] for m in (ne, 640))
    epsilon = np.sqrt(coarse_w2 / fine_w2) - 1.0
    shift = first.omega_rad_s - fine
    assert abs(shift - epsilon * first.speed_per_relative_error_rad_s) <= 0.1 * abs(shift)


def test_an_explicit_basis_beyond_the_ladder_measures_what_the_axial_field_changes():
    # 40 modes asked of an explicit 40-mode basis (more than the ladder's 32): the axial
    # field's effect went unmeasured ("an unknown amount") and the answer was met at 1e-5,
    # while the full model's lowest 40 differ by 0.29 (axial modes among them) and, in plane,
    # the bending modes themselves move by the Coriolis coupling (7e-5 at 5 rad/s).
    # Truth: the full FE model, Richardson from NE = 640 and 1280.
    import fem_beam
    from compare.scenes.beam_scene import PAPER_SCENE
    from compare.selection.spectral import relative_gap, select_spectrum

    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [5.0], 40, 1e-5,
                             modes=40, full=False)
    coarse, fine = (np.array(fem_beam.frequencies(fem_beam.PAPER_BEAM, 5.0, "foam", 40, ne,
                                                  full=True).eigenvalues_rad2_s2)
                    for ne in (640, 1280))
    truth = fine + (fine - coarse) / 15.0
    scale = PAPER_SCENE.bending_stiffness / (PAPER_SCENE.mass_per_length
                                             * PAPER_SCENE.length**4)
    true = relative_gap(answer.value["eigenvalues_rad2_s2"][0], truth, scale)
    assert true > 1e-5
    assert not answer.met
    assert 0.5 * true <= answer.total_error <= 2.0 * true


def test_campbell_divergence_edge_of_the_full_model_is_the_critical_speed():
    # A beam of slenderness 20 (ρA = EI = L = 1): the full model diverges past its first
    # axial natural frequency, 10π = 31.416 rad/s. Interpolated linearly in Ω² between grid
    # speeds 20 and 40 the range was printed from 32.9 rad/s. Truth: the critical speed the
    # mesh route finds where the full stiffness turns singular (fem_beam.critical_speed).
    import fem_beam
    from compare.scenes.beam_scene import Scene, fe_beam
    from compare.studies.campbell import fe_campbell

    scene = Scene(length=1.0, area=1.0, second_moment=1.0 / 400.0, density=1.0,
                  youngs_modulus=400.0, hub_radius=0.0)
    beam = fe_beam(scene, "in")
    data = fe_campbell(beam, "foam", np.linspace(0.0, 60.0, 4), count=3, elements=24,
                       full=True)
    (start, end), = data.unstable_ranges_rad_s
    critical = fem_beam.critical_speed(beam, "foam", 24, full=True)
    assert abs(start - critical) <= 1e-8 * critical
    assert end == 60.0


def test_fe_plant_with_many_modes_caps_its_default_mesh_instead_of_refusing():
    # linearize --method fe --modes 20 (no --elements) was refused, exit 2, with "elements
    # must be an integer in [1, 400] ..., got 448": a mesh the user never gave. The default
    # mesh is capped at the dense solve's 400 and estimated. Truth: assumed modes, n = 120,
    # free hub (amm.frequencies; the paper's beam converges fast without a tip mass).
    import fem_beam
    from compare.plant import linearize_fe

    plant = linearize_fe(fem_beam.PAPER_BEAM, SAT.hub_inertia, 5.0, "foam", modes=20)
    assert plant.elements == 400 and "capped" in plant.accuracy
    reference = amm.frequencies(SAT, 5.0, "foam", 120, hub="free").eigenvalues_rad2_s2[:20]
    true = np.array(relative_errors(plant.elastic_eigenvalues_rad2_s2, reference))
    estimate = np.array(plant.eigenvalue_errors)
    resolved = true > 1e-10
    assert np.all(estimate[resolved] >= 0.1 * true[resolved])
    assert np.all(estimate[resolved] <= 10.0 * true[resolved])


def test_a_simplified_answer_says_when_the_full_model_diverges():
    # Slenderness 20 at γ = 50 (ρA = EI = L = 1) is past the first axial natural frequency
    # (10π rad/s): the full model diverges, the simplified one is stable. The measured
    # effect said the full model's modes "include axial ones ... the lowest at 9.09 Hz",
    # naming a frequency, not the divergence. Truth: the full mesh model, which diverges.
    import fem_beam
    from compare.scenes.beam_scene import Scene, fe_beam
    from compare.selection.spectral import select_spectrum

    scene = Scene(length=1.0, area=1.0, second_moment=1.0 / 400.0, density=1.0,
                  youngs_modulus=400.0, hub_radius=0.0)
    truth = fem_beam.frequencies(fe_beam(scene, "in"), 50.0, "foam", 4, 64, full=True)
    assert not truth.stable[0]
    answer = select_spectrum(scene, "in", "prescribed", "foam", [50.0], 4, 1e-3, full=False)
    axial = [o for o in answer.model.left_out if o.what.startswith("axial")][0]
    assert "diverges" in axial.justification and not answer.met


def test_an_interpolated_crossing_is_bounded_by_its_grid_interval():
    # Without the model to root-find on, the crossing is interpolated; its bound was the
    # parabola's distance to the line's root, which can vanish while the root is 0.13 rad/s
    # off. Truth: the synthetic ω² = 4 + 0.5 Ω² + 0.02 Ω⁴ − 0.001 Ω⁶ against 1P (ω = Ω),
    # root-found (brentq).
    import scipy.optimize as so

    from compare.studies.mode_tracking import per_rev_crossings

    def omega2(w):
        return 4 + 0.5 * w**2 + 0.02 * w**4 - 0.001 * w**6

    speeds = np.linspace(0.0, 10.0, 6)
    (c,) = per_rev_crossings(speeds, omega2(speeds)[:, None], (1,))
    exact = so.brentq(lambda w: omega2(w) - w**2, 2.0, 4.0, xtol=1e-14)
    assert abs(c.omega_rad_s - exact) > 0.1  # interpolated, not root-found
    assert abs(c.omega_rad_s - exact) <= c.error_estimate_rad_s
