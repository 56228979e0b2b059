"""Maneuvers behind ``flexsat simulate``: summaries, trajectory CSV and response plots."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

import amm
from amm.maneuvers import SpinUp, TorqueSlew
from amm.runs import SMALL_DEFLECTION_LIMIT
from amm.simulation import Trajectory, simulate
from compare.output.files import write_csv

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["run", "trajectory_rows", "response_figure", "write_trajectory_csv",
           "deflection_warnings", "SMALL_DEFLECTION_LIMIT"]

def deflection_warnings(trajectory: Trajectory, length_m: float) -> list[str]:
    """Warnings for a run whose tip leaves small-deflection theory (|v(L)| > 0.3 L)."""
    if trajectory.tip_deflection_m.size == 0:
        return []
    peak = float(np.max(np.abs(trajectory.tip_deflection_m)))
    if not peak > SMALL_DEFLECTION_LIMIT * length_m:
        return []
    return [f"peak tip deflection {peak:.3g} m is {peak / length_m:.2g} L, beyond "
            f"{SMALL_DEFLECTION_LIMIT:g} L: small-deflection beam theory does not hold there, "
            "take the response as qualitative"]


COMMON_SAMPLES = 100
"""Sample times a printed run must share with the selector's for its integrator error to be
measured (a maximum over fewer would miss the peaks)."""


def integrator_share(selected: dict, units: str,
                     trajectory: Trajectory) -> tuple[float | None, str | None]:
    """What the printed run's integrator adds to the selector's error estimate.

    The printed run is flown again with the integrator asked for and its default tolerances;
    the selector's run of the same model (``selected``: its ``value``, integrator tolerance
    tied to the tip tolerance) is far tighter, so their difference is the printed run's
    integrator error: the tip (m) at their common sample times, or the divergence time (s)
    when the estimate is on a divergence (``units``).

    Returns
    -------
    share : float or None
        The difference; None when it cannot be measured.
    warning : str or None
        Why not, or that the two runs end differently.
    """
    other = selected["summary"]
    if (other["status"] == "diverged") != (trajectory.status == "diverged"):
        return None, (f"this run ends {trajectory.status}, the selector's run of the same "
                      f"model {other['status']}: the integrator decides the answer; give "
                      "--atol-tip or another --integrator")
    if units.startswith("s"):
        return abs(float(trajectory.t_stop_s) - float(other["diverged_at_s"])), None
    t_sel = np.asarray(selected["t_s"])
    tip_sel = np.asarray(selected["tip_deflection_m"])
    index = np.searchsorted(t_sel, trajectory.t_s).clip(0, t_sel.size - 1)
    common = np.isclose(t_sel[index], trajectory.t_s, rtol=1e-12, atol=0.0)
    if np.count_nonzero(common) < COMMON_SAMPLES:
        return None, (f"the integrator's share of the error is not measured: --samples "
                      f"{trajectory.t_s.size} shares {np.count_nonzero(common)} sample times "
                      f"with the selector's {t_sel.size} (at least {COMMON_SAMPLES} needed; "
                      "1001, 501, 251 … share all of theirs)")
    return float(np.max(np.abs(trajectory.tip_deflection_m[common] - tip_sel[index[common]]))), \
        None


def run(satellite: amm.Satellite, maneuver: SpinUp | TorqueSlew, model: str, t_end_s: float,
        modes: int = 5, full: bool = False, integrator: str = "auto",
        samples: int = 1001, max_steps: int | None = None,
        cutoff_rad_s: float | None = None, progress=None) -> Trajectory:
    """One maneuver with the project's default tolerances (step budget, cutoff unless given);
    ``progress(t)`` is told the simulated time reached (see :func:`amm.simulation.simulate`)."""
    options: dict = {} if max_steps is None else {"max_steps": max_steps}
    if progress is not None:
        options["progress"] = progress
    if cutoff_rad_s is not None:
        options["residual_cutoff_rad_s"] = cutoff_rad_s
    return simulate(satellite, maneuver, model, t_end_s, modes=modes, full=full,
                    method=integrator, samples=samples, **options)


def trajectory_rows(trajectory: Trajectory) -> tuple[list[str], list[list[float]]]:
    """CSV header and rows at the dense-output sample times."""
    columns = {"t_s": trajectory.t_s, "theta_rad": trajectory.theta_rad,
               "omega_rad_s": trajectory.omega_rad_s,
               "tip_deflection_m": trajectory.tip_deflection_m}
    if trajectory.tip_axial_m is not None:
        columns["tip_axial_m"] = trajectory.tip_axial_m
    columns["energy_j"] = trajectory.energy_j
    columns["momentum_kg_m2_s"] = trajectory.momentum_kg_m2_s
    data = np.column_stack(list(columns.values()))
    return list(columns), data.tolist()


def write_trajectory_csv(path: str | os.PathLike, trajectory: Trajectory) -> None:
    """Write the trajectory CSV atomically."""
    header, rows = trajectory_rows(trajectory)
    write_csv(path, header, rows)


def _label(trajectory: Trajectory) -> str:
    text = trajectory.model.upper()
    if trajectory.status != "ok":
        text += f" ({trajectory.status} at {trajectory.t_stop_s:.1f} s)"
    return text


def response_figure(trajectories: list[Trajectory], title: str) -> Figure:
    """Tip deflection against time (paper Figs. 3–5) and the phase plane θ–θ̇ (Fig. 6)."""
    # matplotlib only when a plot is asked for: `simulate` without --plot does not pay its
    # import, nor print its warning when the home folder's cache cannot be written
    from matplotlib.figure import Figure

    figure = Figure(figsize=(11, 4.2))
    tip_axes, phase_axes = figure.subplots(1, 2)
    for trajectory, style in zip(trajectories, ["-", "--", ":"], strict=False):
        tip_axes.plot(trajectory.t_s, trajectory.tip_deflection_m, style, label=_label(trajectory))
        phase_axes.plot(trajectory.theta_rad, trajectory.omega_rad_s, style,
                        label=_label(trajectory))
    tip_axes.set_xlabel("time (s)")
    tip_axes.set_ylabel("tip deflection v(L) (m)")
    tip_axes.set_title(title)
    phase_axes.set_xlabel("hub angle θ (rad)")
    phase_axes.set_ylabel("hub rate θ̇ (rad/s)")
    phase_axes.set_title("phase plane of the hub")
    for axes in (tip_axes, phase_axes):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
    figure.tight_layout()
    return figure


def write_response_plot(path: str | os.PathLike, trajectories: list[Trajectory],
                        title: str) -> None:
    """Render :func:`response_figure` to PNG atomically."""
    from compare.output.plots import save_figure

    save_figure(response_figure(trajectories, title), path)
