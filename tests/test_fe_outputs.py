"""FE outputs: VTU round trip, static deflection, factored vs assembled operators."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fem_beam import PAPER_BEAM, assemble, frequencies, tip_deflection, write_modes_vtu
from fem_beam.export import read_shapes_vtu


def test_vtu_round_trip(tmp_path):
    path = write_modes_vtu(tmp_path / "modes.vtu", PAPER_BEAM, 1.0, "foam", 3, elements=40)
    points, fields = read_shapes_vtu(path)
    result = frequencies(PAPER_BEAM, 1.0, "foam", 3, elements=40)
    np.testing.assert_array_equal(points[:, 0], PAPER_BEAM.hub_radius + result.node_x_m)
    assert sorted(fields) == ["mode_1", "mode_2", "mode_3", "tip_load_1n"]
    for k in range(3):
        field = fields[f"mode_{k + 1}"]
        # in-plane bending displaces along y; float64 is stored, so the round trip is exact
        np.testing.assert_array_equal(field[:, 1], result.displacements_m()[:, k])
        assert not field[:, [0, 2]].any()
    x, deflection = tip_deflection(PAPER_BEAM, 1.0, "foam", elements=40)
    np.testing.assert_array_equal(fields["tip_load_1n"][:, 1], deflection)


def test_vtu_out_of_plane_uses_z(tmp_path):
    path = write_modes_vtu(tmp_path / "m.vtu", replace(PAPER_BEAM, plane="out"), 0.0,
                           "natural", 1, elements=10)
    _, fields = read_shapes_vtu(path)
    assert not fields["mode_1"][:, 1].any() and fields["mode_1"][-1, 2] > 0


def test_vtu_to_missing_folder_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        write_modes_vtu(tmp_path / "nope" / "m.vtu", PAPER_BEAM, 0.0, "natural", 1, elements=10)
    assert list(tmp_path.iterdir()) == []


def test_tip_deflection_at_rest_is_fl3_over_3ei():
    # cubic Hermite elements reproduce the cubic static solution exactly: round-off only
    x, w = tip_deflection(PAPER_BEAM, 0.0, "natural", 2.0, elements=50)
    exact = 2.0 * PAPER_BEAM.length**3 / (3 * PAPER_BEAM.bending_stiffness)
    assert w[-1] == pytest.approx(exact, rel=1e-10)
    shape = 2.0 * x**2 * (3 * PAPER_BEAM.length - x) / (6 * PAPER_BEAM.bending_stiffness)
    np.testing.assert_allclose(w, shape, rtol=1e-9, atol=1e-12 * exact)


def test_spin_stiffens_the_static_deflection():
    _, rest = tip_deflection(PAPER_BEAM, 0.0, "foam", elements=50)
    _, spin = tip_deflection(replace(PAPER_BEAM, plane="out"), 2.0, "foam", elements=50)
    assert 0 < spin[-1] < rest[-1]


@pytest.mark.parametrize("tip_mass", [0.0, 2.0])
def test_factored_forms_equal_the_scikit_fem_forms(tip_mass):
    # two routes to the same matrices: scikit-fem's global basis vs local Hermite shapes;
    # at NE = 20 the global-basis round-off is ~1e-13 relative
    beam = replace(PAPER_BEAM, tip_mass=tip_mass)
    ops = assemble(beam, 20)
    pairs = [(ops.bending, ops.curvature_rows), (ops.centrifugal, ops.slope_rows),
             (ops.mass, ops.value_rows)]
    for assembled, rows in pairs:
        factored = (rows.T @ rows).toarray()
        dense = assembled.toarray()
        np.testing.assert_allclose(factored, dense, atol=1e-11 * np.abs(dense).max())


def test_axial_force_includes_hub_radius_and_tip_mass():
    beam = replace(PAPER_BEAM, tip_mass=3.0)
    r0, length, rho_a = beam.hub_radius, beam.length, beam.mass_per_length
    assert beam.axial_force(length) == pytest.approx(3.0 * (r0 + length))
    assert beam.axial_force(0.0) == pytest.approx(rho_a * (r0 * length + length**2 / 2)
                                                  + 3.0 * (r0 + length))
