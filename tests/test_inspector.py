"""The point inspector's pure logic: cube drawing, projections, what-if and IK dragging."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ftws
from ftws.angles import in_interval, wrap_angle
from ftws.inspector import (
    WhatIf,
    box_segments,
    clamp_pose,
    covered_intervals,
    ik_follow,
    interpolate,
    lock_plane,
    manifold_segments,
    projection_bars_html,
    verdict_markdown,
    what_if,
)
from ftws.kinematics import forward_kinematics
from ftws.robot import JointLimits, Robot
from ftws.selfmotion import SelfMotionManifold, preimage

from ._helpers import PAPER

TWO_PI = 2 * math.pi
ANGLE = st.floats(-math.pi, math.pi, allow_nan=False)
LENGTH = st.floats(0.25, 2.0, allow_nan=False)


@st.composite
def intervals(draw: st.DrawFn) -> JointLimits:
    """Circular intervals: any, crossing +-pi, tiny, and the full circle."""
    kind = draw(st.sampled_from(["any", "any", "cross", "tiny", "full"]))
    if kind == "full":
        lo = draw(ANGLE)
        return JointLimits(lo, lo + TWO_PI)
    center = math.pi if kind == "cross" else draw(ANGLE)
    width = draw(st.floats(0.01, 0.1) if kind == "tiny" else st.floats(0.1, 6.0))
    return JointLimits(center - width / 2, center + width / 2)


def inside_with_slack(q: np.ndarray, lim: JointLimits, slack: float) -> np.ndarray:
    return in_interval(q, lim.lower - slack, lim.span + 2 * slack)


def distance_to_walls(q: np.ndarray, lim: JointLimits) -> np.ndarray:
    """Circular distance of angles to the ends of an interval (inf for a full circle)."""
    if lim.is_full:
        return np.full(np.shape(q), np.inf)
    return np.minimum(
        np.abs(wrap_angle(q - lim.lower)), np.abs(wrap_angle(q - (lim.lower + lim.span)))
    )


# -- manifold_segments -----------------------------------------------------------


@settings(deadline=None, max_examples=40)
@given(
    links=st.tuples(LENGTH, LENGTH, LENGTH),
    q=st.tuples(ANGLE, ANGLE, ANGLE),
    box=st.tuples(intervals(), intervals(), intervals()),
    physical=st.booleans(),
)
def test_manifold_segments_lie_on_the_manifold_and_split_at_faces(links, q, box, physical):
    reach = sum(links)
    x = forward_kinematics(links, q)
    phys = [JointLimits(-2.5, 2.5), None, JointLimits(-3.0, 2.0)] if physical else None
    manifolds = preimage(links, x, phys)
    seg, inside = manifold_segments(manifolds, box, links=links)
    assert seg.dtype == np.float32 and seg.ndim == 3 and seg.shape[1:] == (2, 3)
    assert inside.dtype == bool and inside.shape == (len(seg),)
    # Every original polyline step yields at least one segment.
    assert len(seg) >= sum(max(len(m.q) - 1, 1) for m in manifolds)
    ends = seg.astype(float)
    # Cut points are moved back onto the manifold in closed form; what is left
    # is the float32 rounding of the angles (ulp/2 ~ 1.2e-7 rad at pi, times at
    # most 3 joints), well below 1e-6 of the reach.
    err = np.linalg.norm(forward_kinematics(links, ends) - x, axis=-1)
    assert np.all(err <= 1e-6 * reach), err.max()
    # Wrapped into the cube (float32(pi) rounds up by 9e-8) and no wrap jumps.
    assert np.all(np.abs(ends) <= math.pi + 1e-6)
    assert np.all(np.abs(ends[:, 1] - ends[:, 0]) < math.pi)
    # The colour is the box test at the midpoint (skipping midpoints within
    # float32 rounding, 1e-6 rad, of a face).
    mid = ends.mean(axis=1)
    direct = np.ones(len(seg), bool)
    near = np.zeros(len(seg), bool)
    for j, lim in enumerate(box):
        direct &= in_interval(mid[:, j], lim.lower, lim.span)
        near |= distance_to_walls(mid[:, j], lim) < 1e-6
    assert np.array_equal(inside[~near], direct[~near])
    # No segment crosses a face of C_A: inside ones stay inside up to rounding,
    # outside ones have every interior point outside.
    for t in (0.0, 0.1, 0.3, 0.7, 0.9, 1.0):
        p = ends[:, 0] + t * (ends[:, 1] - ends[:, 0])
        ok = np.ones(len(seg), bool)
        strict = np.ones(len(seg), bool)
        off_face = np.ones(len(seg), bool)
        for j, lim in enumerate(box):
            ok &= inside_with_slack(p[:, j], lim, 1e-6)
            strict &= in_interval(p[:, j], lim.lower, lim.span)
            off_face &= distance_to_walls(p[:, j], lim) > 1e-6
        assert np.all(ok[inside])
        if 0.0 < t < 1.0:
            assert not np.any((strict & off_face)[~inside])


def test_manifold_segments_without_links_interpolates_linearly():
    links = (1.0, 2.0, 1.0)
    x = np.array([2.5, 0.3])
    box = [JointLimits(math.radians(lo), math.radians(hi)) for lo, hi in PAPER["artificial"]]
    seg, inside = manifold_segments(preimage(links, x), box)
    err = np.linalg.norm(forward_kinematics(links, seg.astype(float)) - x, axis=-1)
    # A chord of at most 1 degree deviates from the curve by its sagitta, about
    # 1e-5 of the reach for this point (measured 2.9e-5 absolute at worst).
    assert err.max() <= 1e-4 * sum(links)
    assert inside.any() and not inside.all()


def test_manifold_segments_empty_and_single_configuration():
    seg, inside = manifold_segments([], [None] * 3)
    assert seg.shape == (0, 2, 3) and inside.shape == (0,)
    # Full stretch: the pre-image is one configuration, drawn as a zero-length segment.
    one = preimage((1, 2, 1), (4.0, 0.0))
    seg, inside = manifold_segments(one, [JointLimits(-0.1, 0.1)] * 3, links=(1, 2, 1))
    assert seg.shape == (1, 2, 3) and inside.tolist() == [True]
    assert np.allclose(seg, 0.0)


def test_manifold_segments_rejects_bad_input():
    with pytest.raises(TypeError, match="manifolds must be a list"):
        manifold_segments(preimage((1, 2, 1), (2.0, 0.0))[0], [None] * 3)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"artificial must have 3 entries"):
        manifold_segments([], [None] * 2)
    with pytest.raises(ValueError, match=r"artificial\[1\] \(joint 2\): lower must be <= upper"):
        manifold_segments([], [None, (1.0, 0.0), None])
    with pytest.raises(ValueError, match=r"links\[2\] \(l3\) must be positive"):
        manifold_segments([], [None] * 3, links=(1.0, 1.0, 0.0))


# -- box_segments and lock_plane -------------------------------------------------


def test_box_segments_plain_box():
    seg = box_segments([JointLimits(-0.2, 0.2), JointLimits(-1.0, 1.0), JointLimits(0.5, 2.0)])
    assert seg.shape == (12, 2, 3) and seg.dtype == np.float32
    # Axis-aligned edges: exactly one coordinate changes along each.
    assert np.all(np.sum(seg[:, 0] != seg[:, 1], axis=1) == 1)
    for j, (lo, hi) in enumerate([(-0.2, 0.2), (-1.0, 1.0), (0.5, 2.0)]):
        assert np.allclose(sorted(set(seg[:, :, j].ravel().tolist())), [lo, hi])


def test_box_segments_wrapping_interval_gives_two_boxes_and_full_circles_span_the_cube():
    seg = box_segments([JointLimits(3.0, 3.5), None, JointLimits.full()])
    assert seg.shape == (24, 2, 3)
    values = sorted(set(np.round(seg[:, :, 0].astype(float), 6).ravel().tolist()))
    assert np.allclose(values, [-math.pi, 3.5 - TWO_PI, 3.0, math.pi])
    for j in (1, 2):
        assert seg[:, :, j].min() == np.float32(-math.pi)
        assert seg[:, :, j].max() == np.float32(math.pi)
    assert box_segments([(3.0, 3.5), (-3.5, -3.0), (2.0, 4.0)]).shape == (8 * 12, 2, 3)
    assert box_segments([None] * 3).shape == (12, 2, 3)


def test_lock_plane_spans_the_cube():
    v, f = lock_plane(3, -7.0)
    assert v.shape == (4, 3) and v.dtype == np.float32 and f.dtype == np.uint32
    assert np.allclose(v[:, 2], wrap_angle(-7.0))
    assert np.allclose(np.abs(v[:, :2]), math.pi)
    assert len({tuple(r) for r in v[:, :2].tolist()}) == 4
    assert f.shape == (2, 3) and set(f.ravel().tolist()) == {0, 1, 2, 3}
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 4"):
        lock_plane(4, 0.0)
    with pytest.raises(ValueError, match="angle must be a finite number, got nan"):
        lock_plane(1, float("nan"))


# -- covered_intervals -----------------------------------------------------------


@settings(deadline=None, max_examples=40)
@given(
    links=st.tuples(LENGTH, LENGTH, LENGTH),
    q=st.tuples(ANGLE, ANGLE, ANGLE),
    box=st.tuples(intervals(), intervals(), intervals()),
    joint=st.sampled_from([1, 2, 3]),
)
def test_covered_intervals_is_the_union_of_projections(links, q, box, joint):
    manifolds = preimage(links, forward_kinematics(links, q), list(box))
    got = covered_intervals(manifolds, joint)
    flat = [v for pair in got for v in pair]
    assert flat == sorted(flat)
    assert all(-180.0 <= v <= 180.0 for v in flat)
    assert all(b < c for (_, b), (c, _) in zip(got[:-1], got[1:]))
    # Every sample of every manifold is covered (1e-7 deg: rounding of degrees).
    for m in manifolds:
        deg = np.degrees(wrap_angle(m.q[:, joint - 1]))
        hit = np.zeros(len(deg), bool)
        for lo, hi in got:
            hit |= (deg >= lo - 1e-7) & (deg <= hi + 1e-7)
        assert hit.all()
    # And nothing else: the measure equals that of the projections, counted on
    # a grid of 0.01 degrees (error at most one cell per interval end).
    grid = np.linspace(-180.0, 180.0, 36001)
    mine = np.zeros(len(grid), bool)
    for lo, hi in got:
        mine |= (grid >= lo) & (grid <= hi)
    ref = np.zeros(len(grid), bool)
    for m in manifolds:
        lim = m.projection(joint)
        ref |= in_interval(np.radians(grid), lim.lower, lim.span)
    assert np.sum(mine != ref) <= 2 * (len(got) + len(manifolds)) + 2


def test_covered_intervals_errors():
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 5"):
        covered_intervals([], 5)


# -- projection_bars_html and verdict_markdown --------------------------------------


def test_projection_bars_html_draws_what_it_is_given():
    ws = ftws.compute(**PAPER)
    point = (3.0, 0.0)
    why = ws.explain(point)
    manifolds = preimage(ws.robot.links, point)
    covered = [covered_intervals(manifolds, j) for j in (1, 2, 3)]
    uncovered = [
        [(math.degrees(lo), math.degrees(hi)) for lo, hi in why[f"W{j}"].uncovered_locks]
        for j in (1, 2, 3)
    ]
    html = projection_bars_html(PAPER["artificial"], covered, uncovered, (1, 3))
    for bad in ("<script", "src=", "href", "url(", "<link", "@import"):
        assert bad not in html
    root = ET.fromstring(html)  # well-formed markup
    bars = root.findall(".//*[@data-joint]")
    assert [b.get("data-joint") for b in bars] == ["1", "2", "3"]
    assert [b.get("data-uncovered") for b in bars] == ["0", "0", str(len(uncovered[2]))]
    assert len(uncovered[2]) == 2
    ns = "{http://www.w3.org/2000/svg}"
    red = [r for r in bars[2].iter(f"{ns}rect") if r.get("fill") == "#d62728"]
    assert len(red) == 2
    for rect, (lo, hi) in zip(red, uncovered[2]):
        # x is in degrees + 180 on a 360-wide view box, written to 3 decimals.
        assert math.isclose(float(rect.get("x")), lo + 180.0, abs_tol=1e-3)
        assert math.isclose(float(rect.get("width")), hi - lo, abs_tol=1e-3)
    assert not [r for r in bars[0].iter(f"{ns}rect") if r.get("fill") == "#d62728"]
    texts = ["".join(b.itertext()) for b in bars]
    assert texts[0] == "q1: projection covers A1 = [-11.0, 11.0]°"
    assert texts[1] == "q2: not failure-prone"
    lo, hi = uncovered[2][1]
    assert texts[2].startswith("q3: A3 uncovered in [-150.0, ")
    assert texts[2].endswith(f"[{lo:.1f}, {hi:.1f}]°")


def test_projection_bars_html_splits_ranges_across_180():
    html = projection_bars_html(
        [(170, 190), (-180, 180), (0, 10)],
        [[(-180, -175), (160, 180)], [], []],
        [[(175, 190)], [], []],
        (1,),
    )
    root = ET.fromstring(html)
    ns = "{http://www.w3.org/2000/svg}"
    bar = root.findall(".//*[@data-joint]")[0]
    red = [(float(r.get("x")), float(r.get("width"))) for r in bar.iter(f"{ns}rect")]
    red = [r for r, e in zip(red, bar.iter(f"{ns}rect")) if e.get("fill") == "#d62728"]
    assert red == [(355.0, 5.0), (0.0, 10.0)]
    assert bar.get("data-uncovered") == "1"


def test_projection_bars_html_errors():
    art = PAPER["artificial"]
    with pytest.raises(ValueError, match="failures: unknown joint 4"):
        projection_bars_html(art, [[], [], []], [[], [], []], (4,))
    with pytest.raises(ValueError, match="covered_deg must have 3 entries"):
        projection_bars_html(art, [[], []], [[], [], []], (1,))
    with pytest.raises(ValueError, match=r"uncovered_deg\[0\] lo must be a finite number"):
        projection_bars_html(art, [[], [], []], [[(math.nan, 1.0)], [], []], (1,))


def test_verdict_markdown_lines():
    ws = ftws.compute(**PAPER)
    why = ws.explain((3.0, 0.0))
    lines = verdict_markdown(why, (1, 2)).split("  \n")
    assert [line.split()[1] for line in lines] == ["W0", "W1", "W2", "W3", "WF"]
    for line, name in zip(lines, ["W0", "W1", "W2", "W3", "WF"]):
        member = why[name].member
        assert line.startswith(f"{'✓' if member else '✗'} {name} {'in' if member else 'out'} — ")
        assert why[name].reason in line
    q_deg = ", ".join(f"{math.degrees(v):.1f}" for v in why["W0"].configuration)
    assert f"q = ({q_deg})°" in lines[0]
    assert lines[3].startswith("✗ W3 out") and lines[3].endswith(" (joint 3 not in F)")
    assert not lines[1].endswith("not in F)")
    with pytest.raises(ValueError, match="failures: unknown joint 0"):
        verdict_markdown(why, (0,))


# -- what_if -----------------------------------------------------------------------


def brute_force_distance(robot: Robot, point, joint: int, lock: float, n: int = 721) -> float:
    """Smallest |f(q) - point| on an n x n grid over the healthy joints' ranges."""
    ranges = robot.ranges_locked(joint)
    free = [k for k in range(3) if k != joint - 1]
    axes = [np.linspace(ranges[k].lower, ranges[k].lower + ranges[k].span, n) for k in free]
    ga, gb = np.meshgrid(*axes, indexing="ij")
    q = np.empty(ga.shape + (3,))
    q[..., joint - 1] = lock
    q[..., free[0]] = ga
    q[..., free[1]] = gb
    return float(np.min(np.linalg.norm(forward_kinematics(robot.links, q) - point, axis=-1)))


