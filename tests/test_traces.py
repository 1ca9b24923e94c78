"""The corner-trace family (ftws.traces): the one-pass family is the generic one, bit for bit."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ftws.names import JOINTS
from ftws.robot import Robot
from ftws.traces import (
    _CornerFamily,
    _generic_corner_family,
    _NullQ1Family,
    corner_family,
    null_q1_curves,
)

ROBOTS = [  # B = +-170 deg (symmetric), the Kinova-joint arm, and asymmetric limits
    Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)], [(-170, 170)] * 3),
    Robot.from_degrees(
        [0.4454, 0.3143, 0.2553],
        [(-33.11, 33.11), (-68.11, 36.98), (-102.29, 107.04)],
        [(-128.9, 128.9), (-147.8, 147.8), (-120.3, 120.3)],
    ),
    Robot.from_degrees(
        [0.7, 1.3, 0.9], [(-40, 10), (-20, 120), (30, 160)], [(-90, 60), (-60, 170), (0, 175)]
    ),
    # joint 3 free: with joint 2 locked only faces of joint 1, whose free joint 3 has no range
    Robot.from_degrees(
        [1.1, 0.8, 0.6], [(-30, 40), (-90, 60), (-120, 100)], [(-150, 120), (-170, 170), None]
    ),
]


def _bits(a: npt.NDArray[np.float64]) -> npt.NDArray[np.uint64]:
    """The float64 bit patterns, NaN made one pattern (NaN's payload is not a value)."""
    b = np.where(np.isnan(a), np.nan, a).view(np.uint64)
    return np.asarray(b)


def _face_pairs(robot: Robot, locked: int) -> list[tuple[tuple[int, float], tuple[int, float]]]:
    """Every pair of limit faces with ``locked`` held whose corners are traces.

    Pairs whose two free joints are both joint 1 (concentric circles) are left out,
    as boundaries.py leaves them out.
    """
    ranges = robot.ranges_locked(locked)
    faces = [(j, v) for j in JOINTS if j != locked for v in ranges[j - 1].ends()]
    return [
        (a, b)
        for k, a in enumerate(faces)
        for b in faces[k + 1 :]
        if not (6 - locked - a[0] == 1 and 6 - locked - b[0] == 1)
    ]


def test_corner_family_with_joint_2_or_3_locked_is_the_generic_one_bit_for_bit() -> None:
    # Issue 10: with joint 2 or 3 locked the corners of every member are computed
    # in one pass (_CornerFamily), and their points straight from the closed form;
    # configurations and points must be the generic family's to the last bit, at
    # lock angles inside and past the range, for members of one kind or mixed.
    rng = np.random.default_rng(10)
    checked = 0
    for robot in ROBOTS:
        for locked in (2, 3):
            ranges = robot.ranges_locked(locked)
            pairs = _face_pairs(robot, locked)
            family, signs = corner_family(robot.links, locked, pairs, ranges)
            generic, generic_signs = _generic_corner_family(robot.links, locked, pairs, ranges)
            assert isinstance(family, _CornerFamily) and signs == generic_signs
            lim = ranges[locked - 1]
            for n in (0, 1, 9, 400, 2000):  # 2000: each kind apart (MIXED_SPLIT_SIZE)
                t = rng.uniform(lim.lower - 0.2, lim.lower + lim.span + 0.2, n)
                for member in (rng.integers(0, len(signs), n), np.full(n, n % len(signs))):
                    q = family(t, member)
                    assert np.array_equal(_bits(q), _bits(generic(t, member)))
                    points = family.points(t, member)
                    assert np.array_equal(_bits(points), _bits(family.forward(q)))
                    checked += int(np.isfinite(q).all(axis=1).sum())
    assert checked > 1000  # most lock angles give corners: finite values are compared


def test_null_q1_family_points_are_its_forward_map_bit_for_bit() -> None:
    # Issue 10: the nJ_i = 0, q1 = b1 family gives its points from its own table
    # of l1 e(b1); they must be forward(family(t, member)) to the last bit, and
    # every defined configuration must solve nJ_i = 0 (the closed form's check).
    rng = np.random.default_rng(11)
    defined = 0
    for robot in ROBOTS:
        l1, l2, l3 = robot.links
        for i in (2, 3):
            ranges = robot.ranges_locked(i)
            curves = null_q1_curves(robot.links, i, ranges[0].ends(), ranges, "test")
            family = next(c.func.family for end in curves for c in end)
            assert isinstance(family, _NullQ1Family)
            lim = ranges[i - 1]
            t = rng.uniform(lim.lower, lim.lower + lim.span, 500)
            member = rng.integers(0, 2 * len(ranges[0].ends()), 500)
            q = family(t, member)
            assert np.array_equal(_bits(family.points(t, member)), _bits(family.forward(q)))
            ok = np.isfinite(q).all(axis=1)
            q2, q3 = q[ok, 1], q[ok, 2]
            if i == 2:  # nJ_2 = l2 sin q3 + l1 sin(q2 + q3)
                residual = l2 * np.sin(q3) + l1 * np.sin(q2 + q3)
            else:  # nJ_3 = l2 sin q2 + l3 sin(q2 + q3)
                residual = l2 * np.sin(q2) + l3 * np.sin(q2 + q3)
            assert np.abs(residual).max(initial=0.0) < 1e-12  # closed form: rounding only
            defined += int(ok.sum())
    assert defined > 500  # most parameters are defined: configurations are compared


def test_every_family_pickles_and_evaluates_the_same_after() -> None:
    # A workspace crosses to processes pickled (the GUI's frame lane, the task
    # check): the generic corner family (joint 1 locked) is made again from its
    # arguments, the one-pass families are plain objects; all give the same floats.
    import pickle

    rng = np.random.default_rng(11)
    kinds = set()
    for robot in ROBOTS:
        for locked in JOINTS:
            ranges = robot.ranges_locked(locked)
            pairs = _face_pairs(robot, locked)
            if not pairs:
                continue
            family, signs = corner_family(robot.links, locked, pairs, ranges)
            again = pickle.loads(pickle.dumps(family))
            kinds.add(type(family).__name__)
            lim = ranges[locked - 1]
            t = rng.uniform(lim.lower, lim.lower + lim.span, 300)
            member = rng.integers(0, len(signs), 300)
            assert np.array_equal(_bits(again(t, member)), _bits(family(t, member)))
    assert kinds == {"_CornerFamily", "_Remade"}  # both kinds were pickled


def test_a_pinned_joint_sweeping_its_gap_between_run_samples_splits_the_run() -> None:
    # l1 ~ l2 and q2 near -180 deg: nJ2 = 0 pins q3 = atan2(-l1 sin q2, l2 + l1 cos q2),
    # which sweeps q3's 56-degree gap within 0.011 rad of q2, less than the 0.022 rad
    # between two of the 181 run samples. Each run must be defined everywhere inside.
    from ftws.boundaries import candidates
    from ftws.curves import ParamCurve

    robot = Robot.from_degrees(
        [0.957041453811547, 0.9657021479575707, 1.974067100177706],
        [(-152.32, -31.28), (-337.07, -109.90), (-227.94, -157.87)],
        [(-158.58, 158.58), (-344.47, -5.84), (-312.19, -8.42)],
        [3],
    )
    curves = [c for c in candidates(robot, "W2") if isinstance(c, ParamCurve)]
    families = {c.family for c in curves}
    assert {"W2:nJ2=0,q1=b", "W2:corner q1=b,q3=b"} <= families
    # The runs now end at the gap near q2 = -pi (both sides of it are runs).
    ends = sorted(t for c in curves if c.family == "W2:nJ2=0,q1=b" for t in (c.t0, c.t1))
    assert any(-3.15 < t < -3.13 for t in ends)
    for c in curves:
        t = np.linspace(c.t0, c.t1, 100_001)
        assert np.isfinite(c.point(t)).all(), c.family
