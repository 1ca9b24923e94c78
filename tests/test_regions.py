"""Exact regions: closed forms, the paper's claims, properties and degenerate robots."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import ftws
from ftws.curves import Arc
from ftws.regions import build_region
from ftws.robot import Robot

from ._helpers import PAPER, boundary_lines


def _annulus_area(inner: float, outer: float) -> float:
    return math.pi * max(outer * outer - inner * inner, 0.0) if outer > inner else 0.0


def _range_of_norm(a: float, b: float, lo: float, hi: float) -> tuple[float, float]:
    """min and max of |a + b e(theta)| for theta in [lo, hi] (degrees), in closed form."""
    cands = [math.radians(lo), math.radians(hi)]
    for k in range(-3, 4):  # the extremes of cos at multiples of pi inside the range
        t = k * math.pi
        if math.radians(lo) <= t <= math.radians(hi):
            cands.append(t)
    vals = [math.sqrt(a * a + b * b + 2 * a * b * math.cos(t)) for t in cands]
    return min(vals), max(vals)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    links=st.tuples(*[st.floats(0.2, 2.0)] * 3),
    a2=st.tuples(st.floats(-180, 0), st.floats(0, 180)),
    a3=st.tuples(st.floats(-180, 0), st.floats(0, 180)),
)
def test_w2_w3_are_the_closed_form_annuli(links: tuple, a2: tuple, a3: tuple) -> None:
    """Without physical limits W2 and W3 are annuli about the base (MATH.md)."""
    l1, l2, l3 = links
    ws = ftws.compute(links, [(-10, 10), a2, a3])
    smin, smax = _range_of_norm(l1, l2, *a2)
    w2 = _annulus_area(max(abs(smin - l3), abs(smax - l3)), smin + l3)
    tmin, tmax = _range_of_norm(l2, l3, *a3)
    w3 = _annulus_area(max(abs(l1 - tmin), abs(l1 - tmax)), l1 + tmin)
    # Arcs are integrated in closed form: agreement to rounding (1e-12 relative).
    assert ws.area("W2") == pytest.approx(w2, rel=1e-9, abs=1e-12)
    assert ws.area("W3") == pytest.approx(w3, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("links", [(1, 2, 1), (3, 1, 1), (1, 1, 1), (0.5, 2, 0.7), (2, 1, 1)])
def test_free_robot_is_an_annulus_and_w1_too(links: tuple) -> None:
    l1, l2, l3 = links
    ws = ftws.compute(links, [(-180, 180)] * 3)
    big = max(links)
    inner = max(0.0, 2 * big - sum(links))
    assert ws.area("W0") == pytest.approx(_annulus_area(inner, sum(links)), rel=1e-9)
    # A1 the full circle: rho is in W1 iff every distance |x - l1 e(t)|, which runs over
    # [|rho - l1|, rho + l1], lies in [|l2 - l3|, l2 + l3].
    lo, hi = abs(l2 - l3), l2 + l3
    rho = np.linspace(0, sum(links), 200001)
    ok = (rho + l1 <= hi) & (np.abs(rho - l1) >= lo)
    area = float(np.sum(ok[:-1] * (rho[1:] ** 2 - rho[:-1] ** 2)) * math.pi)
    # Radial quadrature with 200001 steps: error below 2 * pi * reach * step.
    assert ws.area("W1") == pytest.approx(area, abs=2 * math.pi * sum(links) ** 2 / 2e5 + 1e-12)


def test_paper_story() -> None:
    """Fig. 1: W3 narrowest, WF a thin band; Fig. 2(a) WF larger; Fig. 2(b) WF in two pieces."""
    fig1 = ftws.compute(**PAPER)
    assert fig1.area("W3") < min(fig1.area("W1"), fig1.area("W2"))
    assert fig1.area("WF") < 0.15 * fig1.area("W0")
    assert fig1.components("WF") == 1
    fig2a = ftws.compute(PAPER["links"], [(-11, 11), (-100, 100), (-100, 100)])
    assert fig2a.area("WF") > 2 * fig1.area("WF")
    assert fig2a.components("WF") == 1
    fig2b = ftws.compute(PAPER["links"], [(-11, 11), (-100, 100), (-90, 90)])
    assert fig2b.components("WF") == 2


def test_areas_are_exact_to_1e6_relative() -> None:
    """Polygons at a fine resolution converge to the exact (Green's theorem) areas.

    A chord deviates at most `resolution` from its arc, so a polygon's area is
    within perimeter * resolution of the true area; at 1e-8 * reach that bound is
    below 1e-6 of the area for every non-empty region here.
    """
    for physical in (None, [(-60, 60), (-170, 170), None]):
        robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], physical)
        fine = ftws.compute_robot(robot, resolution=1e-8 * robot.reach)
        for name in ftws.REGION_NAMES:
            perimeter = boundary_lines(fine, [name]).length
            bound = perimeter * 1e-8 * robot.reach
            assert abs(fine.area(name) - fine.geometry(name).area) <= bound + 1e-13
            assert bound <= 1e-6 * fine.area(name)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    q=st.lists(st.tuples(*[st.floats(0.0, 1.0)] * 3), min_size=1, max_size=30),
    shift=st.floats(-180, 180),
)
def test_in_limit_configurations_are_in_w0_and_base_rotation_rotates(q: list, shift: float) -> None:
    art = [(-40 + shift, 70 + shift), (-100, 100), (-150, 150)]
    robot = Robot.from_degrees(PAPER["links"], art)
    ws = ftws.compute_robot(robot)
    lo = np.array([a.lower for a in robot.artificial])
    span = np.array([a.span for a in robot.artificial])
    conf = lo + np.array(q) * span
    pts = ftws.forward_kinematics(robot.links, conf)
    # FK of in-limit configurations lands in W0: the polygon, buffered by its chord error.
    assert ws.geometry("W0").buffer(2 * ws.max_error).contains(shapely.points(pts)).all()
    base = ftws.compute(PAPER["links"], [(-40, 70), (-100, 100), (-150, 150)])
    # Turning A1 by `shift` turns W0 about the base: same area (exact to rounding).
    assert ws.area("W0") == pytest.approx(base.area("W0"), rel=1e-9)
    # The contains test of a rotated point agrees (points away from boundaries).
    c, s = math.cos(math.radians(shift)), math.sin(math.radians(shift))
    grid = np.random.default_rng(0).uniform(-4, 4, (300, 2))
    turned = grid @ np.array([[c, s], [-s, c]])
    far = shapely.distance(shapely.points(grid), boundary_lines(base, ["W0"])) > 1e-6
    assert (base.contains("W0", grid) == ws.contains("W0", turned))[far].all()


def test_widening_limits_never_shrinks_w0_and_shrinks_wi() -> None:
    prev = None
    for a3 in (20, 60, 100, 150, 180):
        ws = ftws.compute(PAPER["links"], [(-11, 11), (-100, 100), (-a3, a3)])
        if prev is not None:
            assert ws.area("W0") >= prev.area("W0") - 1e-12
            assert ws.area("W3") <= prev.area("W3") + 1e-12
        prev = ws


@pytest.mark.parametrize(
    ("links", "art", "phys"),
    [
        ((1, 1, 1), [(-180, 180)] * 3, None),  # equal links, all joints free
        ((1, 2, 2), [(-30, 30), (-90, 90), (-180, 180)], None),  # l2 = l3: zero-radius arcs
        ((2, 1, 1), [(-30, 30), (-90, 90), (-120, 120)], None),  # l1 = l2 + l3
        ((1, 1, 2), [(-30, 30), (-180, 180), (-60, 60)], None),  # l1 = l2: joint 3 over the base
        ((1, 2, 1), [(5, 5), (-100, 100), (-150, 150)], None),  # a zero-width range
        ((1, 2, 1), [(-0.5, 0.5), (-0.5, 0.5), (-0.5, 0.5)], None),  # tiny ranges
        ((1, 2, 1), [(170, 190), (-100, 100), (150, 210)], None),  # ranges across +-180
        ((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], [(-11, 11), (-100, 100), (-150, 150)]),
    ],
)
def test_degenerate_robots_give_consistent_answers(
    links: tuple, art: list, phys: list | None
) -> None:
    ws = ftws.compute(links, art, phys)
    for name in ftws.REGION_NAMES:
        area = ws.area(name)
        geom = ws.geometry(name)
        assert area >= 0.0
        assert ws.components(name) == (0 if geom.is_empty else len(shapely.get_parts(geom)))
        perimeter = boundary_lines(ws, [name]).length
        assert abs(area - geom.area) <= perimeter * ws.max_error + 1e-9
    assert ws.area("WF") <= min(ws.area("W0"), *(ws.area(f"W{i}") for i in (1, 2, 3))) + 1e-9


def test_empty_region_is_an_answer() -> None:
    # Joint 3 may lock anywhere: |t| runs over [0.5, 3.5], and no radius is reachable
    # for every lock angle (W3 would need |x| in [2.5, 1.5]).
    ws = ftws.compute((1, 2, 1.5), [(-11, 11), (-100, 100), (-180, 180)])
    assert ws.area("W3") == 0.0 and ws.components("W3") == 0 and ws.geometry("W3").is_empty
    assert ws.area("WF") == 0.0 and ws.components("WF") == 0
    assert not ws.contains("WF", [[2.0, 0.0]]).any()


def test_boundary_pieces_carry_joint_space_parameters() -> None:
    ws = ftws.compute(**PAPER)
    for name in ("W0", "W3"):
        for bp in ws.boundary(name):
            q = bp.joints(3)
            # The configurations map onto the piece: exact forward kinematics.
            pts = ftws.forward_kinematics(ws.robot.links, q)
            ends = bp.piece.curve.point(np.linspace(bp.piece.ta, bp.piece.tb, 3))
            np.testing.assert_allclose(pts, ends, atol=1e-12)


def test_import_does_not_load_viser() -> None:
    code = (
        "import sys, ftws; ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)]); "
        "print('viser' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_import_loads_no_heavy_modules() -> None:
    # Issue 10: `import ftws` and a plain compute stay light. scipy.spatial and
    # scipy.sparse (0.9 s together on the development machine), scipy.optimize,
    # matplotlib and viser are imported only by the calls that need them.
    heavy = ["scipy.spatial", "scipy.sparse", "scipy.optimize", "matplotlib", "viser"]
    code = (
        "import sys, ftws; ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)]); "
        f"print([m for m in {heavy!r} if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize(
    "physical", [None, [(-170, 170)] * 3], ids=["no physical limits", "B = +-170"]
)
def test_split_orders_few_and_many_cuts_alike(physical, monkeypatch) -> None:
    # Issue 10: split_into_pieces orders a few cuts in plain Python and many with
    # arrays; both must give the same pieces, to the bit (same float operations).
    from ftws import arrangement, boundaries

    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], physical)
    for name in ("W0", "W1", "W2", "W3"):
        curves = boundaries.candidates(robot, name)
        monkeypatch.setattr(arrangement, "FEW_CUTS", 10**9)
        few = arrangement.split_into_pieces(curves, robot.reach)
        monkeypatch.setattr(arrangement, "FEW_CUTS", -1)
        many = arrangement.split_into_pieces(curves, robot.reach)
        assert len(few) > 0
        assert [(id(p.curve), p.ta, p.tb) for p in few] == [(id(p.curve), p.ta, p.tb) for p in many]


@pytest.mark.parametrize("turn", [0.26, 0.52, 0.79])
def test_a_thin_crescent_keeps_its_face(turn: float) -> None:
    """Inside the unit circle, outside a unit circle 3 chord errors away: a crescent.

    Its face is 3 chord errors thick at most, and ``point_on_surface`` lands 0.9
    of one from the chords, outside the exact crescent (the inner circle's
    chords cut into its disc): the face must still be kept, labelled at a point
    farther from its edges than the chord error.
    """
    error = 1e-3
    d = 3 * error
    inner = (d * math.sin(turn), -d * math.cos(turn))
    circles = [Arc.from_circle(c, 1.0, 0.0, 2 * math.pi) for c in ((0.0, 0.0), inner)]

    def crescent(p: np.ndarray) -> np.ndarray:
        return (np.hypot(p[:, 0], p[:, 1]) <= 1) & (
            np.hypot(p[:, 0] - inner[0], p[:, 1] - inner[1]) >= 1
        )

    region = build_region("crescent", circles, crescent, 1.0, error)
    # pi minus the lens of two unit circles d apart, in closed form
    exact = math.pi - (2 * math.acos(d / 2) - d / 2 * math.sqrt(4 - d * d))
    assert region.area == pytest.approx(exact, rel=1e-12)
    # The polygon's chords lie within the error of both circles: its area is within
    # the perimeter (4 pi) times the error, and half the crescent at the very least.
    assert abs(region.geometry.area - exact) <= 4 * math.pi * error
    assert region.geometry.area > exact / 2


def test_a_gap_in_the_boundary_does_not_move_the_area_with_the_origin() -> None:
    """A unit disc about (3, 0) whose lower arc stops 1e-8 rad short of the upper one's start.

    Green's theorem needs closed loops: left open, the 1e-8 gap at (4, 0) would
    drop its wedge from the origin, 2e-8 (|x| g / 2). The loop is closed by the
    segment across the gap, whose own area is of order g**3.
    """
    upper = Arc.from_circle((3.0, 0.0), 1.0, 0.0, math.pi)
    lower = Arc.from_circle((3.0, 0.0), 1.0, math.pi, math.pi - 1e-8)

    def disc(p: np.ndarray) -> np.ndarray:
        return np.hypot(p[:, 0] - 3.0, p[:, 1]) <= 1.0

    region = build_region("disc", [upper, lower], disc, scale=4.0, max_error=1e-4)
    assert region.exact_area
    assert region.area == pytest.approx(math.pi, abs=1e-14)


def test_side_test_distances_are_shapelys_within_reach() -> None:
    """The side offsets' distances to polylines: shapely.distance's floats wherever within reach.

    Random polylines (a long segment among short ones, a repeated vertex, one
    polyline with a NaN vertex, which stays infinitely far) and points near
    them: every distance up to the reach is GEOS's to the last bit; beyond it
    a distance may be infinity, never a smaller number.
    """
    from ftws.regions import _polyline_distances

    rng = np.random.default_rng(9)
    walks = [rng.normal(0, 0.01, (40, 2)) for _ in range(6)]
    polys = [np.cumsum(w, axis=0) + rng.uniform(-1, 1, 2) for w in walks]
    polys.append(np.array([[-1.0, -1.0], [1.0, 1.0], [1.0, 1.0], [1.0, 0.99]]))
    finite = list(polys)
    polys.append(np.array([[0.0, 0.0], [np.nan, 0.5], [0.5, 0.5]]))
    verts = np.concatenate(finite)
    points = np.concatenate([verts + rng.normal(0, 0.02, verts.shape), [[np.nan, 0.0]]])
    within = 0.02
    got = _polyline_distances(polys, within)(points)
    owner = np.repeat(np.arange(len(finite)), [len(p) for p in finite])
    lines = shapely.linestrings(verts, indices=owner)
    with np.errstate(invalid="ignore"):
        want = shapely.distance(shapely.points(points)[:, None], lines[None, :])
    near = want <= within
    assert 0 < near.sum() < near.size  # both kinds occur
    assert np.array_equal(got[:, :-1][near], want[near])  # bit for bit
    assert np.all(got[:, :-1][~near & np.isfinite(want)] > within)
    assert np.all(np.isinf(got[:, -1])) and np.all(np.isinf(got[-1]))
