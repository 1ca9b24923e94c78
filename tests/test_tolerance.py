"""The failure-tolerance map (ftws.tolerance, issue 12) against closed forms and brute force.

What each test compares against:
* `tolerated` / `tolerated_sets` against the four `contains` masks, point by point;
* cell areas against closed forms on a robot whose regions are all annuli about the base;
* the cells against W0: exact areas sum to W0's, polygons disjoint, union = W0's polygon;
* the Moebius areas against each cell built directly as a region (its own Green's area);
* `expected_area` with all probability on joint i against shapely's area of
  W0's polygon intersected with W_i's, and against the cells;
* the weights against the formula of MATH.md worked by hand;
* the whole map against the brute-force reference (ftws.reference) on random robots.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings

import ftws
from ftws.reference import reference_contains
from ftws.regions import build_region, restrict_curve
from ftws.robot import Robot
from ftws.tolerance import AREA_ROUNDING, cell_name

from ._helpers import (
    PAPER,
    REF_GRID,
    REF_SAMPLES,
    boundary_lines,
    candidate_lines,
    random_robots,
    sampling_tolerance,
)
from ._tolerance_helpers import cell_length, perimeter

SETTINGS = dict(
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


@pytest.fixture(scope="module")
def paper() -> ftws.Workspace:
    return ftws.compute(**PAPER)


def _points(ws: ftws.Workspace, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.05 * ws.reach, 1.05 * ws.reach, size=(n, 2))


# -- tolerated ------------------------------------------------------------------
@pytest.mark.parametrize("failures", [(1, 2, 3), (1, 3), (2,), ()])
def test_tolerated_agrees_with_contains(failures: tuple[int, ...]) -> None:
    ws = ftws.compute(PAPER["links"], PAPER["artificial"], failures=failures)
    pts = _points(ws, 3000, seed=1)
    mask = ws.tolerated(pts)
    assert mask.shape == (len(pts), 3) and mask.dtype == bool
    in_w0 = ws.contains("W0", pts)
    for joint in (1, 2, 3):
        expected = in_w0 & ws.contains(f"W{joint}", pts) if joint in failures else False
        np.testing.assert_array_equal(mask[:, joint - 1], expected)
    sets = ws.tolerated_sets(pts)
    assert sets == [frozenset(j + 1 for j in np.flatnonzero(row)) for row in mask]
    # WF is where every failure of F is survived (for F empty: all of W0)
    full = np.array([s == frozenset(failures) for s in sets]) & in_w0
    np.testing.assert_array_equal(full, ws.contains("WF", pts))


def test_tolerated_one_point_and_bad_points(paper: ftws.Workspace) -> None:
    assert paper.tolerated([0.0, 2.1]).tolist() == [[True, True, True]]
    assert paper.tolerated(np.empty((0, 2))).shape == (0, 3)
    with pytest.raises(ValueError, match=r"xy must be finite, got \[nan, 0.0\] at row 1"):
        paper.tolerated([[0.0, 2.1], [math.nan, 0.0]])
    with pytest.raises(ValueError, match=r"xy must have shape \(N, 2\).*got \(2, 3\)"):
        paper.tolerated(np.zeros((2, 3)))
    with pytest.raises(TypeError, match="xy must be numbers"):
        paper.tolerated([["a", "b"]])


# -- probabilities --------------------------------------------------------------
def test_failure_weights_match_the_formula_by_hand() -> None:
    p = (0.1, 0.2, 0.3)
    # w_i = p_i prod_{j != i} (1 - p_j) / sum_k ...: 0.1*0.8*0.7 = 0.056,
    # 0.2*0.9*0.7 = 0.126, 0.3*0.9*0.8 = 0.216; total 0.398
    expected = (0.056 / 0.398, 0.126 / 0.398, 0.216 / 0.398)
    np.testing.assert_allclose(ftws.failure_weights((1, 2, 3), p), expected, rtol=1e-14)
    # over F = {1, 3}: 0.1*0.7 = 0.07, 0.3*0.9 = 0.27; joint 2's value is unused
    np.testing.assert_allclose(
        ftws.failure_weights((1, 3), p), (0.07 / 0.34, 0.0, 0.27 / 0.34), rtol=1e-14
    )
    assert ftws.failure_weights((1, 2, 3), (1.0, 0.5, 0.0)) == (1.0, 0.0, 0.0)
    assert ftws.failure_weights((2,), (0.0, 1e-9, 0.0)) == (0.0, 1.0, 0.0)


def test_failure_rates_give_one_minus_exp() -> None:
    rates, t = (1e-4, 3e-4, 2e-4), 1000.0
    p = ftws.probability_from_rates(rates, t)
    np.testing.assert_allclose(p, [1 - math.exp(-r * t) for r in rates], rtol=1e-14)
    np.testing.assert_allclose(
        ftws.failure_weights((1, 2, 3), failure_rates=rates, mission_time=t),
        ftws.failure_weights((1, 2, 3), p),
        rtol=1e-12,
    )
    # one huge rate: that joint has certainly failed, the others weigh nothing
    assert ftws.failure_weights((1, 2, 3), failure_rates=(1e6, 1.0, 1.0), mission_time=1.0) == (
        1.0,
        0.0,
        0.0,
    )


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"failure_probability": (0.1, -0.1, 0.2)}, ValueError, r"\[1\] \(joint 2\) must be >= 0"),
        ({"failure_probability": (0.1, math.nan, 0.2)}, ValueError, "joint 2.*finite"),
        ({"failure_probability": (0.1, math.inf, 0.2)}, ValueError, "joint 2.*finite"),
        ({"failure_probability": (0.1, 1.5, 0.2)}, ValueError, r"joint 2\) must be <= 1"),
        ({"failure_probability": (0.0, 0.0, 0.0)}, ValueError, "positive for at least one"),
        ({"failure_probability": (0.1, 0.2)}, ValueError, "3 entries .one per joint., got 2"),
        (
            {"failure_probability": 0.1},
            ValueError,
            "(must have|sequence of) 3 entries",
        ),
        (
            {"failure_probability": "0.1"},
            ValueError,
            "(must have|sequence of) 3 entries",
        ),
        ({"failure_probability": (0.1, "x", 0.2)}, TypeError, "joint 2.*must be a number"),
        ({"failure_probability": (1.0, 1.0, 0.2)}, ValueError, "joints 1 and 2 both fail"),
        ({}, ValueError, "give exactly one of failure_probability"),
        (
            {"failure_probability": (0.1, 0.1, 0.1), "failure_rates": (1, 1, 1)},
            ValueError,
            "give exactly one",
        ),
        ({"failure_rates": (1e-3, 1e-3, 1e-3)}, ValueError, "need a mission_time"),
        (
            {"failure_rates": (1e-3, -1e-3, 1e-3), "mission_time": 10},
            ValueError,
            r"failure_rates\[1\] \(joint 2\) must be >= 0",
        ),
        (
            {"failure_rates": (0.0, 0.0, 0.0), "mission_time": 10},
            ValueError,
            "failure_rates must be positive for at least one joint",
        ),
        (
            {"failure_rates": (1e-3, 1e-3, 1e-3), "mission_time": 0.0},
            ValueError,
            "mission_time must be a positive finite number, got 0.0",
        ),
        (
            {"failure_rates": (1e-3, 1e-3, 1e-3), "mission_time": math.nan},
            ValueError,
            "mission_time must be a positive finite number",
        ),
        (
            {"failure_probability": (0.1, 0.1, 0.1), "mission_time": 3.0},
            ValueError,
            "mission_time goes with failure_rates",
        ),
    ],
)
def test_bad_probabilities_name_the_field(kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        ftws.failure_weights((1, 2, 3), **kwargs)


def test_probability_checks_on_the_failure_set(paper: ftws.Workspace) -> None:
    with pytest.raises(ValueError, match=r"failure set \(2, 3\), got \(0.5, 0.0, 0.0\)"):
        ftws.failure_weights((2, 3), (0.5, 0.0, 0.0))
    with pytest.raises(ValueError, match="failures is empty"):
        ftws.failure_weights((), (0.5, 0.0, 0.0))
    with pytest.raises(ValueError, match="failures: unknown joint 4"):
        ftws.failure_weights((1, 4), (0.5, 0.0, 0.0))
    # the workspace methods check through the same function
    with pytest.raises(ValueError, match=r"failure_probability\[0\] \(joint 1\) must be >= 0"):
        paper.expected_area((-0.1, 0.1, 0.1))
    with pytest.raises(ValueError, match="positive for at least one joint"):
        paper.survival([[0.0, 2.1]], (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="positive for at least one joint"):
        paper.tolerance_map().expected_area((0.0, 0.0, 0.0))
    empty = ftws.compute(PAPER["links"], PAPER["artificial"], failures=())
    with pytest.raises(ValueError, match="failures is empty"):
        empty.expected_area((0.1, 0.1, 0.1))


def test_survival_sums_the_weights_of_the_survived_failures(paper: ftws.Workspace) -> None:
    pts = _points(paper, 2000, seed=2)
    p = (0.3, 0.05, 0.2)
    w = np.array(ftws.failure_weights((1, 2, 3), p))
    mask = paper.tolerated(pts)
    np.testing.assert_allclose(paper.survival(pts, p), mask @ w, rtol=0, atol=1e-15)
    # in WF a point survives surely, outside W0 never
    surv = paper.survival(pts, p)
    np.testing.assert_allclose(surv[paper.contains("WF", pts)], 1.0, atol=1e-15)
    assert np.all(surv[~paper.contains("W0", pts)] == 0.0)
    rates = paper.survival(pts, failure_rates=(1e-3, 2e-3, 3e-3), mission_time=50.0)
    p_rates = ftws.probability_from_rates((1e-3, 2e-3, 3e-3), 50.0)
    np.testing.assert_allclose(rates, paper.survival(pts, p_rates), atol=1e-14)


# -- the cells ------------------------------------------------------------------
def _annulus(a: float, b: float) -> float:
    return math.pi * (b * b - a * a) if b > a else 0.0


def test_cells_of_annuli_match_closed_forms() -> None:
    # L = [1, 2, 1], A1 full, A2 = +-100, A3 = +-60 deg, no physical limits: every
    # region is rotationally symmetric, W0 = {rmin <= |x| <= 4} with the nearest
    # point at the corner q2 = +-100, q3 = +-60; W2 = {2 <= |x| <= |s(100)| + 1},
    # s = l1 + l2 e(q2); W3 = {2 <= |x| <= 1 + |t(60)|}, t = l2 + l3 e(q3) (MATH.md);
    # W1 (joint 1 locked anywhere on the circle) is the circle |x| = 2: no area.
    t60 = math.sqrt(5 + 4 * math.cos(math.radians(60)))
    rmin = math.sqrt(
        1
        + t60**2
        + 2
        * t60
        * math.cos(
            math.radians(100)
            + math.atan2(math.sin(math.radians(60)), 2 + math.cos(math.radians(60)))
        )
    )
    w2_out = math.sqrt(5 + 4 * math.cos(math.radians(100))) + 1
    w3_out = 1 + t60
    expected = {
        frozenset({2, 3}): _annulus(rmin, w2_out),
        frozenset({3}): _annulus(w2_out, w3_out),
        frozenset(): _annulus(w3_out, 4.0),
    }
    for failures in [(2, 3), (1, 2, 3)]:
        ws = ftws.compute((1, 2, 1), [(-180, 180), (-100, 100), (-60, 60)], failures=failures)
        tm = ws.tolerance_map()
        assert set(tm.cells) == {
            frozenset(s)
            for r in range(len(failures) + 1)
            for s in itertools.combinations(failures, r)
        }
        for s, cell in tm.cells.items():
            want = expected.get(s, 0.0)
            # exact areas: only rounding separates them from the closed form
            assert cell.area == pytest.approx(want, rel=1e-12, abs=1e-12), cell.name
            assert cell.pieces == (1 if want > 0 else 0), cell.name
            assert cell.exact_area
        p = (0.2, 0.3, 0.5)
        w = ftws.failure_weights(failures, p)
        want_expected = w[1] * _annulus(rmin, w2_out) + w[2] * _annulus(rmin, w3_out)
        assert ws.expected_area(p) == pytest.approx(want_expected, rel=1e-12)


def _check_partition(ws: ftws.Workspace) -> None:
    """The cells partition W0: exact areas sum to W0's, polygons disjoint and covering it."""
    tm = ws.tolerance_map()
    scale2 = ws.reach**2
    failures = ws.robot.failures
    assert set(tm.cells) == {
        frozenset(s) for r in range(len(failures) + 1) for s in itertools.combinations(failures, r)
    }
    # Moebius inversion sums back to area(I_{}) = area(W0) up to rounding of the
    # signed sums and the cells set to 0 as rounding (each below AREA_ROUNDING * 8)
    total = sum(c.area for c in tm.cells.values())
    slack = (
        1e-13 * sum(abs(a) for a in tm.intersection_areas.values()) + 64 * AREA_ROUNDING * scale2
    )
    assert abs(total - ws.area("W0")) <= slack
    assert tm.total_area == ws.area("W0")
    if failures:  # (for F empty the one cell is W0 itself, not WF rebuilt from W0's pieces)
        assert tm.area(failures) == ws.area("WF")
    cells = [c for c in tm.cells.values() if not c.geometry.is_empty]
    for a, b in itertools.combinations(cells, 2):
        # faces of one arrangement share edges only: overlaps are rounding
        overlap = shapely.intersection(a.geometry, b.geometry).area
        assert overlap <= 1e-9 * scale2, (a.name, b.name, overlap)
    for c in tm.cells.values():
        # each polygon is within the chord error of its exact cell
        tol = cell_length(ws, c.survives) * ws.max_error + 1e-9 * scale2
        assert abs(c.geometry.area - c.area) <= tol, (c.name, c.geometry.area, c.area)
        assert c.pieces == (len(shapely.get_parts(c.geometry)) if not c.geometry.is_empty else 0)
        assert c.area >= 0.0
        assert c.geometry.is_valid, c.name
    union = shapely.union_all([c.geometry for c in cells]) if cells else shapely.Polygon()
    w0 = ws.geometry("W0")
    # both the union and W0's polygon lie within the chord error of W0's exact boundary
    tol = 2 * perimeter(w0) * ws.max_error + 1e-9 * scale2
    assert shapely.symmetric_difference(union, w0).area <= tol


