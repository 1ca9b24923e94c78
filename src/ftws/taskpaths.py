"""Paths after a failure: whether the healthy joints can follow a path once a joint locks.

Definition (``MATH.md``, "Tasks"). Lock joint ``i`` at ``theta``. The two
healthy joints form a 2R arm: for ``i = 1`` links ``l2, l3`` based at
``l1 e(theta)``; for ``i = 2`` links ``|s|, l3`` with ``s = l1 + l2 e(theta)``
in link 1's frame; for ``i = 3`` links ``l1, |t|`` with ``t = l2 + l3 e(theta)``.
Its inverse has two elbow branches (``b = 0``: elbow angle in ``[0, pi]``,
``b = 1``: in ``[-pi, 0]``), each continuous on the closed annulus the 2R
reaches. Branch ``b`` is *usable* at a point when the point is in the annulus
and both healthy joint values of that branch lie in their physical limits
``B``. Changing branch means passing through the 2R's singular circles (the
annulus boundary), which is off the path, so a continuous motion that keeps
the tip on the path stays on one branch. Hence:

    a polyline path is *failure tolerant for joint i* when for every
    ``theta`` in ``A_i`` one branch is usable along the whole path.

The joint may lock anywhere along the path, so the whole path is asked of
one branch (a lock at the first vertex leaves all of it to follow). Without
physical limits both branches are usable wherever the point is reachable, and
the definition reduces to the pointwise one: the path lies in ``W_i``.

Exact computation. For one branch at one ``theta`` the usable set is an
intersection of constraint regions: the annulus, and for each healthy joint
``j`` the set where the branch's ``q_j`` lies in ``B_j``. Inside the annulus
each constraint region is bounded by arcs of *critical circles*: the locus
where the 2R's joint ``j`` equals a limit ``b_j`` is a circle (fix two joints
of a 3R arm and the tip runs on a circle). A segment stays inside an
intersection exactly when it stays inside each region, so for one segment the
verdict "usable along the segment" can change with ``theta`` only when

1. an end of the segment crosses a critical circle, or
2. the segment becomes tangent to a critical circle (the contact point on
   the segment),

or when an end of a limit arc (always on the annulus boundary) crosses the
segment; but then the segment crosses the annulus boundary, so for nearby
lock angles part of it is out of reach for both branches and the verdict
stays "not usable". Corners where two constraints meet need no event of
their own. Every critical circle has centre ``c0 + c1 e(theta)`` and radius
``|k + |g0 + g1 e(theta)||`` (one of the two moves), so each event solves
``cos(theta - phi) = c`` in closed form. Between consecutive events the
verdict is constant and the set of good ``theta`` is closed, so one sample of
every sub-interval decides, as :mod:`ftws.membership` does for points; the
path's verdict at ``theta`` is then "some branch is usable on every segment".
At one ``theta`` the verdict itself is exact: the segment is cut where it
crosses the critical circles (a quadratic each) and the middle of every
piece is tested with the closed-form inverse.

Angles are in radians and lengths in the units of the link lengths. Paths
are arrays of vertices, shape ``(N, 2)``. The verdicts are exact up to
floating point for lock angles that are not on an event, like the membership
tests; a path that meets a singular circle for a whole interval of lock
angles (the base of ``L = [2, 1, 1]``, which joint 1's annulus always passes
through) could change branch there, and the definition does not count that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import validation
from .angles import in_interval, interval_offset
from .membership import locked_configurations
from .names import JOINTS
from .robot import JointLimits, Robot
from .tolerances import GOLDEN, ON_SEGMENT_SLACK, ROOT_COS_SLACK

__all__ = ["PathBreak", "PathVerdict", "branch_stretches", "path_after_failure"]

Array = npt.NDArray[np.float64]
Complex = npt.NDArray[np.complex128]
Stretch = tuple[float, float]

#: Points evaluated at once (bounds the memory of the vectorised tests).
_CHUNK = 1 << 18
#: Name of each branch, by index.
BRANCHES = ("elbow angle >= 0", "elbow angle <= 0")


@dataclass(frozen=True)
class PathBreak:
    """Lock angles of one joint after which no elbow branch follows the whole path.

    Attributes
    ----------
    joint : int
        The locked joint (1, 2 or 3).
    lock_range : (float, float)
        The failing lock angles, radians, an open interval ``(lo, hi)`` of
        ``A_joint`` (``lo`` from ``A_joint``'s lower limit upwards, so it may
        exceed pi; ``lo == hi`` only when ``A_joint`` is a single angle).
    lock_angle : float
        A lock angle inside ``lock_range`` (radians) at which the fields
        below were evaluated.
    branch : int
        The branch that gets furthest along the path from its start (0: elbow
        angle ``>= 0``, 1: ``<= 0``).
    s : float
        Arc length from the path's first vertex where that branch breaks: the
        motion can follow the path on ``[0, s]`` and no further.
    point : (float, float)
        The path's point at arc length ``s``.
    cause : str
        Why the branch breaks there: out of reach, or which joint passes which
        physical limit.
    stretches : tuple of 2 tuples of (s0, s1)
        For each branch, the stretches of the path (arc length) where it is
        not usable at ``lock_angle``.
    """

    joint: int
    lock_range: tuple[float, float]
    lock_angle: float
    branch: int
    s: float
    point: tuple[float, float]
    cause: str
    stretches: tuple[tuple[Stretch, ...], tuple[Stretch, ...]]


@dataclass(frozen=True)
class PathVerdict:
    """Whether a path survives the failure of one joint (see :func:`path_after_failure`).

    Attributes
    ----------
    joint : int
    ok : bool
        One elbow branch follows the whole path for every lock angle in
        ``A_joint``.
    breaks : tuple of PathBreak
        The failing lock-angle intervals, in order along ``A_joint``.
    length : float
        Arc length of the path.
    lock_intervals : int
        How many lock-angle sub-intervals (between events) were decided.
    """

    joint: int
    ok: bool
    breaks: tuple[PathBreak, ...]
    length: float
    lock_intervals: int


# -- critical circles ---------------------------------------------------------------


@dataclass(frozen=True)
class _Circle:
    """Centre ``c0 + c1 z`` and radius ``|k + |g0 + g1 z||`` with ``z = e^{i theta}``."""

    c0: complex
    c1: complex
    g0: complex
    g1: complex
    k: float
    joint: int  # 0: the annulus boundary; else the healthy joint at limit `limit`
    limit: float

    def center(self, z: Complex) -> Complex:
        return self.c0 + self.c1 * z

    def radius(self, z: Complex) -> Array:
        return np.abs(self.k + np.abs(self.g0 + self.g1 * z))


def _e(angle: float) -> complex:
    return complex(math.cos(angle), math.sin(angle))


def _circles(links: Sequence[float], locked: int, ranges: Sequence[JointLimits]) -> list[_Circle]:
    """The annulus boundary and the limit loci of the 2R arm left when ``locked`` fails."""
    l1, l2, l3 = (float(v) for v in links)
    nan = math.nan
    ends = {j: ranges[j - 1].ends() for j in JOINTS}
    if locked == 1:  # 2R l2, l3 based at l1 e(theta): everything turns with theta
        out = [_Circle(0, l1, l2 + l3, 0, 0, 0, nan), _Circle(0, l1, abs(l2 - l3), 0, 0, 0, nan)]
        out += [_Circle(0, l1 + l2 * _e(b), l3, 0, 0, 2, b) for b in ends[2]]
        out += [_Circle(0, l1, abs(l2 + l3 * _e(b)), 0, 0, 3, b) for b in ends[3]]
    elif locked == 2:  # 2R |s|, l3 at the base, s = l1 + l2 e(theta)
        out = [_Circle(0, 0, l1, l2, l3, 0, nan), _Circle(0, 0, l1, l2, -l3, 0, nan)]
        out += [_Circle(l1 * _e(b), l2 * _e(b), l3, 0, 0, 1, b) for b in ends[1]]
        out += [_Circle(0, 0, l1, l2 + l3 * _e(b), 0, 3, b) for b in ends[3]]
    else:  # 2R l1, |t| at the base, t = l2 + l3 e(theta)
        out = [_Circle(0, 0, l2, l3, l1, 0, nan), _Circle(0, 0, l2, l3, -l1, 0, nan)]
        out += [_Circle(l1 * _e(b), 0, l2, l3, 0, 1, b) for b in ends[1]]
        out += [_Circle(0, 0, l1 + l2 * _e(b), l3 * _e(b), 0, 2, b) for b in ends[2]]
    return out


# -- events: closed-form lock angles where a segment's verdict may change ------------


def _re_roots(w: Complex, c: Array) -> Array:
    """Solutions ``theta`` of ``Re(w e^{i theta}) = c``, shape (..., 2), NaN where none."""
    w, c = np.broadcast_arrays(np.asarray(w, dtype=complex), np.asarray(c, dtype=float))
    aw = np.abs(w)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = c / aw  # huge or NaN where |w| is tiny: no root there
    ok = (aw > 0) & np.isfinite(ratio) & (np.abs(ratio) <= 1.0 + ROOT_COS_SLACK)
    d = np.arccos(np.clip(np.where(ok, ratio, 0.0), -1.0, 1.0))
    base = -np.angle(w)
    roots = np.stack([base + d, base - d], axis=-1)
    return np.where(ok[..., None], roots, np.nan)


def _radius_events(circle: _Circle, dist: Array) -> Array:
    """Angles where the (fixed-centre) circle's radius equals ``dist``, shape (..., 4)."""
    w = np.conj(circle.g0) * circle.g1
    base = abs(circle.g0) ** 2 + abs(circle.g1) ** 2
    out = []
    for m in (dist - circle.k, -dist - circle.k):  # |k + m| = dist with m = |g0 + g1 z| >= 0
        m = np.where(m >= 0, m, np.nan)
        out.append(_re_roots(np.full(np.shape(dist), w), (m * m - base) / 2))
    return np.concatenate(out, axis=-1)


