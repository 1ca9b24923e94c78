"""Workspace assembly: WF from its parts, the region cache and its keys, empty regions."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

import ftws
from ftws.names import REGION_NAMES
from ftws.robot import Robot
from ftws.workspace import clear_cache, region_key

from ._helpers import PAPER

LIMITED = [None, (-170, 170), (-160, 160)]


@pytest.mark.parametrize("failures", [(1, 2, 3), (1, 3), (2,), ()])
def test_wf_is_w0_and_every_wi_of_the_failure_set(failures: tuple[int, ...]) -> None:
    ws = ftws.compute(**PAPER, physical=LIMITED, failures=failures)
    pts = np.random.default_rng(2).uniform(-ws.reach, ws.reach, (400, 2))
    expected = ws.contains("W0", pts)
    for i in failures:
        expected &= ws.contains(f"W{i}", pts)
    assert np.array_equal(ws.contains("WF", pts), expected)
    # The polygons too: WF's polygon is the intersection of its parts' polygons, up to
    # each polygon's chord error along the boundaries (perimeter * max_error each).
    parts = [ws.geometry("W0")] + [ws.geometry(f"W{i}") for i in failures]
    meet = shapely.intersection_all(parts)
    slack = sum(shapely.length(g) for g in parts) * ws.max_error
    assert abs(meet.area - ws.area("WF")) <= slack
    if not failures:  # WF = W0 exactly: the same boundary, the same exact area
        assert ws.area("WF") == ws.area("W0")
        assert shapely.equals(ws.geometry("WF"), ws.geometry("W0"))


def test_same_inputs_give_the_same_region_and_key() -> None:
    clear_cache()
    a = ftws.compute(**PAPER)
    b = ftws.compute(**PAPER)
    for name in REGION_NAMES:
        assert a.regions[name] is b.regions[name]
        key = a.regions[name].key
        assert key == region_key(a.robot, name, a.max_error)
        hash(key)  # stable and hashable: the GUI caches drawing data on it


def _changed(before: ftws.Workspace, after: ftws.Workspace) -> set[str]:
    """The regions that were recomputed (a new object and a new key)."""
    out = set()
    for name in REGION_NAMES:
        same = before.regions[name] is after.regions[name]
        assert same == (before.regions[name].key == after.regions[name].key), name
        if not same:
            out.add(name)
    return out


@pytest.mark.parametrize(
    ("change", "recomputed"),
    [
        # A3 enters W0, W3 (its own lock range) and WF; W1 and W2 lock joints 1 and 2
        # and free joint 3 to its physical limits, so they ignore A3.
        (dict(artificial=[(-11, 11), (-100, 100), (-120, 120)]), {"W0", "W3", "WF"}),
        (dict(artificial=[(-20, 20), (-100, 100), (-150, 150)]), {"W0", "W1", "WF"}),
        # B3 enters W1 and W2 (joint 3 is healthy there), not W0 (artificial limits
        # only) nor W3 (joint 3 is the locked one).
        (dict(physical=[None, (-170, 170), (-165, 165)]), {"W1", "W2", "WF"}),
        (dict(failures=(1, 3)), {"WF"}),
        (dict(links=(1.0, 2.0, 1.1)), set(REGION_NAMES)),
        (dict(resolution=1e-3), set(REGION_NAMES)),
    ],
)
def test_a_change_recomputes_only_the_regions_it_enters(change: dict, recomputed: set) -> None:
    base = dict(PAPER, physical=LIMITED)
    before = ftws.compute(**base)
    after = ftws.compute(**dict(base, **change))
    assert _changed(before, after) == recomputed


def test_empty_regions_are_results() -> None:
    # A3 of the full circle: W3 of (1, 2, 1) is the circle r = 2, so WF is empty.
    ws = ftws.compute(PAPER["links"], [(-11, 11), (-100, 100), (-180, 180)])
    for name in ("W3", "WF"):
        region = ws.regions[name]
        assert region.area == 0.0 and region.components == 0
        assert region.geometry.is_empty
    # All limits of zero width: W0 is one point, empty as a region.
    point = ftws.compute((1, 2, 1), [(0, 0)] * 3)
    assert point.area("W0") == 0.0 and point.components("W0") == 0
    assert point.boundary("W0") == ()
    assert point.contains("W0", [[4.0, 0.0], [3.9, 0.0]]).tolist() == [True, False]


def test_compute_robot_takes_a_checked_robot() -> None:
    robot = Robot.from_degrees(**PAPER)
    ws = ftws.compute_robot(robot)
    assert ws.robot is robot
    assert ws.area("W3") == ftws.compute(**PAPER).area("W3")
    with pytest.raises(ValueError, match="resolution must be positive"):
        ftws.compute_robot(robot, resolution=-1.0)
