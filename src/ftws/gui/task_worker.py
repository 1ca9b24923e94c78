"""The task's check in a separate process, the newest request first.

:func:`ftws.gui.task.check_draft` is pure Python and numpy: a path of twenty
vertices takes 10-40 ms (the exact membership tests, the depth of the
stretches outside, the path-after-failure analysis, the reasons). On a thread
it would hold the GIL against the session's own worker and slow every frame
while a slider is dragged (``benchmarks/bench_gui.py --task path`` measures
it). :class:`TaskChecker` runs it in a spawned process instead: its thread
only waits on a pipe. It coalesces like :class:`~ftws.gui.worker.LatestWorker`
(it is one): while a check runs, newer requests replace each other and only
the newest is checked next.

The process is a :class:`~ftws.gui.child.ChildProcess` (started with the
first check, and again after it died). The request's workspace crosses the
pipe (a pickled :class:`ftws.Workspace` holds its regions: about 26 kB and
0.5 ms for Fig. 1; with physical limits too, the non-circular curve families
pickle as the calls that made them); a workspace that would not pickle (a
guard for curve families to come) crosses as its robot and resolution
instead, and the process computes it again (:class:`_Recompute`; its own
region cache makes a repeated design cheap). A draft crosses only when it
changed, or when the process is a new one. A report (:class:`ftws.TaskReport`)
does not cross, so views from the process carry its plain-data summary.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..robot import Robot
from ..workspace import Workspace, compute_robot
from .child import ChildDied, ChildProcess, messages
from .task import TaskCheckRequest, TaskDraft, TaskView, check_draft, draft_view
from .worker import LatestWorker, WorkerStats

__all__ = ["TaskChecker"]


@dataclass(frozen=True)
class _Recompute:
    """What crosses the pipe for a workspace that does not pickle: its inputs."""

    robot: Robot
    max_error: float

    def workspace(self) -> Workspace:
        """The same workspace, computed again (in the checker process)."""
        return compute_robot(self.robot, resolution=self.max_error)


def _check_child(conn: Any) -> None:
    """Body of the checker process: ``(workspace, draft or None)`` in, a view's parts out."""
    draft: TaskDraft | None = None
    for message in messages(conn):
        workspace, new_draft = message
        if new_draft is not None:
            draft = new_draft
        try:
            if isinstance(workspace, _Recompute):
                workspace = workspace.workspace()
            if draft is None:
                raise ValueError("the task check process has no task yet")
            view = check_draft(TaskCheckRequest(workspace, draft))
        except ValueError as exc:
            conn.send(("error", str(exc)))
            continue
        except Exception as exc:  # noqa: BLE001 - reported to the GUI, not lost in a child
            conn.send(("error", f"{type(exc).__name__}: {exc}"))
            continue
        conn.send(("view", view.summary, view.error, view.drawing, view.readout, view.check_s))


class TaskChecker:
    """Check task drafts in a spawned process, newest first; publish each view.

    Drafts that need no check (empty, incomplete, invalid, or no workspace
    yet) are answered on the thread at once. The process starts with the first
    check and again after it died.

    Parameters
    ----------
    publish : callable(TaskView)
        Called on the checker's thread with every view.
    on_error : callable(request, message)
        Called instead when a check raised (the core's message) or the process died.
    on_busy : callable(bool), optional
        As :class:`~ftws.gui.worker.LatestWorker`'s: a check is taking a while.
    name : str
        Name of the thread.

    Examples
    --------
    >>> import ftws
    >>> views = []
    >>> checker = TaskChecker(views.append, on_error=print)
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> checker.submit(TaskCheckRequest(ws, TaskDraft().with_point((0.0, 2.1))))
    >>> checker.wait_idle(60.0), views[0].ok, views[0].report is None
    (True, True, True)
    >>> checker.close()
    """

    def __init__(
        self,
        publish: Callable[[TaskView], None],
        *,
        on_error: Callable[[TaskCheckRequest, str], None],
        on_busy: Callable[[bool], None] | None = None,
        name: str = "ftws-task-check",
    ) -> None:
        self._child = ChildProcess(_check_child, "ftws-task-check", "task check")
        # The draft the process holds, and the process (its generation) holding it.
        self._sent: tuple[TaskDraft, int] | None = None
        self._closed = False
        #: The coalescing worker whose thread talks to the process.
        self.worker: LatestWorker[TaskCheckRequest, TaskView] = LatestWorker(
            self._check, publish, on_error=on_error, on_busy=on_busy, name=name
        )

    def submit(self, request: TaskCheckRequest, arrival: float | None = None) -> None:
        """Make ``request`` the newest one (returns at once)."""
        self.worker.submit(request, arrival)

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until nothing is pending or being checked; ``False`` on timeout."""
        return self.worker.wait_idle(timeout)

    @property
    def stats(self) -> WorkerStats:
        """Counts and timings of the checks (``compute_s``: the round trip to the process)."""
        return self.worker.stats

    @property
    def running(self) -> bool:
        """Whether the checker process is alive."""
        return self._child.running

    def _check(self, request: TaskCheckRequest) -> TaskView:
        draft = request.draft
        if request.workspace is None or not len(draft) or draft.error:
            return draft_view(request)
        if self._closed:
            raise ValueError("the task checker is closed")
        ws = request.workspace
        try:
            # Only the worker's thread calls this: _sent cannot change in between.
            generation = self._child.start()
            sent = self._sent
            held = sent is not None and sent[0] is draft and sent[1] == generation
            try:
                reply = self._child.call((ws, None if held else draft))
            except (pickle.PicklingError, AttributeError, TypeError):
                # Pickling failed before anything was written: send the inputs.
                reply = self._child.call(
                    (_Recompute(ws.robot, ws.max_error), None if held else draft)
                )
        except ChildDied as exc:
            self._sent = None
            raise ValueError(f"{exc}; the next check starts a new one") from None
        except RuntimeError as exc:  # closed meanwhile
            raise ValueError(str(exc)) from None
        self._sent = (draft, self._child.generation)
        kind, *payload = reply
        if kind == "error":
            raise ValueError(str(payload[0]))
        summary, error, drawing, readout, check_s = payload
        return TaskView(request, summary, error, drawing, readout, check_s)

    def close(self) -> None:
        """End the process (a check in progress ends at once) and the thread."""
        self._closed = True
        self._child.close()
        self.worker.close()
