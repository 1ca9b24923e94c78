"""The generic arrangement: arc/arc and arc/curve meetings, splitting into pieces, Green's area.

Every curve here is plain geometry with hand-derived meeting points; no robot
is involved (ftws.arrangement has no kinematics). A ParamCurve is built from a
"configuration" function and the identity as its forward map, so its
configurations are its points.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ftws import tolerances
from ftws.arrangement import (
    Arc,
    ParamCurve,
    Piece,
    intersection_params,
    split_into_pieces,
    without_arc_copies,
)
from ftws.regions import build_region

SCALE = 4.0  # the length the tolerances are relative to (a reach)
# Meeting points in closed form are exact to rounding: 1e-12 of the scale.
EXACT = 1e-12 * SCALE


def circle(cx: float, cy: float, r: float, start: float = 0.0, span: float = 2 * math.pi) -> Arc:
    return Arc.from_circle((cx, cy), r, start, span)


def curve(func, t0: float, t1: float) -> ParamCurve:
    """A ParamCurve whose configurations are its points (forward map: the identity)."""

    def configs(t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        return np.stack(func(t), axis=-1)

    return ParamCurve(func=configs, forward=lambda q: q, scale=SCALE, t0=t0, t1=t1, family="test")


def segment(p0: tuple[float, float], p1: tuple[float, float]) -> ParamCurve:
    """The segment from p0 (t = 0) to p1 (t = 1)."""
    return curve(lambda t: (p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])), 0.0, 1.0)


def meet_points(a, b, params) -> list[np.ndarray]:
    """The meeting points seen from both curves, which must agree."""
    out = []
    for ta, tb in params:
        pa, pb = a.point(ta), b.point(tb)
        assert np.allclose(pa, pb, atol=1e-9 * SCALE), (pa, pb)
        out.append(pa)
    return out


# -- arc / arc ---------------------------------------------------------------------------


def test_two_unit_circles_cross_at_sixty_degrees() -> None:
    a, b = circle(0, 0, 1), circle(1, 0, 1)
    params = intersection_params(a, b, SCALE)
    assert len(params) == 2
    # Hand-derived: (1/2, +-sqrt(3)/2), at +-60 degrees on a and 120 / 240 degrees on b.
    got = sorted(
        (round(float(p[1]), 12), round(float(p[0]), 12)) for p in meet_points(a, b, params)
    )
    half = round(math.sqrt(3) / 2, 12)
    assert got == [(-half, 0.5), (half, 0.5)]
    angles_a = sorted(math.degrees(ta) % 360 for ta, _ in params)
    angles_b = sorted(math.degrees(tb) % 360 for _, tb in params)
    assert angles_a == pytest.approx([60.0, 300.0], abs=1e-9)
    assert angles_b == pytest.approx([120.0, 240.0], abs=1e-9)


@pytest.mark.parametrize(
    ("b", "point"),
    [
        (circle(2, 0, 1), (1.0, 0.0)),  # externally tangent
        (circle(1, 0, 1), (2.0, 0.0)),  # internally tangent to the circle of radius 2 below
    ],
)
def test_tangent_circles_meet_once(b: Arc, point: tuple[float, float]) -> None:
    a = circle(0, 0, 1) if point == (1.0, 0.0) else circle(0, 0, 2)
    params = intersection_params(a, b, SCALE)
    assert len(params) == 1
    (got,) = meet_points(a, b, params)
    assert np.allclose(got, point, atol=EXACT)


def test_circles_apart_or_nested_do_not_meet() -> None:
    assert intersection_params(circle(0, 0, 1), circle(3, 0, 1), SCALE) == []
    assert intersection_params(circle(0, 0, 3), circle(0.5, 0, 1), SCALE) == []


def test_crossing_outside_an_arcs_range_is_no_meeting() -> None:
    upper = circle(0, 0, 1, 0.0, math.pi)  # the upper half only
    params = intersection_params(upper, circle(1, 0, 1), SCALE)
    (got,) = meet_points(upper, circle(1, 0, 1), params)
    assert got[1] > 0


def test_coincident_arcs_share_their_cuts_and_pieces() -> None:
    """Two arcs of one circle overlapping on [90, 180] degrees: that piece is kept once."""
    a = circle(0, 0, 1, 0.0, math.pi)
    b = circle(0, 0, 1, math.pi / 2, math.pi)
    pieces = split_into_pieces([a, b], SCALE)
    spans = sorted((round(p.ta, 12), round(p.tb, 12)) for p in pieces)
    q = round(math.pi / 2, 12)
    h = round(math.pi, 12)
    assert spans == [(0.0, q), (q, h), (h, round(3 * math.pi / 2, 12))]
    # Together the pieces cover the union of the two arcs exactly once.
    assert sum(p.tb - p.ta for p in pieces) == pytest.approx(3 * math.pi / 2, abs=1e-12)


def test_many_coincident_arcs_split_as_in_plain_python(monkeypatch) -> None:
    """Past FEW_CUTS the split runs on arrays: the same pieces as its plain-Python twin.

    Twenty arcs of one circle overlapping each other (and ten of a concentric
    one, crossed by six circles): every circle's cuts are shared by its arcs
    and each shared piece is kept once, by both.
    """
    import ftws.arrangement as arrangement

    rng = np.random.default_rng(4)
    widths = rng.uniform(0, 3, (30, 2))
    arcs = [circle(0, 0, 1.0, s, w) for s, w in widths[:20]]
    arcs += [circle(0, 0, 1.5, s, w) for s, w in widths[20:]]
    crossing = [circle(math.cos(a), math.sin(a), 0.9) for a in np.linspace(0, 5, 6)]
    curves = arcs + crossing

    def plain(*args: object) -> list[Piece]:
        raise AssertionError("the plain-Python split ran")

    monkeypatch.setattr(arrangement, "_pieces_from_few_cuts", plain)
    array_pieces = split_into_pieces(curves, SCALE)
    monkeypatch.undo()
    monkeypatch.setattr(arrangement, "FEW_CUTS", 10**9)
    plain_pieces = split_into_pieces(curves, SCALE)
    assert [(id(p.curve), p.ta, p.tb) for p in array_pieces] == [
        (id(p.curve), p.ta, p.tb) for p in plain_pieces
    ]
    # The twenty arcs of the unit circle span 30 rad together; their pieces, each
    # kept once, cover the circle at most once (1e-9: rounding of the cuts).
    assert sum(w for _, w in widths[:20]) > 4 * math.pi
    first = {id(a) for a in arcs[:20]}
    assert sum(p.tb - p.ta for p in array_pieces if id(p.curve) in first) <= 2 * math.pi + 1e-9


def test_arc_ending_tangentially_on_an_arc_cuts_it_at_that_end() -> None:
    """An arc that starts on the unit circle nearly tangent to it (1e-8 rad apart).

    Their closed-form meeting is ill-conditioned there (1.2e-8 off along the
    curves without the junction cut); the start itself is exact, so the
    circle must be cut at it, within rounding.
    """
    a = circle(0, 0, 1, -0.5, 1.0)
    beta = 0.1 + 1e-8
    start = a.point(0.1)
    centre = start - 0.75 * np.array([math.cos(beta), math.sin(beta)])
    b = Arc.from_circle(centre, 0.75, beta, 0.5)
    ends = [a.point(p.tb) for p in split_into_pieces([a, b], SCALE) if p.curve is a]
    assert min(math.dist(e, b.point(b.t0)) for e in ends) <= EXACT


def test_adjacent_tiny_arcs_of_one_circle_stay_two_pieces() -> None:
    """WF rebuilt from W0's pieces: two pieces of one circle, 3.7e-8 and 6e-8 rad, side by side.

    Their middles and spans differ by less than SAME_PIECE_ANGLE (1e-7), yet
    they are different pieces (they differ by a whole span): both must stay,
    or WF loses a piece of W0's boundary.
    """
    t0, t1, t2 = -2.564538771494085, -2.5645387349938424, -2.5645386753891986
    a = circle(-0.9, 0.4, 1.5, t0, t1 - t0)
    b = circle(-0.9, 0.4, 1.5, t1, t2 - t1)
    pieces = split_into_pieces([a, b], SCALE)
    assert sorted((p.ta, p.tb) for p in pieces) == [(t0, pytest.approx(t1)), (t1, t2)]


# -- arc / curve ---------------------------------------------------------------------------


def test_segment_through_a_circle_meets_it_twice() -> None:
    line = segment((-2.0, 0.0), (2.0, 0.0))
    unit = circle(0, 0, 1)
    params = intersection_params(line, unit, SCALE)
    assert sorted(round(t, 12) for t, _ in params) == [0.25, 0.75]
    assert sorted(round(math.cos(s), 12) for _, s in params) == [-1.0, 1.0]
    # The same meetings seen the other way round.
    swapped = intersection_params(unit, line, SCALE)
    assert sorted(round(t, 12) for _, t in swapped) == [0.25, 0.75]


def test_curve_ending_on_an_arc_meets_it_at_its_end() -> None:
    line = segment((0.0, 0.0), (1.0, 0.0))  # ends on the unit circle at (1, 0)
    params = intersection_params(line, circle(0, 0, 1), SCALE)
    assert len(params) == 1
    t, s = params[0]
    assert t == pytest.approx(1.0, abs=1e-12)
    assert math.cos(s) == pytest.approx(1.0, abs=1e-12)


def test_curve_ending_on_an_arcs_end_is_a_t_junction() -> None:
    """The arc's end (angle 0) is where the segment ends: still a meeting point."""
    line = segment((0.0, 0.0), (1.0, 0.0))
    params = intersection_params(line, circle(0, 0, 1, 0.0, math.pi / 2), SCALE)
    assert [(round(t, 12), round(s, 12)) for t, s in params] == [(1.0, 0.0)]


