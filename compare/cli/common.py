"""What every ``flexsat`` command shares: the refusal type, the parser class, scene lookup,
and the spectral commands' options and accuracy line.

Importing this module is cheap (no numerical package): the parser and ``--help`` never pay
for scipy, scikit-fem, numba or matplotlib.
"""

from __future__ import annotations

import argparse
import math
import re
import sys

from compare.errors import NumericalFailure, UsageError

__all__ = ["EXIT_FAILURE", "EXIT_USAGE", "EXIT_INTERRUPT", "EXIT_INTERRUPTED", "UsageError",
           "NumericalFailure", "RunFailure", "MODELS",
           "Parser", "scene_of", "only_for", "default", "check_size", "real", "MAX_MODES",
           "MAX_FE_COUNT", "MAX_POINTS", "MAX_SAMPLES", "check_route_sizes", "check_amm_count",
           "full_option", "checked_rtol", "rtol_option", "spin_checked", "accuracy_line",
           "advice"]

EXIT_FAILURE = 1  # a computation that failed numerically (not a refused request)
EXIT_USAGE = 2
EXIT_INTERRUPT = EXIT_INTERRUPTED = 130  # Ctrl-C, as shells report SIGINT

# argparse takes "-inf", "-1e5" or "-nan" for options because its own pattern only knows
# "-12" and "-1.5"; every float() spelling counts as a value here (flexsat has no option
# that looks like a number, so nothing is lost), and so does a list or range that starts
# with one ("--speeds -2:2:5", "--speeds -2,2": else "expected one argument")
_NUMBER = r"(\d+\.?\d*(e[-+]?\d+)?|\.\d+(e[-+]?\d+)?|inf|infinity|nan)"
_NEGATIVE_NUMBER = re.compile(rf"^-{_NUMBER}([,:][-+]?{_NUMBER})*$", re.IGNORECASE)


class RunFailure(NumericalFailure):
    """A run that failed numerically (step budget, step size underflow); printed as is."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, with no usage block, and which reads
    every negative number (``-inf``, ``-1e5``) as a value."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> None:
        raise UsageError(f"{self.prog}: error: {message}")

    def _print_message(self, message: str, file=None) -> None:
        # argparse drops a failed write of --help (stdout full, closed): raised here, so
        # that `flexsat --help > /dev/full` fails as every command's output does
        if message:
            (file or sys.stderr).write(message)


def real(text: str) -> float:
    """An option's float value; NaN and infinities are refused naming the option, and so is
    Python's digit grouping (``float("1_0")`` is 10: a typo would run another case)."""
    try:
        if "_" in text:
            raise ValueError(text)
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def integer(text: str) -> int:
    """An option's integer value; digit grouping (``int("1_0")`` is 10) is refused."""
    try:
        if "_" in text:
            raise ValueError(text)
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


MODELS = ["natural", "tlam", "foam"]
"""The spin models a spectral command takes (``--model``)."""

# What the machine can do: each bound is where the run would exhaust memory (samples,
# points) or the size where the route stops being verified (elements, modes, count).
MAX_MODES = 200
MAX_FE_COUNT = 100
MAX_POINTS = 100_000
MAX_SAMPLES = 1_000_000


def check_size(flag: str, value: int | None, low: int, high: int, why: str = "") -> None:
    """Refuse a size option outside [low, high] (the range says what the machine can do)."""
    if value is not None and not low <= value <= high:
        raise UsageError(f"{flag} must be in [{low}, {high}]{why}, got {value}")