def check_what_if(robot: Robot, point, joint: int, lock: float, from_q) -> WhatIf:
    w = what_if(robot, point, joint, lock, from_q)
    reach = robot.reach
    assert w.joint == joint and w.lock == lock
    expected_locked = np.array(from_q, float)
    expected_locked[joint - 1] = lock
    assert np.array_equal(w.locked_q, expected_locked)
    assert w.post_q is not None and w.post_q[joint - 1] == lock
    for k in (1, 2, 3):
        if k != joint:
            lim = robot.healthy_limits(k)
            # Closed-form or L-BFGS-B within the bounds: inside to rounding.
            assert inside_with_slack(w.post_q[k - 1], lim, 1e-12), (k, w.post_q)
    tip = forward_kinematics(robot.links, w.post_q)
    if w.reached:
        # Closed form: reaches the point to rounding (1e-9 of the reach).
        assert np.linalg.norm(tip - point) <= 1e-9 * reach
        assert np.array_equal(w.closest, np.asarray(point, float)) and w.distance == 0.0
        assert "the arm reaches" in w.message
    else:
        assert np.allclose(tip, w.closest, atol=1e-12 * reach)
        assert w.distance > 0 and math.isclose(
            w.distance, float(np.linalg.norm(w.closest - point)), rel_tol=1e-12
        )
        # A dense grid (0.5 degree over a full circle) finds nothing closer; the
        # grid itself is only within reach * step of the optimum, so the slack
        # covers the grid, not our answer.
        assert brute_force_distance(robot, point, joint, lock) >= w.distance - 1e-3 * reach
        assert "closest reachable point" in w.message
    return w


