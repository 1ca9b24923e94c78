"""Membership tests: hand-derived points, closed-form breakpoints, the quantifiers of W0 and W_i."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ftws.angles import JointLimits
from ftws.membership import (
    in_w0,
    in_wi,
    lock_angle_report,
    locked_feasible,
    region_contains,
)
from ftws.names import locked_joint
from ftws.robot import Robot

from ._helpers import PAPER

FREE = [(-180, 180)] * 3


@pytest.mark.parametrize(
    ("links", "inside", "outside"),
    [
        # A free 3R reaches the annulus between max(0, 2 max(l) - sum(l)) and sum(l).
        ((1, 1, 1), [(0.0, 0.0), (2.9, 0.0), (0.0, -1.5)], [(3.1, 0.0), (-2.2, 2.2)]),
        ((3, 1, 1), [(1.5, 0.0), (0.0, 4.9)], [(0.5, 0.0), (0.0, 0.99), (5.01, 0.0)]),
    ],
)
def test_free_robot_reaches_its_annulus(links, inside, outside) -> None:
    robot = Robot.from_degrees(links, FREE)
    assert in_w0(robot, inside).all()
    assert not in_w0(robot, outside).any()


def test_straight_arm_reaches_only_near_full_stretch() -> None:
    robot = Robot.from_degrees((1, 1, 1), [(-10, 10)] * 3)
    # At (2.99, 0) the arm bends a little inside the limits; (2.9, 0) needs more bend
    # than +-10 degrees per joint allows (the docstring's hand-derived pair).
    assert in_w0(robot, [[2.99, 0.0], [2.9, 0.0]]).tolist() == [True, False]


def test_w3_breakpoints_are_the_closed_form_lock_angles() -> None:
    """Joint 3 locked at theta: the 2R (l1, |t|) with |t| = |2 + e(theta)| reaches r = 3 iff
    1 + |t| >= 3, that is cos(theta) >= -1/4: the breakpoints are +-acos(-1/4)."""
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"])
    spans, configs = lock_angle_report(robot, "W3", [3.0, 0.0])
    edge = math.acos(-0.25)
    assert [ok for _, _, ok in spans] == [False, True, False]
    ends = [b for _, b, _ in spans[:-1]]
    # Roots of cos(theta - phi) = c in closed form: exact to rounding.
    assert ends == pytest.approx([-edge, edge], abs=1e-12)
    assert spans[0][0] == pytest.approx(math.radians(-150), abs=1e-15)
    assert spans[-1][1] == pytest.approx(math.radians(150), abs=1e-14)
    # The covered stretch comes with a configuration that reaches the point.
    assert len(configs[0]) == 0 and len(configs[1]) == 3


@pytest.mark.parametrize("region", ["W0", "W1", "W2", "W3"])
@pytest.mark.parametrize("physical", [None, [(-60, 60), (-170, 170), None], [(-170, 170)] * 3])
def test_reachability_changes_only_at_breakpoints(region: str, physical) -> None:
    """Dense samples of the held angle agree with the interval verdicts between breakpoints."""
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], physical)
    held = 1 if region == "W0" else locked_joint(region)
    ranges = robot.artificial if region == "W0" else robot.ranges_locked(held)
    rng = np.random.default_rng(11)
    for point in rng.uniform(-robot.reach, robot.reach, (12, 2)):
        spans, _ = lock_angle_report(robot, region, point)
        lim = robot.artificial[held - 1]
        theta = lim.lower + np.linspace(0.0, lim.span, 4001)
        ok = locked_feasible(robot.links, point[None], held, theta[None], ranges)[0]
        for lo, hi, good in spans:
            # Away from the ends (1e-9 rad: rounding of the closed-form roots) every
            # sampled angle gets the interval's verdict.
            inner = (theta > lo + 1e-9) & (theta < hi - 1e-9)
            assert np.all(ok[inner] == good), (point, lo, hi, good)


@pytest.mark.parametrize("region", ["W0", "W1", "W2", "W3"])
def test_many_points_at_once_agree_with_each_point_alone(region: str) -> None:
    """Enough points for the two-pass test (widest sub-interval first) give each one's verdict.

    One point alone takes its samples in one pass (``lock_angle_report``:
    some interval good for W0, every interval good for W_i).
    """
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], [(-170, 170)] * 3)
    rng = np.random.default_rng(12)
    points = rng.uniform(-robot.reach, robot.reach, (1500, 2))
    together = region_contains(robot, region, points)
    alone = []
    for point in points[:300]:
        verdicts = [good for _, _, good in lock_angle_report(robot, region, point)[0]]
        alone.append(any(verdicts) if region == "W0" else all(verdicts))
    assert together[:300].tolist() == alone
    assert 0 < together.sum() < len(points)  # both verdicts occur


def test_every_versus_some_lock_angle() -> None:
    """W0 needs some q1, W1 every lock angle: a free 1-1-1 arm shows the difference."""
    robot = Robot.from_degrees((1, 1, 1), FREE)
    # W1 = intersection over theta of the annuli |x - e(theta)| in [0, 2]: the unit disc.
    assert in_w0(robot, [[1.5, 0.0]]).tolist() == [True]
    assert in_wi(robot, 1, [[1.5, 0.0], [0.99, 0.0], [0.0, 0.0]]).tolist() == [False, True, True]


def test_a_narrow_window_of_failing_lock_angles_far_from_the_boundary() -> None:
    """W1 of a hypothesis robot: a point 0.58 from W1's boundary fails for 0.14 deg of A1.

    Joint 1 locks at theta; joint 3 turns freely, joint 2 within B2 =
    [-6.375, 278.375] deg, a gap (-81.625, -6.375) deg. The healthy 2R's two
    elbow solutions differ by nearly the gap's width, so both fall in it only
    for a narrow window of theta, here around 16.9 deg (derived by hand below).
    The brute force's 513 lock angles (0.1426 deg apart) step over it.
    """
    robot = Robot.from_degrees(
        [1, 1.01953125, 0.62109375],
        [(-36.5, 36.5), (-6.375, 278.375), (0, 360)],
        [None, (-6.375, 278.375), None],
        failures=(),
    )
    point = np.array([1.69936996, -0.08944052])
    l1, l2, l3 = robot.links
    theta = math.radians(16.9)
    rel = point - l1 * np.array([math.cos(theta), math.sin(theta)])
    cos3 = (rel @ rel - l2 * l2 - l3 * l3) / (2 * l2 * l3)
    for q3 in (math.acos(cos3), -math.acos(cos3)):
        q2 = (
            math.atan2(rel[1], rel[0])
            - theta
            - math.atan2(l3 * math.sin(q3), l2 + l3 * math.cos(q3))
        )
        assert -81.625 < math.degrees(q2) < -6.375  # in B2's gap: this elbow is not allowed
    assert not in_wi(robot, 1, point[None])[0]
    spans, _ = lock_angle_report(robot, "W1", point)
    ((lo, hi),) = [(a, b) for a, b, ok in spans if not ok]
    assert lo < theta < hi and math.degrees(hi - lo) < 73.0 / 512


def test_lock_range_of_one_angle_is_that_angle() -> None:
    """A_i of a single angle: W_i is what the arm reaches with joint i locked there."""
    robot = Robot.from_degrees(PAPER["links"], [(-11, 11), (-100, 100), (40, 40)])
    pts = np.random.default_rng(5).uniform(-4.0, 4.0, (200, 2))
    theta = np.full((len(pts), 1), math.radians(40))
    full = [JointLimits.full()] * 3
    expected = locked_feasible(robot.links, pts, 3, theta, full)[:, 0]
    assert np.array_equal(in_wi(robot, 3, pts), expected)


def test_full_circle_lock_range_has_no_ends() -> None:
    """A3 the full circle: W3 of (1, 2, 1) is the annulus |x| in [2, 2] - empty interior."""
    robot = Robot.from_degrees(PAPER["links"], [(-11, 11), (-100, 100), (-180, 180)])
    # |t| = |2 + e(theta)| runs over [1, 3]: every r must lie in [|1 - |t||, 1 + |t|] for
    # all |t|, i.e. r in [2, 2].
    assert not in_wi(robot, 3, [[1.9, 0.0], [2.1, 0.0], [0.5, 0.5]]).any()
    spans, _ = lock_angle_report(robot, "W3", [2.5, 0.0])
    assert spans[0][0] == pytest.approx(-math.pi) and spans[-1][1] == pytest.approx(math.pi)


def test_region_contains_and_its_errors() -> None:
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], failures=(3,))
    pts = np.random.default_rng(9).uniform(-4.0, 4.0, (300, 2))
    wf = region_contains(robot, "WF", pts)
    assert np.array_equal(wf, in_w0(robot, pts) & in_wi(robot, 3, pts))
    assert region_contains(robot, "W1", np.zeros((0, 2))).shape == (0,)
    with pytest.raises(ValueError, match="region name must be one of"):
        region_contains(robot, "W4", pts)
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 0"):
        in_wi(robot, 0, pts)
    with pytest.raises(ValueError, match="lock_angle_report takes W0, W1, W2 or W3"):
        lock_angle_report(robot, "WF", (0.0, 0.0))
