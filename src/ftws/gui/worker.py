"""The coalescing "latest wins" worker behind every GUI computation, with its timings.

GUI callbacks only store the newest request and return; one thread per worker
computes the newest request, drops the stale ones and publishes the result.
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
    """One thread that always computes the newest request and drops stale ones.

    :meth:`submit` only stores the request and wakes the thread (a condition
    variable, no polling), so GUI callbacks return at once. While a
    computation runs, newer submissions overwrite each other in a single slot:
    after it finishes, only the newest is computed, and nothing queues behind
    a fast drag. Every result is published (the newest completed state is
    shown while dragging). Exceptions in ``compute`` or ``publish`` never end
    the thread: their message goes to ``on_error``.

    Parameters
    ----------
    compute : callable
        ``request -> result``, run on the worker thread.
    publish : callable
        ``result -> None``, run on the worker thread after ``compute``.
    on_error : callable
        ``(request, message) -> None`` when ``compute`` or ``publish`` raised.
    on_busy : callable, optional
        ``bool -> None``: ``True`` once a computation has run ``busy_delay_s``,
        ``False`` when that computation ends. One long-lived watchdog thread
        times it, so a computation starts no thread of its own.
    busy_delay_s : float
        See ``on_busy``; default :data:`BUSY_DELAY_S`.
    name : str
        Name of the thread.
    max_samples : int
        Timings kept per list in :attr:`stats` (the newest ones).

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
    ) -> None:
        self._compute = compute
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
        self._running = False
        self._closed = False
        self._stats = WorkerStats()
        # The newest latencies (those of _stats.latency_s) in a ring, for a
        # per-frame latency_summary without turning a long list into an array.
        self._ring = np.empty(max_samples, dtype=float)
        self._ring_count = 0  # latencies written since the last reset
        # The computation in progress (numbered from 1; 0 when idle) and when it
        # started, for the busy watchdog; _busy_job is the one showing "busy".
        self._job = 0
        self._active_job = 0
        self._job_start = 0.0
        self._busy_lock = threading.Lock()
        self._busy_job = 0
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._watchdog: threading.Thread | None = None
        if on_busy is not None:
            self._watchdog = threading.Thread(
                target=self._watch_busy, name=f"{name}-busy", daemon=True
            )
            self._watchdog.start()
        self._thread.start()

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
                lambda: not self._has_pending and not self._running, timeout=timeout
            )

    @property
    def stats(self) -> WorkerStats:
        """A copy of the counts and timings so far."""
        with self._cond:
            s = self._stats
            return WorkerStats(
                events=s.events,
                computations=s.computations,
                errors=s.errors,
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
        """Stop the thread after the computation in progress, if any."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        for thread in (self._thread, self._watchdog):
            if thread is not None and threading.current_thread() is not thread:
                thread.join(timeout)

    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._has_pending or self._closed)
                if self._closed:
                    self._cond.notify_all()
                    return
                request = cast(Req, self._pending)  # a request: _has_pending was set
                first, last = self._first_arrival, self._last_arrival
                self._pending = None
                self._has_pending = False
                self._running = True
                self._job += 1
                job = self._active_job = self._job
                self._job_start = time.perf_counter()
                if self._watchdog is not None:
                    self._cond.notify_all()
            self._process(request, first, last, job)
            with self._cond:
                self._running = False
                self._cond.notify_all()

    def _process(self, request: Req, first: float, last: float, job: int) -> None:
        t0 = time.perf_counter()
        failed = False
        try:
            result = self._compute(request)
        except Exception as err:  # noqa: BLE001 - any engine error must reach the status line
            failed = True
            t1 = time.perf_counter()
            self._report(request, err)
        else:
            t1 = time.perf_counter()
            try:
                self._publish(result)
            except Exception as err:  # noqa: BLE001
                failed = True
                self._report(request, err)
        t2 = time.perf_counter()
        with self._busy_lock:
            with self._cond:
                self._active_job = 0
            if self._busy_job == job:
                self._busy_job = 0
                assert self._on_busy is not None
                self._safe_call(self._on_busy, False)
        with self._cond:
            s = self._stats
            s.computations += 1
            s.compute_s.append(t1 - t0)
            s.publish_s.append(t2 - t1)
            if failed:
                s.errors += 1
            else:
                s.latency_s.append(t2 - first)
                s.newest_latency_s.append(t2 - last)
                if len(self._ring):
                    self._ring[self._ring_count % len(self._ring)] = t2 - first
                    self._ring_count += 1
            for samples in (s.compute_s, s.publish_s, s.latency_s, s.newest_latency_s):
                if len(samples) > self._max_samples:
                    del samples[: len(samples) - self._max_samples]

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