@st.composite
def robots(draw: st.DrawFn) -> Robot:
    links = [draw(LENGTH) for _ in range(3)]
    art, phys = [], []
    for _ in range(3):
        if draw(st.booleans()):
            half = draw(st.floats(20.0, 175.0))
            center = draw(st.floats(-180.0, 180.0))
            phys.append((center - half, center + half))
            a_half = half * draw(st.floats(0.1, 0.9))
            art.append((center - a_half, center + a_half))
        else:
            phys.append(None)
            center = draw(st.floats(-180.0, 180.0))
            half = draw(st.floats(1.0, 180.0))
            art.append((center - half, center + half))
    return Robot.from_degrees(links, art, phys)


@settings(deadline=None, max_examples=40)
@given(
    robot=robots(),
    r=st.floats(0.0, 1.05),
    phi=ANGLE,
    joint=st.sampled_from([1, 2, 3]),
    lock=ANGLE,
    from_q=st.tuples(ANGLE, ANGLE, ANGLE),
)
def test_what_if_properties(robot, r, phi, joint, lock, from_q):
    point = robot.reach * r * np.array([math.cos(phi), math.sin(phi)])
    check_what_if(robot, point, joint, lock, from_q)


def test_what_if_picks_the_branch_nearest_the_pose():
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"])
    point = (2.0, 1.0)
    w_up = what_if(robot, point, 1, 0.1, [0.1, 1.0, -1.0])
    w_down = what_if(robot, point, 1, 0.1, [0.1, -1.0, 1.0])
    assert w_up.reached and w_down.reached
    # The two elbow branches of the 2R sub-chain differ in the sign of q3.
    assert np.sign(w_up.post_q[2]) == -1 and np.sign(w_down.post_q[2]) == 1


