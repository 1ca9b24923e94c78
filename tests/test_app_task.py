"""The Task folder's wiring (ftws.app_task), on a real viser server without a browser.

The pure logic (drafts, files, the check and its drawing) is tested in
tests/gui/test_task.py; here a :class:`ftws.app.Session` is built on a server, as
the benchmark does, and driven through the methods its controls call.
"""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from ftws import gui as gs
from ftws.app import Session
from ftws.taskfiles import MAX_TASK_POINTS

from ._helpers import wait_for_progress, wait_until

# Fig. 1: (0, 2.1) is in WF, (3.7, 1.3) in W0 only.
IN_WF, OUT_WF = (0.0, 2.1), (3.7, 1.3)


def _settle(session: Session) -> None:
    assert session.worker.wait_idle(30.0)
    assert session.task.checker.wait_idle(30.0)


class _Client:
    """Stands in for a viser client: keeps the files sent to it."""

    def __init__(self) -> None:
        self.files: list[tuple[str, bytes]] = []

    def send_file_download(self, name: str, data: bytes, save_immediately: bool = False) -> None:
        self.files.append((name, data))


def _upload(panel, name: str, content: bytes) -> None:
    """What the upload button does with a file."""
    panel._on_load(
        SimpleNamespace(target=SimpleNamespace(value=SimpleNamespace(name=name, content=content)))
    )


def test_task_mode_takes_the_clicks_and_says_so(session: Session) -> None:
    panel = session.task
    session.click(IN_WF)  # task mode off: the inspector gets the click
    assert session.point == IN_WF and len(panel.draft) == 0
    assert gs.TASK_MODE not in session.gui_status.content
    panel.set_mode(True)
    assert panel.gui_mode.value is True
    assert session.gui_status.content.endswith(gs.TASK_MODE)
    session.click(OUT_WF)
    session.click(IN_WF)
    _settle(session)
    assert session.point == IN_WF  # unchanged: the clicks went to the task
    np.testing.assert_array_equal(panel.draft.xy, [OUT_WF, IN_WF])
    assert "Ready" in session.gui_status.content and gs.TASK_MODE in session.gui_status.content
    panel.set_mode(False)
    assert gs.TASK_MODE not in session.gui_status.content
    session.click(OUT_WF)
    assert session.point == OUT_WF and len(panel.draft) == 2


def test_points_are_drawn_by_membership_and_read_out(session: Session) -> None:
    panel = session.task
    panel.add_point(IN_WF)
    panel.add_point(OUT_WF)
    _settle(session)
    view = panel.view
    assert view is not None and view.ok is False
    assert panel.gui_readout.content == view.readout
    assert "1 of 2 points outside WF" in view.readout
    nodes = panel.nodes
    assert set(nodes) == {"/task/point_halo", "/task/points_in", "/task/points_out"}
    # Sent as float32 (1e-7 relative), not viser's default float16.
    np.testing.assert_allclose(nodes["/task/points_in"].points[:, :2], [IN_WF], atol=1e-6)
    np.testing.assert_allclose(nodes["/task/points_out"].points[:, :2], [OUT_WF], atol=1e-6)
    assert tuple(nodes["/task/points_out"].colors) == gs.TASK_OUTSIDE_RGB
    assert tuple(nodes["/task/points_in"].colors) == gs.TASK_INSIDE_RGB
    # Above WF and the candidate arcs, under the arm.
    reach = session.design.reach
    z = nodes["/task/points_in"].position[2]
    assert gs.layer_height("candidates", reach) < z < gs.ARM_Z * reach


def test_the_check_follows_the_sliders(session: Session) -> None:
    panel = session.task
    panel.load("route.csv", b"# ftws task: path\n0,2.1\n0.4,2.06\n0.8,1.95\n")
    _settle(session)
    assert panel.view is not None and panel.view.ok is True
    assert panel.gui_readout.content.startswith(gs.TASK_OK)
    assert gs.task_loaded("route.csv", "path", 3) in panel.gui_note.content
    margins = [panel.view.summary["margin"]]
    for half in (130.0, 110.0, 90.0):
        session.set_artificial(3, (-half, half))
        _settle(session)
        view = panel.view
        assert view.request.workspace is session.frame.workspace  # checked on the new frame
        margins.append(view.summary["margin"])
        assert f"margin {view.summary['margin']:+.4f}" in panel.gui_readout.content
    assert len(set(margins)) == len(margins)  # every frame gave its own check
    assert panel.checker.stats.computations >= 4