def scene_of(args: argparse.Namespace):
    """The scene named by ``--scene``, or the paper's satellite; ``--full`` on a scene that
    gives no axial stiffness is refused here, for every command alike."""
    from compare.scenes.beam_scene import PAPER_SCENE, load_scene

    if args.scene == "":  # not the paper's satellite in silence: the user named a file
        raise UsageError("flexsat: error: --scene needs a file name, got ''")
    scene = load_scene(args.scene) if args.scene else PAPER_SCENE
    if getattr(args, "full", False) and not scene.axial_known:
        raise UsageError(f"flexsat: error: --full needs the beam's axial stiffness, which "
                         f"{args.scene} does not give ([beam] axial_stiffness_n, or an "
                         "axial_stiffness_n column in its sections)")
    return scene


def default(value, fallback):
    """``fallback`` when an option was not given."""
    return fallback if value is None else value


def only_for(args: argparse.Namespace, method: str, options: dict[str, object]) -> None:
    """Refuse options that belong to the other route rather than silently ignoring them."""
    for flag, value in options.items():
        given = value is not None and value is not False
        if given and args.method != method:
            raise UsageError(f"flexsat: error: {flag} applies to --method {method} only")


def route_options(parser: argparse.ArgumentParser, elements: bool = True,
                  methods: tuple[str, ...] = ("fe",)) -> None:
    """``--method``, ``--scene``, ``--plane`` and (FE) ``--elements``."""
    parser.add_argument("--method", choices=list(methods), default="fe",
                        help="computation route: fe (finite elements, default)"
                        + (" or amm (assumed modes)" if "amm" in methods else ""))
    parser.add_argument("--scene", metavar="FILE.toml",
                        help="scene file (default: the paper's Table I)")
    parser.add_argument("--plane", choices=["in", "out"],
                        help="bending plane, overrides the scene (default in)")
    if elements:
        parser.add_argument("--elements", type=integer, metavar="NE",
                            help="mesh size (default: the smallest meeting --rtol)")


def amm_options(parser: argparse.ArgumentParser, hub: bool) -> None:
    """``--modes`` and, where it applies, ``--hub`` and ``--full``."""
    parser.add_argument("--modes", type=integer, metavar="N",
                        help="assumed modes per field, amm only (default: fewest meeting --rtol)")
    if hub:
        parser.add_argument("--hub", choices=["prescribed", "free"],
                            help="hub rotation prescribed (default) or free (fe: simplified "
                            "model, uniform beams with a point tip mass)")
        full_option(parser, "both routes")


def full_option(parser: argparse.ArgumentParser, routes: str = "fe",
                measured: bool = True) -> None:
    """``--full`` / ``--simplified``: with the axial field and Coriolis coupling, or without.

    Neither leaves ``args.full`` at None: the command includes the axial field when its
    measured effect exceeds the tolerance (``measured``), as ``flexsat run`` does.
    """
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--full", dest="full", action="store_const", const=True, default=None,
                       help=f"full model with the axial field and Coriolis coupling ({routes})"
                       + ("; default: included when its measured effect exceeds the "
                          "tolerance" if measured else ""))
    group.add_argument("--simplified", dest="full", action="store_const", const=False,
                       help="inextensible beam, axial field left out"
                       + (" (its measured effect is still reported and counted in the "
                          "total error)" if measured else ""))


def check_route_sizes(args: argparse.Namespace) -> None:
    """Bound ``--elements``, ``--modes`` and ``--count`` of a spectral command."""
    if getattr(args, "elements", None) is not None:
        # only then: the assumed-mode commands must not pay for scikit-fem at start-up
        from fem_beam.operators import MAX_ELEMENTS

        check_size("--elements", args.elements, 1, MAX_ELEMENTS, " (the verified mesh limit)")
    check_size("--modes", getattr(args, "modes", None), 1, MAX_MODES)
    if getattr(args, "method", "fe") == "fe":
        check_size("--count", getattr(args, "count", None), 1, MAX_FE_COUNT)
    elif getattr(args, "count", None) is not None:
        check_amm_count(args.count, getattr(args, "modes", None) is not None)


