"""Model selection on small cases against brute force: the chosen model meets the tolerance,
its estimate is within a factor 10 of the true error, and only what is needed is built."""

import json
import re
from dataclasses import replace

import numpy as np
import pytest
from scene_text import PAPER_BEAM_AND_HUB

import fem_beam
from compare.cli.app import main
from compare.scenes.beam_scene import PAPER_SCENE, fe_beam
from compare.scenes.parse import load_case
from compare.selection import spectral
from compare.selection.critical import select_critical_speed
from compare.selection.records import SelectionError
from compare.selection.spectral import select_spectrum


def fe_reference(scene, plane, model, omega, count, elements=320):
    """Mesh-converged FE √ω² by Richardson on NE and NE/2 (error ~1e-13 here)."""
    beam = fe_beam(scene, plane)
    fine = fem_beam.frequencies(beam, omega, model, count, elements).eigenvalues_rad2_s2
    coarse = fem_beam.frequencies(beam, omega, model, count, elements // 2).eigenvalues_rad2_s2
    return np.asarray(fine) + (np.asarray(fine) - np.asarray(coarse)) / 15.0


def true_error(answer, reference):
    lam = np.asarray(answer.value["eigenvalues_rad2_s2"][0])
    return float(np.max(np.abs(np.sqrt(lam) - np.sqrt(reference)) / np.sqrt(reference)))


@pytest.mark.parametrize("rtol", [1e-3, 1e-5])
def test_assumed_modes_estimate_brackets_the_true_error(rtol):
    answer = select_spectrum(PAPER_SCENE, "out", "prescribed", "foam", [3.0], 4, rtol)
    assert answer.model.route == "amm"
    true = true_error(answer, fe_reference(PAPER_SCENE, "out", "foam", 3.0, 4))
    assert true <= rtol
    assert true / 10 <= answer.estimated_error <= 10 * true


def test_heavy_tip_mass_falls_back_to_the_mesh_and_meets_the_tolerance():
    scene = replace(PAPER_SCENE, tip_mass=2 * PAPER_SCENE.beam_mass)
    answer = select_spectrum(scene, "out", "prescribed", "foam", [2.0], 4, 1e-6)
    assert answer.model.route == "fe"
    assert any("order" in note for note in answer.model.notes)  # why amm was passed over
    true = true_error(answer, fe_reference(scene, "out", "foam", 2.0, 4, elements=400))
    assert true <= 1e-6
    assert true / 10 <= answer.estimated_error <= 10 * true


def test_flapwise_scene_never_builds_the_in_plane_model(monkeypatch):
    from compare.selection import mesh_route

    built = []
    for module, name in ((spectral, "amm_satellite"), (mesh_route, "fe_beam")):
        original = getattr(module, name)

        def spy(scene, plane=None, *args, _original=original, **kwargs):
            built.append(plane)
            return _original(scene, plane, *args, **kwargs)

        monkeypatch.setattr(module, name, spy)
    case = load_case("scenes/flapwise_uniform.toml")
    analysis = case.analyses[1]
    answer = select_spectrum(case.scene, "out", analysis.hub, analysis.model,
                             analysis.speeds_rad_s, analysis.count, analysis.rtol)
    assert built and set(built) == {"out"}
    assert answer.model.planes == ("out",)
    assert "in-plane bending" in [x.what for x in answer.model.left_out]


def test_hub_dof_only_when_the_hub_is_free():
    prescribed = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [1.0], 3, 1e-3)
    free = select_spectrum(PAPER_SCENE, "in", "free", "foam", [1.0], 3, 1e-3)
    assert not any("hub" in d for d in prescribed.model.dofs)
    assert "hub rotation" in [x.what for x in prescribed.model.left_out]
    assert any("hub" in d for d in free.model.dofs)
    # the free hub raises the first in-plane frequency (the hub counter-rotates)
    assert free.value["frequencies_hz"][0][0] > prescribed.value["frequencies_hz"][0][0] * 1.1


