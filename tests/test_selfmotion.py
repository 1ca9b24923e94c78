"""Tests of ftws.selfmotion: closed-form pre-images against FK, limits and the null-vector trace."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ftws.angles import in_interval, wrap_angle
from ftws.kinematics import forward_kinematics, ik_2r
from ftws.membership import locked_feasible
from ftws.robot import JointLimits
from ftws.selfmotion import (
    NullTrace,
    SelfMotionManifold,
    preimage,
    trace_null_vector,
)

SAMPLES = 721
# The documented default of preimage: consecutive samples are at most this far
# apart in joint space (radians).
MAX_STEP = 4 * math.pi / (SAMPLES - 1)
# Step of the null-vector traces in these tests (radians of joint space).
TRACE_STEP = 0.02
# The closed form is exact: FK of its configurations is off only by rounding
# (we measured <= 6e-14 * reach) or by the snapping of degenerate points
# (<= DEGENERATE_TOL * reach = 1e-12 * reach). A wrong branch or a wrong angle
# would be off by a sizeable fraction of a link, so 1e-9 * reach separates both.
FK_TOL = 1e-9
# A sample is on a curve; any point of the curve lies on the arc between two
# samples at most MAX_STEP apart, so within half that arc of one of them. The
# arc exceeds its chord by a factor 1 + O((kappa h)^2), well under 20% here.
NEAR = 0.6 * MAX_STEP

lengths = st.floats(0.2, 2.0, allow_nan=False)
angles = st.floats(-math.pi, math.pi, allow_nan=False)
configs = st.tuples(angles, angles, angles).map(np.array)
link_triples = st.tuples(lengths, lengths, lengths)
FREE = [JointLimits.full()] * 3


def singular_margin(links: tuple[float, float, float], x: np.ndarray) -> float:
    """Distance of |x| from the singular circles |l1 +- l2 +- l3|, relative to reach."""
    l1, l2, l3 = links
    radii = [abs(l1 + s2 * l2 + s3 * l3) for s2 in (1, -1) for s3 in (1, -1)]
    return min(abs(float(np.hypot(*x)) - r) for r in radii) / sum(links)


def torus_distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Joint-space distances on the torus between the rows of a (n, 3) and b (m, 3)."""
    return np.linalg.norm(wrap_angle(a[:, None, :] - b[None, :, :]), axis=2)


def fk_error(links: tuple[float, float, float], q: np.ndarray, x: np.ndarray) -> float:
    return float(np.max(np.abs(forward_kinematics(links, q) - x)))


@st.composite
def limited_problems(draw: st.DrawFn) -> tuple[tuple[float, ...], list, np.ndarray]:
    """Links, physical limits (None or (lo, hi) per joint, radians) and a q inside them.

    q keeps 1% of each range from its ends. Right at a limit and within ~1e-6
    rad of a stretched or folded configuration, rounding decides: the
    pre-image there is a loop of size ~sqrt(distance to the boundary circle),
    which preimage snaps to one configuration within DEGENERATE_TOL * reach.
    """
    links = draw(link_triples)
    physical: list[tuple[float, float] | None] = []
    q = []
    for _ in range(3):
        if draw(st.booleans()):
            physical.append(None)
            q.append(draw(angles))
        else:
            lo = draw(angles)
            width = draw(st.floats(0.2, 2 * math.pi - 0.01, allow_nan=False))
            frac = draw(st.floats(0.01, 0.99, allow_nan=False))
            physical.append((lo, lo + width))
            q.append(lo + frac * width)
    return links, physical, np.array(q)


def within_limits(q: np.ndarray, physical: list, slack: float) -> np.ndarray:
    ok = np.ones(len(q), dtype=bool)
    for j, lim in enumerate(physical):
        if lim is not None:
            ok &= in_interval(q[:, j], lim[0] - slack, lim[1] - lim[0] + 2 * slack)
    return ok


# --------------------------------------------------------------------------- properties


