"""The candidate families of W_i that are not circles, each evaluated as one vectorised family.

Two families of :mod:`ftws.boundaries` are not circles: the traces of the
corners where both elbow branches of the healthy 2R sit on limit faces at
one lock angle (:func:`corner_family`), and ``nJ_i = 0`` with joint 1 on a
physical limit (:func:`null_q1_curves`). Each gives several curves (one per
pair of faces and sign, or per branch) that differ only in a few numbers, so
all the curves of one call are *members* of one function ``family(t,
member)``: one numpy evaluation serves every member at once
(:class:`~ftws.curves.FamilyMember`), in the search for where each member is
defined (:func:`family_runs`) and later in every meeting search of the
arrangement.

Angles are in radians; lengths in the units of the links.

>>> from ftws.robot import Robot
>>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)], [(-170, 170)] * 3)
>>> b1 = robot.physical[0]
>>> pair = ((1, b1.lower), (1, b1.upper))  # joint 1 on either physical limit
>>> family, signs = corner_family(robot.links, 2, [pair], robot.ranges_locked(2))
>>> signs  # faces on one joint: two corners, one per side of the line of centres
[1.0, -1.0]
>>> runs = family_runs(family, ["W2:corner"] * 2, robot.links, -np.radians(11), np.radians(11))
>>> [len(member) for member in runs], type(runs[0][0].func).__name__
([1, 1], 'FamilyMember')
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from .angles import in_interval
from .curves import FamilyFunction, FamilyMember, KinematicFamily, ParamCurve
from .kinematics import forward_kinematics
from .robot import JointLimits
from .searches import section_search
from .tolerances import (
    MERGE_TOL,
    RUN_MAX_SPLIT,
    RUN_MAX_STEP,
    RUN_REFINE_ROUNDS,
    RUN_SAMPLES,
    TANGENT_TOL,
    TWO_PI,
    VALID_BISECT_STEPS,
)

__all__ = ["corner_family", "family_runs", "null_q1_curves"]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]
Face = tuple[int, float]

_PI = np.pi
#: From this many parameters on, a call of :class:`_CornerFamily` mixing both
#: kinds of member evaluates each kind apart (measured: 12-30 % faster from
#: 600 parameters on, slower below 300); a speed choice, the same floats.
MIXED_SPLIT_SIZE = 512


def corner_family(
    links: Sequence[float],
    locked: int,
    pairs: Sequence[tuple[Face, Face]],
    ranges: Sequence[JointLimits],
) -> tuple[FamilyFunction, list[float]]:
    """The corners where both elbow branches sit on a pair of limit faces, as one family.

    See :func:`_generic_corner_family`, which this is: with joint 2 or 3
    locked every pair has its first face on joint 1, and the family is a
    :class:`_CornerFamily` (one pass for every member, its points straight
    from the closed form), bit for bit the same; with joint 1 locked (one
    evaluation per region) it is the generic family.
    """
    if locked != 1 and all(ja == 1 for (ja, _), _ in pairs):
        return _CornerFamily.of(links, locked, pairs, ranges)
    args = (tuple(float(v) for v in links), locked, tuple(pairs), tuple(ranges))
    family, signs = _generic_corner_family(*args)
    return _Remade(family, _generic_corner_function, args), signs


def _generic_corner_function(*args: object) -> FamilyFunction:
    """:func:`_generic_corner_family`'s family function alone (what :class:`_Remade` makes)."""
    return _generic_corner_family(*args)[0]  # type: ignore[arg-type]


class _Remade:
    """A family function that pickles as the call that made it (a closure does not).

    A workspace crosses to and from processes pickled (the GUI's frame lane,
    the task check); a generic corner family is then made again from the same
    arguments on the other side: the same closure, the same floats.
    """

    __slots__ = ("_args", "_func", "_make")

    def __init__(
        self, func: FamilyFunction, make: Callable[..., FamilyFunction], args: tuple[object, ...]
    ) -> None:
        self._func = func
        self._make = make
        self._args = args

    def __call__(self, t: Array, member: IntArray) -> Array:
        return self._func(t, member)

    def __reduce__(self) -> tuple[object, ...]:
        return (_remake, (self._make, self._args))


def _remake(make: Callable[..., FamilyFunction], args: tuple[object, ...]) -> _Remade:
    """Unpickle a :class:`_Remade`: call ``make`` again."""
    return _Remade(make(*args), make, args)