def test_a_breaking_path_is_marked(session: Session) -> None:
    panel = session.task
    panel.load("route.csv", b"# ftws task: path\n0,2.1\n2.6,1.5\n3.5,1.2\n")
    _settle(session)
    view = panel.view
    assert view is not None and view.report is None  # checked in the checker process
    assert any(v["breaks"] for v in view.summary["after_failure"])
    assert len(view.drawing.breaks) > 0
    np.testing.assert_array_equal(panel.nodes["/task/breaks"].points, view.drawing.breaks)
    halo = panel.nodes["/task/halo"].points  # white, under every line of the task
    assert len(halo) == sum(len(a) for a in (view.drawing.lines_in, view.drawing.lines_out)) + len(
        view.drawing.breaks
    )
    assert tuple(panel.nodes["/task/breaks"].colors) == gs.TASK_BREAK_RGB
    assert "locks in (" in panel.gui_readout.content


def test_kind_undo_and_clear(session: Session) -> None:
    panel = session.task
    for p in ((0.0, 2.1), (0.5, 2.0), (0.5, 2.3)):
        panel.add_point(p)
    panel.set_kind("area")
    _settle(session)
    assert panel.gui_kind.value == "area" and panel.view.summary["coverage"] is not None
    assert {"/task/fill_in", "/task/lines_in"} <= set(panel.nodes)
    panel.clear()
    _settle(session)
    assert panel.nodes == {} and panel.gui_clear.disabled
    assert panel.gui_readout.content == gs.task_prompt("area")
    panel.undo()  # the clear
    _settle(session)
    assert len(panel.draft) == 3 and "/task/fill_in" in panel.nodes
    panel.undo()  # the kind switch
    _settle(session)
    assert panel.gui_kind.value == "points" and "/task/fill_in" not in panel.nodes
    for _ in range(3):
        panel.undo()
    _settle(session)
    assert len(panel.draft) == 0 and panel.gui_undo.disabled and panel.nodes == {}


def test_an_incomplete_or_invalid_task_is_drawn_with_its_message(session: Session) -> None:
    panel = session.task
    panel.set_kind("area")
    panel.add_point((0.0, 2.0))
    _settle(session)
    assert panel.gui_readout.content == gs.task_missing("area", 2)
    assert set(panel.nodes) == {"/task/point_halo", "/task/draft_points"}
    for p in ((1.0, 2.5), (1.0, 2.0), (0.0, 2.5)):  # a bow tie
        panel.add_point(p)
    _settle(session)
    assert panel.gui_readout.content.startswith("⚠ **Not a valid task:**")
    assert "simple polygon" in panel.gui_readout.content
    assert tuple(panel.nodes["/task/draft_lines"].colors) == gs.TASK_DRAFT_RGB
    assert panel.save("geojson", _Client()) is None
    assert "⚠ **Save:**" in panel.gui_note.content and "simple polygon" in panel.gui_note.content


@pytest.mark.parametrize(
    "name, content, message",
    [
        ("task.txt", b"0,2\n", "unknown file type '.txt'"),
        ("task.csv", b"", "no points found"),
        ("task.csv", b"0,2\nnan,1\n", "coordinates must be finite"),
        ("task.csv", b"# ftws task: area\n0,0\n1,1\n1,0\n0,1\n", "simple polygon"),
        ("task.geojson", b'{"type": "Polygon"', "not valid JSON"),
        ("task.csv", b"0,2\n" * (MAX_TASK_POINTS + 1), "at most 100000 points"),
    ],
    ids=["type", "empty", "nan", "self-crossing", "malformed", "too-many"],
)
def test_bad_files_give_a_message_and_keep_the_task(
    session: Session, name: str, content: bytes, message: str
) -> None:
    panel = session.task
    panel.add_point(IN_WF)
    before = panel.draft
    _upload(panel, name, content)
    assert panel.draft is before
    assert panel.gui_note.visible and panel.gui_note.content.startswith(
        f"⚠ **Could not load {name}:**"
    )
    assert message in panel.gui_note.content
    panel.add_point(OUT_WF)  # the next edit clears the note
    assert not panel.gui_note.visible


