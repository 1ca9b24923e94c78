"""The GUI's Task folder: points, a path or an area, checked live against WF and drawn.

A panel of :class:`ftws.app.Session`, used through
:class:`ftws.gui.session.SessionInterface` only. The user builds a task by
clicking the plane in task mode (**Add points by clicking**: the session
sends its clicks here instead of to the inspector, and its status line says
so), with **Undo** and **Clear**, switches it between points, a path and an
area, and loads or saves it as CSV or GeoJSON. After every frame the task is
checked against that frame's workspace in a process of its own
(:class:`ftws.gui.task_worker.TaskChecker`, newest first, so a slow check
never holds up the regions), then drawn over the regions (inside WF in one colour, outside in
another, a path's stretches that break after a failure marked) with the
check's readout (ok, margin, coverage).

**Design for task** runs :func:`ftws.design_for_task` in a separate process
(:class:`ftws.gui.jobs.OptimiseJob`, as Optimise does) with a progress bar and
**Cancel design**; when it finds limits that make the task failure tolerant,
the sliders move there and the readout follows.

The pure logic is :mod:`ftws.gui.task`; this module reads handles, calls it,
and writes handles and scene nodes.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np

from .gui import style, task_texts, texts
from .gui.constants import MAX_GENERATIONS, MAX_SEED
from .gui.design import Design, clamp_design
from .gui.frame import Frame
from .gui.jobs import OptimiseJob, design_from_result
from .gui.layout import TASK_STEP, TASK_Z
from .gui.session import SessionInterface
from .gui.task import (
    TaskCheckRequest,
    TaskDesignOptions,
    TaskDraft,
    TaskHistory,
    TaskView,
    task_design_kwargs,
    task_file,
    task_from_upload,
)
from .gui.task_worker import TaskChecker
from .taskdesign import TASK_OBJECTIVES, TaskDesignResult, design_for_task
from .taskfiles import FILE_TYPES, TASK_KINDS

__all__ = ["TaskPanel"]

#: Scene nodes of the task. Lines: name -> (colour, thickness in pixels, height step);
#: points: name -> (colour, size in reaches, height step); fills: name -> (colour, opacity).
#: The halos are white, under the lines and the points.
_LINES = {
    "/task/halo": (style.TASK_HALO_RGB, style.TASK_HALO_PX, 1),
    "/task/lines_in": (style.TASK_INSIDE_RGB, style.TASK_LINE_PX, 2),
    "/task/lines_out": (style.TASK_OUTSIDE_RGB, style.TASK_LINE_PX, 2),
    "/task/draft_lines": (style.TASK_DRAFT_RGB, style.TASK_LINE_PX, 2),
    "/task/breaks": (style.TASK_BREAK_RGB, style.TASK_BREAK_PX, 3),
}
_POINTS = {
    "/task/point_halo": (style.TASK_HALO_RGB, style.TASK_POINT_HALO_SIZE, 4),
    "/task/points_in": (style.TASK_INSIDE_RGB, style.TASK_POINT_SIZE, 5),
    "/task/points_out": (style.TASK_OUTSIDE_RGB, style.TASK_POINT_SIZE, 5),
    "/task/draft_points": (style.TASK_DRAFT_RGB, style.TASK_POINT_SIZE, 5),
}
_FILLS = {
    "/task/fill_in": (style.TASK_INSIDE_RGB, style.TASK_FILL_IN_OPACITY),
    "/task/fill_out": (style.TASK_OUTSIDE_RGB, style.TASK_FILL_OUT_OPACITY),
}


class TaskPanel:
    """One session's task: its draft and undo history, the live check, the drawing, the files.

    Parameters
    ----------
    session : SessionInterface
        The owner: its GUI, scene, lock, frames and click routing are used.
    """

    def __init__(self, session: SessionInterface) -> None:
        self.session = session
        #: The task being edited and the drafts before each edit.
        self.history = TaskHistory()
        #: The last view drawn (``None`` before the first).
        self.view: TaskView | None = None
        #: The scene nodes this panel made, by name.
        self.nodes: dict[str, Any] = {}
        self._sent: dict[str, tuple[np.ndarray, float]] = {}
        self._closed = False
        #: The running (or last) design-for-task search, and its last result.
        self.design_job: OptimiseJob | None = None
        self.last_result: TaskDesignResult | None = None
        self._design_objective = "margin"
        self._design_t0 = 0.0
        self._job_lock = threading.Lock()
        #: Checks the task against each frame in a process of its own (newest first).
        self.checker = TaskChecker(
            self._publish,
            on_error=self._on_error,
            on_busy=self._on_busy,
            name=f"ftws-task-{session.name}",
        )
        self._build()
        session.subscribe(self.on_frame)

    # -- controls ----------------------------------------------------------------------
    def _build(self) -> None:
        gui = self.session.gui
        with gui.add_folder("Task"):
            self.gui_mode = gui.add_checkbox(
                "Add points by clicking",
                False,
                hint="Task mode: a click on the plane adds a task point instead of inspecting it",
            )
            self.gui_mode.on_update(self._on_mode)
            self.gui_kind = gui.add_dropdown(
                "Task kind",
                TASK_KINDS,
                initial_value=self.history.current.kind,
                hint="Points, a path (the vertices in order) or an area (a polygon)",
            )
            self.gui_kind.on_update(self._on_kind)
            self.gui_undo = gui.add_button("Undo", hint="Undo the last edit of the task")
            self.gui_undo.on_click(lambda event: self.undo())
            self.gui_clear = gui.add_button("Clear", hint="Remove every point of the task")
            self.gui_clear.on_click(lambda event: self.clear())
            self.gui_readout = gui.add_markdown(task_texts.task_prompt(self.history.current.kind))
            self.gui_checking = gui.add_markdown(task_texts.TASK_CHECKING, visible=False)
            self.gui_note = gui.add_markdown("", visible=False)
            self.gui_load = gui.add_upload_button(
                "Load task (CSV/GeoJSON)", mime_type=",".join(FILE_TYPES)
            )
            self.gui_load.on_upload(self._on_load)
            self.gui_save_geojson = gui.add_button("Save task (GeoJSON)")
            self.gui_save_geojson.on_click(lambda event: self.save("geojson", event.client))
            self.gui_save_csv = gui.add_button("Save task (CSV)")
            self.gui_save_csv.on_click(lambda event: self.save("csv", event.client))
            with gui.add_folder("Design for task", expand_by_default=False):
                defaults = TaskDesignOptions()
                self.gui_objective = gui.add_dropdown(
                    "Maximise",
                    TASK_OBJECTIVES,
                    initial_value=defaults.objective,
                    hint="Once the task is failure tolerant: its margin in WF, or WF's area",
                )
                self.gui_design_symmetric = gui.add_checkbox(
                    "Search symmetric ±a", defaults.symmetric
                )
                self.gui_design_links = gui.add_checkbox(
                    "Search link lengths too", defaults.optimize_links
                )
                self.gui_design_seed = gui.add_number(
                    "Search seed", defaults.seed, min=0, max=MAX_SEED, step=1
                )
                self.gui_design_maxiter = gui.add_slider(
                    "Search generations", 1, MAX_GENERATIONS, 1, defaults.maxiter
                )
                self.gui_design = gui.add_button(
                    "Design for task",
                    hint="Search artificial limits that make the task failure tolerant",
                )
                self.gui_design.on_click(lambda event: self.start_design())
                self.gui_design_job = gui.add_markdown("", visible=False)
                self.gui_design_progress = gui.add_progress_bar(0.0, visible=False)
                self.gui_design_cancel = gui.add_button("Cancel design", visible=False, color="red")
                self.gui_design_cancel.on_click(lambda event: self.cancel_design())
        self._sync_controls()

    def _sync_controls(self) -> None:
        draft = self.history.current
        self.gui_kind.value = draft.kind  # a programmatic write: _on_kind ignores it
        self.gui_undo.disabled = not self.history.can_undo
        self.gui_clear.disabled = not len(draft)

    def _set_note(self, text: str) -> None:
        self.gui_note.content = text
        self.gui_note.visible = bool(text)

    # -- editing -----------------------------------------------------------------------
    def _on_mode(self, event: Any) -> None:
        if event.client is None:
            return
        self.set_mode(bool(event.target.value))

    def set_mode(self, on: bool) -> None:
        """Task mode on (clicks add task points) or off (clicks inspect points)."""
        with self.session.locked():
            self.gui_mode.value = on
            self.session.set_click_handler(self.add_point if on else None, task_texts.TASK_MODE)

    def add_point(self, point: tuple[float, float]) -> None:
        """Append ``point`` to the task (a click in task mode)."""
        with self.session.locked():
            try:
                draft = self.history.current.with_point(point)
            except ValueError as exc:
                self._set_note(task_texts.task_failed("Add point", exc))
                return
            self._edit(draft)

    def _on_kind(self, event: Any) -> None:
        if event.client is None:
            return
        self.set_kind(str(event.target.value))

    def set_kind(self, kind: str) -> None:
        """Read the task's vertices as points, a path or an area."""
        with self.session.locked():
            if kind == self.history.current.kind:
                return
            self._edit(self.history.current.with_kind(kind))

    def undo(self) -> None:
        """Go back one edit (a point, a kind switch, a clear or a load)."""
        with self.session.locked():
            if self.history.undo() is not None:
                self._set_note("")
                self._changed()

    def clear(self) -> None:
        """Remove every vertex (undoable)."""
        with self.session.locked():
            if len(self.history.current):
                self._edit(self.history.current.cleared())

    def load(self, name: str, content: bytes) -> bool:
        """Load a task file's content (what the upload button does); False and a note on error."""
        with self.session.locked():
            kind = self.history.current.kind
        try:
            task = task_from_upload(name, content, kind)
        except ValueError as exc:
            with self.session.locked():
                self._set_note(task_texts.task_load_failed(name, exc))
            return False
        with self.session.locked():
            self._edit(TaskDraft.from_task(task))
            self._set_note(task_texts.task_loaded(name, task.kind, len(task.vertices)))
        return True

    def _on_load(self, event: Any) -> None:
        upload = event.target.value
        self.load(str(upload.name), bytes(upload.content))

    def save(self, fmt: str, client: Any) -> bytes | None:
        """Send the task as a file (``fmt``: "geojson" or "csv") to ``client``; return its bytes."""
        with self.session.locked():
            draft = self.history.current
        try:
            name, data = task_file(draft.task(), fmt)
        except ValueError as exc:
            with self.session.locked():
                self._set_note(task_texts.task_failed("Save", exc))
            return None
        if client is not None:
            client.send_file_download(name, data, save_immediately=True)
        return data

    def _edit(self, draft: TaskDraft) -> None:
        self.history.edit(draft)
        self._set_note("")  # the last note (a load, a refused file) was about an older task
        self._changed()

    def _changed(self) -> None:
        """The draft changed: sync the controls and check it against the last frame."""
        self._sync_controls()
        frame = self.session.frame
        self.checker.submit(
            TaskCheckRequest(None if frame is None else frame.workspace, self.draft)
        )

    @property
    def draft(self) -> TaskDraft:
        """The task being edited."""
        return self.history.current

    # -- the session's frames ------------------------------------------------------------
    def on_frame(self, frame: Frame) -> None:
        """A new design was drawn (under the session's lock): check the task against it."""
        shown = self.view is not None and len(self.view.draft) > 0
        if len(self.draft) or shown:
            self.checker.submit(TaskCheckRequest(frame.workspace, self.draft))

    # -- design for the task ---------------------------------------------------------------
    def design_options(self) -> TaskDesignOptions:
        """The design-for-task options the controls show."""
        return TaskDesignOptions(
            objective=str(self.gui_objective.value),
            symmetric=bool(self.gui_design_symmetric.value),
            optimize_links=bool(self.gui_design_links.value),
            seed=int(self.gui_design_seed.value),
            maxiter=int(self.gui_design_maxiter.value),
        )

    def _design_message(self, text: str, running: bool) -> None:
        self.gui_design_job.content = text
        self.gui_design_job.visible = True
        self.gui_design_progress.visible = running
        self.gui_design_cancel.visible = running
        self.gui_design.disabled = running

    def start_design(self) -> OptimiseJob | None:
        """Search limits for the task on the current design (None if one runs or it is invalid)."""
        with self._job_lock:
            job = self.design_job
            if job is not None and job.running:
                return None
            with self.session.locked():
                design: Design = self.session.design
                options = self.design_options()
                try:
                    kwargs = task_design_kwargs(design, self.draft.task(), options)
                except ValueError as exc:
                    self._design_message(task_texts.task_failed("Design for task", exc), False)
                    return None
                self._design_message(task_texts.TASK_DESIGN_STARTING, True)
                self.gui_design_progress.value = 0.0
                self._design_objective = options.objective
                self._design_t0 = time.perf_counter()
            job = OptimiseJob(
                kwargs,
                on_progress=self._design_progress,
                on_done=self._design_done,
                on_error=self._design_error,
                run=design_for_task,
            )
            self.design_job = job
            return job.start()

    def _design_progress(self, fraction: float, best: float) -> None:
        with self.session.locked():
            elapsed = time.perf_counter() - self._design_t0
            self.gui_design_progress.value = round(100.0 * min(max(fraction, 0.0), 1.0), 1)
            self.gui_design_job.content = task_texts.task_design_progress(
                fraction, best, self._design_objective, elapsed
            )

    def _design_error(self, message: str) -> None:
        with self.session.locked():
            self._design_message(task_texts.task_failed("Design for task", message), False)

    def _design_done(self, result: Any) -> None:
        assert isinstance(result, TaskDesignResult)  # the job ran design_for_task
        self.last_result = result
        with self.session.locked():
            if result.stopped or not result.success:
                self._design_message(task_texts.task_design_ended(result, result.message), False)
                return
            design, note = clamp_design(design_from_result(self.session.design, result))
            self._design_message(task_texts.task_design_ended(result, result.message, note), False)
            self.session.submit(design, task_texts.task_design_applied(result))

    def cancel_design(self) -> None:
        """Stop the search; it reports its best design so far and leaves the sliders."""
        job = self.design_job
        if job is not None and job.running:
            job.cancel()
            with self.session.locked():
                self.gui_design_job.content = texts.CANCELLING

    # -- the worker's side ---------------------------------------------------------------
    def _on_busy(self, busy: bool) -> None:
        with self.session.locked():
            if not self._closed:
                self.gui_checking.visible = busy

    def _on_error(self, request: TaskCheckRequest, message: str) -> None:
        with self.session.locked():
            if not self._closed:
                self.gui_readout.content = task_texts.task_failed("Check", message)

    def _publish(self, view: TaskView) -> None:
        with self.session.locked():
            if self._closed or view.draft is not self.draft:
                return  # closed, or edited meanwhile: the newer draft is on its way
            with self.session.batch():
                self._draw(view)
                self.gui_readout.content = view.readout
            self.view = view

    # -- drawing -------------------------------------------------------------------------
    def _draw(self, view: TaskView) -> None:
        frame = self.session.frame
        reach = self.session.design.reach if frame is None else frame.design.reach
        d = view.drawing
        scene = self.session.scene

        def z(step: int) -> float:
            return (TASK_Z + step * TASK_STEP) * reach

        for name, (verts, faces) in (("/task/fill_in", d.fill_in), ("/task/fill_out", d.fill_out)):
            if self._unchanged(name, verts, len(faces) == 0, reach):
                continue
            rgb, opacity = _FILLS[name]
            self.nodes[name] = scene.add_mesh_simple(
                name,
                verts,
                faces,
                color=rgb,
                opacity=opacity,
                side="double",
                cast_shadow=False,
                receive_shadow=False,
                position=(0.0, 0.0, z(0)),
            )
        lines = {
            "/task/halo": np.concatenate([d.lines_in, d.lines_out, d.draft_lines, d.breaks]),
            "/task/lines_in": d.lines_in,
            "/task/lines_out": d.lines_out,
            "/task/draft_lines": d.draft_lines,
            "/task/breaks": d.breaks,
        }
        for name, segments in lines.items():
            if self._unchanged(name, segments, len(segments) == 0, reach):
                continue
            rgb, px, step = _LINES[name]
            self.nodes[name] = scene.add_line_segments(
                name,
                segments,
                rgb,
                thickness=px,
                thickness_units="screen",
                position=(0.0, 0.0, z(step)),
            )
        points = {
            "/task/point_halo": np.concatenate([d.points_in, d.points_out, d.draft_points]),
            "/task/points_in": d.points_in,
            "/task/points_out": d.points_out,
            "/task/draft_points": d.draft_points,
        }
        for name, pts in points.items():
            if self._unchanged(name, pts, len(pts) == 0, reach):
                continue
            rgb, size, step = _POINTS[name]
            self.nodes[name] = scene.add_point_cloud(
                name,
                pts,
                rgb,
                point_size=size * reach,
                point_shape="circle",
                point_shading="flat",
                precision="float32",  # viser's float16 would move a point by up to 1e-3 reach
                position=(0.0, 0.0, z(step)),
            )

    def _unchanged(self, name: str, data: np.ndarray, empty: bool, reach: float) -> bool:
        """True when node ``name`` needs no write (removing it when ``empty``)."""
        if empty:
            self._sent.pop(name, None)
            node = self.nodes.pop(name, None)
            if node is not None:
                node.remove()
            return True
        sent = self._sent.get(name)
        if sent is not None and sent[1] == reach and np.array_equal(sent[0], data):
            return True
        self._sent[name] = (data, reach)
        return False

    def close(self) -> None:
        """Stop the checker and any design search (the tab closed)."""
        with self.session.locked():
            self._closed = True
        job = self.design_job
        if job is not None and job.running:
            job.cancel()
        self.checker.close()