def test_curve_tangent_to_an_arc_touches_it_once() -> None:
    line = segment((-2.0, 1.0), (2.0, 1.0))  # the line y = 1 touches the unit circle at (0, 1)
    params = intersection_params(line, circle(0, 0, 1), SCALE)
    # A tangency is ill-conditioned: the touch point is found to about sqrt(rounding),
    # sometimes twice (a sampled zero and the refined minimum, 4e-9 apart here).
    assert 1 <= len(params) <= 2
    for t, s in params:
        assert t == pytest.approx(0.5, abs=1e-6)
        assert s == pytest.approx(math.pi / 2, abs=1e-6)


def test_two_curves_cross() -> None:
    a = segment((-1.0, -1.0), (1.0, 1.0))
    b = segment((-1.0, 1.0), (1.0, -1.0))
    params = intersection_params(a, b, SCALE)
    assert len(params) == 1
    (got,) = meet_points(a, b, params)
    assert np.allclose(got, (0.0, 0.0), atol=1e-9 * SCALE)


# -- splitting -------------------------------------------------------------------------------


def test_two_crossing_circles_split_at_both_crossings() -> None:
    a, b = circle(0, 0, 1), circle(1, 0, 1)
    pieces = split_into_pieces([a, b], SCALE)
    for c in (a, b):
        own = [p for p in pieces if p.curve is c]
        # A full circle is cut at its seam (angle 0) and at the two crossings.
        assert len(own) == 3
        assert sum(p.tb - p.ta for p in own) == pytest.approx(2 * math.pi, abs=1e-12)
    cuts_a = sorted(round(math.degrees(p.tb), 9) for p in pieces if p.curve is a)
    assert cuts_a == [60.0, 300.0, 360.0]