def _generic_corner_family(
    links: Sequence[float],
    locked: int,
    pairs: Sequence[tuple[Face, Face]],
    ranges: Sequence[JointLimits],
) -> tuple[FamilyFunction, list[float]]:
    """The corners where both elbow branches sit on a pair of limit faces, as one family.

    For each pair of faces ``((j_a, v_a), (j_b, v_b))`` (``q_j = v`` with the
    locked joint at ``theta``) the free healthy joint of each face turns on a
    circle; the corner is where the two circles meet with both free joints in
    their ranges (NaN configurations elsewhere). Faces on one joint give two
    corners (the two meeting points, ``sign`` +1 and -1); faces on two joints
    always share the box corner (on both faces, already a candidate), so the
    trace is their other meeting point, its mirror image across the line of
    centres (``sign`` 0). Pairs whose two free joints are both joint 1
    (concentric circles) are not traces: the caller leaves them out.

    Returns ``family(theta, member)`` and the sign of each member: the members
    are the pairs in order, the two signs of a same-joint pair one after the
    other.
    """
    l1, l2, l3 = (float(v) for v in links)
    scale = l1 + l2 + l3
    rows: list[tuple[int, float, int, float, float]] = []
    for (ja, va), (jb, vb) in pairs:
        signs = (1.0, -1.0) if ja == jb else (0.0,)
        for sign in signs:
            rows.append((ja, va, jb, vb, sign))
    va_m = np.array([r[1] for r in rows])
    vb_m = np.array([r[3] for r in rows])
    sign_m = np.array([r[4] for r in rows])
    # The members of one kind (the joints of both faces) share one closed form.
    kinds = sorted({(r[0], r[2]) for r in rows})
    kind_m = np.array([kinds.index((r[0], r[2])) for r in rows], dtype=np.intp)

    # Per kind, the parts of each face's circle (and of the box corner) that do
    # not depend on the lock angle, computed once for every member: the same
    # floats as computing them at each call, without the numpy calls.
    tables = {kind: _kind_tables(links, locked, *kind, va_m, vb_m) for kind in kinds}

    def corners(t: Array, member: IntArray, ja: int, jb: int) -> Array:
        # The members on faces of joints ja and jb: the free joints ka, kb are fixed.
        circle_a, circle_b, corner = tables[(ja, jb)]
        ka, kb = 6 - locked - ja, 6 - locked - jb
        trig = _Trig(t)
        cax, cay, ra, oa = circle_a(trig, member)
        cbx, cby, rb, ob = circle_b(trig, member)
        dx, dy = cbx - cax, cby - cay
        dist = np.hypot(dx, dy)
        with np.errstate(divide="ignore", invalid="ignore"):
            ux, uy = dx / dist, dy / dist
            if ja == jb:
                ra2 = ra * ra
                along = (dist * dist + ra2 - rb * rb) / (2 * dist)
                h2 = ra2 - along * along
                ok = (dist > TANGENT_TOL * scale) & (h2 >= 0)
                sh = sign_m[member] * np.sqrt(np.where(ok, h2, 0.0))
                px = cax + along * ux - sh * uy
                py = cay + along * uy + sh * ux
            else:
                # The configuration on both faces (the box corner), mirrored.
                p0x, p0y = corner(trig, member)
                along = (p0x - cax) * ux + (p0y - cay) * uy
                px = 2 * (cax + along * ux) - p0x
                py = 2 * (cay + along * uy) - p0y
                ok = dist > TANGENT_TOL * scale
            qa = np.arctan2(py - cay, px - cax) - oa
            qb = np.arctan2(py - cby, px - cbx) - ob
            # in_interval of each, here where NaN and infinities stay quiet.
            for angle, lim in ((qa, ranges[ka - 1]), (qb, ranges[kb - 1])):
                if lim.span < TWO_PI:
                    ok &= np.mod(angle - lim.lower, TWO_PI) <= lim.span
        q = np.empty(t.shape + (3,))
        q[..., locked - 1] = t
        q[..., ja - 1] = va_m[member]
        q[..., ka - 1] = qa
        q[~ok] = np.nan
        return q

    def family(t: Array, member: IntArray) -> Array:
        if len(kinds) == 1:
            return corners(t, member, *kinds[0])
        kind = kind_m[member]
        first = kind[0] if len(kind) else 0
        if np.all(kind == first):
            return corners(t, member, *kinds[first])
        q = np.empty((len(t), 3))
        for k, (ja, jb) in enumerate(kinds):
            at = np.flatnonzero(kind == k)
            if len(at):
                q[at] = corners(t[at], member[at], ja, jb)
        return q

    return family, [float(v) for v in sign_m]


