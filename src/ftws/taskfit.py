"""How a task sits in one region: what lies outside it, how deep, and the task's margin in WF.

:func:`task_fit` is the WF part of :func:`ftws.check_task` on its own: whether
the task lies in WF, its signed margin and the share of it inside, from one
membership test of the task's vertices and WF's polygon. It is what
:func:`ftws.design_for_task` asks of every design it evaluates (a few
milliseconds beside the :func:`ftws.compute` of the design), and
:func:`ftws.check_task` builds its report on the same functions, so the two
always agree. :func:`outside_stretches` finds the parts of a path or an
area outside any region's polygon and how far they stick out.

Coordinates are in the units of the link lengths.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import shapely

from .names import FAILURE_TOLERANT

if TYPE_CHECKING:
    from .tasks import Task
    from .workspace import Workspace

__all__ = ["DEPTH_SAMPLES", "TaskFit", "empty_like", "outside_stretches", "task_fit"]

Array = npt.NDArray[np.float64]

#: Samples per stretch outside a region when measuring how far it sticks out.
DEPTH_SAMPLES = 1000


def _samples(part: shapely.Geometry, step: float) -> Array:
    """Points on a line, or on and inside a polygon, at most about ``step`` apart."""
    edge = shapely.get_coordinates(shapely.segmentize(part, step))
    if part.geom_type not in ("Polygon", "MultiPolygon"):
        return edge
    x0, y0, x1, y1 = part.bounds
    xs, ys = np.arange(x0, x1 + step, step), np.arange(y0, y1 + step, step)
    gx, gy = (a.ravel() for a in np.meshgrid(xs, ys))
    inner = shapely.contains_xy(part, gx, gy)
    return np.concatenate([edge, np.stack([gx[inner], gy[inner]], axis=1)])


def _sample_step(part: shapely.Geometry, chord: float) -> float:
    if part.geom_type in ("Polygon", "MultiPolygon"):
        x0, y0, x1, y1 = part.bounds
        size = math.sqrt(max((x1 - x0) * (y1 - y0), 0.0) / DEPTH_SAMPLES)
        size = max(size, part.length / DEPTH_SAMPLES)
    else:
        size = part.length / DEPTH_SAMPLES
    return max(chord, size)


def outside_stretches(
    ws: Workspace, name: str, task: Task, chord: float
) -> tuple[list[shapely.Geometry], list[tuple[float, Array]], float]:
    """The parts of a path or area outside region ``name``, how deep, and the sampling step.

    A part that leaves the polygon by more than the chord error is outside
    the exact region; a shallower one counts only if the exact test fails at
    its deepest point. Returns the parts, ``(depth, deepest point)`` for
    each, and the largest sampling step used.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> path = ftws.Task(path=[(0.0, 2.1), (0.0, 5.0)])  # (0, 5) is 1 beyond the reach
    >>> parts, depths, step = outside_stretches(ws, "W0", path, ws.max_error)
    >>> len(parts), depths[0][0] >= 1.0
    (1, True)
    """
    region = ws.geometry(name)
    geom = task.geometry
    diff = geom if region.is_empty else shapely.difference(geom, region)
    dim = 1 if task.kind == "path" else 2
    parts = [
        p for p in shapely.get_parts(diff) if not p.is_empty and shapely.get_dimensions(p) == dim
    ]
    kept: list[shapely.Geometry] = []
    depths: list[tuple[float, Array]] = []
    worst_step = 0.0
    for part in parts:
        step = _sample_step(part, chord)
        pts = _samples(part, step)
        if region.is_empty:
            depth, deepest = math.inf, pts[0]
        else:
            dist = shapely.distance(shapely.points(pts), region)
            k = int(np.argmax(dist))
            depth, deepest = float(dist[k]), pts[k]
        if depth <= chord and ws.contains(name, deepest[None])[0]:
            continue
        kept.append(part)
        depths.append((depth, deepest))
        worst_step = max(worst_step, step)
    return kept, depths, worst_step


def empty_like(kind: str) -> shapely.Geometry:
    """The empty geometry of a task's kind: MultiPoint, MultiLineString or MultiPolygon."""
    if kind == "points":
        return shapely.MultiPoint()
    if kind == "path":
        return shapely.MultiLineString()
    return shapely.MultiPolygon()


