"""The ``ftws`` command line: ``ftws compute``, ``optimize``, ``sweep`` and ``atlas``.

``compute`` prints areas and writes figures; ``optimize`` searches the
artificial limits (and optionally link lengths) with the largest WF, with a
progress bar on stderr when stderr is a terminal; ``sweep`` tabulates every
region while one parameter runs over a range, and can plot WF against it;
``atlas`` (in :mod:`ftws.atlas_cli`) maps the best WF over link proportions.

Angles on the command line are in degrees, as in :func:`ftws.compute`.
Subcommands are registered in :data:`_COMMANDS` (name -> help, argument
builder, runner), so new ones are added without touching :func:`main`.

Exit status: 0 on success, 2 for invalid input (argparse usage errors and
any ``ValueError`` from parsing or from the engine, reported as one line
``ftws: error: <message>`` on stderr), 1 when an output file cannot be written.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TextIO

from .atlas_cli import add_atlas_arguments, run_atlas
from .design import (
    DEFAULT_MAXITER,
    DEFAULT_POLISH_EVALS,
    DEFAULT_POPSIZE,
    OptimizeResult,
    SweepRow,
    optimize,
    sweep,
    sweep_figure,
    sweep_values,
)
from .export import figure_bytes, title_from_robot
from .names import JOINTS, N_JOINTS, REGION_NAMES
from .robot import Design
from .workspace import Workspace, compute

__all__ = ["ProgressBar", "main", "physical_from_tokens"]

_PROG = "ftws"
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


def _wf_percent_of_w0(ws: Workspace) -> float | None:
    """Area of WF as a percentage of the area of W0 (None when W0 is empty)."""
    w0 = ws.area("W0")
    return None if w0 <= 0.0 else 100.0 * ws.area("WF") / w0


def _table(ws: Workspace) -> str:
    """Format the areas and pieces of every region as an aligned text table."""
    lines = [title_from_robot(ws.robot), "", f"{'region':<8}{'area':>12}{'pieces':>8}"]
    for name in REGION_NAMES:
        lines.append(f"{name:<8}{ws.area(name):>12.6f}{ws.components(name):>8d}")
    percent = _wf_percent_of_w0(ws)
    lines.append("")
    lines.append(
        "WF is n/a of W0 (W0 is empty)" if percent is None else f"WF is {percent:.2f} % of W0"
    )
    return "\n".join(lines)


# -- shared --------------------------------------------------------------------
def _write_bytes(data: bytes, target: str, option: str) -> str | None:
    """Write a file; return an error line (exit status 1) instead of raising."""
    try:
        Path(target).write_bytes(data)
    except OSError as exc:
        return f"{_PROG}: error: cannot write {option} file {target!r}: {exc}"
    return None


def _add_robot_arguments(parser: argparse.ArgumentParser, *, artificial: bool) -> None:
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


# -- compute -----------------------------------------------------------------
def _add_compute_arguments(parser: argparse.ArgumentParser) -> None:
    _add_robot_arguments(parser, artificial=True)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--png", metavar="FILE", help="write the figure as PNG")
    parser.add_argument("--svg", metavar="FILE", help="write the figure as SVG")
    parser.add_argument(
        "--candidates",
        action="store_true",
        help="also draw the candidate boundary curves in the figures",
    )


def _run_compute(args: argparse.Namespace) -> int:
    artificial = [args.artificial[2 * k : 2 * k + 2] for k in range(N_JOINTS)]
    design = Design.from_values(
        args.links, artificial, physical_from_tokens(args.physical), args.failures
    )
    ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]  # its own keywords

    written: list[str] = []
    for fmt, target in (("png", args.png), ("svg", args.svg)):
        if target is None:
            continue
        data = figure_bytes(ws, fmt, show_candidates=args.candidates)
        try:
            Path(target).write_bytes(data)
        except OSError as exc:
            print(f"{_PROG}: error: cannot write --{fmt} file {target!r}: {exc}", file=sys.stderr)
            return 1
        written.append(target)

    if args.json:
        payload = dict(ws.summary())
        payload["wf_percent_of_w0"] = _wf_percent_of_w0(ws)
        print(json.dumps(payload, indent=2))
    else:
        print(_table(ws))
        for target in written:
            print(f"wrote {target}")
    return 0


# -- optimize ----------------------------------------------------------------
class ProgressBar:
    r"""A one-line text progress bar, redrawn in place with ``\r``.

    Parameters
    ----------
    stream : text stream
        Where to draw (``sys.stderr`` in the command line).
    width : int
        Number of cells of the bar.

    Examples
    --------
    >>> buffer = io.StringIO()
    >>> bar = ProgressBar(buffer, width=10)
    >>> bar(0.5, 1.234)
    >>> buffer.getvalue()
    '\r[#####     ]  50%  best WF 1.234'
    >>> bar.close()
    >>> buffer.getvalue()[-1]
    '\n'
    """

    def __init__(self, stream: TextIO, width: int = 30) -> None:
        self.stream = stream
        self.width = width
        self._last = ""
        self._drawn = False

    def __call__(self, fraction: float, best_area: float) -> None:
        """Redraw the bar at ``fraction`` (0 to 1) with the best WF area so far."""
        fraction = min(max(float(fraction), 0.0), 1.0)
        filled = int(round(fraction * self.width))
        line = (
            f"[{'#' * filled}{' ' * (self.width - filled)}] {100 * fraction:3.0f}%  "
            f"best WF {best_area:.4g}"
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


def _fixed_from_tokens(
    groups: Sequence[Sequence[float]] | None, option: str
) -> dict[int, Sequence[float]]:
    """``[[1, -10, 10], ...]`` from ``--fix 1 -10 10`` -> ``{1: (-10.0, 10.0)}``."""
    out: dict[int, Sequence[float]] = {}
    for joint, lo, hi in groups or ():
        if joint not in JOINTS:
            raise ValueError(f"{option}: joint must be 1, 2 or 3, got {joint:g}")
        if int(joint) in out:
            raise ValueError(f"{option}: joint {int(joint)} is given twice")
        out[int(joint)] = (lo, hi)
    return out


def _add_optimize_arguments(parser: argparse.ArgumentParser) -> None:
    _add_robot_arguments(parser, artificial=False)
    parser.add_argument(
        "--asymmetric",
        action="store_true",
        help="search any (lo, hi) per joint instead of symmetric limits (-a, a)",
    )
    parser.add_argument(
        "--allow-split",
        action="store_true",
        help="accept a WF in several pieces (default: WF must be one piece)",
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
    parser.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    parser.add_argument(
        "--maxiter",
        type=int,
        default=DEFAULT_MAXITER,
        help=f"generations of differential evolution (default: {DEFAULT_MAXITER})",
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
        help=f"evaluations of the local polish (default: {DEFAULT_POLISH_EVALS})",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def _format_limits(result: OptimizeResult) -> list[str]:
    lines = []
    for k, (lo, hi) in enumerate(result.artificial):
        text = f"±{hi:.4f}°" if lo == -hi else f"[{lo:.4f}°, {hi:.4f}°]"
        lines.append(f"  A{k + 1} = {text}")
    return lines


def _run_optimize(args: argparse.Namespace) -> int:
    physical = physical_from_tokens(args.physical)
    fixed = _fixed_from_tokens(args.fix, "--fix")
    bounds = _fixed_from_tokens(args.bound, "--bound")
    search_bounds: dict[int | str, Sequence[float]] = {k: v for k, v in bounds.items()}
    bar = ProgressBar(sys.stderr) if sys.stderr.isatty() else None
    try:
        result = optimize(
            args.links,
            args.failures,
            physical,
            symmetric=not args.asymmetric,
            connected=not args.allow_split,
            fixed=fixed or None,
            optimize_links=args.optimize_links,
            total_length=args.total_length,
            seed=args.seed,
            maxiter=args.maxiter,
            popsize=args.popsize,
            polish_evals=args.polish_evals,
            bounds=search_bounds or None,
            progress=bar,
        )
    finally:
        if bar is not None:
            bar.close()
    ws = result.workspace()
    if args.json:
        payload = result.to_dict()
        payload["areas"] = {name: ws.area(name) for name in REGION_NAMES}
        payload["pieces"] = {name: ws.components(name) for name in REGION_NAMES}
        print(json.dumps(payload, indent=2))
        return 0
    status = ""
    if not result.success:
        status = (
            "  (no design with WF in one piece was found)"
            if not args.allow_split
            else "  (the engine failed on every design)"
        )
    lines = [
        f"best WF area {result.area:.6f} in {result.components} piece(s){status}",
        f"  links = [{', '.join(f'{v:g}' for v in result.design.links)}]",
        *_format_limits(result),
        f"{result.evaluations} evaluations in {result.seconds:.1f} s (seed {args.seed})",
        "",
        _table(ws),
    ]
    for message in result.engine_messages:
        lines.append(f"engine: {message}")
    print("\n".join(lines))
    return 0


# -- sweep -------------------------------------------------------------------
def _add_sweep_arguments(parser: argparse.ArgumentParser) -> None:
    _add_robot_arguments(parser, artificial=True)
    parser.add_argument(
        "--vary",
        required=True,
        metavar="PARAM",
        help="the parameter: A1-A3 (half-width a of limits (-a, a)), A1.lo-A3.hi (one "
        "limit), or L1-L3 (a link length)",
    )
    parser.add_argument("--from", dest="start", type=float, required=True, help="first value")
    parser.add_argument("--to", dest="stop", type=float, required=True, help="last value")
    parser.add_argument(
        "--step", type=float, required=True, help="step size, positive (direction: --from to --to)"
    )
    parser.add_argument("--csv", metavar="FILE", help="write the rows as CSV")
    parser.add_argument("--png", metavar="FILE", help="plot WF area and pieces as PNG")
    parser.add_argument("--svg", metavar="FILE", help="plot WF area and pieces as SVG")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")


def _sweep_table(rows: Sequence[SweepRow], vary: str) -> str:
    head = f"{vary:>10}" + "".join(f"{name:>12}" for name in REGION_NAMES) + f"{'WF pieces':>11}"
    lines = [head]
    for row in rows:
        areas = "".join(f"{a:>12.6f}" for a in row.areas)
        lines.append(f"{row.value:>10g}{areas}{row.pieces('WF'):>11d}")
    return "\n".join(lines)


def _sweep_csv(rows: Sequence[SweepRow]) -> bytes:
    buffer = io.StringIO()
    fields = ["value", *REGION_NAMES, *(f"{n}_pieces" for n in REGION_NAMES)]
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow(row.as_dict())
    return buffer.getvalue().encode()


def _run_sweep(args: argparse.Namespace) -> int:
    artificial = [args.artificial[2 * k : 2 * k + 2] for k in range(N_JOINTS)]
    physical = physical_from_tokens(args.physical)
    try:
        values = sweep_values(args.start, args.stop, args.step)
    except ValueError as exc:
        raise ValueError(f"--from/--to/--step: {exc}") from None
    rows = sweep(args.links, artificial, args.vary, values, physical, args.failures)

    written: list[str] = []
    outputs: list[tuple[str, str | None, Callable[[], bytes]]] = [
        ("--csv", args.csv, lambda: _sweep_csv(rows)),
        ("--png", args.png, lambda: _figure_bytes(rows, args.vary, "png")),
        ("--svg", args.svg, lambda: _figure_bytes(rows, args.vary, "svg")),
    ]
    for option, target, render in outputs:
        if target is None:
            continue
        error = _write_bytes(render(), target, option)
        if error is not None:
            print(error, file=sys.stderr)
            return 1
        written.append(target)

    if args.json:
        print(json.dumps({"vary": args.vary, "rows": [r.as_dict() for r in rows]}, indent=2))
    else:
        print(_sweep_table(rows, args.vary))
        for target in written:
            print(f"wrote {target}")
    return 0


def _figure_bytes(rows: Sequence[SweepRow], vary: str, fmt: str) -> bytes:
    fig = sweep_figure(rows, vary, title=f"WF against {vary}")
    buffer = io.BytesIO()
    metadata = {"Date": None} if fmt == "svg" else {"Software": None}
    fig.savefig(buffer, format=fmt, dpi=150, metadata=metadata)
    return buffer.getvalue()


#: Subcommands: name -> (help, add its arguments, run it and return the exit status).
_COMMANDS: dict[
    str,
    tuple[str, Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int]],
] = {
    "compute": (
        "compute W0-W3 and WF of one robot; print areas, write figures",
        _add_compute_arguments,
        _run_compute,
    ),
    "optimize": (
        "search the artificial limits (and link lengths) with the largest WF area",
        _add_optimize_arguments,
        _run_optimize,
    ),
    "sweep": (
        "tabulate every region's area and WF's pieces while one parameter varies",
        _add_sweep_arguments,
        _run_sweep,
    ),
    "atlas": (
        "map the best WF over link proportions at a fixed total length, one optimisation "
        "per cell (resumable, parallel)",
        add_atlas_arguments,
        run_atlas,
    ),
}


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=_PROG,
        description="Exact failure-tolerant workspaces of planar 3R robot arms.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (help_text, add_arguments, _) in _COMMANDS.items():
        add_arguments(sub.add_parser(name, help=help_text, description=help_text))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``ftws`` command line.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; defaults to ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 on success, 2 for invalid input, 1 when a file cannot
        be written. Errors are one line ``ftws: error: ...`` on stderr.

    Examples
    --------
    >>> main(["compute", "--links", "1", "2", "1", "--artificial", "0", "0", "0", "0", "0", "0",
    ...       "--failures", "3", "--json"])  # doctest: +ELLIPSIS
    {
      "robot": {
    ...
    0
    >>> main(["compute", "--links", "1", "2", "1", "--artificial", "0", "0", "0", "0", "0", "0",
    ...       "--failures", "4"])
    2
    """
    parser = _build_parser()
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse has printed its usage message
        if exc.code is None:
            return 0
        return exc.code if isinstance(exc.code, int) else 2
    _, _, run = _COMMANDS[args.command]
    try:
        return run(args)
    except ValueError as exc:
        message = " ".join(str(exc).split())  # keep it on one line
        print(f"{_PROG}: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
