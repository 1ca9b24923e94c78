"""The coalescing "latest wins" worker behind every GUI computation, with its timings.

GUI callbacks only store the newest request and return; a thread per worker
computes the newest request, drops the stale ones and publishes the result.
A worker may have more lanes (e.g. :class:`ftws.gui.frame_process.FrameProcess`,
a computation in a process of its own): a lane takes the newest request only
while every lane before it is busy, and the results are published in the order
of their requests, a result older than one already shown being dropped.
:class:`WorkerStats` holds what the benchmark and the status line report.
"""

from __future__ import annotations

import threading
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Generic, TypeVar, cast

import numpy as np

from .constants import BUSY_DELAY_S

__all__ = ["LatestWorker", "WorkerStats", "percentile"]

#: Timings a worker keeps per list (the newest).
_MAX_SAMPLES = 10_000


def percentile(values: Sequence[float], q: float) -> float:
    """Return the ``q``-th percentile (0-100) of ``values``; NaN when there are none.

    Examples
    --------
    >>> percentile([3.0, 1.0, 2.0], 50)
    2.0
    >>> percentile([], 95)
    nan
    """
    if len(values) == 0:
        return float("nan")
    return float(np.percentile(np.asarray(values, dtype=float), q))


@dataclass
class WorkerStats:
    """Counts and per-update timings of a :class:`LatestWorker` (seconds).

    Attributes
    ----------
    events : int
        Requests submitted.
    computations : int
        Requests actually computed (the others were superseded and dropped).
    errors : int
        Computations that raised (their message went to ``on_error``).
    superseded : int
        Computations finished after a newer request's result was published (on
        another lane): neither published nor reported.
    latency_s : list of float
        Per published update: from the arrival of the *oldest* event it answers
        (a dropped event is answered by the next computation) to the end of
        publishing. This is what a user waits for.
    newest_latency_s : list of float
        Per published update: from the arrival of the request computed to the end
        of publishing.
    compute_s : list of float
        Per computation: time in ``compute``.
    publish_s : list of float
        Per computation: time in ``publish`` (or ``on_error``).
    """

    events: int = 0
    computations: int = 0
    errors: int = 0
    superseded: int = 0
    latency_s: list[float] = field(default_factory=list)
    newest_latency_s: list[float] = field(default_factory=list)
    compute_s: list[float] = field(default_factory=list)
    publish_s: list[float] = field(default_factory=list)

    @property
    def dropped(self) -> int:
        """Events superseded before they were computed."""
        return self.events - self.computations

    def median_latency(self) -> float:
        """Median of :attr:`latency_s`."""
        return percentile(self.latency_s, 50)

    def p95_latency(self) -> float:
        """95th percentile of :attr:`latency_s`."""
        return percentile(self.latency_s, 95)

    def summary(self) -> str:
        """Return a one-line report, times in milliseconds."""
        return (
            f"events={self.events} computations={self.computations} dropped={self.dropped} "
            f"errors={self.errors} latency median={1e3 * self.median_latency():.1f} ms "
            f"p95={1e3 * self.p95_latency():.1f} ms compute median="
            f"{1e3 * percentile(self.compute_s, 50):.1f} ms"
        )


Req = TypeVar("Req")
Res = TypeVar("Res")


