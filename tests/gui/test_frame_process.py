"""ftws.gui.frame_process and ftws.gui.child: frames computed in a process of their own."""

from __future__ import annotations

import time

import numpy as np
import pytest

from ftws import gui as gs
from ftws.gui.child import ChildDied, ChildProcess, echo_body
from ftws.gui.frame_process import FrameProcess
from ftws.names import REGION_NAMES

KINOVA = gs.Design.from_values(
    (0.4454, 0.3143, 0.2553),
    [(-33.11, 33.11), (-68.11, 36.98), (-102.29, 107.04)],
    [(-128.9, 128.9), (-147.8, 147.8), (-120.3, 120.3)],
)


@pytest.fixture(scope="module")
def lane():
    lane = FrameProcess()
    yield lane
    lane.close()


def _same_frames(a: gs.Frame, b: gs.Frame) -> None:
    for name in REGION_NAMES:
        ra, rb = a.workspace.regions[name], b.workspace.regions[name]
        assert (ra.area, ra.n_pieces, ra.exact_area, ra.key) == (
            rb.area,
            rb.n_pieces,
            rb.exact_area,
            rb.key,
        ), name
        assert ra.geometry.equals_exact(rb.geometry, 0.0), name
        la, lb = a.layers[name], b.layers[name]
        np.testing.assert_array_equal(la.vertices, lb.vertices)
        np.testing.assert_array_equal(la.faces, lb.faces)
        np.testing.assert_array_equal(la.segments, lb.segments)
    assert a.readout == b.readout


def test_a_frame_from_the_process_is_the_frame_computed_here(lane) -> None:
    # Physical limits: the corner traces' family functions cross the pipe too.
    request = gs.UpdateRequest(KINOVA)
    frame = lane(request)
    assert lane.local_frames == 0  # the workspace came from the process
    _same_frames(frame, gs.build_frame(request))
    assert frame.engine_s > 0 and frame.compute_s >= frame.engine_s
    # The unpickled workspace still answers membership questions exactly.
    ws = frame.workspace
    here = gs.build_frame(request).workspace
    pts = np.random.default_rng(3).uniform(-1.0, 1.0, (200, 2))
    for name in REGION_NAMES:
        np.testing.assert_array_equal(ws.contains(name, pts), here.contains(name, pts))


def test_a_rejected_design_raises_the_engines_message(lane) -> None:
    bad = gs.Design.from_values(
        (1.0, 2.0, 1.0), [(-11, 11), (-100, 100), (-150, 150)], [(-5, 5), None, None]
    )
    with pytest.raises(ValueError, match="joint 1"):
        lane(gs.UpdateRequest(bad))
    assert lane.ready()  # the process is still there for the next request


def test_a_dead_process_is_replaced_and_a_lost_frame_computed_here(monkeypatch) -> None:
    lane = FrameProcess(start=False)
    try:
        request = gs.UpdateRequest(gs.PRESETS["Fig. 1"])
        first = lane(request)
        assert lane.local_frames == 0 and lane.ready() and lane._child.generation == 1
        lane._child._process.kill()  # the process dies between two frames: a new one
        lane._child._process.join(5.0)
        _same_frames(first, lane(request))
        assert lane.local_frames == 0 and lane._child.generation == 2

        def died(message: object) -> object:
            raise ChildDied("the process stopped unexpectedly (exit code -9)")

        with monkeypatch.context() as m:  # the process dies during a frame
            m.setattr(lane._child, "call", died)
            _same_frames(first, lane(request))
        assert lane.local_frames == 1  # computed on the calling thread instead
    finally:
        lane.close()
    with pytest.raises(ValueError, match="closed"):
        lane(request)


def _dying_body(conn: object) -> None:
    """Echo each message; end the process at once on "die" (a crash during a call)."""
    import os

    while True:
        message = conn.recv()  # type: ignore[attr-defined]
        if message is None:
            return
        if message == "die":
            os._exit(3)
        conn.send(message)  # type: ignore[attr-defined]


def test_child_process_calls_and_restarts() -> None:
    child = ChildProcess(_dying_body, "ftws-test-echo")
    try:
        assert not child.ready()
        assert child.call({"a": 1}) == {"a": 1} and child.generation == 1
        assert child.ready()
        with pytest.raises(ChildDied, match=r"stopped unexpectedly \(exit code 3\)"):
            child.call("die")
        assert not child.running
        assert child.call("y") == "y" and child.generation == 2
    finally:
        child.close()
    with pytest.raises(RuntimeError, match="closed"):
        child.call("z")


def test_child_process_starts_in_the_background() -> None:
    child = ChildProcess(echo_body, "ftws-test-echo")
    try:
        child.start_soon()
        deadline = time.perf_counter() + 60.0
        while not child.ready() and time.perf_counter() < deadline:
            time.sleep(0.02)
        assert child.ready() and child.generation == 1
        assert child.call(3) == 3 and child.generation == 1
    finally:
        child.close()


def test_a_starved_process_is_passed_over_for_a_while(lane) -> None:
    lane(gs.UpdateRequest(gs.PRESETS["Fig. 1"]))
    assert 0.0 < lane.core_share <= 1.0  # measured by the process
    lane._wall_s = lane._cpu_s = lane._idle_until = 0.0  # as new (the machine may be busy)
    assert lane.ready()
    lane._measured(0.10, 0.09)  # a core of its own: still used
    assert lane.ready()
    lane._measured(0.10, 0.02)  # another job holds the cores: a second computation would wait
    assert lane.core_share == 1.0  # the average starts afresh with the probe
    assert not lane.ready()
    lane._idle_until = time.perf_counter()  # the pause is over: one frame measures again
    assert lane.ready()
