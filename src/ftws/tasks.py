"""Tasks: points, a path or an area that must stay reachable after any one joint locks.

A :class:`Task` is what a robot designer starts from: "these points, this
path, this area must still be reachable after a failure". :func:`check_task`
(or :meth:`ftws.Workspace.check_task`) compares it with one design's WF and
returns a :class:`TaskReport`:

* points: the exact membership tests, point by point, with the reason of
  :meth:`~ftws.Workspace.explain` for every point outside WF;
* a path or an area: containment in each region's polygon, whose edges lie
  within the chord error ``ws.max_error`` of the exact arcs, together with
  the exact tests at the task's vertices (and at the deepest point of any
  stretch that leaves the polygon by less than the chord error);
* a path, in addition: whether the healthy joints can still follow it after
  each joint of the failure set locks (:func:`ftws.taskpaths.path_after_failure`).

Coordinates are in the units of the link lengths; lock angles are radians in
the records and degrees only in :meth:`TaskReport.summary` and
:meth:`TaskReport.describe`, which are for people and files. The file
formats (CSV, GeoJSON) live in :mod:`ftws.taskfiles`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
import shapely

from .names import FAILURE_TOLERANT, JOINTS, PRE_FAILURE, REGION_NAMES, post_failure_region
from .taskfiles import (
    MAX_TASK_POINTS,
    TASK_KINDS,
    check_file_type,
    check_kind,
    check_size,
    csv_text,
    geojson_from_rings,
    read_csv,
    read_geojson,
)
from .taskfit import empty_like, outside_stretches, task_fit
from .taskpaths import PathVerdict, path_after_failure

if TYPE_CHECKING:
    from .workspace import Verdict, Workspace

__all__ = [
    "MAX_EXPLAINED",
    "MAX_TASK_POINTS",
    "TASK_KINDS",
    "PointReason",
    "Task",
    "TaskReport",
    "check_task",
]

Array = npt.NDArray[np.float64]

#: At most this many points outside WF get an :meth:`~ftws.Workspace.explain` reason
#: (each costs a few milliseconds); the rest are counted in ``TaskReport.unexplained``.
MAX_EXPLAINED = 1000


# -- input checks ----------------------------------------------------------------------


def _as_coordinates(value: object, field: str) -> Array:
    """An (N, 2) float array of finite numbers, or ValueError naming ``field``."""
    try:
        xy = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{field} must be an (N, 2) array of numbers, got {value!r}") from None
    if xy.ndim == 1 and xy.shape == (2,) and field == "Task.points":
        xy = xy[None]
    if xy.size == 0:
        raise ValueError(f"{field} is empty: a task needs at least one point")
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise ValueError(f"{field} must have shape (N, 2), got shape {xy.shape}")
    check_size(len(xy), field)
    finite = np.all(np.isfinite(xy), axis=1)
    if not np.all(finite):
        row = int(np.flatnonzero(~finite)[0])
        raise ValueError(
            f"{field}: coordinates must be finite numbers, got {xy[row].tolist()} in row {row}"
        )
    return xy


def _geometry_types(value: object) -> str | None:
    return value.geom_type if isinstance(value, shapely.Geometry) else None


def _points_from(value: object) -> Array:
    kind = _geometry_types(value)
    if kind is not None:
        if kind not in ("Point", "MultiPoint"):
            raise ValueError(f"Task.points: expected a Point or MultiPoint, got a {kind}")
        if shapely.is_empty(value):
            raise ValueError("Task.points is empty: a task needs at least one point")
        value = shapely.get_coordinates(value)
    return _as_coordinates(value, "Task.points")


def _path_from(value: object) -> Array:
    kind = _geometry_types(value)
    if kind is not None:
        if kind not in ("LineString", "LinearRing"):
            raise ValueError(f"Task.path: expected a LineString, got a {kind}")
        value = shapely.get_coordinates(value)
    xy = _as_coordinates(value, "Task.path")
    distinct = 1 + int(np.count_nonzero(np.any(np.diff(xy, axis=0) != 0, axis=1)))
    if distinct < 2:
        raise ValueError(f"Task.path needs at least two distinct vertices, got {distinct}")
    return xy


def _ring(xy: Array) -> Array:
    """A ring without its closing vertex."""
    if len(xy) > 1 and np.array_equal(xy[0], xy[-1]):
        return xy[:-1]
    return xy


def _area_from(value: object) -> tuple[Array, tuple[Array, ...]]:
    kind = _geometry_types(value)
    holes: list[Array] = []
    if kind is not None:
        if kind != "Polygon":
            raise ValueError(f"Task.area: expected a Polygon, got a {kind}")
        if shapely.is_empty(value):
            raise ValueError("Task.area is empty: a task needs at least one point")
        assert isinstance(value, shapely.Polygon)  # _geometry_types said so
        poly = value
        exterior = _ring(_as_coordinates(shapely.get_coordinates(poly.exterior), "Task.area"))
        for k, ring in enumerate(poly.interiors):
            holes.append(
                _ring(_as_coordinates(shapely.get_coordinates(ring), f"Task.area hole {k}"))
            )
    else:
        exterior = _ring(_as_coordinates(value, "Task.area"))
    check_size(len(exterior) + sum(len(h) for h in holes), "Task.area")
    if len(exterior) < 3:
        raise ValueError(f"Task.area needs at least 3 vertices, got {len(exterior)}")
    polygon = shapely.Polygon(exterior, holes)
    rel = exterior - exterior[0]
    cross = rel[1:, 0] * rel[:-1, 1] - rel[1:, 1] * rel[:-1, 0]
    if not np.any(cross != 0):
        raise ValueError("Task.area has zero area (its vertices are collinear)")
    if not polygon.is_valid:
        raise ValueError(
            f"Task.area must be a simple polygon (no self-crossing edges), "
            f"got: {shapely.is_valid_reason(polygon)}"
        )
    return exterior, tuple(holes)


def _readonly(xy: Array) -> Array:
    out = np.array(xy, dtype=float)
    out.flags.writeable = False
    return out


# -- the task ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False, init=False, repr=False)
class Task:
    """Points, a polyline path or a polygonal area that should lie in WF.

    Build it with exactly one keyword: ``Task(points=xy)``, ``Task(path=xy)``
    or ``Task(area=polygon)``, from an (N, 2) array (a single point may be
    given as ``(x, y)``) or a shapely Point/MultiPoint, LineString or Polygon
    (holes allowed); or read it with :meth:`from_file` / :meth:`from_geojson`.
    Coordinates are in the units of the link lengths.

    Attributes
    ----------
    kind : str
        ``"points"``, ``"path"`` or ``"area"``.
    xy : ndarray, shape (N, 2), read-only
        The points; the path's vertices in order; the area's outer ring
        (without repeating its first vertex).
    holes : tuple of ndarray, shape (M, 2), read-only
        An area's holes (empty otherwise).

    Raises
    ------
    ValueError
        For none or several of ``points``, ``path``, ``area``; an empty task;
        NaN or infinite coordinates; a path without two distinct vertices; a
        polygon that crosses itself or has no area; more than
        :data:`MAX_TASK_POINTS` points.

    Examples
    --------
    >>> Task(path=[(0.0, 2.0), (1.0, 2.0), (1.0, 1.5)])
    Task(kind='path', vertices=3)
    >>> Task(area=[(0, 0), (1, 1), (1, 0), (0, 1)])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: Task.area must be a simple polygon (no self-crossing edges), got: Self-int...
    """

    kind: str
    xy: Array
    holes: tuple[Array, ...]

    def __init__(self, *, points: object = None, path: object = None, area: object = None) -> None:
        given = [
            (k, v) for k, v in (("points", points), ("path", path), ("area", area)) if v is not None
        ]
        if len(given) != 1:
            names = ", ".join(k for k, _ in given) or "none"
            raise ValueError(f"Task takes exactly one of points=, path=, area=; got {names}")
        kind, value = given[0]
        holes: tuple[Array, ...] = ()
        if kind == "points":
            xy = _points_from(value)
        elif kind == "path":
            xy = _path_from(value)
        else:
            xy, holes = _area_from(value)
        object.__setattr__(self, "kind", kind)
        object.__setattr__(self, "xy", _readonly(xy))
        object.__setattr__(self, "holes", tuple(_readonly(h) for h in holes))

    def __repr__(self) -> str:
        return f"Task(kind={self.kind!r}, vertices={len(self.vertices)})"

    @property
    def vertices(self) -> Array:
        """Every vertex, shape (N, 2): the points, the path's vertices, or the area's rings.

        For an area the outer ring comes first, then each hole; indices in a
        :class:`TaskReport` refer to these rows.
        """
        if not self.holes:
            return self.xy
        return np.concatenate([self.xy, *self.holes])

    @property
    def geometry(self) -> shapely.Geometry:
        """The task as a shapely MultiPoint, LineString or Polygon."""
        if self.kind == "points":
            return shapely.multipoints(self.xy)
        if self.kind == "path":
            return shapely.LineString(self.xy)
        return shapely.Polygon(self.xy, list(self.holes))

    @property
    def length(self) -> float:
        """Arc length of a path (0 for points; the perimeter of an area)."""
        return 0.0 if self.kind == "points" else float(self.geometry.length)

    # -- files ---------------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: str | Path, kind: str | None = None) -> Task:
        """Read a task from a CSV or GeoJSON file.

        Parameters
        ----------
        path : str or Path
            ``.csv``: one ``x,y`` a line (commas, semicolons, tabs or spaces
            between the two numbers), an optional header line, ``#``
            comments and blank lines ignored. ``.geojson`` or ``.json``: a
            Point, MultiPoint, LineString or Polygon, a Feature holding one,
            or a FeatureCollection of them (all of one kind: any number of
            points, or one path, or one area).
        kind : {"points", "path", "area"}, optional
            What the rows of a CSV file are: points by default (or the kind
            ftws recorded when it wrote the file). For GeoJSON the geometry
            decides, and a different ``kind`` is an error.

        Raises
        ------
        ValueError
            For a missing or unreadable file, an unknown file type, a
            malformed file (naming the line or the feature), or a task that
            :class:`Task` refuses.

        Examples
        --------
        >>> Task.from_file("task.txt")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: Task file 'task.txt': unknown file type '.txt'; valid types are .csv, ...
        """
        name = str(path)
        suffix = check_file_type(path)
        check_kind(kind, "kind")
        try:
            with open(path, encoding="utf-8-sig") as handle:
                if suffix == ".csv":
                    xy, recorded = read_csv(handle, name)
                    try:
                        return cls(**{kind or recorded or "points": xy})
                    except ValueError as exc:
                        raise ValueError(f"{name}: {exc}") from None
                text = handle.read()
        except FileNotFoundError:
            raise ValueError(f"Task file {name!r} does not exist") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"Task file {name!r} cannot be read: {exc}") from None
        return cls.from_geojson(text, kind, source=name)

    @classmethod
    def from_geojson(
        cls,
        data: str | bytes | Mapping[str, Any],
        kind: str | None = None,
        *,
        source: str = "GeoJSON",
    ) -> Task:
        """Build a task from GeoJSON text or an already parsed GeoJSON object.

        See :meth:`from_file` for what is accepted; ``source`` names the
        input in error messages.

        Examples
        --------
        >>> Task.from_geojson('{"type": "LineString", "coordinates": [[0, 2], [1, 2]]}')
        Task(kind='path', vertices=2)
        >>> Task.from_geojson('{"type": "MultiPolygon", "coordinates": []}')  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: GeoJSON: geometry: unsupported type 'MultiPolygon'; valid types are Point, ...
        """
        found, rings = read_geojson(data, kind, source)
        if found == "area":
            return cls(area=shapely.Polygon(rings[0], rings[1:]))
        return cls(**{found: rings[0]})

    def to_geojson(self) -> dict[str, Any]:
        """The task as a GeoJSON FeatureCollection of one Feature (plain data).

        Examples
        --------
        >>> Task(points=[(1.0, 2.0)]).to_geojson()["features"][0]["geometry"]
        {'type': 'MultiPoint', 'coordinates': [[1.0, 2.0]]}
        """
        return geojson_from_rings(self.kind, (self.xy, *self.holes))

    def to_file(self, path: str | Path) -> None:
        """Write the task as ``.csv`` (points, a path, or an area without holes) or GeoJSON.

        :meth:`from_file` reads it back unchanged: the CSV records the kind
        in a ``# ftws task: <kind>`` comment, and floats are written exactly.

        Raises
        ------
        ValueError
            For an unknown file type, or an area with holes written as CSV.
        """
        name = str(path)
        if check_file_type(path) == ".csv":
            if self.holes:
                raise ValueError(
                    f"Task file {name!r}: a CSV file holds one ring, and this area has "
                    f"{len(self.holes)} hole(s); write .geojson instead"
                )
            text = csv_text(self.kind, self.xy)
        else:
            text = json.dumps(self.to_geojson()) + "\n"
        Path(path).write_text(text, encoding="utf-8")


# -- the report --------------------------------------------------------------------------


def _rebuild(cls: type, values: dict[str, Any], mappings: tuple[str, ...]) -> Any:
    for name in mappings:
        values[name] = MappingProxyType(values[name])
    return cls(**values)


class _Picklable:
    """Pickle a frozen dataclass whose read-only mappings (``MappingProxyType``) cannot be.

    Reports cross process boundaries (a design search in a worker process).
    """

    def __reduce__(self) -> tuple[Any, ...]:
        values = {f.name: getattr(self, f.name) for f in fields(self)}  # type: ignore[arg-type]  # a dataclass
        mappings = tuple(k for k, v in values.items() if isinstance(v, MappingProxyType))
        for name in mappings:
            values[name] = dict(values[name])
        return (_rebuild, (type(self), values, mappings))


@dataclass(frozen=True, eq=False)
class PointReason(_Picklable):
    """Why one point of a task is outside WF: the verdicts of :meth:`~ftws.Workspace.explain`.

    Attributes
    ----------
    point : (float, float)
    index : int or None
        Its row in ``task.vertices``; ``None`` for the deepest point of a
        stretch of a path or area that leaves WF between vertices.
    verdicts : mapping of region name to Verdict
    """

    point: tuple[float, float]
    index: int | None
    verdicts: Mapping[str, Verdict]

    @property
    def reason(self) -> str:
        """One line: the regions the point misses, and after which lock angles."""
        wf = self.verdicts[FAILURE_TOLERANT]
        parts = [wf.reason]
        for name in REGION_NAMES:
            verdict = self.verdicts[name]
            if name != FAILURE_TOLERANT and not verdict.member and name in wf.reason:
                parts.append(f"{name}: {verdict.reason}")
        return "; ".join(parts)


@dataclass(frozen=True, eq=False)
class TaskReport(_Picklable):
    """How a task fares against one design's WF (see :func:`check_task`).

    Attributes
    ----------
    task : Task
    ok : bool
        The task is failure tolerant: ``inside``, and for a path, every
        failure of the failure set leaves it followable (``after_failure``).
    inside : bool
        The whole task lies in WF: exact for points; for a path or an area,
        decided by the region polygon within ``chord_error`` plus the exact
        tests at the vertices.
    outside_indices : mapping of region name to tuple of int
        Rows of ``task.vertices`` outside each region, by the exact tests.
    outside_parts : mapping of region name to shapely geometry
        What lies outside each region: the points (MultiPoint), or the
        stretches of the path (lines) or parts of the area (polygons) outside
        the region's polygon, up to ``chord_error``.
    margin : float
        Signed distance from the task to WF's boundary: positive when the
        task is inside, by that much; negative when part of it is outside, by
        as much as the farthest part sticks out; ``-inf`` when WF is empty.
    margin_error : float
        Bound on the error of ``margin``: the chord error, plus the sampling
        step used to find how far an outside stretch sticks out.
    coverage : float or None
        For an area: the share of its area inside WF (polygon areas; off by at
        most WF's perimeter within the task times ``chord_error``).
    chord_error : float
        Largest distance between a region's polygon and its exact arcs.
    reasons : tuple of PointReason
        For points (or vertices) outside WF, in order, then the deepest
        point of each stretch outside WF: why.
    unexplained : int
        Points outside WF left without a reason (beyond :data:`MAX_EXPLAINED`).
    after_failure : tuple of PathVerdict
        For a path: one verdict per joint of the failure set (see
        :func:`ftws.taskpaths.path_after_failure`); empty otherwise.
    """

    task: Task
    ok: bool
    inside: bool
    outside_indices: Mapping[str, tuple[int, ...]]
    outside_parts: Mapping[str, shapely.Geometry]
    margin: float
    margin_error: float
    coverage: float | None
    chord_error: float
    reasons: tuple[PointReason, ...]
    unexplained: int
    after_failure: tuple[PathVerdict, ...]

    def summary(self) -> dict[str, Any]:
        """The report as plain data, ready for JSON (lock angles in degrees).

        Examples
        --------
        >>> import ftws
        >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> report = ws.check_task(Task(points=[(0.0, 2.1), (3.7, 1.3)]))
        >>> s = report.summary()
        >>> s["ok"], s["outside"]["WF"]["indices"], s["reasons"][0]["reason"][:22]
        (False, [1], 'not in W1, W2, W3; W1:')
        """
        outside: dict[str, dict[str, Any]] = {}
        for name in REGION_NAMES:
            entry: dict[str, Any] = {"indices": list(self.outside_indices[name])}
            part = self.outside_parts[name]
            if self.task.kind == "path":
                entry["length"] = float(part.length)
            elif self.task.kind == "area":
                entry["area"] = float(part.area)
            outside[name] = entry
        return {
            "kind": self.task.kind,
            "vertices": len(self.task.vertices),
            "ok": self.ok,
            "inside": self.inside,
            "margin": self.margin if math.isfinite(self.margin) else None,
            "margin_error": self.margin_error,
            "coverage": self.coverage,
            "chord_error": self.chord_error,
            "outside": outside,
            "reasons": [
                {"point": list(r.point), "index": r.index, "reason": r.reason} for r in self.reasons
            ],
            "unexplained": self.unexplained,
            "after_failure": [_verdict_summary(v) for v in self.after_failure],
        }

    def describe(self, *, outside: bool = True) -> str:
        """A few lines for a person: the verdict, the margin, what is outside and why.

        ``outside=False`` leaves out the lines of what lies outside each
        region (for a caller that tabulates them, as ``ftws task check`` does).
        """
        task = self.task
        noun = "points" if task.kind == "points" else "vertices"
        head = f"Task: {task.kind}, {len(task.vertices)} {noun}"
        if task.kind == "path":
            head += f", length {task.length:.4g}"
        lines = [head]
        margin = "-inf (WF is empty)" if not math.isfinite(self.margin) else f"{self.margin:+.4g}"
        lines.append(
            f"Inside WF: {'yes' if self.inside else 'no'} "
            f"(margin {margin} +- {self.margin_error:.2g}; chord error {self.chord_error:.2g})"
        )
        if self.coverage is not None:
            lines.append(f"Share of the area inside WF: {self.coverage:.2%}")
        for name in REGION_NAMES:
            count = len(self.outside_indices[name])
            part = self.outside_parts[name]
            extra = ""
            if task.kind == "path" and part.length > 0:
                extra = f", {part.length:.4g} of the path's length"
            elif task.kind == "area" and part.area > 0:
                extra = f", area {part.area:.4g}"
            if outside and (count or extra):
                what = noun if count != 1 else noun[:-1] if task.kind == "points" else "vertex"
                lines.append(f"  outside {name}: {count} {what}{extra}")
        for r in self.reasons:
            label = f"#{r.index}" if r.index is not None else "between vertices"
            lines.append(f"  ({r.point[0]:.4g}, {r.point[1]:.4g}) {label}: {r.reason}")
        if self.unexplained:
            lines.append(f"  ... and {self.unexplained} more points outside WF")
        for v in self.after_failure:
            if v.ok:
                lines.append(
                    f"After joint {v.joint} locks: the path can be followed at every lock angle"
                )
            for b in v.breaks:
                lo, hi = (math.degrees(a) for a in b.lock_range)
                lines.append(
                    f"After joint {v.joint} locks in ({lo:.2f}, {hi:.2f}) deg: the path breaks; "
                    f"locked at {math.degrees(b.lock_angle):.2f} deg the arm follows it only to "
                    f"s = {b.s:.4g} of {v.length:.4g}, at ({b.point[0]:.4g}, {b.point[1]:.4g}): "
                    f"{b.cause}"
                )
        lines.append("Failure tolerant: " + ("yes" if self.ok else "no"))
        return "\n".join(lines)


def _verdict_summary(verdict: PathVerdict) -> dict[str, Any]:
    return {
        "joint": verdict.joint,
        "ok": verdict.ok,
        "length": verdict.length,
        "breaks": [
            {
                "lock_range_deg": [math.degrees(a) for a in b.lock_range],
                "lock_angle_deg": math.degrees(b.lock_angle),
                "branch": b.branch,
                "s": b.s,
                "point": list(b.point),
                "cause": b.cause,
            }
            for b in verdict.breaks
        ],
    }


# -- checking ----------------------------------------------------------------------------


def _memberships(ws: Workspace, xy: Array) -> dict[str, npt.NDArray[np.bool_]]:
    """Exact membership of points in every region (WF from its parts, as its definition)."""
    out = {PRE_FAILURE: ws.contains(PRE_FAILURE, xy)}
    for joint in JOINTS:
        name = post_failure_region(joint)
        out[name] = ws.contains(name, xy)
    wf = out[PRE_FAILURE].copy()
    for joint in ws.robot.failures:
        wf &= out[post_failure_region(joint)]
    out[FAILURE_TOLERANT] = wf
    return out


def check_task(
    ws: Workspace, task: Task, *, after_failure: bool = True, max_explained: int | None = None
) -> TaskReport:
    """Check a task against a design's failure-tolerant workspace WF.

    Parameters
    ----------
    ws : Workspace
        The design (``ftws.compute(...)``).
    task : Task
    after_failure : bool
        For a path, also decide whether the healthy joints can follow it
        after each joint of the failure set locks (exact; see
        :func:`ftws.taskpaths.path_after_failure`).
    max_explained : int, optional
        At most this many points outside WF get a reason (each costs a few
        milliseconds); default :data:`MAX_EXPLAINED`. The GUI, which shows
        only a few, asks for fewer to keep the check live.

    Returns
    -------
    TaskReport

    Raises
    ------
    TypeError
        When ``task`` is not a :class:`Task`.
    ValueError
        When ``max_explained`` is not a non-negative integer.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> report = check_task(ws, Task(points=[(0.0, 2.1)]))
    >>> report.ok, report.margin > 0
    (True, True)
    >>> check_task(ws, [(0.0, 2.1)])
    Traceback (most recent call last):
    ...
    TypeError: check_task takes a Task (ftws.Task(points=...), path=... or area=...), got list
    """
    if not isinstance(task, Task):
        raise TypeError(
            "check_task takes a Task (ftws.Task(points=...), path=... or area=...), "
            f"got {type(task).__name__}"
        )
    limit = MAX_EXPLAINED if max_explained is None else max_explained
    if isinstance(limit, bool) or not isinstance(limit, int) or limit < 0:
        raise ValueError(f"max_explained must be a non-negative integer, got {max_explained!r}")
    chord = float(ws.max_error)
    verts = task.vertices
    member = _memberships(ws, verts)
    indices = {n: tuple(np.flatnonzero(~member[n]).tolist()) for n in REGION_NAMES}
    fit = task_fit(ws, task, member[FAILURE_TOLERANT])
    explain_points: list[tuple[int | None, Array]] = [
        (int(k), verts[k]) for k in fit.outside_indices
    ]
    parts = {FAILURE_TOLERANT: fit.outside_part}
    for name in REGION_NAMES:
        if name == FAILURE_TOLERANT:
            continue
        if task.kind == "points":
            bad = ~member[name]
            parts[name] = shapely.multipoints(verts[bad]) if indices[name] else empty_like("points")
        else:
            kept, _, _ = outside_stretches(ws, name, task, chord)
            parts[name] = shapely.union_all(kept) if kept else empty_like(task.kind)
    # The deepest point of a stretch is often one of its vertices: explain it once.
    explain_points += [
        (None, deepest)
        for _, deepest in fit.deepest
        if not np.any(np.all(verts == deepest, axis=1))
    ]
    inside, margin = fit.inside, fit.margin
    reasons = tuple(
        PointReason(
            point=(float(xy[0]), float(xy[1])),
            index=index,
            verdicts=MappingProxyType(ws.explain((float(xy[0]), float(xy[1])))),
        )
        for index, xy in explain_points[:limit]
    )
    verdicts: tuple[PathVerdict, ...] = ()
    if task.kind == "path" and after_failure:
        verdicts = path_after_failure(ws.robot, task.xy)
    return TaskReport(
        task=task,
        ok=bool(inside and all(v.ok for v in verdicts)),
        inside=bool(inside),
        outside_indices=MappingProxyType(indices),
        outside_parts=MappingProxyType({n: parts[n] for n in REGION_NAMES}),
        margin=margin,
        margin_error=fit.margin_error,
        coverage=fit.coverage if task.kind == "area" else None,
        chord_error=chord,
        reasons=reasons,
        unexplained=max(0, len(explain_points) - limit),
        after_failure=verdicts,
    )
