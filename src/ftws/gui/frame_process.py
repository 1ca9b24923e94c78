"""A second lane of frames: the engine in a process of its own.

With physical limits a frame spends 20-90 ms in :func:`ftws.compute`, and the
session's worker (:class:`~ftws.gui.worker.LatestWorker`) computes one request
at a time: while a slider is dragged, an event waits for the computation in
progress and then for its own, about twice the compute time. A
:class:`FrameProcess` is a second lane of that worker: while the first lane
computes, the newest request is computed at once in a spawned process (the
second core), so an event waits at most about half a computation more.

A second computation at once only helps where a core is free. The process
measures the share of a core each of its computations got (CPU time / wall
time): while that share stays below
:data:`~ftws.gui.constants.FRAME_PROCESS_MIN_SHARE` (another job keeps the
cores busy), :meth:`FrameProcess.ready` says no and the worker computes on its
thread alone; every :data:`~ftws.gui.constants.FRAME_PROCESS_PROBE_S` one
frame measures again.

The request's design crosses the pipe; the computed :class:`ftws.Workspace`
comes back pickled (about 30-60 kB, 1 ms) and is converted for drawing on the
lane's thread with the session's :class:`~ftws.gui.layers.LayerCache`. The
process's own region cache serves regions a drag does not change. Both lanes
run the same engine on the same design: a frame is the same whichever lane
computed it. A workspace that does not pickle, or a process that died, is
computed on the lane's thread instead (the process starts again for the
next request).
"""

from __future__ import annotations

import os
import pickle
import time
import traceback
from typing import Any

from .child import ChildProcess, messages
from .constants import FRAME_PROCESS_MIN_SHARE, FRAME_PROCESS_PROBE_S
from .design import compute_design
from .frame import Frame, UpdateRequest, frame_from_workspace, warm_engine_imports
from .layers import LayerCache

__all__ = ["DEFAULT_FRAME_PROCESSES", "FrameProcess", "frame_body"]

#: Frame processes per tab that ``ftws-gui`` starts: one where there is a second core.
DEFAULT_FRAME_PROCESSES = 1 if (os.cpu_count() or 1) >= 2 else 0


def frame_body(conn: Any) -> None:
    """Body of the frame process: a :class:`~ftws.gui.design.Design` in, its workspace out.

    Replies ``("workspace", ws, engine_s, cpu_s)`` (the engine's wall and CPU
    seconds), ``("error", message)`` for a design the engine rejects (or an
    unexpected error, its traceback printed here), or ``("local", engine_s,
    cpu_s)`` for a workspace that does not pickle.
    """
    for design in messages(conn):
        t0 = time.perf_counter()
        c0 = time.process_time()
        try:
            ws = compute_design(design)
        except ValueError as exc:
            conn.send(("error", str(exc)))
            continue
        except Exception as exc:  # noqa: BLE001 - reported to the GUI, not lost in a child
            traceback.print_exc()
            conn.send(("error", f"{type(exc).__name__}: {exc}"))
            continue
        engine_s = time.perf_counter() - t0
        cpu_s = time.process_time() - c0
        try:
            conn.send(("workspace", ws, engine_s, cpu_s))
        except (pickle.PicklingError, AttributeError, TypeError):
            # Pickling failed before anything was written.
            conn.send(("local", engine_s, cpu_s))


class FrameProcess:
    """Compute frames in a spawned process: a lane for the session's worker.

    Parameters
    ----------
    cache : LayerCache, optional
        The session's drawing-data cache (shared with its first lane).
    start : bool
        Start the process now, in the background (default); otherwise with the
        first frame.

    Examples
    --------
    >>> from ftws.gui import Design, UpdateRequest, build_frame
    >>> lane = FrameProcess()
    >>> design = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> frame = lane(UpdateRequest(design))
    >>> frame.workspace.area("WF") == build_frame(UpdateRequest(design)).workspace.area("WF")
    True
    >>> lane.frames, lane.local_frames
    (1, 0)
    >>> lane.close()
    """

    def __init__(self, cache: LayerCache | None = None, *, start: bool = True) -> None:
        self.cache = LayerCache() if cache is None else cache
        self._child = ChildProcess(frame_body, "ftws-frames", "frame", prepare=warm_engine_imports)
        #: Frames this lane computed, and those of them computed on the calling thread
        #: instead of the process (the workspace did not pickle, or the process died).
        self.frames = 0
        self.local_frames = 0
        self._closed = False
        # Running sums (decaying) of the process's engine CPU and wall seconds, and
        # until when the lane is passed over (time.perf_counter()).
        self._cpu_s = 0.0
        self._wall_s = 0.0
        self._idle_until = 0.0
        if start:
            self._child.start_soon()

    def ready(self) -> bool:
        """Whether the process is up, idle and had a core of its own lately.

        The worker passes over this lane otherwise.
        """
        return self._child.ready() and time.perf_counter() >= self._idle_until

    @property
    def core_share(self) -> float:
        """The share of a core the process's computations got lately (1.0 before any)."""
        return self._cpu_s / self._wall_s if self._wall_s > 0 else 1.0

    def _measured(self, engine_s: float, cpu_s: float) -> None:
        """Count one computation's wall and CPU time; pass over the lane if it was starved."""
        decay = 0.7  # the last few computations count
        self._wall_s = decay * self._wall_s + engine_s
        self._cpu_s = decay * self._cpu_s + min(cpu_s, engine_s)
        if self.core_share < FRAME_PROCESS_MIN_SHARE:
            self._idle_until = time.perf_counter() + FRAME_PROCESS_PROBE_S
            # The probe after the pause starts the average afresh.
            self._wall_s = self._cpu_s = 0.0

    def __call__(self, request: UpdateRequest) -> Frame:
        """Compute ``request``'s frame: the workspace in the process, the layers here.

        Raises
        ------
        ValueError
            For a design the engine rejects (its message).
        """
        t0 = time.perf_counter()
        try:
            kind, *payload = self._child.call(request.design)
        except RuntimeError:  # ChildDied, or closed
            if self._closed:
                raise ValueError("the frame process is closed") from None
            kind, payload = "local", []
        self.frames += 1
        if kind == "error":
            raise ValueError(str(payload[0]))
        if kind == "workspace":
            ws, engine_s, cpu_s = payload
            self._measured(engine_s, cpu_s)
        else:
            self.local_frames += 1
            ws = compute_design(request.design)
            engine_s = time.perf_counter() - t0
        return frame_from_workspace(request, ws, self.cache, started=t0, engine_s=engine_s)

    def close(self) -> None:
        """End the process; a frame in progress then raises ``ValueError``."""
        self._closed = True
        self._child.close()