@settings(deadline=None, max_examples=60)
@given(links=link_triples, q=configs)
def test_every_point_maps_back_to_x(links, q):
    x = forward_kinematics(links, q)
    manifolds = preimage(links, x)
    assert manifolds, "x = f(q) is reachable"
    for m in manifolds:
        assert fk_error(links, m.q, x) <= FK_TOL * sum(links)  # FK_TOL: see its comment
        assert fk_error(links, m.q_wrapped, x) <= FK_TOL * sum(links)


@settings(deadline=None, max_examples=60)
@given(problem=limited_problems())
def test_pieces_map_back_and_respect_the_physical_limits(problem):
    links, physical, q = problem
    x = forward_kinematics(links, q)
    pieces = preimage(links, x, physical)
    assert pieces, "q itself is inside the limits"
    for m in pieces:
        assert fk_error(links, m.q, x) <= FK_TOL * sum(links)  # FK_TOL: see its comment
        # The cut keeps points up to ANGLE_TOL = 1e-10 rad outside (the exact
        # crossing points carry rounding); 1e-9 rad covers that.
        assert within_limits(m.q, physical, 1e-9).all()


@settings(deadline=None, max_examples=60)
@given(problem=limited_problems())
def test_open_pieces_end_on_a_limit(problem):
    links, physical, q = problem
    x = forward_kinematics(links, q)
    for m in preimage(links, x, physical):
        if m.closed:
            continue
        for end in (m.q[0], m.q[-1]):
            gaps = [
                abs(float(wrap_angle(end[j] - b)))
                for j, lim in enumerate(physical)
                if lim is not None
                for b in lim
            ]
            # Crossings are inserted in closed form and then bisected to rounding:
            # an end sits on its limit (measured <= 5e-14 rad), not a sample away;
            # near a stretched or folded chain the closed form itself is only good
            # to ~sqrt(eps) (measured up to 9e-9 rad, 2 ends in 7000), hence 1e-7.
            assert min(gaps) <= 1e-7


@settings(deadline=None, max_examples=60)
@given(links=link_triples, q=configs)
def test_a_random_configuration_lies_on_one_manifold_of_its_image(links, q):
    x = forward_kinematics(links, q)
    manifolds = preimage(links, x)
    nearest = min(float(torus_distances(q[None], m.q).min()) for m in manifolds)
    assert nearest <= NEAR  # NEAR: half the largest sample gap, see its comment


@settings(deadline=None, max_examples=60)
@given(problem=limited_problems())
def test_a_configuration_inside_the_limits_lies_on_one_piece(problem):
    links, physical, q = problem
    x = forward_kinematics(links, q)
    pieces = preimage(links, x, physical)
    nearest = min(float(torus_distances(q[None], m.q).min()) for m in pieces)
    # The pieces keep every sample inside the limits and end exactly on them,
    # so the NEAR argument holds within a piece too.
    assert nearest <= NEAR


@settings(deadline=None, max_examples=60)
@given(links=link_triples, q=configs)
def test_generic_points_have_one_or_two_closed_continuous_manifolds(links, q):
    x = forward_kinematics(links, q)
    assume(singular_margin(links, x) > 1e-6)
    manifolds = preimage(links, x)
    assert len(manifolds) in (1, 2)
    for m in manifolds:
        assert m.closed and len(m.q) > 1
        # Closed: the last row is the first shifted by whole turns (exactly, up
        # to the rounding of the angle sums: 1e-9 rad).
        turns = (m.q[-1] - m.q[0]) / (2 * math.pi)
        assert np.allclose(turns, np.round(turns), atol=1e-9)
        # Refinement guarantees the gap bound; 1e-12 absorbs the norm's rounding.
        steps = np.linalg.norm(np.diff(m.q, axis=0), axis=1)
        assert steps.max() <= MAX_STEP + 1e-12
        # wrap_angle maps to [-pi, pi), but rounds -pi - 1e-16 up to +pi.
        assert np.all(np.abs(m.q_wrapped) <= math.pi)
        assert np.all(np.abs(m.q[0]) <= math.pi)


