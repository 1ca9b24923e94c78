"""The joint-space cube's geometry: self-motion manifolds, limit boxes, the lock plane, projections.

The inspector draws a point's self-motion manifolds in the cube of all
configurations ``[-pi, pi]^3`` beside the workspace plane, coloured by
whether they lie inside the artificial box ``C_A`` (:func:`manifold_segments`),
with the boxes ``C_A`` and ``C_B`` as wire frames (:func:`box_segments`) and
the what-if's lock as a plane (:func:`lock_plane`); its projection bars
compare the manifolds' projections onto each joint (:func:`covered_intervals`)
with ``A_i``. Everything here is in **radians**; the texts that speak
degrees are :mod:`ftws.gui.texts`. Where the cube sits in the scene is
:mod:`ftws.gui.layout` (:class:`~ftws.gui.layout.CubeFrame`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .. import validation as check
from ..angles import JointLimits, in_interval, wrap_angle
from ..kinematics import forward_kinematics
from ..membership import locked_configurations
from ..names import N_JOINTS
from ..selfmotion import SelfMotionManifold
from ..tolerances import TWO_PI

__all__ = [
    "box_segments",
    "covered_intervals",
    "interval_pieces",
    "lock_plane",
    "manifold_segments",
]

Array = npt.NDArray[np.float64]
LimitEntry = JointLimits | Sequence[float] | None

#: Cuts of one manifold segment closer than this (segment parameter) are one cut.
_CUT_MERGE = 1e-12
#: A crossing projected back onto the manifold may move at most this multiple of
#: the segment's length (radians); farther, the linear estimate is kept.
_PROJECT_SLACK = 2.0
#: A sub-interval shorter than this (radians) left over by :func:`interval_pieces` is dropped.
_PIECE_MIN = 1e-12
#: Intervals closer than this (radians) merge in :func:`covered_intervals`.
_UNION_TOL = 1e-9


def _check_manifolds(manifolds: object) -> list[SelfMotionManifold]:
    if isinstance(manifolds, SelfMotionManifold) or not isinstance(manifolds, Sequence):
        raise TypeError(f"manifolds must be a list of SelfMotionManifold, got {manifolds!r}")
    for k, m in enumerate(manifolds):
        if not isinstance(m, SelfMotionManifold):
            raise TypeError(f"manifolds[{k}] must be a SelfMotionManifold, got {m!r}")
    return list(manifolds)


def _inside(q: Array, limits: Sequence[JointLimits]) -> npt.NDArray[np.bool_]:
    """Whether configurations ``q`` (..., 3) lie in the box of circular intervals."""
    ok = np.ones(q.shape[:-1], dtype=bool)
    for j, lim in enumerate(limits):
        ok &= in_interval(q[..., j], lim.lower, lim.span)
    return ok


def interval_pieces(lower: float, span: float) -> list[tuple[float, float]]:
    """A circular interval ``[lower, lower + span]`` as sub-intervals of ``[-pi, pi]`` (radians).

    Examples
    --------
    >>> [(round(a, 3), round(b, 3)) for a, b in interval_pieces(3.0, 0.5)]  # crosses +-pi
    [(3.0, 3.142), (-3.142, -2.783)]
    >>> interval_pieces(0.0, 7.0) == [(-math.pi, math.pi)]
    True
    """
    if span >= TWO_PI:
        return [(-math.pi, math.pi)]
    lo = float(wrap_angle(lower))
    hi = lo + span
    if hi <= math.pi:
        return [(lo, hi)]
    rest = hi - TWO_PI
    return [(lo, math.pi)] + ([(-math.pi, rest)] if rest > -math.pi + _PIECE_MIN else [])


# -- the joint-space cube --------------------------------------------------------


def _project_crossing(
    links: tuple[float, float, float], x: Array, joint: int, value: float, guess: Array
) -> Array:
    """The manifold point with ``q[joint] = value`` nearest ``guess`` (0-based joint).

    Returns ``guess`` with ``q[joint] = value`` when locking the joint there
    reaches no configuration (the caller then keeps the linear estimate).
    """
    full = [JointLimits.full()] * N_JOINTS
    good, q = locked_configurations(links, x[None], joint + 1, np.array([[value]]), full)
    best = guess.copy()
    best[joint] = value
    best_dist = math.inf
    for branch in range(2):
        if not good[0, 0, branch]:
            continue
        cand = guess + wrap_angle(q[0, 0, branch] - guess)
        cand[joint] = value
        dist = float(np.linalg.norm(cand - guess))
        if dist < best_dist:
            best, best_dist = cand, dist
    return best


def _segment_cuts(a: Array, b: Array, walls: Sequence[Sequence[float]]) -> Array:
    """Parameters ``t`` in (0, 1) of crossings of ``walls`` per joint, shape (M, 3, W).

    ``walls[j]`` lists angles (mod 2 pi) where joint ``j`` is cut; NaN where
    a segment does not cross. Consecutive rows differ by less than ``pi``, so
    each wall is crossed at most once per segment.
    """
    n_walls = max(len(w) for w in walls)
    t = np.full((len(a), N_JOINTS, n_walls), np.nan)
    for j in range(N_JOINTS):
        d = b[:, j] - a[:, j]
        lo = np.minimum(a[:, j], b[:, j])
        hi = np.maximum(a[:, j], b[:, j])
        for w, wall in enumerate(walls[j]):
            value = wall + TWO_PI * np.floor((hi - wall) / TWO_PI)
            with np.errstate(divide="ignore", invalid="ignore"):
                tt = (value - a[:, j]) / d
            ok = (value > lo) & (d != 0) & (tt > _CUT_MERGE) & (tt < 1.0 - _CUT_MERGE)
            t[:, j, w] = np.where(ok, tt, np.nan)
    return t


def manifold_segments(
    manifolds: Sequence[SelfMotionManifold],
    artificial: Sequence[LimitEntry],
    *,
    links: Sequence[float] | None = None,
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.bool_]]:
    """Line segments of self-motion manifolds in the cube ``[-pi, pi]^3``, split at ``C_A``.

    Each manifold's polyline is cut where a joint crosses +-pi (both pieces
    reach the cube's face, none jumps across it) and where it crosses a face
    of the box ``C_A`` of the artificial limits, so that the colouring changes
    exactly on the face.

    Parameters
    ----------
    manifolds : list of SelfMotionManifold
        For example ``preimage(links, point, physical)``.
    artificial : sequence of 3 JointLimits or None
        The artificial limits (radians); ``None`` is the full circle.
    links : sequence of 3 floats, optional
        The link lengths. When given, every cut point is moved back onto the
        manifold (the closed-form configuration with the crossing joint held
        at the crossing angle), so it maps to the point to rounding; without
        them cut points are interpolated linearly between samples, which is
        off the manifold by the chord's sagitta (about 1e-5 of the reach for
        ``preimage``'s default sampling).

    Returns
    -------
    segments : ndarray of float32, shape (M, 2, 3)
        Segment end points, wrapped angles in ``[-pi, pi]``. A manifold of one
        configuration gives one segment of length zero.
    inside : ndarray of bool, shape (M,)
        Whether each segment lies inside ``C_A``.

    Raises
    ------
    TypeError
        If ``manifolds`` is not a list of SelfMotionManifold.
    ValueError
        For malformed limits or links.

    Examples
    --------
    >>> m = SelfMotionManifold([[3.0, 0.0, 0.0], [3.3, 0.0, 0.0]], closed=False)
    >>> seg, inside = manifold_segments([m], [(-1.0, 1.0)] + [None] * 2)
    >>> seg[:, :, 0].astype(float).round(4).tolist()  # cut at +-pi, both pieces reach the face
    [[3.0, 3.1416], [-3.1416, -2.9832]]
    >>> inside.tolist()
    [False, False]
    >>> [a.shape for a in manifold_segments([], [None] * 3)]
    [(0, 2, 3), (0,)]
    """
    items = _check_manifolds(manifolds)
    box = check.joint_limits(artificial, "artificial")
    lengths = None if links is None else check.link_lengths(links)
    walls = [[math.pi] + ([] if lim.is_full else [lim.lower, lim.upper]) for lim in box]
    seg_parts: list[Array] = []
    in_parts: list[npt.NDArray[np.bool_]] = []
    for m in items:
        q = np.asarray(m.q, dtype=float)
        if len(q) == 1:
            p = wrap_angle(q[0])
            seg_parts.append(np.stack([p, p])[None])
            in_parts.append(_inside(p, box)[None])
            continue
        x = None if lengths is None else forward_kinematics(lengths, q[0])
        a, b = q[:-1], q[1:]
        cuts = _segment_cuts(a, b, walls)
        flat = cuts.reshape(len(a), -1)
        plain = np.all(np.isnan(flat), axis=1)
        # Uncut segments, all at once.
        mid = 0.5 * (a[plain] + b[plain])
        shift = wrap_angle(mid) - mid
        seg_parts.append(np.stack([a[plain] + shift, b[plain] + shift], axis=1))
        in_parts.append(_inside(mid + shift, box))
        # Cut segments, one by one (a few per wall crossing).
        for i in np.flatnonzero(~plain):
            found = [
                (float(cuts[i, j, w]), j, walls[j][w])
                for j in range(N_JOINTS)
                for w in range(cuts.shape[2])
                if np.isfinite(cuts[i, j, w])
            ]
            found.sort()
            points = [a[i]]
            last_t = 0.0
            for t, j, wall in found:
                if t - last_t <= _CUT_MERGE:
                    continue
                last_t = t
                guess = a[i] + t * (b[i] - a[i])
                # The crossing angle exactly (not a + t d, which rounds).
                value = wall + TWO_PI * round((float(guess[j]) - wall) / TWO_PI)
                point = guess.copy()
                point[j] = value
                if lengths is not None and x is not None:
                    projected = _project_crossing(lengths, x, j, value, guess)
                    if np.linalg.norm(projected - guess) <= _PROJECT_SLACK * np.linalg.norm(
                        b[i] - a[i]
                    ):
                        point = projected
                points.append(point)
            points.append(b[i])
            for p0, p1 in zip(points[:-1], points[1:]):
                pm = 0.5 * (p0 + p1)
                sh = wrap_angle(pm) - pm
                seg_parts.append(np.stack([p0 + sh, p1 + sh])[None])
                in_parts.append(_inside(pm + sh, box)[None])
    if not seg_parts:
        return np.zeros((0, 2, 3), np.float32), np.zeros(0, dtype=bool)
    segments = np.concatenate(seg_parts).astype(np.float32)
    inside = np.concatenate(in_parts).astype(bool)
    return segments, inside


def box_segments(limits: Sequence[LimitEntry]) -> npt.NDArray[np.float32]:
    """Edges of the box of 3 circular intervals, drawn in the cube ``[-pi, pi]^3``.

    An interval that crosses +-pi splits into two sub-intervals, so the box
    becomes up to 8 boxes of 12 edges each; a full circle spans ``[-pi, pi]``.

    Parameters
    ----------
    limits : sequence of 3 JointLimits or None
        Radians; ``None`` is the full circle.

    Returns
    -------
    ndarray of float32, shape (12 * boxes, 2, 3)

    Examples
    --------
    >>> box_segments([JointLimits(-0.2, 0.2), (-1.0, 1.0), None]).shape
    (12, 2, 3)
    >>> box_segments([JointLimits(3.0, 3.5), (-1.0, 1.0), None]).shape  # crosses +-pi
    (24, 2, 3)
    """
    box = check.joint_limits(limits)
    edges: list[tuple[tuple[float, ...], tuple[float, ...]]] = []
    for ranges in itertools.product(*(interval_pieces(lim.lower, lim.span) for lim in box)):
        # Edges: fix two coordinates at an end, run the third along its range.
        for axis in range(N_JOINTS):
            others = [k for k in range(N_JOINTS) if k != axis]
            for ends in itertools.product(*(ranges[k] for k in others)):
                p0 = [0.0] * N_JOINTS
                p1 = [0.0] * N_JOINTS
                for k, v in zip(others, ends):
                    p0[k] = p1[k] = v
                p0[axis], p1[axis] = ranges[axis]
                edges.append((tuple(p0), tuple(p1)))
    return np.asarray(edges, dtype=np.float32).reshape(-1, 2, 3)


def lock_plane(joint: int, angle: float) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.uint32]]:
    """The square ``q_joint = wrap(angle)`` across the cube ``[-pi, pi]^3``, as a mesh.

    Parameters
    ----------
    joint : int
        1, 2 or 3.
    angle : float
        The lock angle in radians (wrapped to ``[-pi, pi)``).

    Returns
    -------
    vertices : ndarray of float32, shape (4, 3)
    faces : ndarray of uint32, shape (2, 3)

    Raises
    ------
    ValueError
        For an unknown joint or a non-finite angle.

    Examples
    --------
    >>> v, f = lock_plane(2, 3 * np.pi / 2)
    >>> v.dtype, v[:, 1].astype(float).round(6).tolist(), f.tolist()
    (dtype('float32'), [-1.570796, -1.570796, -1.570796, -1.570796], [[0, 1, 2], [0, 2, 3]])
    >>> lock_plane(0, 0.0)
    Traceback (most recent call last):
    ...
    ValueError: joint must be 1, 2 or 3, got 0
    """
    j = check.joint(joint)
    value = float(wrap_angle(check.number(angle, "angle")))
    square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]) * math.pi
    vertices = np.empty((4, 3))
    vertices[:, j - 1] = value
    vertices[:, [k for k in range(N_JOINTS) if k != j - 1]] = square
    faces = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    return vertices.astype(np.float32), faces


# -- projections -----------------------------------------------------------------


def _union(
    intervals: Sequence[tuple[float, float]], tol: float = _UNION_TOL
) -> list[tuple[float, float]]:
    """Union of intervals as sorted disjoint intervals (touching ones merge)."""
    out: list[tuple[float, float]] = []
    for lo, hi in sorted(intervals):
        if out and lo <= out[-1][1] + tol:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def covered_intervals(
    manifolds: Sequence[SelfMotionManifold], joint: int
) -> list[tuple[float, float]]:
    """Union of the manifolds' projections onto one joint, in radians within ``[-pi, pi]``.

    Parameters
    ----------
    manifolds : list of SelfMotionManifold
    joint : int
        1, 2 or 3.

    Returns
    -------
    list of (lo, hi)
        Sorted, disjoint intervals in radians; a projection that crosses
        +-pi is split in two.

    Examples
    --------
    >>> m = SelfMotionManifold([[3.0, 0.0, 0.0], [3.5, 0.0, 0.0]], closed=False)
    >>> [(round(a, 3), round(b, 3)) for a, b in covered_intervals([m], 1)]
    [(-3.142, -2.783), (3.0, 3.142)]
    >>> covered_intervals([], 3)
    []
    """
    items = _check_manifolds(manifolds)
    j = check.joint(joint)
    parts: list[tuple[float, float]] = []
    for m in items:
        lim = m.projection(j)
        parts += interval_pieces(lim.lower, lim.span)
    return [(float(a), float(b)) for a, b in _union(parts)]
