"""Every text of the Task folder (:mod:`ftws.app_task`, :mod:`ftws.gui.task`).

Plain functions of plain values, tested without a browser, like
:mod:`ftws.gui.texts`, whose way of writing limits they share.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..names import FAILURE_TOLERANT
from .texts import limits_text

if TYPE_CHECKING:
    from ..design import OptimizeResult
    from ..tasks import TaskReport

__all__ = [
    "TASK_CHECKING",
    "TASK_MODE",
    "TASK_OK",
    "TASK_NOT_OK",
    "task_prompt",
    "task_missing",
    "task_invalid",
    "task_loaded",
    "task_load_failed",
    "task_failed",
    "task_readout",
    "TASK_DESIGN_STARTING",
    "task_design_progress",
    "task_design_ended",
    "task_design_applied",
]


#: The readout while a task's check is computing.
TASK_CHECKING = "Checking the task…"
#: The status line's mode note while clicks add task points.
TASK_MODE = (
    "✎ **Task mode:** a click on the plane adds a task point "
    "(untick *Add points by clicking* to inspect points again)."
)
#: The readout's head for a task that passes / fails.
TASK_OK = "✓ **Task ok:** failure tolerant"
TASK_NOT_OK = "✗ **Task not ok**"
_TASK_NOUNS = {"points": "point", "path": "vertex", "area": "vertex"}


def _task_count(kind: str, n: int) -> str:
    noun = _TASK_NOUNS[kind]
    if n == 1:
        return f"1 {noun}"
    return f"{n} {'vertices' if noun == 'vertex' else noun + 's'}"


def task_prompt(kind: str) -> str:
    """The task readout before any vertex.

    Examples
    --------
    >>> task_prompt("path")[:24]
    'No task yet. Choose path'
    """
    return (
        f"No task yet. Choose {kind} (or another kind), tick *Add points by clicking* and "
        "click the plane, or load a CSV / GeoJSON file."
    )


def task_missing(kind: str, missing: int) -> str:
    """The task readout while a path or an area has too few vertices to check.

    Examples
    --------
    >>> task_missing("area", 2)
    'An area needs at least 3 vertices: click 2 more.'
    """
    needs = {"points": "A points task needs at least 1 point", "path": "A path needs at least 2"}
    head = needs.get(kind, "An area needs at least 3")
    if kind != "points":
        head += " vertices"
    return f"{head}: click {missing} more."


def task_invalid(message: str) -> str:
    """The task readout for a draft the core refuses (a self-crossing polygon ...).

    Examples
    --------
    >>> task_invalid("Task.area must be a simple polygon")
    '⚠ **Not a valid task:** Task.area must be a simple polygon'
    """
    return f"⚠ **Not a valid task:** {message}"


def task_loaded(filename: str, kind: str, vertices: int) -> str:
    """The task folder's note after a file was loaded.

    Examples
    --------
    >>> task_loaded("route.csv", "path", 4)
    'Loaded route.csv: path, 4 vertices.'
    """
    return f"Loaded {filename}: {kind}, {_task_count(kind, vertices)}."


def task_load_failed(filename: str, error: object) -> str:
    """The task folder's note for a task file that could not be read.

    Examples
    --------
    >>> task_load_failed("x.csv", "x.csv line 3: expected two numbers x,y, got 'a'")
    "⚠ **Could not load x.csv:** x.csv line 3: expected two numbers x,y, got 'a'"
    """
    return f"⚠ **Could not load {filename}:** {error}"


def task_failed(action: str, error: object) -> str:
    """The task folder's note when an edit, a save or the check failed.

    Examples
    --------
    >>> task_failed("Save", "nothing to save")
    '⚠ **Save:** nothing to save'
    """
    return f"⚠ **{action}:** {error}"


def _margin(report: TaskReport) -> str:
    if not np.isfinite(report.margin):
        return "margin −∞ (WF is empty)"
    return f"margin {report.margin:+.4f} (± {report.margin_error:.1g})"


def task_readout(report: TaskReport) -> str:
    """The task's check: ok or not, margin, coverage, what is outside WF, breaks, reasons.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> text = task_readout(ws.check_task(ftws.Task(points=[(0.0, 2.1), (3.7, 1.3)])))
    >>> text.splitlines()[0].rstrip()
    '✗ **Task not ok**: 1 of 2 points outside WF'
    """
    task = report.task
    n = len(task.vertices)
    out = len(report.outside_indices[FAILURE_TOLERANT])
    part = report.outside_parts[FAILURE_TOLERANT]
    breaks = [b for v in report.after_failure for b in v.breaks]
    if report.ok:
        head = TASK_OK
    else:
        why = []
        if not report.inside:
            if out:
                why.append(f"{out} of {_task_count(task.kind, n)} outside WF")
            if task.kind == "path" and part.length > 0:
                why.append(f"{part.length:.3g} of its length outside WF")
            elif task.kind == "area" and part.area > 0:
                why.append(f"area {part.area:.3g} outside WF")
        if breaks:
            joints = sorted({b.joint for b in breaks})
            why.append("breaks after joint " + ", ".join(map(str, joints)) + " locks")
        head = f"{TASK_NOT_OK}: " + "; ".join(why)
    shape = f"{task.kind}, {_task_count(task.kind, n)}"
    if task.kind == "path":
        shape += f", length {task.length:.3g}"
    lines = [head, f"{shape} · {_margin(report)}"]
    if report.coverage is not None:
        lines.append(f"coverage {100 * report.coverage:.1f} % of the area inside WF")
    details: list[str] = []
    for verdict in report.after_failure:
        if verdict.ok:
            details.append(f"✓ joint {verdict.joint} locks: the path can still be followed")
        for b in verdict.breaks:
            lo, hi = (np.degrees(a) for a in b.lock_range)
            details.append(
                f"✗ joint {verdict.joint} locks in ({lo:.1f}°, {hi:.1f}°): at "
                f"{np.degrees(b.lock_angle):.1f}° the arm follows the path only to "
                f"s = {b.s:.3g} of {verdict.length:.3g}, at ({b.point[0]:.3f}, "
                f"{b.point[1]:.3f}): {b.cause}"
            )
    for r in report.reasons:
        details.append(f"({r.point[0]:.3f}, {r.point[1]:.3f}): {r.reason}")
    if report.unexplained:
        details.append(f"… and {report.unexplained} more outside WF")
    if details:  # per failure and per point: smaller, under the verdict
        lines.append("<small>" + "<br>".join(details) + "</small>")
    return "  \n".join(lines)


#: The design-for-task job line while its process starts.
TASK_DESIGN_STARTING = "Designing for the task: starting the search process…"


def task_design_progress(fraction: float, best: float, objective: str, elapsed_s: float) -> str:
    """The job line while the design for the task runs (``best``: 0 before a design holds it).

    Examples
    --------
    >>> task_design_progress(0.5, 0.0123, "margin", 4.2)
    'Designing for the task: 50 % · best margin so far 0.0123 · 4 s'
    >>> task_design_progress(0.1, 0.0, "area", 1.0)
    'Designing for the task: 10 % · no design holds the task yet · 1 s'
    """
    head = f"Designing for the task: {100 * fraction:.0f} %"
    what = "WF area" if objective == "area" else "margin"
    best_text = f"best {what} so far {best:.4g}" if best > 0 else "no design holds the task yet"
    return f"{head} · {best_text} · {elapsed_s:.0f} s"


def task_design_ended(result: OptimizeResult, message: str, note: str = "") -> str:
    """The job line when the design for the task ends: cancelled, not found, or applied.

    Parameters
    ----------
    result : TaskDesignResult
        From :func:`ftws.design_for_task`.
    message : str
        Its ``message`` (what was found, or why no design holds the task).
    note : str
        What was clamped when the design was applied.
    """
    done = f"{result.evaluations} designs in {result.seconds:.1f} s"
    if result.stopped:
        return f"Cancelled after {done}: {message}. Sliders unchanged."
    if not result.success:
        return f"⚠ {message[:1].upper()}{message[1:]} ({done}). Sliders unchanged."
    limits = limits_text(result.artificial)
    return f"Designed for the task ({done}): {message}; {limits}. {note}".strip()


def task_design_applied(result: OptimizeResult) -> str:
    """The status note when the sliders move to the design for the task.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> task_design_applied(SimpleNamespace(artificial=[(-1, 1), (-2, 2), (-3, 3)]))
    'Designed for the task: A1 = [-1.00, 1.00]°, A2 = [-2.00, 2.00]°, A3 = [-3.00, 3.00]°.'
    """
    return f"Designed for the task: {limits_text(result.artificial)}."