@settings(deadline=None, max_examples=30)
@given(links=link_triples, q=configs)
def test_branches_agree_with_ik_2r(links, q):
    l1, l2, l3 = links
    x = forward_kinematics(links, q)
    # Within DEGENERATE_TOL * reach of a boundary circle preimage snaps the
    # tiny loop (~sqrt(1e-12) rad) to one configuration, which ik_2r resolves.
    assume(singular_margin(links, x) > 1e-9)
    for m in preimage(links, x):
        base = l1 * np.stack([np.cos(m.q[:, 0]), np.sin(m.q[:, 0])], axis=-1)
        a1, a2, reach_ok = ik_2r(l2, l3, x - base)
        ok = np.asarray(reach_ok, dtype=bool)
        mine = m.q[ok, 1:]
        theirs = np.stack([a1[ok] - m.q[ok, :1], a2[ok]], axis=-1)  # (n, 2 branches, 2)
        diff = np.linalg.norm(wrap_angle(theirs - mine[:, None, :]), axis=-1).min(axis=1)
        # ik_2r takes arccos near +-1 where it loses half the digits (sqrt(eps)
        # ~ 1.5e-8 rad); our half-angle form does not. 1e-6 rad covers that.
        assert diff.size == 0 or diff.max() <= 1e-6


@settings(deadline=None, max_examples=10)
@given(links=link_triples, q=configs, where=st.floats(0.0, 0.999, allow_nan=False))
def test_null_vector_trace_follows_the_closed_form_and_closes(links, q, where):
    x = forward_kinematics(links, q)
    # Far from singular points the unit null vector is smooth, so a fixed-step
    # trace can follow it; near them the curve turns within a step.
    assume(singular_margin(links, x) > 0.05)
    manifolds = preimage(links, x)
    for m in manifolds:
        q0 = m.q[int(where * (len(m.q) - 1))]
        trace = trace_null_vector(links, q0, step=TRACE_STEP)
        assert trace.status == "closed"
        assert np.allclose(wrap_angle(trace.q[-1] - q0), 0.0, atol=1e-12)
        # Newton puts every step back on f(q) = x to 1e-13 * reach.
        assert fk_error(links, trace.q, x) <= FK_TOL * sum(links)
        dist = torus_distances(trace.q, m.q)
        # Every traced point is on this manifold, so within NEAR of a sample.
        assert dist.min(axis=1).max() <= NEAR
        # And the trace covers the whole manifold: its steps are at most
        # TRACE_STEP long, so every sample is within ~half a step of the trace.
        assert dist.min(axis=0).max() <= 0.6 * TRACE_STEP
        for other in manifolds:
            if other is not m:  # it never jumps to the other manifold
                assert torus_distances(trace.q, other.q).min() > NEAR


@settings(deadline=None, max_examples=30)
@given(links=link_triples, q=configs)
def test_projections_match_locked_joint_reachability(links, q):
    # Independent reference: membership.locked_feasible solves "some
    # configuration with q_joint = theta reaches x" in closed form, so the
    # union of the projections of the manifolds must be exactly that set.
    x = forward_kinematics(links, q)
    assume(singular_margin(links, x) > 1e-3)
    manifolds = preimage(links, x)
    delta = 1e-6  # projections are exact to ~1e-12 rad; 1e-6 rad is far beyond that
    for joint in (1, 2, 3):
        proj = [m.projection(joint) for m in manifolds]
        thetas = list(np.linspace(-math.pi, math.pi, 64, endpoint=False))
        inside = []
        for p in proj:
            if not p.is_full:
                thetas += [p.lower - delta, p.upper + delta]
                inside += [p.lower + delta, p.upper - delta]
        ends = np.array([e for p in proj if not p.is_full for e in (p.lower, p.upper)])
        if ends.size:  # a grid angle on an end would compare rounding with rounding
            grid = np.array(thetas[:64])
            clear = np.abs(wrap_angle(grid[:, None] - ends[None, :])).min(axis=1) > delta
            thetas = list(grid[clear]) + thetas[64:]
        theta = np.array(thetas + inside)
        got = locked_feasible(links, x[None], joint, theta[None], FREE)[0]
        covered = np.zeros(len(theta), dtype=bool)
        for p in proj:
            covered |= in_interval(theta, p.lower, p.span)
        assert np.array_equal(got, covered)
        assert got[len(thetas) :].all()


