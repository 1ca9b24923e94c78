"""The Task folder's pure logic: the task being drawn, its files, its check and its drawing.

A user builds a task (:class:`ftws.Task`: points, a path or an area) by
clicking the plane in task mode, or loads one from a CSV or GeoJSON file; the
GUI checks it against every frame's workspace and draws it over the regions.

- :class:`TaskDraft`: the task being edited (its kind and vertices), which may
  not be a valid task yet (a path of one vertex, a self-crossing polygon);
- :class:`TaskHistory`: the drafts before each edit, for Undo;
- :func:`task_from_upload` and :func:`task_file`: the file round trip, through
  :mod:`ftws.taskfiles`, whose ``ValueError`` messages the panel shows;
- :func:`check_draft`: a :class:`TaskCheckRequest` (a workspace and a draft) in,
  a :class:`TaskView` out (the :class:`ftws.TaskReport`, the drawing, the
  readout), run on the task panel's worker after each frame;
- :class:`TaskDrawing`: what is drawn: the parts inside WF in one colour, the
  parts outside in another, and for a path the stretches that break after a
  failure (:attr:`ftws.taskpaths.PathBreak.stretches`);
- :class:`TaskDesignOptions` and :func:`task_design_kwargs`: what the "Design
  for task" button asks of :func:`ftws.design_for_task` (run by
  :class:`ftws.gui.jobs.OptimiseJob` in a process of its own).

Coordinates are in the units of the link lengths, as in :class:`ftws.Task`.
"""

from __future__ import annotations

import functools
import json
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import shapely
import shapely.ops

from ..names import FAILURE_TOLERANT
from ..taskdesign import TASK_OBJECTIVES
from ..taskfiles import (
    MAX_TASK_POINTS,
    check_file_type,
    check_kind,
    csv_text,
    read_csv,
)
from ..tasks import Task, TaskReport, check_task
from ..workspace import Workspace
from . import task_texts
from .design import Design
from .jobs import OptimiseOptions, optimise_kwargs
from .meshes import mesh_from_geometry, segments_from_polylines

__all__ = [
    "MIN_VERTICES",
    "READOUT_REASONS",
    "TASK_FILE_FORMATS",
    "TaskCheckRequest",
    "TaskDesignOptions",
    "TaskDraft",
    "TaskDrawing",
    "TaskHistory",
    "TaskView",
    "check_draft",
    "draft_view",
    "task_design_kwargs",
    "task_file",
    "task_from_upload",
]

Array = npt.NDArray[np.float64]
Points = npt.NDArray[np.float32]  # (N, 3)
Segments = npt.NDArray[np.float32]  # (N, 2, 3)
Faces = npt.NDArray[np.uint32]

#: Vertices a task of each kind needs before it can be checked.
MIN_VERTICES: dict[str, int] = {"points": 1, "path": 2, "area": 3}
#: Points outside WF the readout explains (each costs ``Workspace.explain``'s few ms).
READOUT_REASONS = 3
#: What Save writes: file format -> file name.
TASK_FILE_FORMATS: dict[str, str] = {"geojson": "ftws-task.geojson", "csv": "ftws-task.csv"}
#: Most edits Undo remembers.
_MAX_UNDO = 200


def _readonly(xy: npt.ArrayLike) -> Array:
    out = np.array(xy, dtype=float).reshape(-1, 2)
    out.flags.writeable = False
    return out