class _CornerFamily(KinematicFamily):
    """:func:`_generic_corner_family` with joint 2 or 3 locked: every member in one pass.

    Every pair has its first face on joint 1 (``q1 = va``, its free joint
    ``ka``); the second is on joint 1 too (a *same* member, two corners, sign
    +-1) or on the other healthy joint (a *cross* member: the box corner
    mirrored). The generic family evaluates each kind alone; here the terms
    both kinds share (the first face's circle, the trigonometry of
    ``vb + theta``) are computed once for all members, each kind's own terms
    for all members, and each member keeps its kind's: the same float
    operations on the same operands, so the same configurations.
    :meth:`points` also shares the forward map's first terms with the
    circles (``f(q) = c_a + l3 e(a2 + qa)`` with joint 2 locked).
    """

    def __init__(
        self,
        links: Sequence[float],
        locked: int,
        va_m: Array,
        vb_m: Array,
        sign_m: Array,
        same_m: npt.NDArray[np.bool_],
        ranges: Sequence[JointLimits],
    ) -> None:
        l1, l2, l3 = (float(v) for v in links)
        self.lengths = (l1, l2, l3)
        self.forward = functools.partial(forward_kinematics, self.lengths)
        self.locked = locked
        self.ka = 6 - locked - 1
        self.tol = TANGENT_TOL * (l1 + l2 + l3)
        self.va_m, self.vb_m, self.sign_m, self.same_m = va_m, vb_m, sign_m, same_m
        self.kinds = (bool(same_m.any()), bool((~same_m).any()))
        # The member constants of each face's circle and of the box corner.
        self.c1xa, self.c1ya = l1 * np.cos(va_m), l1 * np.sin(va_m)
        self.c1xb, self.c1yb = l1 * np.cos(vb_m), l1 * np.sin(vb_m)
        if locked == 3:
            self.cpx, self.cpy = l1 + l2 * np.cos(vb_m), l2 * np.sin(vb_m)
            self.a2_m = va_m + vb_m  # q1 + q2 of the box corner
            self.c12x = self.c1xa + l2 * np.cos(self.a2_m)
            self.c12y = self.c1ya + l2 * np.sin(self.a2_m)
        # The free joints' ranges as (lower, span), None where the joint turns
        # freely: the first face's (ka), the second's per kind.
        self.lim_a = _lower_span(ranges[self.ka - 1])
        self.lim_same, self.lim_cross = self.lim_a, _lower_span(ranges[0])

    @classmethod
    def of(
        cls,
        links: Sequence[float],
        locked: int,
        pairs: Sequence[tuple[Face, Face]],
        ranges: Sequence[JointLimits],
    ) -> tuple[_CornerFamily, list[float]]:
        """The family of ``pairs`` (first faces on joint 1) and the sign of each member."""
        rows: list[tuple[float, float, float, bool]] = []
        for (ja, va), (jb, vb) in pairs:
            for sign in (1.0, -1.0) if ja == jb else (0.0,):
                rows.append((va, vb, sign, ja == jb))
        va_m = np.array([r[0] for r in rows])
        vb_m = np.array([r[1] for r in rows])
        sign_m = np.array([r[2] for r in rows])
        same_m = np.array([r[3] for r in rows], dtype=bool)
        family = cls(links, locked, va_m, vb_m, sign_m, same_m, ranges)
        return family, [float(v) for v in sign_m]

    def _solve(self, t: Array, m: IntArray) -> tuple[Array, BoolArray, tuple[Array, ...]]:
        """``qa``, whether each member is defined, and the terms :meth:`points` reuses."""
        l1, l2, l3 = self.lengths
        has_same, has_cross = self.kinds
        same = self.same_m[m]
        if has_same and has_cross:
            n_same = int(np.count_nonzero(same))
            has_same, has_cross = n_same > 0, n_same < len(same)
            has_same |= not has_cross  # no members at all: either kind's empty arrays
        mixed = has_same and has_cross
        va, vb = self.va_m[m], self.vb_m[m]
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.locked == 2:
                # First face: joint 3 on the circle about joint 2 (q1 = va, q2 = t).
                a2 = va + t
                cax = self.c1xa[m] + l2 * np.cos(a2)
                cay = self.c1ya[m] + l2 * np.sin(a2)
                ra: Array | float = l3
                oa = a2
                b2 = vb + t
                cos_b2, sin_b2 = np.cos(b2), np.sin(b2)
                if has_same:  # second face q1 = vb: the same circle about another joint 2
                    sx = self.c1xb[m] + l2 * cos_b2
                    sy = self.c1yb[m] + l2 * sin_b2
                    s_r: Array | float = l3
                    s_o = b2
                if has_cross:  # second face q3 = vb: joint 1 turns, the tip about the base
                    px = l1 + l2 * np.cos(t) + l3 * cos_b2
                    py = l2 * np.sin(t) + l3 * sin_b2
                    x_r, x_o = np.hypot(px, py), np.arctan2(py, px)
            else:
                # First face: joint 2 on the circle about joint 1 (q1 = va, q3 = t).
                cos_t, sin_t = np.cos(t), np.sin(t)
                wx, wy = l2 + l3 * cos_t, l3 * sin_t
                w_r, w_o = np.hypot(wx, wy), np.arctan2(wy, wx)
                cax, cay = self.c1xa[m], self.c1ya[m]
                ra = w_r
                oa = va + w_o
                if has_same:  # second face q1 = vb: the same circle about another joint 1
                    sx, sy = self.c1xb[m], self.c1yb[m]
                    s_r, s_o = w_r, vb + w_o
                if has_cross:  # second face q2 = vb: joint 1 turns, the tip about the base
                    a3 = vb + t
                    px = self.cpx[m] + l3 * np.cos(a3)
                    py = self.cpy[m] + l3 * np.sin(a3)
                    x_r, x_o = np.hypot(px, py), np.arctan2(py, px)
            if mixed:
                cbx: Array | float = np.where(same, sx, 0.0)
                cby: Array | float = np.where(same, sy, 0.0)
                rb: Array | float = np.where(same, s_r, x_r)
                ob = np.where(same, s_o, x_o)
            elif has_same:
                cbx, cby, rb, ob = sx, sy, s_r, s_o
            else:
                cbx, cby, rb, ob = 0.0, 0.0, x_r, x_o
            dx, dy = cbx - cax, cby - cay
            dist = np.hypot(dx, dy)
            ux, uy = dx / dist, dy / dist
            if has_same:  # the two meeting points of the circles
                ra2 = ra * ra
                along = (dist * dist + ra2 - rb * rb) / (2 * dist)
                h2 = ra2 - along * along
                ok_s = (dist > self.tol) & (h2 >= 0)
                sh = self.sign_m[m] * np.sqrt(np.where(ok_s, h2, 0.0))
                qx = cax + along * ux - sh * uy
                qy = cay + along * uy + sh * ux
            if has_cross:  # the box corner on both faces, mirrored across the line of centres
                if self.locked == 2:
                    a3 = a2 + vb
                    p0x = cax + l3 * np.cos(a3)
                    p0y = cay + l3 * np.sin(a3)
                else:
                    a3 = self.a2_m[m] + t
                    p0x = self.c12x[m] + l3 * np.cos(a3)
                    p0y = self.c12y[m] + l3 * np.sin(a3)
                along = (p0x - cax) * ux + (p0y - cay) * uy
                rx = 2 * (cax + along * ux) - p0x
                ry = 2 * (cay + along * uy) - p0y
                ok_x = dist > self.tol
            if mixed:
                px, py = np.where(same, qx, rx), np.where(same, qy, ry)
                ok = np.where(same, ok_s, ok_x)
            elif has_same:
                px, py, ok = qx, qy, ok_s
            else:
                px, py, ok = rx, ry, ok_x
            qa = np.arctan2(py - cay, px - cax) - oa
            qb = np.arctan2(py - cby, px - cbx) - ob
            # in_interval of each, here where NaN and infinities stay quiet.
            lim_a, lim_s, lim_x = self.lim_a, self.lim_same, self.lim_cross
            if lim_a is not None:
                ok &= np.mod(qa - lim_a[0], TWO_PI) <= lim_a[1]
            if mixed:
                if lim_s is not None or lim_x is not None:
                    in_s = True if lim_s is None else np.mod(qb - lim_s[0], TWO_PI) <= lim_s[1]
                    in_x = True if lim_x is None else np.mod(qb - lim_x[0], TWO_PI) <= lim_x[1]
                    ok &= np.where(same, in_s, in_x)
            else:
                lim = lim_s if has_same else lim_x
                if lim is not None:
                    ok &= np.mod(qb - lim[0], TWO_PI) <= lim[1]
        return qa, ok, (va, oa, cax, cay)

    def _by_kind(
        self, t: Array, member: IntArray, each: Callable[[Array, IntArray], Array]
    ) -> Array | None:
        """``each`` of the same members and of the cross ones apart, for a large mixed call.

        A mixed call computes both kinds' own terms for every member: from
        MIXED_SPLIT_SIZE parameters on, gathering each kind's members costs
        less. Member by member the same floats either way. None for a small
        or unmixed call.
        """
        if len(t) < MIXED_SPLIT_SIZE or not all(self.kinds):
            return None
        same = self.same_m[member]
        at_s, at_x = np.flatnonzero(same), np.flatnonzero(~same)
        if len(at_s) == 0 or len(at_x) == 0:
            return None
        first = each(t[at_s], member[at_s])
        out = np.empty(t.shape + first.shape[1:])
        out[at_s] = first
        out[at_x] = each(t[at_x], member[at_x])
        return out

    def __call__(self, t: Array, member: IntArray) -> Array:
        """Configurations of members ``member[k]`` at lock angles ``t[k]`` (NaN where undefined)."""
        split = self._by_kind(t, member, self.__call__)
        if split is not None:
            return split
        qa, ok, (va, _, _, _) = self._solve(t, member)
        q = np.empty(t.shape + (3,))
        q[..., self.locked - 1] = t
        q[..., 0] = va
        q[..., self.ka - 1] = qa
        q[~ok] = np.nan
        return q

    def points(self, t: Array, member: IntArray) -> Array:
        """``forward(self(t, member))``: the tip, with the circles' terms the forward map shares."""
        split = self._by_kind(t, member, self.points)
        if split is not None:
            return split
        l1, l2, l3 = self.lengths
        qa, ok, (va, oa, cax, cay) = self._solve(t, member)
        out = np.empty(t.shape + (2,))
        if self.locked == 2:  # q = (va, t, qa): f = c1 + l2 e(va + t) + l3 e(va + t + qa)
            a3 = oa + qa
            out[..., 0] = cax + l3 * np.cos(a3)
            out[..., 1] = cay + l3 * np.sin(a3)
        else:  # q = (va, qa, t): f = c1 + l2 e(va + qa) + l3 e(va + qa + t)
            a2 = va + qa
            a3 = a2 + t
            out[..., 0] = cax + l2 * np.cos(a2) + l3 * np.cos(a3)
            out[..., 1] = cay + l2 * np.sin(a2) + l3 * np.sin(a3)
        out[~ok] = np.nan
        return out


