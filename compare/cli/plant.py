"""``flexsat linearize``: the linear plant (state space) about steady spin, written to a file."""

from __future__ import annotations

import argparse

from compare.cli.common import UsageError, default, integer, only_for, real, scene_of

__all__ = ["register"]

_MODELS = ["natural", "tlam", "foam"]


def _numbers(text: str, flag: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise UsageError(f"flexsat: error: {flag} must be a number or a comma-separated list "
                         f"of numbers, got {text!r}") from None


def _summary(plant, path) -> str:
    from compare.output.digits import significant_digits

    lines = [f"{plant.route.upper()} {plant.model} plant, plane {plant.plane}, "
             f"{'full' if plant.full else 'simplified'} model, Ω0 = {plant.omega0_rad_s:g} "
             f"rad/s: {len(plant.state_names)} states, input hub_torque (N*m), outputs "
             + ", ".join(f"{n} ({u})" for n, u in zip(plant.output_names, plant.output_units,
                                                     strict=True)),
             plant.verdict,
             f"accuracy: {plant.accuracy}",
             f"{'mode':>4}  {'omega^2 (rad^2/s^2)':>20}  {'f (Hz)':>12}  {'zeta':>6}  "
             f"{'est. rel. error':>15}"]
    for k, (lam, f, z, e) in enumerate(zip(plant.elastic_eigenvalues_rad2_s2,
                                           plant.elastic_frequencies_hz, plant.damping,
                                           plant.eigenvalue_errors, strict=True), start=1):
        # the digits each estimate needs (6 hid a 9e-11 estimate under 5e-7 of rounding)
        d = significant_digits(e if e != float("inf") else None)
        freq = f"{f:12.{d}g}" if f is not None else f"{'divergent':>12}"
        error = f"{e:15.1e}" if e != float("inf") else f"{'unresolved':>15}"
        lam_digits = significant_digits(None if e == float("inf") else 2.0 * e, minimum=10)
        lines.append(f"{k:>4}  {lam:20.{lam_digits}g}  {freq}  {z:6.3g}  {error}")
    errors = plant.dc_gain_errors or {}

    def gain(name, value):
        if value is None:
            return f"{name} unbounded"
        if name in errors and errors[name] is None:
            return f"{name} 0 (no elastic static response)"
        estimate = errors.get(name)
        if estimate is None:
            return f"{name} {value:.6g} (accuracy not estimated)"
        return (f"{name} {value:.{significant_digits(estimate)}g} (est. rel. error "
                f"{estimate:.1e})")

    gains = ", ".join(gain(k, v) for k, v in plant.dc_gain().items())
    lines.append(f"DC gain per N*m, rigid-body mode removed: {gains}")
    lines.append(f"wrote {path}")
    return "\n".join(lines)


def _linearize(args: argparse.Namespace) -> str:
    from compare.cli.common import MAX_MODES, check_size
    from compare.output.files import check_destinations
    from compare.plant import linearize_amm, linearize_fe
    from compare.plant.files import check_plant_path, write_plant
    from compare.scenes.beam_scene import amm_satellite, fe_beam
    from compare.scenes.scales import check_spin

    try:
        check_plant_path(args.out)
    except ValueError as exc:
        raise UsageError(f"flexsat: error: {exc}") from None
    check_destinations({"--out": args.out})
    check_size("--modes", args.modes, 1, MAX_MODES)
    if args.elements is not None:
        from fem_beam.operators import MAX_ELEMENTS

        check_size("--elements", args.elements, 1, MAX_ELEMENTS, " (the verified mesh limit)")
    only_for(args, "fe", {"--elements": args.elements})
    damping = _numbers(args.damping, "--damping") if args.damping is not None else [0.0]
    outputs = None if args.outputs is None else [o.strip() for o in args.outputs.split(",")]
    modes = default(args.modes, 5)
    scene = scene_of(args)
    check_spin(scene, args.omega, "--omega")
    if args.method == "amm":
        plant = linearize_amm(amm_satellite(scene, args.plane), args.omega, args.model,
                              modes=modes, full=args.full, damping=damping, outputs=outputs,
                              axial_known=scene.axial_known)
    else:
        if scene.hub_inertia is None:
            raise UsageError("flexsat: error: the scene has no [hub] inertia, which the free "
                             "hub of the plant needs (kg·m², > 0)")
        plant = linearize_fe(fe_beam(scene, args.plane), scene.hub_inertia, args.omega,
                             args.model, modes=modes, elements=args.elements,
                             damping=damping, outputs=outputs, full=args.full)
    path = write_plant(plant, args.out)
    return _summary(plant, path)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``linearize`` to the ``flexsat`` sub-parsers."""
    p = sub.add_parser("linearize", help="linear plant (A, B, C, D) about steady spin, "
                       "hub free, torque input")
    p.add_argument("--method", choices=["amm", "fe"], default="amm",
                   help="route: amm (assumed modes, default) or fe (finite elements reduced "
                   "to their lowest free-hub modes; gyroscopic modes with --full)")
    p.add_argument("--scene", metavar="FILE.toml", help="scene file (default: the paper's "
                   "Table I); needs [hub] inertia")
    p.add_argument("--plane", choices=["in", "out"], help="bending plane, overrides the scene")
    p.add_argument("--model", choices=_MODELS, default="foam", help="spin terms (default foam)")
    p.add_argument("--omega", type=real, default=0.0, metavar="W",
                   help="steady spin Ω0 (rad/s, default 0); past a divergence the plant is "
                   "written and reported unstable")
    p.add_argument("--modes", type=integer, metavar="N",
                   help="amm: assumed modes per field; fe: elastic modes kept (default 5)")
    p.add_argument("--elements", type=integer, metavar="NE",
                   help="fe mesh size (default: converged to 1e-6 for the kept modes)")
    p.add_argument("--full", action="store_true",
                   help="full model with the axial field and Coriolis coupling")
    p.add_argument("--damping", metavar="Z",
                   help="modal damping ratio ζ in [0, 1): one value or one per mode, "
                   "comma-separated (default 0)")
    p.add_argument("--outputs", metavar="LIST",
                   help="comma-separated outputs among hub_angle, hub_rate, tip_deflection, "
                   "tip_axial (full), root_moment (default: the first three)")
    p.add_argument("--out", required=True, metavar="FILE.{npz,mat,json}",
                   help="plant file; the extension picks the format")
    p.set_defaults(run=_linearize)