# --------------------------------------------------------------------------- hand-derived cases


def test_base_of_an_equilateral_arm_gives_two_rigid_triangles():
    # l1 = l2 = l3 = 1 and x = 0: the links close an equilateral triangle, so the
    # exterior angles are q2 = q3 = +-2 pi / 3 while q1 turns freely.
    manifolds = preimage((1.0, 1.0, 1.0), (0.0, 0.0))
    assert len(manifolds) == 2
    seen = set()
    for m in manifolds:
        assert m.closed and m.projection(1).is_full
        sign = np.sign(m.q[0, 2])
        # arccos / atan2 are accurate to a few ulps: 1e-12 rad.
        assert np.allclose(m.q_wrapped[:, 1:], sign * 2 * math.pi / 3, atol=1e-12)
        seen.add(sign)
    assert seen == {1.0, -1.0}


def test_base_of_a_folded_arm_gives_one_singular_manifold():
    # l1 = |l2 - l3|: at x = 0 both branches coincide (q2 = q3 = pi), nJ = 0 everywhere.
    manifolds = preimage((1.0, 2.0, 1.0), (0.0, 0.0))
    assert len(manifolds) == 1
    m = manifolds[0]
    assert np.allclose(np.cos(m.q[:, 1:]), -1.0, atol=1e-12)  # q2 = q3 = pi, rounding only
    trace = trace_null_vector((1.0, 2.0, 1.0), m.q[0])
    assert trace.status == "singular" and len(trace.q) == 1


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.9])
def test_full_stretch_is_one_configuration(angle):
    x = 4.0 * np.array([math.cos(angle), math.sin(angle)])
    (m,) = preimage((1.0, 2.0, 1.0), x)
    assert m.q.shape == (1, 3) and m.closed
    # q = (angle, 0, 0) exactly, up to rounding of the polar angle (1e-12 rad).
    assert np.allclose(wrap_angle(m.q[0] - [angle, 0.0, 0.0]), 0.0, atol=1e-12)


def test_inner_boundary_is_one_configuration():
    # l1 = 3 > l2 + l3 = 2: |x| = 1 needs the 2R sub-chain stretched straight back.
    (m,) = preimage((3.0, 1.0, 1.0), (1.0, 0.0))
    assert m.q.shape == (1, 3)
    assert np.allclose(wrap_angle(m.q[0] - [0.0, math.pi, 0.0]), 0.0, atol=1e-12)


def test_q1_interval_ends_are_exact():
    # L = (1, 2, 1), x = (3, 0): |x - e(q1)| <= 3 iff cos q1 >= 1/6, and the inner
    # radius |l2 - l3| = 1 is never reached, so q1 covers [-acos(1/6), acos(1/6)].
    (m,) = preimage((1.0, 2.0, 1.0), (3.0, 0.0))
    p = m.projection(1)
    end = math.acos(1.0 / 6.0)
    assert abs(p.lower + end) <= 1e-12 and abs(p.upper - end) <= 1e-12  # rounding only