FREE = Robot.from_degrees(PAPER["links"], PAPER["artificial"])
# (Physical limits of +-170 degrees on all three joints would do as well, but
# compute_robot takes about 17 s for them; these take 0.3 s and 0.5 s.)
LIMITED = Robot.from_degrees(
    PAPER["links"], PAPER["artificial"], [(-30, 30), (-120, 120), (-160, 160)]
)
LIMITED_MIXED = Robot.from_degrees(
    PAPER["links"], PAPER["artificial"], [(-20, 20), None, (-170, 170)]
)
RNG_ROBOTS = [
    Robot.from_degrees(
        np.random.default_rng(seed).uniform(0.3, 2.0, 3),
        [(-30, 40), (-120, 100), (-160, 150)],
        [(-100, 100), None, (-175, 170)] if seed % 2 else None,
    )
    for seed in range(3)
]


@pytest.mark.parametrize("robot", [FREE, LIMITED, LIMITED_MIXED, *RNG_ROBOTS])
def test_what_if_agrees_with_explain(robot: Robot):
    ws = ftws.compute_robot(robot)
    rng = np.random.default_rng(7)
    seen_out = seen_in = 0
    for point in rng.uniform(-robot.reach, robot.reach, (15, 2)):
        why = ws.explain(point)
        for i in (1, 2, 3):
            verdict = why[f"W{i}"]
            for lo, hi in verdict.uncovered_locks:
                if hi - lo < math.radians(1e-3):
                    continue  # too thin to lock inside robustly
                lock = 0.5 * (lo + hi)
                w = what_if(robot, point, i, lock, [0.0, 0.0, 0.0])
                assert not w.reached and w.distance > 0
                seen_out += 1
            for angle, q in verdict.post_failure_configs:
                w = what_if(robot, point, i, angle, q)
                assert w.reached
                # From the explain configuration itself, what_if stays on it.
                assert np.allclose(wrap_angle(w.post_q - np.array(q)), 0.0, atol=1e-9)
                seen_in += 1
    assert seen_in > 0
    if robot is FREE:
        assert seen_out > 0


