"""Generic arrangement geometry: plane curves split into pieces at every meeting point.

An *arrangement* is a set of plane curves cut at every point where two of
them meet (or one meets itself) into simple :class:`Piece` objects. The
curves are those of :mod:`ftws.curves` (re-exported here): circular
:class:`Arc` objects and :class:`ParamCurve` objects (a configuration
function and a forward map, evaluated pointwise); where they meet is found
by :mod:`ftws.meetings`. It has no kinematics and no robot: the candidate
families that produce the curves live in :mod:`ftws.boundaries`, so another
arm can reuse everything here.

Lengths are in the units of the curves; every tolerance is relative to a
length ``scale`` (the robot's reach) and named in :mod:`ftws.tolerances`.
Angles and arc parameters are in radians.

>>> a = Arc.from_circle((0.0, 0.0), 1.0, 0.0, 2 * math.pi)
>>> b = Arc.from_circle((1.0, 0.0), 1.0, 0.0, 2 * math.pi)
>>> len(split_into_pieces([a, b], scale=2.0))  # each cut at its seam and two crossings
6
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .angles import interval_offset
from .batches import CurveBatch, linspaces
from .curves import (
    Arc,
    ConfigFunction,
    Curve,
    ForwardMap,
    ParamCurve,
    Piece,
    restrict_curve,
)
from .meetings import (
    arc_end_junctions,
    arc_meetings,
    arc_param,
    curve_arc_hits,
    curve_boxes_near,
    curve_meetings,
    intersection_params,
    prefetch_samples,
)
from .searches import section_search
from .tolerances import (
    COPY_BISECT_STEPS,
    COPY_RING_ROUNDING,
    COPY_SAMPLES,
    COPY_TOL,
    FEW_CUTS,
    MERGE_TOL,
    SAME_PIECE_ANGLE,
    SAME_PIECE_FRACTION,
    TANGENT_TOL,
    TWO_PI,
)

__all__ = [
    "Arc",
    "ParamCurve",
    "Curve",
    "Piece",
    "intersection_params",
    "restrict_curve",
    "split_into_pieces",
    "without_arc_copies",
]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
__all__ += ["ConfigFunction", "ForwardMap"]


def without_arc_copies(curves: list[Curve], scale: float) -> list[Curve]:
    """Cut out of each non-circular curve the stretches that lie on one of the arcs.

    A corner trace can retrace another candidate: with symmetric limits the
    mirror image of one box corner's arc is the arc of the opposite corner,
    over the mirrored lock range, so the two coincide where the ranges overlap
    (wholly when the range is symmetric). Both would then be classified as
    boundary there and counted twice by Green's theorem, so the copy goes and
    the arc (exact, and grouped with the arcs it coincides with) stays. The
    ends of each copied stretch are located together by a multi-section search
    on the parameter (:func:`~ftws.searches.section_search`).
    """
    arcs = [c for c in curves if isinstance(c, Arc)]
    if not arcs:
        return curves
    cen = np.array([a.center for a in arcs])
    rad = np.array([a.radius for a in arcs])
    phi0 = np.array([a.phi0 for a in arcs])
    span = np.array([a.span for a in arcs])
    near = COPY_TOL * scale
    slack = near / np.maximum(rad, near)

    cen2 = np.einsum("ij,ij->i", cen, cen)
    rad2 = rad**2
    # |d**2 - r**2| <= (2 r + near) near on a circle; the matrix product's rounding
    # (1e-16 of the squares) is far below the margin added to that.
    ring = (2 * rad + near) * near + 4 * near * (rad + near) + COPY_RING_ROUNDING * scale * scale

    def on_an_arc(pts: Array) -> npt.NDArray[np.bool_]:
        # Near a circle first, by squared distances from one matrix product (a
        # superset of the pairs on a circle), then exactly on the circle and on
        # its arc for those pairs only.
        out = np.zeros(len(pts), dtype=bool)
        finite = np.flatnonzero(np.all(np.isfinite(pts), axis=1))
        if len(finite) == 0:
            return out
        p = pts[finite]
        # |p|**2 - 2 p.c + |c|**2 - r**2, in place (the same operations in the
        # same order; a fresh array per step cost more than the arithmetic).
        d2 = p @ cen.T
        d2 *= -2.0
        d2 += np.einsum("ij,ij->i", p, p)[:, None]
        d2 += cen2[None]
        d2 -= rad2[None]
        np.abs(d2, out=d2)
        fi, ai = np.nonzero(d2 <= ring[None])
        if len(fi) == 0:
            return out
        d = p[fi] - cen[ai]
        on_circle = np.abs(np.hypot(d[:, 0], d[:, 1]) - rad[ai]) <= near
        ang = np.arctan2(d[:, 1], d[:, 0])
        sl = slack[ai]
        on_arc = on_circle & (interval_offset(ang + sl, phi0[ai]) <= span[ai] + 2 * sl)
        out[finite[fi[on_arc]]] = True
        return out

    params = [c for c in curves if isinstance(c, ParamCurve)]
    if not params:
        return curves
    # Every curve's samples in one evaluation per family.
    batch = CurveBatch(params)
    ts_all = linspaces([c.t0 for c in params], [c.t1 for c in params], COPY_SAMPLES)
    rows = np.repeat(np.arange(len(params), dtype=np.intp), COPY_SAMPLES)
    pts_flat = batch.points(ts_all, rows)
    on_all = on_an_arc(pts_flat).reshape(len(params), COPY_SAMPLES)
    pts_all = pts_flat.reshape(len(params), COPY_SAMPLES, 2)
    ts_all = ts_all.reshape(len(params), COPY_SAMPLES)
    # Per curve: its stretches off the copies ([start, stop) in sample indices,
    # None for a curve kept whole, [] for one that is all copy), and the inner
    # ends to locate, each between a sample on an arc and one off it.
    plans: list[list[tuple[int, int]] | None] = []
    t_on: list[float] = []
    t_off: list[float] = []
    owner: list[int] = []
    n = COPY_SAMPLES
    # Every curve at once: a stretch is copied where two neighbouring samples lie
    # on an arc (one alone is a crossing or a touch, not a copy).
    finite_all = np.asarray(np.isfinite(pts_all).all(axis=2), dtype=bool)
    on_all &= finite_all
    run_all = np.zeros_like(on_all)
    run_all[:, 1:-1] = on_all[:, 1:-1] & (on_all[:, :-2] | on_all[:, 2:])
    run_all[:, 0] = on_all[:, 0] & on_all[:, 1]
    run_all[:, -1] = on_all[:, -1] & on_all[:, -2]
    copied = np.asarray(run_all.any(axis=1), dtype=bool)
    for k in range(len(params)):
        ts = ts_all[k]
        if not copied[k]:
            plans.append(None)
            continue
        run: npt.NDArray[np.bool_] = run_all[k]
        off = np.concatenate([[False], ~run, [False]]).astype(np.int8)
        edges = np.diff(off)
        stretches = list(
            zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist())
        )
        plans.append(stretches)
        for start, stop in stretches:
            if start > 0:
                t_on.append(float(ts[start - 1]))
                t_off.append(float(ts[start]))
                owner.append(k)
            if stop < n:
                t_on.append(float(ts[stop]))
                t_off.append(float(ts[stop - 1]))
                owner.append(k)
    # All inner ends of all curves together (the first point off the arc, from the on side).
    curve_of = np.array(owner, dtype=np.intp)

    def on_copy(t: Array, bracket: IntArray) -> npt.NDArray[np.bool_]:
        return on_an_arc(batch.points(t, curve_of[bracket]))

    _, ends = section_search(on_copy, np.array(t_on), np.array(t_off), COPY_BISECT_STEPS)
    found = iter(ends.tolist())
    out: list[Curve] = []
    k = 0
    for c in curves:
        if not isinstance(c, ParamCurve):
            out.append(c)
            continue
        plan = plans[k]
        ts = ts_all[k]
        k += 1
        if plan is None:
            out.append(c)
            continue
        for start, stop in plan:
            lo = ts[start] if start == 0 else next(found)
            hi = ts[stop - 1] if stop == n else next(found)
            if hi > lo:
                out.append(restrict_curve(c, float(lo), float(hi)))
    return out


def split_into_pieces(
    curves: Sequence[Curve], scale: float, groups: Sequence[int] | None = None
) -> list[Piece]:
    """Split curves at all their mutual intersections: the paper's W-check step.

    Coincident arcs are split at each other's ends and their common pieces kept
    once.

    Parameters
    ----------
    curves : sequence of Arc or ParamCurve
    scale : float
        Length scale (the reach) for tolerances.
    groups : sequence of int, optional
        A label per curve. Curves with one label ``>= 0`` are already split
        against each other (pieces of one region's boundary, which meet only
        at their ends): the meetings of a curve that is not a circle with the
        curves of its own group, and its self-crossings, are not searched
        again (arcs, intersected in closed form, meet all arcs). ``-1``, or no
        ``groups``, meets everything.

    Returns
    -------
    list of Piece
    """
    cuts: list[list[float]] = [[c.t0, c.t1] for c in curves]
    n = len(curves)
    arc_idx = [k for k, c in enumerate(curves) if isinstance(c, Arc)]
    arcs = [c for c in curves if isinstance(c, Arc)]
    label = [-1] * n if groups is None else [int(g) for g in groups]
    if len(label) != n:
        raise ValueError(f"groups must give one label per curve ({n}), got {len(label)}")
    coincident = arc_meetings(arcs, scale, arc_idx, cuts)
    arc_end_junctions(arcs, scale, arc_idx, cuts)
    prefetch_samples([c for c in curves if isinstance(c, ParamCurve)], scale)
    near_boxes = curve_boxes_near(curves, scale) if n - len(arc_idx) > 1 else None
    # Meetings with arcs, for the curves of one group (and so the arcs they must
    # meet: those of other groups) together.
    batches: dict[int, list[int]] = {}
    for a, ca in enumerate(curves):
        if isinstance(ca, ParamCurve):
            batches.setdefault(label[a], []).append(a)
    for own, members_of in batches.items():
        others = arc_idx if own < 0 else [k for k in arc_idx if label[k] != own]
        other_arcs = [c for k in others if isinstance(c := curves[k], Arc)]
        batch = [c for a in members_of if isinstance(c := curves[a], ParamCurve)]
        for (m, i), hits in curve_arc_hits(batch, other_arcs, scale).items():
            a, k = members_of[m], others[i]
            for ta, tb in hits:
                cuts[a].append(ta)
                cuts[k].append(tb)
    # Self-crossings and meetings of curves that are not circles, refined together.
    param_idx = [k for k, c in enumerate(curves) if isinstance(c, ParamCurve)]
    params = [c for c in curves if isinstance(c, ParamCurve)]
    pairs: list[tuple[int, int]] = []
    for pa_, a in enumerate(param_idx):
        own = label[a]
        if own < 0:
            pairs.append((pa_, pa_))
        for pb_ in range(pa_ + 1, len(param_idx)):
            b = param_idx[pb_]
            if own >= 0 and label[b] == own:
                continue
            if near_boxes is not None and near_boxes[a, b]:
                pairs.append((pa_, pb_))
    for (pa_, pb_), hits in zip(pairs, curve_meetings(params, pairs, scale)):
        a, b = param_idx[pa_], param_idx[pb_]
        for ta, tb in hits:
            cuts[a].append(ta)
            cuts[b].append(tb)
    # Arcs on one circle must be cut at the same angles, or their shared pieces
    # would not line up (tangencies are ill-conditioned: each arc finds its own).
    members: dict[int, list[int]] = {}
    for k, g in coincident.items():
        members.setdefault(g, []).append(k)
    extra_vals, extra_owner = _shared_cuts(curves, cuts, members)
    if sum(len(c) for c in cuts) + len(extra_vals) <= FEW_CUTS:
        for k, v in zip(extra_owner.tolist(), extra_vals.tolist()):
            cuts[k].append(v)
        return _pieces_from_few_cuts(curves, cuts, coincident, TANGENT_TOL * scale)
    # All curves' cuts at once: clipped to the curve, sorted, duplicates and cuts
    # closer than MERGE_TOL to the previous one dropped, the last one on the end
    # (the order in which the cuts come does not matter: they are sorted).
    sizes = np.array([len(c) for c in cuts])
    owner = np.concatenate([np.repeat(np.arange(n), sizes), extra_owner])
    t0 = np.array([c.t0 for c in curves], dtype=float)
    t1 = np.array([c.t1 for c in curves], dtype=float)
    vals = np.array([v for c in cuts for v in c], dtype=float)
    vals = np.clip(np.concatenate([vals, extra_vals]), t0[owner], t1[owner])
    order = np.lexsort((vals, owner))
    vals, owner = vals[order], owner[order]
    first = np.ones(len(vals), dtype=bool)
    first[1:] = owner[1:] != owner[:-1]
    distinct = first.copy()
    distinct[1:] |= vals[1:] != vals[:-1]
    vals, owner, first = vals[distinct], owner[distinct], first[distinct]
    keep = first.copy()
    keep[1:] |= np.diff(vals) > MERGE_TOL
    vals, owner = vals[keep], owner[keep]
    last = np.ones(len(vals), dtype=bool)
    last[:-1] = owner[1:] != owner[:-1]
    vals[last] = t1[owner[last]]
    # Consecutive cuts of one curve bound a piece.
    inner = np.flatnonzero(~last)
    pk, pa, pb = owner[inner], vals[inner], vals[inner + 1]
    drop = _same_arc_pieces(curves, coincident, pk, pa, pb, TANGENT_TOL * scale)
    return [
        Piece(curves[k], ta, tb)
        for k, ta, tb, d in zip(pk.tolist(), pa.tolist(), pb.tolist(), drop.tolist())
        if not d
    ]


def _shared_cuts(
    curves: Sequence[Curve], cuts: list[list[float]], members: dict[int, list[int]]
) -> tuple[Array, IntArray]:
    """Every cut of each circle's arcs mapped onto each of its arcs (where it lies on one).

    ``members`` lists the arcs of each circle. Returns the new cuts and the
    curve of each; the cuts of one circle are taken before any is added.
    All arcs at once (the same floats as :func:`~ftws.meetings.arc_param` arc
    by arc).
    """
    phis: list[Array] = []
    arcs: list[IntArray] = []
    for grouped in members.values():
        angles = np.concatenate([np.array(cuts[k], dtype=float) for k in grouped])
        phis.append(np.tile(angles, len(grouped)))
        arcs.append(np.repeat(np.array(grouped, dtype=np.intp), len(angles)))
    if not phis:
        return np.empty(0), np.empty(0, dtype=np.intp)
    phi = np.concatenate(phis)
    arc = np.concatenate(arcs)
    phi0 = np.array([_arc(c).phi0 if isinstance(c, Arc) else np.nan for c in curves])
    span = np.array([_arc(c).span if isinstance(c, Arc) else np.nan for c in curves])
    mapped = arc_param(phi, phi0[arc], span[arc])
    found = np.isfinite(mapped)
    return mapped[found], arc[found]


def _same_arc_pieces(
    curves: Sequence[Curve],
    coincident: dict[int, int],
    pk: IntArray,
    pa: Array,
    pb: Array,
    same_circle: float,
) -> npt.NDArray[np.bool_]:
    """Which pieces (of curve ``pk`` from ``pa`` to ``pb``) to drop as copies on a coincident arc.

    In order, a piece of an arc of a circle group is dropped where an earlier
    kept piece of its group is the same piece (centres and radii within
    ``same_circle``, middles and spans within :func:`_same_arc_piece`'s
    angle). Every pair of pieces of one group is compared in one array step
    (the floats of the pairwise test); only pieces with an earlier same piece
    are then decided one by one.
    """
    drop = np.zeros(len(pk), dtype=bool)
    if not coincident:
        return drop
    group_of = np.full(len(curves), -1)
    for k, label in coincident.items():
        group_of[k] = label
    piece_group = group_of[pk]
    at = np.flatnonzero(piece_group >= 0)
    if len(at) < 2:
        return drop
    # The grouped pieces by group, in order within each; each group's block of pairs.
    at = at[np.argsort(piece_group[at], kind="stable")]
    grp = piece_group[at]
    starts = np.flatnonzero(np.concatenate([[True], grp[1:] != grp[:-1]]))
    sizes = np.diff(np.append(starts, len(at)))
    # All (later, earlier) pairs of one group: block b has sizes[b]**2 entries.
    sq = sizes * sizes
    w = np.arange(int(sq.sum())) - np.repeat(np.cumsum(sq) - sq, sq)
    m = np.repeat(sizes, sq)
    base = np.repeat(starts, sq)
    i, j = base + w // m, base + w % m
    later = j < i
    i, j = at[i[later]], at[j[later]]
    cen = np.array([c.center if isinstance(c, Arc) else (np.nan, np.nan) for c in curves])
    rad = np.array([c.radius if isinstance(c, Arc) else np.nan for c in curves])
    ci, cj = pk[i], pk[j]
    mid = 0.5 * (pa + pb)
    span = pb - pa
    tol = np.minimum(SAME_PIECE_ANGLE, SAME_PIECE_FRACTION * np.minimum(span[i], span[j]))
    same = (
        (np.abs(cen[ci, 0] - cen[cj, 0]) <= same_circle)
        & (np.abs(cen[ci, 1] - cen[cj, 1]) <= same_circle)
        & (np.abs(rad[ci] - rad[cj]) <= same_circle)
        & (np.abs(np.mod(mid[i] - mid[j] + math.pi, TWO_PI) - math.pi) < tol)
        & (np.abs(span[i] - span[j]) < tol)
    )
    # Piece i goes where one of its earlier same pieces stays (decided in order).
    earlier: dict[int, list[int]] = {}
    for a, b in zip(i[same].tolist(), j[same].tolist()):
        earlier.setdefault(a, []).append(b)
    for a in sorted(earlier):
        if any(not drop[b] for b in earlier[a]):
            drop[a] = True
    return drop


def _arc(curve: Curve) -> Arc:
    """A curve known to be an arc (for the type checker)."""
    assert isinstance(curve, Arc)
    return curve


def _pieces_from_few_cuts(
    curves: Sequence[Curve], cuts: list[list[float]], coincident: dict[int, int], same_circle: float
) -> list[Piece]:
    """The pieces of :func:`split_into_pieces` from its cuts, in plain Python.

    The same steps and float operations as its array code (for a few cuts the
    arrays cost more than the work): per curve the cuts clipped to the curve,
    sorted without duplicates, those within MERGE_TOL of the previous one
    dropped, the last one moved onto the end; a piece of a coincident arc is
    dropped when an earlier kept piece of its group is the same piece.
    """
    pieces: list[Piece] = []
    seen: dict[int, list[tuple[float, float, float, float, float]]] = {}
    for k, (curve, params) in enumerate(zip(curves, cuts)):
        lo, hi = float(curve.t0), float(curve.t1)
        ts = sorted({min(max(float(v), lo), hi) for v in params})
        kept = [ts[0]] + [b for a, b in zip(ts, ts[1:]) if b - a > MERGE_TOL]
        if len(kept) == 1:
            continue
        kept[-1] = hi
        group = coincident.get(k)
        for ta, tb in zip(kept, kept[1:]):
            if group is not None and isinstance(curve, Arc):
                cx, cy = curve.center
                me = (cx, cy, curve.radius, 0.5 * (ta + tb), tb - ta)
                others = seen.setdefault(group, [])
                if any(_same_arc_piece(me, other, same_circle) for other in others):
                    continue  # the same piece of a coincident arc
                others.append(me)
            pieces.append(Piece(curve, ta, tb))
    return pieces


def _same_arc_piece(
    a: tuple[float, float, float, float, float],
    b: tuple[float, float, float, float, float],
    same_circle: float,
) -> bool:
    """Whether two arc pieces (centre, radius, mid angle, span) are one piece of one circle.

    Their middles and spans must agree within ``SAME_PIECE_ANGLE`` and within a
    fraction of the shorter span: two pieces side by side differ by a whole
    span, which for pieces shorter than the angle (a 6e-8 rad piece next to a
    4e-8 one, WF rebuilt from W0's pieces) is below it.
    """
    if abs(a[0] - b[0]) > same_circle or abs(a[1] - b[1]) > same_circle:
        return False
    if abs(a[2] - b[2]) > same_circle:
        return False
    tol = min(SAME_PIECE_ANGLE, SAME_PIECE_FRACTION * min(a[4], b[4]))
    dmid = abs((a[3] - b[3] + math.pi) % TWO_PI - math.pi)
    return dmid < tol and abs(a[4] - b[4]) < tol