@pytest.mark.parametrize(
    "artificial",
    [
        PAPER["artificial"],
        [(-11, 11), (-100, 100), (-100, 100)],  # Fig. 2(a)
        [(-11, 11), (-100, 100), (-90, 90)],  # Fig. 2(b): WF in two pieces
    ],
)
def test_cells_partition_w0_paper(artificial: list) -> None:
    ws = ftws.compute(PAPER["links"], artificial)
    _check_partition(ws)
    tm = ws.tolerance_map()
    assert tm.cell({1, 2, 3}).pieces == ws.components("WF")


def _cell_as_region(ws: ftws.Workspace, survives: frozenset[int]) -> ftws.Region:
    """The cell built directly as a region: its own boundary pieces, Green's area on them."""
    curves = []
    rest = [j for j in ws.robot.failures if j not in survives]
    for t in [survives] + [survives | {j} for j in rest]:
        region = ftws.intersection_region(ws, t)
        curves += [restrict_curve(bp.curve, bp.piece.ta, bp.piece.tb) for bp in region.boundary]

    def member(pts: np.ndarray) -> np.ndarray:
        sets = ws.tolerated_sets(pts)
        return ws.contains("W0", pts) & np.array([s == survives for s in sets], dtype=bool)

    return build_region(cell_name(survives), curves, member, ws.reach, ws.max_error)


