"""Candidate boundaries of W0 and W_i, their intersections, and the split into pieces.

A candidate boundary is the image of a one-parameter family of configurations
(Section III of the paper). Nearly every family holds two joints fixed and
lets the third turn over a range, so its image is a circular :class:`Arc`
(centre, radius, angle range) that also remembers the joint values that make
it. The families that are not circles (a physical limit on joint 1 combined
with ``nJ_2 = 0`` or ``nJ_3 = 0``, and the traces of corners where both elbow
branches sit on limits at one lock angle) are :class:`ParamCurve` objects,
evaluated pointwise in closed form.

The candidate sets are a superset of the true boundaries: every piece is
later tested on both sides with the exact membership tests, so extra
candidates cost time, never correctness. Angles are in radians.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ._constants import ANGLE_TOL, DEGENERATE_TOL, MERGE_TOL, TANGENT_TOL, TWO_PI
from .angles import in_interval, interval_offset
from .kinematics import forward_kinematics
from .robot import JointLimits, Robot

__all__ = [
    "Arc",
    "ParamCurve",
    "Curve",
    "Piece",
    "candidates_w0",
    "candidates_wi",
    "candidates",
    "split_into_pieces",
    "intersection_params",
]

Array = npt.NDArray[np.float64]

_PI = math.pi
_SINGULAR = (0.0, _PI)


# --------------------------------------------------------------------------- curves


@dataclass(frozen=True, eq=False)
class Arc:
    """A circular arc ``center + radius * e(phi)``, ``phi`` in ``[phi0, phi0 + span]``.

    The arc is the image of configurations with two joints fixed and the
    joint ``free`` turning: ``q_free = phi - offset``.

    Attributes
    ----------
    center : tuple of float
    radius : float
    phi0, span : float
        Start angle and angular extent (radians), ``0 <= span <= 2 pi``.
    free : int
        The joint (1, 2 or 3) that turns along the arc.
    fixed : tuple of float
        Joint angles ``(q1, q2, q3)``; the entry of ``free`` is NaN.
    offset : float
        ``q_free = phi - offset``.
    family : str
        Which candidate case produced the arc, for inspection.
    """

    center: tuple[float, float]
    radius: float
    phi0: float
    span: float
    free: int
    fixed: tuple[float, float, float]
    offset: float
    family: str

    @property
    def t0(self) -> float:
        """Start of the parameter range (the angle ``phi``)."""
        return self.phi0

    @property
    def t1(self) -> float:
        """End of the parameter range."""
        return self.phi0 + self.span

    def point(self, t: npt.ArrayLike) -> Array:
        """Points at parameters ``t`` (angles, radians), shape ``t.shape + (2,)``."""
        t = np.asarray(t, dtype=float)
        return np.stack(
            [self.center[0] + self.radius * np.cos(t), self.center[1] + self.radius * np.sin(t)],
            axis=-1,
        )

    def tangent(self, t: npt.ArrayLike) -> Array:
        """Derivative ``d point / dt``."""
        t = np.asarray(t, dtype=float)
        return self.radius * np.stack([-np.sin(t), np.cos(t)], axis=-1)

    def joints(self, t: npt.ArrayLike) -> Array:
        """Configurations ``(q1, q2, q3)`` (radians) that map to ``point(t)``."""
        t = np.asarray(t, dtype=float)
        q = np.broadcast_to(np.array(self.fixed), t.shape + (3,)).copy()
        q[..., self.free - 1] = t - self.offset
        return q

    def green(self, ta: float, tb: float) -> float:
        """``1/2 * integral (x dy - y dx)`` from ``ta`` to ``tb``, exactly."""
        cx, cy = self.center
        r = self.radius
        return 0.5 * (
            r * r * (tb - ta)
            + r * (cx * (math.sin(tb) - math.sin(ta)) - cy * (math.cos(tb) - math.cos(ta)))
        )

    def samples(self, ta: float, tb: float, max_error: float) -> Array:
        """Parameters from ``ta`` to ``tb`` whose chords deviate at most ``max_error``."""
        if self.radius <= max_error:
            step = _PI / 2
        else:
            step = 2.0 * math.acos(max(1.0 - max_error / self.radius, -1.0))
        n = max(1, math.ceil(abs(tb - ta) / max(step, 1e-6)))
        return np.linspace(ta, tb, n + 1)


@dataclass(eq=False)
class ParamCurve:
    """A candidate boundary that is not a circle, evaluated pointwise in closed form.

    ``func(t)`` returns configurations ``q`` of shape ``t.shape + (3,)`` (radians);
    the curve is ``f(q(t))`` for ``t`` in ``[t0, t1]``, where ``func`` is valid
    (finite).
    """

    func: Callable[[Array], Array]
    links: tuple[float, float, float]
    t0: float
    t1: float
    family: str
    _cache: dict[str, Array] = field(default_factory=dict, repr=False)

    def joints(self, t: npt.ArrayLike) -> Array:
        """Configurations (radians) along the curve."""
        return self.func(np.asarray(t, dtype=float))

    def point(self, t: npt.ArrayLike) -> Array:
        """Points at parameters ``t``."""
        return forward_kinematics(self.links, self.joints(t))

    def tangent(self, t: npt.ArrayLike) -> Array:
        """Derivative ``d point / dt`` by a central difference."""
        t = np.asarray(t, dtype=float)
        h = 1e-6 * max(1.0, self.t1 - self.t0)
        ta = np.clip(t - h, self.t0, self.t1)
        tb = np.clip(t + h, self.t0, self.t1)
        d = (tb - ta)[..., None]
        return (self.point(tb) - self.point(ta)) / np.where(d > 0, d, 1.0)

    def green(self, ta: float, tb: float) -> float:
        """``1/2 * integral (x dy - y dx)`` from ``ta`` to ``tb``.

        Sums the chords of a polyline refined until no chord deviates more than
        ``1e-7 * reach`` from the curve, each corrected by the parabolic segment
        through its mid-parameter point (4/3 of the inscribed triangle, as
        Simpson's rule). The chords alone are already within
        ``1e-7 * reach * length`` of the exact value.
        """
        scale = float(sum(self.links))
        ts = self.samples(ta, tb, 1e-7 * scale)
        p = self.point(ts)
        pm = self.point(0.5 * (ts[:-1] + ts[1:]))
        p0, p1 = p[:-1], p[1:]
        chords = 0.5 * (p0[:, 0] * p1[:, 1] - p0[:, 1] * p1[:, 0])
        d1, dm = p1 - p0, pm - p0
        bulge = (2.0 / 3.0) * (dm[:, 0] * d1[:, 1] - dm[:, 1] * d1[:, 0])
        return float(np.sum(chords) - np.sum(bulge))

    def samples(self, ta: float, tb: float, max_error: float) -> Array:
        """Parameters from ``ta`` to ``tb``, refined until chords deviate at most ``max_error``."""
        ts = np.linspace(ta, tb, 33)
        for _ in range(64):
            mid = 0.5 * (ts[:-1] + ts[1:])
            p0, p1, pm = self.point(ts[:-1]), self.point(ts[1:]), self.point(mid)
            chord = p1 - p0
            length = np.hypot(chord[:, 0], chord[:, 1])
            rel = pm - p0
            dev = np.abs(chord[:, 0] * rel[:, 1] - chord[:, 1] * rel[:, 0]) / np.where(
                length > 0, length, 1.0
            )
            # A chord much shorter than its mid-point offset is a cusp-like end: refine it too.
            dev = np.maximum(dev, np.where(length > 0, 0.0, np.hypot(rel[:, 0], rel[:, 1])))
            bad = (dev > max_error) & (np.diff(ts) > 1e-15)
            if not bad.any() or len(ts) > 200_000:
                break
            ts = np.sort(np.concatenate([ts, mid[bad]]))
        return ts


Curve = Arc | ParamCurve


@dataclass(frozen=True, eq=False)
class Piece:
    """A simple piece of a candidate curve between two consecutive split parameters.

    The paper's W-check: each piece is tested as a whole for membership of the
    true boundary.
    """

    curve: Curve
    ta: float
    tb: float

    @property
    def family(self) -> str:
        """The candidate case of the parent curve."""
        return self.curve.family

    def midpoint_param(self) -> float:
        """Parameter of the piece's middle."""
        return 0.5 * (self.ta + self.tb)

    def polyline(self, max_error: float) -> Array:
        """Points along the piece, shape (M, 2), at most ``max_error`` from the curve."""
        return self.curve.point(self.curve.samples(self.ta, self.tb, max_error))

    def green(self) -> float:
        """The piece's contribution ``1/2 * integral (x dy - y dx)`` along increasing parameter."""
        return self.curve.green(self.ta, self.tb)

    def joints(self, n: int = 2) -> Array:
        """``n`` configurations (radians) evenly along the piece, shape (n, 3)."""
        return self.curve.joints(np.linspace(self.ta, self.tb, n))


# --------------------------------------------------------------------------- families


def _in_range(value: float, lim: JointLimits) -> bool:
    return bool(in_interval(value, lim.lower, lim.span))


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
    out: list[Curve] = []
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
    out: list[Curve] = list(_singular(links, ranges, "W0"))
    for joint in (1, 2, 3):
        for value in ranges[joint - 1].ends():
            out += _face_critical(links, joint, value, ranges, "W0")
    for i, j in ((1, 2), (1, 3), (2, 3)):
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
    healthy = [j for j in (1, 2, 3) if j != locked]
    out: list[Curve | None] = list(_singular(links, ranges, tag))
    a_ends = ranges[locked - 1].ends()
    for value in a_ends:  # (a) the locked joint at an artificial limit, nJ_i = 0
        out += _face_critical(links, locked, value, ranges, tag)
        for j in healthy:  # (b) ... with a healthy joint at a physical limit
            for vj in ranges[j - 1].ends():
                out.append(
                    _two_fixed(links, locked, value, j, vj, ranges, f"{tag}:q{locked}=a,q{j}=b")
                )
    for j in healthy:
        for vj in ranges[j - 1].ends():
            out += _face_critical(links, j, vj, ranges, tag)  # fold on a limit face
            out += _null_with_limit(links, locked, j, vj, ranges, tag)  # (c)
    j, k = healthy
    for vj in ranges[j - 1].ends():
        for vk in ranges[k - 1].ends():
            out.append(_two_fixed(links, j, vj, k, vk, ranges, f"{tag}:q{j}=b,q{k}=b"))
    out += _branch_corner_traces(links, locked, ranges, tag)
    return _without_arc_copies([c for c in out if c is not None], float(sum(links)))


#: Points of a non-circular candidate checked against the arcs by :func:`_without_arc_copies`.
_COPY_SAMPLES = 257
#: Bisection steps locating the end of a stretch copied from an arc.
_COPY_BISECT_STEPS = 48


def _without_arc_copies(curves: list[Curve], scale: float) -> list[Curve]:
    """Cut out of each non-circular curve the stretches that lie on one of the arcs.

    A corner trace can retrace another candidate: with symmetric limits the
    mirror image of one box corner's arc is the arc of the opposite corner,
    over the mirrored lock range, so the two coincide where the ranges overlap
    (wholly when the range is symmetric). Both would then be classified as
    boundary there and counted twice by Green's theorem, so the copy goes and
    the arc (exact, and grouped with the arcs it coincides with) stays. The
    ends of each copied stretch are located by bisection on the parameter.
    """
    arcs = [c for c in curves if isinstance(c, Arc)]
    if not arcs:
        return curves
    cen = np.array([a.center for a in arcs])
    rad = np.array([a.radius for a in arcs])
    phi0 = np.array([a.phi0 for a in arcs])
    span = np.array([a.span for a in arcs])
    tol = MERGE_TOL * scale
    slack = tol / np.maximum(rad, tol)

    def on_an_arc(pts: Array) -> npt.NDArray[np.bool_]:
        rel = pts[:, None, :] - cen[None]
        with np.errstate(invalid="ignore"):
            on_circle = np.abs(np.hypot(rel[..., 0], rel[..., 1]) - rad[None]) <= tol
        ang = np.arctan2(rel[..., 1], rel[..., 0])
        on_arc = interval_offset(ang + slack[None], phi0[None]) <= span[None] + 2 * slack[None]
        return np.any(on_circle & on_arc, axis=1)

    out: list[Curve] = []
    for c in curves:
        if isinstance(c, Arc):
            out.append(c)
            continue
        ts = np.linspace(c.t0, c.t1, _COPY_SAMPLES)
        pts = c.point(ts)
        on = on_an_arc(pts) & np.all(np.isfinite(pts), axis=1)
        # A stretch is copied where two neighbouring samples lie on an arc (one
        # alone is a crossing or a touch, not a copy).
        run = on & (np.roll(on, 1) | np.roll(on, -1))
        run[0] = on[0] and on[1]
        run[-1] = on[-1] and on[-2]
        if not run.any():
            out.append(c)
            continue
        if run.all():
            continue

        def edge(t_on: float, t_off: float, curve: ParamCurve = c) -> float:
            for _ in range(_COPY_BISECT_STEPS):
                mid = 0.5 * (t_on + t_off)
                if on_an_arc(curve.point(np.array([mid]))).item():
                    t_on = mid
                else:
                    t_off = mid
            return t_off

        k = 0
        n = len(ts)
        while k < n:
            if run[k]:
                k += 1
                continue
            start = k
            while k < n and not run[k]:
                k += 1
            lo = ts[start] if start == 0 else edge(ts[start - 1], ts[start])
            hi = ts[k - 1] if k == n else edge(ts[k], ts[k - 1])
            if hi > lo:
                out.append(ParamCurve(func=c.func, links=c.links, t0=lo, t1=hi, family=c.family))
    return out


def candidates(robot: Robot, region: str) -> list[Curve]:
    """Candidate boundaries of ``"W0"``, ``"W1"``, ``"W2"`` or ``"W3"``."""
    if region == "W0":
        return candidates_w0(robot)
    return candidates_wi(robot, int(region[1]))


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
    if j == 1:
        return _null_curves_q1(links, i, vj, ranges, fam)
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


def _null_curves_q1(
    links: Sequence[float], i: int, b1: float, ranges: Sequence[JointLimits], fam: str
) -> list[Curve | None]:
    """``q1 = b1`` with ``nJ_i = 0`` (i = 2 or 3): curves parametrised by ``q_i``."""
    l1, l2, l3 = links
    out: list[Curve | None] = []
    lim = ranges[i - 1]
    other = 5 - i  # the joint pinned by nJ_i = 0: q3 for i = 2, q2 for i = 3
    for branch in (0.0, _PI):

        def func(t: Array, branch: float = branch) -> Array:
            if i == 2:  # (l2 + l1 cos q2) sin q3 + l1 sin q2 cos q3 = 0
                pinned = np.arctan2(-l1 * np.sin(t), l2 + l1 * np.cos(t)) + branch
            else:  # (l2 + l3 cos q3) sin q2 + l3 sin q3 cos q2 = 0
                pinned = np.arctan2(-l3 * np.sin(t), l2 + l3 * np.cos(t)) + branch
            ok = in_interval(pinned, ranges[other - 1].lower, ranges[other - 1].span)
            q = np.empty(np.shape(t) + (3,))
            q[..., 0] = b1
            q[..., i - 1] = t
            q[..., other - 1] = np.where(ok, pinned, np.nan)
            return q

        out += _param_runs(func, links, lim.lower, lim.lower + lim.span, fam)
    return out


# ---- traces of corners where both elbow branches sit on limits at one lock angle


def _branch_corner_traces(
    links: Sequence[float], locked: int, ranges: Sequence[JointLimits], tag: str
) -> list[Curve | None]:
    """Where the two elbow branches of the healthy 2R both sit on limit faces at one lock angle.

    Then two separate intervals of good lock angles meet: a corner of the
    post-failure workspace ``f(iC(theta))`` that moves as ``theta`` runs over
    ``A_i``, and whose trace can bound ``W_i``.
    """
    healthy = [j for j in (1, 2, 3) if j != locked]
    faces = [(j, v) for j in healthy for v in ranges[j - 1].ends()]
    out: list[Curve | None] = []
    for a in range(len(faces)):
        for b in range(a + 1, len(faces)):
            out += _corner_trace(links, locked, faces[a], faces[b], ranges, tag)
    return out


def _face_circle(
    links: Sequence[float], locked: int, theta: Array, face: tuple[int, float]
) -> tuple[Array, Array, Array]:
    """Circle traced by the free healthy joint with ``q_locked = theta`` and ``q_j = v``.

    Returns centres (K, 2), radii (K,) and the angle offset (K,) such that the
    free joint is ``phi - offset``.
    """
    l1, l2, l3 = links
    j, v = face
    k = 6 - locked - j
    theta = np.asarray(theta, dtype=float)
    q = np.zeros(theta.shape + (3,))
    q[..., locked - 1] = theta
    q[..., j - 1] = v
    # Reuse the arc construction, vectorised by hand for the three free joints.
    if k == 1:
        p0 = forward_kinematics(links, q)
        center = np.zeros_like(p0)
        radius = np.hypot(p0[..., 0], p0[..., 1])
        offset = np.arctan2(p0[..., 1], p0[..., 0])
    elif k == 2:
        q1, q3 = q[..., 0], q[..., 2]
        vx, vy = l2 + l3 * np.cos(q3), l3 * np.sin(q3)
        center = l1 * np.stack([np.cos(q1), np.sin(q1)], axis=-1)
        radius = np.hypot(vx, vy)
        offset = q1 + np.arctan2(vy, vx)
    else:
        q1, q2 = q[..., 0], q[..., 1]
        center = np.stack(
            [l1 * np.cos(q1) + l2 * np.cos(q1 + q2), l1 * np.sin(q1) + l2 * np.sin(q1 + q2)],
            axis=-1,
        )
        radius = np.full(theta.shape, float(l3))
        offset = q1 + q2
    return center, radius, offset


def _corner_trace(
    links: Sequence[float],
    locked: int,
    face_a: tuple[int, float],
    face_b: tuple[int, float],
    ranges: Sequence[JointLimits],
    tag: str,
) -> list[Curve | None]:
    fam = f"{tag}:corner q{face_a[0]}=b,q{face_b[0]}=b"
    lim = ranges[locked - 1]
    ka = 6 - locked - face_a[0]
    kb = 6 - locked - face_b[0]
    scale = float(sum(links))
    if locked != 1 and ka == 1 and kb == 1:
        return _concentric_trace(links, locked, face_a, face_b, ranges, fam)
    out: list[Curve | None] = []
    same_joint = face_a[0] == face_b[0]
    # On two different joints the face circles always share the point of the one
    # configuration on both faces (a corner of the box, already a candidate); the
    # trace is their other meeting point, its mirror image across the line of centres.
    signs = (1.0, -1.0) if same_joint else (0.0,)
    for sign in signs:

        def func(t: Array, sign: float = sign) -> Array:
            t = np.asarray(t, dtype=float)
            ca, ra, oa = _face_circle(links, locked, t, face_a)
            cb, rb, ob = _face_circle(links, locked, t, face_b)
            d = cb - ca
            dist = np.hypot(d[..., 0], d[..., 1])
            with np.errstate(divide="ignore", invalid="ignore"):
                ux, uy = d[..., 0] / dist, d[..., 1] / dist
                if same_joint:
                    along = (dist**2 + ra**2 - rb**2) / (2 * dist)
                    h2 = ra**2 - along**2
                    ok = (dist > TANGENT_TOL * scale) & (h2 >= 0)
                    h = np.sqrt(np.where(ok, h2, 0.0))
                    px = ca[..., 0] + along * ux - sign * h * uy
                    py = ca[..., 1] + along * uy + sign * h * ux
                else:
                    q0 = np.zeros(t.shape + (3,))
                    q0[..., locked - 1] = t
                    q0[..., face_a[0] - 1] = face_a[1]
                    q0[..., face_b[0] - 1] = face_b[1]
                    p0 = forward_kinematics(links, q0)
                    rel = p0 - ca
                    along = rel[..., 0] * ux + rel[..., 1] * uy
                    px = 2 * (ca[..., 0] + along * ux) - p0[..., 0]
                    py = 2 * (ca[..., 1] + along * uy) - p0[..., 1]
                    ok = dist > TANGENT_TOL * scale
            phia = np.arctan2(py - ca[..., 1], px - ca[..., 0])
            phib = np.arctan2(py - cb[..., 1], px - cb[..., 0])
            qa, qb = phia - oa, phib - ob
            ok &= in_interval(qa, ranges[ka - 1].lower, ranges[ka - 1].span)
            ok &= in_interval(qb, ranges[kb - 1].lower, ranges[kb - 1].span)
            q = np.zeros(t.shape + (3,))
            q[..., locked - 1] = t
            q[..., face_a[0] - 1] = face_a[1]
            q[..., ka - 1] = qa
            return np.where(ok[..., None], q, np.nan)

        if locked == 1:
            out += _rotating_traces(func, links, lim, fam)
        else:
            out += _param_runs(func, links, lim.lower, lim.lower + lim.span, fam)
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


def _rotating_traces(
    func: Callable[[Array], Array], links: Sequence[float], lim: JointLimits, fam: str
) -> list[Curve | None]:
    """With joint 1 locked everything turns rigidly with it: corners trace arcs about the base."""
    q = func(np.array([lim.lower]))[0]
    if not np.all(np.isfinite(q)):
        return []
    return [_arc(links, (0.0, q[1], q[2]), 1, lim, fam)]


def _param_runs(
    func: Callable[[Array], Array],
    links: Sequence[float],
    t0: float,
    t1: float,
    fam: str,
    samples: int = 181,
) -> list[Curve | None]:
    """Split ``[t0, t1]`` into runs where ``func`` is finite, ends refined by bisection."""
    links = (float(links[0]), float(links[1]), float(links[2]))
    ts = np.linspace(t0, t1, samples)
    valid = np.all(np.isfinite(func(ts)), axis=-1)
    out: list[Curve | None] = []
    k = 0
    while k < samples:
        if not valid[k]:
            k += 1
            continue
        start = k
        while k + 1 < samples and valid[k + 1]:
            k += 1
        stop = k
        lo = ts[start] if start == 0 else _bisect_valid(func, ts[start], ts[start - 1])
        hi = ts[stop] if stop == samples - 1 else _bisect_valid(func, ts[stop], ts[stop + 1])
        if hi - lo > MERGE_TOL:
            out.append(ParamCurve(func=func, links=links, t0=float(lo), t1=float(hi), family=fam))
        k += 1
    return out


def _bisect_valid(func: Callable[[Array], Array], good: float, bad: float) -> float:
    for _ in range(60):
        mid = 0.5 * (good + bad)
        if np.all(np.isfinite(func(np.array([mid])))):
            good = mid
        else:
            bad = mid
    return good


# --------------------------------------------------------------------------- intersections


def _arc_arc_params(a: Arc, b: Arc, scale: float) -> list[tuple[float, float]]:
    """Parameters ``(ta, tb)`` where two arcs meet (closed form)."""
    ax, ay = a.center
    bx, by = b.center
    dx, dy = bx - ax, by - ay
    d = math.hypot(dx, dy)
    tol = TANGENT_TOL * scale
    out: list[tuple[float, float]] = []
    if d <= tol and abs(a.radius - b.radius) <= tol:
        # One circle: split each arc where the other starts or ends.
        for t in (b.t0, b.t1):
            if _on_arc(a, t):
                out.append((t, t))
        for t in (a.t0, a.t1):
            if _on_arc(b, t):
                out.append((t, t))
        return out
    if d <= tol or d > a.radius + b.radius + tol or d < abs(a.radius - b.radius) - tol:
        return out
    along = (d * d + a.radius**2 - b.radius**2) / (2 * d)
    h2 = a.radius**2 - along**2
    h = math.sqrt(h2) if h2 > 0 else 0.0
    ux, uy = dx / d, dy / d
    signs = (0.0,) if h <= tol else (1.0, -1.0)
    for s in signs:
        px = ax + along * ux - s * h * uy
        py = ay + along * uy + s * h * ux
        ta = math.atan2(py - ay, px - ax)
        tb = math.atan2(py - by, px - bx)
        if _on_arc(a, ta) and _on_arc(b, tb):
            out.append((ta, tb))
    return out


_JUNCTION_TOL = 1e-7


def _on_arc(arc: Arc, t: float, tol: float = ANGLE_TOL) -> bool:
    u = float(interval_offset(t, arc.phi0))
    return u <= arc.span + tol or u >= TWO_PI - tol


def _to_param(arc: Arc, t: float) -> float:
    """Map an angle onto ``[t0, t1]`` of the arc (clamped to the nearer end when off it)."""
    u = float(interval_offset(t, arc.phi0))
    if u > arc.span and u - arc.span > TWO_PI - u:
        u = 0.0  # just before the start
    return arc.phi0 + min(u, arc.span)


def _nearest_on_polyline(points: Array, poly: Array) -> Array:
    """Distance from each point to a polyline, shape (N,)."""
    a0, a1 = poly[:-1], poly[1:]
    d = a1 - a0
    len2 = np.einsum("ij,ij->i", d, d)
    rel = points[:, None, :] - a0[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip(np.einsum("nij,ij->ni", rel, d) / np.where(len2 > 0, len2, 1.0), 0.0, 1.0)
    foot = a0[None] + u[..., None] * d[None]
    dist = np.hypot(points[:, None, 0] - foot[..., 0], points[:, None, 1] - foot[..., 1])
    return dist.min(axis=1)


def _general_params(a: Curve, b: Curve, scale: float) -> list[tuple[float, float]]:
    """Meeting points involving a non-circular curve, crossings and tangencies alike.

    Local minima of the distance from ``a``'s samples to ``b`` that come close
    to zero are refined by least squares on both parameters; a refined gap
    below ``1e-9 * reach`` is a meeting point.
    """
    tol = 2e-3 * scale
    ta, pa = _coarse(a, tol)
    tb, pb = _coarse(b, tol)
    # Cheap rejection: bounding boxes apart.
    if (pa.min(0) > pb.max(0) + 2 * tol).any() or (pb.min(0) > pa.max(0) + 2 * tol).any():
        return []
    dist = _nearest_on_polyline(pa, pb)
    step = float(np.hypot(*np.diff(pa, axis=0).T).max()) if len(pa) > 1 else 0.0
    near = dist < 2 * tol + 0.5 * step
    left = np.concatenate([[np.inf], dist[:-1]])
    right = np.concatenate([dist[1:], [np.inf]])
    seeds = np.flatnonzero(near & (dist <= left) & (dist <= right))
    if len(seeds) == 0:
        return []
    nearest = np.argmin(
        np.hypot(pb[None, :, 0] - pa[seeds, None, 0], pb[None, :, 1] - pa[seeds, None, 1]), axis=1
    )
    s_, t_ = _refine_meeting(a, b, ta[seeds], tb[nearest])
    gap = a.point(s_) - b.point(t_)
    ok = np.hypot(gap[:, 0], gap[:, 1]) < 1e-9 * scale
    out: list[tuple[float, float]] = []
    for sv, tv in zip(s_[ok], t_[ok]):
        if not any(abs(sv - s0) < 1e-9 and abs(tv - t0) < 1e-9 for s0, t0 in out):
            out.append((float(sv), float(tv)))
    return out


def _self_params(a: ParamCurve, scale: float) -> list[float]:
    """Parameters where a curve crosses itself (both of each pair).

    Non-adjacent chords of a fine polyline that cross seed a refinement of
    ``a(s) = a(t)``, ``s < t``.
    """
    ts, pts = _coarse(a, 1e-4 * scale)
    p0, p1 = pts[:-1], pts[1:]
    m = len(p0)
    if m < 3:
        return []
    d = p1 - p0
    i, j = np.triu_indices(m, 2)
    r, q = d[i], d[j]
    w = p0[j] - p0[i]
    den = r[:, 0] * q[:, 1] - r[:, 1] * q[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (w[:, 0] * q[:, 1] - w[:, 1] * q[:, 0]) / den
        v = (w[:, 0] * r[:, 1] - w[:, 1] * r[:, 0]) / den
    hit = (den != 0) & (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)
    if not hit.any():
        return []
    i, j, u, v = i[hit], j[hit], u[hit], v[hit]
    s0 = ts[i] + u * (ts[i + 1] - ts[i])
    t0 = ts[j] + v * (ts[j + 1] - ts[j])
    s_, t_ = _refine_meeting(a, a, s0, t0)
    gap = a.point(s_) - a.point(t_)
    ok = (np.hypot(gap[:, 0], gap[:, 1]) < 1e-9 * scale) & (np.abs(s_ - t_) > 1e-7)
    return [float(v) for v in np.concatenate([s_[ok], t_[ok]])]


def _coarse(curve: Curve, tol: float) -> tuple[Array, Array]:
    """Samples and points of a curve for the intersection search, cached on ParamCurves."""
    if isinstance(curve, ParamCurve):
        key = f"coarse:{tol!r}:{curve.t0!r}:{curve.t1!r}"
        if key not in curve._cache:
            ts = curve.samples(curve.t0, curve.t1, tol)
            curve._cache[key] = np.stack([ts, *curve.point(ts).T], axis=1)
        data = curve._cache[key]
        return data[:, 0], data[:, 1:]
    ts = curve.samples(curve.t0, curve.t1, tol)
    return ts, curve.point(ts)


def _refine_meeting(a: Curve, b: Curve, s: Array, t: Array, iters: int = 60) -> tuple[Array, Array]:
    """Levenberg-Marquardt on ``a(s) - b(t) = 0`` for a batch of starts, within both ranges.

    Converges quadratically at a crossing and linearly at a tangency.
    """
    s, t = s.astype(float).copy(), t.astype(float).copy()
    lam = np.full(len(s), 1e-6)
    scale2 = float(np.ptp(np.concatenate([a.point(s), b.point(t)]), axis=0).max() + 1.0) ** 2
    g = a.point(s) - b.point(t)
    err = np.einsum("ij,ij->i", g, g)
    for _ in range(iters):
        ja, jb = a.tangent(s), -b.tangent(t)
        a11 = np.einsum("ij,ij->i", ja, ja)
        a22 = np.einsum("ij,ij->i", jb, jb)
        a12 = np.einsum("ij,ij->i", ja, jb)
        r1 = np.einsum("ij,ij->i", ja, g)
        r2 = np.einsum("ij,ij->i", jb, g)
        d11 = a11 + lam * (a11 + 1e-300)
        d22 = a22 + lam * (a22 + 1e-300)
        det = d11 * d22 - a12 * a12
        det = np.where(np.abs(det) > 0, det, 1e-300)
        ds = -(d22 * r1 - a12 * r2) / det
        dt = -(d11 * r2 - a12 * r1) / det
        ns = np.clip(s + ds, a.t0, a.t1)
        nt = np.clip(t + dt, b.t0, b.t1)
        ng = a.point(ns) - b.point(nt)
        nerr = np.einsum("ij,ij->i", ng, ng)
        better = nerr < err
        s = np.where(better, ns, s)
        t = np.where(better, nt, t)
        g = np.where(better[:, None], ng, g)
        err = np.where(better, nerr, err)
        lam = np.where(better, lam * 0.3, lam * 10.0)
        # Stop once every start has met (gap ~ 1e-14) or stalled far from a meeting.
        if np.all((err < 1e-24 * scale2) | (lam > 1e4)):
            break
    return s, t


def _illinois(
    g: Callable[[Array, Array], Array], idx: Array, lo: Array, hi: Array, glo: Array, ghi: Array
) -> Array:
    """Roots of ``g(t, idx)`` bracketed by ``[lo, hi]`` (Illinois false position, batched)."""
    lo, hi, glo, ghi = lo.copy(), hi.copy(), glo.copy(), ghi.copy()
    side = np.zeros(len(lo), dtype=int)
    for _ in range(40):
        den = ghi - glo
        t = np.where(
            den != 0, (lo * ghi - hi * glo) / np.where(den != 0, den, 1.0), 0.5 * (lo + hi)
        )
        t = np.clip(t, np.minimum(lo, hi), np.maximum(lo, hi))
        gt = g(t, idx)
        same_lo = np.sign(gt) == np.sign(glo)
        # Move the end on the side of the new point; halve the stale end's value (Illinois).
        lo = np.where(same_lo, t, lo)
        glo = np.where(same_lo, gt, glo)
        hi = np.where(same_lo, hi, t)
        ghi = np.where(same_lo, ghi, gt)
        ghi = np.where(same_lo & (side == 1), 0.5 * ghi, ghi)
        glo = np.where(~same_lo & (side == -1), 0.5 * glo, glo)
        side = np.where(same_lo, 1, -1)
        if np.all((np.abs(hi - lo) < 1e-13) | (gt == 0)):
            break
    return np.where(np.abs(glo) < np.abs(ghi), lo, hi)


#: Extra samples in a coarse interval that ends on a circle (see :func:`_param_arc_params`).
_ZERO_END_SAMPLES = 16


def _param_arc_params(
    a: ParamCurve, arcs: Sequence[Arc], scale: float
) -> list[list[tuple[float, float]]]:
    """Meeting points of a curve with each of several arcs, from exact signed distances.

    ``g(s) = |a(s) - centre| - radius`` is exact, so crossings are its sign
    changes (refined by bisection) and tangencies its near-zero local minima
    (refined by golden-section search); each is kept where it lies on the arc.
    All arcs are refined together.
    """
    out: list[list[tuple[float, float]]] = [[] for _ in arcs]
    if not arcs:
        return out
    ts, pts = _coarse(a, 1e-3 * scale)
    cen = np.array([arc.center for arc in arcs])
    rad = np.array([arc.radius for arc in arcs])
    vals = np.hypot(pts[:, None, 0] - cen[None, :, 0], pts[:, None, 1] - cen[None, :, 1]) - rad
    tol = 1e-9 * scale

    def g(t: Array, idx: Array) -> Array:
        p = a.point(t)
        return np.hypot(p[:, 0] - cen[idx, 0], p[:, 1] - cen[idx, 1]) - rad[idx]

    found_t: list[Array] = []
    found_i: list[Array] = []
    ki, ai = np.nonzero(np.abs(vals) <= tol)
    found_t.append(ts[ki])
    found_i.append(ai)
    ki, ai = np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
    if len(ki):
        found_t.append(_illinois(g, ai, ts[ki], ts[ki + 1], vals[ki, ai], vals[ki + 1, ai]))
        found_i.append(ai)
    # A sample on the circle (often the curve's end, where it meets the arc) hides
    # a crossing between it and its neighbour: sample such intervals finer.
    zero = np.abs(vals) <= tol
    ki, ai = np.nonzero(zero[:-1] ^ zero[1:])
    if len(ki):
        frac = np.linspace(0.0, 1.0, _ZERO_END_SAMPLES + 2)
        tt = ts[ki, None] + frac[None] * (ts[ki + 1] - ts[ki])[:, None]
        gv = g(tt.ravel(), np.repeat(ai, len(frac))).reshape(tt.shape)
        gv[:, 0], gv[:, -1] = vals[ki, ai], vals[ki + 1, ai]
        live = np.abs(gv) > tol
        r, c = np.nonzero(live[:, :-1] & live[:, 1:] & (np.sign(gv[:, :-1]) != np.sign(gv[:, 1:])))
        if len(r):
            found_t.append(_illinois(g, ai[r], tt[r, c], tt[r, c + 1], gv[r, c], gv[r, c + 1]))
            found_i.append(ai[r])
    absv = np.abs(vals)
    if len(ts) > 2:
        mid_ok = (
            (absv[1:-1] <= absv[:-2])
            & (absv[1:-1] <= absv[2:])
            & (np.sign(vals[:-2]) == np.sign(vals[2:]))
            & (absv[1:-1] < 1e-2 * scale)
        )
        ki, ai = np.nonzero(mid_ok)
        ki = ki + 1
        if len(ki):
            lo, hi = ts[ki - 1].copy(), ts[ki + 1].copy()
            ratio = 0.6180339887498949
            for _ in range(40):
                x1 = hi - ratio * (hi - lo)
                x2 = lo + ratio * (hi - lo)
                keep_left = np.abs(g(x1, ai)) < np.abs(g(x2, ai))
                hi = np.where(keep_left, x2, hi)
                lo = np.where(keep_left, lo, x1)
            best = 0.5 * (lo + hi)
            near = np.abs(g(best, ai)) <= tol
            found_t.append(best[near])
            found_i.append(ai[near])
    t_all = np.concatenate(found_t)
    i_all = np.concatenate(found_i)
    if len(t_all) == 0:
        return out
    p_all = a.point(t_all)
    for t, i, p in zip(t_all, i_all, p_all):
        arc = arcs[int(i)]
        phi = math.atan2(p[1] - arc.center[1], p[0] - arc.center[0])
        # A curve often ends on an arc's end or passes through it (a T-junction):
        # accept angles a little past the ends, where rounding puts them.
        if not _on_arc(arc, phi, _JUNCTION_TOL):
            continue
        hits = out[int(i)]
        if any(abs(t - s0) < 1e-12 for s0, _ in hits):
            continue
        hits.append((float(t), _to_param(arc, phi)))
    return out


def intersection_params(a: Curve, b: Curve, scale: float) -> list[tuple[float, float]]:
    """Parameters ``(ta, tb)`` at which curves ``a`` and ``b`` meet.

    Arcs meet in closed form; a curve that is not a circle is intersected as a
    polyline and each crossing is refined by Newton's method on both
    parameters.
    """
    if isinstance(a, Arc) and isinstance(b, Arc):
        return [(_to_param(a, s), _to_param(b, t)) for s, t in _arc_arc_params(a, b, scale)]
    if isinstance(a, ParamCurve) and isinstance(b, Arc):
        return _param_arc_params(a, [b], scale)[0]
    if isinstance(a, Arc) and isinstance(b, ParamCurve):
        return [(t, s) for s, t in _param_arc_params(b, [a], scale)[0]]
    return _general_params(a, b, scale)


def split_into_pieces(curves: Sequence[Curve], scale: float) -> list[Piece]:
    """Split curves at all their mutual intersections: the paper's W-check step.

    Coincident arcs are split at each other's ends and their common pieces kept
    once.

    Parameters
    ----------
    curves : sequence of Arc or ParamCurve
    scale : float
        Length scale (the reach) for tolerances.

    Returns
    -------
    list of Piece
    """
    cuts: list[list[float]] = [[c.t0, c.t1] for c in curves]
    n = len(curves)
    arc_idx = [k for k, c in enumerate(curves) if isinstance(c, Arc)]
    arcs: list[Arc] = [curves[k] for k in arc_idx]  # type: ignore[misc]
    coincident = _arc_meetings(arcs, scale, arc_idx, cuts)
    for a in range(n):
        ca = curves[a]
        if not isinstance(ca, ParamCurve):
            continue
        cuts[a].extend(_self_params(ca, scale))
        for k, hits in zip(arc_idx, _param_arc_params(ca, arcs, scale)):
            for ta, tb in hits:
                cuts[a].append(ta)
                cuts[k].append(tb)
        for b in range(a + 1, n):
            cb = curves[b]
            if isinstance(cb, ParamCurve):
                for ta, tb in _general_params(ca, cb, scale):
                    cuts[a].append(ta)
                    cuts[b].append(tb)
    # Arcs on one circle must be cut at the same angles, or their shared pieces
    # would not line up (tangencies are ill-conditioned: each arc finds its own).
    members: dict[int, list[int]] = {}
    for k, g in coincident.items():
        members.setdefault(g, []).append(k)
    for group in members.values():
        angles = np.concatenate([np.array(cuts[k]) for k in group])
        for k in group:
            arc = curves[k]
            assert isinstance(arc, Arc)
            mapped = _arc_param(
                angles, np.full_like(angles, arc.phi0), np.full_like(angles, arc.span)
            )
            cuts[k].extend(float(v) for v in mapped[np.isfinite(mapped)])
    pieces: list[Piece] = []
    kept: dict[int, list[tuple[float, float, float, float, float]]] = {}
    tol = 1e-9 * scale
    for k, (curve, params) in enumerate(zip(curves, cuts)):
        ts = np.unique(np.clip(np.array(params), curve.t0, curve.t1))
        keep = np.concatenate([[True], np.diff(ts) > MERGE_TOL])
        ts = ts[keep]
        if len(ts) == 1:
            continue
        ts[-1] = curve.t1
        group = coincident.get(k)
        for ta, tb in zip(ts[:-1], ts[1:]):
            if group is not None and isinstance(curve, Arc):
                me = (curve.center[0], curve.center[1], curve.radius, 0.5 * (ta + tb), tb - ta)
                seen = kept.setdefault(group, [])
                if any(_same_arc_piece(me, other, tol) for other in seen):
                    continue  # the same piece of a coincident arc
                seen.append(me)
            pieces.append(Piece(curve, float(ta), float(tb)))
    return pieces


def _arc_meetings(
    arcs: Sequence[Arc], scale: float, index: Sequence[int], cuts: list[list[float]]
) -> dict[int, int]:
    """Add every arc-arc meeting parameter to ``cuts`` (vectorised closed form).

    Returns, for arcs lying on a common circle, a group label per curve index,
    so that their shared pieces can be kept once.
    """
    n = len(arcs)
    if n < 2:
        return {}
    cx = np.array([a.center[0] for a in arcs])
    cy = np.array([a.center[1] for a in arcs])
    r = np.array([a.radius for a in arcs])
    phi0 = np.array([a.phi0 for a in arcs])
    span = np.array([a.span for a in arcs])
    i, j = np.triu_indices(n, 1)
    dx, dy = cx[j] - cx[i], cy[j] - cy[i]
    d = np.hypot(dx, dy)
    tol = TANGENT_TOL * scale
    same = (d <= tol) & (np.abs(r[i] - r[j]) <= tol)
    meet = (~same) & (d > tol) & (d <= r[i] + r[j] + tol) & (d >= np.abs(r[i] - r[j]) - tol)
    parent = list(range(n))

    def root(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    for a, b in zip(i[same], j[same]):
        parent[root(int(a))] = root(int(b))
    groups = {index[k]: root(k) for k in set(i[same].tolist()) | set(j[same].tolist())}
    for a, b in zip(i[same], j[same]):
        for ta, tb in _arc_arc_params(arcs[a], arcs[b], scale):
            cuts[index[a]].append(_to_param(arcs[a], ta))
            cuts[index[b]].append(_to_param(arcs[b], tb))
    i, j, dx, dy, d = i[meet], j[meet], dx[meet], dy[meet], d[meet]
    if len(i) == 0:
        return groups
    along = (d * d + r[i] ** 2 - r[j] ** 2) / (2 * d)
    h = np.sqrt(np.maximum(r[i] ** 2 - along**2, 0.0))
    h = np.where(h <= tol, 0.0, h)
    ux, uy = dx / d, dy / d
    for sign in (1.0, -1.0):
        keep = np.ones(len(i), dtype=bool) if sign > 0 else h > 0
        px = cx[i] + along * ux - sign * h * uy
        py = cy[i] + along * uy + sign * h * ux
        ta = _arc_param(np.arctan2(py - cy[i], px - cx[i]), phi0[i], span[i])
        tb = _arc_param(np.arctan2(py - cy[j], px - cx[j]), phi0[j], span[j])
        keep &= np.isfinite(ta) & np.isfinite(tb)
        for a, b, sa, sb in zip(i[keep], j[keep], ta[keep], tb[keep]):
            cuts[index[a]].append(float(sa))
            cuts[index[b]].append(float(sb))
    return groups


def _arc_param(phi: Array, phi0: Array, span: Array) -> Array:
    """Arc parameters of angles ``phi`` (NaN where the angle is off the arc), vectorised."""
    u = np.mod(phi - phi0, TWO_PI)
    before = u >= TWO_PI - ANGLE_TOL  # just before the start: the start itself
    u = np.where(before, 0.0, u)
    on = u <= span + ANGLE_TOL
    return np.where(on, phi0 + np.minimum(u, span), np.nan)


def _same_arc_piece(
    a: tuple[float, float, float, float, float],
    b: tuple[float, float, float, float, float],
    tol: float,
) -> bool:
    """Whether two arc pieces (centre, radius, mid angle, span) are one piece of one circle."""
    if abs(a[0] - b[0]) > tol or abs(a[1] - b[1]) > tol or abs(a[2] - b[2]) > tol:
        return False
    dmid = abs((a[3] - b[3] + math.pi) % TWO_PI - math.pi)
    return dmid < 1e-7 and abs(a[4] - b[4]) < 1e-7
