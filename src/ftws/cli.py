"""The ``ftws`` command line: ``ftws compute``, ``optimize``, ``sweep``, ``task`` and ``atlas``.

``compute`` prints areas and writes figures (and, with ``--map``, the
failure-tolerance map; ``--geojson`` writes regions and cells); ``optimize``
searches the artificial limits (and optionally link lengths) with the largest
WF (or, with ``--objective expected``, the largest expected surviving area),
with a progress bar on stderr when stderr is a terminal; ``sweep`` tabulates
every region while one parameter runs over a range, and can plot WF against
it; ``task`` (in :mod:`ftws.task_cli`) checks a task file against a design or
designs limits for it; ``atlas`` (in :mod:`ftws.atlas_cli`) maps the best WF
over link proportions. The options they share are in :mod:`ftws.cli_common`.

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

from .atlas_cli import add_atlas_arguments, run_atlas
from .cli_common import (
    PROG,
    ProgressBar,
    add_objective_arguments,
    add_probability_arguments,
    add_robot_arguments,
    add_search_arguments,
    artificial_from_args,
    limits_lines,
    objective_kwargs,
    physical_from_tokens,
    probability_kwargs,
    progress_bar,
    search_kwargs,
    write_bytes,
)
from .design import (
    SweepRow,
    optimize,
    sweep,
    sweep_figure,
    sweep_values,
)
from .export import figure_bytes, title_from_robot
from .gradient import AreaGradient
from .names import REGION_NAMES
from .probabilities import failure_weights
from .robot import Design
from .task_cli import add_task_arguments, run_task
from .workspace import Workspace, compute

__all__ = ["ProgressBar", "main", "physical_from_tokens"]

_PROG = PROG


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


# -- compute -----------------------------------------------------------------
def _add_compute_arguments(parser: argparse.ArgumentParser) -> None:
    add_robot_arguments(parser, artificial=True)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--png", metavar="FILE", help="write the figure as PNG")
    parser.add_argument("--svg", metavar="FILE", help="write the figure as SVG")
    parser.add_argument(
        "--candidates",
        action="store_true",
        help="also draw the candidate boundary curves in the figures",
    )
    parser.add_argument(
        "--map",
        action="store_true",
        help="also print the failure-tolerance map: W0's cells by the failures their points "
        "survive (exact area, share of W0, pieces)",
    )
    parser.add_argument(
        "--geojson",
        metavar="FILE",
        help="write the regions and the tolerance map's cells as a GeoJSON FeatureCollection",
    )
    parser.add_argument(
        "--gradient",
        metavar="REGION",
        nargs="?",
        const="WF",
        help="also print the derivative of a region's area (default WF) by each link length "
        "and limit (per degree), the largest first",
    )
    add_probability_arguments(parser)


def _gradient_table(g: AreaGradient) -> str:
    """The derivatives of one region's area, the largest in size first."""
    lines = [
        f"d area({g.region}) / d parameter: links per unit length, limits per degree"
        + (" (* a kink: the mean of both sides)" if g.kinks else ""),
        f"{'parameter':<12}{'d area':>14}",
    ]
    for name, value in sorted(g.items(), key=lambda item: -abs(item[1])):
        lines.append(f"{name:<12}{value:>14.6g}" + (" *" if name in g.kinks else ""))
    return "\n".join(lines)


def _map_rows(ws: Workspace, weights: tuple[float, ...] | None) -> list[dict[str, object]]:
    rows = ws.tolerance_map().rows()
    if weights is not None:
        for row in rows:
            joints: list[int] = row["survives"]  # type: ignore[assignment]  # rows() says so
            row["survival"] = float(sum(weights[j - 1] for j in joints))
    return rows


def _map_table(rows: list[dict[str, object]], weights: tuple[float, ...] | None) -> str:
    lines = [
        "Tolerance map: the cells of W0 by the failures their points survive",
        f"{'survives':<12}{'area':>12}{'of W0':>9}{'pieces':>8}"
        + ("" if weights is None else f"{'survival':>10}"),
    ]
    for row in rows:
        joints: list[int] = row["survives"]  # type: ignore[assignment]  # rows() says so
        label = "{" + ", ".join(map(str, joints)) + "}"
        line = (
            f"{label:<12}{row['area']:>12.6f}{100 * float(row['fraction']):>7.2f} %"  # type: ignore[arg-type]
            f"{row['pieces']:>8d}"
        )
        if weights is not None:
            line += f"{row['survival']:>10.4f}"
        lines.append(line)
    return "\n".join(lines)


