"""The linear plant of the spinning satellite for controller design (``flexsat linearize``).

Assembly from either route lives here, where ``amm`` and ``fem_beam`` meet; see
``docs/guide/linearize.md``.
"""

from compare.plant.fe_plant import linearize_fe
from compare.plant.plant import (
    DEFAULT_OUTPUTS,
    OUTPUTS,
    Plant,
    linearize_amm,
)

__all__ = ["DEFAULT_OUTPUTS", "OUTPUTS", "Plant", "linearize_amm", "linearize_fe"]