# -- the draft -----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class TaskDraft:
    """The task being edited: its kind and vertices, checked only when it is used.

    Attributes
    ----------
    kind : {"points", "path", "area"}
    xy : ndarray, shape (N, 2), read-only
        The points, the path's vertices in order, or the area's outer ring.
    holes : tuple of ndarray, shape (M, 2), read-only
        An area's holes (a loaded file's; clicks add to the outer ring).

    Examples
    --------
    >>> draft = TaskDraft("path").with_point((0.0, 2.0))
    >>> draft.missing, draft.with_point((1.0, 2.0)).task()
    (1, Task(kind='path', vertices=2))
    >>> TaskDraft("line")
    Traceback (most recent call last):
    ...
    ValueError: TaskDraft.kind must be one of points, path, area, got 'line'
    """

    kind: str = "points"
    xy: Array = field(default_factory=lambda: _readonly(np.zeros((0, 2))))
    holes: tuple[Array, ...] = ()

    def __post_init__(self) -> None:
        check_kind(self.kind, "TaskDraft.kind")
        object.__setattr__(self, "xy", _readonly(self.xy))
        object.__setattr__(self, "holes", tuple(_readonly(h) for h in self.holes))

    def __getstate__(self) -> dict[str, Any]:
        # The cached task is rebuilt where it is needed (a draft crosses to the checker
        # process); read-only arrays come back writeable from a pickle, so copy them.
        return {"kind": self.kind, "xy": self.xy, "holes": self.holes}

    def __setstate__(self, state: dict[str, Any]) -> None:
        object.__setattr__(self, "kind", state["kind"])
        object.__setattr__(self, "xy", _readonly(state["xy"]))
        object.__setattr__(self, "holes", tuple(_readonly(h) for h in state["holes"]))

    @classmethod
    def from_task(cls, task: Task) -> TaskDraft:
        """The draft of a whole task (a loaded file)."""
        return cls(task.kind, task.xy, task.holes)

    def __len__(self) -> int:
        return len(self.xy) + sum(len(h) for h in self.holes)

    @property
    def missing(self) -> int:
        """Vertices still to add before the draft can be checked."""
        return max(0, MIN_VERTICES[self.kind] - len(self.xy))

    def with_point(self, point: tuple[float, float]) -> TaskDraft:
        """The draft with ``point`` appended (a click in task mode).

        Raises
        ------
        ValueError
            For a point that is not two finite numbers, or a draft already
            holding :data:`~ftws.taskfiles.MAX_TASK_POINTS` points.
        """
        xy = np.asarray(point, dtype=float)
        if xy.shape != (2,) or not np.all(np.isfinite(xy)):
            raise ValueError(f"a task point must be two finite numbers (x, y), got {point!r}")
        if len(self) >= MAX_TASK_POINTS:
            raise ValueError(
                f"a task has at most {MAX_TASK_POINTS} points (MAX_TASK_POINTS); this one is full"
            )
        return TaskDraft(self.kind, np.vstack([self.xy, xy[None]]), self.holes)

    def with_kind(self, kind: str) -> TaskDraft:
        """The same vertices read as another kind (an area's holes stay only with an area)."""
        check_kind(kind, "kind")
        return TaskDraft(kind, self.xy, self.holes if kind == "area" else ())

    def cleared(self) -> TaskDraft:
        """No vertices, the same kind."""
        return TaskDraft(self.kind)

    @functools.cached_property
    def _built(self) -> tuple[Task | None, str]:
        if self.missing:
            return None, ""
        try:
            if self.kind == "area":
                return Task(area=shapely.Polygon(self.xy, list(self.holes))), ""
            return Task(**{self.kind: self.xy}), ""
        except ValueError as exc:
            return None, str(exc)

    def task(self) -> Task:
        """The :class:`ftws.Task` of this draft (built once).

        Raises
        ------
        ValueError
            For a draft with too few vertices, or the core's message for a
            task it refuses (a self-crossing polygon, a path of one point ...).
        """
        task, error = self._built
        if task is None:
            raise ValueError(error or task_texts.task_missing(self.kind, self.missing))
        return task

    @property
    def error(self) -> str:
        """Why the draft is not a valid task yet ("" when it is)."""
        task, error = self._built
        return "" if task is not None else error or task_texts.task_missing(self.kind, self.missing)


class TaskHistory:
    """The current draft and the drafts before each edit, for Undo.

    Not thread-safe: the panel uses it under its session's lock.

    Examples
    --------
    >>> history = TaskHistory()
    >>> _ = history.edit(history.current.with_point((1.0, 2.0)))
    >>> len(history.current), len(history.undo()), history.undo() is None
    (1, 0, True)
    """

    def __init__(self, draft: TaskDraft | None = None, max_undo: int = _MAX_UNDO) -> None:
        self.current = TaskDraft() if draft is None else draft
        self._past: list[TaskDraft] = []
        self._max_undo = max_undo

    def edit(self, draft: TaskDraft) -> TaskDraft:
        """Make ``draft`` current, remembering the one before; return it."""
        self._past.append(self.current)
        del self._past[: -self._max_undo]
        self.current = draft
        return draft

    @property
    def can_undo(self) -> bool:
        """Whether there is an edit to undo."""
        return bool(self._past)

    def undo(self) -> TaskDraft | None:
        """Go back one edit; return the draft now current (``None``: nothing to undo)."""
        if not self._past:
            return None
        self.current = self._past.pop()
        return self.current


