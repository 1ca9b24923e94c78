"""Design for a task: artificial limits that put a whole task in WF, by :func:`ftws.optimize`.

:func:`design_for_task` runs :func:`ftws.optimize` (its search space,
seeding, warm starts, polish and progress) with a :class:`TaskObjective` on
the seam of :mod:`ftws.objectives`. A design is *acceptable* when the task
is failure tolerant there (:attr:`ftws.TaskReport.ok`: the task lies in WF,
and a path can still be followed after every failure of F; a path or an
area, tested against WF's polygon, with its margin beyond the margin's
error bound, so that the chord error hides nothing); among those the search
maximises

* ``"margin"``: the task's signed margin in WF (how far its closest point is
  from WF's boundary), or
* ``"area"``: WF's area, the task staying inside.

A design that is not acceptable scores a penalty that shrinks as the task
gets in: first the share of the task outside WF, then how far its farthest
part sticks out (and, for a path inside WF that breaks after a failure, the
share of lock angles at which it breaks, times the chord error), so the
search moves towards designs that contain the task before it maximises the
objective. When no design contains it, the result has ``success=False`` and
is the design that covers most of the task.

Per evaluation: one :func:`ftws.compute`, then the task's exact WF
membership at its vertices and the distances to WF's polygon
(:func:`ftws.taskfit.task_fit`, a few milliseconds), and for a path inside WF
the exact after-failure analysis (:func:`ftws.path_after_failure`).

Angles are in degrees here (a user-facing edge, as :func:`ftws.optimize`);
lengths in the units of the link lengths.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields

import numpy as np
import shapely

from . import validation
from .names import FAILURE_TOLERANT, JOINTS
from .objectives import Evaluation
from .optimizer import (
    DEFAULT_MAXITER,
    DEFAULT_POLISH_EVALS,
    DEFAULT_POPSIZE,
    OptimizeResult,
    Progress,
    optimize,
)
from .search_space import normalise_physical
from .taskfit import task_fit
from .taskpaths import PathVerdict, path_after_failure
from .tasks import Task, TaskReport, check_task
from .tolerances import REACH_SLACK, TWO_PI
from .workspace import Workspace

__all__ = [
    "TASK_OBJECTIVES",
    "TaskDesignResult",
    "TaskObjective",
    "check_reachable",
    "design_for_task",
    "reach_range",
]

#: The objectives of :func:`design_for_task`.
TASK_OBJECTIVES = ("margin", "area")

Pair = tuple[float, float]


# -- reach ---------------------------------------------------------------------------------
def _arc_extremes(radius_sq: float, amplitude: float, phase: float, interval: Pair | None) -> list:
    """Values of ``radius_sq + amplitude cos(q + phase)`` at its extremes for q in ``interval``.

    ``interval`` is ``(lo, span)`` in radians, None for the full circle.
    """
    if interval is None:
        return [radius_sq + amplitude, radius_sq - amplitude]
    lo, span = interval
    out = [radius_sq + amplitude * math.cos(lo + phase)]
    out.append(radius_sq + amplitude * math.cos(lo + span + phase))
    for target, sign in ((0.0, 1.0), (math.pi, -1.0)):  # cos = +1 and -1
        if (target - phase - lo) % TWO_PI <= span:
            out.append(radius_sq + sign * amplitude)
    return out


def reach_range(
    links: Sequence[float], physical: Sequence[Sequence[float] | None] | None = None
) -> tuple[float, float]:
    """The nearest and farthest the tool point comes to the base within the physical limits.

    ``|x|`` depends on joints 2 and 3 only. Over the box ``B2 x B3`` its
    extremes lie where the links are collinear (``q2, q3`` in ``{0, pi}``),
    where the tool point is at the base, or on the box's edges, where one
    joint is at a limit and ``|x|**2 = a + b cos(q + c)`` in the other; all
    are closed forms. Without physical limits this is
    ``(max(0, 2 max(l) - sum(l)), sum(l))``: the full workspace's annulus.

    Parameters
    ----------
    links : sequence of 3 floats
    physical : None, or sequence of 3 (pair or None)
        Physical limits in degrees (joint 1's do not matter).

    Returns
    -------
    (float, float)
        ``(r_min, r_max)`` in the units of the links.

    Examples
    --------
    >>> reach_range((1, 1, 3))
    (1.0, 5.0)
    >>> r_min, r_max = reach_range((1, 1, 1), [None, (-90, 90), (-90, 90)])
    >>> round(r_min, 12), r_max  # folded at most 90 degrees per joint: never at the base
    (1.0, 3.0)
    """
    lengths = validation.link_lengths(links)
    phys, _ = normalise_physical(lengths, physical, JOINTS)
    l1, l2, l3 = lengths
    boxes: list[Pair | None] = []
    for pair in (None, None) if phys is None else phys[1:]:
        if pair is None or pair[1] - pair[0] >= 360.0:
            boxes.append(None)
        else:
            boxes.append((math.radians(pair[0]), math.radians(pair[1] - pair[0])))
    box2, box3 = boxes

    def inside(q: float, box: Pair | None) -> bool:
        return box is None or (q - box[0]) % TWO_PI <= box[1]

    def tip_sq(q2: float, q3: float) -> float:
        x = (
            l1
            + l2 * complex(math.cos(q2), math.sin(q2))
            + l3 * complex(math.cos(q2 + q3), math.sin(q2 + q3))
        )
        return abs(x) ** 2

    values = [
        tip_sq(q2, q3)
        for q2 in (0.0, math.pi)
        for q3 in (0.0, math.pi)
        if inside(q2, box2) and inside(q3, box3)
    ]
    # The tool point at the base: the triangle l1, l2, l3 closes (two mirror poses).
    if l1 <= l2 + l3 and l2 <= l1 + l3 and l3 <= l1 + l2:
        c2 = (l3 * l3 - l1 * l1 - l2 * l2) / (2 * l1 * l2)  # |l1 + l2 e(q2)| = l3
        q2 = math.acos(min(max(c2, -1.0), 1.0))
        for sign in (1.0, -1.0):
            elbow = l1 + l2 * complex(math.cos(sign * q2), math.sin(sign * q2))
            q3 = math.atan2(-elbow.imag, -elbow.real) - sign * q2  # l3 e(q2 + q3) = -elbow
            if inside(sign * q2, box2) and inside(q3, box3):
                values.append(0.0)
    # Edges: joint 2 at a limit (the tip on a circle of radius l3 about s = l1 + l2 e(b)),
    # then joint 3 at a limit (a circle of radius |t|, t = l2 + l3 e(b), about l1 e(q2)).
    for b in () if box2 is None else (box2[0], box2[0] + box2[1]):
        s = l1 + l2 * complex(math.cos(b), math.sin(b))
        phase = b - math.atan2(s.imag, s.real)
        values += _arc_extremes(abs(s) ** 2 + l3 * l3, 2 * l3 * abs(s), phase, box3)
    for b in () if box3 is None else (box3[0], box3[0] + box3[1]):
        t = l2 + l3 * complex(math.cos(b), math.sin(b))
        values += _arc_extremes(
            l1 * l1 + abs(t) ** 2, 2 * l1 * abs(t), math.atan2(t.imag, t.real), box2
        )
    lo, hi = min(values), max(values)
    return math.sqrt(max(lo, 0.0)), math.sqrt(max(hi, 0.0))


def _nearest_to_base(task: Task) -> tuple[int | None, tuple[float, float], float]:
    """The task's point nearest the base: its row (None between vertices), the point, distance."""
    verts = task.vertices
    dist = np.hypot(verts[:, 0], verts[:, 1])
    k = int(np.argmin(dist))
    if task.kind == "points":
        return k, (float(verts[k, 0]), float(verts[k, 1])), float(dist[k])
    base = shapely.Point(0.0, 0.0)
    geom = task.geometry
    if task.kind == "area" and geom.covers(base):
        return None, (0.0, 0.0), 0.0
    near = shapely.get_coordinates(shapely.shortest_line(geom, base))[0]
    d = float(math.hypot(near[0], near[1]))
    if d < dist[k]:
        return None, (float(near[0]), float(near[1])), d
    return k, (float(verts[k, 0]), float(verts[k, 1])), float(dist[k])


def _where(index: int | None, point: tuple[float, float]) -> str:
    label = f"#{index} " if index is not None else "between vertices, "
    return f"{label}({point[0]:.6g}, {point[1]:.6g})"


def check_reachable(
    task: Task,
    links: Sequence[float],
    physical: Sequence[Sequence[float] | None] | None = None,
    *,
    optimize_links: bool = False,
    total_length: float | None = None,
) -> None:
    """Refuse a task with a point no design can reach: beyond the reach, or in the hole.

    With ``optimize_links`` the reach is the total length and no hole is
    assumed (some split of the total reaches the base).

    Raises
    ------
    ValueError
        Naming the point (its row in ``task.vertices``, or "between
        vertices") and the reach.

    Examples
    --------
    >>> check_reachable(Task(points=[(1.0, 0.5), (3.5, 0.0)]), (1, 1, 1))
    Traceback (most recent call last):
    ...
    ValueError: task point #1 (3.5, 0) is 3.5 from the base, beyond the arm's reach 3 (l1 + l2 + l3): no design can reach it
    >>> check_reachable(Task(path=[(-0.5, 0.2), (0.5, 0.2)]), (1, 1, 3))
    Traceback (most recent call last):
    ...
    ValueError: task point between vertices, (0, 0.2) is 0.2 from the base, inside the hole of radius 1 around the base that the arm never reaches (2 max(l) - (l1 + l2 + l3)): no design can reach it
    """  # noqa: E501
    if optimize_links:
        total = float(sum(validation.link_lengths(links)))
        if total_length is not None:
            total = validation.number(total_length, "total_length")
        r_min, r_max = 0.0, total
        far_what, near_what = "the total length", ""
    else:
        r_min, r_max = reach_range(links, physical)
        free = physical is None or all(p is None for p in list(physical)[1:])
        far_what = "l1 + l2 + l3" if free else "the farthest within the physical limits"
        near_what = (
            "2 max(l) - (l1 + l2 + l3)"
            if free
            else "the nearest the tool point comes within the physical limits"
        )
    slack = REACH_SLACK * r_max
    verts = task.vertices
    dist = np.hypot(verts[:, 0], verts[:, 1])
    k = int(np.argmax(dist))
    if dist[k] > r_max + slack:
        raise ValueError(
            f"task point {_where(k, (float(verts[k, 0]), float(verts[k, 1])))} is "
            f"{dist[k]:.6g} from the base, beyond the arm's reach {r_max:.6g} ({far_what}): "
            "no design can reach it"
        )
    if r_min > slack:
        index, point, d = _nearest_to_base(task)
        if d < r_min - slack:
            raise ValueError(
                f"task point {_where(index, point)} is {d:.6g} from the base, inside the hole "
                f"of radius {r_min:.6g} around the base that the arm never reaches "
                f"({near_what}): no design can reach it"
            )


# -- the objective -------------------------------------------------------------------------
def _broken_share(verdicts: Sequence[PathVerdict], ws: Workspace) -> float:
    """The share of lock angles after which the path breaks, averaged over the failure set."""
    if not verdicts:
        return 0.0
    total = 0.0
    for v in verdicts:
        span = ws.robot.artificial[v.joint - 1].span
        if not v.breaks:
            continue
        if span <= 0.0:
            total += 1.0
            continue
        total += min(sum(b.lock_range[1] - b.lock_range[0] for b in v.breaks) / span, 1.0)
    return total / len(verdicts)


@dataclass(frozen=True, eq=False)
class TaskObjective:
    """Keep a task failure tolerant; maximise its margin (``"margin"``) or WF's area (``"area"``).

    A design is acceptable when :func:`ftws.check_task` finds the task
    failure tolerant there and, for a path or an area (tested against WF's
    polygon), its margin exceeds the margin's error bound, so that the
    polygon's chord error cannot hide a part outside the exact WF.

    The merit the search maximises (see the module docstring): the score for
    an acceptable design; ``-broken * chord - short`` for a task inside WF
    that is not acceptable (``broken``: the share of lock angles after which
    a path breaks; ``short``: how far the margin falls short of its error
    bound); and ``scale * (coverage - 1) + margin - chord`` for a task partly
    outside WF (the margin clipped at ``-2 scale``): more of the task inside
    first, then less sticking out. A design the engine fails on gets
    ``-4 scale``, below all of these.

    Parameters
    ----------
    task : Task
    name : {"margin", "area"}
    scale : float
        A length as large as the task's distances: the reach in
        :func:`design_for_task`.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> e = TaskObjective(Task(points=[(0.0, 2.1)]), "margin", 4.0).evaluate(ws)
    >>> e.acceptable, e.score > 0, e.merit == e.score, e.record["coverage"]
    (True, True, True, 1.0)
    >>> e = TaskObjective(Task(points=[(0.0, 2.1), (3.7, 1.3)]), "margin", 4.0).evaluate(ws)
    >>> e.acceptable, -4.0 < e.merit < 0.0, e.fallback[0]  # half of the points in WF
    (False, True, 0.5)
    """

    task: Task
    name: str
    scale: float

    @property
    def label(self) -> str:
        """``"margin"`` or ``"WF area"``."""
        return "margin" if self.name == "margin" else "WF area"

    @property
    def failed(self) -> Evaluation:
        """Merit ``-4 scale``, unacceptable, no coverage."""
        floor = -4.0 * self.scale
        return Evaluation(
            score=-math.inf if self.name == "margin" else 0.0,
            acceptable=False,
            merit=floor,
            fallback=(0.0, floor),
        )

    def evaluate(self, ws: Workspace) -> Evaluation:
        """The task's fit in WF and, for a path inside it, the after-failure verdicts."""
        fit = task_fit(ws, self.task)
        broken = 0.0
        if fit.inside and self.task.kind == "path":
            broken = _broken_share(path_after_failure(ws.robot, self.task.xy), ws)
        # Points are tested exactly; a path or an area against WF's polygon, so it
        # counts only when inside by more than the margin's error bound.
        short = 0.0 if self.task.kind == "points" else max(fit.margin_error - fit.margin, 0.0)
        ok = fit.inside and broken == 0.0 and short == 0.0
        area = ws.area(FAILURE_TOLERANT)
        score = fit.margin if self.name == "margin" else area
        chord = float(ws.max_error)
        if ok:
            merit = score
        elif fit.inside:  # just below acceptable: a path that breaks, or too close to call
            merit = -broken * chord - short
        else:
            sticks_out = max(fit.margin, -2.0 * self.scale)  # -inf for an empty WF
            merit = self.scale * (fit.coverage - 1.0) + sticks_out - chord
        return Evaluation(
            score=score,
            acceptable=ok,
            merit=merit,
            fallback=(fit.coverage, merit),
            record={
                "margin": fit.margin,
                "coverage": fit.coverage,
                "broken": broken,
                "WF": area,
            },
        )


# -- the result and the search -------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class TaskDesignResult(OptimizeResult):
    """The best design for a task: an :class:`~ftws.optimizer.OptimizeResult` and its task report.

    Every field of :class:`~ftws.optimizer.OptimizeResult` reads as it does
    for :func:`ftws.optimize` (``design``, ``area``: WF's exact area,
    ``success``: an acceptable design was found, ``score``: the margin or
    WF's area, ``objective``: ``"margin"`` or ``"area"``), plus:

    Attributes
    ----------
    task_report : TaskReport
        :func:`ftws.check_task` of the task on the best design.
    coverage : float
        The share of the task inside WF on that design: of its points, of a
        path's length, of an area.
    message : str
        One line: what was found, or why no design contains the task.
    """

    task_report: TaskReport
    coverage: float
    message: str

    def to_dict(self) -> dict[str, object]:
        """The result and the task report's summary as plain data, ready for JSON."""
        data = super().to_dict()
        data.update(
            coverage=self.coverage,
            message=self.message,
            task_report=self.task_report.summary(),
        )
        return data


def _noun(task: Task) -> str:
    if task.kind == "points":
        n = len(task.xy)
        return "the point" if n == 1 else f"all {n} points"
    return f"the {task.kind}"


def _message(result: OptimizeResult, report: TaskReport, coverage: float) -> str:
    task = report.task
    if result.success:
        verb = "lie" if task.kind == "points" and len(task.xy) > 1 else "lies"
        text = (
            f"{_noun(task)} {verb} in WF with margin {report.margin:.4g} "
            f"(+- {report.margin_error:.2g}); WF area {result.area:.6g}"
        )
        if task.kind == "path":
            text += "; it can be followed after every failure of F"
        return text
    head = f"no limits found put {_noun(task)} in WF"
    if result.stopped:
        head = "stopped before " + head
    if report.inside:
        broken = next(b for v in report.after_failure for b in v.breaks)
        lo, hi = (math.degrees(a) for a in broken.lock_range)
        return (
            f"{head} so that it survives every failure: at best it lies in WF but breaks "
            f"after joint {broken.joint} locks in ({lo:.2f}, {hi:.2f}) deg ({broken.cause})"
        )
    text = f"{head}; the best design covers {coverage:.1%} of the {task.kind}"
    if report.reasons:
        first = report.reasons[0]
        where = f"#{first.index}" if first.index is not None else "between vertices"
        text += (
            f"; ({first.point[0]:.4g}, {first.point[1]:.4g}) {where} is outside WF: {first.reason}"
        )
    return text


def design_for_task(
    links: Sequence[float],
    task: Task,
    failures: Sequence[int] = JOINTS,
    physical: Sequence[Sequence[float] | None] | None = None,
    symmetric: bool = True,
    objective: str = "margin",
    fixed: Mapping[int, Sequence[float]] | None = None,
    optimize_links: bool = False,
    total_length: float | None = None,
    seed: int = 0,
    progress: Progress | None = None,
    *,
    connected: bool = False,
    maxiter: int = DEFAULT_MAXITER,
    popsize: int = DEFAULT_POPSIZE,
    polish_evals: int = DEFAULT_POLISH_EVALS,
    bounds: Mapping[int | str, Sequence[float]] | None = None,
    initial: Sequence[Sequence[Sequence[float]]] | None = None,
) -> TaskDesignResult:
    """Find artificial limits (and optionally link lengths) that make a task failure tolerant.

    A user-facing edge: angles in and out are in **degrees**. The search is
    :func:`ftws.optimize` with a :class:`TaskObjective` (see the module
    docstring): acceptable designs are those where ``check_task(ws,
    task).ok`` (for a path or an area, with the margin beyond its error
    bound); among them it maximises the task's margin in WF
    (``objective="margin"``) or WF's area (``"area"``).

    Parameters
    ----------
    links : sequence of 3 floats
    task : Task
        Points, a path or an area (``ftws.Task``), in the units of the links.
    failures, physical, symmetric, fixed, optimize_links, total_length, seed
        As in :func:`ftws.optimize`.
    objective : {"margin", "area"}
        What to maximise once the task is failure tolerant.
    progress : callable(fraction, best_score), optional
        As in :func:`ftws.optimize`; ``best_score`` is the best margin (or
        WF area) of an acceptable design so far, 0 before any.
    connected : bool
        Also ask WF to be in one piece (default: no, only the task matters).
    maxiter, popsize, polish_evals, bounds, initial
        As in :func:`ftws.optimize` (``initial``: warm starts, each 3
        artificial-limit pairs in degrees).

    Returns
    -------
    TaskDesignResult
        ``success`` is False when no design evaluated contains the task;
        the result is then the design covering most of it, and ``message``
        says how much and why the rest is outside.

    Raises
    ------
    ValueError
        Before any search: a task point no design can reach (beyond the
        reach, or in the hole around the base; naming the point and the
        reach), an unknown ``objective``, and whatever :func:`ftws.optimize`
        refuses.
    TypeError
        When ``task`` is not a :class:`ftws.Task`.

    Examples
    --------
    >>> task = Task(points=[(0.0, 2.1), (0.5, 2.3)])
    >>> r = design_for_task((1, 2, 1), task, fixed={1: (-11, 11), 2: (-100, 100)},
    ...                     maxiter=1, popsize=3, polish_evals=5)
    >>> r.success, r.task_report.ok, r.score == r.task_report.margin > 0
    (True, True, True)
    >>> design_for_task((1, 2, 1), Task(points=[(4.5, 0.0)]))
    Traceback (most recent call last):
    ...
    ValueError: task point #0 (4.5, 0) is 4.5 from the base, beyond the arm's reach 4 (l1 + l2 + l3): no design can reach it
    """  # noqa: E501
    if not isinstance(task, Task):
        raise TypeError(
            "design_for_task takes a Task (ftws.Task(points=...), path=... or area=...), "
            f"got {type(task).__name__}"
        )
    if objective not in TASK_OBJECTIVES:
        raise ValueError(
            f"objective must be one of {', '.join(TASK_OBJECTIVES)}, got {objective!r}"
        )
    normalise_physical(links, physical, failures)  # the engine's messages first
    check_reachable(
        task, links, physical, optimize_links=bool(optimize_links), total_length=total_length
    )
    reach = float(sum(validation.link_lengths(links)))
    if optimize_links and total_length is not None:
        reach = validation.number(total_length, "total_length")
    goal = TaskObjective(task, objective, scale=float(reach))
    result = optimize(
        links,
        failures,
        physical,
        symmetric=symmetric,
        connected=connected,
        fixed=fixed,
        optimize_links=optimize_links,
        total_length=total_length,
        seed=seed,
        maxiter=maxiter,
        popsize=popsize,
        polish_evals=polish_evals,
        bounds=bounds,
        progress=progress,
        initial=initial,
        objective=goal,
    )
    report = check_task(result.workspace(), task)
    coverage = float(result.record.get("coverage", task_fit(result.workspace(), task).coverage))
    values = {f.name: getattr(result, f.name) for f in fields(result)}
    return TaskDesignResult(
        **values,
        task_report=report,
        coverage=coverage,
        message=_message(result, report, coverage),
    )