@pytest.mark.parametrize(
    "artificial",
    [PAPER["artificial"], [(-11, 11), (-100, 100), (-90, 90)], [(-30, 40), (-120, 60), (-90, 150)]],
)
def test_inversion_matches_each_cell_built_as_a_region(artificial: list) -> None:
    # An independent exact route to every cell: its own true boundary pieces,
    # classified by the cell's membership, and Green's area on them.
    ws = ftws.compute(PAPER["links"], artificial)
    for s, cell in ws.tolerance_map().cells.items():
        region = _cell_as_region(ws, s)
        assert region.exact_area
        # two exact sums of the same Green integrals, in different order
        assert cell.area == pytest.approx(region.area, rel=1e-12, abs=1e-12 * ws.reach**2)
        assert cell.pieces == region.components, cell.name


def test_cell_polygons_hold_the_points_of_their_set(paper: ftws.Workspace) -> None:
    tm = paper.tolerance_map()
    pts = _points(paper, 4000, seed=3)
    sets = paper.tolerated_sets(pts)
    in_w0 = paper.contains("W0", pts)
    names = ["W0", "W1", "W2", "W3"]
    dist = shapely.distance(shapely.points(pts), boundary_lines(paper, names))
    # polygon edges are within max_error of the exact boundaries
    far = dist > 2 * paper.max_error
    for s, cell in tm.cells.items():
        inside = shapely.contains_xy(cell.geometry, pts[:, 0], pts[:, 1])
        truth = in_w0 & np.array([t == s for t in sets])
        assert np.array_equal(inside[far], truth[far]), cell.name