def test_stubby_beam_needs_the_axial_field_and_gets_it():
    case = load_case("scenes/stubby_fast_beam.toml")
    analysis = case.analyses[0]
    answer = select_spectrum(case.scene, "in", "prescribed", "foam", [0.0], 5, 1e-4)
    assert answer.model.full
    simplified = select_spectrum(case.scene, "in", "prescribed", "foam", [0.0], 5, 1e-4,
                                 full=False)
    # the first axial mode: π/2 √(EA/ρA) / L, between the 2nd and 3rd bending modes
    ea, rho_a, length = 5.25e8, 19.625, 0.4
    axial_hz = (np.pi / 2) * np.sqrt(ea / rho_a) / length / (2 * np.pi)
    full_hz = np.array(answer.value["frequencies_hz"][0])
    assert np.min(np.abs(full_hz - axial_hz)) / axial_hz < 1e-3
    assert np.min(np.abs(np.array(simplified.value["frequencies_hz"][0]) - axial_hz)) \
        / axial_hz > 0.05
    assert analysis.rtol == 1e-4
    # the note names the mode the simplified model lacks instead of calling the rank-wise
    # gap (~1: the 3rd frequency is the axial mode's) a change of the frequencies
    note = next(n for n in answer.model.notes if n.startswith("axial field included"))
    lacks = re.search(r"the lowest at ([0-9.]+) Hz, 0 rad/s", note)
    assert lacks and abs(float(lacks.group(1)) / axial_hz - 1) < 1e-3
    moved = float(re.search(r"the modes both have move by ([0-9.e+-]+)", note).group(1))
    assert moved < 1e-3  # at rest the Coriolis coupling is off: the bending modes stay put


def test_the_paper_beam_axial_effect_is_a_shift_of_the_same_modes():
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [1.0], 5, 1e-6,
                             full=False)
    axial = next(x for x in answer.model.left_out if x.what == "axial field (full model)")
    assert f"it changes the lowest 5 modes by {axial.effect:.1e}" in axial.justification


def test_explicit_model_wins_and_is_still_estimated():
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [5.0], 5, 1e-9,
                             modes=5, full=False)
    assert answer.model.explicit and answer.model.size == 5
    assert not answer.met  # the paper's n = 5 is 8e-4 off at 5 rad/s
    assert 1e-4 < answer.estimated_error < 1e-2


@pytest.mark.parametrize("elements, count", [(1, 1), (1, 2), (3, 5), (5, 3), (7, 4)])
def test_an_explicit_coarse_or_odd_mesh_is_estimated_not_compared_with_itself(elements,
                                                                              count):
    # NE = 1 was once "checked" against max(NE // 2, 1) = 1 itself: round-off reported as the
    # error of a mesh 56 % off; ⌊NE/2⌋ with fewer than `count` modes refused the request; and an
    # odd NE divided by 15 as if halved exactly. The estimate must bracket the true error.
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [1.0], count, 1e-6,
                             elements=elements, full=False)
    assert answer.model.route == "fe" and answer.model.size == elements
    true = true_error(answer, fe_reference(PAPER_SCENE, "in", "foam", 1.0, count))
    assert true > 1e-4  # so coarse that round-off cannot pass for the estimate
    assert true / 3 <= answer.estimated_error <= 3 * true


@pytest.mark.parametrize("elements", [12, 16, 24, 52])
def test_an_explicit_mesh_at_high_spin_is_estimated_from_its_observed_order(elements):
    # at 20 rad/s (γ ≈ 40) the paper's beam converges as h^2.4-3.2 below ~40 elements: the
    # h⁴ estimate read 0.53 of the true error at NE = 16. Measured with the observed order:
    # 1.00-1.42 from NE = 3 to 52, at 1 and 20 rad/s, simplified and full.
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [20.0], 5, 1e-6,
                             elements=elements, full=False, measure_axial=False)
    true = true_error(answer, fe_reference(PAPER_SCENE, "in", "foam", 20.0, 5))
    assert 0.9 * true <= answer.estimated_error <= 1.6 * true


@pytest.mark.parametrize("rtol", [1e-2, 1e-3])
def test_the_default_mesh_at_high_spin_does_not_underestimate(rtol):
    # the chosen mesh's own check (nested NE/2 and NE/4 from one solve) read 0.42 and 0.63 of
    # the true error at 20 rad/s with h⁴ assumed; with the observed order 2.1 and 1.6
    import fem_beam

    choice = fem_beam.choose_elements(fem_beam.PAPER_BEAM, "foam", 20.0, 5, rtol)
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [20.0], 5, 1e-6,
                             elements=choice.elements, full=False, measure_axial=False)
    true = true_error(answer, fe_reference(PAPER_SCENE, "in", "foam", 20.0, 5))
    assert true <= rtol and choice.estimated_error >= 0.9 * true


def test_unreachable_tolerance_is_refused_with_the_reason():
    # the assumed modes converge too slowly with this tip mass, and the free-hub mesh stops
    # at its dense solve's 400 elements, 2.4e-10 plus round-off 1.4e-10 (1e-9 it now meets)
    with pytest.raises(SelectionError, match="the dense solve's limit of 400 elements"):
        select_spectrum(replace(PAPER_SCENE, tip_mass=2 * PAPER_SCENE.beam_mass), "out",
                        "free", "foam", [2.0], 4, 1e-10, full=False)


