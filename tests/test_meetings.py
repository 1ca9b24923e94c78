"""Where curves meet (ftws.meetings): the batched searches find what each pair finds alone."""

from __future__ import annotations

import itertools

import numpy as np

from ftws.boundaries import candidates
from ftws.curves import ParamCurve
from ftws.meetings import _all_pair_seeds, _pair_seeds, _polyline_data, prefetch_samples
from ftws.robot import Robot


def test_pair_seeds_of_all_pairs_are_each_pairs_own() -> None:
    # Issue 10: the meeting seeds of every pair of curves that are not circles
    # (corner traces, nJ_i = 0 curves) are searched side by side; they must be
    # exactly the seeds each pair finds alone (the same floats).
    robots = [
        Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)], [(-170, 170)] * 3),
        Robot.from_degrees(
            [0.4454, 0.3143, 0.2553],
            [(-33.11, 33.11), (-68.11, 36.98), (-102.29, 107.04)],
            [(-128.9, 128.9), (-147.8, 147.8), (-120.3, 120.3)],
        ),
    ]
    seeds = 0
    for robot in robots:
        scale = float(sum(robot.links))
        for region in ("W2", "W3"):
            params = [c for c in candidates(robot, region) if isinstance(c, ParamCurve)]
            prefetch_samples(params, scale)
            data = {k: _polyline_data(c, scale) for k, c in enumerate(params)}
            pairs = list(itertools.combinations(range(len(params)), 2))
            for (i, j), (s, t) in zip(pairs, _all_pair_seeds(data, pairs, scale)):
                s0, t0 = _pair_seeds(data[i], data[j], scale)
                assert np.array_equal(s, s0) and np.array_equal(t, t0)
                seeds += len(s0)
    assert seeds > 0  # some pairs come close: the seeds themselves are compared