def test_a_curve_crossing_itself_is_cut_there() -> None:
    """x = t^2 - 1, y = t^3 - t passes through the origin at t = -1 and t = 1."""
    loop = curve(lambda t: (t * t - 1.0, t**3 - t), -1.5, 1.5)
    pieces = split_into_pieces([loop], SCALE)
    ends = sorted(round(p.tb, 6) for p in pieces)
    assert ends == [-1.0, 1.0, 1.5]


def test_a_curve_retracing_an_arc_loses_that_stretch() -> None:
    """A curve along the unit circle over [0, pi] minus the arc over [0, pi/2]: [pi/2, pi] stays."""
    along = curve(lambda t: (np.cos(t), np.sin(t)), 0.0, math.pi)
    arc = circle(0, 0, 1, 0.0, math.pi / 2)
    out = without_arc_copies([arc, along], SCALE)
    rest = [c for c in out if isinstance(c, ParamCurve)]
    assert len(rest) == 1
    # The end of the copied stretch is located by bisection on the parameter.
    assert rest[0].t0 == pytest.approx(math.pi / 2, abs=1e-9)
    assert rest[0].t1 == math.pi


# -- Green's theorem -------------------------------------------------------------------------


def test_green_of_a_full_circle_is_its_area() -> None:
    arc = circle(0.5, -0.25, 2.0)
    # Arcs integrate in closed form: the area to rounding.
    assert Piece(arc, arc.t0, arc.t1).green() == pytest.approx(4 * math.pi, rel=1e-14)