def _lower_span(lim: JointLimits) -> tuple[float, float] | None:
    """A range's ``(lower, span)`` for the in-range tests, None for a joint that turns freely."""
    return (lim.lower, lim.span) if lim.span < TWO_PI else None


class _Trig:
    """``cos`` and ``sin`` of the lock angles of one call, each computed once when first asked."""

    def __init__(self, t: Array) -> None:
        self.t = t
        self._cos: Array | None = None
        self._sin: Array | None = None

    def cos(self) -> Array:
        if self._cos is None:
            self._cos = np.cos(self.t)
        return self._cos

    def sin(self) -> Array:
        if self._sin is None:
            self._sin = np.sin(self.t)
        return self._sin


_Circle = Callable[[_Trig, IntArray], tuple[Array | float, Array | float, Array | float, Array]]
_Corner = Callable[[_Trig, IntArray], tuple[Array, Array]]


def _kind_tables(
    links: Sequence[float], locked: int, ja: int, jb: int, va_m: Array, vb_m: Array
) -> tuple[_Circle, _Circle, _Corner]:
    """The two face circles and the box corner of the members of one kind, as functions.

    Each takes the lock angles (as :class:`_Trig`) and the members, and
    returns each face's circle (:func:`_face_circle_of`), the corner the point
    of the configuration on both faces; the member constants are computed
    once here.
    """
    l1, l2, l3 = (float(x) for x in links)
    circle_a = _face_circle_of(links, locked, ja, va_m)
    circle_b = _face_circle_of(links, locked, jb, vb_m)
    # q1 and q2 of the corner: the lock angle, or the value of one face.
    v_of = {ja: va_m, jb: vb_m}

    def corner(trig: _Trig, m: IntArray) -> tuple[Array, Array]:
        t = trig.t
        if locked == 1:
            a2 = t + v_of[2][m]
            a3 = a2 + v_of[3][m]
            p0x = l1 * trig.cos() + l2 * np.cos(a2) + l3 * np.cos(a3)
            p0y = l1 * trig.sin() + l2 * np.sin(a2) + l3 * np.sin(a3)
        elif locked == 2:
            a2 = v_of[1][m] + t
            a3 = a2 + v_of[3][m]
            p0x = c1x[m] + l2 * np.cos(a2) + l3 * np.cos(a3)
            p0y = c1y[m] + l2 * np.sin(a2) + l3 * np.sin(a3)
        else:
            a3 = a2_m[m] + t
            p0x = c12x[m] + l3 * np.cos(a3)
            p0y = c12y[m] + l3 * np.sin(a3)
        return p0x, p0y

    if ja != jb and locked != 1:
        q1 = v_of[1]
        c1x, c1y = l1 * np.cos(q1), l1 * np.sin(q1)
        if locked == 3:
            a2_m = q1 + v_of[2]
            c12x = c1x + l2 * np.cos(a2_m)
            c12y = c1y + l2 * np.sin(a2_m)
    return circle_a, circle_b, corner


