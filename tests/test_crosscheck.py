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

from ftws.robot import JointLimits, Robot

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


# Robots on which the random cases (and a 900-robot fuzz outside the suite) once
# found the engine wrong; each is checked with the same crosscheck.
REGRESSIONS = {
    # limits 1e-7 degrees from symmetric: nearly coincident circles, W3 area was 0
    "near-coincident circles": Robot.from_degrees(
        [1.0, 0.5, 0.5], [[-0.5, 0.5], [-0.5, 0.5], [-8.499999841, 8.500000159]], None, []
    ),
    # near-tangent circles gave two pieces on one path, counted twice (W0 5e-5 off)
    "near-tangent circles": Robot.from_degrees(
        [2.0, 2.0, 0.25],
        [
            [118.252317873, 149.1261589365],
            [-0.573051097, 0.5730487982],
            [51.7456623562, 193.4365228897],
        ],
        [[118.252317873, 241.747682127], None, [23.6134423623, 208.9005864645]],
        [1],
    ),
    # W0 fell back to the arrangement: WF, built from W0's boundary, was empty
    "WF of a fallback part": Robot.from_degrees(
        [1.1935024253996813, 1.4132226807879555, 1.9268194452722687],
        [
            [86.3816230876, 87.5028042679],
            [-157.5619857556, 157.5619857556],
            [-81.2484344599, 81.2484346984],
        ],
        None,
        [],
    ),
    # a corner trace retracing part of an arc (overlapping lock ranges): W3 5e-3 off
    "partial arc copy": Robot(
        links=(1.0, 1.738811654540574, 1.0),
        artificial=(
            JointLimits(1.0019543374980302, 1.424157513472751),
            JointLimits(-1.213860865972315, -0.22867376013405558),
            JointLimits(-0.1405026395225871, 0.03527094236093074),
        ),
        physical=(
            JointLimits(-2.536589429973577, 2.536589429973577),
            JointLimits(-2.053908883296864, 2.053908883296864),
            JointLimits(-0.18452489399596503, 0.18522302569676274),
        ),
        failures=(2, 3),
    ),
    # twin circles 2e-9 apart were grouped by the splitter, not by the side test: W3 was 0
    "twin circles": Robot(
        links=(1.8751015941724476, 0.3877798781968158, 1.4035794948469604),
        artificial=(
            JointLimits(-0.00866050477090212, 0.009009570621300986),
            JointLimits(-0.267130866746338, -0.23753085512029234),
            JointLimits(-1.9035407830257702, 1.9035407871869594),
        ),
        physical=(None, None, None),
        failures=(1, 2, 3),
    ),
    # W1's failing lock angles a window of 0.13-0.6 degrees across a band 0.5 deep
    # (far from any boundary): the 513-angle reference stepped over one (the engine
    # was right; the cross-check now asks a 64x finer reference at disagreements)
    "narrow failing window": Robot.from_degrees(
        [1, 1.01953125, 0.62109375],
        [(-36.5, 36.5), (-6.375, 278.375), (0, 360)],
        [None, (-6.375, 278.375), None],
        failures=(),
    ),
    # A2, A3 1 degree wide: a face arc ends on its own nJ3 = 0 circle tangentially,
    # the closed-form meeting 2e-8 off its end; the path from there to the corner
    # was counted twice (once on each curve): W0 4.46e-4, not 4.77e-4
    "tangent junction": Robot(
        links=(0.5558599285264205, 0.5, 0.25),
        artificial=(
            JointLimits(-2.801558702147257, 0.9010416515546186),
            JointLimits(-0.0087266462607728, 0.00872664625912783),
            JointLimits(0.008538519934432925, 0.025991812454549856),
        ),
        physical=(JointLimits(-2.80155870214731, 2.812472115327958), None, None),
        failures=(1, 2, 3),
    ),
    # F = {}: WF rebuilt from W0's pieces lost one 6e-8 rad long (two pieces of a
    # circle side by side were taken for one); W0 itself was 3.6e-8 too big before
    # the junction cuts ("tangent junction")
    "WF of no failures": Robot.from_degrees(
        [1.6640625, 2, 1], [(-39, 39), (-181, -179), (-5, 5)], None, []
    ),
    # A2 ends 2.4e-4 rad past 0: four circles within 1e-8 of each other, and a face
    # arc 4e-9 from another along part of its piece; that stretch was counted twice
    # (W0 5.466381, not 5.466174: the known inexact case of session 2)
    "partial duplicate": Robot(
        links=(0.9045670029659001, 0.6980396602478742, 1.1268771045357255),
        artificial=(
            JointLimits(2.8129130794005053, 3.470272227779081),
            JointLimits(-1.4380660021429248, 0.0002390493375400253),
            JointLimits(-0.5129128374008992, 3.5137901597630536),
        ),
        physical=(
            None,
            JointLimits(-1.4380660021429248, 2.844063638323473),
            JointLimits(-1.5699794055363854, 3.612728917871007),
        ),
        failures=(1, 2, 3),
    ),
    # l1 ~ l2 and q2 near -180 deg: nJ2 = 0's pinned q3 sweeps its 56-degree gap within
    # 0.011 rad of q2, between two of the 181 run samples; W2's curves were NaN inside
    # their runs and GEOS raised (found by bench_compute's _random_physical, seed 123)
    "fast-sweeping pinned joint": Robot.from_degrees(
        [0.957041453811547, 0.9657021479575707, 1.974067100177706],
        [(-152.32, -31.28), (-337.07, -109.90), (-227.94, -157.87)],
        [(-158.58, 158.58), (-344.47, -5.84), (-312.19, -8.42)],
        [3],
    ),
}


@pytest.mark.parametrize("case", sorted(REGRESSIONS))
def test_regression_robots_agree(case: str) -> None:
    assert crosscheck(REGRESSIONS[case]) == {}