ELLIPSE_PERIMETER = 9.688448220547675  # a = 2, b = 1


def test_green_of_a_closed_curve_is_within_the_chord_bound() -> None:
    """The documented bound: within GREEN_CHORD_ERROR * scale * length of the area."""
    ellipse = curve(lambda t: (2.0 * np.cos(t), np.sin(t)), 0.0, 2 * math.pi)
    bound = tolerances.GREEN_CHORD_ERROR * SCALE * ELLIPSE_PERIMETER
    assert abs(ellipse.green(0.0, 2 * math.pi) - 2 * math.pi) <= bound


def test_green_of_a_closed_curve_is_its_area() -> None:
    # The parabolic correction once had the wrong sign (3.3e-6 relative off here).
    ellipse = curve(lambda t: (2.0 * np.cos(t), np.sin(t)), 0.0, 2 * math.pi)
    # Chords within GREEN_CHORD_ERROR * scale, corrected by parabolic segments (Simpson):
    # far below 1e-9 of the area (pi * a * b).
    assert ellipse.green(0.0, 2 * math.pi) == pytest.approx(2 * math.pi, rel=1e-9)


def test_lens_of_two_circles_from_the_pieces() -> None:
    """The region inside both unit circles (centres 1 apart): 2 pi / 3 - sqrt(3) / 2."""
    a, b = circle(0, 0, 1), circle(1, 0, 1)

    def inside(points: np.ndarray) -> np.ndarray:
        return (np.hypot(points[:, 0], points[:, 1]) <= 1.0) & (
            np.hypot(points[:, 0] - 1.0, points[:, 1]) <= 1.0
        )

    region = build_region("lens", [a, b], inside, SCALE, 1e-4 * SCALE)
    assert region.exact_area
    assert region.area == pytest.approx(2 * math.pi / 3 - math.sqrt(3) / 2, rel=1e-12)
    assert region.components == 1
    # One arc of each circle; the arc of the circle about the origin crosses its seam
    # (angle 0), so it comes in two pieces.
    assert len(region.boundary) == 3
    # The polygon approximates the arcs within max_error along the perimeter.
    perimeter = 2 * (2 * math.pi / 3)
    assert abs(region.geometry.area - region.area) <= perimeter * region.max_error
    # A region built without a key gets a unique one.
    again = build_region("lens", [a, b], inside, SCALE, 1e-4 * SCALE)
    assert again.key != region.key and hash(again.key) != hash(region.key)


def test_chord_pairs_find_every_crossing() -> None:
    # Issue 10: self-crossings are searched only between chords whose boxes
    # overlap; every crossing pair of the full O(m**2) search must be among them.
    from ftws.meetings import _chord_pairs

    rng = np.random.default_rng(10)
    for m in (3, 40, 300):
        t = np.linspace(0.0, 6.0 * np.pi, m + 1)
        pts = np.stack([np.cos(t) * (1 + 0.1 * t), np.sin(t) + 0.3 * np.sin(5 * t)], axis=1)
        pts += rng.normal(0.0, 0.05, pts.shape)
        p0, p1 = pts[:-1], pts[1:]
        i, j = np.triu_indices(m, 2)
        d = p1 - p0
        r, q, w = d[i], d[j], p0[j] - p0[i]
        den = r[:, 0] * q[:, 1] - r[:, 1] * q[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (w[:, 0] * q[:, 1] - w[:, 1] * q[:, 0]) / den
            v = (w[:, 0] * r[:, 1] - w[:, 1] * r[:, 0]) / den
        hit = (den != 0) & (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)
        ci, cj = _chord_pairs(p0, p1, 1e-12)
        found = set(zip(ci.tolist(), cj.tolist()))
        assert set(zip(i[hit].tolist(), j[hit].tolist())) <= found
        assert list(zip(ci, cj)) == sorted(zip(ci, cj))  # in triu_indices order
        if m == 300:
            assert hit.sum() > 0 and len(found) < len(i) // 10  # crossings exist; few pairs