def _vertex_events(circle: _Circle, points: Complex) -> Array:
    """Lock angles where each point lies on the circle, shape (N, M)."""
    if circle.c1 != 0:  # moving centre, constant radius
        radius = abs(circle.k + abs(circle.g0))
        rel = points - circle.c0
        c = (np.abs(rel) ** 2 + abs(circle.c1) ** 2 - radius**2) / 2
        return _re_roots(np.conj(rel) * circle.c1, c)
    return _radius_events(circle, np.abs(points - circle.c0))


def _param(p: Complex, v: Complex, x: Complex) -> Array:
    """Parameter ``u`` of the projection of ``x`` on the line ``p + u v``."""
    return np.real(np.conj(v) * (x - p)) / np.abs(v) ** 2


def _on_segment(u: Array) -> npt.NDArray[np.bool_]:
    return (u >= -ON_SEGMENT_SLACK) & (u <= 1.0 + ON_SEGMENT_SLACK)


def _tangent_events(circle: _Circle, p: Complex, v: Complex) -> Array:
    """Lock angles where the segment ``p + u v`` (u in [0, 1]) touches the circle, (K, M)."""
    n = 1j * v / np.abs(v)  # unit normal
    d = np.real(np.conj(n) * p)
    if circle.c1 != 0:  # moving centre: signed distance = +-radius
        radius = abs(circle.k + abs(circle.g0))
        off = np.real(np.conj(n) * circle.c0) - d
        w = np.conj(n) * circle.c1
        out = []
        for sign in (1.0, -1.0):
            roots = _re_roots(w, sign * radius - off)
            z = np.exp(1j * np.nan_to_num(roots))
            contact = circle.center(z) - sign * radius * n[:, None]
            out.append(
                np.where(_on_segment(_param(p[:, None], v[:, None], contact)), roots, np.nan)
            )
        return np.concatenate(out, axis=-1)
    dist = np.abs(np.real(np.conj(n) * circle.c0) - d)
    roots = _radius_events(circle, dist)
    foot = _on_segment(_param(p, v, np.full_like(p, circle.c0)))
    return np.where(foot[:, None], roots, np.nan)