@dataclass(frozen=True, eq=False)
class TaskFit:
    """How a task sits in WF (see :func:`task_fit`).

    Attributes
    ----------
    inside : bool
        The whole task lies in WF (exact for points; for a path or an area
        the polygon within the chord error plus the exact tests at the vertices).
    margin : float
        Signed distance from the task to WF's boundary: positive inside by
        that much, negative by as much as the farthest part sticks out,
        ``-inf`` when WF is empty.
    margin_error : float
        Bound on the error of ``margin``.
    coverage : float
        The share of the task inside WF: of its points (counted), of a
        path's length, of an area's area (polygons).
    outside_indices : tuple of int
        Rows of ``task.vertices`` outside WF (exact tests).
    outside_part : shapely.Geometry
        What lies outside WF: the points, stretches or parts of the area.
    deepest : tuple of (float, ndarray)
        For each stretch outside WF, how far it sticks out and its deepest point.
    """

    inside: bool
    margin: float
    margin_error: float
    coverage: float
    outside_indices: tuple[int, ...]
    outside_part: shapely.Geometry
    deepest: tuple[tuple[float, Array], ...]


def task_fit(ws: Workspace, task: Task, wf_member: npt.NDArray[np.bool_] | None = None) -> TaskFit:
    """Whether a task lies in WF, its signed margin and the share of it inside.

    Parameters
    ----------
    ws : Workspace
    task : Task
    wf_member : ndarray of bool, shape (N,), optional
        The exact WF membership of ``task.vertices`` when already known
        (else ``ws.contains("WF", task.vertices)``).

    Returns
    -------
    TaskFit

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> fit = task_fit(ws, ftws.Task(points=[(0.0, 2.1), (3.7, 1.3)]))
    >>> fit.inside, fit.coverage, fit.outside_indices, fit.margin < 0
    (False, 0.5, (1,), True)
    """
    chord = float(ws.max_error)
    verts = task.vertices
    member = ws.contains(FAILURE_TOLERANT, verts) if wf_member is None else wf_member
    outside = tuple(np.flatnonzero(~member).tolist())
    wf_geom = ws.geometry(FAILURE_TOLERANT)
    wf_edge = wf_geom.boundary

    def edge_distance(xy: Array) -> Array:
        if wf_geom.is_empty:
            return np.full(len(xy), math.inf)
        return shapely.distance(shapely.points(xy), wf_edge)

    if task.kind == "points":
        dist = edge_distance(verts)
        return TaskFit(
            inside=not outside,
            margin=float(np.min(np.where(member, dist, -dist))),
            margin_error=chord,
            coverage=1.0 - len(outside) / len(verts),
            outside_indices=outside,
            outside_part=shapely.multipoints(verts[~member]) if outside else empty_like("points"),
            deepest=(),
        )
    kept, depths, step = outside_stretches(ws, FAILURE_TOLERANT, task, chord)
    part = shapely.union_all(kept) if kept else empty_like(task.kind)
    inside = not outside and not depths
    if inside:
        margin = float(shapely.distance(task.geometry, wf_edge))
    elif wf_geom.is_empty:
        margin = -math.inf
    else:
        sticks_out = [d for d, _ in depths] + edge_distance(verts[list(outside)]).tolist()
        margin = -max(sticks_out)
    geom = task.geometry
    if task.kind == "path":
        coverage = 1.0 - float(part.length) / float(geom.length)
    else:
        inter = 0.0 if wf_geom.is_empty else shapely.intersection(geom, wf_geom).area
        coverage = float(inter / geom.area)
    return TaskFit(
        inside=bool(inside),
        margin=margin,
        margin_error=chord + step,
        coverage=coverage,
        outside_indices=outside,
        outside_part=part,
        deepest=tuple(depths),
    )
