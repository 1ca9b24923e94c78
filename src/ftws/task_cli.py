"""The ``ftws task`` subcommands: check a task against a design, or design limits for it.

``ftws task check --links ... --artificial ... --task FILE`` reads a task file
(CSV or GeoJSON, :meth:`ftws.Task.from_file`), checks it against the design's
WF (:func:`ftws.check_task`) and prints a table of the regions (area, pieces,
what of the task lies outside each), the margin, the coverage and, for a
path, whether it survives each failure; ``--png``/``--svg`` draw the task over
the regions (outside WF in red, where a path breaks marked).

``ftws task design --links ... --task FILE`` runs :func:`ftws.design_for_task`
(the search options of ``ftws optimize``), with a progress bar on a
terminal, and prints the design found and its check.

:mod:`ftws.cli` registers :func:`add_task_arguments` and :func:`run_task` as
its ``task`` subcommand; errors follow its rules (one line ``ftws: error:
...``, exit status 2 for invalid input, a bad or unreadable task file or a
task point no design can reach; 1 for an output file that cannot be
written). A task that is not failure tolerant is a result, not an error:
the exit status is 0 and ``--json`` says ``"ok": false``.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable

from .cli_common import (
    add_robot_arguments,
    add_search_arguments,
    artificial_from_args,
    limits_lines,
    physical_from_tokens,
    progress_bar,
    search_kwargs,
    write_bytes,
)
from .export import task_figure_bytes, title_from_robot
from .names import REGION_NAMES
from .robot import Design
from .taskdesign import TASK_OBJECTIVES, TaskDesignResult, design_for_task
from .taskfiles import TASK_KINDS
from .tasks import Task, TaskReport
from .workspace import Workspace, compute

__all__ = ["add_task_arguments", "report_table", "run_task"]


def _add_task_file_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--task",
        required=True,
        metavar="FILE",
        help="the task: .csv (x,y a line) or .geojson / .json (Point, MultiPoint, "
        "LineString, Polygon, or a FeatureCollection of one kind)",
    )
    parser.add_argument(
        "--kind",
        choices=TASK_KINDS,
        help="what the rows of a CSV file are (default: points, or the kind ftws recorded)",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--png", metavar="FILE", help="draw the task over the regions as PNG")
    parser.add_argument("--svg", metavar="FILE", help="draw the task over the regions as SVG")


def add_task_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``check`` and ``design`` under ``ftws task``."""
    sub = parser.add_subparsers(dest="task_command", metavar="ACTION", required=True)
    check = sub.add_parser(
        "check",
        help="check a task file against one design's WF",
        description="Check a task (points, a path, an area) against one design's "
        "failure-tolerant workspace WF.",
    )
    add_robot_arguments(check, artificial=True)
    _add_task_file_arguments(check)
    design = sub.add_parser(
        "design",
        help="search artificial limits that make a task failure tolerant",
        description="Search artificial limits (and optionally link lengths) that put a whole "
        "task in WF, maximising its margin (or WF's area).",
    )
    add_robot_arguments(design, artificial=False)
    _add_task_file_arguments(design)
    design.add_argument(
        "--objective",
        choices=TASK_OBJECTIVES,
        default="margin",
        help="once the task is failure tolerant, maximise its margin in WF (default) or WF's area",
    )
    design.add_argument(
        "--one-piece",
        action="store_true",
        help="also ask WF to be in one piece (default: only the task matters)",
    )
    add_search_arguments(design)


def _outside_text(report: TaskReport, name: str) -> str:
    task = report.task
    count = len(report.outside_indices[name])
    total = len(task.vertices)
    noun = ("point", "points") if task.kind == "points" else ("vertex", "vertices")
    text = f"{count} of {total} {noun[total != 1]}"
    part = report.outside_parts[name]
    if task.kind == "path":
        text += f", length {part.length:.4g}"
    elif task.kind == "area":
        text += f", area {part.area:.4g}"
    return text


