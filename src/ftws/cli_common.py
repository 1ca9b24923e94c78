"""What the ``ftws`` subcommands share: robot and search options, their parsing, the progress bar.

:mod:`ftws.cli` (``compute``, ``optimize``, ``sweep``), :mod:`ftws.task_cli`
(``task check``, ``task design``) and :mod:`ftws.atlas_cli` (``atlas``) build
their parsers from these, so an option
reads and checks the same everywhere. Parsing turns tokens into the values the
core takes (degrees stay degrees: the command line is a user-facing edge); the
range checks are the core's, whose ``ValueError`` the command line prints as
one line ``ftws: error: ...`` with exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from .names import JOINTS, N_JOINTS
from .objectives import OBJECTIVES
from .optimizer import DEFAULT_MAXITER, DEFAULT_POLISH_EVALS, DEFAULT_POPSIZE
from .probabilities import failure_weights

__all__ = [
    "ProgressBar",
    "add_effort_arguments",
    "add_limit_arguments",
    "add_objective_arguments",
    "add_probability_arguments",
    "add_robot_arguments",
    "add_search_arguments",
    "artificial_from_args",
    "fixed_from_tokens",
    "limits_lines",
    "objective_kwargs",
    "physical_from_tokens",
    "probability_kwargs",
    "progress_bar",
    "search_kwargs",
    "write_bytes",
]

PROG = "ftws"
_FREE_JOINT = "none"


def physical_from_tokens(tokens: Sequence[str] | None) -> list[tuple[float, float] | None] | None:
    """Parse ``--physical`` tokens: per joint two numbers (degrees) or the word ``none``.

    Parameters
    ----------
    tokens : sequence of str, or None
        For example ``["none", "-170", "170", "none"]``. ``None`` (the option
        was not given) means no physical limits.

    Returns
    -------
    list of 3 (pair or None), or None
        One ``(lo, hi)`` pair in degrees per joint, ``None`` for a free joint.
        Range checks (``lo <= hi`` and so on) are left to :func:`ftws.compute`.

    Raises
    ------
    ValueError
        For a token that is neither a number nor ``none``, a joint with one
        number only, or a number of joints other than 3.

    Examples
    --------
    >>> physical_from_tokens(["none", "-170", "170", "none"])
    [None, (-170.0, 170.0), None]
    >>> physical_from_tokens(["none", "5"])
    Traceback (most recent call last):
    ...
    ValueError: --physical: joint 2 needs two numbers (lo hi) or 'none', got only '5' in 'none 5'
    """
    if tokens is None:
        return None
    text = " ".join(tokens)
    joints: list[tuple[float, float] | None] = []
    k = 0
    while k < len(tokens):
        token = tokens[k]
        if token.lower() == _FREE_JOINT:
            joints.append(None)
            k += 1
            continue
        pair = []
        for offset in (0, 1):
            if k + offset >= len(tokens):
                raise ValueError(
                    f"--physical: joint {len(joints) + 1} needs two numbers (lo hi) or "
                    f"'none', got only {token!r} in {text!r}"
                )
            item = tokens[k + offset]
            try:
                pair.append(float(item))
            except ValueError:
                raise ValueError(
                    f"--physical: expected a number or 'none' for joint {len(joints) + 1}, "
                    f"got {item!r} in {text!r}"
                ) from None
        joints.append((pair[0], pair[1]))
        k += 2
    if len(joints) != N_JOINTS:
        raise ValueError(
            f"--physical must describe {N_JOINTS} joints (two numbers or 'none' each), "
            f"got {len(joints)} in {text!r}"
        )
    return joints


def write_bytes(data: bytes, target: str, option: str) -> str | None:
    """Write a file; return an error line (exit status 1) instead of raising.

    Examples
    --------
    >>> write_bytes(b"x", "/nonexistent-dir/f.png", "--png")[:47]
    "ftws: error: cannot write --png file '/nonexist"
    """
    try:
        Path(target).write_bytes(data)
    except OSError as exc:
        return f"{PROG}: error: cannot write {option} file {target!r}: {exc}"
    return None


def add_robot_arguments(parser: argparse.ArgumentParser, *, artificial: bool) -> None:
    """Add ``--links``, ``--artificial`` (if asked), ``--physical`` and ``--failures``."""
    parser.add_argument(
        "--links",
        nargs=N_JOINTS,
        type=float,
        required=True,
        metavar=("L1", "L2", "L3"),
        help="link lengths, positive",
    )
    if artificial:
        parser.add_argument(
            "--artificial",
            nargs=2 * N_JOINTS,
            type=float,
            required=True,
            metavar=("LO1", "HI1", "LO2", "HI2", "LO3", "HI3"),
            help="artificial joint limits in degrees, lo hi per joint",
        )
    add_limit_arguments(parser)


def add_limit_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--physical`` and ``--failures`` (for commands that choose the links themselves)."""
    parser.add_argument(
        "--physical",
        nargs="+",
        metavar="LIMIT",
        help="physical joint limits in degrees: per joint 'lo hi' or 'none' for a free "
        "joint, e.g. --physical none -170 170 none (default: all joints free)",
    )
    parser.add_argument(
        "--failures",
        nargs="+",
        type=int,
        default=list(JOINTS),
        metavar="JOINT",
        help="joints that may fail, from 1 2 3 (default: 1 2 3)",
    )