def _face_circle_of(links: Sequence[float], locked: int, j: int, v_m: Array) -> _Circle:
    """Circle traced by the free healthy joint with ``q_locked = theta``, ``q_j = v_m[member]``.

    Returns a function of the lock angles (:class:`_Trig`) and the members
    giving the centre's coordinates ``cx``, ``cy``, the radius and the angle
    offset such that the free joint is ``phi - offset``; each an array shaped
    like ``theta``, or a float where it depends on neither. The terms without
    the lock angle are computed here once for all members (the same floats as
    computing them per point; this runs thousands of times per region on
    small arrays).
    """
    l1, l2, l3 = (float(x) for x in links)
    k = 6 - locked - j
    if k == 1:  # the arm from joint 1 outward turns about the base
        if locked == 2:  # q2 the lock angle, q3 = v

            def circle(trig: _Trig, m: IntArray) -> tuple[float, float, Array, Array]:
                a3 = trig.t + v_m[m]
                px = l1 + l2 * trig.cos() + l3 * np.cos(a3)
                py = l2 * trig.sin() + l3 * np.sin(a3)
                return 0.0, 0.0, np.hypot(px, py), np.arctan2(py, px)

            return circle
        cpx, cpy = l1 + l2 * np.cos(v_m), l2 * np.sin(v_m)  # q2 = v, q3 the lock angle

        def circle1(trig: _Trig, m: IntArray) -> tuple[float, float, Array, Array]:
            a3 = v_m[m] + trig.t
            px = cpx[m] + l3 * np.cos(a3)
            py = cpy[m] + l3 * np.sin(a3)
            return 0.0, 0.0, np.hypot(px, py), np.arctan2(py, px)

        return circle1
    if k == 2:
        if locked == 1:  # q1 the lock angle, q3 = v
            vx, vy = l2 + l3 * np.cos(v_m), l3 * np.sin(v_m)
            r_m, off_m = np.hypot(vx, vy), np.arctan2(vy, vx)

            def circle2(trig: _Trig, m: IntArray) -> tuple[Array, Array, Array, Array]:
                return l1 * trig.cos(), l1 * trig.sin(), r_m[m], trig.t + off_m[m]

            return circle2
        cx_m, cy_m = l1 * np.cos(v_m), l1 * np.sin(v_m)  # q1 = v, q3 the lock angle

        def circle3(trig: _Trig, m: IntArray) -> tuple[Array, Array, Array, Array]:
            wx, wy = l2 + l3 * trig.cos(), l3 * trig.sin()
            return cx_m[m], cy_m[m], np.hypot(wx, wy), v_m[m] + np.arctan2(wy, wx)

        return circle3
    if locked == 1:  # q1 the lock angle, q2 = v

        def circle4(trig: _Trig, m: IntArray) -> tuple[Array, Array, float, Array]:
            a2 = trig.t + v_m[m]
            cx = l1 * trig.cos() + l2 * np.cos(a2)
            cy = l1 * trig.sin() + l2 * np.sin(a2)
            return cx, cy, l3, a2

        return circle4
    c1x, c1y = l1 * np.cos(v_m), l1 * np.sin(v_m)  # q1 = v, q2 the lock angle

    def circle5(trig: _Trig, m: IntArray) -> tuple[Array, Array, float, Array]:
        a2 = v_m[m] + trig.t
        return c1x[m] + l2 * np.cos(a2), c1y[m] + l2 * np.sin(a2), l3, a2

    return circle5


