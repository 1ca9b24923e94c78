"""The task check in its own process (ftws.gui.task_worker.TaskChecker)."""

from __future__ import annotations

import pickle
import time

import numpy as np
import pytest

import ftws
from ftws.gui.task import TaskCheckRequest, TaskDraft, check_draft
from ftws.gui.task_worker import TaskChecker

from ._helpers import a3


@pytest.fixture
def checker():
    views, errors = [], []
    c = TaskChecker(views.append, on_error=lambda r, m: errors.append(m))
    c.views, c.errors = views, errors  # type: ignore[attr-defined]
    yield c
    c.close()


def _path() -> TaskDraft:
    t = np.radians(np.linspace(-60.0, 60.0, 8))
    return TaskDraft("path", 2.1 * np.stack([np.cos(t), np.sin(t)], axis=1))


def test_the_process_gives_what_the_check_gives_here(checker) -> None:
    ws = ftws.compute(**a3(120.0).compute_kwargs())
    request = TaskCheckRequest(ws, _path())
    checker.submit(request)
    assert checker.wait_idle(60.0) and not checker.errors
    (view,) = checker.views
    here = check_draft(request)
    assert view.request is request and view.report is None and here.report is not None
    assert view.summary == here.summary and view.readout == here.readout
    for name in ("points_in", "points_out", "lines_in", "lines_out", "breaks"):
        np.testing.assert_array_equal(getattr(view.drawing, name), getattr(here.drawing, name))
    assert checker.running


def test_a_workspace_with_physical_limits_is_checked_too(checker) -> None:
    # Its corner traces' family functions pickle as the calls that made them.
    ws = ftws.compute((1.0, 2.0, 1.0), [(-11, 11), (-100, 100), (-150, 150)], [(-170.0, 170.0)] * 3)
    again = pickle.loads(pickle.dumps(ws))
    assert [again.area(n) for n in ws.regions] == [ws.area(n) for n in ws.regions]
    for draft in (_path(), TaskDraft("points", np.array([[0.0, 2.1], [3.5, 0.0]]))):
        request = TaskCheckRequest(ws, draft)
        checker.submit(request)
        assert checker.wait_idle(60.0) and not checker.errors
        view, here = checker.views[-1], check_draft(request)
        assert view.request is request and view.summary == here.summary
        assert view.readout == here.readout


class _Unpicklable(ftws.Workspace):
    """A workspace that refuses to pickle (as one with a curve family that cannot)."""

    def __reduce_ex__(self, protocol: object) -> object:
        raise TypeError("cannot pickle this workspace")


def test_a_workspace_that_does_not_pickle_is_computed_again_there(checker) -> None:
    ws = ftws.compute(**a3(150.0).compute_kwargs())
    odd = _Unpicklable(robot=ws.robot, regions=ws.regions, max_error=ws.max_error)
    with pytest.raises(TypeError):
        pickle.dumps(odd)
    request = TaskCheckRequest(odd, _path())
    checker.submit(request)
    assert checker.wait_idle(60.0) and not checker.errors
    assert checker.views[-1].summary == check_draft(request).summary


def test_the_newest_request_wins(checker) -> None:
    draft = _path()
    requests = [
        TaskCheckRequest(ftws.compute(**a3(h).compute_kwargs()), draft) for h in (150, 130, 110, 90)
    ]
    for request in requests:
        checker.submit(request)
    assert checker.wait_idle(60.0) and not checker.errors
    assert checker.views[-1].request is requests[-1]
    assert len(checker.views) <= len(requests)
    margins = [v.summary["margin"] for v in checker.views]
    assert margins[-1] == pytest.approx(check_draft(requests[-1]).summary["margin"], abs=0)


def test_drafts_without_a_check_never_reach_the_process(checker) -> None:
    ws = ftws.compute(**a3(150.0).compute_kwargs())
    for draft in (TaskDraft(), TaskDraft("path").with_point((0.0, 2.0))):
        checker.submit(TaskCheckRequest(ws, draft))
        assert checker.wait_idle(10.0)
    checker.submit(TaskCheckRequest(None, _path()))
    assert checker.wait_idle(10.0)
    assert len(checker.views) == 3 and not checker.running


def test_a_dead_process_is_replaced_and_one_dying_mid_check_reported(checker) -> None:
    ws = ftws.compute(**a3(150.0).compute_kwargs())
    draft = _path()
    checker.submit(TaskCheckRequest(ws, draft))
    assert checker.wait_idle(60.0)
    first = checker._child._process
    first.kill()
    first.join(5.0)
    checker.submit(TaskCheckRequest(ws, draft))  # dead between checks: a new one, quietly
    assert checker.wait_idle(60.0) and not checker.errors and len(checker.views) == 2
    second = checker._child._process
    assert second is not first and second.is_alive()
    # A check of seconds (a path of 100000 vertices), killed while it runs.
    t = np.linspace(0.0, 1.0, 100_000)
    slow = TaskDraft("path", np.stack([2.1 * np.cos(t), 2.1 * np.sin(t)], axis=1))
    checker.submit(TaskCheckRequest(ws, slow))
    time.sleep(1.0)
    assert not checker.wait_idle(0.0)  # still checking
    second.kill()
    assert checker.wait_idle(30.0)
    (message,) = checker.errors
    assert "the task check process stopped unexpectedly" in message
    checker.submit(TaskCheckRequest(ws, draft))
    assert checker.wait_idle(60.0) and len(checker.views) == 3 and checker.running
    third = checker._child._process
    checker.close()
    assert not checker.running and not third.is_alive()
