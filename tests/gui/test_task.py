"""The Task folder's pure logic (ftws.gui.task): drafts, undo, files, the check and its drawing."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely

import ftws
from ftws import gui as gs
from ftws.gui.task import (
    READOUT_REASONS,
    TaskCheckRequest,
    TaskDraft,
    TaskDrawing,
    TaskHistory,
    check_draft,
    draft_view,
    task_file,
    task_from_upload,
)
from ftws.robot import Robot
from ftws.taskfiles import MAX_TASK_POINTS
from ftws.taskpaths import branch_stretches

from ._helpers import FIG1

# WF in closed form (as in tests/test_tasks.py): L = [1, 1, 1], joints 1 and 2 free,
# A3 = [-10, 10] deg, only joint 3 may fail: W3 is the annulus 1 <= |x| <= 1 + 2 cos 5,
# inside W0, so WF is that annulus.
ANNULUS = dict(
    links=(1.0, 1.0, 1.0), artificial=[(-180, 180), (-180, 180), (-10, 10)], failures=(3,)
)
R_IN, R_OUT = 1.0, 1.0 + 2.0 * math.cos(math.radians(5.0))


@pytest.fixture(scope="module")
def annulus() -> ftws.Workspace:
    return ftws.compute(**ANNULUS)


def _draft(kind: str, xy) -> TaskDraft:
    draft = TaskDraft(kind)
    for p in xy:
        draft = draft.with_point(p)
    return draft


def _length(segments: np.ndarray) -> float:
    return float(np.linalg.norm(segments[:, 1, :2] - segments[:, 0, :2], axis=1).sum())


def _mesh_area(mesh) -> float:
    verts, faces = mesh
    a, b, c = (verts[faces[:, k], :2].astype(float) for k in range(3))
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    return float(np.abs(cross).sum() / 2)


# -- drafts and undo -----------------------------------------------------------------------


def test_a_draft_grows_by_clicks_and_becomes_a_task() -> None:
    draft = TaskDraft("area")
    assert draft.missing == 3 and len(draft) == 0
    draft = draft.with_point((0.0, 2.0)).with_point((0.5, 2.0))
    assert draft.missing == 1
    assert draft.error == "An area needs at least 3 vertices: click 1 more."
    with pytest.raises(ValueError, match="click 1 more"):
        draft.task()
    draft = draft.with_point((0.5, 2.3))
    task = draft.task()
    assert task.kind == "area" and draft.error == ""
    np.testing.assert_array_equal(task.xy, [[0.0, 2.0], [0.5, 2.0], [0.5, 2.3]])
    assert draft.task() is task  # built once
    assert not draft.xy.flags.writeable


def test_switching_kind_keeps_the_vertices() -> None:
    xy = [(0.0, 2.0), (1.0, 2.0), (1.0, 1.5)]
    draft = _draft("points", xy)
    for kind in ("path", "area", "points"):
        draft = draft.with_kind(kind)
        assert draft.kind == kind and draft.task().kind == kind
        np.testing.assert_array_equal(draft.task().xy, xy)
    with pytest.raises(ValueError, match="kind must be one of points, path, area, got 'line'"):
        draft.with_kind("line")


def test_holes_stay_only_with_an_area() -> None:
    outer = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    hole = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
    task = ftws.Task(area=shapely.Polygon(outer, [hole]))
    draft = TaskDraft.from_task(task)
    assert len(draft) == 8 and len(draft.holes) == 1
    assert draft.task().geometry.area == pytest.approx(3.0)
    as_points = draft.with_kind("points")
    assert as_points.holes == () and len(as_points) == 4


def test_bad_drafts_say_what_is_wrong() -> None:
    crossing = _draft("area", [(0, 0), (1, 1), (1, 0), (0, 1)])  # a bow tie
    assert "must be a simple polygon" in crossing.error
    with pytest.raises(ValueError, match="simple polygon"):
        crossing.task()
    same = _draft("path", [(1.0, 1.0), (1.0, 1.0)])
    assert "two distinct vertices" in same.error
    assert TaskDraft("points").error == "A points task needs at least 1 point: click 1 more."
    for bad in ((math.nan, 1.0), (1.0, math.inf), (1.0, 2.0, 3.0)):
        with pytest.raises(ValueError, match="a task point must be two finite numbers"):
            TaskDraft().with_point(bad)  # type: ignore[arg-type]
    full = TaskDraft("points", np.zeros((MAX_TASK_POINTS, 2)))
    with pytest.raises(ValueError, match="at most 100000 points"):
        full.with_point((0.0, 0.0))


def test_history_undoes_every_kind_of_edit() -> None:
    history = TaskHistory()
    assert not history.can_undo and history.undo() is None
    history.edit(history.current.with_point((0.0, 2.0)))
    history.edit(history.current.with_point((1.0, 2.0)))
    history.edit(history.current.with_kind("path"))
    history.edit(history.current.cleared())
    assert len(history.current) == 0 and history.current.kind == "path"
    assert len(history.undo()) == 2  # the clear
    assert history.undo().kind == "points"  # the kind switch
    assert len(history.undo()) == 1
    assert len(history.undo()) == 0 and not history.can_undo
    capped = TaskHistory(max_undo=3)
    for k in range(10):
        capped.edit(capped.current.with_point((float(k), 0.0)))
    undone = [len(capped.undo()) for _ in range(3)]
    assert undone == [9, 8, 7] and capped.undo() is None


# -- files ------------------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["geojson", "csv"])
@pytest.mark.parametrize(
    "task",
    [
        ftws.Task(points=[(0.1, 2.0), (1.0 / 3.0, -1.5)]),
        ftws.Task(path=[(0.0, 2.0), (1.0, 2.0), (1.0, 1.5)]),
        ftws.Task(area=[(0.0, 2.0), (0.5, 2.0), (0.5, 2.3)]),
    ],
    ids=["points", "path", "area"],
)
def test_saved_files_load_back_unchanged(task: ftws.Task, fmt: str) -> None:
    name, data = task_file(task, fmt)
    assert name == f"ftws-task.{fmt}"
    back = task_from_upload(name, data, kind="points")  # the file's kind wins
    assert back.kind == task.kind
    np.testing.assert_array_equal(back.xy, task.xy)


def test_loading_reads_a_csv_as_the_chosen_kind_unless_it_says() -> None:
    rows = b"x,y\n0,2\n1,2\n1,1.5\n"
    assert task_from_upload("t.csv", rows).kind == "points"
    assert task_from_upload("t.csv", rows, kind="area").kind == "area"
    assert task_from_upload("t.csv", b"# ftws task: path\n" + rows, kind="area").kind == "path"
    geo = {"type": "LineString", "coordinates": [[0, 2], [1, 2]]}
    assert task_from_upload("t.GeoJSON", json.dumps(geo).encode(), kind="area").kind == "path"
    assert task_from_upload("t.csv", b"\xef\xbb\xbfx,y\n0,2\n").kind == "points"  # BOM


@pytest.mark.parametrize(
    "name, content, message",
    [
        ("t.txt", b"0,2\n", "unknown file type '.txt'"),
        ("t.csv", b"", "no points found"),
        ("t.csv", b"x,y\n0,2\n1,nan\n", "line 3: coordinates must be finite"),
        ("t.csv", b"0,2\nzero,2\n", "line 2: expected two numbers x,y"),
        ("t.csv", b"\xff\xfe0,2", "cannot be read"),
        ("t.csv", b"# ftws task: area\n0,0\n1,1\n1,0\n0,1\n", "must be a simple polygon"),
        ("t.geojson", b"{", "not valid JSON"),
        ("t.geojson", b'{"type": "MultiPolygon", "coordinates": []}', "unsupported type"),
        ("t.json", b'{"type": "FeatureCollection", "features": []}', "no geometry found"),
        ("t.csv", b"0,0\n" * (MAX_TASK_POINTS + 1), "at most 100000 points"),
    ],
    ids=[
        "type",
        "empty",
        "nan",
        "malformed",
        "not-utf8",
        "self-crossing",
        "bad-json",
        "multipolygon",
        "no-geometry",
        "too-many",
    ],
)
def test_bad_files_raise_the_cores_message(name: str, content: bytes, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        task_from_upload(name, content)


def test_saving_refuses_what_a_file_cannot_hold() -> None:
    with pytest.raises(ValueError, match="fmt must be one of geojson, csv, got 'shp'"):
        task_file(ftws.Task(points=[(0.0, 2.0)]), "shp")
    outer = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    holed = ftws.Task(area=shapely.Polygon(outer, [[(0, 0), (0.5, 0), (0.5, 0.5)]]))
    with pytest.raises(ValueError, match="save it as GeoJSON instead"):
        task_file(holed, "csv")
    back = task_from_upload(*task_file(holed, "geojson"))
    assert len(back.holes) == 1


# -- the check and its drawing -------------------------------------------------------------


def test_points_are_split_by_the_exact_test(annulus: ftws.Workspace) -> None:
    xy = [(2.0, 0.0), (0.5, 0.0), (0.0, -2.5), (3.5, 0.0)]  # in, hole, in, beyond the reach
    view = check_draft(TaskCheckRequest(annulus, _draft("points", xy)))
    assert view.ok is False and view.error == ""
    d = view.drawing
    np.testing.assert_array_equal(d.points_in[:, :2], [xy[0], xy[2]])
    np.testing.assert_array_equal(d.points_out[:, :2], [xy[1], xy[3]])
    assert not np.any(d.points_in[:, 2]) and len(d.draft_points) == 0
    assert view.readout.startswith(gs.TASK_NOT_OK) and "2 of 4 points outside WF" in view.readout
    ok = check_draft(TaskCheckRequest(annulus, _draft("points", [xy[0], xy[2]])))
    assert ok.ok and ok.readout.startswith(gs.TASK_OK)
    assert ok.report is not None
    assert ok.report.margin == pytest.approx(R_OUT - 2.5, abs=annulus.max_error)
    assert f"margin {ok.report.margin:+.4f}" in ok.readout


def test_a_path_is_drawn_inside_and_outside_wf(annulus: ftws.Workspace) -> None:
    chord = annulus.max_error
    view = check_draft(TaskCheckRequest(annulus, _draft("path", [(0.5, 0.0), (3.5, 0.0)])))
    d = view.drawing
    # Inside WF: [1, R_OUT] on the x axis; outside: [0.5, 1) and (R_OUT, 3.5]. The
    # stretches end where the path leaves the region's polygon, within the chord error.
    assert _length(d.lines_in) == pytest.approx(R_OUT - R_IN, abs=2 * chord)
    assert _length(d.lines_out) == pytest.approx((R_IN - 0.5) + (3.5 - R_OUT), abs=2 * chord)
    xs = np.concatenate([d.lines_in[:, :, 0].ravel()])
    assert xs.min() == pytest.approx(R_IN, abs=chord) and xs.max() == pytest.approx(
        R_OUT, abs=chord
    )
    assert len(d.points_out) == 2 and len(d.points_in) == 0
    # Without physical limits a path follows exactly where it lies in W3: the stretches
    # beyond the reach break, and the readout says after which joint.
    assert len(d.breaks) > 0 and "breaks after joint 3 locks" in view.readout


def test_a_breaking_path_marks_where_the_best_branch_cannot_go() -> None:
    # The constructed path of tests/test_taskpaths.py: inside WF, yet it breaks for
    # lock angles of joint 3 in (20, 40) deg (docs/tasks.md).
    robot = Robot.from_degrees(
        (1.0, 1.0, 1.0), [(-60, 60), (-150, 150), (20, 55)], [(-60, 60), None, None], failures=[3]
    )
    t2 = 2.0 + 2.0 * math.cos(math.radians(40.0))
    cb = math.cos(math.radians(25.0))
    rho = cb + math.sqrt(cb * cb + t2 - 1.0)
    psi = np.radians(np.linspace(35.0, -50.0, 18))
    path = rho * np.stack([np.cos(psi), np.sin(psi)], axis=1)
    ws = ftws.compute(
        (1.0, 1.0, 1.0),
        [(-60, 60), (-150, 150), (20, 55)],
        physical=[(-60, 60), None, None],
        failures=(3,),
    )
    view = check_draft(TaskCheckRequest(ws, TaskDraft("path", path)))
    report = view.report
    assert report is not None and report.inside and not report.ok
    d = view.drawing
    # Drawing arrays are float32: lengths agree to a few 1e-7 relative.
    assert len(d.lines_out) == 0
    assert _length(d.lines_in) == pytest.approx(report.task.length, rel=1e-6)
    (brk,) = report.after_failure[0].breaks
    stretches = branch_stretches(robot, path, 3, brk.lock_angle)[brk.branch]
    assert stretches == brk.stretches[brk.branch] and stretches
    # The marked segments are those stretches of the path: their length, on the path.
    assert _length(d.breaks) == pytest.approx(sum(b - a for a, b in stretches), rel=1e-6)
    line = shapely.LineString(path)
    on_path = shapely.distance(shapely.points(d.breaks[:, :, :2].reshape(-1, 2)), line)
    assert np.max(on_path) < 1e-6  # float32 coordinates
    # The first marked stretch starts where the best branch stops.
    np.testing.assert_allclose(d.breaks[0, 0, :2], brk.point, atol=1e-6)
    assert "✗ joint 3 locks in (20.0°, 40.0°)" in view.readout


def test_an_area_is_filled_inside_and_outside_wf(annulus: ftws.Workspace) -> None:
    box = [(2.5, -0.1), (3.5, -0.1), (3.5, 0.1), (2.5, 0.1)]
    view = check_draft(TaskCheckRequest(annulus, _draft("area", box)))
    report = view.report
    assert report is not None and report.coverage is not None
    d = view.drawing
    inside, outside = _mesh_area(d.fill_in), _mesh_area(d.fill_out)
    # The two fills tile the box (0.2 x 1.0; float32 vertices: 1e-6 relative); the inside
    # one is the box within radius R_OUT: 0.2 (R_OUT - 2.5) up to the arc's bulge over
    # the box's height 0.2 (0.1^2 / (2 R_OUT) < 2e-3, times 0.2 in area) and the chord error.
    assert inside + outside == pytest.approx(0.2, rel=1e-6)
    assert inside == pytest.approx(0.2 * (R_OUT - 2.5), abs=1e-3)
    assert inside / 0.2 == pytest.approx(report.coverage, rel=1e-6)
    assert f"coverage {100 * report.coverage:.1f} %" in view.readout
    assert _length(d.lines_in) + _length(d.lines_out) == pytest.approx(2.4, rel=1e-6)


def test_drafts_that_cannot_be_checked_are_drawn_as_they_are(annulus: ftws.Workspace) -> None:
    view = check_draft(TaskCheckRequest(annulus, TaskDraft("path")))
    assert view.report is None and view.readout == gs.task_prompt("path")
    one = check_draft(TaskCheckRequest(annulus, _draft("path", [(2.0, 0.0)])))
    assert one.readout == gs.task_missing("path", 1) and len(one.drawing.draft_points) == 1
    bow = _draft("area", [(0, 0), (1, 1), (1, 0), (0, 1)])
    bad = check_draft(TaskCheckRequest(annulus, bow))
    assert bad.readout.startswith("⚠ **Not a valid task:**") and "simple polygon" in bad.readout
    assert len(bad.drawing.draft_lines) == 4  # the closed ring
    unchecked = draft_view(TaskCheckRequest(None, _draft("points", [(2.0, 0.0)])))
    assert unchecked.readout == gs.TASK_CHECKING and unchecked.ok is None
    assert check_draft(TaskCheckRequest(None, bow)).report is None


def test_the_readout_explains_only_a_few_points(annulus: ftws.Workspace) -> None:
    draft = TaskDraft("points", np.zeros((10, 2)))  # the base: outside WF
    view = check_draft(TaskCheckRequest(annulus, draft))
    assert view.report is not None and len(view.report.reasons) == READOUT_REASONS
    assert f"… and {10 - READOUT_REASONS} more outside WF" in view.readout


def test_a_fig1_task_inside_wf_reads_ok() -> None:
    ws = gs.compute_design(FIG1)
    view = check_draft(TaskCheckRequest(ws, _draft("path", [(0.0, 2.1), (0.3, 2.08)])))
    assert view.ok and view.readout.startswith(gs.TASK_OK)
    assert "✓ joint 1 locks: the path can still be followed" in view.readout
    assert isinstance(view.drawing, TaskDrawing) and len(view.drawing.breaks) == 0