def null_q1_curves(
    links: Sequence[float],
    i: int,
    ends: Sequence[float],
    ranges: Sequence[JointLimits],
    fam: str,
) -> list[list[ParamCurve]]:
    """``q1 = b1`` with ``nJ_i = 0`` (i = 2 or 3) for each ``b1`` in ``ends``: curves in ``q_i``.

    ``nJ_i = 0`` pins the other of (q2, q3) to one of two branches (``+ 0`` and
    ``+ pi``); each (end, branch) is a member of one family, kept where the
    pinned joint lies in its range. Returns, per end, its curves (the branches
    in order).
    """
    family = _NullQ1Family(links, i, ends, ranges[4 - i])
    lim = ranges[i - 1]
    runs = family_runs(family, [fam] * (2 * len(ends)), links, lim.lower, lim.lower + lim.span)
    return [runs[2 * k] + runs[2 * k + 1] for k in range(len(ends))]


class _NullQ1Family(KinematicFamily):
    """``q1 = b1`` with ``nJ_i = 0`` in ``q_i``: member ``2 e + k`` is end ``e``, branch ``k``.

    ``nJ_i = 0`` pins the other of (q2, q3) to ``atan2(...) + k pi``; a member
    is defined where the pinned joint lies in its range ``olim``.
    :meth:`points` is the forward map with ``l1 e(b1)`` of each member
    computed once (the same floats as ``forward(family(t, member))``).
    """

    def __init__(self, links: Sequence[float], i: int, ends: Sequence[float], olim: JointLimits):
        l1, l2, l3 = (float(v) for v in links)
        self.lengths = (l1, l2, l3)
        self.forward = functools.partial(forward_kinematics, self.lengths)
        self.i, self.o_lower, self.o_span = i, olim.lower, olim.span
        self.b1_m = np.repeat(np.array(ends, dtype=float), 2)
        self.branch_m = np.tile(np.array([0.0, _PI]), len(ends))
        self.c1x, self.c1y = l1 * np.cos(self.b1_m), l1 * np.sin(self.b1_m)

    def _pinned(self, t: Array, member: IntArray) -> Array:
        """The pinned joint of each member at ``t`` (NaN where it leaves its range)."""
        l1, l2, l3 = self.lengths
        branch = self.branch_m[member]
        if self.i == 2:  # (l2 + l1 cos q2) sin q3 + l1 sin q2 cos q3 = 0
            pinned = np.arctan2(-l1 * np.sin(t), l2 + l1 * np.cos(t)) + branch
        else:  # (l2 + l3 cos q3) sin q2 + l3 sin q3 cos q2 = 0
            pinned = np.arctan2(-l3 * np.sin(t), l2 + l3 * np.cos(t)) + branch
        ok = in_interval(pinned, self.o_lower, self.o_span)
        out: Array = np.where(ok, pinned, np.nan)
        return out

    def __call__(self, t: Array, member: IntArray) -> Array:
        """Configurations of members ``member[k]`` at ``q_i = t[k]``."""
        q = np.empty(np.shape(t) + (3,))
        q[..., 0] = self.b1_m[member]
        q[..., self.i - 1] = t
        q[..., 4 - self.i] = self._pinned(t, member)
        return q

    def points(self, t: Array, member: IntArray) -> Array:
        """``forward(self(t, member))``, with ``l1 e(b1)`` from the members' table."""
        l1, l2, l3 = self.lengths
        pinned = self._pinned(t, member)
        b1 = self.b1_m[member]
        if self.i == 2:  # q = (b1, t, pinned)
            a2 = b1 + t
            a3 = a2 + pinned
        else:  # q = (b1, pinned, t)
            a2 = b1 + pinned
            a3 = a2 + t
        out = np.empty(np.shape(t) + (2,))
        out[..., 0] = self.c1x[member] + l2 * np.cos(a2) + l3 * np.cos(a3)
        out[..., 1] = self.c1y[member] + l2 * np.sin(a2) + l3 * np.sin(a3)
        return out