def test_tlam_critical_speed_is_the_first_cantilever_frequency():
    answer = select_critical_speed(PAPER_SCENE, "in", "tlam", 1e-9)
    exact = 1.8751040687119611**2 * np.sqrt(PAPER_SCENE.bending_stiffness
                                            / (PAPER_SCENE.mass_per_length * 10.0**4))
    assert abs(answer.value["critical_speed_rad_s"] / exact - 1) <= 1e-9
    assert select_critical_speed(PAPER_SCENE, "out", "tlam", 1e-6).value[
        "critical_speed_rad_s"] is None


@pytest.mark.parametrize("elements", [1, 5, 7])
def test_an_explicit_coarse_mesh_critical_speed_is_estimated(elements):
    # NE = 1 once failed with "elements must be in [1, 12000], got 0" (its half mesh), and an
    # odd NE was divided by 15 as if halved exactly; the exact TLAM value is the first
    # cantilever frequency. Measured estimate/true: 0.96, 0.91, 0.96.
    exact = 1.8751040687119611**2 * np.sqrt(PAPER_SCENE.bending_stiffness
                                            / (PAPER_SCENE.mass_per_length * 10.0**4))
    answer = select_critical_speed(PAPER_SCENE, "in", "tlam", 1e-6, elements=elements)
    true = abs(answer.value["critical_speed_rad_s"] / exact - 1)
    assert answer.model.size == elements and true > 1e-6
    assert true / 2 <= answer.estimated_error <= 2 * true


SMALL = PAPER_BEAM_AND_HUB + """[[analysis]]
kind = "frequencies"
name = "f"
speeds_rad_s = [0.0, 2.0]
planes = ["out"]
count = 3
rtol = {rtol}
[[analysis]]
kind = "critical-speed"
name = "c"
"""


