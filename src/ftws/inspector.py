"""Pure logic behind the GUI's point inspector (no viser here).

The inspector shows one workspace point ``x`` from the inside:

- its self-motion manifolds drawn in the joint-space cube ``[-pi, pi]^3``,
  coloured by whether they lie inside the artificial box ``C_A``
  (:func:`manifold_segments`, :func:`box_segments`, :func:`lock_plane`);
- the projections of the manifolds onto each joint next to the artificial
  ranges and the lock angles after which ``x`` is lost
  (:func:`covered_intervals`, :func:`projection_bars_html`,
  :func:`verdict_markdown`);
- a failure what-if and the end-effector drag, whose solvers are core code
  in :mod:`ftws.whatif` (:func:`what_if`, :class:`WhatIf`, :func:`ik_follow`,
  :func:`clamp_pose`, :func:`interpolate`, re-exported here for the GUI).

Angles are in radians unless a name ends in ``_deg`` (the HTML and markdown
texts are user-facing and speak degrees); lengths are in the units of the
link lengths. Joints are numbered 1, 2, 3.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt

from . import validation as check
from .angles import JointLimits, in_interval, wrap_angle
from .kinematics import forward_kinematics
from .membership import locked_configurations
from .names import N_JOINTS, POST_FAILURE, REGION_NAMES, locked_joint
from .selfmotion import SelfMotionManifold
from .tolerances import TWO_PI

# The what-if and IK solvers are core code; the GUI still finds them here.
from .whatif import WhatIf, clamp_pose, format_q_deg, ik_follow, interpolate, what_if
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
#: Colours of the projection bars.
_TRACK_COLOR = "#e6e6e6"
_COVERED_COLOR = "#2ca02c"
_UNCOVERED_COLOR = "#d62728"
_OUTLINE_COLOR = "#222222"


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
    j = check.joint(joint)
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
            lo = check.number(pair[0], f"{name}[{k}] lo")
            hi = check.number(pair[1], f"{name}[{k}] hi")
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
    fails = check.failure_set(failures)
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
    fails = check.failure_set(failures)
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
            line += f", q = {format_q_deg(np.asarray(v.configuration, dtype=float))}°"
        if name in POST_FAILURE and locked_joint(name) not in fails:
            line += f" (joint {locked_joint(name)} not in F)"
        lines.append(line)
    return "  \n".join(lines)