def test_what_if_errors():
    robot = FREE
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 0"):
        what_if(robot, (1.0, 0.0), 0, 0.0, [0, 0, 0])
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got True"):
        what_if(robot, (1.0, 0.0), True, 0.0, [0, 0, 0])
    with pytest.raises(ValueError, match="lock must be a finite number, got nan"):
        what_if(robot, (1.0, 0.0), 1, float("nan"), [0, 0, 0])
    with pytest.raises(ValueError, match="lock must be a finite number, got inf"):
        what_if(robot, (1.0, 0.0), 1, math.inf, [0, 0, 0])
    with pytest.raises(ValueError, match=r"point must be finite"):
        what_if(robot, (math.nan, 0.0), 1, 0.0, [0, 0, 0])
    with pytest.raises(ValueError, match=r"from_q must have shape \(3,\)"):
        what_if(robot, (1.0, 0.0), 1, 0.0, [0, 0])
    with pytest.raises(TypeError, match="robot must be a Robot"):
        what_if("robot", (1.0, 0.0), 1, 0.0, [0, 0, 0])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"WhatIf.closest must have shape \(2,\)"):
        WhatIf(1, 0.0, np.zeros(3), None, False, np.zeros(3), 0.0, "")


# -- interpolate, clamp_pose, ik_follow ----------------------------------------------