def _segment_events(circles: list[_Circle], vertices: Complex) -> Array:
    """All event angles of every segment of the polyline, shape (K, M), NaN padded."""
    p, v = vertices[:-1], np.diff(vertices)
    at_vertex = [_vertex_events(c, vertices) for c in circles]
    ends = np.concatenate(at_vertex, axis=1) if at_vertex else np.empty((len(vertices), 0))
    out = [ends[:-1], ends[1:]]
    out += [_tangent_events(c, p, v) for c in circles]
    return np.concatenate(out, axis=1)


# -- the exact verdict at given lock angles ------------------------------------------


def _pieces(
    circles: list[_Circle], p: Complex, v: Complex, theta: Array
) -> tuple[Array, npt.NDArray[np.bool_]]:
    """Cut each segment where it crosses the critical circles at lock angles ``theta``.

    ``p, v`` have shape (K,), ``theta`` (K, S). Returns the cut parameters
    ``u`` (K, S, C + 1) sorted along the segment (0 first, 1 last, NaN
    between for crossings that do not exist) and which entries are finite.
    """
    z = np.exp(1j * theta)
    pk, vk = p[:, None], v[:, None]
    a = np.abs(vk) ** 2
    cuts = [np.zeros(theta.shape + (1,)), np.ones(theta.shape + (1,))]
    for circle in circles:
        rel = pk - circle.center(z)
        b = 2 * np.real(np.conj(vk) * rel)
        c = np.abs(rel) ** 2 - circle.radius(z) ** 2
        disc = b * b - 4 * a * c
        with np.errstate(invalid="ignore"):
            root = np.sqrt(disc)
        u = np.stack([(-b - root) / (2 * a), (-b + root) / (2 * a)], axis=-1)
        cuts.append(np.where((u > 0) & (u < 1), u, np.nan))
    u = np.sort(np.concatenate(cuts, axis=-1), axis=-1)  # NaN sorts last
    return u, np.isfinite(u)


