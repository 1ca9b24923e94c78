"""Paths after a failure (issue 11, item 3): exact analysis vs hand results and brute force."""

from __future__ import annotations

import dataclasses
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import ftws
from ftws.angles import JointLimits
from ftws.membership import in_wi
from ftws.reference import reference_path
from ftws.robot import Robot
from ftws.taskpaths import branch_stretches, path_after_failure

from ._helpers import random_robots

# A path inside WF, point by point, that breaks after joint 3 locks (constructed).
# L = [1, 1, 1], B1 = [-60, 60] deg, joint 3 fails with A3 = [20, 55] deg. With q3
# locked at theta the healthy joints are a 2R arm at the base with links l1 = 1 and
# |t| = |l2 + l3 e(theta)|. On the circle |x| = rho its two elbow branches have
# q1 = psi - beta and q1 = psi + beta (psi the polar angle of x), where
# cos(beta) = (l1^2 + rho^2 - |t|^2) / (2 l1 rho) grows with |t|, so falls with theta.
# The path runs on that circle from psi = 35 to psi = -50 deg. Branch 0 needs
# -50 - beta >= -60 (beta <= 10); branch 1 needs 35 + beta <= 60 (beta <= 25). So
# the path breaks exactly when beta > 25 deg, and rho is chosen for beta = 25 at
# theta = 40 deg: the failing lock angles are (20, 40) deg. Pointwise every point
# keeps one branch inside B1 (|psi -+ beta| <= 60 for one sign), so it is in W3.
BREAKING = Robot.from_degrees(
    (1.0, 1.0, 1.0), [(-60, 60), (-150, 150), (20, 55)], [(-60, 60), None, None], failures=[3]
)
_T2 = 2.0 + 2.0 * math.cos(math.radians(40.0))  # |t|^2 at theta = 40 deg
_CB = math.cos(math.radians(25.0))
RHO = _CB + math.sqrt(_CB * _CB + _T2 - 1.0)  # root of rho^2 - 2 rho cos(beta) + 1 - |t|^2
_PSI = np.radians(np.linspace(35.0, -50.0, 18))
BREAKING_PATH = RHO * np.stack([np.cos(_PSI), np.sin(_PSI)], axis=1)


def densify(path: np.ndarray, per_segment: int) -> np.ndarray:
    """The path's vertices and ``per_segment - 1`` evenly spaced points inside each segment."""
    u = np.arange(per_segment)[:, None] / per_segment
    inner = [a + u * (b - a) for a, b in zip(path[:-1], path[1:])]
    return np.concatenate([*inner, path[-1:]])


def followable(verdict: ftws.PathVerdict, theta: np.ndarray) -> np.ndarray:
    """The exact verdict at each lock angle: outside every failing interval."""
    ok = np.ones(len(theta), dtype=bool)
    for b in verdict.breaks:
        lo, hi = b.lock_range
        ok &= ~(np.mod(theta - lo, 2 * math.pi) < hi - lo)
    return ok


def far_from_ends(verdict: ftws.PathVerdict, theta: np.ndarray, margin: float) -> np.ndarray:
    ends = np.array([a for b in verdict.breaks for a in b.lock_range])
    if len(ends) == 0:
        return np.ones(len(theta), dtype=bool)
    gap = np.abs(np.angle(np.exp(1j * (theta[:, None] - ends[None]))))
    return np.min(gap, axis=1) > margin


def random_robot(rng: np.random.Generator, physical: bool) -> Robot:
    links = rng.uniform(0.4, 1.6, 3)
    art, phys = [], []
    for _ in range(3):
        if physical and rng.random() < 0.7:
            width, centre = rng.uniform(60, 340), rng.uniform(-180, 180)
            b = (centre - width / 2, centre + width / 2)
            a_width = width * rng.uniform(0.05, 0.6)
            start = b[0] + rng.uniform(0, 1) * (width - a_width)
            art.append((start, start + a_width))
            phys.append(b)
        else:
            width, centre = rng.uniform(5, 200), rng.uniform(-180, 180)
            art.append((centre - width / 2, centre + width / 2))
            phys.append(None)
    return Robot.from_degrees(links, art, phys if physical else None)


def random_path(rng: np.random.Generator, robot: Robot) -> np.ndarray:
    n = int(rng.integers(2, 7))
    start = rng.uniform(-0.7, 0.7, 2) * robot.reach
    steps = rng.normal(0.0, 0.25 * robot.reach, (n - 1, 2))
    return np.concatenate([start[None], start + np.cumsum(steps, axis=0)])


# -- the constructed path ------------------------------------------------------------