def limits_lines(artificial: Sequence[Sequence[float]]) -> list[str]:
    """A found design's artificial limits, a line per joint (``±h`` when symmetric), degrees.

    Examples
    --------
    >>> limits_lines([(-11, 11), (-100, 90), (0, 360)])
    ['  A1 = ±11.0000°', '  A2 = [-100.0000°, 90.0000°]', '  A3 = [0.0000°, 360.0000°]']
    """
    lines = []
    for k, (lo, hi) in enumerate(artificial):
        text = f"±{hi:.4f}°" if lo == -hi else f"[{lo:.4f}°, {hi:.4f}°]"
        lines.append(f"  A{k + 1} = {text}")
    return lines


def artificial_from_args(args: argparse.Namespace) -> list[list[float]]:
    """The ``--artificial`` numbers as one ``[lo, hi]`` pair per joint (degrees)."""
    return [args.artificial[2 * k : 2 * k + 2] for k in range(N_JOINTS)]


class ProgressBar:
    r"""A one-line text progress bar, redrawn in place with ``\r``.

    Parameters
    ----------
    stream : text stream
        Where to draw (``sys.stderr`` in the command line).
    width : int
        Number of cells of the bar.
    label : str
        What the best value is (``"WF"``, ``"expected area"``, ``"margin"``).

    Examples
    --------
    >>> import io
    >>> buffer = io.StringIO()
    >>> bar = ProgressBar(buffer, width=10)
    >>> bar(0.5, 1.234)
    >>> buffer.getvalue()
    '\r[#####     ]  50%  best WF 1.234'
    >>> bar.close()
    >>> buffer.getvalue()[-1]
    '\n'
    """

    def __init__(self, stream: TextIO, width: int = 30, label: str = "WF") -> None:
        self.stream = stream
        self.width = width
        self.label = label
        self._last = ""
        self._drawn = False

    def __call__(self, fraction: float, best_area: float) -> None:
        """Redraw the bar at ``fraction`` (0 to 1) with the best value so far."""
        fraction = min(max(float(fraction), 0.0), 1.0)
        filled = int(round(fraction * self.width))
        line = (
            f"[{'#' * filled}{' ' * (self.width - filled)}] {100 * fraction:3.0f}%  "
            f"best {self.label} {best_area:.4g}"
        )
        if line != self._last:
            self.stream.write("\r" + line)
            self.stream.flush()
            self._last = line
            self._drawn = True

    def close(self) -> None:
        """End the bar's line (only if something was drawn)."""
        if self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False


def fixed_from_tokens(
    groups: Sequence[Sequence[float]] | None, option: str
) -> dict[int, Sequence[float]]:
    """``{1: (-10.0, 10.0)}`` from ``--fix 1 -10 10`` (argparse gives ``[[1.0, -10.0, 10.0]]``).

    Examples
    --------
    >>> fixed_from_tokens([[1.0, -10.0, 10.0]], "--fix")
    {1: (-10.0, 10.0)}
    """
    out: dict[int, Sequence[float]] = {}
    for joint, lo, hi in groups or ():
        if joint not in JOINTS:
            raise ValueError(f"{option}: joint must be 1, 2 or 3, got {joint:g}")
        if int(joint) in out:
            raise ValueError(f"{option}: joint {int(joint)} is given twice")
        out[int(joint)] = (lo, hi)
    return out


def add_search_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of :func:`ftws.optimize`'s search (not the robot's, not the output's)."""
    parser.add_argument(
        "--asymmetric",
        action="store_true",
        help="search any (lo, hi) per joint instead of symmetric limits (-a, a)",
    )
    parser.add_argument(
        "--fix",
        nargs=3,
        type=float,
        action="append",
        metavar=("JOINT", "LO", "HI"),
        help="pin a joint's artificial limits in degrees (repeatable), e.g. --fix 1 -10 10",
    )
    parser.add_argument(
        "--bound",
        nargs=3,
        type=float,
        action="append",
        metavar=("JOINT", "LO", "HI"),
        help="search range of a joint in degrees (repeatable): of the half-width a "
        "(symmetric) or a box for (lo, hi) (--asymmetric)",
    )
    parser.add_argument(
        "--optimize-links",
        action="store_true",
        help="also search the link lengths, their sum held at --total-length",
    )
    parser.add_argument(
        "--total-length",
        type=float,
        metavar="T",
        help="sum of the link lengths with --optimize-links (default: sum of --links)",
    )
    add_effort_arguments(parser)