@pytest.mark.parametrize(
    ("links", "x", "winding", "q2_full"),
    [
        # |x| < l1: joint 2 sits inside the circle of joint 2's base, q2 does not wind.
        ((1.0, 2.0, 1.5), (0.2, 0.0), (1, 0, 0), False),
        # |x| > l1 and the q1-set is the whole circle: q2 winds back once.
        ((0.5, 2.0, 2.0), (1.0, 0.0), (1, -1, 0), True),
    ],
)
def test_whole_circle_manifolds_wind_correctly(links, x, winding, q2_full):
    manifolds = preimage(links, x)
    assert len(manifolds) == 2
    for m in manifolds:
        turns = (m.q[-1] - m.q[0]) / (2 * math.pi)
        assert np.allclose(turns, winding, atol=1e-9)  # whole turns, rounding only
        assert m.projection(1).is_full
        assert m.projection(2).is_full == q2_full
        steps = np.linalg.norm(np.diff(m.q, axis=0), axis=1)
        assert steps.max() <= MAX_STEP + 1e-12  # the unwrapped curve is continuous


@pytest.mark.parametrize(
    ("links", "x"),
    [
        ((1.0, 2.0, 1.0), (4.0001, 0.0)),
        ((1.0, 2.0, 1.0), (0.0, -10.0)),
        ((3.0, 1.0, 1.0), (0.5, 0.0)),
        ((3.0, 1.0, 1.0), (0.0, 0.0)),
    ],
)
def test_unreachable_points_give_no_manifold(links, x):
    assert preimage(links, x) == []


# --------------------------------------------------------------------------- degenerate cases


