"""ftws.gui.cube: the joint-space cube's geometry (manifolds, boxes, lock plane, projections)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftws.angles import in_interval, wrap_angle
from ftws.gui.cube import (
    box_segments,
    covered_intervals,
    interval_pieces,
    lock_plane,
    manifold_segments,
)
from ftws.kinematics import forward_kinematics
from ftws.robot import JointLimits
from ftws.selfmotion import SelfMotionManifold, preimage

from .._helpers import (
    ANGLE,
    LENGTH,
    PAPER,
    TWO_PI,
    distance_to_walls,
    inside_with_slack,
    intervals,
)

# -- manifold_segments -----------------------------------------------------------


@settings(deadline=None, max_examples=40)
@given(
    links=st.tuples(LENGTH, LENGTH, LENGTH),
    q=st.tuples(ANGLE, ANGLE, ANGLE),
    box=st.tuples(intervals(), intervals(), intervals()),
    physical=st.booleans(),
)
def test_manifold_segments_lie_on_the_manifold_and_split_at_faces(links, q, box, physical):
    reach = sum(links)
    x = forward_kinematics(links, q)
    phys = [JointLimits(-2.5, 2.5), None, JointLimits(-3.0, 2.0)] if physical else None
    manifolds = preimage(links, x, phys)
    seg, inside = manifold_segments(manifolds, box, links=links)
    assert seg.dtype == np.float32 and seg.ndim == 3 and seg.shape[1:] == (2, 3)
    assert inside.dtype == bool and inside.shape == (len(seg),)
    # Every original polyline step yields at least one segment.
    assert len(seg) >= sum(max(len(m.q) - 1, 1) for m in manifolds)
    ends = seg.astype(float)
    # Cut points are moved back onto the manifold in closed form; what is left
    # is the float32 rounding of the angles (ulp/2 ~ 1.2e-7 rad at pi, times at
    # most 3 joints), well below 1e-6 of the reach.
    err = np.linalg.norm(forward_kinematics(links, ends) - x, axis=-1)
    assert np.all(err <= 1e-6 * reach), err.max()
    # Wrapped into the cube (float32(pi) rounds up by 9e-8) and no wrap jumps.
    assert np.all(np.abs(ends) <= math.pi + 1e-6)
    assert np.all(np.abs(ends[:, 1] - ends[:, 0]) < math.pi)
    # The colour is the box test at the midpoint (skipping midpoints within
    # float32 rounding, 1e-6 rad, of a face).
    mid = ends.mean(axis=1)
    direct = np.ones(len(seg), bool)
    near = np.zeros(len(seg), bool)
    for j, lim in enumerate(box):
        direct &= in_interval(mid[:, j], lim.lower, lim.span)
        near |= distance_to_walls(mid[:, j], lim) < 1e-6
    assert np.array_equal(inside[~near], direct[~near])
    # No segment crosses a face of C_A: inside ones stay inside up to rounding,
    # outside ones have every interior point outside.
    for t in (0.0, 0.1, 0.3, 0.7, 0.9, 1.0):
        p = ends[:, 0] + t * (ends[:, 1] - ends[:, 0])
        ok = np.ones(len(seg), bool)
        strict = np.ones(len(seg), bool)
        off_face = np.ones(len(seg), bool)
        for j, lim in enumerate(box):
            ok &= inside_with_slack(p[:, j], lim, 1e-6)
            strict &= in_interval(p[:, j], lim.lower, lim.span)
            off_face &= distance_to_walls(p[:, j], lim) > 1e-6
        assert np.all(ok[inside])
        if 0.0 < t < 1.0:
            assert not np.any((strict & off_face)[~inside])


def test_manifold_segments_without_links_interpolates_linearly():
    links = (1.0, 2.0, 1.0)
    x = np.array([2.5, 0.3])
    box = [JointLimits(math.radians(lo), math.radians(hi)) for lo, hi in PAPER["artificial"]]
    seg, inside = manifold_segments(preimage(links, x), box)
    err = np.linalg.norm(forward_kinematics(links, seg.astype(float)) - x, axis=-1)
    # A chord of at most 1 degree deviates from the curve by its sagitta, about
    # 1e-5 of the reach for this point (measured 2.9e-5 absolute at worst).
    assert err.max() <= 1e-4 * sum(links)
    assert inside.any() and not inside.all()


def test_manifold_segments_empty_and_single_configuration():
    seg, inside = manifold_segments([], [None] * 3)
    assert seg.shape == (0, 2, 3) and inside.shape == (0,)
    # Full stretch: the pre-image is one configuration, drawn as a zero-length segment.
    one = preimage((1, 2, 1), (4.0, 0.0))
    seg, inside = manifold_segments(one, [JointLimits(-0.1, 0.1)] * 3, links=(1, 2, 1))
    assert seg.shape == (1, 2, 3) and inside.tolist() == [True]
    assert np.allclose(seg, 0.0)


def test_manifold_segments_rejects_bad_input():
    with pytest.raises(TypeError, match="manifolds must be a list"):
        manifold_segments(preimage((1, 2, 1), (2.0, 0.0))[0], [None] * 3)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"artificial must have 3 entries"):
        manifold_segments([], [None] * 2)
    with pytest.raises(ValueError, match=r"artificial\[1\] \(joint 2\): lower must be <= upper"):
        manifold_segments([], [None, (1.0, 0.0), None])
    with pytest.raises(ValueError, match=r"links\[2\] \(l3\) must be positive"):
        manifold_segments([], [None] * 3, links=(1.0, 1.0, 0.0))


# -- box_segments and lock_plane -------------------------------------------------


def test_box_segments_plain_box():
    seg = box_segments([JointLimits(-0.2, 0.2), JointLimits(-1.0, 1.0), JointLimits(0.5, 2.0)])
    assert seg.shape == (12, 2, 3) and seg.dtype == np.float32
    # Axis-aligned edges: exactly one coordinate changes along each.
    assert np.all(np.sum(seg[:, 0] != seg[:, 1], axis=1) == 1)
    for j, (lo, hi) in enumerate([(-0.2, 0.2), (-1.0, 1.0), (0.5, 2.0)]):
        assert np.allclose(sorted(set(seg[:, :, j].ravel().tolist())), [lo, hi])


def test_box_segments_wrapping_interval_gives_two_boxes_and_full_circles_span_the_cube():
    seg = box_segments([JointLimits(3.0, 3.5), None, JointLimits.full()])
    assert seg.shape == (24, 2, 3)
    values = sorted(set(np.round(seg[:, :, 0].astype(float), 6).ravel().tolist()))
    assert np.allclose(values, [-math.pi, 3.5 - TWO_PI, 3.0, math.pi])
    for j in (1, 2):
        assert seg[:, :, j].min() == np.float32(-math.pi)
        assert seg[:, :, j].max() == np.float32(math.pi)
    assert box_segments([(3.0, 3.5), (-3.5, -3.0), (2.0, 4.0)]).shape == (8 * 12, 2, 3)
    assert box_segments([None] * 3).shape == (12, 2, 3)


def test_lock_plane_spans_the_cube():
    v, f = lock_plane(3, -7.0)
    assert v.shape == (4, 3) and v.dtype == np.float32 and f.dtype == np.uint32
    assert np.allclose(v[:, 2], wrap_angle(-7.0))
    assert np.allclose(np.abs(v[:, :2]), math.pi)
    assert len({tuple(r) for r in v[:, :2].tolist()}) == 4
    assert f.shape == (2, 3) and set(f.ravel().tolist()) == {0, 1, 2, 3}
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 4"):
        lock_plane(4, 0.0)
    with pytest.raises(ValueError, match="angle must be a finite number, got nan"):
        lock_plane(1, float("nan"))


# -- covered_intervals -----------------------------------------------------------


@settings(deadline=None, max_examples=40)
@given(
    links=st.tuples(LENGTH, LENGTH, LENGTH),
    q=st.tuples(ANGLE, ANGLE, ANGLE),
    box=st.tuples(intervals(), intervals(), intervals()),
    joint=st.sampled_from([1, 2, 3]),
)
def test_covered_intervals_is_the_union_of_projections(links, q, box, joint):
    manifolds = preimage(links, forward_kinematics(links, q), list(box))
    got = covered_intervals(manifolds, joint)
    flat = [v for pair in got for v in pair]
    assert flat == sorted(flat)
    assert all(-math.pi <= v <= math.pi for v in flat)
    assert all(b < c for (_, b), (c, _) in zip(got[:-1], got[1:]))
    # Every sample of every manifold is covered (1e-12 rad: rounding of the wrap).
    for m in manifolds:
        q = wrap_angle(m.q[:, joint - 1])
        hit = np.zeros(len(q), bool)
        for lo, hi in got:
            hit |= (q >= lo - 1e-12) & (q <= hi + 1e-12)
        assert hit.all()
    # And nothing else: the measure equals that of the projections, counted on
    # a grid of 0.01 degrees (error at most one cell per interval end).
    grid = np.radians(np.linspace(-180.0, 180.0, 36001))
    mine = np.zeros(len(grid), bool)
    for lo, hi in got:
        mine |= (grid >= lo) & (grid <= hi)
    ref = np.zeros(len(grid), bool)
    for m in manifolds:
        lim = m.projection(joint)
        ref |= in_interval(grid, lim.lower, lim.span)
    assert np.sum(mine != ref) <= 2 * (len(got) + len(manifolds)) + 2


def test_covered_intervals_errors():
    with pytest.raises(ValueError, match="joint must be 1, 2 or 3, got 5"):
        covered_intervals([], 5)


def test_single_configuration_manifold_projection_is_covered():
    m = SelfMotionManifold(np.array([[0.5, -0.25, 3.0]]), closed=True)
    got = covered_intervals([m], 3)
    assert len(got) == 1 and math.isclose(got[0][0], 3.0, abs_tol=1e-12)


def test_interval_pieces_split_at_pi() -> None:
    assert interval_pieces(-0.5, 1.0) == [(-0.5, 0.5)]
    lo, hi = interval_pieces(3.0, 0.5)
    assert lo == (3.0, math.pi) and hi[0] == -math.pi
    assert math.isclose(hi[1], 3.5 - TWO_PI, abs_tol=1e-15)
    assert interval_pieces(1.0, TWO_PI) == [(-math.pi, math.pi)]