def _run_samples(family: FamilyFunction, n: int, ts: Array) -> tuple[Array, npt.NDArray[np.bool_]]:
    """Where each of the ``n`` members of ``family`` is defined, sampled at ``ts`` and finer.

    Between two samples where a member turns a joint by more than
    :data:`RUN_MAX_STEP` (near a singular configuration a pinned joint can
    sweep a radian within a hundredth of one of the lock angle), samples are
    added so that no joint's gap is stepped over unseen (up to
    :data:`RUN_MAX_SPLIT` per gap and round, :data:`RUN_REFINE_ROUNDS`
    rounds). Returns the samples (sorted; ``ts`` itself where nothing turns
    that fast) and, per member and sample, whether it is defined.
    """
    for round_ in range(RUN_REFINE_ROUNDS + 1):
        samples = len(ts)
        q = family(np.tile(ts, n), np.repeat(np.arange(n), samples)).reshape(n, samples, -1)
        valid = np.all(np.isfinite(q), axis=-1)
        if round_ == RUN_REFINE_ROUNDS or samples < 2:
            break
        step = np.diff(q, axis=1)
        step = np.abs((step + _PI) % TWO_PI - _PI)  # the shorter way round
        # Largest step of any member and joint in each gap (a NaN end: nothing to compare).
        jump = np.max(np.where(np.isnan(step), 0.0, step), axis=(0, 2))
        fast = np.flatnonzero(jump > RUN_MAX_STEP)
        if not len(fast):
            break
        pieces = np.minimum(np.ceil(jump[fast] / RUN_MAX_STEP), RUN_MAX_SPLIT).astype(np.intp)
        added = [np.linspace(ts[g], ts[g + 1], k + 1)[1:-1] for g, k in zip(fast.tolist(), pieces)]
        ts = np.sort(np.concatenate([ts, *added]))
    return ts, valid