def test_save_sends_files_that_load_back(session: Session) -> None:
    panel = session.task
    for p in (IN_WF, (0.4, 2.06)):
        panel.add_point(p)
    panel.set_kind("path")
    client = _Client()
    for fmt in ("geojson", "csv"):
        assert panel.save(fmt, client) is not None
    (geo_name, geo), (csv_name, csv) = client.files
    assert (geo_name, csv_name) == ("ftws-task.geojson", "ftws-task.csv")
    assert json.loads(geo)["features"][0]["geometry"]["type"] == "LineString"
    panel.clear()
    _upload(panel, csv_name, csv)
    assert panel.draft.kind == "path"
    np.testing.assert_array_equal(panel.draft.xy, [IN_WF, (0.4, 2.06)])
    assert panel.save("csv", None) == csv


# -- design for the task -----------------------------------------------------------------

# In W0 but outside Fig. 1's WF; one generation of the search puts both in WF.
DESIGNABLE = b"# ftws task: points\n2.6,0.4\n2.6,-0.4\n"


def test_design_for_task_moves_the_sliders_and_the_readout_turns_ok(session: Session) -> None:
    panel = session.task
    assert panel.load("two.csv", DESIGNABLE)
    _settle(session)
    assert panel.view.ok is False and panel.gui_readout.content.startswith(gs.TASK_NOT_OK)
    panel.gui_design_maxiter.value = 1
    before = session.design
    job = panel.start_design()
    assert job is not None and panel.start_design() is None  # one search at a time
    assert panel.gui_design_cancel.visible and panel.gui_design.disabled
    assert job.join(180.0)
    result = panel.last_result
    assert result is not None and result.success and result.task_report.ok
    wait_until(lambda: session.design.artificial == result.artificial)
    assert session.design.links == before.links and session.design.failures == before.failures
    _settle(session)
    assert panel.view.ok is True and panel.gui_readout.content.startswith(gs.TASK_OK)
    assert panel.view.summary["margin"] == pytest.approx(result.task_report.margin, abs=1e-12)
    assert "Designed for the task (" in panel.gui_design_job.content
    assert not panel.gui_design_cancel.visible and not panel.gui_design.disabled
    assert "Designed for the task:" in session.gui_status.content
    assert session.gui_artificial[0].value == pytest.approx(result.artificial[0])


def test_design_for_task_cancel_keeps_the_sliders(session: Session) -> None:
    panel = session.task
    assert panel.load("two.csv", DESIGNABLE)
    before = session.design
    job = panel.start_design()
    assert job is not None
    wait_for_progress(job)
    panel.cancel_design()
    assert job.join(60.0)
    assert panel.last_result is not None and panel.last_result.stopped
    assert session.design == before
    assert "Cancelled after" in panel.gui_design_job.content
    assert "Sliders unchanged" in panel.gui_design_job.content


def test_design_for_task_says_why_it_cannot_start(session: Session) -> None:
    panel = session.task
    assert panel.start_design() is None  # no task yet
    assert panel.gui_design_job.content.startswith("⚠ **Design for task:**")
    assert "needs at least 1 point" in panel.gui_design_job.content
    assert panel.load("far.csv", b"4.5,0\n")  # beyond the reach 4
    job = panel.start_design()
    assert job is not None and job.join(120.0)  # refused by design_for_task, in its process
    assert "beyond the arm's reach 4" in panel.gui_design_job.content
    assert panel.last_result is None and not panel.gui_design_cancel.visible