def test_run_writes_one_file_per_analysis_and_a_summary(tmp_path, capsys):
    scene = tmp_path / "small.toml"
    scene.write_text(SMALL.format(rtol=1e-4))
    out = tmp_path / "out"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["c.json", "f.json", "summary.json"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["met"] and summary["files"] == ["c.json", "f.json"]
    result = json.loads((out / "f.json").read_text())["results"][0]
    assert result["estimated_error"] <= 1e-4 and result["model"]["route"] in ("amm", "fe")
    assert "NaN" not in (out / "f.json").read_text()
    assert "all analyses met" in capsys.readouterr().out
    # a second run over its own output is allowed; a file it did not write is not touched
    assert main(["run", str(scene), "--out", str(out), "--json"]) == 0
    json.loads(capsys.readouterr().out)
    (out / "summary.json").write_text("{}")
    assert main(["run", str(scene), "--out", str(out)]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err


def test_run_reports_what_it_cannot_meet_with_exit_1(tmp_path, capsys):
    scene = tmp_path / "hard.toml"
    scene.write_text(SMALL.format(rtol=1e-10).replace('planes = ["out"]',
                                                     'planes = ["out"]\nhub = "free"')
                     .replace("[hub]", "[tip]\nmass = 3.9\n[hub]"))
    assert main(["run", str(scene), "--out", str(tmp_path / "o")]) == 1
    out = capsys.readouterr().out
    assert "CANNOT MEET" in out and "dense solve's limit of 400 elements" in out
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert not summary["met"] and summary["analyses"][0]["failures"]


def test_run_refuses_a_scene_without_analyses(tmp_path, capsys):
    scene = tmp_path / "empty.toml"
    scene.write_text(SMALL.format(rtol=1e-4).split("[[analysis]]")[0])
    assert main(["run", str(scene), "--out", str(tmp_path / "o")]) == 2
    assert "no [[analysis]] tables" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_spin_up_modes_meet_the_tip_tolerance_against_a_rich_reference():
    from amm.maneuvers import SpinUp
    from amm.simulation import simulate
    from compare.scenes.beam_scene import amm_satellite
    from compare.selection.maneuvers import SAMPLES, select_maneuver

    answer = select_maneuver(PAPER_SCENE, SpinUp(1.0, 20.0), "foam", 30.0, 1e-4, full=False)
    reference = simulate(amm_satellite(PAPER_SCENE, "in", hub="prescribed"), SpinUp(1.0, 20.0),
                         "foam", 30.0, modes=14, rtol=1e-11, atol=1e-13, samples=SAMPLES)
    true = float(np.max(np.abs(np.array(answer.value["tip_deflection_m"])
                               - reference.tip_deflection_m)))
    assert answer.model.size < 14
    assert true <= 1e-4
    assert true / 10 <= answer.estimated_error <= 10 * true


def test_simulate_atol_tip_chooses_the_modes(capsys):
    assert main(["simulate", "torque", "--model", "foam", "--tau0", "30", "--t-end", "20",
                 "--atol-tip", "1e-3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model_record"]["n"] <= 3 and not out["model_record"]["explicit"]
    assert out["estimated_error"] <= 0.5e-3 and out["error_units"] == "m"
    assert main(["simulate", "torque", "--model", "foam", "--tau0", "30", "--t-end", "20",
                 "--modes", "4", "--json"]) == 0
    explicit = json.loads(capsys.readouterr().out)
    assert explicit["modes"] == 4 and explicit["model_record"]["explicit"]
    assert explicit["estimated_error"] < out["estimated_error"]


def test_campbell_rtol_chooses_the_mesh(capsys):
    assert main(["campbell", "--omega-max", "4", "--points", "5", "--count", "3",
                 "--rtol", "1e-3"]) == 0
    loose = capsys.readouterr().out
    assert main(["campbell", "--omega-max", "4", "--points", "5", "--count", "3",
                 "--rtol", "1e-8"]) == 0
    tight = capsys.readouterr().out

    def elements(text):
        line = next(x for x in text.splitlines() if x.startswith("fe model"))
        return int(line.split("NE=")[1].split()[0])

    assert elements(loose) < elements(tight)
    assert "estimated error" in loose and "NOT MET" not in tight


def test_run_default_output_folder_is_created_but_a_named_one_needs_its_parent(
        tmp_path, capsys, monkeypatch):
    scene = tmp_path / "small.toml"
    scene.write_text(SMALL.format(rtol=1e-4))
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(scene)]) == 0  # the documented default runs/<scene name>
    assert sorted(p.name for p in (tmp_path / "runs" / "small").iterdir()) == [
        "c.json", "f.json", "summary.json"]
    assert main(["run", str(scene), "--out", str(tmp_path / "typo" / "out")]) == 2
    assert "parent folder does not exist" in capsys.readouterr().err
    assert not (tmp_path / "typo").exists()


def test_a_state_space_analysis_writes_the_plant_on_the_chosen_model(tmp_path, capsys):
    # the poles of the written A are ±iω of the free-hub frequencies the selector held to
    # rtol (the plant tests check A against amm.frequencies itself)
    scene = tmp_path / "plant.toml"
    scene.write_text(SMALL.format(rtol=1e-4).split("[[analysis]]")[0]
                     + '[[analysis]]\nkind = "state-space"\nname = "p"\n'
                     'omega_rad_s = 1.0\ncount = 3\nrtol = 1e-6\ndamping = [0.0]\n')
    assert main(["run", str(scene), "--out", str(tmp_path / "o")]) == 0
    result = json.loads((tmp_path / "o" / "p.json").read_text())
    plant, answer = result["plant"], result["results"][0]
    assert answer["estimated_error"] <= 1e-6
    poles = np.array(plant["poles_re_1_s"]) + 1j * np.array(plant["poles_im_rad_s"])
    assert np.all(np.abs(poles.real) < 1e-9 * np.abs(poles).max())
    positive = np.sort(poles.imag[poles.imag > 1e-9])
    hz = np.array(answer["frequencies_hz"][0])
    assert np.allclose(positive[:3] / (2 * np.pi), hz, rtol=1e-10)
    assert plant["input_names"] == ["hub_torque"]


def test_more_modes_than_an_assumed_mode_basis_holds_get_the_axial_effect_from_the_mesh():
    # count > 32: the axial check on 32 assumed modes compared 32 simplified with 64 full
    # eigenvalues and the command failed with "operands could not be broadcast"
    answer = select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [1.0], 33, 1e-6,
                             route="fe", full=False)
    axial = next(x for x in answer.model.left_out if x.what == "axial field (full model)")
    # the full model's lowest 33 include its first axial modes (127.7, 383, 638 Hz): rank by
    # rank the frequencies differ by order one
    assert axial.effect is not None and 0.1 < axial.effect < 1.0
    assert len(answer.value["frequencies_hz"][0]) == 33