# -- files -------------------------------------------------------------------------------


def task_from_upload(name: str, content: bytes, kind: str | None = None) -> Task:
    r"""Read an uploaded task file (CSV or GeoJSON), as :meth:`ftws.Task.from_file` reads a path.

    Parameters
    ----------
    name : str
        The file's name; its suffix says its type.
    content : bytes
    kind : {"points", "path", "area"}, optional
        What the rows of a CSV file are when the file does not record it
        (default points). A GeoJSON file's geometry decides its kind.

    Raises
    ------
    ValueError
        The core's message for an unknown file type, a malformed file (with
        the line or the feature), or a task it refuses.

    Examples
    --------
    >>> task_from_upload("route.csv", b"# ftws task: path\nx,y\n0,2\n1,2\n")
    Task(kind='path', vertices=2)
    >>> task_from_upload("route.txt", b"")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: Task file 'route.txt': unknown file type '.txt'; valid types are .csv, ...
    """
    suffix = check_file_type(name)
    check_kind(kind, "kind")
    try:
        text = content.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"Task file {name!r} cannot be read: {exc}") from None
    if suffix != ".csv":
        return Task.from_geojson(text, None, source=name)
    xy, recorded = read_csv(text.splitlines(), name)
    try:
        return Task(**{recorded or kind or "points": xy})
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def task_file(task: Task, fmt: str) -> tuple[str, bytes]:
    """The file name and bytes that Save sends, as :meth:`ftws.Task.to_file` writes them.

    Raises
    ------
    ValueError
        For an unknown format, or an area with holes as CSV (one ring a file).

    Examples
    --------
    >>> name, data = task_file(Task(path=[(0.0, 2.0), (1.0, 2.0)]), "csv")
    >>> name, data.decode().splitlines()[0]
    ('ftws-task.csv', '# ftws task: path')
    """
    if fmt not in TASK_FILE_FORMATS:
        raise ValueError(f"fmt must be one of {', '.join(TASK_FILE_FORMATS)}, got {fmt!r}")
    name = TASK_FILE_FORMATS[fmt]
    if fmt == "geojson":
        return name, (json.dumps(task.to_geojson()) + "\n").encode()
    if task.holes:
        raise ValueError(
            f"a CSV file holds one ring, and this area has {len(task.holes)} hole(s); "
            "save it as GeoJSON instead"
        )
    return name, csv_text(task.kind, task.xy).encode()


# -- drawing ---------------------------------------------------------------------------


def _points(xy: npt.ArrayLike) -> Points:
    pts = np.asarray(xy, dtype=float).reshape(-1, 2)
    return np.column_stack([pts, np.zeros(len(pts))]).astype(np.float32)


def _line_segments(geometry: shapely.Geometry) -> Segments:
    """The segments of every line in a geometry (polygons give their rings)."""
    if geometry is None or geometry.is_empty:
        return np.zeros((0, 2, 3), np.float32)
    lines = []
    for part in shapely.get_parts(geometry):
        if part.geom_type in ("Polygon", "MultiPolygon"):
            lines += [shapely.get_coordinates(r) for r in shapely.get_parts(part.boundary)]
        elif part.geom_type in ("LineString", "LinearRing", "MultiLineString"):
            lines += [shapely.get_coordinates(p) for p in shapely.get_parts(part)]
    return segments_from_polylines(lines)


def _polygons(geometry: shapely.Geometry) -> shapely.Geometry:
    """The polygonal part of an overlay's result (lines and points dropped)."""
    parts = [p for p in shapely.get_parts(geometry) if p.geom_type == "Polygon" and p.area > 0]
    return shapely.MultiPolygon(parts) if parts else shapely.MultiPolygon()


def _empty_mesh() -> tuple[Points, Faces]:
    return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)


