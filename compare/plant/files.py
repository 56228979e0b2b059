"""Plant files: ``.npz`` (numpy), ``.mat`` (MATLAB, scipy.io) and ``.json``.

Every format holds ``A, B, C, D``, the input, output and state names with their units, and the
metadata (Ω0, route, model, verdict). Files are written atomically: a failure leaves nothing.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from compare.output.files import atomic_path, to_json
from compare.plant.plant import Plant

__all__ = ["PLANT_FORMATS", "check_plant_path", "plant_payload", "write_plant", "read_npz"]

PLANT_FORMATS = (".npz", ".mat", ".json")


def check_plant_path(path: str | os.PathLike) -> str:
    """The file's extension, or ValueError naming the allowed ones."""
    suffix = Path(path).suffix.lower()
    if suffix not in PLANT_FORMATS:
        raise ValueError(f"--out must end in one of {', '.join(PLANT_FORMATS)}, "
                         f"got {str(path)!r}")
    return suffix


def _metadata(plant: Plant) -> dict:
    return {
        "omega0_rad_s": plant.omega0_rad_s,
        "route": plant.route,
        "model": plant.model,
        "plane": plant.plane,
        "full": plant.full,
        "modes": plant.modes,
        "assumed_modes": plant.assumed_modes,
        "elements": plant.elements,
        "damping": list(plant.damping),
        "elastic_eigenvalues_rad2_s2": list(plant.elastic_eigenvalues_rad2_s2),
        # null (JSON) for a mode whose stability the richer model contradicts
        "eigenvalue_errors_rel": [e if math.isfinite(e) else None
                                  for e in plant.eigenvalue_errors],
        "stable": plant.stable,
        "growth_rate_1_s": plant.growth_rate_1_s,
        "verdict": plant.verdict,
        "accuracy": plant.accuracy,
        "axial_field_effect_rel": plant.axial_field_effect,
        "rigid_inertia_kg_m2": plant.rigid_inertia_kg_m2,
        "dc_gain_rigid_mode_removed": plant.dc_gain(),
        # null where not estimated (the assumed-mode and simplified FE plants), or for an
        # output with no elastic static response
        "dc_gain_errors_rel": plant.dc_gain_errors,
    }


def plant_payload(plant: Plant) -> dict:
    """The JSON document of a plant (matrices as nested lists, poles as re/im pairs)."""
    return {
        "A": plant.A.tolist(), "B": plant.B.tolist(), "C": plant.C.tolist(),
        "D": plant.D.tolist(),
        "input_names": list(plant.input_names), "input_units": list(plant.input_units),
        "output_names": list(plant.output_names), "output_units": list(plant.output_units),
        "state_names": list(plant.state_names), "state_units": list(plant.state_units),
        "poles_re_1_s": [float(p.real) for p in plant.poles],
        "poles_im_rad_s": [float(p.imag) for p in plant.poles],
        **_metadata(plant),
    }


def write_plant(plant: Plant, path: str | os.PathLike) -> Path:
    """Write ``plant`` in the format its extension names (``.npz``, ``.mat``, ``.json``).

    Returns
    -------
    Path
        The file written.
    """
    suffix = check_plant_path(path)
    names = {
        "input_names": plant.input_names, "input_units": plant.input_units,
        "output_names": plant.output_names, "output_units": plant.output_units,
        "state_names": plant.state_names, "state_units": plant.state_units,
    }
    with atomic_path(path) as tmp:
        if suffix == ".json":
            tmp.write_text(to_json(plant_payload(plant)) + "\n")
        elif suffix == ".npz":
            with open(tmp, "wb") as handle:
                np.savez(handle, A=plant.A, B=plant.B, C=plant.C, D=plant.D,
                         **{k: np.array(v, dtype=str) for k, v in names.items()},
                         omega0_rad_s=np.array(plant.omega0_rad_s),
                         metadata=np.array(to_json(_metadata(plant))))
        else:
            import scipy.io

            # object arrays become MATLAB cell arrays of char: what ss(..., 'OutputName', …)
            # expects
            cells = {k: np.array(list(v), dtype=object) for k, v in names.items()}
            meta = _metadata(plant)
            meta.pop("dc_gain_rigid_mode_removed")
            meta.pop("dc_gain_errors_rel")
            meta = {k: ("" if v is None else v) for k, v in meta.items()}
            meta["eigenvalue_errors_rel"] = list(plant.eigenvalue_errors)  # MATLAB has Inf
            with open(tmp, "wb") as handle:
                scipy.io.savemat(handle, {"A": plant.A, "B": plant.B, "C": plant.C,
                                          "D": plant.D, **cells, **meta},
                                 oned_as="column")
    return Path(path)


def read_npz(path: str | os.PathLike) -> dict:
    """Arrays and names of a ``.npz`` plant file (names as tuples of str)."""
    with np.load(path, allow_pickle=False) as data:
        out = {k: data[k] for k in data.files}
    for key in list(out):
        if key.endswith("_names") or key.endswith("_units"):
            out[key] = tuple(str(s) for s in out[key])
    return out