def test_an_amm_route_past_its_ladder_says_how_to_fly_more_modes():
    # at 10 rad/s the paper's modes converge at order ~3.8: the ladder predicts n ≈ 34 for
    # half of 1e-5, beyond its 32 (n = 40 given explicitly reaches 9.9e-7); the refusal names
    # the way to fix n explicitly
    with pytest.raises(SelectionError, match=r"would need n ≈ 3\d, beyond 32; an explicit n "
                                             r"\(--modes N, at most 200\)"):
        select_spectrum(PAPER_SCENE, "in", "prescribed", "foam", [10.0], 5, 1e-5,
                        route="amm", full=False)


def test_a_default_fe_answer_and_its_payload_solve_the_chosen_mesh_once(monkeypatch):
    # the mesh check, the selector's spectrum and the command's payload each solved the same
    # mesh (three 1.2 s solves at 100 modes on NE = 2272); now the check's solve is the answer
    import fem_beam.meshing as meshing
    import fem_beam.modal as modal
    from compare.selection.commands import frequencies_payload

    calls = []
    original = modal.lowest_modes

    def counted(*args, **kwargs):
        calls.append(args[0].elements)
        return original(*args, **kwargs)

    monkeypatch.setattr(meshing, "lowest_modes", counted)
    monkeypatch.setattr(modal, "lowest_modes", counted)
    payload = frequencies_payload(PAPER_SCENE, "fe", "in", "foam", 1.0, 5, rtol=1e-6,
                                  modes=None, elements=None, hub=None, full=False)
    monkeypatch.undo()
    fresh = fem_beam.frequencies(fem_beam.PAPER_BEAM, 1.0, "foam", 5, payload["elements"])
    assert calls.count(payload["elements"]) == 1
    assert payload["eigenvalues_rad2_s2"] == [float(v) for v in fresh.eigenvalues_rad2_s2]


def test_converged_frequencies_are_the_chosen_mesh_and_its_solve_bit_for_bit():
    for omega, count, tolerance in ((1.0, 5, 1e-6), (20.0, 5, 1e-3), (1.0, 40, 1e-6)):
        result, choice = fem_beam.converged_frequencies(fem_beam.PAPER_BEAM, omega, "foam",
                                                        count, tolerance)
        assert choice == fem_beam.choose_elements(fem_beam.PAPER_BEAM, "foam", omega, count,
                                                  tolerance)
        fresh = fem_beam.frequencies(fem_beam.PAPER_BEAM, omega, "foam", count,
                                     choice.elements)
        assert np.array_equal(result.eigenvalues_rad2_s2, fresh.eigenvalues_rad2_s2)
        assert np.array_equal(result.mode_shapes, fresh.mode_shapes)


def test_a_selection_solves_each_mesh_once(monkeypatch):
    # 40 modes: the axial effect is measured on the chosen mesh and then the full model is
    # built; its ladder starts from that mesh, which once meant a second simplified mesh
    # choice and a second full solve of the same mesh. The answer is the same either way.
    solved, chosen = [], []
    frequencies, choose = fem_beam.frequencies, fem_beam.choose_elements

    def counted(beam, omega, model, count, elements, full=False):
        solved.append((omega, count, elements, full))
        return frequencies(beam, omega, model, count, elements, full=full)

    def counted_choice(*args, **kwargs):
        chosen.append(args)
        return choose(*args, **kwargs)

    monkeypatch.setattr(fem_beam, "frequencies", counted)
    monkeypatch.setattr(fem_beam, "choose_elements", counted_choice)
    answer = spectral.select_spectrum(PAPER_SCENE, "in", "prescribed", "tlam", [2.5], 40, 1e-6,
                                      route="fe")
    assert answer.model.full and answer.model.size > 0
    assert solved and len(solved) == len(set(solved)) and not chosen


def test_an_answer_with_an_unmeasured_part_is_not_met():
    # a left-out effect that could not be measured (None) once counted as zero: the answer
    # was "met" with the axial field "an unknown amount" (found by the audit)
    from compare.selection.records import Answer, ModelRecord

    record = ModelRecord(route="amm", size=5, basis="b", full=False, planes=("in",),
                         dofs=("bending in-plane",), left_out=(), estimator="e", cost_s=0.0,
                         explicit=False)
    known = Answer(kind="frequencies", value={}, estimated_error=1e-7, tolerance=1e-6,
                   units="relative", model=record, budget={"axial_field": 2e-7})
    unknown = replace(known, budget={"axial_field": None})
    assert known.met and known.unmeasured == ()
    assert unknown.total_error == 1e-7 and unknown.unmeasured == ("axial_field",)
    assert not unknown.met and unknown.to_dict()["met"] is False
