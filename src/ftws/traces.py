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
from .curves import FamilyFunction, FamilyMember, ParamCurve
from .kinematics import forward_kinematics
from .robot import JointLimits
from .searches import section_search
from .tolerances import MERGE_TOL, RUN_SAMPLES, TANGENT_TOL, TWO_PI, VALID_BISECT_STEPS

__all__ = ["corner_family", "family_runs", "null_q1_curves"]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]
Face = tuple[int, float]

_PI = np.pi


class _Remade:
    """A family function that pickles as the call that made it (the closure itself does not).

    A workspace crosses to and from processes pickled (the GUI's frame lane,
    the task check); its corner traces then evaluate the same closure, made
    again from the same arguments on the other side.
    """

    __slots__ = ("_args", "_func", "_make")

    def __init__(self, make: Callable[..., FamilyFunction], args: tuple[object, ...]) -> None:
        self._make = make
        self._args = args
        self._func = make(*args)

    def __call__(self, t: Array, member: IntArray) -> Array:
        return self._func(t, member)

    def __reduce__(self) -> tuple[object, ...]:
        return (_Remade, (self._make, self._args))


def corner_family(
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
    other. The family pickles (it is made again from these arguments).
    """
    args = (tuple(float(v) for v in links), locked, tuple(pairs), tuple(ranges))
    family = _Remade(_corner_function, args)
    return family, _corner_signs(pairs)


def _corner_signs(pairs: Sequence[tuple[Face, Face]]) -> list[float]:
    """The sign of each member of :func:`corner_family`: +1 and -1 per same-joint pair, else 0."""
    return [sign for (ja, _), (jb, _) in pairs for sign in ((1.0, -1.0) if ja == jb else (0.0,))]


def _corner_function(
    links: Sequence[float],
    locked: int,
    pairs: Sequence[tuple[Face, Face]],
    ranges: Sequence[JointLimits],
) -> FamilyFunction:
    """:func:`corner_family`'s family function (a closure over its member tables)."""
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

    return family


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
    args = (tuple(float(v) for v in links), i, tuple(float(b) for b in ends), tuple(ranges))
    family = _Remade(_null_q1_function, args)
    lim = ranges[i - 1]
    n_members = 2 * len(ends)
    runs = family_runs(family, [fam] * n_members, links, lim.lower, lim.lower + lim.span)
    return [runs[2 * k] + runs[2 * k + 1] for k in range(len(ends))]


def _null_q1_function(
    links: Sequence[float], i: int, ends: Sequence[float], ranges: Sequence[JointLimits]
) -> FamilyFunction:
    """:func:`null_q1_curves`'s family function (a closure over its members' ends and branches)."""
    l1, l2, l3 = (float(v) for v in links)
    other = 5 - i  # the joint pinned by nJ_i = 0: q3 for i = 2, q2 for i = 3
    b1_m = np.repeat(np.array(ends, dtype=float), 2)
    branch_m = np.tile(np.array([0.0, _PI]), len(ends))
    olim = ranges[other - 1]

    def family(t: Array, member: IntArray) -> Array:
        branch = branch_m[member]
        if i == 2:  # (l2 + l1 cos q2) sin q3 + l1 sin q2 cos q3 = 0
            pinned = np.arctan2(-l1 * np.sin(t), l2 + l1 * np.cos(t)) + branch
        else:  # (l2 + l3 cos q3) sin q2 + l3 sin q3 cos q2 = 0
            pinned = np.arctan2(-l3 * np.sin(t), l2 + l3 * np.cos(t)) + branch
        ok = in_interval(pinned, olim.lower, olim.span)
        q = np.empty(np.shape(t) + (3,))
        q[..., 0] = b1_m[member]
        q[..., i - 1] = t
        q[..., other - 1] = np.where(ok, pinned, np.nan)
        return q

    return family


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
    forward = functools.partial(forward_kinematics, lengths)
    scale = float(sum(lengths))
    n = len(fams)
    ts = np.linspace(t0, t1, samples)
    tt = np.tile(ts, n)
    owner = np.repeat(np.arange(n), samples)
    valid = np.all(np.isfinite(family(tt, owner)), axis=-1).reshape(n, samples)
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