def test_interpolate_takes_the_short_way():
    path = interpolate([3.0, 0.0, -1.0], [-3.0, 1.0, -1.0], 7)
    assert path.shape == (7, 3)
    assert np.array_equal(path[0], [3.0, 0.0, -1.0])
    assert np.allclose(wrap_angle(path[-1] - np.array([-3.0, 1.0, -1.0])), 0.0, atol=1e-15)
    # Across +-pi: the short way is 2 pi - 6 = 0.283 rad, not 6 rad.
    step = np.diff(path, axis=0)
    assert np.allclose(step[:, 0], (TWO_PI - 6.0) / 6) and np.allclose(step[:, 1], 1 / 6)
    assert np.all(np.abs(path[:, 0]) >= 3.0)
    # Without a crossing the last row is q_to itself.
    assert np.array_equal(interpolate([0.1, 0.2, 0.3], [1.0, -1.0, 2.0], 2)[-1], [1.0, -1.0, 2.0])


def test_interpolate_errors():
    with pytest.raises(ValueError, match="steps must be an integer >= 2, got 1"):
        interpolate([0, 0, 0], [1, 1, 1], 1)
    with pytest.raises(ValueError, match="q_to must be finite"):
        interpolate([0, 0, 0], [1, math.nan, 1], 3)


@settings(deadline=None, max_examples=200)
@given(q=st.tuples(ANGLE, ANGLE, ANGLE), box=st.tuples(intervals(), intervals(), intervals()))
def test_clamp_pose_moves_to_the_nearer_end(q, box):
    out = clamp_pose(q, box)
    assert out.shape == (3,)
    for k, lim in enumerate(box):
        assert in_interval(out[k], lim.lower, lim.span)  # exactly, no slack
        if in_interval(q[k], lim.lower, lim.span):
            assert out[k] == q[k]
        else:
            ends = [lim.lower, lim.upper]
            gaps = [abs(float(wrap_angle(q[k] - e))) for e in ends]
            moved = abs(float(wrap_angle(q[k] - out[k])))
            assert math.isclose(moved, min(gaps), abs_tol=1e-12)


