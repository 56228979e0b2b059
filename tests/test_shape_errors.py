"""The mode shapes' error estimate (fem_beam.shape_errors), checked two ways.

Against what is known independently: the uniform cantilever's analytic modes and static
deflection at rest, the assumed-mode route's clamped-hub modes at spin, and a much finer mesh
where neither exists. Each check asserts the estimate bounds the true error and that
estimate/true stays in the band measured when this was written (docs/guide/commands.md,
"How accurate the shapes are"): rows where the reference's own error or round-off could
matter are left out, and the test asserts how many rows are left.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fem_beam import PAPER_BEAM, cantilever_beta_l, frequencies
from fem_beam.export import read_field_data_vtu, read_shapes_vtu
from fem_beam.operators import assemble
from fem_beam.shape_errors import TIP_LOAD, check_meshes, mode_shapes, roundoff_floor
from fem_beam.solve import write_modes_vtu
from fem_beam.static import tip_load_deflection

COUNT = 5


def _cantilever_modes(x: np.ndarray, beam, count: int) -> np.ndarray:
    """Mass-normalized clamped-free modes φ_k(x) = cosh − cos − σ(sinh − sin), tip >= 0.

    The growing exponentials are combined first ((1 − σ) e^{βx}, with 1 − σ written without
    cancellation), so mode 5 at x = L keeps full precision; ∫φ² dx = L for this form.
    """
    length = beam.length
    columns = []
    for beta_l in cantilever_beta_l(count):
        beta = beta_l / length
        denominator = math.sinh(beta_l) + math.sin(beta_l)
        sigma = (math.cosh(beta_l) + math.cos(beta_l)) / denominator
        one_minus = (-math.exp(-beta_l) + math.sin(beta_l) - math.cos(beta_l)) / denominator
        bx = beta * x
        phi = ((one_minus * np.exp(bx) + (1 + sigma) * np.exp(-bx)) / 2 - np.cos(bx)
               + sigma * np.sin(bx))
        phi /= math.sqrt(beam.density * beam.area * length)
        columns.append(phi * np.sign(phi[-1]))
    return np.column_stack(columns)


def _ratios(rows):
    return np.array([estimate / true for estimate, true in rows])


def test_cantilever_shapes_converge_as_h4_and_the_estimate_bounds_the_analytic_error():
    rows, orders = [], []
    # finer checks (2·NE, 4·NE) below NE = 40 for five modes, coarser ones from there
    for elements in (8, 16, 24, 40, 64, 104):
        shapes = mode_shapes(PAPER_BEAM, 0.0, "natural", COUNT, elements)
        exact = _cantilever_modes(shapes.result.node_x_m, PAPER_BEAM, COUNT)
        for k in range(COUNT):
            estimate = shapes.estimates[f"mode_{k + 1}"]
            field = shapes.transverse[f"mode_{k + 1}"]
            true = np.abs(field - exact[:, k]).max() / np.abs(exact[:, k]).max()
            # the analytic shape is good to ~1e-14; keep rows well above round-off
            if true > 100 * estimate.roundoff:
                rows.append((estimate.error, true))
            if elements >= 24:
                orders.append((elements, estimate.order))
    assert len(rows) == 30
    ratios = _ratios(rows)
    # measured 1.49–1.67: the Richardson value is 0.99–1.11 of the error, times SAFETY 1.5
    assert ratios.min() >= 1.45 and ratios.max() <= 1.75
    # the theoretical order of Hermite nodal values, h⁴ (capped at 4): measured 3.82 for
    # mode 5 on NE = 24 against 48 and 96, 3.93–4.00 from NE = 64 on
    assert min(p for _, p in orders) > 3.8
    assert min(p for ne, p in orders if ne >= 64) > 3.9


def _amm_shapes(satellite, omega, modes, x):
    import amm
    from amm.matrices import modal_matrices

    result = amm.frequencies(satellite, omega, "foam", modes=modes, hub="prescribed")
    matrices = modal_matrices(satellite, modes, axial=False)
    q = result.eigenvectors[:, :COUNT]
    # M2 holds both beams: one beam's mass is M2 / 2
    q = q / np.sqrt(np.einsum("ik,ij,jk->k", q, matrices.M2 / 2, q))
    w = matrices.basis.evaluate(x) @ q
    return w * np.sign(w[-1])


@pytest.mark.parametrize("omega", [1.0, 5.0, 15.0])
def test_spinning_shapes_against_the_assumed_mode_route(omega):
    from compare.scenes.beam_scene import PAPER_SCENE, amm_satellite, fe_beam

    satellite = amm_satellite(PAPER_SCENE, "in", hub="prescribed")
    beam = fe_beam(PAPER_SCENE, "in")
    rows, total = [], 0
    for elements in (8, 16, 24, 32, 48):
        shapes = mode_shapes(beam, omega, "foam", COUNT, elements)
        x = shapes.result.node_x_m
        # assumed-mode shapes converge as ~n⁻⁴ (n = 20 → 40: ×14); n = 80 is the reference
        # and its distance to n = 60 bounds its own error (≈ half that distance)
        reference = _amm_shapes(satellite, omega, 80, x)
        own = np.abs(_amm_shapes(satellite, omega, 60, x) - reference).max(axis=0)
        for k in range(COUNT):
            total += 1
            scale = np.abs(reference[:, k]).max()
            true = np.abs(shapes.transverse[f"mode_{k + 1}"] - reference[:, k]).max() / scale
            if true > 10 * own[k] / scale:
                rows.append((shapes.estimates[f"mode_{k + 1}"].error, true))
    assert len(rows) >= 0.8 * total
    ratios = _ratios(rows)
    # measured 1.43–2.08 over Ω = 1, 5, 15 rad/s (the high end: NE/4 = 10 at 15 rad/s reads
    # an order 3.5 where the answer converges as h⁴)
    assert ratios.min() >= 1.4 and ratios.max() <= 2.15


def test_tip_load_at_rest_is_the_exact_deflection_to_round_off():
    ei = PAPER_BEAM.youngs_modulus * PAPER_BEAM.second_moment
    length = PAPER_BEAM.length
    for elements in (8, 104, 500, 2000):
        shapes = mode_shapes(PAPER_BEAM, 0.0, "natural", 1, elements)
        x = shapes.result.node_x_m
        exact = x**2 * (3 * length - x) / (6 * ei)  # P L³/3EI at the tip, P = 1 N
        true = np.abs(shapes.transverse[TIP_LOAD] - exact).max() / exact.max()
        estimate = shapes.estimates[TIP_LOAD]
        # Hermite nodal values are exact here: the gaps are round-off, the floor is the estimate
        assert estimate.error == pytest.approx(roundoff_floor(max(elements, *check_meshes(
            elements, 1))))
        assert true <= estimate.error < 1e-10


def test_spinning_tip_load_against_a_fine_mesh():
    reference_elements = 1536
    rows = []
    for omega in (1.0, 5.0, 15.0):
        reference = tip_load_deflection(assemble(PAPER_BEAM, reference_elements), omega,
                                        "foam", 1.0)[0::2]
        for elements in (8, 16, 32, 64):
            shapes = mode_shapes(PAPER_BEAM, omega, "foam", 1, elements)
            fine = reference[::reference_elements // elements]
            true = np.abs(shapes.transverse[TIP_LOAD] - fine).max() / np.abs(fine).max()
            rows.append((shapes.estimates[TIP_LOAD].error, true))
    ratios = _ratios(rows)
    # measured 1.51–4.25: at 15 rad/s on 8 elements the checks see the order 1.5 of the
    # unresolved root layer
    assert ratios.min() >= 1.45 and ratios.max() <= 4.4


def _field(shapes, name):
    return np.stack([shapes.transverse[name], shapes.axial[name]], axis=1)


def _tuned_beam():
    """The paper's beam with I chosen so the first axial frequency equals the fourth
    bending one: (π/2)√(E/ρ)/L = β₄²√(EI/ρA)/L²."""
    beta = cantilever_beta_l(4)[-1]
    radius = math.pi * PAPER_BEAM.length / (2 * beta**2)
    return replace(PAPER_BEAM, second_moment=PAPER_BEAM.area * radius**2)


def test_near_degenerate_modes_get_no_small_estimate():
    beam = _tuned_beam()
    # at 0.1 rad/s the Coriolis coupling splits the pair by 1e-5 (relative): the shapes mix
    shapes = mode_shapes(beam, 0.1, "foam", 6, 104, full=True)
    reference = mode_shapes(beam, 0.1, "foam", 6, 1040, full=True, estimate=False)
    for k in range(6):
        for suffix in ("", "_quarter"):
            name = f"mode_{k + 1}{suffix}"
            exact = _field(reference, name)[::10]
            true = (np.linalg.norm(_field(shapes, name) - exact, axis=1).max()
                    / np.linalg.norm(exact, axis=1).max())
            estimate = shapes.estimates[name]
            if k in (3, 4):
                # the true error is 4e-3, far above the 1e-7 the gaps would suggest
                assert true > 1e-3
                assert estimate.error is None and "mix" in estimate.note
            else:
                assert estimate.error >= true and estimate.note == ""
    assert shapes.largest().error is None


def test_the_vtu_carries_every_fields_estimate(tmp_path):
    path = write_modes_vtu(tmp_path / "m.vtu", PAPER_BEAM, 1.0, "foam", 3, elements=40,
                           full=True)
    _, fields = read_shapes_vtu(path)
    data = read_field_data_vtu(path)
    shapes = mode_shapes(PAPER_BEAM, 1.0, "foam", 3, 40, full=True)
    assert set(data) == {f"shape_error_{name}" for name in fields}
    for name, estimate in shapes.estimates.items():
        assert data[f"shape_error_{name}"] == estimate.error  # written with 17 digits


def test_a_field_without_estimate_is_marked_not_written_as_a_number(tmp_path):
    path = write_modes_vtu(tmp_path / "m.vtu", _tuned_beam(), 0.1, "foam", 6, elements=104,
                           full=True)
    data = read_field_data_vtu(path)
    assert data["shape_unestimated_mode_4"] == 1.0 and "shape_error_mode_4" not in data
    assert all(np.isfinite(v) for v in data.values())


def test_the_given_solve_is_the_one_written():
    result = frequencies(PAPER_BEAM, 1.0, "foam", 3, 40)
    shapes = mode_shapes(PAPER_BEAM, 1.0, "foam", 3, 40, result=result)
    assert shapes.result is result
    with pytest.raises(ValueError, match="not 48 with 3"):
        mode_shapes(PAPER_BEAM, 1.0, "foam", 3, 48, result=result)


def _stubby_beam():
    from compare.scenes.beam_scene import fe_beam, load_scene

    return fe_beam(load_scene(Path(__file__).parent.parent / "scenes" / "stubby_fast_beam.toml"))


@pytest.mark.parametrize("case", ["paper-1", "paper-3", "stubby-1"])
def test_full_model_fields_against_a_fine_mesh(case):
    """Both fields of the complex modes (real part and quarter period) against NE = 768.

    The quarter-period field of a bending mode is its axial part, ~1e-5 of the mode, so the
    round-off floor (relative to the whole mode) is much of its estimate on finer meshes:
    those rows are held to the bound only, the others to the measured band too. The stubby
    beam's third and fifth modes are axial ones (3.2 and 9.7 kHz among the bending modes).
    """
    name, omega = case.split("-")
    beam = PAPER_BEAM if name == "paper" else _stubby_beam()
    omega = float(omega)
    reference = mode_shapes(beam, omega, "foam", COUNT, 768, full=True, estimate=False)
    rows = []
    for elements in (16, 24, 32, 48, 64, 96):
        shapes = mode_shapes(beam, omega, "foam", COUNT, elements, full=True)
        for field, estimate in shapes.estimates.items():
            if field == TIP_LOAD:
                continue
            exact = _field(reference, field)[::768 // elements]
            true = (np.linalg.norm(_field(shapes, field) - exact, axis=1).max()
                    / np.linalg.norm(exact, axis=1).max())
            rows.append((estimate.error, true, estimate.roundoff <= 0.01 * estimate.error))
    assert len(rows) == 60
    ratios = _ratios([row[:2] for row in rows])
    band = _ratios([row[:2] for row in rows if row[2]])
    # measured: every row >= 1.50; the discretization-dominated ones (37 of 60 at 1 rad/s,
    # 47 at 3 rad/s, 49 on the stubby beam) 1.50–1.61
    assert ratios.min() >= 1.45 and band.size >= 30
    assert band.max() <= 1.7