def check_amm_count(count: int, explicit_modes: bool, flag: str = "--count") -> None:
    """Bound an assumed-mode ``--count``: the selection climbs to n = 32 from n = count (a
    larger count was "no model meets rtol: n = 32 does not reach", as if it were the
    tolerance); an explicit basis of N modes holds at most 2N elastic modes."""
    from compare.selection.spectral import EXPLICIT_MODES
    from compare.selection.spectral import MAX_MODES as SELECTED_MODES

    if count < 1:
        raise UsageError(f"{flag} must be >= 1, got {count}")
    if not explicit_modes and count > SELECTED_MODES:
        raise UsageError(f"{flag} must be in [1, {SELECTED_MODES}] when the assumed modes are "
                         f"chosen (at most n = {SELECTED_MODES}); for more give --modes N "
                         f"(up to {EXPLICIT_MODES}), got {count}")
    check_size(flag, count, 1, 2 * EXPLICIT_MODES)


def checked_rtol(args: argparse.Namespace) -> float | None:
    """``--rtol`` checked against the range the selector can deliver."""
    from compare.scenes.parse import RTOL_RANGE

    low, high = RTOL_RANGE
    if args.rtol is not None and not low <= args.rtol <= high:
        raise UsageError(f"flexsat: error: --rtol must be in [{low:g}, {high:g}], "
                         f"got {args.rtol!r}")
    return args.rtol


def rtol_option(parser: argparse.ArgumentParser) -> None:
    """``--rtol``, the tolerance the selection chooses the model for."""
    parser.add_argument("--rtol", type=real, metavar="R",
                        help="relative tolerance the chosen model must meet (default 1e-6); "
                        "explicit --modes/--elements win and are still estimated")


def spin_checked(args: argparse.Namespace, omega: float, flag: str):
    """The scene, after refusing a spin beyond what the beam's scales allow."""
    from compare.scenes.scales import check_spin

    scene = scene_of(args)
    check_spin(scene, omega, flag)
    return scene


def accuracy_line(payload: dict) -> str:
    """The line under a spectral answer: its estimated error against the tolerance, the
    model chosen or given, why the axial field was included, and what a missed budget needs."""
    record = payload["model_record"]
    left = [x for x in record["left_out"] if x["effect"] is not None]
    extra = "".join(f", {x['what']} left out ({x['effect']:.1e})" for x in left)
    line = (f"estimated error {payload['estimated_error']:.1e} ({payload['error_units']}, "
            f"tolerance {payload['tolerance']:.1e}{extra}); "
            f"{'explicit' if record['explicit'] else 'chosen'} model {record['route']} "
            f"{'n' if record['route'] == 'amm' else 'NE'} = "
            f"{record.get('n', record.get('NE'))}")
    # the user did not ask for the full model: say why it was built
    line += "".join(f"\n{note}" for note in record["notes"]
                    if note.startswith("axial field included"))
    if not payload["met"]:
        unmeasured = [k for k, v in payload["error_budget"].items() if v is None]
        total, tolerance = payload["total_estimated_error"], payload["tolerance"]
        if total is not None and total <= tolerance and unmeasured:
            line += (f"\nNOT MET: {', '.join(unmeasured)} not measured (the rest totals "
                     f"{total:.1e} <= {tolerance:.1e})")
        else:
            line += (f"\nNOT MET: total estimated error {total:.1e} > {tolerance:.1e}"
                     + advice(payload["error_budget"], record["explicit"], record["route"]))
    return line


def advice(budget: dict, explicit: bool, route: str) -> str:
    """What to change, for the largest part of a missed error budget ('' when unknown)."""
    parts = {k: v for k, v in budget.items() if v is not None}
    largest = max(parts, key=parts.get) if parts else None
    if largest == "axial_field":
        return " (the simplified model leaves out the axial field: drop --simplified)"
    if largest == "discretization" and explicit:
        flag = "--modes" if route == "amm" else "--elements"
        return f" (too coarse a model: drop {flag} and the tolerance chooses it, or give more)"
    return ""
