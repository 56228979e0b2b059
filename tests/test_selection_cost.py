"""What makes the selector cheaper per case changes none of its answers: the kept assemblies
are those a fresh assembly gives, bit for bit, and a selection with them warm answers exactly
as one from cold."""

from dataclasses import replace

import numpy as np

import amm
from compare.scenes.beam_scene import PAPER_SCENE, amm_satellite
from compare.selection import assembly
from compare.selection.spectral import select_spectrum

_FIELDS = ("V2", "M2", "K2", "D", "M2_spin", "V1", "M1", "K1", "R")


def test_kept_assembly_is_the_fresh_one_and_read_only():
    satellite = amm_satellite(PAPER_SCENE, "in", hub="prescribed")
    kept = assembly.modal_matrices(satellite, 6, True)
    fresh = amm.modal_matrices(satellite, 6, axial=True)
    for name in _FIELDS:
        assert np.array_equal(getattr(kept, name), getattr(fresh, name)), name
        assert not getattr(kept, name).flags.writeable, name
    assert kept.beam_inertia == fresh.beam_inertia
    # an equal satellite built anew finds the same entry; another size or flag does not
    again = amm_satellite(PAPER_SCENE, "in", hub="prescribed")
    assert assembly.modal_matrices(again, 6, True) is kept
    assert assembly.modal_matrices(satellite, 6, False) is not kept
    assert assembly.modal_matrices(satellite, 7, True).modes == 7
    # a changed structure is a new entry, not the old matrices
    longer = amm_satellite(replace(PAPER_SCENE, length=11.0), "in", hub="prescribed")
    assert assembly.modal_matrices(longer, 6, True).M2[0, 0] > kept.M2[0, 0]


def _answer_fields(answer):
    return (answer.model.route, answer.model.size, answer.model.full, answer.estimated_error,
            dict(answer.budget), answer.value["eigenvalues_rad2_s2"])


def test_selection_from_cold_and_warm_assemblies_is_the_same():
    assembly._assembled.cache_clear()
    cases = [("foam", [0.0, 2.0, 5.0], None), ("tlam", [1.5], False), ("foam", [3.0], True)]
    cold = [_answer_fields(select_spectrum(PAPER_SCENE, "in", "prescribed", model, speeds, 4,
                                           1e-6, full=full))
            for model, speeds, full in cases]
    assert assembly._assembled.cache_info().currsize > 0
    warm = [_answer_fields(select_spectrum(PAPER_SCENE, "in", "prescribed", model, speeds, 4,
                                           1e-6, full=full))
            for model, speeds, full in cases]
    assert warm == cold
    assert assembly._assembled.cache_info().hits > 0