def test_breaking_path_is_in_wf_pointwise() -> None:
    ws = ftws.compute_robot(BREAKING)
    dense = densify(BREAKING_PATH, 100)
    assert ws.contains("WF", dense).all()  # the exact test at 1700 points along the path
    # and the polygon, shrunk by its chord error, holds the whole polyline
    inner = ws.geometry("WF").buffer(-ws.max_error)
    assert shapely.LineString(BREAKING_PATH).within(inner)


def test_breaking_path_fails_for_the_hand_derived_lock_angles() -> None:
    (verdict,) = path_after_failure(BREAKING, BREAKING_PATH)
    assert verdict.joint == 3 and not verdict.ok and len(verdict.breaks) == 1
    brk = verdict.breaks[0]
    lo, hi = np.degrees(brk.lock_range)
    # 20 deg is A3's lower limit; 40 deg is the closed-form event "first vertex on the
    # circle q1 = 60 deg": equal to rounding (1e-9 deg).
    assert lo == pytest.approx(20.0, abs=1e-9)
    assert hi == pytest.approx(40.0, abs=1e-9)
    assert lo < math.degrees(brk.lock_angle) < hi
    # Branch 1 (q1 = psi + beta) is past 60 deg from the first vertex on; branch 0
    # (q1 = psi - beta) follows the path until q1 = -60, i.e. psi = beta - 60.
    assert brk.stretches[1][0][0] == 0.0
    assert brk.branch == 0 and "joint 1" in brk.cause
    assert brk.s == brk.stretches[0][0][0] > 0.0
    t = math.sqrt(2 + 2 * math.cos(brk.lock_angle))
    beta = math.acos((1 + RHO * RHO - t * t) / (2 * RHO))
    psi = math.atan2(brk.point[1], brk.point[0])
    # on a chord the radius dips below rho by at most the sagitta rho (1 - cos 2.5 deg)
    # = 0.0026, which moves beta by under 0.3 deg
    assert math.degrees(psi) == pytest.approx(math.degrees(beta) - 60.0, abs=0.3)
    assert np.hypot(*brk.point) == pytest.approx(RHO, abs=RHO * (1 - math.cos(math.radians(2.5))))


def test_breaking_path_agrees_with_the_brute_force_trace() -> None:
    (verdict,) = path_after_failure(BREAKING, BREAKING_PATH)
    spacing = 2e-3
    theta, ok, _ = reference_path(BREAKING, BREAKING_PATH, 3, samples=241, spacing=spacing)
    # Sampled lock angles next to an end of a failing interval may see a break too
    # short for the path samples: compare two lock-angle steps away from the ends.
    far = far_from_ends(verdict, theta, 2 * (theta[1] - theta[0]))
    assert far.sum() > 200
    assert np.array_equal(ok[far], followable(verdict, theta)[far])
    # Where the motion breaks: the trace locked at the same angle dies at the first
    # path sample past the exact break, so within one sample spacing after it.
    brk = verdict.breaks[0]
    locked = dataclasses.replace(_locked_at(BREAKING, 3, brk.lock_angle), failures=(3,))
    _, ok1, at = reference_path(locked, BREAKING_PATH, 3, samples=1, spacing=spacing)
    assert not ok1[0]
    assert at[0] - spacing - 1e-12 <= brk.s <= at[0] + 1e-12


def test_reversed_path_fails_for_the_same_lock_angles() -> None:
    # The whole path is asked of one branch, so the direction does not matter.
    (forward,) = path_after_failure(BREAKING, BREAKING_PATH)
    (backward,) = path_after_failure(BREAKING, BREAKING_PATH[::-1])
    np.testing.assert_allclose(
        [b.lock_range for b in backward.breaks], [b.lock_range for b in forward.breaks], atol=1e-12
    )


def test_check_task_reports_the_break() -> None:
    ws = ftws.compute_robot(BREAKING)
    report = ws.check_task(ftws.Task(path=BREAKING_PATH))
    assert report.inside and not report.ok
    (verdict,) = report.after_failure
    assert verdict.joint == 3 and len(verdict.breaks) == 1
    assert report.margin > 0
    assert "breaks" in report.describe()
    assert not ws.check_task(ftws.Task(path=BREAKING_PATH), after_failure=False).after_failure


