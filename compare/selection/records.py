"""What a selected answer carries: its value, the estimated error and the model behind it."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["LeftOut", "ModelRecord", "Answer", "SelectionError", "ROUNDOFF_FLOOR",
           "EXIT_NOT_MET"]

EXIT_NOT_MET = 1
"""Exit status of a command whose tolerance no model within reach meets."""

ROUNDOFF_FLOOR = 1e-12
"""Relative error below which no estimate is claimed: the eigen-solvers' double-precision
floor (the assumed-mode Rayleigh quotients reach ~1e-15, the Hermite mesh ~1e-12)."""


class SelectionError(Exception):
    """No model within reach meets the tolerance; the message says why (exit status 1)."""


class RunFailedError(SelectionError):
    """A run the selection needed stopped before its end (its step budget used up, its step
    collapsed): not a tolerance out of reach, so the CLI does not say "cannot meet the
    tolerance" (exit status 1 all the same)."""


@dataclass(frozen=True)
class LeftOut:
    """A part of the physics not built, and why that was allowed.

    ``effect`` is the measured or bounded size of what leaving it out changes (in the units of
    the analysis' tolerance), None when leaving it out changes nothing by construction.
    """

    what: str
    effect: float | None
    justification: str

    def to_dict(self) -> dict:
        """JSON-ready fields."""
        return {"what": self.what, "effect": self.effect, "justification": self.justification}


@dataclass(frozen=True)
class ModelRecord:
    """The model an answer comes from.

    Attributes
    ----------
    route : str
        ``"amm"`` (assumed modes) or ``"fe"`` (finite elements).
    size : int
        n (assumed modes per field) or NE (elements).
    basis : str
        The functions the answer is expanded in.
    full : bool
        Axial field included (full model) or not (simplified).
    planes : tuple of str
        Bending planes built.
    dofs : tuple of str
        Degrees of freedom in the model.
    left_out : tuple of LeftOut
        What was not built and the bound that justified it.
    estimator : str
        How the estimated error was obtained.
    cost_s : float
        Wall time of the selection and the answer together (s).
    """

    route: str
    size: int
    basis: str
    full: bool
    planes: tuple[str, ...]
    dofs: tuple[str, ...]
    left_out: tuple[LeftOut, ...]
    estimator: str
    cost_s: float
    explicit: bool = False
    notes: tuple[str, ...] = field(default=())

    @property
    def size_name(self) -> str:
        """``"n"`` or ``"NE"``."""
        return "n" if self.route == "amm" else "NE"

    def label(self) -> str:
        """Short human label, e.g. ``amm n=12 simplified``."""
        return (f"{self.route} {self.size_name}={self.size} "
                f"{'full' if self.full else 'simplified'}")

    def to_dict(self) -> dict:
        """JSON-ready fields."""
        return {"route": self.route, self.size_name: self.size,
                "modes" if self.route == "amm" else "elements": self.size,
                "basis": self.basis, "full": self.full,
                "formulation": "full" if self.full else "simplified", "planes": list(self.planes),
                "dofs": list(self.dofs), "left_out": [x.to_dict() for x in self.left_out],
                "estimator": self.estimator, "cost_s": self.cost_s,
                "explicit": self.explicit, "notes": list(self.notes)}


@dataclass(frozen=True)
class Answer:
    """One answered quantity.

    ``estimated_error`` bounds the discretization error (relative for spectra, metres for
    tip deflections); ``budget`` adds what was left out, so ``total_error`` is the estimate
    against the physics the scene describes. A budget entry of None is a part that could not
    be measured: ``total_error`` then counts the rest, and the answer is not ``met``, whatever
    the total. ``met`` says whether it is within ``tolerance``.
    """

    kind: str
    value: dict
    estimated_error: float | None
    tolerance: float
    units: str
    model: ModelRecord
    budget: dict = field(default_factory=dict)
    results: tuple = field(default=(), compare=False, repr=False)
    """The route's own result objects behind ``value`` (one per speed), so a command can
    format them without solving again; not serialized."""
    solves: tuple = field(default=(), compare=False, repr=False)
    """The mesh route's other solves of the answered model at these speeds (its Richardson
    checks, the meshes of its refinement), one per speed and mesh, so a command can use them
    without solving again (``flexsat modes``' shape estimate); not serialized."""

    @property
    def total_error(self) -> float | None:
        """Discretization estimate plus the effects left out."""
        if self.estimated_error is None:
            return None
        return self.estimated_error + sum(v for v in self.budget.values() if v is not None)

    @property
    def unmeasured(self) -> tuple[str, ...]:
        """Parts of the budget that could not be measured."""
        return tuple(k for k, v in self.budget.items() if v is None)

    @property
    def met(self) -> bool:
        """Whether the total estimate is within the tolerance, every part of it measured."""
        return bool(self.total_error is not None and not self.unmeasured
                    and self.total_error <= self.tolerance)

    def to_dict(self) -> dict:
        """JSON-ready fields."""
        return {"kind": self.kind, **self.value, "estimated_error": self.estimated_error,
                "error_units": self.units, "tolerance": self.tolerance,
                "error_budget": {"discretization": self.estimated_error, **self.budget},
                "total_estimated_error": self.total_error, "met": self.met,
                "model": self.model.to_dict()}
