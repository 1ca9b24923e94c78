"""Workspace.explain: verdicts agree with contains, and their evidence checks out."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ftws
from ftws.angles import in_interval
from ftws.reference import reference_contains
from ftws.robot import Robot

from ._helpers import PAPER

ROBOTS = [
    Robot.from_degrees(PAPER["links"], PAPER["artificial"]),
    Robot.from_degrees(PAPER["links"], PAPER["artificial"], [(-30, 30), (-120, 120), (-160, 160)]),
]


@pytest.mark.parametrize("robot", ROBOTS, ids=["free", "physical"])
def test_explain_agrees_and_its_evidence_holds(robot: Robot) -> None:
    ws = ftws.compute_robot(robot)
    rng = np.random.default_rng(3)
    points = rng.uniform(-robot.reach, robot.reach, (40, 2))
    for point in points:
        why = ws.explain(point)
        for name in ftws.REGION_NAMES:
            assert why[name].member == bool(ws.contains(name, [point])[0]), name
        w0 = why["W0"]
        if w0.member:
            q = np.array(w0.configuration)
            # A closed-form configuration: reaches the point to rounding (1e-9 of the reach).
            assert np.allclose(ftws.forward_kinematics(robot.links, q), point, atol=1e-9)
            for j, lim in enumerate(robot.artificial):
                assert in_interval(q[j], lim.lower - 1e-12, lim.span + 2e-12)
        for i in (1, 2, 3):
            verdict = why[f"W{i}"]
            assert verdict.member == (verdict.uncovered_locks == ())
            for angle, q in verdict.post_failure_configs:
                q = np.array(q)
                assert q[i - 1] == angle  # the lock angle is the configuration's, in radians
                assert np.allclose(ftws.forward_kinematics(robot.links, q), point, atol=1e-9)
                for j in (1, 2, 3):
                    if j != i:
                        lim = robot.healthy_limits(j)
                        assert in_interval(q[j - 1], lim.lower - 1e-12, lim.span + 2e-12)
            for lo, hi in verdict.uncovered_locks:
                if hi - lo < math.radians(1e-3):
                    continue  # too thin to lock inside robustly
                # Lock joint i in the middle of the uncovered stretch: the independent
                # reference (an A_i of one angle) must find the point out of reach.
                mid = math.degrees(0.5 * (lo + hi))
                art = [
                    (mid, mid) if j == i else (math.degrees(a.lower), math.degrees(a.upper))
                    for j, a in zip((1, 2, 3), robot.artificial)
                ]
                phys = [
                    None if b is None else (math.degrees(b.lower), math.degrees(b.upper))
                    for b in robot.physical
                ]
                locked = Robot.from_degrees(robot.links, art, phys)
                assert not reference_contains(locked, [point], samples=2)[f"W{i}"][0]
        if not why["WF"].member:
            assert "not in" in why["WF"].reason


def test_explain_rejects_bad_points() -> None:
    ws = ftws.compute(**PAPER)
    with pytest.raises(ValueError, match="point must be two finite numbers"):
        ws.explain((float("nan"), 0.0))


def test_deprecated_degree_fields_still_read() -> None:
    """``uncovered`` and ``post_failure`` (degrees) stay readable, with a DeprecationWarning."""
    why = ftws.compute(**PAPER).explain((3.0, 0.0))["W3"]
    with pytest.warns(DeprecationWarning, match="uncovered_locks"):
        old = why.uncovered
    assert old == tuple((math.degrees(a), math.degrees(b)) for a, b in why.uncovered_locks)
    with pytest.warns(DeprecationWarning, match="post_failure_configs"):
        post = why.post_failure
    assert post == tuple((math.degrees(a), q) for a, q in why.post_failure_configs)