def test_paper_map_numbers(paper: ftws.Workspace) -> None:
    # Fig. 1: W3 (joint 3 locked in +-150) lies inside W1 and W2 within W0, so no
    # point survives joint 3's failure without surviving the others' too.
    tm = paper.tolerance_map()
    for s in ({3}, {1, 3}, {2, 3}):
        assert tm.area(s) == 0.0 and tm.cell(s).pieces == 0 and tm.cell(s).geometry.is_empty
    assert tm.area({1, 2, 3}) == paper.area("WF")
    # I_{1} = W0 & W1 = cells {1} + {1,2} + {1,3} + {1,2,3}
    assert tm.area({1}) + tm.area({1, 2}) + tm.area({1, 2, 3}) == pytest.approx(
        tm.intersection_areas[frozenset({1})], rel=1e-13
    )
    rows = tm.rows()
    assert [r["survives"] for r in rows] == [[1, 2, 3], [1, 2], [1, 3], [2, 3], [1], [2], [3], []]
    assert sum(r["fraction"] for r in rows) == pytest.approx(1.0, rel=1e-12)
    assert rows[0]["name"] == "S{1,2,3}" == cell_name([3, 2, 1])


def test_map_area_rejects_joints_outside_f() -> None:
    ws = ftws.compute(PAPER["links"], PAPER["artificial"], failures=(1, 3))
    tm = ws.tolerance_map()
    assert set(tm.cells) == {frozenset(), frozenset({1}), frozenset({3}), frozenset({1, 3})}
    with pytest.raises(ValueError, match=r"survives: joint 2 is not in the failure set \(1, 3\)"):
        tm.area({1, 2})
    with pytest.raises(ValueError, match="survives: unknown joint 0"):
        tm.area([0])
    with pytest.raises(ValueError, match="joints: unknown joint 5"):
        ftws.intersection_region(ws, [5])