@dataclass(frozen=True, eq=False)
class TaskDrawing:
    """The task's drawing data, on the plane (z = 0; the scene lifts the nodes).

    Attributes
    ----------
    points_in, points_out : ndarray, shape (N, 3)
        Vertices inside and outside WF (exact tests).
    lines_in, lines_out : ndarray, shape (N, 2, 3)
        The path's stretches, or the area's outline, inside and outside WF.
    breaks : ndarray, shape (N, 2, 3)
        A path's stretches that break after a failure: for each failing
        lock-angle interval, where the branch that gets furthest cannot go
        (the first one starts where that branch stops, :attr:`~ftws.taskpaths.PathBreak.point`).
    fill_in, fill_out : (vertices (V, 3), faces (F, 3))
        The area's parts inside and outside WF, as meshes.
    draft_points : ndarray, shape (N, 3)
        Vertices of a draft that cannot be checked (too few, invalid, no frame yet).
    draft_lines : ndarray, shape (N, 2, 3)
        Its polyline (a ring for an area).
    """

    points_in: Points
    points_out: Points
    lines_in: Segments
    lines_out: Segments
    breaks: Segments
    fill_in: tuple[Points, Faces]
    fill_out: tuple[Points, Faces]
    draft_points: Points
    draft_lines: Segments

    @classmethod
    def of_draft(cls, draft: TaskDraft) -> TaskDrawing:
        """A draft drawn as it is, unchecked."""
        xy = draft.xy
        ring = xy if draft.kind != "area" or len(xy) < 3 else np.vstack([xy, xy[:1]])
        lines = [ring, *[np.vstack([h, h[:1]]) for h in draft.holes]]
        none_pts, none_seg = _points(np.zeros((0, 2))), _line_segments(None)
        return cls(
            points_in=none_pts,
            points_out=none_pts,
            lines_in=none_seg,
            lines_out=none_seg,
            breaks=none_seg,
            fill_in=_empty_mesh(),
            fill_out=_empty_mesh(),
            draft_points=_points(np.concatenate([xy, *draft.holes]) if draft.holes else xy),
            draft_lines=segments_from_polylines(lines if draft.kind != "points" else []),
        )

    @classmethod
    def of_report(cls, report: TaskReport) -> TaskDrawing:
        """A checked task: inside WF, outside it, and where a path breaks."""
        task = report.task
        verts = task.vertices
        out_rows = np.zeros(len(verts), bool)
        out_rows[list(report.outside_indices[FAILURE_TOLERANT])] = True
        outside = report.outside_parts[FAILURE_TOLERANT]
        none_seg = _line_segments(None)
        lines_in = lines_out = breaks = none_seg
        fill_in = fill_out = _empty_mesh()
        geom = task.geometry
        if task.kind == "path":
            inside = geom if outside.is_empty else shapely.difference(geom, outside)
            lines_in, lines_out = _line_segments(inside), _line_segments(outside)
            stretches = []
            for verdict in report.after_failure:
                for b in verdict.breaks:
                    for s0, s1 in b.stretches[b.branch]:
                        if s1 > s0:
                            stretches.append(shapely.ops.substring(geom, s0, s1))
            breaks = _line_segments(shapely.GeometryCollection(stretches))
        elif task.kind == "area":
            outside = _polygons(outside)
            inside = geom if outside.is_empty else _polygons(shapely.difference(geom, outside))
            fill_in, fill_out = mesh_from_geometry(inside), mesh_from_geometry(outside)
            edge = geom.boundary
            if outside.is_empty:
                lines_in = _line_segments(edge)
            else:
                lines_in = _line_segments(shapely.difference(edge, outside))
                lines_out = _line_segments(shapely.intersection(edge, outside))
        return cls(
            points_in=_points(verts[~out_rows]),
            points_out=_points(verts[out_rows]),
            lines_in=lines_in,
            lines_out=lines_out,
            breaks=breaks,
            fill_in=fill_in,
            fill_out=fill_out,
            draft_points=_points(np.zeros((0, 2))),
            draft_lines=none_seg,
        )


# -- checking ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class TaskCheckRequest:
    """What the task panel's worker checks: a draft against one frame's workspace.

    Attributes
    ----------
    workspace : Workspace or None
        ``None`` before the first frame (the draft is drawn unchecked).
    draft : TaskDraft
    """

    workspace: Workspace | None
    draft: TaskDraft


@dataclass(frozen=True, eq=False)
class TaskView:
    """A checked (or uncheckable) draft, ready to show.

    Attributes
    ----------
    request : TaskCheckRequest
    summary : dict or None
        :meth:`ftws.TaskReport.summary` of the check (plain data: ``ok``,
        ``margin``, ``coverage`` ...); ``None`` for an empty, incomplete or
        invalid draft, or no workspace.
    error : str
        Why the draft is not a valid task ("" when it is).
    drawing : TaskDrawing
    readout : str
        Markdown from :func:`ftws.gui.task_texts.task_readout` (or the prompt or error).
    check_s : float
        Seconds the check took.
    report : TaskReport or None
        The report itself, when the check ran in this process (a report does
        not cross processes; :class:`ftws.gui.task_worker.TaskChecker` sends the rest).
    """

    request: TaskCheckRequest
    summary: dict[str, Any] | None
    error: str
    drawing: TaskDrawing
    readout: str
    check_s: float = 0.0
    report: TaskReport | None = None

    @property
    def draft(self) -> TaskDraft:
        """The draft shown."""
        return self.request.draft

    @property
    def ok(self) -> bool | None:
        """The check's verdict; ``None`` when nothing was checked."""
        return None if self.summary is None else bool(self.summary["ok"])


