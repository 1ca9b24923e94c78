"""Many curves evaluated together: one numpy call per family of curves, whatever the entries.

The searches of the arrangement step many curves at once (every corner trace
of a region, every stretch of a boundary). :class:`CurveBatch` groups curves
by :func:`batch_key` (one ``func``, or members of one family, and one
``forward``) once, so that each step evaluates each group in one call;
:func:`sample_many` refines many stretches side by side into the samples
each would get alone (:meth:`~ftws.curves.ParamCurve.sampled_points`), and
:func:`prefetch_coarse`, :func:`pieces_green` and
:func:`param_points_and_tangents` build on them. Every value is the one a
curve computes alone: the batching changes how many calls, never the floats.

>>> line = ParamCurve(lambda t: np.stack([t, 2 * t], -1), lambda q: q, 1.0, 0.0, 1.0, "")
>>> (ts, pts), = sample_many([line], [0.0], [1.0], 1e-3)[0]
>>> len(ts), pts[-1].tolist()  # a straight line keeps its first samples
(33, [1.0, 2.0])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

import numpy as np
import numpy.typing as npt

from .curves import (
    Arc,
    Curve,
    FamilyFunction,
    FamilyMember,
    ForwardMap,
    KinematicFamily,
    ParamCurve,
    Piece,
    chord_deviation,
    chord_green,
    coarse_key,
)
from .tolerances import (
    CURVE_MAX_SAMPLES,
    CURVE_REFINE_ROUNDS,
    CURVE_START_SAMPLES,
    GREEN_CHORD_ERROR,
    MIN_PARAM_GAP,
    TANGENT_STEP,
)

__all__ = [
    "CurveBatch",
    "arc_polylines",
    "batch_key",
    "batch_points",
    "linspaces",
    "param_points_and_tangents",
    "pieces_green",
    "prefetch_coarse",
    "prefetch_coarser",
    "sample_many",
]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
T = TypeVar("T", bound=np.generic)


def batch_key(curve: ParamCurve) -> tuple[int, int]:
    """Curves with one key are evaluated in one call: one ``func`` (or family) and ``forward``."""
    func = curve.func
    base = func.family if isinstance(func, FamilyMember) else func
    return (id(base), id(curve.forward))


def batch_points(curves: Sequence[ParamCurve], t: Array, which: IntArray) -> Array:
    """Points of ``curves[which[k]]`` at ``t[k]``, shape (M, 2), in one call.

    The curves share one :func:`batch_key` (one ``func``, or members of one
    family, and one ``forward``).
    """
    first = curves[0]
    func = first.func
    if isinstance(func, FamilyMember):
        members = np.array([_member(c) for c in curves], dtype=np.intp)
        return _family_points(func.family, first.forward, t, members[which])
    return first.forward(func(t))


def _family_points(
    family: FamilyFunction, forward: ForwardMap, t: Array, member: IntArray
) -> Array:
    """``forward(family(t, member))``, straight from the family where it maps to points itself."""
    if isinstance(family, KinematicFamily) and forward is family.forward:
        return family.points(t, member)
    return forward(family(t, member))


def _member(curve: ParamCurve) -> int:
    func = curve.func
    return func.member if isinstance(func, FamilyMember) else 0


def linspaces(starts: Sequence[float], stops: Sequence[float], num: int) -> Array:
    """``np.linspace(starts[k], stops[k], num)`` for every ``k``, concatenated, in one go.

    The same floats as each call alone (``k * step + start``, the last one
    ``stop``); where a step is zero numpy scales another way, and each is
    then made alone.

    >>> linspaces([0.0, 1.0], [1.0, 3.0], 3).tolist()
    [0.0, 0.5, 1.0, 1.0, 2.0, 3.0]
    """
    a = np.asarray(starts, dtype=float)
    b = np.asarray(stops, dtype=float)
    if len(a) == 0:
        return np.zeros(0)
    step = (b - a) / max(num - 1, 1)
    if num < 2 or not np.all(step != 0):
        return np.concatenate([np.linspace(x, y, num) for x, y in zip(a.tolist(), b.tolist())])
    y = np.arange(num, dtype=float)[None, :] * step[:, None]
    y += a[:, None]
    y[:, -1] = b
    return y.ravel()


def arc_polylines(pieces: Sequence[Piece], max_error: float) -> list[Array]:
    """:meth:`Piece.polyline` of many pieces of arcs, in a few numpy calls for all.

    Each piece's parameters are its arc's :meth:`~ftws.curves.Arc.samples`
    (``np.linspace``'s ``k * step + start``, the end set) and its points the
    arc's :meth:`~ftws.curves.Arc.point` there: the same floats as each alone.

    >>> from ftws.curves import Arc
    >>> arc = Arc.from_circle((1.0, 0.0), 2.0, 0.0, np.pi)
    >>> one = Piece(arc, 0.0, 1.0)
    >>> bool(np.array_equal(arc_polylines([one], 1e-3)[0], one.polyline(1e-3)))
    True
    """
    if not pieces:
        return []
    arcs = [p.curve for p in pieces]
    assert all(isinstance(a, Arc) for a in arcs)
    ta = np.array([p.ta for p in pieces])
    tb = np.array([p.tb for p in pieces])
    nums = np.array(
        [a.sample_count(p.ta, p.tb, max_error) for a, p in zip(arcs, pieces) if isinstance(a, Arc)]
    )
    step = (tb - ta) / (nums - 1)
    if not np.all(step != 0):  # np.linspace scales a zero step another way
        return [p.polyline(max_error) for p in pieces]
    ends = np.cumsum(nums)
    first = ends - nums
    owner = np.repeat(np.arange(len(pieces)), nums)
    k = np.arange(ends[-1]) - first[owner]
    t = k.astype(float) * step[owner]
    t += ta[owner]
    t[ends - 1] = tb
    cx = np.array([a.center[0] for a in arcs if isinstance(a, Arc)])
    cy = np.array([a.center[1] for a in arcs if isinstance(a, Arc)])
    r = np.array([a.radius for a in arcs if isinstance(a, Arc)])
    pts = np.empty((len(t), 2))
    pts[:, 0] = cx[owner] + r[owner] * np.cos(t)
    pts[:, 1] = cy[owner] + r[owner] * np.sin(t)
    return np.split(pts, ends[:-1])


def sample_many(
    curves: Sequence[ParamCurve],
    ta: Sequence[float],
    tb: Sequence[float],
    max_error: float,
    points: Callable[[Array, IntArray], Array] | None = None,
) -> tuple[list[tuple[Array, Array]], tuple[Array, Array, IntArray]]:
    """:meth:`ParamCurve.sampled_points` of many stretches ``[ta[k], tb[k]]`` of ``curves[k]``.

    The same samples as each stretch's own sampling (the refinement is per
    chord, so the stretches refine side by side in one array), with one
    evaluation per family and round. Returns the ``(ts, pts)`` of each
    stretch and every point evaluated, ``(t, points, stretch)``. ``points(t,
    stretch)``, where given, replaces the evaluation (points known already).
    """
    n = len(curves)
    if points is None:
        points = CurveBatch(curves).points
    ts = linspaces(ta, tb, CURVE_START_SAMPLES)
    owner = np.repeat(np.arange(n, dtype=np.intp), CURVE_START_SAMPLES)
    pts = points(ts, owner)
    seen_t, seen_p, seen_o = [ts], [pts], [owner]
    count = np.full(n, CURVE_START_SAMPLES)
    # Chords still to test: their start indices into ts (never across two stretches).
    todo = np.flatnonzero(owner[:-1] == owner[1:])
    for _ in range(CURVE_REFINE_ROUNDS):
        if len(todo) == 0:
            break
        mid = 0.5 * (ts[todo] + ts[todo + 1])
        own = owner[todo]
        pm = points(mid, own)
        seen_t.append(mid)
        seen_p.append(pm)
        seen_o.append(own)
        dev = chord_deviation(pts[todo], pts[todo + 1], pm)
        bad = (dev > max_error) & ((ts[todo + 1] - ts[todo]) > MIN_PARAM_GAP)
        bad &= count[own] <= CURVE_MAX_SAMPLES  # a stretch past the most samples stops
        # Insert the bad chords' mid-points after their starts; the two halves
        # of each are the chords to test next.
        at = todo[bad] + 1
        new = at + np.arange(len(at))  # positions of the inserted points
        # np.insert of each array at ``at`` (increasing), with one mask for the three.
        old = np.ones(len(ts) + len(at), dtype=bool)
        old[new] = False
        ts = _inserted(ts, old, new, mid[bad])
        pts = _inserted(pts, old, new, pm[bad])
        owner = _inserted(owner, old, new, own[bad])
        count += np.bincount(own[bad], minlength=n)
        todo = np.concatenate([new - 1, new])
        todo.sort()
    cuts = np.searchsorted(owner, np.arange(n + 1))
    out = [(ts[cuts[k] : cuts[k + 1]], pts[cuts[k] : cuts[k + 1]]) for k in range(n)]
    seen = (np.concatenate(seen_t), np.concatenate(seen_p), np.concatenate(seen_o))
    return out, seen


def _inserted(
    a: npt.NDArray[T], old: npt.NDArray[np.bool_], new: IntArray, values: npt.NDArray[T]
) -> npt.NDArray[T]:
    """``a`` with ``values`` at positions ``new`` of the result and ``a`` where ``old`` (rows)."""
    out = np.empty((len(old),) + a.shape[1:], dtype=a.dtype)
    out[old] = a
    out[new] = values
    return out


def prefetch_coarse(curves: Sequence[ParamCurve], max_error: float) -> None:
    """Compute :meth:`ParamCurve.coarse` of many curves at once (one call per family and round).

    The same samples as each curve's own :meth:`~ParamCurve.sampled_points`
    (:func:`sample_many`), kept in each curve's cache with every point
    evaluated, so that a later coarser sampling of the curve evaluates
    nothing. Curves whose sampling is cached already are skipped.
    """
    todo_curves = [c for c in curves if coarse_key(c, max_error) not in c._cache]
    if not todo_curves:
        return
    n = len(todo_curves)
    ta = [c.t0 for c in todo_curves]
    tb = [c.t1 for c in todo_curves]
    samples, (all_t, all_p, all_o) = sample_many(todo_curves, ta, tb, max_error)
    order = np.lexsort((all_t, all_o))
    all_t, all_p, all_o = all_t[order], all_p[order], all_o[order]
    bounds = np.searchsorted(all_o, np.arange(n + 1))
    for k, (c, (ts, pts)) in enumerate(zip(todo_curves, samples)):
        c._cache[coarse_key(c, max_error)] = np.concatenate([ts[:, None], pts], axis=1)
        a, b = bounds[k], bounds[k + 1]
        memo = np.concatenate([all_t[a:b, None], all_p[a:b]], axis=1)
        old = c._cache.get("points")
        if old is not None:
            memo = np.concatenate([old, memo])
            memo = memo[np.argsort(memo[:, 0], kind="stable")]
        c._cache["points"] = memo


def prefetch_coarser(curves: Sequence[ParamCurve], max_error: float) -> None:
    """:func:`prefetch_coarse` at a coarser ``max_error``, from the points each curve remembers.

    A coarser sampling of a curve tests a subtree of the chords of a finer one
    (:meth:`~ParamCurve.sampled_points`), so after :func:`prefetch_coarse` at a
    finer error every point it needs is in the curve's memory: the curves are
    sampled side by side (:func:`sample_many`) with their points looked up in
    one sorted array, and only a point not found is evaluated (and
    remembered). The same samples and points as each curve's own
    :meth:`~ParamCurve.coarse`.
    """
    todo = [c for c in curves if coarse_key(c, max_error) not in c._cache]
    memos = [m for c in todo if (m := c._cache.get("points")) is not None]
    if not todo or len(memos) < len(todo):
        for c in todo:
            c.coarse(max_error)
        return
    # Keys (curve, t) as complex numbers, which numpy orders by real part, then imaginary.
    known = np.concatenate(memos)
    keys = np.empty(len(known), dtype=complex)
    keys.real = np.repeat(np.arange(len(todo)), [len(m) for m in memos])
    keys.imag = known[:, 0]
    order = np.argsort(keys, kind="stable")
    keys, known_p = keys[order], known[order, 1:]
    misses: list[tuple[Array, IntArray, Array]] = []

    def remembered(t: Array, owner: IntArray) -> Array:
        q = np.empty(len(t), dtype=complex)
        q.real = owner
        q.imag = t
        at = np.minimum(np.searchsorted(keys, q), len(keys) - 1)
        hit = keys[at] == q
        if hit.all():
            return known_p[at]
        out = np.empty((len(t), 2))
        out[hit] = known_p[at[hit]]
        miss = ~hit
        out[miss] = CurveBatch(todo).points(t[miss], owner[miss])
        misses.append((t[miss], owner[miss], out[miss]))
        return out

    ta = [c.t0 for c in todo]
    tb = [c.t1 for c in todo]
    samples, _ = sample_many(todo, ta, tb, max_error, points=remembered)
    for k, (c, (ts, pts)) in enumerate(zip(todo, samples)):
        c._cache[coarse_key(c, max_error)] = np.concatenate([ts[:, None], pts], axis=1)
        new = [np.concatenate([t[o == k, None], p[o == k]], axis=1) for t, o, p in misses]
        if any(len(m) for m in new):
            memo = np.concatenate([c._cache["points"], *new])
            c._cache["points"] = memo[np.argsort(memo[:, 0], kind="stable")]


def pieces_green(pieces: Sequence[Piece]) -> list[float]:
    """:meth:`Piece.green` of many pieces, the pieces that are not arcs sampled together.

    Examples
    --------
    >>> from ftws.curves import Arc
    >>> disc = Arc.from_circle((0.0, 0.0), 1.0, 0.0, 2 * np.pi)
    >>> [round(g / np.pi, 12) for g in pieces_green([Piece(disc, 0.0, np.pi)] * 2)]
    [0.5, 0.5]
    """
    out = [0.0] * len(pieces)
    params = [k for k, p in enumerate(pieces) if isinstance(p.curve, ParamCurve)]
    for k, p in enumerate(pieces):
        if not isinstance(p.curve, ParamCurve):
            out[k] = p.green()
    if not params:
        return out
    curves = [_param(pieces[k].curve) for k in params]
    # One tolerance per batch: pieces of curves with another scale go alone.
    by_scale: dict[float, list[int]] = {}
    for j, c in enumerate(curves):
        by_scale.setdefault(c.scale, []).append(j)
    for scale, members in by_scale.items():
        group = [curves[j] for j in members]
        ta = [pieces[params[j]].ta for j in members]
        tb = [pieces[params[j]].tb for j in members]
        samples, _ = sample_many(group, ta, tb, GREEN_CHORD_ERROR * scale)
        mids = [0.5 * (ts[:-1] + ts[1:]) for ts, _ in samples]
        sizes = np.array([len(m) for m in mids], dtype=np.intp)
        which = np.repeat(np.arange(len(group), dtype=np.intp), sizes)
        pm_all = CurveBatch(group).points(np.concatenate(mids), which)
        bounds = np.concatenate([[0], np.cumsum(sizes)])
        for j, (_, pts) in enumerate(samples):
            out[params[members[j]]] = chord_green(pts, pm_all[bounds[j] : bounds[j + 1]])
    return out


def _param(curve: Curve) -> ParamCurve:
    assert isinstance(curve, ParamCurve)
    return curve


class CurveBatch:
    """Many ParamCurves evaluated together: one call per :func:`batch_key` for any entries.

    ``points(t, rows)`` gives the points of ``curves[rows[k]]`` at ``t[k]``;
    ``points_and_tangents`` adds the tangents of :meth:`ParamCurve.tangent`
    (the same float operations, so the same values). The grouping is worked
    out once, so that an iterative search over many curves (the meeting
    refinement of a whole region) pays a few numpy calls per family and step.

    Examples
    --------
    >>> from ftws.curves import restrict_curve
    >>> line = ParamCurve(lambda t: np.stack([t, 2 * t], -1), lambda q: q, 1.0, 0.0, 1.0, "")
    >>> batch = CurveBatch([line, restrict_curve(line, 0.5, 1.0)])
    >>> batch.points(np.array([0.25, 0.75]), np.array([0, 1])).tolist()
    [[0.25, 0.5], [0.75, 1.5]]
    """

    def __init__(self, curves: Sequence[ParamCurve]) -> None:
        self.t0 = np.array([c.t0 for c in curves], dtype=float)
        self.t1 = np.array([c.t1 for c in curves], dtype=float)
        self.h = TANGENT_STEP * np.maximum(1.0, self.t1 - self.t0)
        groups: dict[tuple[int, int], list[int]] = {}
        for k, c in enumerate(curves):
            groups.setdefault(batch_key(c), []).append(k)
        self._group = np.zeros(len(curves), dtype=np.intp)
        self._heads: list[ParamCurve] = []
        for g, idx in enumerate(groups.values()):
            self._group[idx] = g
            self._heads.append(curves[idx[0]])
        self._members = np.array([_member(c) for c in curves], dtype=np.intp)

    def _eval(self, g: int, t: Array, rows: IntArray) -> Array:
        head = self._heads[g]
        func = head.func
        if isinstance(func, FamilyMember):
            return _family_points(func.family, head.forward, t, self._members[rows])
        return head.forward(func(t))

    def points(self, t: Array, rows: IntArray) -> Array:
        """Points of ``curves[rows[k]]`` at ``t[k]``, shape (M, 2)."""
        if len(self._heads) == 1:
            return self._eval(0, t, rows)
        out = np.empty((len(t), 2))
        group = self._group[rows]
        for g in range(len(self._heads)):
            at = np.flatnonzero(group == g)
            if len(at):
                out[at] = self._eval(g, t[at], rows[at])
        return out

    def points_and_tangents(self, t: Array, rows: IntArray) -> tuple[Array, Array]:
        """:meth:`points` and the tangents (central differences, as :meth:`ParamCurve.tangent`)."""
        h, t0, t1 = self.h[rows], self.t0[rows], self.t1[rows]
        ta = np.clip(t - h, t0, t1)
        tb = np.clip(t + h, t0, t1)
        n = len(t)
        p = self.points(np.concatenate([t, ta, tb]), np.concatenate([rows, rows, rows]))
        d = (tb - ta)[:, None]
        return p[:n], (p[2 * n :] - p[n : 2 * n]) / np.where(d > 0, d, 1.0)


def param_points_and_tangents(
    curves: Sequence[ParamCurve], t: npt.ArrayLike, tangents: bool = True
) -> tuple[Array, Array]:
    """Points (and tangents, as :meth:`ParamCurve.tangent`) of many curves, one ``t`` each.

    Curves of one :func:`batch_key` (the runs of one trace, restrictions of
    one curve, the members of one family) are evaluated in one call. Returns
    arrays of shape (N, 2); the tangents are zeros when ``tangents`` is False.

    Examples
    --------
    >>> from ftws.curves import restrict_curve
    >>> line = ParamCurve(lambda t: np.stack([t, 2 * t], -1), lambda q: q, 1.0, 0.0, 1.0, "")
    >>> pts, tan = param_points_and_tangents([line, restrict_curve(line, 0.5, 1.0)], [0.25, 0.75])
    >>> pts.tolist(), tan.round(12).tolist()
    ([[0.25, 0.5], [0.75, 1.5]], [[1.0, 2.0], [1.0, 2.0]])
    """
    n = len(curves)
    t = np.asarray(t, dtype=float)
    pts = np.empty((n, 2))
    tan = np.zeros((n, 2))
    groups: dict[tuple[int, int], list[int]] = {}
    for k, c in enumerate(curves):
        groups.setdefault(batch_key(c), []).append(k)
    for members in groups.values():
        idx = np.array(members)
        group = [curves[k] for k in members]
        tk = t[idx]
        m = len(idx)
        if not tangents:
            pts[idx] = batch_points(group, tk, np.arange(m))
            continue
        t0 = np.array([c.t0 for c in group])
        t1 = np.array([c.t1 for c in group])
        h = TANGENT_STEP * np.maximum(1.0, t1 - t0)
        ta = np.clip(tk - h, t0, t1)
        tb = np.clip(tk + h, t0, t1)
        which = np.arange(m)
        p = batch_points(group, np.concatenate([tk, ta, tb]), np.concatenate([which] * 3))
        d = (tb - ta)[..., None]
        pts[idx] = p[:m]
        tan[idx] = (p[2 * m :] - p[m : 2 * m]) / np.where(d > 0, d, 1.0)
    return pts, tan
