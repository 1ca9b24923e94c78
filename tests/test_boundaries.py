"""The paper's candidate families: each curve is the image of configurations in the right box."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ftws.angles import in_interval
from ftws.boundaries import candidates
from ftws.curves import Arc, ParamCurve
from ftws.kinematics import forward_kinematics
from ftws.names import POST_FAILURE, locked_joint
from ftws.robot import Robot

from ._helpers import PAPER

ROBOTS = {
    "paper": Robot.from_degrees(**PAPER),
    "paper, B everywhere": Robot.from_degrees(**PAPER, physical=[(-170, 170)] * 3),
    "mixed": Robot.from_degrees(
        (0.7, 1.3, 0.9), [(170, 190), (-40, 60), (-120, 10)], [(100, 260), None, (-150, 150)]
    ),
    "equal links": Robot.from_degrees((1, 1, 1), [(-30, 30), (-100, 100), (-150, 150)]),
}


def _box(robot: Robot, region: str):
    return robot.artificial if region == "W0" else robot.ranges_locked(locked_joint(region))


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("region", ["W0", *POST_FAILURE])
def test_candidates_are_images_of_configurations_in_the_box(name: str, region: str) -> None:
    robot = ROBOTS[name]
    curves = candidates(robot, region)
    assert curves, "every region has candidates here"
    box = _box(robot, region)
    for c in curves:
        assert c.family.startswith(f"{region}:")
        t = np.linspace(c.t0, c.t1, 17)
        q = c.joints(t)
        keep = np.all(np.isfinite(q), axis=1)
        assert keep.any()
        # The curve is f(q(t)): forward kinematics of its joints gives its points
        # (to rounding, 1e-12 of the reach).
        assert np.allclose(
            forward_kinematics(robot.links, q[keep]), c.point(t[keep]), atol=1e-12 * robot.reach
        )
        # ... and every configuration lies in the family's box: C_A for W0, A_i and
        # the other joints' physical ranges for W_i (1e-9 rad: the range ends).
        for j, lim in enumerate(box):
            assert np.all(in_interval(q[keep, j], lim.lower - 1e-9, lim.span + 2e-9)), (c.family, j)


@pytest.mark.parametrize("region", ["W2", "W3"])
def test_without_physical_limits_w2_and_w3_candidates_are_circles_about_the_base(
    region: str,
) -> None:
    """MATH.md: with no physical limits W2 and W3 are annuli about the base."""
    curves = candidates(ROBOTS["paper"], region)
    for c in curves:
        assert isinstance(c, Arc)
        assert math.hypot(*c.center) <= 1e-12


def test_w0_of_the_paper_has_only_arcs_and_w_i_with_joint_1_limits_have_curves() -> None:
    """The non-circular families need a physical limit on joint 1 (or corner traces)."""
    assert all(isinstance(c, Arc) for c in candidates(ROBOTS["paper"], "W0"))
    limited = candidates(ROBOTS["mixed"], "W2") + candidates(ROBOTS["mixed"], "W3")
    assert any(isinstance(c, ParamCurve) for c in limited)