def add_effort_arguments(parser: argparse.ArgumentParser, each: str = "") -> None:
    """``--seed``, ``--maxiter``, ``--popsize``, ``--polish-evals`` of one search.

    ``each`` names what one search is for in the help (``" per cell"`` for the atlas).
    """
    parser.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    parser.add_argument(
        "--maxiter",
        type=int,
        default=DEFAULT_MAXITER,
        help=f"generations of differential evolution{each} (default: {DEFAULT_MAXITER})",
    )
    parser.add_argument(
        "--popsize",
        type=int,
        default=DEFAULT_POPSIZE,
        help=f"population per searched parameter (default: {DEFAULT_POPSIZE})",
    )
    parser.add_argument(
        "--polish-evals",
        type=int,
        default=DEFAULT_POLISH_EVALS,
        help=f"evaluations of the local polish{each} (default: {DEFAULT_POLISH_EVALS})",
    )


def search_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`ftws.optimize`'s search from :func:`add_search_arguments`."""
    bounds: dict[int | str, Sequence[float]] = {
        k: v for k, v in fixed_from_tokens(args.bound, "--bound").items()
    }
    return {
        "symmetric": not args.asymmetric,
        "fixed": fixed_from_tokens(args.fix, "--fix") or None,
        "optimize_links": args.optimize_links,
        "total_length": args.total_length,
        "seed": args.seed,
        "maxiter": args.maxiter,
        "popsize": args.popsize,
        "polish_evals": args.polish_evals,
        "bounds": bounds or None,
    }


def add_probability_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--failure-probability`` or ``--failure-rates`` with ``--mission-time``."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--failure-probability",
        nargs="+",
        type=float,
        metavar="P",
        help="probability that each joint fails, one value per joint in [0, 1] "
        "(e.g. 0.05 0.03 0.02)",
    )
    group.add_argument(
        "--failure-rates",
        nargs="+",
        type=float,
        metavar="RATE",
        help="failure rate of each joint (per unit of --mission-time), one per joint",
    )
    parser.add_argument(
        "--mission-time",
        type=float,
        metavar="T",
        help="mission length for --failure-rates: p_i = 1 - exp(-rate_i T)",
    )


def probability_kwargs(args: argparse.Namespace, failures: Sequence[int]) -> dict[str, Any]:
    """The probability options as keywords of :func:`ftws.tolerance.failure_weights`, checked.

    Returns ``{}`` when none was given. Bad values raise the core's
    ``ValueError`` (naming the field), prefixed with the option.

    Examples
    --------
    >>> ns = argparse.Namespace(failure_probability=[0.1, -0.2, 0.1], failure_rates=None,
    ...                         mission_time=None)
    >>> probability_kwargs(ns, (1, 2, 3))
    Traceback (most recent call last):
    ...
    ValueError: --failure-probability: failure_probability[1] (joint 2) must be >= 0, got -0.2
    """
    p, rates, t = args.failure_probability, args.failure_rates, args.mission_time
    if p is None and rates is None:
        if t is not None:
            raise ValueError("--mission-time goes with --failure-rates")
        return {}
    option = "--failure-probability" if p is not None else "--failure-rates"
    if p is not None and t is not None:
        raise ValueError("--mission-time goes with --failure-rates, not --failure-probability")
    kwargs = {"failure_probability": p, "failure_rates": rates, "mission_time": t}
    if rates is not None and t is None:
        raise ValueError("--failure-rates need --mission-time (p_i = 1 - exp(-rate_i T))")
    try:
        failure_weights(failures, **kwargs)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{option}: {exc}") from None
    return kwargs


def add_objective_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--objective`` and the probability options (``ftws optimize``, ``ftws atlas``)."""
    parser.add_argument(
        "--objective",
        choices=OBJECTIVES,
        default="WF",
        help="maximise WF's area (WF, the default) or the expected area that survives one "
        "failure (expected; needs --failure-probability or --failure-rates)",
    )
    add_probability_arguments(parser)


def objective_kwargs(args: argparse.Namespace, failures: Sequence[int]) -> dict[str, Any]:
    """``--objective`` and the probability options as keywords of :func:`ftws.optimize`, checked.

    Examples
    --------
    >>> ns = argparse.Namespace(objective="expected", failure_probability=None,
    ...                         failure_rates=None, mission_time=None)
    >>> objective_kwargs(ns, (1, 2, 3))
    Traceback (most recent call last):
    ...
    ValueError: --objective expected needs --failure-probability (p per joint) or --failure-rates with --mission-time
    """  # noqa: E501
    probabilities = probability_kwargs(args, failures)
    if args.objective == "expected" and not probabilities:
        raise ValueError(
            "--objective expected needs --failure-probability (p per joint) or "
            "--failure-rates with --mission-time"
        )
    if args.objective == "WF" and probabilities:
        raise ValueError("--failure-probability and --failure-rates go with --objective expected")
    return {"objective": args.objective, **probabilities}


def progress_bar(label: str) -> ProgressBar | None:
    """A progress bar on stderr when it is a terminal, else None."""
    return ProgressBar(sys.stderr, label=label) if sys.stderr.isatty() else None
