"""The paper's candidate boundaries of W0 and W_i (Sections II-III).

A candidate boundary is the image of a one-parameter family of
configurations. Nearly every family holds two joints fixed and lets the
third turn over a range, so its image is a circular
:class:`~ftws.arrangement.Arc` (centre, radius, angle range) that also
remembers the joint values that make it. The families that are not circles
(a physical limit on joint 1 combined with ``nJ_2 = 0`` or ``nJ_3 = 0``, and
the traces of corners where both elbow branches sit on limits at one lock
angle) are :class:`~ftws.arrangement.ParamCurve` objects, evaluated
pointwise in closed form.

* Pre-failure, :func:`candidates_w0` (Section III-B): ``nJ = 0``; one joint
  at an artificial limit with ``nJ_i = 0``; two joints at artificial limits.
* Post-failure, :func:`candidates_wi` (Section III-C): the locked joint at a
  limit of ``A_i`` with ``nJ_i = 0`` (Step 1(a)) or with a healthy joint at a
  physical limit (1(b)); ``nJ_i = 0`` with a healthy joint at a physical
  limit (1(c)); ``nJ = 0`` (Step 2); plus the folds where a self-motion
  touches a limit face and the corner traces the paper's families miss.

The candidate sets are a superset of the true boundaries: every piece is
later tested on both sides with the exact membership tests
(:mod:`ftws.regions`), so extra candidates cost time, never correctness.
How the curves are cut into pieces is generic geometry, in
:mod:`ftws.arrangement`. Angles are in radians.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .angles import angle_offset
from .arrangement import Arc, Curve, ParamCurve, without_arc_copies
from .kinematics import forward_kinematics
from .names import JOINTS, PRE_FAILURE, locked_joint
from .robot import JointLimits, Robot
from .tolerances import (
    DEGENERATE_TOL,
    TWO_PI,
)
from .traces import corner_family, family_runs, null_q1_curves

__all__ = [
    "Arc",
    "ParamCurve",
    "Curve",
    "candidates_w0",
    "candidates_wi",
    "candidates",
]

Array = npt.NDArray[np.float64]

_PI = math.pi
_SINGULAR = (0.0, _PI)


# --------------------------------------------------------------------------- families


def _in_range(value: float, lim: JointLimits) -> bool:
    # in_interval on one float, in plain Python (this runs for every candidate).
    return lim.span >= TWO_PI or angle_offset(value, lim.lower) <= lim.span


def _arc(
    links: Sequence[float],
    q: Sequence[float],
    free: int,
    lim: JointLimits,
    family: str,
) -> Arc | None:
    """The image of ``q`` with joint ``free`` turning over ``lim``; None if it is a point."""
    l1, l2, l3 = links
    q1, q2, q3 = q
    if free == 1:
        p0 = complex(*forward_kinematics(links, [0.0, q2, q3]))
        center, radius, offset = 0j, abs(p0), math.atan2(p0.imag, p0.real)
    elif free == 2:
        v = complex(l2 + l3 * math.cos(q3), l3 * math.sin(q3))
        center = complex(l1 * math.cos(q1), l1 * math.sin(q1))
        radius, offset = abs(v), q1 + math.atan2(v.imag, v.real)
    else:
        center = complex(
            l1 * math.cos(q1) + l2 * math.cos(q1 + q2), l1 * math.sin(q1) + l2 * math.sin(q1 + q2)
        )
        radius, offset = l3, q1 + q2
    if radius <= DEGENERATE_TOL * (l1 + l2 + l3):
        return None
    fixed = [float(q1), float(q2), float(q3)]
    fixed[free - 1] = math.nan
    return Arc(
        center=(center.real, center.imag),
        radius=float(radius),
        phi0=float(lim.lower + offset),
        span=float(lim.span),
        free=free,
        fixed=(fixed[0], fixed[1], fixed[2]),
        offset=float(offset),
        family=family,
    )


def _pinned_by_null(links: Sequence[float], joint: int, value: float) -> list[float] | None:
    """Solutions of ``nJ_joint = 0`` for the other of (q2, q3), given ``q_joint = value``.

    ``joint`` 1: ``nJ_1 = l2 l3 sin q3`` pins q3 in {0, pi}. ``joint`` 2: pins q3;
    ``joint`` 3: pins q2. Returns None when ``nJ_joint`` vanishes identically
    (``l1 = l2, q2 = pi`` or ``l2 = l3, q3 = pi``).
    """
    l1, l2, l3 = links
    if joint == 1:
        return list(_SINGULAR)
    if joint == 2:  # l2 sin q3 + l1 sin(q2 + q3) = 0 with q2 = value
        a, b = l2 + l1 * math.cos(value), l1 * math.sin(value)
    else:  # l2 sin q2 + l3 sin(q2 + q3) = 0 with q3 = value
        a, b = l2 + l3 * math.cos(value), l3 * math.sin(value)
    if math.hypot(a, b) <= DEGENERATE_TOL * (l1 + l2 + l3):
        return None
    root = math.atan2(-b, a)
    return [root, root + _PI]


def _face_critical(
    links: Sequence[float], joint: int, value: float, ranges: Sequence[JointLimits], tag: str
) -> list[Curve]:
    """Images of ``q_joint = value`` with ``nJ_joint = 0``: where a self-motion touches the face."""
    l1, l2, l3 = links
    out: list[Curve | None] = []
    pinned = _pinned_by_null(links, joint, value)
    if joint == 1:
        # q1 fixed, q3 in {0, pi}, q2 turns.
        for q3 in _SINGULAR:
            if _in_range(q3, ranges[2]):
                out.append(_arc(links, (value, 0.0, q3), 2, ranges[1], f"{tag}:q1=b,nJ1=0"))
        return [c for c in out if c is not None]
    if pinned is None:
        # The face maps onto a circle about the base (joint 3, or the tip, on the base).
        if joint == 2:  # l1 = l2, q2 = pi: joint 3 sits on the base, radius l3
            span = min(TWO_PI, ranges[0].span + ranges[2].span)
            lim = JointLimits(
                ranges[0].lower + ranges[2].lower, ranges[0].lower + ranges[2].lower + span
            )
            arc = _arc(links, (0.0, value, 0.0), 1, lim, f"{tag}:q2=b,nJ2==0")
        else:  # l2 = l3, q3 = pi: the tip sits on joint 2, radius l1
            arc = _arc(links, (0.0, 0.0, value), 1, ranges[0], f"{tag}:q3=b,nJ3==0")
        return [arc] if arc is not None else []
    for other in pinned:
        if joint == 2:
            if _in_range(other, ranges[2]):
                out.append(_arc(links, (0.0, value, other), 1, ranges[0], f"{tag}:q2=b,nJ2=0"))
        elif _in_range(other, ranges[1]):
            out.append(_arc(links, (0.0, other, value), 1, ranges[0], f"{tag}:q3=b,nJ3=0"))
    return [c for c in out if c is not None]


def _two_fixed(
    links: Sequence[float],
    i: int,
    vi: float,
    j: int,
    vj: float,
    ranges: Sequence[JointLimits],
    tag: str,
) -> Arc | None:
    """Image of ``q_i = vi, q_j = vj`` with the third joint turning over its range."""
    k = 6 - i - j
    q = [0.0, 0.0, 0.0]
    q[i - 1], q[j - 1] = vi, vj
    return _arc(links, q, k, ranges[k - 1], tag)


def _singular(links: Sequence[float], ranges: Sequence[JointLimits], tag: str) -> list[Curve]:
    """Images of ``nJ = 0``: q2, q3 in {0, pi}, q1 turning."""
    out = []
    for q2 in _SINGULAR:
        for q3 in _SINGULAR:
            if _in_range(q2, ranges[1]) and _in_range(q3, ranges[2]):
                out.append(_arc(links, (0.0, q2, q3), 1, ranges[0], f"{tag}:nJ=0"))
    return [c for c in out if c is not None]


def candidates_w0(robot: Robot) -> list[Curve]:
    """Candidate boundaries of the pre-failure workspace ``W0 = f(C_A)``.

    The paper's 27 cases (Section III-B), taken without the sign rules (a
    superset): ``nJ = 0``; one joint at an artificial limit with ``nJ_i = 0``;
    two joints at artificial limits, the third turning.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> len(candidates_w0(robot)) > 0
    True
    """
    links = robot.links
    ranges = robot.artificial
    out: list[Curve | None] = list(_singular(links, ranges, PRE_FAILURE))
    for joint in JOINTS:
        for value in ranges[joint - 1].ends():
            out += _face_critical(links, joint, value, ranges, PRE_FAILURE)
    for i, j in itertools.combinations(JOINTS, 2):
        for vi in ranges[i - 1].ends():
            for vj in ranges[j - 1].ends():
                out.append(_two_fixed(links, i, vi, j, vj, ranges, f"W0:q{i}=a,q{j}=a"))
    return [c for c in out if c is not None]


def candidates_wi(robot: Robot, locked: int) -> list[Curve]:
    """Candidate boundaries of the post-failure workspace ``W_locked``.

    The paper's Step 1 (a)-(c) and Step 2 (Section III-C), plus the folds where
    a self-motion touches a physical-limit face (``q_j = b_j``, ``nJ_j = 0``),
    the traces of corners with both free joints on limits, and the traces of
    the corners where both elbow branches sit on limits at one lock angle.
    The locked joint ranges over ``A_locked``, the others over their physical
    limits.
    """
    links = robot.links
    ranges = robot.ranges_locked(locked)
    tag = f"W{locked}"
    healthy = [j for j in JOINTS if j != locked]
    out: list[Curve | None] = list(_singular(links, ranges, tag))
    a_ends = ranges[locked - 1].ends()
    for value in a_ends:  # (a) the locked joint at an artificial limit, nJ_i = 0
        out += _face_critical(links, locked, value, ranges, tag)
        for j in healthy:  # (b) ... with a healthy joint at a physical limit
            for vj in ranges[j - 1].ends():
                out.append(
                    _two_fixed(links, locked, value, j, vj, ranges, f"{tag}:q{locked}=a,q{j}=b")
                )
    # (c) with joint 1 on a limit: curves, one family for both limits.
    b1_ends = ranges[0].ends()
    null_q1 = (
        null_q1_curves(links, locked, b1_ends, ranges, f"{tag}:nJ{locked}=0,q1=b")
        if locked != 1 and b1_ends
        else []
    )
    for j in healthy:
        for e, vj in enumerate(ranges[j - 1].ends()):
            out += _face_critical(links, j, vj, ranges, tag)  # fold on a limit face
            if j == 1:
                out += null_q1[e]
            else:
                out += _null_with_limit(links, locked, j, vj, ranges, tag)  # (c)
    j, k = healthy
    for vj in ranges[j - 1].ends():
        for vk in ranges[k - 1].ends():
            out.append(_two_fixed(links, j, vj, k, vk, ranges, f"{tag}:q{j}=b,q{k}=b"))
    out += _branch_corner_traces(links, locked, ranges, tag)
    return without_arc_copies([c for c in out if c is not None], float(sum(links)))


def candidates(robot: Robot, region: str) -> list[Curve]:
    """Candidate boundaries of ``"W0"``, ``"W1"``, ``"W2"`` or ``"W3"``.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> sorted({c.family.split(":")[0] for c in candidates(robot, "W3")})
    ['W3']
    >>> candidates(robot, "WF")
    Traceback (most recent call last):
    ...
    ValueError: a post-failure region is one of W1, W2, W3, got 'WF'
    """
    if region == PRE_FAILURE:
        return candidates_w0(robot)
    return candidates_wi(robot, locked_joint(region))


# ---- (c): nJ_i = 0 with a healthy joint at a physical limit


def _null_with_limit(
    links: Sequence[float], i: int, j: int, vj: float, ranges: Sequence[JointLimits], tag: str
) -> list[Curve | None]:
    l1, l2, l3 = links
    fam = f"{tag}:nJ{i}=0,q{j}=b"
    if i == 1:
        if j == 2:
            return [
                _arc(links, (0.0, vj, q3), 1, ranges[0], fam)
                for q3 in _SINGULAR
                if _in_range(q3, ranges[2])
            ]
        return []  # q3 pinned twice: not a curve
    if j == 1:  # curves, not arcs: see null_q1_curves (candidates_wi calls it for both limits)
        return [c for end in null_q1_curves(links, i, [vj], ranges, fam) for c in end]
    # i = 2, j = 3: l2 sin b + l1 sin(q2 + b) = 0;  i = 3, j = 2: l2 sin b + l3 sin(b + q3) = 0.
    denom = l1 if i == 2 else l3
    ratio = -l2 * math.sin(vj) / denom
    if abs(ratio) > 1.0:
        return []
    base = math.asin(ratio)
    out: list[Curve | None] = []
    for angle in (base, _PI - base):
        qi = angle - vj
        if not _in_range(qi, ranges[i - 1]):
            continue
        q = [0.0, 0.0, 0.0]
        q[i - 1], q[j - 1] = qi, vj
        out.append(_arc(links, q, 1, ranges[0], fam))
    return out


# ---- traces of corners where both elbow branches sit on limits at one lock angle


def _branch_corner_traces(
    links: Sequence[float], locked: int, ranges: Sequence[JointLimits], tag: str
) -> list[Curve | None]:
    """Where the two elbow branches of the healthy 2R both sit on limit faces at one lock angle.

    Then two separate intervals of good lock angles meet: a corner of the
    post-failure workspace ``f(iC(theta))`` that moves as ``theta`` runs over
    ``A_i``, and whose trace can bound ``W_i``. Every pair of faces is one
    member (two for faces on one joint) of one vectorised family
    (:func:`ftws.traces.corner_family`); pairs whose free joints both turn
    joint 1 about the base are arcs (:func:`_concentric_trace`).
    """
    healthy = [j for j in JOINTS if j != locked]
    faces = [(j, v) for j in healthy for v in ranges[j - 1].ends()]
    lim = ranges[locked - 1]
    # In order: per pair either its concentric arcs or its members (one per sign).
    slots: list[list[Curve | None] | int] = []
    pairs: list[tuple[tuple[int, float], tuple[int, float]]] = []
    fams: list[str] = []
    n_members = 0
    for a in range(len(faces)):
        for b in range(a + 1, len(faces)):
            face_a, face_b = faces[a], faces[b]
            fam = f"{tag}:corner q{face_a[0]}=b,q{face_b[0]}=b"
            ka = 6 - locked - face_a[0]
            kb = 6 - locked - face_b[0]
            if locked != 1 and ka == 1 and kb == 1:
                slots.append(_concentric_trace(links, locked, face_a, face_b, ranges, fam))
                continue
            pairs.append((face_a, face_b))
            for _ in (1.0, -1.0) if face_a[0] == face_b[0] else (0.0,):
                slots.append(n_members)
                fams.append(fam)
                n_members += 1
    if not pairs:
        return [c for slot in slots if not isinstance(slot, int) for c in slot]
    family, _ = corner_family(links, locked, pairs, ranges)
    if locked == 1:
        # Everything turns rigidly with joint 1: each corner traces an arc about the base.
        q = family(np.full(n_members, lim.lower), np.arange(n_members))
        per_member: list[list[Curve | None]] = [
            _rotating_trace(links, q[m], lim, fams[m]) for m in range(n_members)
        ]
    else:
        runs = family_runs(family, fams, links, lim.lower, lim.lower + lim.span)
        per_member = [list(member) for member in runs]
    out: list[Curve | None] = []
    for slot in slots:
        out += per_member[slot] if isinstance(slot, int) else slot
    return out


def _concentric_trace(
    links: Sequence[float],
    locked: int,
    face_a: tuple[int, float],
    face_b: tuple[int, float],
    ranges: Sequence[JointLimits],
    fam: str,
) -> list[Curve | None]:
    """Both faces turn joint 1 about the base: their circles meet only where the radii agree.

    At such a lock angle every point of that circle has one elbow branch on
    each face, so the whole circle is a candidate (an arc about the base).
    """
    l1, l2, l3 = links

    def vec(v: float) -> complex:
        if locked == 2:  # q3 = v: radius |l1 + e(theta) (l2 + l3 e(v))|
            return complex(l2 + l3 * math.cos(v), l3 * math.sin(v))
        # locked 3, q2 = v: radius |w + l3 e(v + theta)|, w = l1 + l2 e(v)
        w = complex(l1 + l2 * math.cos(v), l2 * math.sin(v))
        return w.conjugate() * complex(math.cos(v), math.sin(v))

    va, vb = vec(face_a[1]), vec(face_b[1])
    if locked == 2:
        z, rhs, amp = va - vb, abs(vb) ** 2 - abs(va) ** 2, 2 * l1
    else:
        wa = complex(l1 + l2 * math.cos(face_a[1]), l2 * math.sin(face_a[1]))
        wb = complex(l1 + l2 * math.cos(face_b[1]), l2 * math.sin(face_b[1]))
        z, rhs, amp = va - vb, abs(wb) ** 2 - abs(wa) ** 2, 2 * l3
    if abs(z) <= DEGENERATE_TOL:
        return []  # the two circles coincide for every lock angle: no event
    c = rhs / (amp * abs(z))
    if abs(c) > 1.0:
        return []
    out: list[Curve | None] = []
    lim = ranges[locked - 1]
    for theta in {-math.atan2(z.imag, z.real) + d for d in (math.acos(c), -math.acos(c))}:
        if not _in_range(theta, lim):
            continue
        for face in (face_a, face_b):
            q = [0.0, 0.0, 0.0]
            q[locked - 1] = theta
            q[face[0] - 1] = face[1]
            out.append(_arc(links, q, 1, ranges[0], fam))
            if ranges[0].is_full:
                break
    return out


def _rotating_trace(
    links: Sequence[float], q: Array, lim: JointLimits, fam: str
) -> list[Curve | None]:
    """The arc about the base a corner ``q`` (at the lock angle ``lim.lower``) turns on."""
    if not np.all(np.isfinite(q)):
        return []
    return [_arc(links, (0.0, q[1], q[2]), 1, lim, fam)]