def test_clamp_pose_errors():
    with pytest.raises(ValueError, match="q must be finite"):
        clamp_pose([0.0, math.nan, 0.0], [None] * 3)
    with pytest.raises(ValueError, match=r"q must have shape \(3,\)"):
        clamp_pose([0.0, 0.0], [None] * 3)
    with pytest.raises(ValueError, match=r"limits\[0\] \(joint 1\) must be JointLimits"):
        clamp_pose([0.0, 0.0, 0.0], ["wide", None, None])


def random_inside(rng: np.random.Generator, box) -> np.ndarray:
    return np.array([lim.lower + rng.uniform(0, 1) * lim.span for lim in box])


@pytest.mark.parametrize("seed", range(8))
def test_ik_follow_stays_inside_and_reaches(seed: int):
    rng = np.random.default_rng(seed)
    links = rng.uniform(0.3, 2.0, 3)
    reach = float(links.sum())
    box = []
    for _ in range(3):
        c, w = rng.uniform(-math.pi, math.pi), rng.uniform(0.3, 5.0)
        box.append(JointLimits(c - w / 2, c + w / 2))
    q = random_inside(rng, box)
    for _ in range(12):
        if rng.uniform() < 0.5:
            target = forward_kinematics(links, random_inside(rng, box))  # reachable
            reachable = True
        else:
            target = rng.uniform(-1.1 * reach, 1.1 * reach, 2)
            reachable = bool(preimage(links, target, box))
        start_err = float(np.linalg.norm(forward_kinematics(links, q) - target))
        q_new, ok = ik_follow(links, box, q, target)
        for k, lim in enumerate(box):
            assert in_interval(q_new[k], lim.lower, lim.span)  # exactly, no slack
        err = float(np.linalg.norm(forward_kinematics(links, q_new) - target))
        assert ok == reachable
        if ok:
            assert err <= 1e-6
        else:
            # Monotone damped least squares: never farther than it started.
            assert err <= start_err + 1e-12
        q = q_new


def test_ik_follow_small_drag_moves_little():
    links = (1.0, 2.0, 1.0)
    box = [JointLimits(math.radians(lo), math.radians(hi)) for lo, hi in PAPER["artificial"]]
    q = np.array([0.05, 0.8, -1.2])
    x = forward_kinematics(links, q)
    for _ in range(20):
        x = x + np.array([0.002, 0.001])
        q_new, ok = ik_follow(links, box, q, x)
        assert ok
        # A 0.0022 step of the tip needs about that much joint motion here
        # (far from singular); the nearest pre-image sample alone could jump
        # by up to half a degree, so this checks the local projection.
        assert float(np.linalg.norm(wrap_angle(q_new - q))) < 0.01
        assert np.allclose(forward_kinematics(links, q_new), x, atol=1e-9)
        q = q_new


def test_ik_follow_out_of_reach():
    q, ok = ik_follow((1, 1, 1), [(-1, 1)] * 3, [0.0, 0.5, 0.0], [0.0, -3.5])
    assert not ok and q[0] == -1.0
    start = np.linalg.norm(forward_kinematics((1, 1, 1), [0.0, 0.5, 0.0]) - [0.0, -3.5])
    assert np.linalg.norm(forward_kinematics((1, 1, 1), q) - [0.0, -3.5]) < start


def test_ik_follow_errors():
    with pytest.raises(ValueError, match="target must be finite"):
        ik_follow((1, 1, 1), [None] * 3, [0, 0, 0], [math.nan, 0])
    with pytest.raises(ValueError, match=r"q_current must have shape \(3,\)"):
        ik_follow((1, 1, 1), [None] * 3, [0, 0], [1, 0])
    with pytest.raises(ValueError, match="limits must have 3 entries"):
        ik_follow((1, 1, 1), [None], [0, 0, 0], [1, 0])


def test_single_configuration_manifold_projection_is_covered():
    m = SelfMotionManifold(np.array([[0.5, -0.25, 3.0]]), closed=True)
    got = covered_intervals([m], 3)
    assert len(got) == 1 and math.isclose(got[0][0], math.degrees(3.0), abs_tol=1e-9)