def _usable(
    links: Sequence[float],
    locked: int,
    ranges: Sequence[JointLimits],
    points: Complex,
    theta: Array,
) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.int64]]:
    """Per point and branch: usable, and why not (0: out of reach, j: joint j off B).

    ``points`` and ``theta`` have the same shape; the results add an axis of 2.
    """
    shape = points.shape
    xy = np.stack([points.real.ravel(), points.imag.ravel()], axis=1)
    good = np.empty((len(xy), 2), dtype=bool)
    cause = np.zeros((len(xy), 2), dtype=np.int64)
    th = theta.ravel()
    for start in range(0, len(xy), _CHUNK):
        sl = slice(start, start + _CHUNK)
        g, q = locked_configurations(links, xy[sl], locked, th[sl, None], ranges)
        good[sl] = g[:, 0]
        q = q[:, 0]  # (n, 2, 3)
        why = np.zeros(q.shape[:2], dtype=np.int64)
        for j in (3, 2, 1):  # name the joint nearest the base that is off its limits
            if j == locked:
                continue
            lim = ranges[j - 1]
            off = ~in_interval(q[..., j - 1], lim.lower, lim.span)
            why = np.where(off, j, why)
        why = np.where(np.isnan(q).any(axis=-1), 0, why)
        cause[sl] = why
    return good.reshape(shape + (2,)), cause.reshape(shape + (2,))


def _segment_bad(
    links: Sequence[float],
    locked: int,
    ranges: Sequence[JointLimits],
    circles: list[_Circle],
    p: Complex,
    v: Complex,
    theta: Array,
) -> npt.NDArray[np.bool_]:
    """Whether each branch fails somewhere on segment k at lock angle theta[k, s], (K, S, 2)."""
    u, valid = _pieces(circles, p, v, theta)
    mid = 0.5 * (u[..., :-1] + u[..., 1:])
    ok = valid[..., :-1] & valid[..., 1:]
    mid = np.where(ok, mid, 0.0)
    pts = p[:, None, None] + mid * v[:, None, None]
    th = np.broadcast_to(theta[..., None], pts.shape)
    good, _ = _usable(links, locked, ranges, pts, th)
    bad = ok[..., None] & ~good
    return np.any(bad, axis=-2)