@pytest.mark.parametrize(
    ("links", "x"),
    [
        ((2.0, 1.0, 1.0), (2.0, 0.0)),  # the q1-set is an interval around phi
        ((1.0, 2.0, 2.0), (0.0, 1.0)),  # the q1-set is the whole circle
        ((1.0, 1.0, 1.0), (math.cos(2.0), math.sin(2.0))),  # both: stretched at phi + pi
        ((2.0, 1.0, 1.0 + 1e-13), (2.0 * math.cos(0.3), 2.0 * math.sin(0.3))),  # snapped
    ],
)
def test_l2_equal_l3_and_x_on_the_fold_circle(links, x):
    x = np.array(x)
    phi = math.atan2(x[1], x[0])
    manifolds = preimage(links, x)
    assert len(manifolds) == 2
    for m in manifolds:
        assert fk_error(links, m.q, x) <= FK_TOL * sum(links)  # snapping is 1e-12 * reach
    curve, circle = manifolds
    # The circle {q1 = phi, q3 = pi, q2 free}: every q2 works there.
    assert np.allclose(wrap_angle(circle.q[:, 0] - phi), 0.0, atol=1e-12)
    assert np.allclose(np.cos(circle.q[:, 2]), -1.0, atol=1e-12)
    assert circle.projection(2).is_full
    # The other curve passes continuously through the fold, crossing the circle
    # at q2 = 0 and q2 = pi (the branch labels swap there).
    steps = np.linalg.norm(np.diff(curve.q, axis=0), axis=1)
    assert steps.max() <= MAX_STEP + 1e-12
    for q2 in (0.0, math.pi):
        target = np.array([[phi, q2, math.pi]])
        assert torus_distances(target, curve.q).min() <= 1e-9  # an exact sample
    if links[1] == links[2]:
        # The fold is a singular configuration: the trace stops there. (With
        # l3 = l2 + 1e-13, snapped here, the true pre-image is not degenerate.)
        trace = trace_null_vector(links, curve.q[len(curve.q) // 5], step=TRACE_STEP)
        assert trace.status == "singular"


@pytest.mark.parametrize("eps", [1e-13, 1e-11, 1e-9, 1e-7, 1e-5])
def test_near_the_fold_degeneracy_nothing_breaks(eps):
    links = (2.0, 1.0, 1.0 + eps)
    x = np.array([2.0 * (1 + eps), 0.0])
    manifolds = preimage(links, x)
    assert manifolds
    for m in manifolds:
        assert np.all(np.isfinite(m.q))
        assert fk_error(links, m.q, x) <= FK_TOL * sum(links)
        steps = np.linalg.norm(np.diff(m.q, axis=0), axis=1)
        # Refinement bisects the sharp turn near the fold until the bound holds.
        assert steps.max() <= MAX_STEP + 1e-12


def test_limits_cut_the_fold_circle():
    physical = [None, (-1.0, 1.0), None]
    pieces = preimage((2.0, 1.0, 1.0), (2.0, 0.0), physical)
    circle = [m for m in pieces if np.ptp(m.q[:, 0]) == 0.0]
    assert len(circle) == 1 and not circle[0].closed
    ends = sorted([circle[0].q[0, 1], circle[0].q[-1, 1]])
    assert np.allclose(ends, [-1.0, 1.0], atol=1e-12)  # the exact limits, rounding only


def test_x_near_the_base_is_snapped():
    # 1e-13 is below DEGENERATE_TOL * reach = 3e-12: treated as the base.
    manifolds = preimage((1.0, 1.0, 1.0), (1e-13, 0.0))
    assert len(manifolds) == 2
    for m in manifolds:
        assert fk_error((1.0, 1.0, 1.0), m.q, np.array([1e-13, 0.0])) <= FK_TOL * 3


def test_full_limits_are_no_limits():
    x = (1.5, 0.7)
    free = preimage((1.0, 2.0, 1.0), x)
    full = preimage((1.0, 2.0, 1.0), x, [JointLimits.full(), None, (-math.pi, math.pi)])
    assert len(free) == len(full)
    for a, b in zip(free, full, strict=True):
        assert a.closed and b.closed
        assert np.array_equal(a.q, b.q)


def test_max_step_controls_density():
    coarse = preimage((1.0, 2.0, 1.0), (1.5, 0.7), samples=64, max_step=0.2)
    for m in coarse:
        assert np.linalg.norm(np.diff(m.q, axis=0), axis=1).max() <= 0.2 + 1e-12


# --------------------------------------------------------------------------- the trace


def test_trace_reports_max_steps():
    trace = trace_null_vector((1.0, 2.0, 1.0), (0.1, 1.0, 1.0), step=0.01, max_steps=5)
    assert trace.status == "max_steps" and not trace.closed
    assert trace.q.shape == (6, 3)
    # Each accepted step moves one step length along the unit null vector (RK4
    # plus a tiny Newton correction): 1e-3 of the step allows for the curvature.
    steps = np.linalg.norm(np.diff(trace.q, axis=0), axis=1)
    assert np.allclose(steps, 0.01, rtol=1e-3)


def test_trace_starting_at_a_singularity():
    trace = trace_null_vector((1.0, 2.0, 1.0), (0.3, 0.0, 0.0))
    assert trace.status == "singular"
    assert np.array_equal(trace.q, [[0.3, 0.0, 0.0]])


# --------------------------------------------------------------------------- data types


def test_manifold_is_immutable_and_copies_its_input():
    source = np.zeros((2, 3))
    m = SelfMotionManifold(source, closed=False)
    source[0, 0] = 1.0
    assert m.q[0, 0] == 0.0
    with pytest.raises(ValueError, match="read-only"):
        m.q[0, 0] = 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.closed = True  # type: ignore[misc]
    trace = NullTrace(np.zeros((1, 3)), "closed")
    assert trace.closed and not trace.q.flags.writeable


def test_projection_of_an_open_piece_across_pi():
    rows = np.array([[3.0, 0.0, 0.0], [3.3, 0.1, -7.0], [3.5, 0.2, 0.0]])
    m = SelfMotionManifold(rows, closed=False)
    p = m.projection(1)
    assert math.isclose(p.lower, 3.0) and math.isclose(p.span, 0.5)
    assert m.projection(3).is_full  # the samples span more than 2 pi


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"links": (1.0, 0.0, 1.0)}, r"links\[1\] \(l2\) must be positive"),
        ({"links": (1.0, 1.0, -2.0)}, r"links\[2\] \(l3\) must be positive"),
        ({"links": (float("nan"), 1.0, 1.0)}, r"links\[0\] \(l1\) must be a finite number"),
        ({"links": (1.0, 2.0)}, r"links must have 3 entries \(one per joint\)"),
        ({"point": (float("nan"), 0.0)}, r"point must be finite"),
        ({"point": (1.0, 2.0, 3.0)}, r"point must have shape \(2,\)"),
        ({"point": [[1.0, 2.0]]}, r"point must have shape \(2,\)"),
        ({"physical": [(0.0, 1.0)]}, r"physical must be None or a sequence of 3"),
        ({"physical": [(1.0, 0.0), None, None]}, r"physical\[0\] \(joint 1\): lo must be <= hi"),
        ({"physical": [None, (0.0, 7.0), None]}, r"physical\[1\] \(joint 2\): a joint range"),
        ({"physical": [None, None, (math.nan, 1.0)]}, r"physical\[2\] \(joint 3\) lo must be"),
        ({"physical": [None, None, (1.0,)]}, r"physical\[2\] \(joint 3\) must be None or a pair"),
        ({"samples": 3}, r"samples must be >= 16"),
        ({"max_step": 0.0}, r"max_step must be positive"),
        ({"max_step": 4.0}, r"max_step must be positive and below 3.14"),
        ({"max_step": math.inf}, r"max_step must be a finite number"),
    ],
)
def test_preimage_rejects_bad_input(kwargs, match):
    args = {"links": (1.0, 2.0, 1.0), "point": (1.0, 1.0)} | kwargs
    with pytest.raises(ValueError, match=match):
        preimage(**args)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"links": (1.0, 0.0, 1.0)}, r"links\[1\] \(l2\) must be positive"),
        ({"q0": (0.0, math.nan, 0.0)}, r"q0 must be finite"),
        ({"q0": (0.0, 0.0)}, r"q0 must have shape \(3,\)"),
        ({"step": 0.0}, r"step must be positive"),
        ({"step": math.nan}, r"step must be a finite number"),
        ({"max_steps": 0}, r"max_steps must be >= 1"),
        ({"singular_tol": -1.0}, r"singular_tol must be >= 0"),
    ],
)
def test_trace_rejects_bad_input(kwargs, match):
    args = {"links": (1.0, 2.0, 1.0), "q0": (0.1, 1.0, 1.0)} | kwargs
    with pytest.raises(ValueError, match=match):
        trace_null_vector(**args)


