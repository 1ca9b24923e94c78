"""Where curves meet (ftws.meetings): the batched searches find what each pair finds alone."""

from __future__ import annotations

import itertools
from collections.abc import Iterator

import numpy as np

from ftws.boundaries import candidates
from ftws.curves import Arc, ParamCurve
from ftws.meetings import (
    _all_pair_seeds,
    _all_self_seeds,
    _pair_seeds,
    _polyline_data,
    _roots_and_minima,
    _self_seeds,
    curve_arc_hits,
    prefetch_samples,
)
from ftws.robot import Robot
from ftws.tolerances import ROOT_ITERS
from ftws.workspace import compute_robot

FIG1_ARTIFICIAL = [(-11, 11), (-100, 100), (-150, 150)]

ROBOTS = [  # the paper's robot with B = +-170 deg, and the Kinova-joint arm (issue 10)
    Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)], [(-170, 170)] * 3),
    Robot.from_degrees(
        [0.4454, 0.3143, 0.2553],
        [(-33.11, 33.11), (-68.11, 36.98), (-102.29, 107.04)],
        [(-128.9, 128.9), (-147.8, 147.8), (-120.3, 120.3)],
    ),
]


def _non_circular_candidates() -> Iterator[tuple[list[ParamCurve], float]]:
    """Each robot's non-circular W2 and W3 candidates (samples prefetched), and its reach."""
    for robot in ROBOTS:
        scale = float(sum(robot.links))
        for region in ("W2", "W3"):
            params = [c for c in candidates(robot, region) if isinstance(c, ParamCurve)]
            prefetch_samples(params, scale)
            yield params, scale


def test_pair_seeds_of_all_pairs_are_each_pairs_own() -> None:
    # Issue 10: the meeting seeds of every pair of curves that are not circles
    # (corner traces, nJ_i = 0 curves) are searched side by side; they must be
    # exactly the seeds each pair finds alone (the same floats).
    seeds = 0
    for params, scale in _non_circular_candidates():
        data = {k: _polyline_data(c, scale) for k, c in enumerate(params)}
        pairs = list(itertools.combinations(range(len(params)), 2))
        for (i, j), (s, t) in zip(pairs, _all_pair_seeds(data, pairs, scale)):
            s0, t0 = _pair_seeds(data[i], data[j], scale)
            assert np.array_equal(s, s0) and np.array_equal(t, t0)
            seeds += len(s0)
    assert seeds > 0  # some pairs come close: the seeds themselves are compared


def test_self_crossing_seeds_of_all_curves_are_each_curves_own() -> None:
    # Issue 10: the self-crossing seeds of every curve of a region are searched
    # side by side (chord blocks never across two curves); they must be exactly
    # the seeds each curve finds alone, in the same order.
    seeds = 0
    for params, scale in _non_circular_candidates():
        for curve, (s, t) in zip(params, _all_self_seeds(params, scale)):
            s0, t0 = _self_seeds(curve, scale)
            assert np.array_equal(s, s0) and np.array_equal(t, t0)
            seeds += len(s0)
    assert seeds > 0  # some curves cross themselves: the seeds themselves are compared


def _b170_hits(
    l2: float, corner_family: str, circle_family: str, center: tuple[float, float], radius: float
) -> tuple[list[float], int]:
    """The paper robot with l2 and B = +-170 deg: where a W2 corner trace meets a circle.

    Returns the corner members' parameters at the meetings with the first circle
    of ``circle_family`` about ``center`` (of ``radius``, 0 for any), and how
    many such circles there are.
    """
    robot = Robot.from_degrees([1, l2, 1], FIG1_ARTIFICIAL, [(-170, 170)] * 3)
    curves = candidates(robot, "W2")
    corner = [c for c in curves if isinstance(c, ParamCurve) and c.family == corner_family]
    circle = [
        c
        for c in curves
        if isinstance(c, Arc)
        and c.family == circle_family
        and np.allclose(c.center, center, atol=1e-8)
        and (radius == 0 or abs(c.radius - radius) < 1e-9)
    ]
    assert corner and circle
    found = curve_arc_hits(corner, circle[:1], float(sum(robot.links))).values()
    return [t for hits in found for t, _ in hits], len(circle)


def test_crossing_next_to_a_meeting_at_a_curves_end_is_found() -> None:
    # L2 = 1.89, B = +-170 deg: the corner trace "q1=b,q1=b" ends on the circle
    # "q2=a,q1=b" and crosses it again 0.004 rad of its parameter before (it dips
    # 8e-6 inside between). Both crossings lie in the last coarse interval, whose
    # even extra samples (6e-3 apart) missed the second: W2 fell back to the whole
    # arrangement (exact_area False). Samples ever closer to the end find it.
    hits, n_circles = _b170_hits(
        1.89, "W2:corner q1=b,q1=b", "W2:q2=a,q1=b", (-0.984807753, -1.716351822), 0.0
    )
    assert n_circles == 1
    assert any(abs(t - 1.7413413) < 1e-6 for t in hits), hits
    assert any(abs(t - np.radians(100)) < 1e-12 for t in hits), hits
    robot = Robot.from_degrees([1, 1.89, 1], FIG1_ARTIFICIAL, [(-170, 170)] * 3)
    assert compute_robot(robot).regions["W2"].exact_area


def test_a_bracket_on_an_undefined_stretch_stops_at_once() -> None:
    # g is NaN inside the bracket (the curve is undefined there, next to its end on
    # the circle): the root search used to step NaN through all ROOT_ITERS
    # iterations, one call of every family each (B = +-170 deg: 28 of W2's 41).
    calls: list[int] = []

    def g(t: np.ndarray, idx: np.ndarray) -> np.ndarray:
        calls.append(len(t))
        return np.where(idx == 0, np.where(t < 0.999, 0.5 - t, np.nan), 0.25 - t)

    brackets = [
        (
            np.array([0.0, 0.0]),
            np.array([1.0, 1.0]),
            np.array([0.5, 0.25]),
            np.array([-1e-16, -0.75]),
            np.array([0, 1]),
        )
    ]
    roots, minima = _roots_and_minima(g, brackets, np.zeros(0), np.zeros(0), np.zeros(0, int), 1e-9)
    assert minima is None and roots is not None
    t, idx = roots
    assert idx.tolist() == [0, 1]
    assert np.isnan(t[0]) or abs(t[0] - 0.5) < 1e-12  # no root beyond a NaN, or the true one
    assert abs(t[1] - 0.25) < 1e-12
    assert len(calls) < ROOT_ITERS // 2


def test_tangency_next_to_a_curves_first_sample_is_found() -> None:
    # L2 = 1.57, B = +-170 deg: the corner trace "q1=b,q3=b" starts on the
    # box-corner circle and touches the circle "q3=b,nJ3=0" 0.008 of its parameter
    # later, before its second coarse sample: |g| falls from the first sample on,
    # and only interior samples were taken as the seeds of a tangency.
    hits, _ = _b170_hits(
        1.57, "W2:corner q1=b,q3=b", "W2:q3=b,nJ3=0", (0.0, 0.0), 1.610412692808453
    )
    assert any(abs(t - 0.2884605) < 1e-6 for t in hits), hits
    # With L2 = 1.56 that tangency was the one thing missing: W2 is exact now.
    other = Robot.from_degrees([1, 1.56, 1], FIG1_ARTIFICIAL, [(-170, 170)] * 3)
    assert compute_robot(other).regions["W2"].exact_area