def draft_view(request: TaskCheckRequest) -> TaskView:
    """The view of a draft before (or without) a check: drawn as it is, with its prompt."""
    draft = request.draft
    error = draft.error if len(draft) else ""
    if not len(draft):
        readout = task_texts.task_prompt(draft.kind)
    elif draft.missing:
        readout = task_texts.task_missing(draft.kind, draft.missing)
    elif error:
        readout = task_texts.task_invalid(error)
    else:
        readout = task_texts.TASK_CHECKING
    return TaskView(request, None, error, TaskDrawing.of_draft(draft), readout)


def check_draft(request: TaskCheckRequest) -> TaskView:
    """Check a draft against the request's workspace (the task panel's worker runs it).

    The report explains at most :data:`READOUT_REASONS` points outside WF,
    the ones the readout shows.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> draft = TaskDraft("points").with_point((0.0, 2.1)).with_point((3.7, 1.3))
    >>> view = check_draft(TaskCheckRequest(ws, draft))
    >>> view.ok, len(view.drawing.points_in), len(view.drawing.points_out)
    (False, 1, 1)
    """
    draft = request.draft
    ws = request.workspace
    if ws is None or not len(draft) or draft.error:
        return draft_view(request)
    t0 = time.perf_counter()
    report = check_task(ws, draft.task(), max_explained=READOUT_REASONS)
    drawing = TaskDrawing.of_report(report)
    check_s = time.perf_counter() - t0
    readout = task_texts.task_readout(report)
    return TaskView(request, report.summary(), "", drawing, readout, check_s, report)


# -- design for the task ---------------------------------------------------------------


@dataclass(frozen=True)
class TaskDesignOptions:
    """What the "Design for task" button searches (see :func:`ftws.design_for_task`).

    Attributes
    ----------
    objective : {"margin", "area"}
        Once the task is failure tolerant, maximise its margin in WF, or WF's area.
    symmetric : bool
        Search ``+-a_i`` per joint.
    optimize_links : bool
        Also search link lengths, their sum held at the current one.
    seed : int
    maxiter : int
        Generations of differential evolution.
    """

    objective: str = "margin"
    symmetric: bool = True
    optimize_links: bool = False
    seed: int = 0
    maxiter: int = OptimiseOptions().maxiter


def task_design_kwargs(design: Design, task: Task, options: TaskDesignOptions) -> dict[str, Any]:
    """Keyword arguments of :func:`ftws.design_for_task` for the GUI's design, task and options.

    The design's links, failure set and physical limits are kept (link
    lengths searched stay inside the GUI's range, as for Optimise); WF need
    not be in one piece, only the task matters.

    Raises
    ------
    ValueError
        For an unknown objective.

    Examples
    --------
    >>> from ftws.gui.presets import PRESETS
    >>> kw = task_design_kwargs(PRESETS["Fig. 1"], Task(points=[(2.6, 0.4)]), TaskDesignOptions())
    >>> kw["objective"], kw["connected"], kw["links"]
    ('margin', False, (1.0, 2.0, 1.0))
    >>> task_design_kwargs(PRESETS["Fig. 1"], Task(points=[(2.6, 0.4)]),
    ...                    TaskDesignOptions(objective="speed"))
    Traceback (most recent call last):
    ...
    ValueError: objective must be one of margin, area, got 'speed'
    """
    if options.objective not in TASK_OBJECTIVES:
        raise ValueError(
            f"objective must be one of {', '.join(TASK_OBJECTIVES)}, got {options.objective!r}"
        )
    search = OptimiseOptions(
        symmetric=options.symmetric,
        connected=False,
        optimize_links=options.optimize_links,
        seed=options.seed,
        maxiter=options.maxiter,
    )
    kwargs = optimise_kwargs(design, search)
    kwargs.update(task=task, objective=options.objective)
    return kwargs