def test_wrong_kinds_raise_type_error():
    with pytest.raises(TypeError, match="links must be a sequence of 3 numbers"):
        preimage("abc", (1.0, 1.0))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="samples must be an integer"):
        preimage((1.0, 2.0, 1.0), (1.0, 1.0), samples=100.5)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"physical\[0\] \(joint 1\) lo must be a number"):
        preimage((1.0, 2.0, 1.0), (1.0, 1.0), [("a", 1.0), None, None])  # type: ignore[list-item]
    with pytest.raises(TypeError, match="max_steps must be an integer"):
        trace_null_vector((1.0, 2.0, 1.0), (0.1, 1.0, 1.0), max_steps=1.5)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: SelfMotionManifold(np.zeros((0, 3)), True), r"SelfMotionManifold.q must have"),
        (lambda: SelfMotionManifold(np.zeros((2, 2)), True), r"SelfMotionManifold.q must have"),
        (lambda: SelfMotionManifold(np.array([[0.0, math.nan, 0.0]]), True), r"q must be finite"),
        (lambda: NullTrace(np.zeros((1, 3)), "done"), r"NullTrace.status must be one of"),
        (lambda: SelfMotionManifold(np.zeros((1, 3)), True).projection(0), r"joint must be 1"),
    ],
)
def test_data_types_reject_bad_values(build, match):
    with pytest.raises(ValueError, match=match):
        build()