def _stretches_at(
    links: Sequence[float],
    locked: int,
    ranges: Sequence[JointLimits],
    circles: list[_Circle],
    vertices: Complex,
    theta: float,
) -> list[list[tuple[float, float, int]]]:
    """Per branch, the stretches ``(s0, s1, cause)`` of the path where it is not usable."""
    p, v = vertices[:-1], np.diff(vertices)
    start = np.concatenate([[0.0], np.cumsum(np.abs(v))])
    u, valid = _pieces(circles, p, v, np.full((len(p), 1), float(theta)))
    u, valid = u[:, 0], valid[:, 0]
    ok = valid[:, :-1] & valid[:, 1:]
    mid = np.where(ok, 0.5 * (u[:, :-1] + u[:, 1:]), 0.0)
    good, cause = _usable(
        links, locked, ranges, p[:, None] + mid * v[:, None], np.full(mid.shape, theta)
    )
    seg_len = np.abs(v)[:, None]
    s0 = start[:-1, None] + np.where(ok, u[:, :-1], 0.0) * seg_len
    s1 = start[:-1, None] + np.where(ok, u[:, 1:], 0.0) * seg_len
    out: list[list[tuple[float, float, int]]] = []
    for b in (0, 1):
        bad = ok & ~good[..., b]
        rows, cols = np.nonzero(bad)  # row-major: in order along the path
        merged: list[tuple[float, float, int]] = []
        for r, c in zip(rows, cols):
            a0, a1 = float(s0[r, c]), float(s1[r, c])
            if merged and a0 <= merged[-1][1]:
                merged[-1] = (merged[-1][0], max(a1, merged[-1][1]), merged[-1][2])
            else:
                merged.append((a0, a1, int(cause[r, c, b])))
        out.append(merged)
    return out


# -- lock-angle intervals ------------------------------------------------------------


def _merge(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Union of closed intervals, sorted, touching ones joined."""
    out: list[tuple[float, float]] = []
    for lo, hi in sorted(intervals):
        if out and lo <= out[-1][1]:
            out[-1] = (out[-1][0], max(hi, out[-1][1]))
        else:
            out.append((lo, hi))
    return out


def _intersect(
    a: list[tuple[float, float]], b: list[tuple[float, float]], allow_point: bool
) -> list[tuple[float, float]]:
    """Pairwise overlaps of two sorted unions of intervals."""
    out = []
    i = j = 0
    while i < len(a) and j < len(b):
        lo, hi = max(a[i][0], b[j][0]), min(a[i][1], b[j][1])
        if lo < hi or (allow_point and lo == hi):
            out.append((lo, hi))
        if a[i][1] < b[j][1]:
            i += 1
        else:
            j += 1
    return out


def _failing_intervals(
    links: Sequence[float],
    locked: int,
    interval: JointLimits,
    ranges: Sequence[JointLimits],
    vertices: Complex,
) -> tuple[list[tuple[float, float, float]], int]:
    """Failing lock-angle offsets from ``interval.lower``: ``(lo, hi, sample)``; and a count."""
    circles = _circles(links, locked, ranges)
    span = interval.span
    events = interval_offset(_segment_events(circles, vertices), interval.lower)
    events = np.where((events > 0) & (events < span), events, np.nan)
    n_seg = len(vertices) - 1
    cuts = np.concatenate([np.zeros((n_seg, 1)), events, np.full((n_seg, 1), span)], axis=1)
    cuts.sort(axis=1)  # NaN sorts last: every row's finite cuts come first
    cuts = cuts[:, : max(2, int(np.max(np.sum(np.isfinite(cuts), axis=1))))]
    lo, hi = cuts[:, :-1], cuts[:, 1:]
    # Identical event angles leave empty sub-intervals: they are not evaluated.
    valid = np.isfinite(lo) & np.isfinite(hi) & ((hi > lo) | (span == 0))
    p, v = vertices[:-1], np.diff(vertices)
    bad = np.zeros(lo.shape + (2,), dtype=bool)
    rows_per_chunk = max(1, _CHUNK // (lo.shape[1] * (2 * len(circles) + 2)))
    for start in range(0, n_seg, rows_per_chunk):
        sl = slice(start, start + rows_per_chunk)
        sample = interval.lower + np.where(valid[sl], lo[sl] + GOLDEN * (hi[sl] - lo[sl]), 0.0)
        bad[sl] = _segment_bad(links, locked, ranges, circles, p[sl], v[sl], sample)
    per_branch = []
    for b in (0, 1):
        mask = valid & bad[..., b]
        per_branch.append(_merge(list(zip(lo[mask].tolist(), hi[mask].tolist()))))
    pieces = _intersect(per_branch[0], per_branch[1], allow_point=span == 0)
    # Join touching pieces; evaluate each joined interval inside its widest piece.
    joined: list[list[float]] = []
    for start_u, stop_u in pieces:
        inner = start_u + GOLDEN * (stop_u - start_u)
        if joined and start_u <= joined[-1][1]:
            last = joined[-1]
            if stop_u - start_u > last[3]:
                last[2], last[3] = inner, stop_u - start_u
            last[1] = max(last[1], stop_u)
        else:
            joined.append([start_u, stop_u, inner, stop_u - start_u])
    if interval.is_full and len(joined) > 1 and joined[0][0] == 0 and joined[-1][1] == span:
        first, last = joined.pop(0), joined[-1]
        if first[3] > last[3]:
            last[2], last[3] = first[2] + span, first[3]
        last[1] = first[1] + span
    return [(a, b, s) for a, b, s, _ in joined], int(np.count_nonzero(valid))


# -- public API ----------------------------------------------------------------------


def _check_path(path: npt.ArrayLike) -> Complex:
    """The path's vertices as complex numbers, consecutive duplicates dropped."""
    try:
        xy = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"path must be an (N, 2) array of numbers, got {path!r}") from None
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise ValueError(f"path must have shape (N, 2), got {xy.shape}")
    if not np.all(np.isfinite(xy)):
        row = int(np.flatnonzero(~np.all(np.isfinite(xy), axis=1))[0])
        raise ValueError(f"path coordinates must be finite, got {xy[row].tolist()} in row {row}")
    z = xy[:, 0] + 1j * xy[:, 1]
    keep = np.concatenate([[True], z[1:] != z[:-1]]) if len(z) else np.zeros(0, dtype=bool)
    z = z[keep]
    if len(z) < 2:
        raise ValueError(f"path needs at least two distinct vertices, got {len(z)}")
    return z


