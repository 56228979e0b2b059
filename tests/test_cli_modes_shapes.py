"""``flexsat modes`` states how accurate the written shapes are (fem_beam.shape_errors)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from compare.cli.app import main
from compare.scenes.beam_scene import fe_beam, load_scene
from fem_beam import PAPER_BEAM
from fem_beam.export import read_field_data_vtu, read_shapes_vtu
from fem_beam.operators import mesh_nodes
from fem_beam.shape_errors import mode_shapes

SCENES = Path(__file__).parent.parent / "scenes"


def _run(capsys, *args) -> str:
    assert main(["modes", *args]) == 0
    return capsys.readouterr().out


def test_the_largest_shape_estimate_is_printed_and_written(tmp_path, capsys):
    path = tmp_path / "m.vtu"
    out = _run(capsys, "--omega", "1", "--vtu", str(path))
    # the default request: the full model on NE = 104 (the frequencies' choice)
    assert "chosen model fe NE = 104" in out and "full-model" in out
    shapes = mode_shapes(PAPER_BEAM, 1.0, "foam", 5, 104, full=True)
    largest = shapes.largest()
    assert (f"shape error <= {largest.error:.1e} (max-norm, relative to each field's largest "
            f"displacement; largest: {largest.name}, checked on NE = 52 and 26)") in out
    assert "NOT MET" not in out and largest.error <= 1e-6
    data = read_field_data_vtu(path)
    assert data == {f"shape_error_{name}": e.error for name, e in shapes.estimates.items()}


def test_shapes_over_the_tolerance_are_said_plainly_with_a_mesh_that_meets_it(tmp_path, capsys):
    # twelve modes: the frequencies meet 1e-6 on 264 elements, the shapes of the highest do not
    out = _run(capsys, "--omega", "1", "--count", "12", "--vtu", str(tmp_path / "m.vtu"))
    assert "estimated error" in out and "\nNOT MET" not in out  # the frequencies are met
    found = re.search(r"SHAPES NOT MET: (\S+) estimated (\S+) > 1\.0e-06 .*--elements (\d+) "
                      "should meet it", out)
    assert found and float(found[2]) > 1e-6
    out = _run(capsys, "--omega", "1", "--count", "12", "--elements", found[3], "--vtu",
               str(tmp_path / "m.vtu"))
    assert "SHAPES NOT MET" not in out and "shape error <= " in out


def test_shapes_whose_estimate_means_nothing_say_so(tmp_path, capsys):
    # two elements for three modes: the check meshes move the third mode across the fourth
    out = _run(capsys, "--omega", "1", "--elements", "2", "--count", "3", "--vtu",
               str(tmp_path / "m.vtu"))
    assert "not estimated" in out and "accuracy is unknown" in out
    assert "shape error <=" not in out


def test_an_explicit_coarse_mesh_names_the_mesh_its_shapes_need(tmp_path, capsys):
    out = _run(capsys, "--model", "tlam", "--omega", "2.5", "--elements", "8", "--count", "3",
               "--vtu", str(tmp_path / "m.vtu"))
    found = re.search(r"SHAPES NOT MET: \S+ estimated \S+ > 1\.0e-06; --elements (\d+) should "
                      "meet it", out)
    assert found and "\nNOT MET" in out  # the frequencies miss too: no "more slowly" said
    out = _run(capsys, "--model", "tlam", "--omega", "2.5", "--elements", found[1], "--count",
               "3", "--vtu", str(tmp_path / "m.vtu"))
    assert "SHAPES NOT MET" not in out


def test_axial_modes_among_the_bending_ones_are_estimated(tmp_path, capsys):
    # the stubby beam's full model has axial modes 3 and 5: with one mode more on the check
    # meshes their solve converged differently and read as "not converging"
    scene = SCENES / "stubby_fast_beam.toml"
    out = _run(capsys, "--scene", str(scene), "--omega", "1", "--vtu", str(tmp_path / "m.vtu"))
    assert "include axial ones" in out and "shape error <= " in out
    assert "not estimated" not in out and "NOT MET" not in out


def test_a_tabulated_mesh_whose_checks_are_not_nested_writes_no_estimate(tmp_path, capsys):
    # the blade's stations at 0, 1 and 2 m sit on nodes: 44 elements are 22 + 22 and its
    # checks 22 = 11 + 11 and 11 = 6 + 5, whose root segment's nodes (1/6 m apart) are not
    # among the 22's (1/11 m apart): no Richardson over gaps at nodes the meshes do not share
    scene = SCENES / "flapwise_blade.toml"
    beam = fe_beam(load_scene(scene))
    coarse, fine = mesh_nodes(beam, 11), mesh_nodes(beam, 22)
    assert not np.isclose(coarse[:, None], fine[None, :], rtol=0, atol=1e-9).any(axis=1).all()
    path = tmp_path / "m.vtu"
    out = _run(capsys, "--scene", str(scene), "--omega", "1", "--elements", "44", "--vtu",
               str(path))
    assert "checked on NE" not in out and "shape error <=" not in out
    assert ("shape error of mode_1 not estimated: the check meshes' nodes are not nested; the "
            "shapes are written but their accuracy is unknown") in out
    assert "estimated error" in out  # the frequencies' estimate needs no nesting: still given
    # every written field is marked, none carries a number
    _, fields = read_shapes_vtu(path)
    assert set(fields) == {f"mode_{k}" for k in range(1, 6)} | {"tip_load_1n"}
    assert read_field_data_vtu(path) == {f"shape_unestimated_{name}": 1.0 for name in fields}
