"""Report section for controller design: Bode plots of the plant and the tracked Campbell
diagram, as figures plus the data behind them (no pyplot, no global state)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from compare.plant import Plant, linearize_amm, linearize_fe
from compare.studies.campbell import CampbellData, amm_campbell, fe_campbell

__all__ = ["BodeData", "bode_data", "bode_figure", "PlantSection", "plant_section"]

_BODE_OUTPUTS = ("tip_deflection", "hub_angle")


@dataclass(frozen=True, eq=False)
class BodeData:
    """Frequency response of torque → each output.

    Attributes
    ----------
    omega_rad_s : ndarray
        Frequencies (rad/s), shape (F,).
    outputs, units : tuple of str
        Output names and units.
    magnitude : ndarray
        |G(iω)| (output unit per N·m), shape (outputs, F).
    phase_deg : ndarray
        Phase (degrees, unwrapped), shape (outputs, F).
    """

    omega_rad_s: np.ndarray
    outputs: tuple[str, ...]
    units: tuple[str, ...]
    magnitude: np.ndarray
    phase_deg: np.ndarray


def bode_data(plant: Plant, outputs: Sequence[str] = _BODE_OUTPUTS,
              omega_rad_s: np.ndarray | None = None) -> BodeData:
    """``G(iω)`` of torque → ``outputs``; default 800 frequencies spanning the poles.

    Parameters
    ----------
    plant : Plant
        The linear plant.
    outputs : sequence of str
        Output names of the plant.
    omega_rad_s : ndarray, optional
        Frequencies (rad/s), > 0.

    Returns
    -------
    BodeData
    """
    rows = [plant.output_index(name) for name in outputs]
    if omega_rad_s is None:
        poles = np.abs(plant.poles[np.abs(plant.poles) > 0])
        low, high = poles.min() / 10.0, poles.max() * 3.0
        omega_rad_s = np.geomspace(low, high, 800)
    omega = np.asarray(omega_rad_s, dtype=float)
    response = plant.frequency_response(omega)[rows]
    return BodeData(omega_rad_s=omega, outputs=tuple(outputs),
                    units=tuple(plant.output_units[r] for r in rows),
                    magnitude=np.abs(response),
                    phase_deg=np.degrees(np.unwrap(np.angle(response), axis=1)))


def bode_figure(plants: Sequence[tuple[str, Plant]],
                outputs: Sequence[str] = _BODE_OUTPUTS) -> tuple[Figure, dict[str, BodeData]]:
    """Bode plots (magnitude, phase) of torque → each output, one line style per plant.

    Parameters
    ----------
    plants : sequence of (label, Plant)
        Plants to overlay (e.g. the AMM and FE plants of one scene).
    outputs : sequence of str
        Outputs, one column of the figure each.

    Returns
    -------
    figure : matplotlib.figure.Figure
    data : dict
        Label → :class:`BodeData` (what is drawn).
    """
    figure = Figure(figsize=(11, 6), layout="constrained")
    axes = figure.subplots(2, len(outputs), squeeze=False, sharex="col")
    data = {}
    common = None
    for label, plant in plants:
        if common is None:
            common = bode_data(plant, outputs).omega_rad_s
        data[label] = bode_data(plant, outputs, common)
    for (label, _), style in zip(plants, ["-", "--", "-.", ":"], strict=False):
        d = data[label]
        for j, (name, unit) in enumerate(zip(d.outputs, d.units, strict=True)):
            hz = d.omega_rad_s / (2 * math.pi)
            axes[0, j].loglog(hz, d.magnitude[j], style, lw=1.2, label=label)
            axes[1, j].semilogx(hz, d.phase_deg[j], style, lw=1.2, label=label)
            axes[0, j].set_title(f"hub torque → {name.replace('_', ' ')}")
            axes[0, j].set_ylabel(f"|G| ({unit} per N·m)")
            axes[1, j].set_ylabel("phase (deg)")
            axes[1, j].set_xlabel("frequency (Hz)")
    for ax in axes.ravel():
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7)
    return figure, data


@dataclass(frozen=True, eq=False)
class PlantSection:
    """What the report gets: figures by file name, Markdown lines, JSON payload."""

    figures: dict[str, Figure]
    lines: list[str]
    payload: dict


def plant_section(quick: bool = False, omega0_rad_s: float = 1.0,
                  damping: float = 0.005) -> PlantSection:
    """Bode plots of the AMM and FE plants at Ω0 and the tracked Campbell diagram.

    Parameters
    ----------
    quick : bool
        Fewer Campbell speeds.
    omega0_rad_s : float
        Steady spin of the plants (rad/s).
    damping : float
        Modal damping ratio of every elastic mode (keeps the resonance peaks finite).

    Returns
    -------
    PlantSection
    """
    import amm
    import fem_beam

    sat, beam = amm.PAPER_SATELLITE, fem_beam.PAPER_BEAM
    outputs = ("hub_angle", "hub_rate", "tip_deflection", "root_moment")
    am = linearize_amm(sat, omega0_rad_s, "foam", modes=5, damping=damping, outputs=outputs)
    fe = linearize_fe(beam, sat.hub_inertia, omega0_rad_s, "foam", modes=5, damping=damping,
                      outputs=outputs)
    bode, data = bode_figure([("AMM n = 5", am), (f"FE NE = {fe.elements}, 5 modes", fe)])
    speeds = np.linspace(0.0, 20.0, 21 if quick else 81)
    tracked: list[CampbellData] = [
        fe_campbell(beam, "foam", speeds, 5, per_rev=(1, 2, 3)),
        amm_campbell(sat, "foam", speeds, 5, modes=10, per_rev=(1, 2, 3))]
    from compare.output.campbell_plot import tracked_campbell_figure

    campbell = tracked_campbell_figure(tracked, per_rev=(1, 2, 3),
                                       title="Campbell diagram, FOAM, in plane (tracked by MAC)")
    fe_poles = np.sort(np.abs(fe.poles.imag[fe.poles.imag > 0]))
    am_poles = np.sort(np.abs(am.poles.imag[am.poles.imag > 0]))
    gains = {"amm": am.dc_gain(), "fe": fe.dc_gain()}
    ratios = [abs(a - f) / f / (ea + ef) for a, f, ea, ef in zip(
        am_poles, fe_poles, am.eigenvalue_errors, fe.eigenvalue_errors, strict=True)]
    lines = ["## The plant for controller design", "",
             f"Free hub, linearized about Ω0 = {omega0_rad_s:g} rad/s (FOAM), input hub torque, "
             f"modal damping ζ = {damping:g}; AMM with n = 5, FE reduced to its 5 lowest "
             "free-hub modes (`flexsat linearize`).", "",
             "![Bode plots](bode.png)", "",
             "Each pole's estimated error is that of its undamped frequency (`flexsat "
             "linearize`: AMM against 2n and 4n modes, the tail of the gaps summed; FE by "
             "Richardson in NE plus round-off); the "
             f"difference of the two routes is {min(ratios):.2f}–{max(ratios):.2f} times the "
             "sum of the two estimates.", "",
             "| mode | AMM pole Im s (rad/s) | AMM est. error | FE pole Im s (rad/s) | "
             "FE est. error | relative difference |",
             "|---:|---:|---:|---:|---:|---:|"]
    for k, (a, f, ea, ef) in enumerate(zip(am_poles, fe_poles, am.eigenvalue_errors,
                                           fe.eigenvalue_errors, strict=True), start=1):
        lines.append(f"| {k} | {a:.8g} | {ea:.1e} | {f:.8g} | {ef:.1e} | "
                     f"{abs(a - f) / f:.1e} |")
    gain_errors = {"amm": am.dc_gain_errors or {}, "fe": fe.dc_gain_errors or {}}
    tip = {route: (gains[route]["tip_deflection"],
                   gain_errors[route].get("tip_deflection")) for route in gains}

    def tip_text(route: str) -> str:
        value, error = tip[route]
        return f"{value:.8g} m" + ("" if error is None else f" (est. rel. error {error:.1e})")

    lines += ["", "DC gain with the rigid-body mode removed (per N·m): tip deflection "
              f"AMM {tip_text('amm')}, FE {tip_text('fe')} (the AMM gain from its richer "
              "bases, the FE one the dropped modes' share plus the mesh error); the hub angle "
              "rides on the rigid-body term 1/(J s²), J = "
              f"{am.rigid_inertia_kg_m2:.6g} kg·m².", "",
              "![Tracked Campbell diagram](campbell_tracked.png)", "",
              "Per-rev crossings (FE): " + "; ".join(
                  f"{c.order}P × mode {c.mode} at {c.omega_rad_s:.4g} rad/s, "
                  f"{c.frequency_hz:.4g} Hz" for c in tracked[0].crossings) + ".", ""]
    payload = {
        "omega0_rad_s": omega0_rad_s, "damping": damping,
        "amm_frequencies_rad_s": [float(v) for v in am_poles],
        "fe_frequencies_rad_s": [float(v) for v in fe_poles],
        "amm_estimated_errors_rel": list(am.eigenvalue_errors),
        "fe_estimated_errors_rel": list(fe.eigenvalue_errors),
        "dc_gain": gains,
        "dc_gain_errors_rel": gain_errors,
        "crossings_fe": [{"order": c.order, "mode": c.mode, "omega_rad_s": c.omega_rad_s,
                          "frequency_hz": c.frequency_hz} for c in tracked[0].crossings],
        "bode": {label: {"omega_rad_s": d.omega_rad_s.tolist(),
                         **{f"{o}_magnitude": d.magnitude[i].tolist()
                            for i, o in enumerate(d.outputs)}}
                 for label, d in data.items()},
    }
    return PlantSection(figures={"bode.png": bode, "campbell_tracked.png": campbell},
                        lines=lines, payload=payload)
