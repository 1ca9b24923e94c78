"""ftws.whatif: the failure what-if and the end-effector drag (IK inside the limits).

The joint-space cube's geometry is tested in tests/gui/test_cube.py, the
inspector's texts in tests/gui/test_texts.py; the deprecated ``ftws.inspector``
re-exports are checked at the end.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ftws
from ftws.angles import in_interval, wrap_angle
from ftws.kinematics import forward_kinematics
from ftws.robot import JointLimits, Robot
from ftws.selfmotion import SelfMotionManifold, preimage
from ftws.whatif import WhatIf, clamp_pose, ik_follow, interpolate, what_if

from ._helpers import (
    ANGLE,
    LENGTH,
    PAPER,
    TWO_PI,
    inside_with_slack,
    intervals,
)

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


def test_deprecated_inspector_module_re_exports_with_a_warning() -> None:
    import ftws.gui.cube
    import ftws.inspector

    with pytest.warns(DeprecationWarning, match="use ftws.whatif.what_if"):
        assert ftws.inspector.what_if is what_if
    with pytest.warns(DeprecationWarning, match="use ftws.gui.cube.manifold_segments"):
        assert ftws.inspector.manifold_segments is ftws.gui.cube.manifold_segments
    # The two degree interfaces keep speaking degrees there.
    m = SelfMotionManifold([[3.0, 0.0, 0.0], [3.5, 0.0, 0.0]], closed=False)
    with pytest.warns(DeprecationWarning, match="ftws.gui.cube.covered_intervals"):
        old = ftws.inspector.covered_intervals([m], 1)
    new = ftws.gui.cube.covered_intervals([m], 1)
    assert old == [(math.degrees(a), math.degrees(b)) for a, b in new]
    with pytest.warns(DeprecationWarning, match="ftws.gui.inspector_texts.projection_bars_html"):
        html = ftws.inspector.projection_bars_html(
            [(-11, 11), (-100, 100), (-150, 150)], [[], [], []], [[], [], [(-150, -97.3)]], (3,)
        )
    assert "q3: A3 uncovered in [-150.0, -97.3]°" in html
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        ftws.inspector.nothing  # noqa: B018