def _cause_text(cause: int, ranges: Sequence[JointLimits]) -> str:
    if cause == 0:
        return "out of reach of the healthy joints"
    lim = ranges[cause - 1]
    ends = ", ".join(f"{math.degrees(b):.2f}" for b in lim.ends())
    return f"joint {cause} leaves its physical limits [{ends}] deg"


def _point_at(vertices: Complex, s: float) -> tuple[float, float]:
    v = np.diff(vertices)
    lengths = np.abs(v)
    start = np.concatenate([[0.0], np.cumsum(lengths)])
    k = int(np.clip(np.searchsorted(start, s, side="right") - 1, 0, len(v) - 1))
    x = vertices[k] + v[k] * (s - start[k]) / lengths[k]
    return (float(x.real), float(x.imag))


def branch_stretches(
    robot: Robot, path: npt.ArrayLike, joint: int, theta: float
) -> tuple[tuple[Stretch, ...], tuple[Stretch, ...]]:
    """Where each elbow branch is unusable along a path, with joint ``joint`` locked at ``theta``.

    Parameters
    ----------
    robot : Robot
        Its physical limits bound the healthy joints.
    path : array_like, shape (N, 2)
        The path's vertices, in the units of the link lengths.
    joint : int
        The locked joint, 1, 2 or 3.
    theta : float
        The lock angle, radians (any angle; ``A_joint`` does not restrict it).

    Returns
    -------
    tuple of 2 tuples of (s0, s1)
        For branch 0 (elbow angle ``>= 0``) and branch 1 (``<= 0``), the
        stretches of the path, as arc lengths from its first vertex, where the
        branch is out of reach or outside the physical limits. Exact: the
        stretches end where the path crosses a critical circle.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 1, 1], [(0, 0)] * 3)
    >>> branch_stretches(robot, [[1.5, 0.0], [3.5, 0.0]], 1, 0.0)  # reach ends at x = 3
    (((1.5, 2.0),), ((1.5, 2.0),))
    """
    vertices = _check_path(path)
    locked = validation.joint(joint)
    theta = float(theta)
    if not math.isfinite(theta):
        raise ValueError(f"theta must be a finite angle in radians, got {theta!r}")
    ranges = robot.ranges_locked(locked)
    circles = _circles(robot.links, locked, ranges)
    per = _stretches_at(robot.links, locked, ranges, circles, vertices, theta)
    s0 = tuple((a, b) for a, b, _ in per[0])
    s1 = tuple((a, b) for a, b, _ in per[1])
    return s0, s1


