"""Tasks (issue 11, items 1, 2, 7, 8): building them, files, checking them against WF."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from scipy.integrate import quad

import ftws
from ftws import Task
from ftws.reference import reference_contains
from ftws.tasks import MAX_EXPLAINED, MAX_TASK_POINTS, check_task

from ._helpers import PAPER, sampling_tolerance

# The L = [1, 1, 1] optimum (no physical limits, F = {1, 2, 3}).
OPTIMUM = dict(
    links=(1.0, 1.0, 1.0), artificial=[(-18.20, 18.20), (-111.35, 111.35)] + [(-111.35, 111.35)]
)

# A WF in closed form: joints 1 and 2 turn freely, A3 = [-10, 10] deg, only joint 3
# may fail. W0 is the annulus 2 cos(5) - 1 <= |x| <= 3 (|t| = |1 + e(q3)| = 2 cos(q3 / 2))
# and W3 the annulus |1 - |t|| <= |x| <= 1 + |t| for every q3 in A3: 1 <= |x| <= 1 + 2 cos 5.
ANNULUS = dict(
    links=(1.0, 1.0, 1.0), artificial=[(-180, 180), (-180, 180), (-10, 10)], failures=(3,)
)
R_IN, R_OUT = 1.0, 1.0 + 2.0 * math.cos(math.radians(5.0))


@pytest.fixture(scope="module")
def paper() -> ftws.Workspace:
    return ftws.compute(**PAPER)


@pytest.fixture(scope="module")
def annulus() -> ftws.Workspace:
    return ftws.compute(**ANNULUS)


# -- points --------------------------------------------------------------------------


def test_paper_points_pass_and_fail_with_the_right_reason(paper: ftws.Workspace) -> None:
    inside, outside = (0.0, 2.1), (3.7, 1.3)
    # The independent brute force agrees on where the two points are.
    ref = reference_contains(paper.robot, [inside, outside], samples=2049)
    assert ref["WF"].tolist() == [True, False] and ref["W0"].tolist() == [True, True]
    report = paper.check_task(Task(points=[inside, outside]))
    assert not report.ok and not report.inside
    assert report.outside_indices["WF"] == (1,) and report.outside_indices["W0"] == ()
    (why,) = report.reasons
    assert why.index == 1 and why.point == outside
    missed = [n for n in ("W1", "W2", "W3") if not ref[n][1]]
    assert missed  # a W0 point outside WF misses some W_i
    assert why.verdicts["WF"].reason == "not in " + ", ".join(missed)
    for name in missed:
        assert why.verdicts[name].uncovered_locks  # the lock angles after which it is lost
        assert name in why.reason
    # Negative margin: the outside point's distance to WF (polygon, chord error).
    dist = shapely.distance(shapely.Point(outside), paper.geometry("WF"))
    assert report.margin == pytest.approx(-dist, abs=report.margin_error)
    assert report.summary()["outside"]["WF"]["indices"] == [1]
    json.dumps(report.summary())  # plain data


def test_points_sampled_in_the_optimum_wf_pass() -> None:
    ws = ftws.compute(**OPTIMUM)
    # the optimum's area as quoted in issue 11, to 5 decimals (truncated): 1e-5
    assert ws.area("WF") == pytest.approx(3.56212, abs=1e-5)
    # Points of the WF polygon shrunk by three chord errors lie in the exact WF.
    inner = ws.geometry("WF").buffer(-3 * ws.max_error)
    rng = np.random.default_rng(11)
    pts = rng.uniform(-3, 3, (4000, 2))
    pts = pts[shapely.contains_xy(inner, pts[:, 0], pts[:, 1])][:300]
    assert len(pts) == 300
    report = ws.check_task(Task(points=pts))
    assert report.ok and report.inside and report.reasons == ()
    edge = shapely.distance(shapely.points(pts), ws.geometry("WF").boundary)
    assert report.margin == pytest.approx(edge.min(), abs=1e-12)
    assert report.margin >= 2 * ws.max_error  # 3 chord errors in, less one for the polygon
    # The brute force agrees wherever its sampling cannot misjudge a point.
    far = edge > sampling_tolerance(ws.robot, 513)
    assert far.sum() > 100
    assert reference_contains(ws.robot, pts[far], samples=513)["WF"].all()


def test_point_margins_in_the_closed_form_annulus(annulus: ftws.Workspace) -> None:
    chord = annulus.max_error
    report = annulus.check_task(Task(points=[(2.0, 0.0), (0.0, -2.5)]))
    assert report.ok and report.margin == pytest.approx(R_OUT - 2.5, abs=chord)
    report = annulus.check_task(Task(points=[(2.0, 0.0), (0.5, 0.0)]))
    assert not report.ok and report.margin == pytest.approx(-(R_IN - 0.5), abs=chord)
    assert [r.index for r in report.reasons] == [1]


def test_reasons_are_capped(annulus: ftws.Workspace, monkeypatch: pytest.MonkeyPatch) -> None:
    # explain() costs milliseconds a point, so only the first MAX_EXPLAINED get one
    # (lowered here to keep the test fast; the default is 1000).
    assert MAX_EXPLAINED == 1000
    monkeypatch.setattr(ftws.tasks, "MAX_EXPLAINED", 3)
    report = annulus.check_task(Task(points=np.zeros((8, 2))))  # the base: outside WF
    assert [r.index for r in report.reasons] == [0, 1, 2] and report.unexplained == 5
    assert "... and 5 more points outside WF" in report.describe()


def test_max_explained_caps_the_reasons_per_call(annulus: ftws.Workspace) -> None:
    task = Task(points=np.zeros((8, 2)))  # the base: outside WF
    report = check_task(annulus, task, max_explained=2)
    assert [r.index for r in report.reasons] == [0, 1] and report.unexplained == 6
    assert check_task(annulus, task, max_explained=0).reasons == ()
    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="max_explained must be a non-negative integer"):
            check_task(annulus, task, max_explained=bad)  # type: ignore[arg-type]


# -- paths ---------------------------------------------------------------------------


def test_path_crossing_the_annulus(annulus: ftws.Workspace) -> None:
    chord = annulus.max_error
    report = annulus.check_task(Task(path=[(0.5, 0.0), (3.5, 0.0)]))
    assert not report.inside and not report.ok
    # outside WF: [0.5, 1) and (R_OUT, 3.5]; each end within the chord error
    assert report.outside_parts["WF"].length == pytest.approx(
        (R_IN - 0.5) + (3.5 - R_OUT), abs=2 * chord
    )
    assert report.outside_indices["WF"] == (0, 1)
    assert report.margin == pytest.approx(-(3.5 - R_OUT), abs=report.margin_error)
    # reasons: the two vertices (each also the deepest point of its stretch outside)
    assert [r.index for r in report.reasons] == [0, 1]
    (joint3,) = report.after_failure
    assert joint3.joint == 3 and not joint3.ok


def test_path_through_the_hole_between_inside_vertices(annulus: ftws.Workspace) -> None:
    # Both vertices are in WF; the chord between them crosses WF's hole, the unit disc.
    report = annulus.check_task(Task(path=[(-1.5, 0.2), (1.5, 0.2)]))
    assert not report.inside and report.outside_indices["WF"] == ()
    half = math.sqrt(1 - 0.2**2)
    assert report.outside_parts["WF"].length == pytest.approx(2 * half, abs=2 * annulus.max_error)
    (why,) = report.reasons  # the deepest point of the stretch, near (0, 0.2)
    assert why.index is None and why.point[1] == 0.2
    # its depth (not its place: the depth is flat there) is within the margin's error
    assert 1 - math.hypot(*why.point) == pytest.approx(0.8, abs=report.margin_error)
    assert why.verdicts["WF"].reason == "not in W0, W3"  # W0's hole has radius 2 cos 5 - 1
    assert report.margin == pytest.approx(-(1 - 0.2), abs=report.margin_error)


def test_path_inside_the_annulus(annulus: ftws.Workspace) -> None:
    psi = np.radians(np.linspace(-60, 80, 15))
    path = 2.2 * np.stack([np.cos(psi), np.sin(psi)], axis=1)
    report = annulus.check_task(Task(path=path))
    assert report.ok and report.inside and report.reasons == ()
    assert report.margin == pytest.approx(R_OUT - 2.2, abs=annulus.max_error)
    assert all(v.ok for v in report.after_failure)  # no physical limits: the pointwise answer
    assert all(report.outside_parts[n].is_empty for n in ("W0", "W3", "WF"))
    assert not report.outside_parts["W1"].is_empty  # W1 (joint 1 not in F) is |x| <= 1


def test_path_within_the_chord_error_is_decided_by_the_exact_test(
    annulus: ftws.Workspace,
) -> None:
    # A fine polyline just inside the outer circle: it leaves the polygon (whose chords
    # cut inside the arc by up to the chord error) but not the exact WF.
    psi = np.radians(np.linspace(0, 40, 2001))
    path = (R_OUT - 1e-7) * np.stack([np.cos(psi), np.sin(psi)], axis=1)
    assert not shapely.LineString(path).within(annulus.geometry("WF"))
    report = annulus.check_task(Task(path=path))
    assert report.inside and report.ok
    assert 0.0 <= report.margin <= report.chord_error


# -- areas ---------------------------------------------------------------------------


def test_area_inside_and_partly_outside(annulus: ftws.Workspace) -> None:
    chord = annulus.max_error
    inside = annulus.check_task(Task(area=shapely.box(1.5, -0.5, 2.5, 0.5)))
    assert inside.ok and inside.coverage == pytest.approx(1.0, abs=1e-12)
    assert inside.margin == pytest.approx(R_OUT - math.hypot(2.5, 0.5), abs=chord)
    part = annulus.check_task(Task(area=shapely.box(2.5, -0.5, 3.5, 0.5)))
    assert not part.ok
    # share inside: the disc of radius R_OUT over the unit square, integrated by quad
    share, _ = quad(lambda y: float(np.clip(math.sqrt(R_OUT**2 - y * y) - 2.5, 0, 1)), -0.5, 0.5)
    # the polygon differs from the arc by the chord error along ~1 unit of boundary
    assert part.coverage == pytest.approx(share, abs=2 * chord)
    assert part.outside_parts["WF"].area == pytest.approx(1 - share, abs=2 * chord)
    # the farthest point, the corner (3.5, 0.5), sticks out by |corner| - R_OUT
    assert part.margin == pytest.approx(-(math.hypot(3.5, 0.5) - R_OUT), abs=part.margin_error)


def test_area_with_a_hole(annulus: ftws.Workspace) -> None:
    # The square [-2, 2]^2 lies in the disc of radius R_OUT; its hole [-0.5, 0.5]^2 lies
    # in WF's hole, the unit disc. So the task's part in WF has area 16 - pi.
    square = shapely.Polygon(
        [(-2, -2), (2, -2), (2, 2), (-2, 2)], [[(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]]
    )
    report = annulus.check_task(Task(area=square))
    # (the polygon of the unit circle is within the chord error along 2 pi of length)
    assert report.coverage == pytest.approx(
        (16 - math.pi) / 15, abs=2 * math.pi * annulus.max_error
    )
    assert not report.inside and report.outside_indices["WF"] == (4, 5, 6, 7)


# -- infeasible tasks -----------------------------------------------------------------


def test_empty_wf_fails_every_task() -> None:
    ws = ftws.compute((3, 1, 1), [(-180, 180), (-10, 10), (-10, 10)])  # W1 is empty
    assert ws.area("WF") == 0.0
    for task in (
        Task(points=[(1.0, 0.0)]),
        Task(path=[(1.0, 0.0), (2.0, 0.0)]),
        Task(area=shapely.box(1, 0, 2, 1)),
    ):
        report = ws.check_task(task)
        assert not report.ok and report.margin == -math.inf
        assert report.summary()["margin"] is None
        assert "WF is empty" in report.describe()
        if task.kind == "area":
            assert report.coverage == 0.0


def test_task_out_of_reach_is_refused_by_every_region(paper: ftws.Workspace) -> None:
    report = paper.check_task(Task(points=[(10.0, 0.0)]))
    assert not report.ok
    assert all(report.outside_indices[n] == (0,) for n in ftws.REGION_NAMES)
    assert report.margin < -5.0
    assert "not in W0" in report.reasons[0].reason


def test_method_and_function_agree(paper: ftws.Workspace) -> None:
    task = Task(path=[(0.0, 2.1), (0.5, 2.0)])
    a, b = paper.check_task(task), check_task(paper, task)
    assert a.summary() == b.summary()


# -- the Task record and its files -----------------------------------------------------


def test_task_is_read_only() -> None:
    task = Task(points=[(1.0, 2.0)])
    assert not task.xy.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        task.xy[0, 0] = 3.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        task.kind = "path"  # type: ignore[misc]


def test_tasks_from_shapely() -> None:
    assert Task(points=shapely.Point(1, 2)).xy.tolist() == [[1.0, 2.0]]
    assert Task(points=(1.0, 2.0)).xy.tolist() == [[1.0, 2.0]]
    assert Task(path=shapely.LineString([(0, 0), (1, 0)])).kind == "path"
    poly = shapely.Polygon([(0, 0), (1, 0), (1, 1), (0, 0)])
    task = Task(area=poly)
    assert task.xy.shape == (3, 2) and task.geometry.equals(poly)


TASKS = {
    "points": Task(points=[(0.1, 0.2), (1.0 / 3.0, -2.5), (1e-17, 2.0)]),
    "path": Task(path=[(0.0, 2.0), (math.pi / 3, 2.0), (1.0, 1.5)]),
    "area": Task(area=[(1.0, 0.0), (2.0, 0.0), (2.0, 1.0 / 7.0)]),
    "holes": Task(
        area=shapely.Polygon(shapely.box(0, 0, 3, 3).exterior, [shapely.box(1, 1, 2, 2).exterior])
    ),
}


@pytest.mark.parametrize("name", list(TASKS))
@pytest.mark.parametrize("suffix", [".csv", ".geojson", ".json"])
def test_task_file_round_trip(tmp_path: Path, name: str, suffix: str) -> None:
    task = TASKS[name]
    if suffix == ".csv" and task.holes:
        with pytest.raises(ValueError, match="CSV file holds one ring"):
            task.to_file(tmp_path / f"t{suffix}")
        return
    task.to_file(tmp_path / f"t{suffix}")
    back = Task.from_file(tmp_path / f"t{suffix}")
    assert back.kind == task.kind
    assert np.array_equal(back.xy, task.xy)  # floats are written exactly
    assert len(back.holes) == len(task.holes)
    for a, b in zip(back.holes, task.holes):
        assert shapely.LinearRing(a).equals(shapely.LinearRing(b))


def test_csv_files_as_people_write_them(tmp_path: Path) -> None:
    f = tmp_path / "rows.csv"
    f.write_text("x,y\n0, 2\n\n# a comment\n1;2\n1.5\t1.5\n2 1\n")
    assert Task.from_file(f).xy.tolist() == [[0, 2], [1, 2], [1.5, 1.5], [2, 1]]
    assert Task.from_file(f, kind="path").kind == "path"
    assert Task.from_file(f, kind="area").kind == "area"
    f.write_text("0,2\n1,2\n")  # no header
    assert Task.from_file(f).kind == "points" and len(Task.from_file(f).xy) == 2


def test_geojson_files_as_people_write_them(tmp_path: Path) -> None:
    f = tmp_path / "pts.geojson"
    points = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "Point", "coordinates": [0, 2]},
            },
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "MultiPoint", "coordinates": [[1, 2], [1.5, 1.5]]},
            },
        ],
    }
    f.write_text(json.dumps(points))
    assert Task.from_file(f).xy.tolist() == [[0, 2], [1, 2], [1.5, 1.5]]
    line = {"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0, 2], [1, 2]]}}
    assert Task.from_geojson(line).kind == "path"
    ring = [[0, 0], [3, 0], [3, 3], [0, 3], [0, 0]]
    hole = [[1, 1], [2, 1], [2, 2], [1, 2], [1, 1]]
    area = Task.from_geojson({"type": "Polygon", "coordinates": [ring, hole]})
    assert area.kind == "area" and len(area.xy) == 4 and len(area.holes) == 1
    assert area.geometry.area == pytest.approx(8.0)


# -- bad input (item 7): ValueError naming the field ----------------------------------

NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({}, r"exactly one of points=, path=, area=; got none"),
        ({"points": [(0, 0)], "path": [(0, 0), (1, 1)]}, "got points, path"),
        ({"points": np.empty((0, 2))}, "Task.points is empty"),
        ({"path": []}, "Task.path is empty"),
        (
            {"points": [(0.0, NAN)]},
            r"Task.points: coordinates must be finite numbers, got \[0.0, nan\]",
        ),
        ({"path": [(0.0, 0.0), (INF, 1.0)]}, "Task.path: coordinates must be finite.*row 1"),
        ({"area": [(0, 0), (1, 1), (1, 0), (0, 1)]}, "Task.area must be a simple polygon"),
        ({"area": [(0, 0), (1, 0), (2, 0)]}, "Task.area has zero area"),
        ({"area": [(0, 0), (1, 0)]}, "Task.area needs at least 3 vertices"),
        ({"path": [(1, 1), (1, 1)]}, "Task.path needs at least two distinct vertices, got 1"),
        ({"points": np.zeros((3, 3))}, r"Task.points must have shape \(N, 2\), got shape \(3, 3\)"),
        ({"points": [("a", "b")]}, "Task.points must be an"),
        (
            {"points": np.zeros((MAX_TASK_POINTS + 1, 2))},
            "at most 100000 points .MAX_TASK_POINTS., got 100001",
        ),
        ({"path": shapely.Point(0, 0)}, "Task.path: expected a LineString, got a Point"),
        ({"area": shapely.LineString([(0, 0), (1, 1)])}, "Task.area: expected a Polygon"),
        (
            {"points": shapely.LineString([(0, 0), (1, 1)])},
            "Task.points: expected a Point or MultiPoint",
        ),
        ({"area": shapely.Polygon()}, "Task.area is empty"),
    ],
)
def test_bad_tasks_are_refused(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        Task(**kwargs)


CSV_CASES = [
    ("x,y\n0,0\n1,abc\n", "rows.csv line 3: expected two numbers x,y"),
    ("0,0,0\n", "rows.csv line 1: expected two numbers x,y, got 3"),
    ("0,0\nnan,1\n", "rows.csv line 2: coordinates must be finite"),
    ("x,y\n\n# nothing\n", "rows.csv: no points found"),
    ("# ftws task: blob\n0,0\n", "the recorded task kind must be one of points, path, area"),
    ("0,0\n0,0\n", None),  # two equal points are a fine points task ...
]


@pytest.mark.parametrize(("text", "match"), CSV_CASES)
def test_bad_csv_files_are_refused(tmp_path: Path, text: str, match: str | None) -> None:
    f = tmp_path / "rows.csv"
    f.write_text(text)
    if match is None:
        assert len(Task.from_file(f).xy) == 2
        with pytest.raises(ValueError, match="rows.csv: Task.path needs at least two distinct"):
            Task.from_file(f, kind="path")  # ... but not a path
        return
    with pytest.raises(ValueError, match=match):
        Task.from_file(f)


def test_too_many_rows_in_a_file_are_refused(tmp_path: Path) -> None:
    f = tmp_path / "big.csv"
    f.write_text("0,0\n" * (MAX_TASK_POINTS + 1))
    with pytest.raises(ValueError, match="big.csv: a task has at most 100000 points"):
        Task.from_file(f)
    g = tmp_path / "big.geojson"
    g.write_text(
        json.dumps({"type": "MultiPoint", "coordinates": [[0, 0]] * (MAX_TASK_POINTS + 1)})
    )
    with pytest.raises(ValueError, match="big.geojson: a task has at most 100000 points"):
        Task.from_file(g)


def _point(x: float) -> dict:
    return {"type": "Feature", "geometry": {"type": "Point", "coordinates": [x, 0]}}


def _line() -> dict:
    return {"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}


GEOJSON_CASES = [
    ("{not json", "t.geojson: not valid JSON"),
    ("[1, 2]", "t.geojson: top level: expected a GeoJSON object with a 'type'"),
    ('{"type": "GeometryCollection", "geometries": []}', "unsupported type 'GeometryCollection'"),
    ('{"type": "FeatureCollection", "features": {}}', "'features' must be a list"),
    ('{"type": "FeatureCollection", "features": []}', "no geometry found"),
    ('{"type": "Feature", "geometry": null}', "geometry: a Feature needs a geometry, got null"),
    ('{"type": "Point"}', "a Point needs 'coordinates'"),
    ('{"type": "Point", "coordinates": [1, 2, 3]}', r"a position is \[x, y\] \(two numbers\)"),
    ('{"type": "LineString", "coordinates": 5}', "expected a list of coordinates"),
    ('{"type": "Polygon", "coordinates": []}', "a Polygon needs an outer ring"),
    (
        json.dumps({"type": "FeatureCollection", "features": [_point(0), _line()]}),
        "a task is of one kind, found path and points",
    ),
    (
        json.dumps({"type": "FeatureCollection", "features": [_line(), _line()]}),
        "a path task is one LineString, found 2",
    ),
]


@pytest.mark.parametrize(("text", "match"), GEOJSON_CASES)
def test_bad_geojson_files_are_refused(tmp_path: Path, text: str, match: str) -> None:
    f = tmp_path / "t.geojson"
    f.write_text(text)
    with pytest.raises(ValueError, match=match):
        Task.from_file(f)


def test_bad_files_and_kinds_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="unknown file type '.txt'; valid types are .csv"):
        Task.from_file(tmp_path / "t.txt")
    with pytest.raises(ValueError, match="does not exist"):
        Task.from_file(tmp_path / "missing.csv")
    (tmp_path / "bad.csv").write_bytes(b"\xff\xfe\x00x")
    with pytest.raises(ValueError, match="cannot be read"):
        Task.from_file(tmp_path / "bad.csv")
    with pytest.raises(ValueError, match="kind must be one of points, path, area, got 'line'"):
        Task.from_file(tmp_path / "t.csv", kind="line")
    line = json.dumps(_line())
    with pytest.raises(ValueError, match="kind='area' was asked, but the file holds a path task"):
        Task.from_geojson(line, kind="area")
    with pytest.raises(ValueError, match="unknown file type '.xlsx'"):
        TASKS["path"].to_file(tmp_path / "t.xlsx")


def test_check_task_takes_a_task(paper: ftws.Workspace) -> None:
    with pytest.raises(TypeError, match="check_task takes a Task"):
        check_task(paper, np.zeros((2, 2)))  # type: ignore[arg-type]
