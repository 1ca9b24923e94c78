"""The exact engine against the independent brute-force reference (ftws.reference).

Tolerances (see tests/_helpers.py for their reasons):
* points farther than 4 * reach * h from every boundary (h: the reference's
  angle spacing) must get the same verdict from the engine and the reference;
* the exact area must match the grid count within perimeter * (cell + band);
* the polygon must match the exact test away from the boundary, and its area
  the exact area within perimeter * max_error (the chords' deviation).
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings

from ftws.robot import Robot

from ._helpers import PAPER, crosscheck, random_robots

PAPER_CASES = {
    "fig1": PAPER["artificial"],
    "fig2a": [(-11, 11), (-100, 100), (-100, 100)],
    "fig2b": [(-11, 11), (-100, 100), (-90, 90)],
}

SETTINGS = dict(
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


@pytest.mark.parametrize("case", sorted(PAPER_CASES))
def test_paper_cases_agree_with_reference(case: str) -> None:
    robot = Robot.from_degrees(PAPER["links"], PAPER_CASES[case])
    assert crosscheck(robot, n=64, samples=1025) == {}


@pytest.mark.parametrize(
    "physical",
    [
        [None, (-170, 170), None],
        [(-60, 60), None, None],
        [(-30, 30), (-120, 120), (-160, 160)],
        [(-170, 170)] * 3,  # a corner trace retraces an arc; a crossing at a curve's end
    ],
)
def test_paper_robot_with_physical_limits_agrees(physical: list) -> None:
    robot = Robot.from_degrees(PAPER["links"], PAPER["artificial"], physical)
    assert crosscheck(robot, n=48) == {}


@settings(max_examples=120, **SETTINGS)
@given(robot=random_robots(physical=False))
def test_random_robots_agree_with_reference(robot: Robot) -> None:
    assert crosscheck(robot) == {}, robot.to_degrees()


@settings(max_examples=100, **SETTINGS)
@given(robot=random_robots(physical=True))
def test_random_robots_with_physical_limits_agree(robot: Robot) -> None:
    assert crosscheck(robot) == {}, robot.to_degrees()
