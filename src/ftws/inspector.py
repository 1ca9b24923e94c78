"""Pure logic behind the GUI's point inspector (no viser here).

The inspector shows one workspace point ``x`` from the inside:

- its self-motion manifolds drawn in the joint-space cube ``[-pi, pi]^3``,
  coloured by whether they lie inside the artificial box ``C_A``
  (:func:`manifold_segments`, :func:`box_segments`, :func:`lock_plane`);
- the projections of the manifolds onto each joint next to the artificial
  ranges and the lock angles after which ``x`` is lost
  (:func:`covered_intervals`, :func:`projection_bars_html`,
  :func:`verdict_markdown`);
- a failure what-if: lock one joint and look for a post-failure configuration,
  or the closest point the crippled arm still reaches (:func:`what_if`,
  :class:`WhatIf`);
- dragging the end effector along inverse kinematics inside the artificial
  limits (:func:`ik_follow`, :func:`clamp_pose`, :func:`interpolate`).

Angles are in radians unless a name ends in ``_deg`` (the HTML and markdown
texts are user-facing and speak degrees); lengths are in the units of the
link lengths. Joints are numbered 1, 2, 3.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from .angles import in_interval, interval_offset, wrap_angle
from .kinematics import forward_kinematics, jacobian
from .membership import locked_configurations
from .robot import N_JOINTS, REGION_NAMES, JointLimits, Robot
from .selfmotion import SelfMotionManifold, _check_float, _check_links, _check_vector, preimage
from .tolerances import TWO_PI
from .workspace import Verdict

__all__ = [
    "WhatIf",
    "box_segments",
    "clamp_pose",
    "covered_intervals",
    "ik_follow",
    "interpolate",
    "lock_plane",
    "manifold_segments",
    "projection_bars_html",
    "verdict_markdown",
    "what_if",
]

Array = npt.NDArray[np.float64]
LimitEntry = JointLimits | Sequence[float] | None

# -- named constants -----------------------------------------------------------

#: Cuts of one manifold segment closer than this (segment parameter) are one cut.
_CUT_MERGE = 1e-12
#: A crossing projected back onto the manifold may move at most this multiple of
#: the segment's length (radians); farther, the linear estimate is kept.
_PROJECT_SLACK = 2.0
#: Grid per healthy joint of the closest-point search in :func:`what_if`.
_CLOSEST_GRID = 121
#: Grid local minima polished by L-BFGS-B in :func:`what_if`.
_CLOSEST_STARTS = 6
#: A polished distance below this (relative to reach) counts as reached.
_REACHED_TOL = 1e-10
#: Iterations of the damped least-squares search of :func:`ik_follow`.
_DLS_ITERS = 100
#: Its initial and smallest damping (relative to reach).
_DLS_DAMPING = 0.05
_DLS_MIN_DAMPING = 1e-6
#: Largest joint step of one iteration (radians).
_MAX_STEP = 0.3
#: Newton iterations and residual (relative to reach) of the local projection
#: onto the pre-image in :func:`ik_follow`.
_NEWTON_ITERS = 30
_NEWTON_TOL = 1e-13
#: A joint this close to an end of its interval (radians) counts as on it.
_AT_LIMIT = 1e-12
#: Colours of the projection bars.
_TRACK_COLOR = "#e6e6e6"
_COVERED_COLOR = "#2ca02c"
_UNCOVERED_COLOR = "#d62728"
_OUTLINE_COLOR = "#222222"


# -- validation ----------------------------------------------------------------


def _check_joint(joint: object, name: str = "joint") -> int:
    if isinstance(joint, bool) or joint not in (1, 2, 3):
        raise ValueError(f"{name} must be 1, 2 or 3, got {joint!r}")
    return int(joint)  # type: ignore[call-overload]


def _check_limits(limits: object, name: str = "limits") -> tuple[JointLimits, ...]:
    """Return 3 ``JointLimits`` (radians) from JointLimits, pairs or None (full circle)."""
    if isinstance(limits, (str, bytes)) or not isinstance(limits, Sequence):
        raise ValueError(f"{name} must be a sequence of {N_JOINTS} JointLimits, got {limits!r}")
    if len(limits) != N_JOINTS:
        raise ValueError(
            f"{name} must have {N_JOINTS} entries (one per joint), got {len(limits)}: {limits!r}"
        )
    out = []
    for k, entry in enumerate(limits):
        field = f"{name}[{k}] (joint {k + 1})"
        if entry is None:
            out.append(JointLimits.full())
            continue
        if isinstance(entry, JointLimits):
            lo_raw, hi_raw = entry.lower, entry.upper
        elif (
            isinstance(entry, Sequence) and not isinstance(entry, (str, bytes)) and len(entry) == 2
        ):
            lo_raw, hi_raw = entry[0], entry[1]
        else:
            raise ValueError(f"{field} must be JointLimits, a pair (lo, hi) or None, got {entry!r}")
        lo = _check_float(lo_raw, f"{field} lower")
        hi = _check_float(hi_raw, f"{field} upper")
        if lo > hi:
            raise ValueError(f"{field}: lower must be <= upper, got lower={lo!r}, upper={hi!r}")
        out.append(JointLimits(lo, hi))
    return tuple(out)


def _check_q(q: object, name: str) -> Array:
    return _check_vector(q, name, N_JOINTS)


def _check_failures(failures: object) -> tuple[int, ...]:
    if isinstance(failures, (str, bytes)) or not isinstance(failures, (Sequence, set, frozenset)):
        raise ValueError(f"failures must be a collection of joints (1, 2, 3), got {failures!r}")
    for joint in failures:
        if isinstance(joint, bool) or joint not in (1, 2, 3):
            raise ValueError(f"failures: unknown joint {joint!r}; valid joints are 1, 2, 3")
    return tuple(sorted({int(j) for j in failures}))


def _check_manifolds(manifolds: object) -> list[SelfMotionManifold]:
    if isinstance(manifolds, SelfMotionManifold) or not isinstance(manifolds, Sequence):
        raise TypeError(f"manifolds must be a list of SelfMotionManifold, got {manifolds!r}")
    for k, m in enumerate(manifolds):
        if not isinstance(m, SelfMotionManifold):
            raise TypeError(f"manifolds[{k}] must be a SelfMotionManifold, got {m!r}")
    return list(manifolds)


# -- small helpers -------------------------------------------------------------


def _inside(q: Array, limits: Sequence[JointLimits]) -> npt.NDArray[np.bool_]:
    """Whether configurations ``q`` (..., 3) lie in the box of circular intervals."""
    ok = np.ones(q.shape[:-1], dtype=bool)
    for j, lim in enumerate(limits):
        ok &= in_interval(q[..., j], lim.lower, lim.span)
    return ok


def _angular_distance(q: Array, ref: Array) -> Array:
    """Euclidean norm of the wrapped difference ``q - ref`` (radians), over the last axis."""
    return np.linalg.norm(wrap_angle(np.asarray(q) - ref), axis=-1)


def _pieces(lower: float, span: float) -> list[tuple[float, float]]:
    """A circular interval as sub-intervals of ``[-pi, pi]`` (radians)."""
    if span >= TWO_PI:
        return [(-math.pi, math.pi)]
    lo = float(wrap_angle(lower))
    hi = lo + span
    if hi <= math.pi:
        return [(lo, hi)]
    rest = hi - TWO_PI
    return [(lo, math.pi)] + ([(-math.pi, rest)] if rest > -math.pi + 1e-12 else [])


def _pieces_deg(lo: float, hi: float) -> list[tuple[float, float]]:
    """An interval ``[lo, hi]`` in degrees as sub-intervals of ``[-180, 180]``."""
    if hi - lo >= 360.0:
        return [(-180.0, 180.0)]
    start = (lo + 180.0) % 360.0 - 180.0
    end = start + (hi - lo)
    if end <= 180.0:
        return [(start, end)]
    rest = end - 360.0
    return [(start, 180.0)] + ([(-180.0, rest)] if rest > -180.0 + 1e-9 else [])


def _fmt_q_deg(q: Array) -> str:
    return "(" + ", ".join(f"{math.degrees(float(v)):.1f}" for v in wrap_angle(q)) + ")"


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
    box = _check_limits(artificial, "artificial")
    lengths = None if links is None else _check_links(links)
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
    box = _check_limits(limits)
    edges: list[tuple[tuple[float, ...], tuple[float, ...]]] = []
    for ranges in itertools.product(*(_pieces(lim.lower, lim.span) for lim in box)):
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
    j = _check_joint(joint)
    value = float(wrap_angle(_check_float(angle, "angle")))
    square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]) * math.pi
    vertices = np.empty((4, 3))
    vertices[:, j - 1] = value
    vertices[:, [k for k in range(N_JOINTS) if k != j - 1]] = square
    faces = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    return vertices.astype(np.float32), faces


# -- projections -----------------------------------------------------------------


def _union(
    intervals: Sequence[tuple[float, float]], tol: float = 1e-9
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
    """Union of the manifolds' projections onto one joint, in **degrees** within [-180, 180].

    Parameters
    ----------
    manifolds : list of SelfMotionManifold
    joint : int
        1, 2 or 3.

    Returns
    -------
    list of (lo, hi)
        Sorted, disjoint intervals in degrees; a projection that crosses
        +-180 is split in two.

    Examples
    --------
    >>> m = SelfMotionManifold([[3.0, 0.0, 0.0], [3.5, 0.0, 0.0]], closed=False)
    >>> [(round(a, 1), round(b, 1)) for a, b in covered_intervals([m], 1)]
    [(-180.0, -159.5), (171.9, 180.0)]
    >>> covered_intervals([], 3)
    []
    """
    items = _check_manifolds(manifolds)
    j = _check_joint(joint)
    parts: list[tuple[float, float]] = []
    for m in items:
        lim = m.projection(j)
        parts += [(math.degrees(a), math.degrees(b)) for a, b in _pieces(lim.lower, lim.span)]
    return [(float(a), float(b)) for a, b in _union(parts)]


def _check_deg_lists(values: object, name: str) -> list[list[tuple[float, float]]]:
    if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
        raise ValueError(f"{name} must be {N_JOINTS} lists of (lo, hi), got {values!r}")
    if len(values) != N_JOINTS:
        raise ValueError(f"{name} must have {N_JOINTS} entries (one per joint), got {values!r}")
    out = []
    for k, entry in enumerate(values):
        rows = []
        for pair in entry:
            if len(pair) != 2:
                raise ValueError(f"{name}[{k}] must hold pairs (lo, hi), got {pair!r}")
            lo = _check_float(pair[0], f"{name}[{k}] lo")
            hi = _check_float(pair[1], f"{name}[{k}] hi")
            if lo > hi:
                raise ValueError(f"{name}[{k}]: lo must be <= hi, got lo={lo!r}, hi={hi!r}")
            rows.append((lo, hi))
        out.append(rows)
    return out


def _rects(intervals: Sequence[tuple[float, float]], attrs: str, kind: str) -> list[str]:
    out = []
    for lo, hi in intervals:
        for a, b in _pieces_deg(lo, hi):
            out.append(
                f'<rect class="{kind}" data-lo="{a:.1f}" data-hi="{b:.1f}" x="{a + 180.0:.3f}" '
                f'y="3" width="{max(b - a, 0.0):.3f}" height="8" {attrs}/>'
            )
    return out


def projection_bars_html(
    artificial_deg: Sequence[Sequence[float]],
    covered_deg: Sequence[Sequence[Sequence[float]]],
    uncovered_deg: Sequence[Sequence[Sequence[float]]],
    failures: Sequence[int],
) -> str:
    """One bar per joint over [-180, 180] degrees: projection, ``A_i`` and lost lock angles.

    Each bar is an inline SVG (no scripts, no external resources): a light
    grey track, the covered projection in green, the artificial range ``A_i``
    outlined in dark and, for failure-prone joints, the uncovered lock angles
    of ``A_i`` in red (``#d62728``), with one line of text under it.

    Parameters
    ----------
    artificial_deg : sequence of 3 (lo, hi)
        Artificial ranges in degrees (may cross +-180; a span of 360 is full).
    covered_deg : sequence of 3 lists of (lo, hi)
        The projections, for example :func:`covered_intervals` per joint.
    uncovered_deg : sequence of 3 lists of (lo, hi)
        Per joint, the lock angles of ``A_i`` after which the point is lost
        (``Workspace.explain(point)[f"W{i}"].uncovered``). Ignored for joints
        not in ``failures``.
    failures : sequence of int
        The failure-prone joints.

    Returns
    -------
    str
        An HTML ``<div>``; each bar's element carries ``data-joint="k"`` and
        ``data-uncovered="n"`` (the number of uncovered intervals listed for
        that joint, 0 for a joint not in ``failures``).

    Examples
    --------
    >>> html = projection_bars_html(
    ...     [(-11, 11), (-100, 100), (-150, 150)],
    ...     [[(-180, 180)], [(-120, 120)], [(-97.3, 97.3)]],
    ...     [[], [], [(-150, -97.3), (97.3, 150)]],
    ...     (1, 3),
    ... )
    >>> html.count("data-joint="), 'data-joint="3" data-uncovered="2"' in html
    (3, True)
    >>> "q3: A3 uncovered in [-150.0, -97.3]°, [97.3, 150.0]°" in html
    True
    >>> "q2: not failure-prone" in html
    True
    """
    art = _check_deg_lists([[p] for p in _check_art_deg(artificial_deg)], "artificial_deg")
    covered = _check_deg_lists(covered_deg, "covered_deg")
    uncovered = _check_deg_lists(uncovered_deg, "uncovered_deg")
    fails = _check_failures(failures)
    bars = []
    for k in range(N_JOINTS):
        joint = k + 1
        (a_lo, a_hi) = art[k][0]
        lost = uncovered[k] if joint in fails else []
        a_text = f"A{joint} = [{a_lo:.1f}, {a_hi:.1f}]°"
        if joint not in fails:
            text = f"q{joint}: not failure-prone"
        elif not lost:
            text = f"q{joint}: projection covers {a_text}"
        else:
            spans = ", ".join(f"[{lo:.1f}, {hi:.1f}]°" for lo, hi in lost)
            text = f"q{joint}: A{joint} uncovered in {spans}"
        shapes = [f'<rect class="track" x="0" y="3" width="360" height="8" fill="{_TRACK_COLOR}"/>']
        shapes += _rects(covered[k], f'fill="{_COVERED_COLOR}"', "covered")
        shapes += _rects(lost, f'fill="{_UNCOVERED_COLOR}"', "uncovered")
        shapes += _rects(
            [(a_lo, a_hi)],
            f'fill="none" stroke="{_OUTLINE_COLOR}" stroke-width="1.5" '
            'vector-effect="non-scaling-stroke"',
            "artificial",
        )
        shapes.append(
            f'<line x1="180" y1="0" x2="180" y2="14" stroke="{_OUTLINE_COLOR}" '
            'stroke-width="1" vector-effect="non-scaling-stroke"/>'
        )
        svg = (
            '<svg xmlns="http://www.w3.org/2000/svg" width="100%" height="14" '
            'viewBox="0 0 360 14" preserveAspectRatio="none" style="display:block">'
            + "".join(shapes)
            + "</svg>"
        )
        bars.append(
            f'<div class="ftws-bar" data-joint="{joint}" data-uncovered="{len(lost)}" '
            'style="margin:0 0 6px 0">'
            + svg
            + f'<div style="font-size:11px;line-height:1.3">{text}</div></div>'
        )
    return (
        '<div class="ftws-projection-bars" style="font-family:sans-serif">'
        + "".join(bars)
        + "</div>"
    )


def _check_art_deg(artificial_deg: object) -> list[Sequence[float]]:
    if isinstance(artificial_deg, (str, bytes)) or not isinstance(artificial_deg, Sequence):
        raise ValueError(
            f"artificial_deg must be {N_JOINTS} pairs (lo, hi), got {artificial_deg!r}"
        )
    if len(artificial_deg) != N_JOINTS:
        raise ValueError(
            f"artificial_deg must have {N_JOINTS} entries (one per joint), got {artificial_deg!r}"
        )
    return list(artificial_deg)


def verdict_markdown(verdicts: Mapping[str, Verdict], failures: Sequence[int]) -> str:
    r"""Markdown lines, one per region, for the verdicts of ``Workspace.explain``.

    Parameters
    ----------
    verdicts : mapping of str to Verdict
        The dict returned by :meth:`ftws.Workspace.explain`.
    failures : sequence of int
        The failure-prone joints; a ``W_i`` of another joint is marked
        "(joint i not in F)".

    Returns
    -------
    str
        Lines ``"✓ W3 in — …"`` or ``"✗ W3 out — …"`` joined by markdown line
        breaks; the W0 line gives its witness configuration in degrees.

    Examples
    --------
    >>> v = {"W0": Verdict("W0", True, "reached", configuration=(0.0, np.pi / 2, 0.0)),
    ...      "W2": Verdict("W2", False, "lost")}
    >>> verdict_markdown(v, (1, 3)).split("  \n")
    ['✓ W0 in — reached, q = (0.0, 90.0, 0.0)°', '✗ W2 out — lost (joint 2 not in F)']
    """
    fails = _check_failures(failures)
    if not isinstance(verdicts, Mapping):
        raise ValueError(f"verdicts must be the dict of Workspace.explain, got {verdicts!r}")
    lines = []
    names = [n for n in REGION_NAMES if n in verdicts] + sorted(
        n for n in verdicts if n not in REGION_NAMES
    )
    for name in names:
        v = verdicts[name]
        if not isinstance(v, Verdict):
            raise ValueError(f"verdicts[{name!r}] must be a Verdict, got {v!r}")
        mark = "✓" if v.member else "✗"
        line = f"{mark} {name} {'in' if v.member else 'out'} — {v.reason}"
        if name == "W0" and v.configuration is not None:
            line += f", q = {_fmt_q_deg(np.asarray(v.configuration, dtype=float))}°"
        if name in ("W1", "W2", "W3") and int(name[1]) not in fails:
            line += f" (joint {name[1]} not in F)"
        lines.append(line)
    return "  \n".join(lines)


# -- the failure what-if ---------------------------------------------------------


def _readonly(values: npt.ArrayLike, shape: tuple[int, ...], name: str) -> Array:
    arr = np.array(values, dtype=float)
    if arr.shape != shape:
        raise ValueError(f"WhatIf.{name} must have shape {shape}, got shape {arr.shape}")
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False)
class WhatIf:
    """What happens to a point when one joint locks: the result of :func:`what_if`.

    Attributes
    ----------
    joint : int
        The locked joint, 1, 2 or 3.
    lock : float
        The lock angle, radians.
    locked_q : ndarray, shape (3,)
        The current pose with the joint set to ``lock`` (radians), read-only.
    post_q : ndarray, shape (3,) or None
        The post-failure configuration (radians): the one reaching the point
        nearest ``locked_q``, else the one reaching closest to it; read-only.
        :func:`what_if` always sets it.
    reached : bool
        Whether the crippled arm reaches the point.
    closest : ndarray, shape (2,)
        The reachable end-effector position nearest the point (the point itself
        when reached), read-only.
    distance : float
        ``|closest - point|``, in link-length units.
    message : str
        One sentence for the GUI.

    Examples
    --------
    >>> w = WhatIf(3, 0.0, np.zeros(3), None, False, np.zeros(2), 1.0, "")
    >>> w.locked_q.flags.writeable, w.post_q
    (False, None)
    """

    joint: int
    lock: float
    locked_q: Array
    post_q: Array | None
    reached: bool
    closest: Array
    distance: float
    message: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "joint", _check_joint(self.joint))
        object.__setattr__(self, "lock", _check_float(self.lock, "WhatIf.lock"))
        object.__setattr__(self, "locked_q", _readonly(self.locked_q, (3,), "locked_q"))
        if self.post_q is not None:
            object.__setattr__(self, "post_q", _readonly(self.post_q, (3,), "post_q"))
        object.__setattr__(self, "reached", bool(self.reached))
        object.__setattr__(self, "closest", _readonly(self.closest, (2,), "closest"))
        object.__setattr__(self, "distance", float(self.distance))


def _grid_minima(values: Array, periodic: tuple[bool, bool]) -> list[tuple[int, int]]:
    """Indices of local minima of a 2D grid (ties kept), lowest first."""
    is_min = np.ones(values.shape, dtype=bool)
    for axis in range(2):
        for step in (-1, 1):
            if periodic[axis]:
                other = np.roll(values, step, axis=axis)
            else:
                pad = [(0, 0), (0, 0)]
                pad[axis] = (1, 0) if step == 1 else (0, 1)
                other = np.pad(values, pad, constant_values=np.inf)
                other = other[:-1] if axis == 0 and step == 1 else other
                other = other[1:] if axis == 0 and step == -1 else other
                other = other[:, :-1] if axis == 1 and step == 1 else other
                other = other[:, 1:] if axis == 1 and step == -1 else other
            is_min &= values <= other
    idx = np.argwhere(is_min)
    order = np.argsort(values[is_min], kind="stable")
    return [(int(i), int(k)) for i, k in idx[order]]


def _closest_configuration(
    links: tuple[float, float, float],
    x: Array,
    joint: int,
    lock: float,
    ranges: Sequence[JointLimits],
) -> Array:
    """The configuration with ``q_joint = lock``, the others in ``ranges``, nearest ``x``."""
    free = [k for k in range(N_JOINTS) if k != joint - 1]
    lims = [ranges[k] for k in free]
    periodic = (lims[0].is_full, lims[1].is_full)
    axes = [np.linspace(0.0, lim.span, _CLOSEST_GRID, endpoint=not lim.is_full) for lim in lims]
    ga, gb = np.meshgrid(axes[0], axes[1], indexing="ij")

    def config(s: Array) -> Array:
        s = np.asarray(s, dtype=float)
        q = np.empty(s.shape[:-1] + (3,))
        q[..., joint - 1] = lock
        q[..., free[0]] = lims[0].lower + s[..., 0]
        q[..., free[1]] = lims[1].lower + s[..., 1]
        return q

    grid = config(np.stack([ga, gb], axis=-1))
    dist2 = np.sum((forward_kinematics(links, grid) - x) ** 2, axis=-1)
    starts = _grid_minima(dist2, periodic)[:_CLOSEST_STARTS]

    l1, l2, l3 = links
    px, py = float(x[0]), float(x[1])

    def objective(s: Array) -> tuple[float, Array]:
        # Scalar forward kinematics and Jacobian (this runs a few hundred times).
        q = [lock, lock, lock]
        q[free[0]] = lims[0].lower + float(s[0])
        q[free[1]] = lims[1].lower + float(s[1])
        a1 = q[0]
        a2 = a1 + q[1]
        a3 = a2 + q[2]
        c1, c2, c3 = l1 * math.cos(a1), l2 * math.cos(a2), l3 * math.cos(a3)
        s1, s2, s3 = l1 * math.sin(a1), l2 * math.sin(a2), l3 * math.sin(a3)
        rx = c1 + c2 + c3 - px
        ry = s1 + s2 + s3 - py
        # d f / d q_k sums the links from joint k outward.
        jx = (-(s1 + s2 + s3), -(s2 + s3), -s3)
        jy = (c1 + c2 + c3, c2 + c3, c3)
        grad = np.array([jx[k] * rx + jy[k] * ry for k in free])
        return 0.5 * (rx * rx + ry * ry), grad

    bounds = [(None, None) if lim.is_full else (0.0, lim.span) for lim in lims]
    best_s = np.array([ga[starts[0]], gb[starts[0]]])
    best_val = 0.5 * float(dist2[starts[0]])
    for start in starts:
        s0 = np.array([ga[start], gb[start]])
        res = minimize(
            objective,
            s0,
            jac=True,
            method="L-BFGS-B",
            bounds=bounds,
            options={"ftol": 1e-16, "gtol": 1e-14, "maxiter": 200},
        )
        s = np.asarray(res.x, dtype=float)
        for k, lim in enumerate(lims):
            if not lim.is_full:
                s[k] = min(max(s[k], 0.0), lim.span)
        val, _ = objective(s)
        if val < best_val:
            best_val, best_s = val, s
    return config(best_s)


def what_if(
    robot: Robot,
    point: npt.ArrayLike,
    joint: int,
    lock: float,
    from_q: npt.ArrayLike,
) -> WhatIf:
    """Lock joint ``joint`` at ``lock`` and ask whether the arm still reaches ``point``.

    After the failure the locked joint holds ``lock`` and the two healthy
    joints move within their physical limits (``robot.ranges_locked(joint)``).
    Of the closed-form post-failure configurations (both elbow branches) the
    one nearest ``locked_q`` in wrapped angular distance is returned. When
    none exists, the closest reachable point is found by minimising
    ``|f(q) - point|`` over the healthy joints: a 121 x 121 grid over their
    ranges, then L-BFGS-B from the grid's lowest local minima (deterministic).

    Parameters
    ----------
    robot : Robot
    point : array_like, shape (2,)
        The target, in link-length units.
    joint : int
        The locked joint, 1, 2 or 3.
    lock : float
        Lock angle in radians (any angle, not only inside ``A_joint``).
    from_q : array_like, shape (3,)
        The arm's current pose in radians.

    Returns
    -------
    WhatIf
        ``post_q`` has ``post_q[joint - 1] == lock`` and its other angles
        within a half turn of ``from_q``'s (up to whole turns for an angle
        clamped exactly onto a limit).

    Raises
    ------
    ValueError
        For an unknown joint, a non-finite lock angle or a malformed point or pose.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> w = what_if(robot, [3.0, 0.0], 3, np.radians(120), [0.0, 0.0, 0.0])
    >>> w.reached, round(w.distance, 3)
    (False, 0.268)
    >>> what_if(robot, [3.0, 0.0], 3, 0.0, [0.0, 0.0, 0.0]).reached
    True
    >>> what_if(robot, [3.0, 0.0], 4, 0.0, [0.0, 0.0, 0.0])
    Traceback (most recent call last):
    ...
    ValueError: joint must be 1, 2 or 3, got 4
    """
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a Robot, got {robot!r}")
    x = _check_vector(point, "point", 2)
    j = _check_joint(joint)
    theta = _check_float(lock, "lock")
    q0 = _check_q(from_q, "from_q")
    links = robot.links
    reach = robot.reach
    locked_q = q0.copy()
    locked_q[j - 1] = theta
    ranges = robot.ranges_locked(j)
    good, q = locked_configurations(links, x[None], j, np.array([[theta]]), ranges)
    cands = q[0, 0][good[0, 0]]
    free = [k + 1 for k in range(N_JOINTS) if k != j - 1]
    head = f"Joint {j} locked at {math.degrees(float(wrap_angle(theta))):.1f}°"
    target = f"({x[0]:.3f}, {x[1]:.3f})"
    if len(cands):
        best = cands[int(np.argmin(_angular_distance(cands, locked_q)))]
        post = locked_q + wrap_angle(best - locked_q)
        post[j - 1] = theta
        return WhatIf(
            j, theta, locked_q, post, True, x, 0.0,
            f"{head}: the arm reaches {target} with q = {_fmt_q_deg(post)}°.",
        )  # fmt: skip
    post = _closest_configuration(links, x, j, theta, ranges)
    post = locked_q + wrap_angle(post - locked_q)
    post[j - 1] = theta
    healthy = list(ranges)
    healthy[j - 1] = JointLimits.full()
    post = clamp_pose(post, healthy)
    closest = forward_kinematics(links, post)
    distance = float(np.linalg.norm(closest - x))
    if distance <= _REACHED_TOL * reach:
        return WhatIf(
            j, theta, locked_q, post, True, x, 0.0,
            f"{head}: the arm reaches {target} with q = {_fmt_q_deg(post)}° "
            f"(joint {free[0]} or {free[1]} on a limit).",
        )  # fmt: skip
    limited = any(robot.physical[k - 1] is not None for k in free)
    how = "inside their physical limits" if limited else "turning freely"
    message = (
        f"{head}: no configuration with joints {free[0]} and {free[1]} {how} reaches "
        f"{target}; the closest reachable point is ({closest[0]:.3f}, {closest[1]:.3f}), "
        f"{distance:.3f} away."
    )
    return WhatIf(j, theta, locked_q, post, False, closest, distance, message)


# -- moving the arm --------------------------------------------------------------


def interpolate(q_from: npt.ArrayLike, q_to: npt.ArrayLike, steps: int) -> Array:
    """Joint-space path from ``q_from`` to ``q_to`` along the shortest wrapped difference.

    Parameters
    ----------
    q_from, q_to : array_like, shape (3,)
        Radians.
    steps : int
        Number of rows, at least 2.

    Returns
    -------
    ndarray, shape (steps, 3)
        Continuous rows (consecutive rows differ by at most ``pi / (steps - 1)``
        per joint). The first row is ``q_from``; the last is ``q_to`` shifted by
        whole turns where the short way crosses +-pi (``q_to`` itself otherwise).

    Raises
    ------
    ValueError
        For ``steps < 2`` or malformed poses.

    Examples
    --------
    >>> interpolate([3.0, 0.0, 0.0], [-3.0, 0.0, 1.0], 3)[1].round(4)  # across +-pi
    array([3.1416, 0.    , 0.5   ])
    >>> interpolate([0, 0, 0], [1, 1, 1], 1)
    Traceback (most recent call last):
    ...
    ValueError: steps must be an integer >= 2, got 1
    """
    a = _check_q(q_from, "q_from")
    b = _check_q(q_to, "q_to")
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 2:
        raise ValueError(f"steps must be an integer >= 2, got {steps!r}")
    d = wrap_angle(b - a)
    t = np.linspace(0.0, 1.0, int(steps))[:, None]
    out = a + t * d
    turns = np.round((a + d - b) / TWO_PI)
    out[0] = a
    out[-1] = b + TWO_PI * turns
    return out


def clamp_pose(q: npt.ArrayLike, limits: Sequence[LimitEntry]) -> Array:
    """Clamp each angle into its circular interval, to the circularly nearer end.

    Angles inside their interval are returned unchanged; an angle outside is
    replaced by the value of the nearer end (``lower`` or ``upper`` as given,
    the lower end on a tie), which :func:`ftws.angles.in_interval` accepts
    exactly.

    Parameters
    ----------
    q : array_like, shape (3,)
        Radians.
    limits : sequence of 3 JointLimits or None
        Radians; ``None`` is the full circle.

    Returns
    -------
    ndarray, shape (3,)

    Examples
    --------
    >>> clamp_pose([3.0, -2.5, 0.5], [(-1, 1), (2.5, 3.5), None]).tolist()  # -2.5 is near 3.5
    [1.0, 3.5, 0.5]
    """
    box = _check_limits(limits)
    arr = np.asarray(q, dtype=float)
    if arr.shape != (N_JOINTS,):
        raise ValueError(f"q must have shape (3,), got shape {arr.shape}: {q!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"q must be finite, got {arr.tolist()!r}")
    out = arr.copy()
    for k, lim in enumerate(box):
        if lim.is_full or bool(in_interval(arr[k], lim.lower, lim.span)):
            continue
        offset = float(interval_offset(arr[k], lim.lower))
        past_upper = offset - lim.span
        before_lower = TWO_PI - offset
        out[k] = lim.lower if before_lower <= past_upper else lim.upper
    return out


def _project_newton(
    links: tuple[float, float, float], q: Array, target: Array, reach: float
) -> Array | None:
    """A configuration reaching ``target`` near ``q`` by minimum-norm Newton steps, or None."""
    q = q.copy()
    for _ in range(_NEWTON_ITERS):
        e = target - forward_kinematics(links, q)
        if np.linalg.norm(e) <= _NEWTON_TOL * reach:
            return q
        jac = jacobian(links, q)
        damp = (_DLS_MIN_DAMPING * reach) ** 2
        dq = jac.T @ np.linalg.solve(jac @ jac.T + damp * np.eye(2), e)
        size = float(np.max(np.abs(dq)))
        if size > _MAX_STEP:
            dq *= _MAX_STEP / size
        q = q + dq
    e = target - forward_kinematics(links, q)
    return q if np.linalg.norm(e) <= _NEWTON_TOL * reach else None


def _at_limit_outward(q: float, dq: float, lim: JointLimits) -> bool:
    if lim.is_full:
        return False
    offset = float(interval_offset(q, lim.lower))
    at_lower = offset <= _AT_LIMIT or offset >= TWO_PI - _AT_LIMIT
    at_upper = abs(offset - lim.span) <= _AT_LIMIT
    return (at_lower and dq < 0) or (at_upper and dq > 0)


def _dls(
    links: tuple[float, float, float],
    box: Sequence[JointLimits],
    q: Array,
    target: Array,
    reach: float,
) -> Array:
    """Damped least squares toward ``target``, clamped into ``box``; the best pose found."""
    q = clamp_pose(q, box)
    err = float(np.linalg.norm(target - forward_kinematics(links, q)))
    damping = _DLS_DAMPING * reach
    for _ in range(_DLS_ITERS):
        e = target - forward_kinematics(links, q)
        jac = jacobian(links, q)
        active = np.ones(N_JOINTS, dtype=bool)
        dq = np.zeros(N_JOINTS)
        for _ in range(N_JOINTS):
            ja = jac * active
            dq = ja.T @ np.linalg.solve(ja @ ja.T + damping**2 * np.eye(2), e)
            blocked = np.array(
                [active[k] and _at_limit_outward(q[k], dq[k], box[k]) for k in range(N_JOINTS)]
            )
            if not blocked.any():
                break
            active &= ~blocked
            dq = np.zeros(N_JOINTS)
        size = float(np.max(np.abs(dq)))
        if size > _MAX_STEP:
            dq *= _MAX_STEP / size
        if size <= 1e-15:
            break
        q_new = clamp_pose(q + dq, box)
        err_new = float(np.linalg.norm(target - forward_kinematics(links, q_new)))
        if err_new < err:
            q, err = q_new, err_new
            damping = max(0.5 * damping, _DLS_MIN_DAMPING * reach)
        else:
            damping *= 4.0
    return q


def ik_follow(
    links: Sequence[float],
    limits: Sequence[LimitEntry],
    q_current: npt.ArrayLike,
    target: npt.ArrayLike,
) -> tuple[Array, bool]:
    """Move the arm's end effector to ``target`` without leaving ``limits``.

    If the pre-image of ``target`` meets the box (``preimage(links, target,
    physical=limits)`` is not empty), the configuration returned is the nearer
    (in wrapped distance to ``q_current``) of the nearest pre-image sample and
    a local minimum-norm Newton projection from ``q_current`` (which makes a
    drag smooth). Otherwise a damped least-squares iteration from
    ``q_current``, with the joints clamped into their intervals every step,
    brings the end effector as close as it gets (never farther than it
    started).

    Parameters
    ----------
    links : sequence of 3 floats
    limits : sequence of 3 JointLimits or None
        The box to stay in (the artificial limits), radians; ``None`` is the
        full circle.
    q_current : array_like, shape (3,)
        The current pose in radians; clamped into ``limits`` first.
    target : array_like, shape (2,)
        In link-length units.

    Returns
    -------
    q : ndarray, shape (3,)
        Radians inside ``limits`` (wrapped to ``[-pi, pi)``, except an angle
        exactly on a limit, which is that limit's value).
    reached : bool
        Whether ``f(q) = target`` (to rounding).

    Examples
    --------
    >>> q, ok = ik_follow([1, 1, 1], [(-1, 1)] * 3, [0.0, 0.0, 0.0], [2.9, 0.0])
    >>> ok, np.allclose(forward_kinematics([1, 1, 1], q), [2.9, 0.0])
    (True, True)
    >>> q, ok = ik_follow([1, 1, 1], [(-1, 1)] * 3, [0.0, 0.5, 0.0], [0.0, -3.5])
    >>> ok, round(float(q[0]), 6)  # out of reach: joint 1 ends on its lower limit
    (False, -1.0)
    """
    lengths = _check_links(links)
    box = _check_limits(limits)
    q0 = clamp_pose(_check_q(q_current, "q_current"), box)
    x = _check_vector(target, "target", 2)
    reach = float(sum(lengths))
    manifolds = preimage(lengths, x, physical=list(box))
    if manifolds:
        samples = np.concatenate([m.q for m in manifolds])
        dist = _angular_distance(samples, q0)
        best = samples[int(np.argmin(dist))]
        best_dist = float(dist.min())
        local = _project_newton(lengths, q0, x, reach)
        if local is not None:
            clamped = clamp_pose(local, box)
            if np.all(np.abs(clamped - local) <= _AT_LIMIT):
                d_local = float(_angular_distance(clamped, q0))
                if d_local <= best_dist:
                    best = clamped
        return clamp_pose(wrap_angle(best), box), True
    q = _dls(lengths, box, q0, x, reach)
    return clamp_pose(wrap_angle(q), box), False