def test_a_segment_through_the_hole_breaks_at_the_tangency() -> None:
    # Joint 1 locks at theta: the 2R (l2, l3) = (2, 0.8) based at e(theta) reaches the
    # annulus of radii 1.2 and 2.8 about it. The segment y = 1.3, x in [-0.5, 2.3] has
    # both ends in that annulus for every theta in A1 = [-20, 20] deg, but its middle
    # enters the hole once the distance 1.3 - sin(theta) drops below 1.2: only the
    # event "segment tangent to the hole" (sin(theta) = 0.1) finds that.
    robot = Robot.from_degrees((1.0, 2.0, 0.8), [(-20, 20), (-180, 180), (-180, 180)])
    segment = np.array([[-0.5, 1.3], [2.3, 1.3]])
    (verdict,) = path_after_failure(robot, segment, [1])
    assert len(verdict.breaks) == 1
    lo, hi = verdict.breaks[0].lock_range
    assert lo == pytest.approx(math.asin(0.1), abs=1e-12)  # the closed-form tangency
    assert hi == pytest.approx(math.radians(20.0), abs=1e-12)
    # At 10 deg the unusable stretch is the hole's chord: x = cos(theta) +- w.
    theta = math.radians(10.0)
    half = math.sqrt(1.2**2 - (1.3 - math.sin(theta)) ** 2)
    x0, x1 = math.cos(theta) - half, math.cos(theta) + half
    for stretches in branch_stretches(robot, segment, 1, theta):
        ((s0, s1),) = stretches
        assert (s0 - 0.5, s1 - 0.5) == pytest.approx((x0, x1), abs=1e-12)


# -- random robots ---------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1])
def test_random_paths_with_physical_limits_agree_with_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    nontrivial = 0
    for _ in range(5):
        robot = random_robot(rng, physical=True)
        for joint in (1, 2, 3):
            path = random_path(rng, robot)
            (verdict,) = path_after_failure(robot, path, [joint])
            theta, ok, _ = reference_path(
                robot, path, joint, samples=181, spacing=robot.reach / 400
            )
            exact = followable(verdict, theta)
            # Two lock-angle steps from an end of a failing interval the break is
            # longer than the path samples' spacing (vertices are always sampled).
            far = far_from_ends(verdict, theta, 2 * (theta[1] - theta[0]))
            assert np.array_equal(ok[far], exact[far]), (robot, joint, path.tolist())
            nontrivial += bool(0 < exact.sum() < len(exact))
            if verdict.ok:
                # Followable after every lock angle implies reachable: the path is in W_i.
                assert in_wi(robot, joint, densify(path, 50)).all()
    assert nontrivial >= 5  # the comparison is not only "all fail" or "all pass"


def test_without_physical_limits_it_is_the_pointwise_check() -> None:
    # Without physical limits both branches are usable wherever the 2R reaches, so
    # the path survives joint i exactly when it lies in W_i: "ok" implies every
    # point of the path is in W_i, and every break has a witness, the middle of
    # the first unusable stretch, that is not in W_i (the exact point test).
    rng = np.random.default_rng(7)
    outcomes = set()
    for _ in range(12):
        robot = random_robot(rng, physical=False)
        path = random_path(rng, robot)
        for verdict in path_after_failure(robot, path, [1, 2, 3]):
            outcomes.add(verdict.ok)
            if verdict.ok:
                assert in_wi(robot, verdict.joint, densify(path, 200)).all()
            for brk in verdict.breaks:
                assert brk.stretches[0] == brk.stretches[1]  # both are out of reach
                assert brk.cause.startswith("out of reach")
                s0, s1 = brk.stretches[0][0]
                witness = _point_at(path, 0.5 * (s0 + s1))
                assert not in_wi(robot, verdict.joint, [witness])[0]
    assert outcomes == {True, False}


def _point_at(path: np.ndarray, s: float) -> np.ndarray:
    seg = np.hypot(*np.diff(path, axis=0).T)
    start = np.concatenate([[0.0], np.cumsum(seg)])
    k = min(int(np.searchsorted(start, s, side="right")) - 1, len(seg) - 1)
    return path[k] + (path[k + 1] - path[k]) * (s - start[k]) / seg[k]


def _locked_at(robot: Robot, joint: int, theta: float) -> Robot:
    """The same robot with A_joint shrunk to the one angle theta (radians)."""
    art = list(robot.artificial)
    art[joint - 1] = JointLimits(theta, theta)
    return dataclasses.replace(robot, artificial=(art[0], art[1], art[2]))