def test_empty_failure_set_has_one_cell_w0() -> None:
    ws = ftws.compute(PAPER["links"], PAPER["artificial"], failures=())
    tm = ws.tolerance_map()
    assert list(tm.cells) == [frozenset()]
    assert tm.area(()) == ws.area("W0")
    assert tm.cell(()).pieces == ws.components("W0")
    assert not ws.tolerated(_points(ws, 100, seed=4)).any()


def test_map_is_computed_once_per_workspace(paper: ftws.Workspace) -> None:
    assert paper.tolerance_map() is paper.tolerance_map()
    # a new workspace of the same robot reuses the cached intersections
    again = ftws.compute(**PAPER)
    assert ftws.intersection_region(again, {1, 2}) is ftws.intersection_region(paper, {1, 2})


# -- expected area --------------------------------------------------------------
@pytest.mark.parametrize("joint", [1, 2, 3])
def test_expected_area_with_all_probability_on_one_joint(joint: int) -> None:
    for artificial in (PAPER["artificial"], [(-30, 40), (-120, 60), (-90, 150)]):
        ws = ftws.compute(PAPER["links"], artificial)
        # independently: shapely's intersection of the two regions' polygons; each
        # polygon is within max_error of its exact boundary along its perimeter
        w0, wi = ws.geometry("W0"), ws.geometry(f"W{joint}")
        poly = shapely.intersection(w0, wi).area
        tol = (perimeter(w0) + perimeter(wi)) * ws.max_error
        for p_joint in (1.0, 0.25):
            p = [0.0, 0.0, 0.0]
            p[joint - 1] = p_joint
            assert abs(ws.expected_area(p) - poly) <= tol
            # and exactly the exact area of W0 & W_i
            assert ws.expected_area(p) == ftws.intersection_region(ws, {joint}).area
            assert ws.tolerance_map().expected_area(p) == pytest.approx(
                ws.expected_area(p), rel=1e-12
            )


def test_expected_area_is_the_integral_of_survival(paper: ftws.Workspace) -> None:
    # Monte Carlo over the reach square: an independent estimate of the integral
    p = (0.4, 0.1, 0.25)
    pts = _points(paper, 40000, seed=5)
    square = (2.1 * paper.reach) ** 2
    estimate = paper.survival(pts, p).mean() * square
    # the estimator's standard error is below square * 0.5 / sqrt(N); 5 of them
    assert abs(estimate - paper.expected_area(p)) <= 5 * square * 0.5 / math.sqrt(len(pts))
    assert paper.area("WF") < paper.expected_area(p) < paper.area("W0")


