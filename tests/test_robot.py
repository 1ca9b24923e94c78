"""Input validation: every bad value gets a ValueError naming the field and the value."""

from __future__ import annotations

import math

import pytest

import ftws
from ftws.robot import Design, JointLimits, Robot

from ._helpers import PAPER

GOOD_ART = PAPER["artificial"]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(links=(1, float("nan"), 1)), r"links\[1\] \(l2\) must be a finite number, got nan"),
        (dict(links=(1, 2, float("inf"))), r"links\[2\] \(l3\) must be a finite number, got inf"),
        (dict(links=(1, -2, 1)), r"links\[1\] \(l2\) must be positive, got -2.0"),
        (dict(links=(0, 2, 1)), r"links\[0\] \(l1\) must be positive, got 0.0"),
        (dict(links=(1, 2)), r"links must have 3 entries \(one per joint\), got 2"),
        (
            dict(artificial=[(-11, 11), (100, -100), (-150, 150)]),
            r"artificial\[1\] \(joint 2\): lo must be <= hi, got lo=100.0, hi=-100.0",
        ),
        (
            dict(artificial=[(-11, 11), (-100, 100), (-200, 200)]),
            r"artificial\[2\] \(joint 3\): a joint range spans at most 360 degrees",
        ),
        (
            dict(artificial=[(-11, float("nan")), (-100, 100), (-150, 150)]),
            r"artificial\[0\] \(joint 1\) hi must be a finite number, got nan",
        ),
        (dict(artificial=[(-11, 11), (-100, 100)]), r"artificial must have 3 entries"),
        (
            dict(artificial=[(-11, 11, 3), (-100, 100), (1, 2)]),
            r"artificial\[0\] \(joint 1\) must be a pair",
        ),
        (
            dict(physical=[None, (-90, 90), None]),
            r"artificial\[1\] \(joint 2\) = \(-100, 100\) deg must lie inside "
            r"physical\[1\] = \(-90, 90\)",
        ),
        (
            dict(physical=[(10, 5), None, None]),
            r"physical\[0\] \(joint 1\): lo must be <= hi, got lo=10.0, hi=5.0",
        ),
        (dict(physical=[None, None]), r"physical must have 3 entries"),
        (dict(failures=(1, 4)), r"failures: unknown joint 4; valid joints are 1, 2, 3"),
        (dict(failures=(0,)), r"failures: unknown joint 0"),
        (dict(failures=("2",)), r"failures: unknown joint '2'"),
    ],
)
def test_bad_input_names_field_and_value(kwargs: dict, match: str) -> None:
    args = dict(PAPER, **kwargs)
    with pytest.raises(ValueError, match=match):
        ftws.compute(**args)


def test_non_number_is_a_type_error() -> None:
    with pytest.raises(TypeError, match=r"links\[0\] \(l1\) must be a number, got 'a'"):
        Robot.from_degrees(("a", 1, 1), GOOD_ART)


def test_full_circle_and_crossing_ranges_are_valid() -> None:
    robot = Robot.from_degrees((1, 1, 1), [(-180, 180), (170, 190), (0, 360)])
    assert robot.artificial[0].is_full and robot.artificial[2].is_full
    assert robot.artificial[1].ends() == (math.radians(170), math.radians(190))
    # Artificial limits that cross +-180 inside physical ones that do too.
    Robot.from_degrees((1, 1, 1), [(170, 190), (0, 1), (0, 1)], [(160, 200), None, None])


def test_artificial_inside_physical_modulo_full_turn() -> None:
    phys = JointLimits(math.radians(-200), math.radians(-160))
    assert phys.contains_interval(JointLimits(math.radians(170), math.radians(180)))
    assert not phys.contains_interval(JointLimits(math.radians(150), math.radians(170)))


def test_design_round_trips_through_the_robot_and_json() -> None:
    design = Design.from_values(
        (1, 2, 1), [(-11, 11), (170, 190), (0, 360)], [None, (160, 200), None], (3, 1)
    )
    assert design.failures == (1, 3)
    robot = design.to_robot()
    assert robot.design() == design
    assert Design.from_json(design.to_json()) == design
    # The untagged form is Workspace.summary()["robot"], and reads back too.
    assert robot.to_degrees() == design.to_dict(tagged=False)
    assert Design.from_dict(robot.to_degrees()) == design
    assert design.compute_kwargs()["physical"] == [None, (160.0, 200.0), None]
    assert Design.from_values((1, 1, 1), [(0, 0)] * 3).compute_kwargs()["physical"] is None


@pytest.mark.parametrize(
    ("data", "error", "match"),
    [
        ([1, 2], ValueError, "a design must be a JSON object, got list"),
        ({"format": "x", "links": [1, 1, 1]}, ValueError, "format must be 'ftws-design'"),
        ({"version": 2, "links": [1, 1, 1]}, ValueError, "version must be 1, got 2"),
        ({"links": [1, 1, 1]}, ValueError, "design is missing the key 'artificial'"),
        ({"links": [1, "a", 1], "artificial": [[0, 0]] * 3}, ValueError, r"links\[1\] must be a"),
        ({"links": [1] * 3, "artificial": [[0, 0]] * 2}, ValueError, "artificial must have 3"),
        ({"links": [1] * 3, "artificial": [[1, 0]] * 3}, ValueError, r"lo must be <= hi"),
        ({"links": [1] * 3, "artificial": [[0, 0]] * 3, "failures": [4]}, ValueError, "joint 4"),
        ({"links": [1] * 3, "artificial": [[0, 0]] * 3, "failures": 3}, ValueError, "failures"),
    ],
)
def test_design_from_dict_names_the_field(data: object, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        Design.from_dict(data)


def test_design_from_dict_can_raise_type_errors_for_non_numbers() -> None:
    with pytest.raises(TypeError, match=r"links\[0\] must be a number, got 'a'"):
        Design.from_dict({"links": ["a", 1, 1], "artificial": [[0, 0]] * 3}, error=TypeError)


def test_failures_accept_any_collection() -> None:
    robot = Robot.from_degrees((1, 2, 1), GOOD_ART, failures={3, 1})
    assert robot.failures == (1, 3)
    assert Robot.from_degrees((1, 2, 1), GOOD_ART, failures=()).failures == ()


def test_region_name_is_checked() -> None:
    ws = ftws.compute(**PAPER)
    with pytest.raises(
        ValueError, match=r"region name must be one of W0, W1, W2, W3, WF, got 'W5'"
    ):
        ws.area("W5")
    with pytest.raises(ValueError, match="resolution must be positive"):
        ftws.compute(**PAPER, resolution=0.0)