@settings(deadline=None, max_examples=20)  # 400 passed once locally
@given(
    robot=random_robots(physical=True),
    ends=st.lists(st.floats(-1.0, 1.0, allow_nan=False), min_size=6, max_size=6),
)
def test_every_break_is_confirmed_by_the_brute_force(robot: Robot, ends: list[float]) -> None:
    # Degenerate robots included (equal links, l2 = l3, full circles, tiny ranges).
    path = 0.8 * robot.reach * np.array(ends).reshape(3, 2)
    if np.min(np.hypot(*np.diff(path, axis=0).T)) < 1e-3 * robot.reach:
        return
    spacing = float(np.hypot(*np.diff(path, axis=0).T).sum()) / 2000
    for verdict in path_after_failure(robot, path, [1, 2, 3]):
        if verdict.ok:  # followable at every lock angle, so reachable: in W_i
            assert in_wi(robot, verdict.joint, densify(path, 100)).all()
            continue
        brk = verdict.breaks[0]
        assert all(brk.stretches)  # both branches fail somewhere at the break's angle
        # The brute force locked at the same angle sees the path break, unless a
        # branch's unusable stretches are all shorter than its path samples' spacing.
        if min(max(b - a for a, b in st_) for st_ in brk.stretches) > 2 * spacing:
            locked = _locked_at(robot, verdict.joint, brk.lock_angle)
            _, ok, _ = reference_path(locked, path, verdict.joint, samples=1, spacing=spacing)
            assert not ok[0]


# -- lock ranges: a single angle, the full circle --------------------------------------


def test_single_lock_angle() -> None:
    robot = Robot.from_degrees([1, 1, 1], [(0, 0)] * 3, failures=[1])
    (bad,) = path_after_failure(robot, [[1.5, 0.0], [3.5, 0.0]])
    assert [b.lock_range for b in bad.breaks] == [(0.0, 0.0)]
    (good,) = path_after_failure(robot, [[1.5, 0.0], [2.5, 0.0]])
    assert good.ok


def test_full_circle_joins_the_break_across_the_lower_limit() -> None:
    # Joint 3 turns freely: with it locked near 180 deg the arm is too short for
    # the path (|t| = 2 cos(theta / 2)), and that stretch of lock angles crosses the
    # lower limit -180: one break, not two.
    robot = Robot.from_degrees(
        (1, 1, 1), [(-60, 60), (-150, 150), (-180, 180)], [(-60, 60), None, None], failures=[3]
    )
    (verdict,) = path_after_failure(robot, BREAKING_PATH)
    around = [
        b
        for b in verdict.breaks
        if np.mod(math.pi - b.lock_range[0], 2 * math.pi) < (b.lock_range[1] - b.lock_range[0])
    ]
    assert len(around) == 1
    lo, hi = around[0].lock_range
    assert lo < math.pi < hi  # from below 180 deg to past it
    # the reach alone ends it where 1 + 2 cos(theta / 2) = RHO at the vertices
    edge = 2 * math.acos((RHO - 1) / 2)
    assert hi - 2 * math.pi == pytest.approx(-edge, abs=1e-9)
    assert lo == pytest.approx(edge, abs=1e-9)
    # and around 0 the limit B1 breaks it as on A3 = [20, 55]: beta > 25 deg for |theta| < 40
    middle = [np.degrees(b.lock_range) for b in verdict.breaks if b is not around[0]]
    np.testing.assert_allclose(middle, [[-40.0, 40.0]], atol=1e-9)


# -- branch stretches and bad input ----------------------------------------------------


def test_branch_stretches_none_when_followable() -> None:
    theta = math.radians(50.0)  # outside the failing (20, 40) deg
    assert branch_stretches(BREAKING, BREAKING_PATH, 3, theta)[1] == ()


@pytest.mark.parametrize(
    ("path", "match"),
    [
        ([[0.0, 0.0]], "at least two distinct vertices"),
        ([[1.0, 1.0], [1.0, 1.0]], "at least two distinct vertices"),
        ([[0.0, 0.0], [np.nan, 1.0]], "path coordinates must be finite"),
        ([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]], r"shape \(N, 2\)"),
        ("abc", "path must be an"),
    ],
)
def test_bad_paths_are_refused(path: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        path_after_failure(BREAKING, path)  # type: ignore[arg-type]


def test_bad_joint_and_angle_are_refused() -> None:
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 4"):
        path_after_failure(BREAKING, BREAKING_PATH, [4])
    with pytest.raises(ValueError, match="theta must be a finite angle"):
        branch_stretches(BREAKING, BREAKING_PATH, 3, math.inf)


def test_the_docs_figure_script_draws_the_breaking_path(tmp_path: Path) -> None:
    script = Path(__file__).resolve().parents[1] / "docs" / "tasks_figure.py"
    spec = importlib.util.spec_from_file_location("tasks_figure", script)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    np.testing.assert_array_equal(module.PATH, BREAKING_PATH)  # the same constructed case
    out = module.main(tmp_path)
    png = (tmp_path / "tasks_path_after_failure.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    assert out["inside"] and not out["ok"]
    (joint3,) = out["breaks"]
    np.testing.assert_allclose(joint3["breaks"][0]["lock_range_deg"], [20.0, 40.0], atol=1e-9)
