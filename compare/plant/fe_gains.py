"""How accurate the simplified FE plant's DC gains are.

The plant keeps its ``--modes`` lowest elastic modes, so its static gain misses the dropped
modes' share; and the mesh has its own error. Both are measured, as for the FE full plant
(:mod:`compare.plant.fe_full_plant`, docs/guide/linearize.md): the dropped share against the
unreduced system on the same mesh (every mode's modal sum,
:func:`compare.plant.second_order.modal_sum_gain`), the unreduced gain's mesh error by
Richardson on the plant's two check meshes (orders h¹ … h⁴,
:data:`compare.plant.fe_full_plant.GAIN_ORDER_RANGE`), plus the round-off of the sums,
:data:`compare.plant.fe_full_plant.GAIN_ROUNDOFF_FACTOR` ε·NE⁴: the low modes' shapes come from
a dense solve whose error grows with the stiffness' condition (measured against the
assumed-mode plant on n = 80 at 1, 1.5 and 2.5 rad/s, NE = 104–400: at most 0.07 ε·NE⁴,
3.4e-7 of the hub-angle gain at NE = 400, far above the poles' 4 ε·NE², which is all the
Rayleigh quotients leave of it).
"""

from __future__ import annotations

import numpy as np

from compare.plant.second_order import SecondOrderSystem, modal_sum_gain
from compare.selection.richardson import coarse_then_fine

__all__ = ["fe_gain_errors"]


def fe_gain_errors(systems: list[SecondOrderSystem], elastic: list, modes: int,
                   elements: int, meshes: tuple[int, int], names: tuple[str, ...]
                   ) -> tuple[dict[str, float | None], float | None]:
    """Each output's estimated relative DC-gain error, and the worst dropped-mode share.

    Parameters
    ----------
    systems : list of SecondOrderSystem
        The plant's system on ``elements`` elements, then on the two check meshes.
    elastic : list
        :func:`compare.plant.second_order.elastic_modes` of each system (solved once by the
        caller, which needs them for the poles too).
    modes : int
        Elastic modes the plant keeps.
    elements : int
        The plant's mesh.
    meshes : (int, int)
        The check meshes, in the order of ``systems[1:]``.
    names : tuple of str
        Output names.

    Returns
    -------
    errors : dict
        Output → relative error; None for an output with no elastic static response (zero
        on every mesh: the hub rate).
    truncation : float or None
        The largest dropped-mode share among the others (None if there are none).
    """
    from compare.plant.fe_full_plant import (
        GAIN_ROUNDOFF_FACTOR,
        gain_mesh_error,
        relative_gain_errors,
    )

    kept = modal_sum_gain(systems[0], modes, elastic=elastic[0])
    unreduced = [modal_sum_gain(s, elastic=e) for s, e in zip(systems, elastic, strict=True)]
    truncation = relative_gain_errors(kept, unreduced[0])
    gap = relative_gain_errors(*coarse_then_fine(unreduced[0], unreduced[1], elements,
                                                 meshes[0]))
    gap_next = relative_gain_errors(*coarse_then_fine(unreduced[1], unreduced[2], *meshes))
    finite = np.isfinite(gap) & np.isfinite(gap_next)
    mesh = np.where(finite, gain_mesh_error(elements, meshes, np.where(finite, gap, 1.0),
                                            np.where(finite, gap_next, 1.0)), np.inf)
    roundoff = GAIN_ROUNDOFF_FACTOR * np.finfo(float).eps * float(elements) ** 4
    structural = {name for k, name in enumerate(names) if all(u[k] == 0.0 for u in unreduced)}
    errors = {name: (None if name in structural else
                     float(truncation[k] + mesh[k] + roundoff))
              for k, name in enumerate(names)}
    shares = [float(truncation[k]) for k, name in enumerate(names) if name not in structural]
    return errors, (max(shares) if shares else None)
