"""ftws.gui.worker: the coalescing worker and its timings."""

from __future__ import annotations

import threading
import time

import numpy as np

from ftws import gui as gs

from ._helpers import FIG1
from ._helpers import design as _design


class _Sink:
    def __init__(self) -> None:
        self.results: list[object] = []
        self.errors: list[tuple[object, str]] = []
        self.busy: list[bool] = []
        self.lock = threading.Lock()

    def publish(self, result: object) -> None:
        with self.lock:
            self.results.append(result)

    def error(self, request: object, message: str) -> None:
        with self.lock:
            self.errors.append((request, message))


def test_worker_drops_stale_requests_and_the_latest_wins() -> None:
    started = threading.Event()
    release = threading.Event()
    computed: list[int] = []

    def slow_square(x: int) -> int:
        computed.append(x)
        started.set()
        release.wait(5.0)
        return x * x

    sink = _Sink()
    worker = gs.LatestWorker(slow_square, sink.publish, on_error=sink.error)
    try:
        worker.submit(1)
        assert started.wait(5.0)
        for x in range(2, 51):  # a fast drag while the first computation runs
            worker.submit(x)
        release.set()
        assert worker.wait_idle(5.0)
        assert computed == [1, 50]
        assert sink.results == [1, 2500]
        stats = worker.stats
        assert (stats.events, stats.computations, stats.dropped) == (50, 2, 48)
        assert len(stats.latency_s) == 2
        # The second update answers the oldest dropped event (x=2), so its latency
        # covers the wait for the first computation; the newest one's cannot be longer.
        assert stats.latency_s[1] >= stats.newest_latency_s[1]
    finally:
        worker.close()


def test_worker_reports_a_bad_design_and_keeps_running() -> None:
    sink = _Sink()
    worker = gs.LatestWorker(gs.build_frame, sink.publish, on_error=sink.error)
    try:
        bad = gs.UpdateRequest(_design(links=(1.0, -2.0, 1.0)))
        worker.submit(bad)
        assert worker.wait_idle(10.0)
        assert sink.results == []
        assert sink.errors[0][0] is bad
        assert "l2" in sink.errors[0][1] and "must be positive" in sink.errors[0][1]
        worker.submit(gs.UpdateRequest(FIG1))
        assert worker.wait_idle(10.0)
        assert len(sink.results) == 1 and worker.stats.errors == 1
    finally:
        worker.close()


def test_worker_survives_unexpected_errors_in_compute_and_publish(capsys) -> None:
    sink = _Sink()

    def compute(x: int) -> int:
        if x == 0:
            raise ZeroDivisionError("boom")
        return x

    def publish(x: int) -> None:
        if x == 2:
            raise RuntimeError("sink broke")
        sink.publish(x)

    worker = gs.LatestWorker(compute, publish, on_error=sink.error)
    try:
        for x in (0, 2, 3):
            worker.submit(x)
            assert worker.wait_idle(5.0)
        assert sink.results == [3]
        assert [m for _, m in sink.errors] == [
            "ZeroDivisionError: boom",
            "RuntimeError: sink broke",
        ]
    finally:
        worker.close()
    assert "ZeroDivisionError" in capsys.readouterr().err  # the traceback is printed


def test_busy_indicator_only_for_slow_computations() -> None:
    sink = _Sink()

    def compute(seconds: float) -> float:
        time.sleep(seconds)
        return seconds

    worker = gs.LatestWorker(
        compute, sink.publish, on_error=sink.error, on_busy=sink.busy.append, busy_delay_s=0.05
    )
    try:
        worker.submit(0.0)
        assert worker.wait_idle(5.0)
        time.sleep(0.1)  # a timer that fired late would show up here
        assert sink.busy == []
        worker.submit(0.3)
        assert worker.wait_idle(5.0)
        assert sink.busy == [True, False]
    finally:
        worker.close()


def test_stats_percentiles_and_sample_cap() -> None:
    sink = _Sink()
    worker = gs.LatestWorker(lambda x: x, sink.publish, on_error=sink.error, max_samples=3)
    try:
        for x in range(5):
            worker.submit(x)
            assert worker.wait_idle(5.0)
        stats = worker.stats
        assert stats.computations == 5 and len(stats.latency_s) == 3
        assert stats.median_latency() <= stats.p95_latency()
        assert "events=5 computations=5 dropped=0" in stats.summary()
        # The status line's summary covers the same (newest) samples.
        median, p95, count = worker.latency_summary()
        assert count == 3 and (median, p95) == tuple(np.percentile(stats.latency_s, [50, 95]))
        worker.reset_stats()
        assert worker.stats.events == 0 and worker.latency_summary()[2] == 0
        worker.submit(7)
        assert worker.wait_idle(5.0)
        assert worker.latency_summary()[::2] == (worker.stats.latency_s[0], 1)
    finally:
        worker.close()
    assert np.isnan(gs.percentile([], 50))


