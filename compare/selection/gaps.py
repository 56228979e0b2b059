"""The measures every selection shares: the relative gap of two spectra and the fraction of
the tolerance an estimate may use."""

from __future__ import annotations

import numpy as np

from compare.scenes.beam_scene import Scene

__all__ = ["SAFETY", "relative_gaps", "relative_gap", "spectrum_scale"]

SAFETY = 0.5
"""The estimate must be below this fraction of the tolerance: the rest covers the gap
between a lower-bound estimate and the true error (measured ratio ≥ 0.8 in the validation)."""


def relative_gaps(a: np.ndarray, b: np.ndarray, scale: float) -> np.ndarray:
    """Relative difference of √|ω²| between eigenvalue arrays, entry by entry (half that of
    ω²); 1 where the sign of ω² differs (stability not resolved)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    flipped = np.sign(a) != np.sign(b)
    gap = np.abs(a - b) / np.maximum(np.abs(b), scale) / 2.0
    return np.where(flipped & (np.abs(a - b) > scale * 1e-9), 1.0, gap)


def relative_gap(a: np.ndarray, b: np.ndarray, scale: float) -> float:
    """Worst relative difference of √|ω²| between eigenvalue arrays (half that of ω²)."""
    return float(np.max(relative_gaps(a, b, scale)))


def spectrum_scale(scene: Scene) -> float:
    """EI/(ρA L⁴) (rad²/s²): the ω² against which one near zero is measured."""
    return scene.bending_stiffness / (scene.mass_per_length * scene.length**4)