def _run_compute(args: argparse.Namespace) -> int:
    design = Design.from_values(
        args.links, artificial_from_args(args), physical_from_tokens(args.physical), args.failures
    )
    ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]  # its own keywords
    probabilities = probability_kwargs(args, ws.robot.failures)
    weights = failure_weights(ws.robot.failures, **probabilities) if probabilities else None

    written: list[str] = []
    outputs: list[tuple[str, str | None, Callable[[], bytes]]] = [
        ("--png", args.png, lambda: figure_bytes(ws, "png", show_candidates=args.candidates)),
        ("--svg", args.svg, lambda: figure_bytes(ws, "svg", show_candidates=args.candidates)),
        (
            "--geojson",
            args.geojson,
            lambda: (json.dumps(ws.to_geojson(**probabilities)) + "\n").encode(),
        ),
    ]
    for option, target, render in outputs:
        if target is None:
            continue
        error = write_bytes(render(), target, option)
        if error is not None:
            print(error, file=sys.stderr)
            return 1
        written.append(target)

    rows = _map_rows(ws, weights) if args.map else None
    expected = None if weights is None else ws.expected_area(**probabilities)
    gradient = None if args.gradient is None else ws.area_gradient(args.gradient)
    if args.json:
        payload = dict(ws.summary())
        payload["wf_percent_of_w0"] = _wf_percent_of_w0(ws)
        if gradient is not None:
            payload["gradient"] = {
                "region": gradient.region,
                "per_degree_and_length": dict(gradient.items()),
                "kinks": list(gradient.kinks),
                "method": gradient.method,
            }
        if rows is not None:
            payload["tolerance_map"] = rows
        if weights is not None:
            payload["weights"] = list(weights)
            payload["expected_area"] = expected
        print(json.dumps(payload, indent=2))
        return 0
    lines = [_table(ws)]
    if gradient is not None:
        lines += ["", _gradient_table(gradient)]
    if rows is not None:
        lines += ["", _map_table(rows, weights)]
    if weights is not None:
        lines += [
            "",
            "Given one failure, the failed joint is 1, 2, 3 with probability "
            + ", ".join(f"{w:.4g}" for w in weights),
            f"Expected area still reachable after one failure: {expected:.6f}",
        ]
    lines += [f"wrote {target}" for target in written]
    print("\n".join(lines))
    return 0


# -- optimize ----------------------------------------------------------------
def _add_optimize_arguments(parser: argparse.ArgumentParser) -> None:
    add_robot_arguments(parser, artificial=False)
    parser.add_argument(
        "--allow-split",
        action="store_true",
        help="accept a WF in several pieces (default: WF must be one piece)",
    )
    add_search_arguments(parser)
    add_objective_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def _run_optimize(args: argparse.Namespace) -> int:
    physical = physical_from_tokens(args.physical)
    goal = objective_kwargs(args, args.failures)
    label = "WF" if args.objective == "WF" else "expected area"
    bar = progress_bar(label)
    try:
        result = optimize(
            args.links,
            args.failures,
            physical,
            connected=not args.allow_split,
            **search_kwargs(args),
            progress=bar,
            **goal,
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
    head = f"best WF area {result.area:.6f} in {result.components} piece(s){status}"
    if args.objective == "expected":
        head = (
            f"best expected area {result.score:.6f} "
            f"(WF area {result.area:.6f} in {result.components} piece(s)){status}"
        )
    lines = [
        head,
        f"  links = [{', '.join(f'{v:g}' for v in result.design.links)}]",
        *limits_lines(result.artificial),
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
    add_robot_arguments(parser, artificial=True)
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
    artificial = artificial_from_args(args)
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
        error = write_bytes(render(), target, option)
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
    "task": (
        "check a task (points, a path, an area) against a design's WF, or design limits "
        "that make it failure tolerant (ftws task check | design)",
        add_task_arguments,
        run_task,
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
