"""Exact membership tests for W0, W1, W2, W3 and WF, from definitions (1)-(4).

Every test is a family of 2R reachability tests: with one joint ``i`` held at
``theta``, the other two joints form a 2R arm with a closed-form inverse. As
``theta`` runs over an interval, whether some configuration within the joint
ranges reaches a point ``x`` can only change at *breakpoints*: where the 2R
sub-chain is at full stretch or folded (the point leaves its reach) or where
one of the two free joints sits on one of its limits. Each breakpoint solves
``cos(theta - phi) = c`` in closed form. Between consecutive breakpoints the
answer is constant, and the set of good ``theta`` is closed, so testing one
interior sample of every sub-interval decides

* ``x in W0``: *some* ``q1`` in ``A1`` works with ``q2 in A2, q3 in A3``;
* ``x in Wi``: *every* ``theta`` in ``A_i`` works with the other joints in
  their physical limits (definition (3), the paper's Condition 2 on the whole
  pre-image).

The answer is exact up to floating point for points that are not on a
boundary. Angles are in radians.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from . import validation as check
from .kinematics import ik_2r
from .names import FAILURE_TOLERANT, PRE_FAILURE, check_region_name, locked_joint
from .robot import JointLimits, Robot
from .tolerances import GOLDEN, ONE_PASS_SAMPLES, TWO_PI

__all__ = [
    "locked_configurations",
    "locked_feasible",
    "in_w0",
    "in_wi",
    "region_contains",
    "check_region_name",
    "lock_angle_report",
]

Array = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
Ranges = Sequence[JointLimits]


def locked_feasible(
    links: Sequence[float], points: Array, locked: int, theta: Array, ranges: Ranges
) -> BoolArray:
    """Whether some configuration with ``q_locked = theta`` reaches each point.

    Parameters
    ----------
    links : sequence of 3 floats
    points : ndarray, shape (N, 2)
    locked : int
        The held joint, 1, 2 or 3.
    theta : ndarray, shape (N, K)
        Angles (radians) of the held joint, ``K`` per point.
    ranges : sequence of 3 JointLimits
        Ranges of the two free joints (the entry of the held joint is ignored).

    Returns
    -------
    ndarray of bool, shape (N, K)

    Examples
    --------
    >>> free = [JointLimits.full()] * 3
    >>> locked_feasible([1, 1, 1], np.array([[3.0, 0.0]]), 1, np.array([[0.0, 0.5]]), free)
    array([[ True, False]])
    """
    good, _ = _locked_branches(links, points, locked, theta, ranges)
    return np.any(good, axis=-1)


def locked_configurations(
    links: Sequence[float], points: Array, locked: int, theta: Array, ranges: Ranges
) -> tuple[BoolArray, Array]:
    """Both elbow solutions with ``q_locked = theta``: which lie in the ranges, and their ``q``.

    Returns ``good`` of shape (N, K, 2) and ``q`` of shape (N, K, 2, 3) (radians).
    """
    good, (qa, qb, ja, jb) = _locked_branches(links, points, locked, theta, ranges)
    q = np.empty(qa.shape + (3,))
    q[..., locked - 1] = theta[..., None]
    q[..., ja - 1] = qa
    q[..., jb - 1] = qb
    return good, q


def _locked_branches(
    links: Sequence[float], points: Array, locked: int, theta: Array, ranges: Ranges
) -> tuple[BoolArray, tuple[Array, Array, int, int]]:
    """:func:`locked_configurations` without assembling ``q``: ``good`` and ``(qa, qb, ja, jb)``.

    ``qa``, ``qb`` (N, K, 2) are the angles of the free joints ``ja`` and ``jb``.
    """
    l1, l2, l3 = (float(v) for v in links)
    x = points[:, None, :]  # broadcast against theta by each operation
    if locked == 1:
        base = l1 * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        a1, a2, ok = ik_2r(l2, l3, x - base)
        qa = a1 - theta[..., None]
        qb = a2
        ja, jb = 2, 3
    elif locked == 2:
        sx = l1 + l2 * np.cos(theta)
        sy = l2 * np.sin(theta)
        smag = np.hypot(sx, sy)
        phis = np.arctan2(sy, sx)[..., None]
        a1, a2, ok = ik_2r(smag, l3, x)
        qa = a1 - phis
        qb = a2 + phis - theta[..., None]
        ja, jb = 1, 3
    elif locked == 3:
        tx = l2 + l3 * np.cos(theta)
        ty = l3 * np.sin(theta)
        tmag = np.hypot(tx, ty)
        phit = np.arctan2(ty, tx)[..., None]
        a1, a2, ok = ik_2r(l1, tmag, x)
        qa = a1
        qb = a2 - phit
        ja, jb = 1, 2
    else:  # pragma: no cover - callers pass 1, 2 or 3
        raise ValueError(f"locked joint must be 1, 2 or 3, got {locked!r}")
    reach = np.asarray(ok, dtype=bool)[..., None]
    good = _within(qa, ranges[ja - 1], reach) & _within(qb, ranges[jb - 1], reach)
    return reach & good, (qa, qb, ja, jb)


def _within(q: Array, lim: JointLimits, where: BoolArray) -> BoolArray:
    """:func:`~ftws.angles.in_interval` of ``q`` on ``lim`` where ``where`` holds (else anything).

    Angles elsewhere are NaN (unreachable branches) and are replaced before
    the ``mod``, which is slow on NaN; the others get in_interval's operations.
    """
    if lim.span >= TWO_PI:
        return np.ones(q.shape, dtype=bool)
    return np.mod(np.where(where, q - lim.lower, 0.0), TWO_PI) <= lim.span


def _cos_roots(phi: Array, c: Array) -> Array:
    """Solutions ``theta`` of ``cos(theta - phi) = c``, shape ``c.shape + (2,)``, NaN where none."""
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(c) & (np.abs(c) <= 1.0)
        d = np.arccos(np.where(ok, c, 0.0))  # within [-1, 1]
    roots = np.empty(np.broadcast_shapes(phi.shape, c.shape) + (2,))
    roots[..., 0] = np.where(ok, phi + d, np.nan)
    roots[..., 1] = np.where(ok, phi - d, np.nan)
    return roots


def _safe_div(num: Array, den: Array) -> Array:
    pos = den > 0
    return np.where(pos, num / np.where(pos, den, 1.0), np.nan)


@functools.lru_cache(maxsize=4096)
def _cos_sin(b: float) -> tuple[float, float]:
    """``np.cos(b)``, ``np.sin(b)`` of a limit (numpy's floats, made once per value)."""
    return float(np.cos(b)), float(np.sin(b))


@functools.lru_cache(maxsize=4096)
def _angle(w: complex) -> float:
    """``np.angle(w)`` (numpy's float, made once per value)."""
    return float(np.angle(w))


def _breakpoints(links: Sequence[float], points: Array, locked: int, ranges: Ranges) -> Array:
    """All held-joint angles where reachability of each point may change, shape (N, M)."""
    l1, l2, l3 = (float(v) for v in links)
    px, py = points[:, 0], points[:, 1]
    r = np.hypot(px, py)
    phix = np.arctan2(py, px)
    rr = r * r  # the terms shared by several breakpoints, made once
    phis: list[Array] = []
    cs: list[Array] = []

    def add(phi: Array, c: Array) -> None:  # both of shape (N,)
        phis.append(phi)
        cs.append(c)

    def limit_ends(joint: int) -> tuple[float, ...]:
        return ranges[joint - 1].ends()

    if locked == 1:
        den = _Divisor(2 * l1 * r)
        for reach in {l2 + l3, abs(l2 - l3)}:
            add(phix, den.divide(rr + l1 * l1 - reach * reach))
        two_r = 2 * r
        for b in limit_ends(2):
            cb, sb = _cos_sin(b)
            w = complex(l1 + l2 * cb, l2 * sb)
            c = _safe_div(rr + abs(w) ** 2 - l3 * l3, two_r * abs(w))
            add(phix - _angle(w), c)
        for b in limit_ends(3):
            rho2 = l2 * l2 + l3 * l3 + 2 * l2 * l3 * _cos_sin(b)[0]
            add(phix, den.divide(rr + l1 * l1 - rho2))
    elif locked == 2:
        zero = np.zeros_like(r)
        for s in (r + l3, np.abs(r - l3)):
            add(zero, (s * s - l1 * l1 - l2 * l2) / (2 * l1 * l2))
        for b in limit_ends(1):
            cb, sb = _cos_sin(b)
            yx, yy = px - l1 * cb, py - l1 * sb
            ry = np.hypot(yx, yy)
            c = _safe_div(ry * ry + l2 * l2 - l3 * l3, 2 * l2 * ry)
            add(np.arctan2(yy, yx) - b, c)
        for b in limit_ends(3):
            cb, sb = _cos_sin(b)
            v = complex(l2 + l3 * cb, l3 * sb)
            if abs(v) > 0:
                c = (rr - l1 * l1 - abs(v) ** 2) / (2 * l1 * abs(v))
                add(np.full_like(r, -_angle(v)), c)
    else:
        zero = np.zeros_like(r)
        for t in (r + l1, np.abs(r - l1)):
            add(zero, (t * t - l2 * l2 - l3 * l3) / (2 * l2 * l3))
        for b in limit_ends(1):
            cb, sb = _cos_sin(b)
            ry2 = (px - l1 * cb) ** 2 + (py - l1 * sb) ** 2
            add(zero, (ry2 - l2 * l2 - l3 * l3) / (2 * l2 * l3))
        for b in limit_ends(2):
            cb, sb = _cos_sin(b)
            w = complex(l1 + l2 * cb, l2 * sb)
            if abs(w) > 0:
                c = (rr - abs(w) ** 2 - l3 * l3) / (2 * l3 * abs(w))
                add(np.full_like(r, _angle(w) - b), c)
    if not cs:
        return np.empty((len(points), 0))
    # One root computation for every breakpoint family: (N, m) -> (N, 2 m).
    roots = _cos_roots(np.stack(phis, axis=1), np.stack(cs, axis=1))
    return roots.reshape(len(points), -1)


class _Divisor:
    """:func:`_safe_div` by one denominator, its test made once for several numerators."""

    def __init__(self, den: Array) -> None:
        self.pos = den > 0
        self.den = np.where(self.pos, den, 1.0)

    def divide(self, num: Array) -> Array:
        return np.where(self.pos, num / self.den, np.nan)


def _quantified(
    links: Sequence[float],
    points: npt.ArrayLike,
    locked: int,
    interval: JointLimits,
    ranges: Ranges,
    every: bool,
) -> BoolArray:
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return np.zeros(0, dtype=bool)
    lo, hi, valid = _subinterval_grid(links, pts, locked, interval, ranges)
    if int(valid.sum()) <= ONE_PASS_SAMPLES:
        ok = _feasible_where(links, pts, locked, interval, ranges, lo, hi, valid)
        if every:
            return np.all(ok | ~valid, axis=1)
        return np.any(ok & valid, axis=1)
    # Two passes: first each point's widest sub-interval, where a point is most
    # often decided (for "every" where it fails, for "some" where it holds);
    # then the other sub-intervals of the points still open. Each sample is the
    # one of a single pass, so the answers are too.
    n = len(pts)
    rows = np.arange(n)
    widest = np.where(valid, hi - lo, -1.0).argmax(axis=1)
    first = np.zeros(valid.shape, dtype=bool)
    first[rows, widest] = valid[rows, widest]
    ok = _feasible_where(links, pts, locked, interval, ranges, lo, hi, first)
    decided = (first & (ok != every)).any(axis=1)
    rest = valid & ~first
    rest[decided] = False
    ok |= _feasible_where(links, pts, locked, interval, ranges, lo, hi, rest)
    if every:
        return ~decided & np.all(ok | ~valid, axis=1)
    return decided | np.any(ok & valid, axis=1)


def _subinterval_grid(
    links: Sequence[float], pts: Array, locked: int, interval: JointLimits, ranges: Ranges
) -> tuple[Array, Array, BoolArray]:
    """Sub-intervals of ``interval`` between breakpoints, as offsets from its start.

    Returns ``lo``, ``hi`` (N, M) offsets (radians) and ``valid`` (N, M).
    """
    span = interval.span
    # interval_offset of the breakpoints (NaN where there is none), inside (0, span).
    u = _breakpoints(links, pts, locked, ranges) - interval.lower
    known = np.isfinite(u)
    u = np.mod(np.where(known, u, 0.0), TWO_PI)  # np.mod is slow on NaN
    u = np.where(known & (u > 0) & (u < span), u, np.nan)
    n = len(pts)
    u = np.concatenate([np.zeros((n, 1)), u, np.full((n, 1), span)], axis=1)
    u.sort(axis=1)  # NaN sorts last
    # Columns past the most breakpoints any point has are NaN everywhere: drop them.
    u = u[:, : max(2, int(np.isfinite(u).sum(axis=1).max()))]
    lo, hi = u[:, :-1], u[:, 1:]
    return lo, hi, np.isfinite(lo) & np.isfinite(hi)


def _feasible_where(
    links: Sequence[float],
    pts: Array,
    locked: int,
    interval: JointLimits,
    ranges: Ranges,
    lo: Array,
    hi: Array,
    where: BoolArray,
) -> BoolArray:
    """Whether the held angle works throughout each sub-interval ``where`` holds, (N, M).

    Each is tested at one interior sample; False where ``where`` does not
    hold. Only those sub-intervals are sampled (a third to a half of the grid
    is NaN): their samples as one column, each with its point (the same
    operations on each element as on the whole grid).
    """
    ok = np.zeros(where.shape, dtype=bool)
    rows = np.nonzero(where)[0]
    if len(rows) == 0:
        return ok
    lo_w, hi_w = lo[where], hi[where]
    theta = (interval.lower + (lo_w + GOLDEN * (hi_w - lo_w)))[:, None]
    ok[where] = locked_feasible(links, pts[rows], locked, theta, ranges)[:, 0]
    return ok


def _subintervals(
    links: Sequence[float], pts: Array, locked: int, interval: JointLimits, ranges: Ranges
) -> tuple[Array, Array, BoolArray, BoolArray]:
    """Sub-intervals of ``interval`` between breakpoints, as offsets from its start.

    Returns ``lo``, ``hi`` (N, M) offsets (radians), ``valid`` (N, M) and
    ``ok`` (N, M): whether the held angle works throughout the sub-interval
    (False where it is not valid).
    """
    lo, hi, valid = _subinterval_grid(links, pts, locked, interval, ranges)
    return lo, hi, valid, _feasible_where(links, pts, locked, interval, ranges, lo, hi, valid)


def lock_angle_report(
    robot: Robot, region: str, point: Sequence[float]
) -> tuple[list[tuple[float, float, bool]], list[Array]]:
    """Which held angles reach ``point``, interval by interval, with a configuration for each.

    For ``"W0"`` joint 1 is held over ``A1`` with joints 2 and 3 in their
    artificial limits; for ``"W1"``-``"W3"`` joint ``i`` is locked over ``A_i``
    and the others move within their physical limits.

    Returns
    -------
    intervals : list of (lo, hi, reachable)
        Consecutive sub-intervals of the held joint's range, in radians.
    configurations : list of ndarray, shape (3,) or empty
        For each interval, a configuration (radians) that reaches the point
        with the held joint inside the interval, or an empty array.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> spans, _ = lock_angle_report(robot, "W3", [3.0, 0.0])
    >>> [ok for _, _, ok in spans]  # joint 3 locked near 0 reaches it, near +-150 not
    [False, True, False]
    """
    check_region_name(region)
    if region == FAILURE_TOLERANT:
        raise ValueError("lock_angle_report takes W0, W1, W2 or W3, got 'WF'")
    pts = np.asarray(point, dtype=float).reshape(1, 2)
    if region == PRE_FAILURE:
        held, ranges = 1, robot.artificial
    else:
        held = locked_joint(region)
        ranges = robot.ranges_locked(held)
    interval = robot.artificial[held - 1]
    lo, hi, valid, ok = _subintervals(robot.links, pts, held, interval, ranges)
    lo, hi, ok = lo[0][valid[0]], hi[0][valid[0]], ok[0][valid[0]]
    sample = interval.lower + lo + GOLDEN * (hi - lo)
    good, q = locked_configurations(robot.links, pts, held, sample[None], ranges)
    spans: list[tuple[float, float, bool]] = []
    configs: list[Array] = []
    for k in range(len(lo)):
        a, b = interval.lower + lo[k], interval.lower + hi[k]
        if spans and spans[-1][2] == bool(ok[k]):
            spans[-1] = (spans[-1][0], b, spans[-1][2])
            continue
        spans.append((float(a), float(b), bool(ok[k])))
        branch = np.flatnonzero(good[0, k])
        configs.append(q[0, k, branch[0]] if len(branch) else np.empty(0))
    return spans, configs


def in_w0(robot: Robot, points: npt.ArrayLike) -> BoolArray:
    """Exact test of ``x in W0 = f(C_A)`` for each point.

    Parameters
    ----------
    robot : Robot
    points : array_like, shape (N, 2)

    Returns
    -------
    ndarray of bool, shape (N,)

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 1, 1], [(-10, 10)] * 3)
    >>> in_w0(robot, [[2.99, 0.0], [2.9, 0.0]]).tolist()  # the arm stays nearly straight
    [True, False]
    """
    art = robot.artificial
    return _quantified(robot.links, points, 1, art[0], art, every=False)


def in_wi(robot: Robot, joint: int, points: npt.ArrayLike) -> BoolArray:
    """Exact test of ``x in W_joint``: reachable for every lock angle in ``A_joint``.

    After joint ``joint`` locks at any angle of its artificial range, the other
    joints move within their physical limits (or freely).

    Parameters
    ----------
    robot : Robot
    joint : int
        1, 2 or 3.
    points : array_like, shape (N, 2)

    Returns
    -------
    ndarray of bool, shape (N,)

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> in_wi(robot, 3, [[2.0, 0.0], [3.5, 0.0]]).tolist()  # W3 is a thin annulus
    [True, False]
    """
    joint = check.joint(joint)
    ranges = robot.ranges_locked(joint)
    return _quantified(robot.links, points, joint, robot.artificial[joint - 1], ranges, every=True)


def region_contains(robot: Robot, name: str, points: npt.ArrayLike) -> BoolArray:
    """Exact membership of points in a region ``"W0"``, ``"W1"``, ``"W2"``, ``"W3"`` or ``"WF"``.

    ``WF`` is ``W0`` intersected with ``W_i`` for every ``i`` in ``robot.failures``.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> region_contains(robot, "WF", [[0.0, 0.0]]).tolist()
    [False]
    """
    check_region_name(name)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if name == PRE_FAILURE:
        return in_w0(robot, pts)
    if name != FAILURE_TOLERANT:
        return in_wi(robot, locked_joint(name), pts)
    result = in_w0(robot, pts)
    for joint in robot.failures:
        idx = np.flatnonzero(result)
        if len(idx) == 0:
            break
        result[idx] = in_wi(robot, joint, pts[idx])
    return result