# -- the map against the brute-force reference ----------------------------------
def _part_lines(ws: ftws.Workspace) -> shapely.Geometry:
    names = ["W0"] + [f"W{i}" for i in ws.robot.failures]
    # an empty region can still hold curves the sampled reference sees as a band
    # (see tests/_helpers.crosscheck): excuse the band around its candidates too
    empty = [n for n in names if ws.area(n) == 0.0]
    return shapely.union_all([boundary_lines(ws, names), candidate_lines(ws, empty)])


def map_crosscheck(robot: Robot, n: int = REF_GRID, samples: int = REF_SAMPLES) -> list[str]:
    ws = ftws.compute_robot(robot)
    _check_partition(ws)
    tm = ws.tolerance_map()
    half = 1.05 * robot.reach
    xs = np.linspace(-half, half, n)
    gx, gy = np.meshgrid(xs, xs)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    h = xs[1] - xs[0]
    ref = reference_contains(robot, pts, samples)
    band = sampling_tolerance(robot, samples)
    ref_code = np.full(len(pts), -1)
    ref_code[ref["W0"]] = 0
    exact_code = np.full(len(pts), -1)
    mask = ws.tolerated(pts)
    exact_code[ws.contains("W0", pts)] = 0
    for i in robot.failures:
        ref_code[ref["W0"] & ref[f"W{i}"]] += 1 << i
        exact_code[mask[:, i - 1]] += 1 << i
    lines = _part_lines(ws)
    dist = shapely.distance(shapely.points(pts), lines) if not lines.is_empty else np.inf
    # farther than the reference's sampling band from every boundary, the
    # survival sets must agree (as the regions do in test_crosscheck)
    far = dist > band + 2 * ws.max_error
    problems = []
    n_bad = int(np.sum((ref_code != exact_code) & far))
    if n_bad:
        problems.append(f"{n_bad} points with a survival set unlike the reference's")
    for s, cell in tm.cells.items():
        code = sum(1 << i for i in s)
        # grid counting: within perimeter * (cell + band) + 4 cells, as for regions
        area_ref = float(np.sum(ref_code == code)) * h * h
        tol = cell_length(ws, s) * (h + band) + 4 * h * h
        if abs(cell.area - area_ref) > tol:
            problems.append(f"{cell.name}: area {cell.area:.6g} vs ref {area_ref:.6g} ({tol:.3g})")
        near = dist > 2 * ws.max_error + 1e-9
        inside = shapely.contains_xy(cell.geometry, pts[:, 0], pts[:, 1])
        n_geom = int(np.sum((inside != (exact_code == code)) & near))
        if n_geom:
            problems.append(f"{cell.name}: {n_geom} points of the polygon unlike the exact test")
    if robot.failures:
        assert tm.area(robot.failures) == ws.area("WF")
    return problems


@settings(max_examples=12, **SETTINGS)
@given(robot=random_robots(physical=False))
def test_map_agrees_with_reference_random(robot: Robot) -> None:
    assert map_crosscheck(robot) == [], robot.to_degrees()


@settings(max_examples=12, **SETTINGS)
@given(robot=random_robots(physical=True))
def test_map_agrees_with_reference_random_physical(robot: Robot) -> None:
    assert map_crosscheck(robot) == [], robot.to_degrees()


def test_map_agrees_with_reference_paper_physical() -> None:
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], [(-30, 30), (-120, 120), None])
    assert map_crosscheck(robot, n=48) == []


# Robots on which the random cases or a fuzz outside the suite once found the map
# wrong; each is checked with the same map_crosscheck.
MAP_REGRESSIONS = {
    # point_on_surface of a thin curved face fell 7e-5 from W0's chords, outside
    # the exact W0: the whole cell S{1,3} (area 0.28) had no polygon
    "point next to a chord": Robot.from_degrees(
        [0.259545623943611, 0.4094811514703661, 0.259545623943611],
        [[-1.0, 1.0], [-92.08666062, 267.91333938], [-88.1930385184, -43.928104305]],
        [None, None, [-90.1439708518, -10.2366648375]],
        [1, 2, 3],
    ),
}


@pytest.mark.parametrize("case", sorted(MAP_REGRESSIONS))
def test_map_regressions(case: str) -> None:
    assert map_crosscheck(MAP_REGRESSIONS[case]) == []