def path_after_failure(
    robot: Robot, path: npt.ArrayLike, joints: Sequence[int] | None = None
) -> tuple[PathVerdict, ...]:
    """Whether the healthy joints can follow a polyline path after each joint locks.

    Joint ``i`` may lock at any angle of its artificial range ``A_i``; the
    other two then move within their physical limits. The path survives that
    failure when, for every lock angle, one elbow branch of the remaining 2R
    arm is usable along the whole path (changing branch would pass through
    the 2R's singularity, off the path). The answer is exact: it is decided
    on the sub-intervals of ``A_i`` between closed-form events (a vertex on a
    critical circle, a segment tangent to one), one sample each. The module
    docstring gives the definition and why these events suffice. Without
    physical limits it is the
    pointwise answer: the path lies in ``W_i``.

    Parameters
    ----------
    robot : Robot
    path : array_like, shape (N, 2)
        The path's vertices in order, in the units of the link lengths
        (consecutive duplicates are ignored; at least two distinct vertices).
    joints : sequence of int, optional
        The joints to fail; default ``robot.failures``.

    Returns
    -------
    tuple of PathVerdict
        One per joint, in the order given.

    Raises
    ------
    ValueError
        For a path that is not (N, 2) finite numbers with two distinct
        vertices, or an unknown joint.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 1, 1], [(-10, 10)] * 3, failures=[1])
    >>> (verdict,) = path_after_failure(robot, [[1.0, 1.0], [1.2, 1.1]])
    >>> verdict.joint, verdict.ok, verdict.breaks
    (1, True, ())
    >>> (verdict,) = path_after_failure(robot, [[1.0, 1.0], [3.5, 0.0]])  # leaves the reach
    >>> [round(float(np.degrees(a)), 6) for a in verdict.breaks[0].lock_range]
    [-10.0, 10.0]
    """
    vertices = _check_path(path)
    chosen = robot.failures if joints is None else tuple(validation.joint(j) for j in joints)
    length = float(np.sum(np.abs(np.diff(vertices))))
    out = []
    for joint in chosen:
        ranges = robot.ranges_locked(joint)
        interval = robot.artificial[joint - 1]
        failing, count = _failing_intervals(robot.links, joint, interval, ranges, vertices)
        circles = _circles(robot.links, joint, ranges)
        breaks = []
        for lo, hi, sample in failing:
            theta = interval.lower + sample
            per = _stretches_at(robot.links, joint, ranges, circles, vertices, theta)
            first = [st[0][0] if st else math.inf for st in per]
            branch = int(np.argmax(first))
            if per[branch]:
                s, cause = per[branch][0][0], per[branch][0][2]
                text = _cause_text(cause, ranges)
            else:  # pragma: no cover - a failing sample breaks both branches
                s, text = length, "no break found at the sample angle"
            breaks.append(
                PathBreak(
                    joint=joint,
                    lock_range=(interval.lower + lo, interval.lower + hi),
                    lock_angle=theta,
                    branch=branch,
                    s=float(s),
                    point=_point_at(vertices, s),
                    cause=text,
                    stretches=(
                        tuple((a, b) for a, b, _ in per[0]),
                        tuple((a, b) for a, b, _ in per[1]),
                    ),
                )
            )
        out.append(
            PathVerdict(
                joint=joint,
                ok=not breaks,
                breaks=tuple(breaks),
                length=length,
                lock_intervals=count,
            )
        )
    return tuple(out)