def test_worker_starts_no_thread_per_computation() -> None:
    counts: list[int] = []

    def compute(x: int) -> int:
        counts.append(threading.active_count())
        return x

    sink = _Sink()
    worker = gs.LatestWorker(
        compute, sink.publish, on_error=sink.error, on_busy=sink.busy.append, busy_delay_s=1.0
    )
    try:
        for x in range(20):
            worker.submit(x)
            assert worker.wait_idle(5.0)
        # The worker and its busy watchdog are long-lived: no timer thread per job.
        assert len(set(counts)) == 1, counts
        assert sink.busy == []
    finally:
        worker.close()


def test_closed_worker_ignores_new_requests() -> None:
    sink = _Sink()
    worker = gs.LatestWorker(lambda x: x, sink.publish, on_error=sink.error)
    worker.close()
    worker.submit(1)
    assert worker.stats.events == 0 and sink.results == []


def test_a_second_lane_takes_the_newest_request_while_the_first_is_busy() -> None:
    release = threading.Event()
    first_started = threading.Event()
    on_lane: list[tuple[str, int]] = []

    def slow(x: int) -> int:
        on_lane.append(("first", x))
        first_started.set()
        release.wait(5.0)
        return x

    def quick(x: int) -> int:
        on_lane.append(("second", x))
        return x

    sink = _Sink()
    worker = gs.LatestWorker(slow, sink.publish, on_error=sink.error, lanes=[quick])
    try:
        assert worker.lanes == 2
        worker.submit(1)
        assert first_started.wait(5.0)
        worker.submit(2)  # the first lane is busy: the second computes it at once
        deadline = time.perf_counter() + 5.0
        while not sink.results and time.perf_counter() < deadline:
            time.sleep(0.01)
        assert sink.results == [2]
        release.set()
        assert worker.wait_idle(5.0)
        # Request 1 finished after request 2 was shown: it is dropped, not published.
        assert on_lane == [("first", 1), ("second", 2)]
        assert sink.results == [2] and not sink.errors
        stats = worker.stats
        assert (stats.events, stats.computations, stats.superseded) == (2, 2, 1)
        assert len(stats.latency_s) == 1  # one published result answers both events
    finally:
        release.set()
        worker.close()


def test_lanes_publish_one_at_a_time_and_in_request_order() -> None:
    rng = np.random.default_rng(7)
    delays = {x: float(rng.uniform(0.0, 0.02)) for x in range(60)}
    inside = threading.Lock()
    overlaps: list[int] = []
    published: list[int] = []

    def compute(x: int) -> int:
        time.sleep(delays[x])
        return x

    def publish(x: int) -> None:
        if not inside.acquire(blocking=False):
            overlaps.append(x)
            return
        try:
            published.append(x)
            time.sleep(0.002)
        finally:
            inside.release()

    worker = gs.LatestWorker(compute, publish, on_error=print, lanes=[compute, compute])
    try:
        for x in range(60):
            worker.submit(x)
            time.sleep(0.004)
        assert worker.wait_idle(10.0)
        assert overlaps == []
        assert published == sorted(published) and len(set(published)) == len(published)
        assert published[-1] == 59  # the newest request is always shown
        stats = worker.stats
        assert len(published) == stats.computations - stats.superseded
    finally:
        worker.close()


def test_a_lane_that_is_not_ready_is_passed_over() -> None:
    class NotReady:
        calls = 0

        def ready(self) -> bool:
            return False

        def __call__(self, x: int) -> int:
            NotReady.calls += 1
            return x

    release = threading.Event()
    sink = _Sink()

    def slow(x: int) -> int:
        release.wait(5.0)
        return x

    worker = gs.LatestWorker(slow, sink.publish, on_error=sink.error, lanes=[NotReady()])
    try:
        worker.submit(1)
        worker.submit(2)
        time.sleep(0.05)
        release.set()
        assert worker.wait_idle(5.0)
        assert NotReady.calls == 0 and sink.results[-1] == 2
    finally:
        release.set()
        worker.close()


def test_an_error_on_a_superseded_lane_is_not_reported() -> None:
    release = threading.Event()
    started = threading.Event()

    def slow_fail(x: int) -> int:
        started.set()
        release.wait(5.0)
        raise ValueError("stale design")

    sink = _Sink()
    worker = gs.LatestWorker(slow_fail, sink.publish, on_error=sink.error, lanes=[lambda x: x])
    try:
        worker.submit(1)
        assert started.wait(5.0)
        worker.submit(2)
        deadline = time.perf_counter() + 5.0
        while not sink.results and time.perf_counter() < deadline:
            time.sleep(0.01)
        release.set()
        assert worker.wait_idle(5.0)
        assert sink.results == [2] and sink.errors == []
        assert worker.stats.superseded == 1 and worker.stats.errors == 0
    finally:
        release.set()
        worker.close()