def family_runs(
    family: FamilyFunction,
    fams: Sequence[str],
    links: Sequence[float],
    t0: float,
    t1: float,
    samples: int = RUN_SAMPLES,
) -> list[list[ParamCurve]]:
    """Split ``[t0, t1]`` into the runs where each member of ``family`` is finite.

    The members are sampled together (one call), and every run end inside the
    range is refined by one multi-section search for all of them
    (:func:`~ftws.searches.section_search`, ``2**-VALID_BISECT_STEPS`` of the
    sample gap, keeping the last valid parameter). ``fams`` names each
    member's candidate case. Returns, per member, its curves (runs longer than
    MERGE_TOL), each with a :class:`~ftws.curves.FamilyMember` of the family.
    """
    lengths = (float(links[0]), float(links[1]), float(links[2]))
    # A family that maps to points itself is evaluated through them (the same floats).
    forward = (
        family.forward
        if isinstance(family, KinematicFamily)
        else functools.partial(forward_kinematics, lengths)
    )
    scale = float(sum(lengths))
    n = len(fams)
    ts, valid = _run_samples(family, n, np.linspace(t0, t1, samples))
    samples = len(ts)
    # Runs of valid samples, per member: starts where valid begins, stops where it ends.
    padded = np.zeros((n, samples + 2), dtype=np.int8)
    padded[:, 1:-1] = valid
    edge = np.diff(padded, axis=1)
    start_m, starts = np.nonzero(edge == 1)
    stop_m, stops = np.nonzero(edge == -1)
    stops = stops - 1
    # Ends inside the range are refined: from the valid sample toward its invalid neighbour.
    inner_lo = starts > 0
    inner_hi = stops < samples - 1
    good = np.concatenate([ts[starts[inner_lo]], ts[stops[inner_hi]]])
    bad = np.concatenate([ts[starts[inner_lo] - 1], ts[stops[inner_hi] + 1]])
    who = np.concatenate([start_m[inner_lo], stop_m[inner_hi]])

    def still_valid(t: Array, bracket: IntArray) -> BoolArray:
        return np.all(np.isfinite(family(t, who[bracket])), axis=-1)

    refined = section_search(still_valid, good, bad, VALID_BISECT_STEPS)[0]
    lo_all = ts[starts].copy()
    hi_all = ts[stops].copy()
    n_lo = int(inner_lo.sum())
    lo_all[inner_lo] = refined[:n_lo]
    hi_all[inner_hi] = refined[n_lo:]
    funcs = [FamilyMember(family, m) for m in range(n)]
    out: list[list[ParamCurve]] = [[] for _ in range(n)]
    for m, lo, hi in zip(start_m.tolist(), lo_all.tolist(), hi_all.tolist()):
        if hi - lo > MERGE_TOL:
            out[m].append(
                ParamCurve(
                    func=funcs[m], forward=forward, scale=scale, t0=lo, t1=hi, family=fams[m]
                )
            )
    return out