class LatestWorker(Generic[Req, Res]):
    """Threads that always compute the newest request and drop stale ones.

    :meth:`submit` only stores the request and wakes a thread (a condition
    variable, no polling), so GUI callbacks return at once. While a
    computation runs, newer submissions overwrite each other in a single slot:
    after it finishes, only the newest is computed, and nothing queues behind
    a fast drag. Every result is published (the newest completed state is
    shown while dragging). Exceptions in ``compute`` or ``publish`` never end
    a thread: their message goes to ``on_error``.

    With ``lanes``, each extra lane (its own ``compute``) has a thread too and
    takes the newest request only while every lane before it is computing: a
    request then starts at once instead of waiting for the one in progress.
    ``publish`` is never called for two results at once, and results are
    published in the order of their requests: a result finished after a newer
    one was published is dropped (counted in ``superseded``).

    Parameters
    ----------
    compute : callable
        ``request -> result``, run on the first lane's thread.
    publish : callable
        ``result -> None``, run on the thread that computed the result.
    on_error : callable
        ``(request, message) -> None`` when ``compute`` or ``publish`` raised
        (not for a computation already superseded).
    on_busy : callable, optional
        ``bool -> None``: ``True`` once the newest computation has run
        ``busy_delay_s``, ``False`` when that computation ends. One long-lived
        watchdog thread times it, so a computation starts no thread of its own.
    busy_delay_s : float
        See ``on_busy``; default :data:`BUSY_DELAY_S`.
    name : str
        Name of the threads.
    max_samples : int
        Timings kept per list in :attr:`stats` (the newest ones).
    lanes : sequence of callable
        More ``request -> result`` computations, each on a thread of its own, in
        the order they are tried. A lane with a ``ready()`` method is passed over
        while it returns ``False`` (e.g. its process is still starting).

    Examples
    --------
    >>> out = []
    >>> worker = LatestWorker(lambda x: x * x, out.append, on_error=print)
    >>> worker.submit(3)
    >>> worker.wait_idle(5.0), out
    (True, [9])
    >>> worker.close()
    """

    def __init__(
        self,
        compute: Callable[[Req], Res],
        publish: Callable[[Res], None],
        *,
        on_error: Callable[[Req, str], None],
        on_busy: Callable[[bool], None] | None = None,
        busy_delay_s: float = BUSY_DELAY_S,
        name: str = "ftws-gui-worker",
        max_samples: int = _MAX_SAMPLES,
        lanes: Sequence[Callable[[Req], Res]] = (),
    ) -> None:
        self._computes: tuple[Callable[[Req], Res], ...] = (compute, *lanes)
        self._publish = publish
        self._on_error = on_error
        self._on_busy = on_busy
        self._busy_delay_s = busy_delay_s
        self._max_samples = max_samples
        self._cond = threading.Condition()
        self._pending: Req | None = None
        self._has_pending = False
        self._first_arrival = 0.0
        self._last_arrival = 0.0
        self._lane_busy = [False] * len(self._computes)
        self._closed = False
        self._stats = WorkerStats()
        # The newest latencies (those of _stats.latency_s) in a ring, for a
        # per-frame latency_summary without turning a long list into an array.
        self._ring = np.empty(max_samples, dtype=float)
        self._ring_count = 0  # latencies written since the last reset
        # Computations are numbered from 1 in the order they start (the order of
        # their requests). _unanswered: the first event arrival of each one whose
        # events no published result answers yet; _shown: the newest published.
        self._job = 0
        self._unanswered: dict[int, float] = {}
        self._shown = 0
        self._publish_lock = threading.Lock()
        # The newest computation (0 when it ended) and when it started, for the
        # busy watchdog; _busy_job is the one showing "busy".
        self._active_job = 0
        self._job_start = 0.0
        self._busy_lock = threading.Lock()
        self._busy_job = 0
        self._threads = [
            threading.Thread(
                target=self._run,
                args=(lane,),
                name=name if lane == 0 else f"{name}-{lane}",
                daemon=True,
            )
            for lane in range(len(self._computes))
        ]
        self._watchdog: threading.Thread | None = None
        if on_busy is not None:
            self._watchdog = threading.Thread(
                target=self._watch_busy, name=f"{name}-busy", daemon=True
            )
            self._watchdog.start()
        for thread in self._threads:
            thread.start()

    def submit(self, request: Req, arrival: float | None = None) -> None:
        """Make ``request`` the newest one (thread-safe, returns at once).

        Parameters
        ----------
        request : object
        arrival : float, optional
            ``time.perf_counter()`` when the event arrived; now by default.
        """
        now = time.perf_counter() if arrival is None else arrival
        with self._cond:
            if self._closed:
                return
            if not self._has_pending:
                self._first_arrival = now
            self._pending = request
            self._has_pending = True
            self._last_arrival = now
            self._stats.events += 1
            self._cond.notify_all()

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until nothing is pending or running; ``False`` on timeout."""
        with self._cond:
            return self._cond.wait_for(
                lambda: not self._has_pending and not any(self._lane_busy), timeout=timeout
            )

    @property
    def lanes(self) -> int:
        """How many lanes compute requests (1 without ``lanes``)."""
        return len(self._computes)

    @property
    def stats(self) -> WorkerStats:
        """A copy of the counts and timings so far."""
        with self._cond:
            s = self._stats
            return WorkerStats(
                events=s.events,
                computations=s.computations,
                errors=s.errors,
                superseded=s.superseded,
                latency_s=list(s.latency_s),
                newest_latency_s=list(s.newest_latency_s),
                compute_s=list(s.compute_s),
                publish_s=list(s.publish_s),
            )

    def latency_summary(self) -> tuple[float, float, int]:
        """Median and 95th percentile of the update latency (seconds) and their count.

        Cheaper than ``stats`` (no copy of the timings), for a status line per update.
        """
        with self._cond:
            samples = self._ring[: min(self._ring_count, len(self._ring))].copy()
        if len(samples) == 0:
            return float("nan"), float("nan"), 0
        median, p95 = np.percentile(samples, [50, 95])
        return float(median), float(p95), len(samples)

    def reset_stats(self) -> None:
        """Forget counts and timings (for a benchmark's warm-up)."""
        with self._cond:
            self._stats = WorkerStats()
            self._ring_count = 0

    def close(self, timeout: float = 5.0) -> None:
        """Stop the threads after the computations in progress, if any."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        for thread in (*self._threads, self._watchdog):
            if thread is not None and threading.current_thread() is not thread:
                thread.join(timeout)

    def _may_take(self, lane: int) -> bool:
        """Whether ``lane`` takes the pending request now (under ``_cond``)."""
        if not self._has_pending or not all(self._lane_busy[:lane]):
            return False
        ready = getattr(self._computes[lane], "ready", None)
        return ready is None or bool(ready())

    def _run(self, lane: int) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._closed or self._may_take(lane))
                if self._closed:
                    self._cond.notify_all()
                    return
                request = cast(Req, self._pending)  # a request: _has_pending was set
                first, last = self._first_arrival, self._last_arrival
                self._pending = None
                self._has_pending = False
                self._lane_busy[lane] = True
                self._job += 1
                job = self._active_job = self._job
                self._unanswered[job] = first
                self._job_start = time.perf_counter()
                # Wakes the watchdog, and the next lane (this one is busy now).
                self._cond.notify_all()
            self._process(lane, request, last, job)
            with self._cond:
                self._lane_busy[lane] = False
                self._cond.notify_all()

    def _process(self, lane: int, request: Req, last: float, job: int) -> None:
        t0 = time.perf_counter()
        failed = stale = False
        try:
            result = self._computes[lane](request)
        except Exception as err:  # noqa: BLE001 - any engine error must reach the status line
            failed = True
            t1 = time.perf_counter()
            with self._cond:
                stale = job < self._shown
            if not stale:
                self._report(request, err)
        else:
            t1 = time.perf_counter()
            with self._publish_lock:
                with self._cond:
                    stale = job < self._shown
                if not stale:
                    try:
                        self._publish(result)
                    except Exception as err:  # noqa: BLE001
                        failed = True
                        self._report(request, err)
                    with self._cond:
                        self._shown = max(self._shown, job)
        t2 = time.perf_counter()
        self._end_busy(job)
        with self._cond:
            s = self._stats
            s.computations += 1
            s.compute_s.append(t1 - t0)
            s.publish_s.append(t2 - t1)
            if stale:
                s.superseded += 1
            elif failed:
                s.errors += 1
            # The events this result answers: its own and those of every earlier
            # computation not answered yet (superseded ones answer none).
            answered = [j for j in self._unanswered if j <= job]
            oldest = min([self._unanswered.pop(j) for j in answered], default=t2)
            if answered and not failed and not stale:
                s.latency_s.append(t2 - oldest)
                s.newest_latency_s.append(t2 - last)
                if len(self._ring):
                    self._ring[self._ring_count % len(self._ring)] = t2 - oldest
                    self._ring_count += 1
            for samples in (s.compute_s, s.publish_s, s.latency_s, s.newest_latency_s):
                if len(samples) > self._max_samples:
                    del samples[: len(samples) - self._max_samples]

    def _end_busy(self, job: int) -> None:
        """``job`` ended: it is no longer the newest computation; hide its "busy"."""
        with self._busy_lock:
            with self._cond:
                if self._active_job == job:
                    self._active_job = 0
            if self._busy_job == job:
                self._busy_job = 0
                assert self._on_busy is not None
                self._safe_call(self._on_busy, False)

    def _watch_busy(self) -> None:
        """Show "busy" for a computation still running ``busy_delay_s`` after its start."""
        watched = 0  # the last job this thread has dealt with
        while True:
            with self._cond:
                while True:
                    if self._closed:
                        return
                    if self._active_job and self._active_job != watched:
                        remaining = self._job_start + self._busy_delay_s - time.perf_counter()
                        if remaining <= 0:
                            job = watched = self._active_job
                            break
                        self._cond.wait(remaining)
                    else:
                        self._cond.wait()  # woken when a computation starts or on close
            # Under _busy_lock, "still running" and the call to on_busy happen before
            # (or after) the worker's end-of-job check, so True never follows False.
            with self._busy_lock:
                with self._cond:
                    still_running = self._active_job == job
                if still_running:
                    self._busy_job = job
                    assert self._on_busy is not None
                    self._safe_call(self._on_busy, True)

    def _report(self, request: Req, err: Exception) -> None:
        if isinstance(err, ValueError):
            message = str(err)
        else:
            traceback.print_exception(err)
            message = f"{type(err).__name__}: {err}"
        self._safe_call(self._on_error, request, message)

    @staticmethod
    def _safe_call(func: Callable[..., None], *args: object) -> None:
        try:
            func(*args)
        except Exception:  # noqa: BLE001 - a broken sink must not end the worker
            traceback.print_exc()