def report_table(ws: Workspace, report: TaskReport, source: str = "") -> str:
    """The regions (area, pieces, what of the task is outside each), then the verdict.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> print(report_table(ws, ws.check_task(ftws.Task(points=[(0.0, 2.1)]))))  # doctest: +ELLIPSIS
    L = [1, 2, 1], A = [±11°, ±100°, ±150°], F = {1, 2, 3}
    <BLANKLINE>
    region          area  pieces  task outside
    W0         19.588141       1  0 of 1 point
    ...
    Failure tolerant: yes
    """
    lines = [title_from_robot(ws.robot), ""]
    lines.append(f"{'region':<8}{'area':>12}{'pieces':>8}  task outside")
    for name in REGION_NAMES:
        lines.append(
            f"{name:<8}{ws.area(name):>12.6f}{ws.components(name):>8d}  "
            f"{_outside_text(report, name)}"
        )
    lines.append("")
    described = report.describe(outside=False).splitlines()
    if source:
        described[0] += f" ({source})"
    lines += described
    return "\n".join(lines)


def _write_figures(
    args: argparse.Namespace, ws: Workspace, report: TaskReport
) -> tuple[list[str], int]:
    written: list[str] = []
    outputs: list[tuple[str, str | None, Callable[[], bytes]]] = [
        ("--png", args.png, lambda: task_figure_bytes(ws, report, "png")),
        ("--svg", args.svg, lambda: task_figure_bytes(ws, report, "svg")),
    ]
    for option, target, render in outputs:
        if target is None:
            continue
        error = write_bytes(render(), target, option)
        if error is not None:
            print(error, file=sys.stderr)
            return written, 1
        written.append(target)
    return written, 0


def _run_check(args: argparse.Namespace) -> int:
    design = Design.from_values(
        args.links, artificial_from_args(args), physical_from_tokens(args.physical), args.failures
    )
    task = Task.from_file(args.task, args.kind)
    ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]  # its own keywords
    report = ws.check_task(task)
    written, status = _write_figures(args, ws, report)
    if status:
        return status
    if args.json:
        payload = {
            "robot": ws.robot.to_degrees(),
            "areas": {name: ws.area(name) for name in REGION_NAMES},
            "components": {name: ws.components(name) for name in REGION_NAMES},
            "task_file": args.task,
            "report": report.summary(),
        }
        print(json.dumps(payload, indent=2))
        return 0
    print(report_table(ws, report, args.task))
    for target in written:
        print(f"wrote {target}")
    return 0


def _limits_lines(result: TaskDesignResult) -> list[str]:
    links = f"  links = [{', '.join(f'{v:g}' for v in result.design.links)}]"
    return [links, *limits_lines(result.artificial)]


def _run_design(args: argparse.Namespace) -> int:
    physical = physical_from_tokens(args.physical)
    task = Task.from_file(args.task, args.kind)
    bar = progress_bar("margin" if args.objective == "margin" else "WF area")
    try:
        result = design_for_task(
            args.links,
            task,
            args.failures,
            physical,
            objective=args.objective,
            progress=bar,
            connected=args.one_piece,
            **search_kwargs(args),
        )
    finally:
        if bar is not None:
            bar.close()
    ws = result.workspace()
    written, status = _write_figures(args, ws, result.task_report)
    if status:
        return status
    if args.json:
        payload = result.to_dict()
        payload["areas"] = {name: ws.area(name) for name in REGION_NAMES}
        payload["pieces"] = {name: ws.components(name) for name in REGION_NAMES}
        payload["task_file"] = args.task
        print(json.dumps(payload, indent=2))
        return 0
    found = "found" if result.success else "not found"
    lines = [
        f"design for the task {found}: {result.message}",
        *_limits_lines(result),
        f"{result.evaluations} evaluations in {result.seconds:.1f} s (seed {args.seed})",
        "",
        report_table(ws, result.task_report, args.task),
    ]
    lines += [f"engine: {message}" for message in result.engine_messages]
    lines += [f"wrote {target}" for target in written]
    print("\n".join(lines))
    return 0


def run_task(args: argparse.Namespace) -> int:
    """Run ``ftws task check`` or ``ftws task design``; return the exit status."""
    if args.task_command == "check":
        return _run_check(args)
    return _run_design(args)
