"""Where plane curves meet: the meeting points the arrangement is cut at.

Arcs meet in closed form (:func:`arc_meetings`, which also groups arcs that
lie on one circle); a :class:`~ftws.curves.ParamCurve` meets arcs at the
roots and near-zero minima of its exact signed distance to each circle
(:func:`curve_arc_params`), and other curves and itself where the chords of
coarse polylines come close, refined by least squares on both parameters
(:func:`curve_curve_params`, :func:`self_crossing_params`). No kinematics and
no robot: :mod:`ftws.arrangement` cuts the curves at these points.

Lengths are in the units of the curves; every tolerance is relative to a
length ``scale`` (the robot's reach) and named in :mod:`ftws.tolerances`.
Angles and arc parameters are in radians.

>>> a = Arc.from_circle((0.0, 0.0), 1.0, 0.0, 2 * math.pi)
>>> b = Arc.from_circle((1.0, 0.0), 1.0, 0.0, 2 * math.pi)
>>> [round(s / math.pi, 12) for s, _ in intersection_params(a, b, scale=2.0)]
[0.333333333333, 1.666666666667]
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from .angles import angle_offset
from .batches import CurveBatch, prefetch_coarse, prefetch_coarser
from .curves import Arc, Curve, ParamCurve
from .tolerances import (
    ANGLE_TOL,
    ARC_COARSE_ERROR,
    CHORD_BLOCK,
    CHORD_BOX_SLACK,
    CURVE_COARSE_ERROR,
    END_PROBE,
    HIT_PARAM_TOL,
    JUNCTION_TOL,
    LM_DAMPING_STALL,
    LM_DAMPING_START,
    MEETING_PARAM_TOL,
    MEETING_TOL,
    REFINE_MEETING_ITERS,
    REFINED_GAP2,
    ROOT_ITERS,
    ROOT_PARAM_TOL,
    SECTIONS,
    SELF_COARSE_ERROR,
    SELF_PARAM_GAP,
    STALL_GAIN,
    STALL_GAP2,
    STALL_STEPS,
    TANGENT_TOL,
    TINY,
    TOUCH_SEARCH_ITERS,
    TOUCH_SEED_TOL,
    TWO_PI,
    ZERO_END_QUARTERINGS,
    ZERO_END_SAMPLES,
)

__all__ = [
    "arc_end_junctions",
    "arc_meetings",
    "arc_param",
    "curve_boxes_near",
    "curve_arc_hits",
    "curve_arc_params",
    "curve_curve_params",
    "curve_meetings",
    "intersection_params",
    "prefetch_samples",
    "self_crossing_params",
]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


def _arc_arc_params(a: Arc, b: Arc, scale: float) -> list[tuple[float, float]]:
    """Parameters ``(ta, tb)`` where two arcs meet (closed form)."""
    ax, ay = a.center
    bx, by = b.center
    dx, dy = bx - ax, by - ay
    d = math.hypot(dx, dy)
    near = TANGENT_TOL * scale
    out: list[tuple[float, float]] = []
    if d <= near and abs(a.radius - b.radius) <= near:
        # One circle: split each arc where the other starts or ends.
        for t in (b.t0, b.t1):
            if _on_arc(a, t):
                out.append((t, t))
        for t in (a.t0, a.t1):
            if _on_arc(b, t):
                out.append((t, t))
        return out
    if d <= near or d > a.radius + b.radius + near or d < abs(a.radius - b.radius) - near:
        return out
    along = (d * d + a.radius**2 - b.radius**2) / (2 * d)
    h2 = a.radius**2 - along**2
    h = math.sqrt(h2) if h2 > 0 else 0.0
    ux, uy = dx / d, dy / d
    signs = (0.0,) if h <= near else (1.0, -1.0)
    for s in signs:
        px = ax + along * ux - s * h * uy
        py = ay + along * uy + s * h * ux
        ta = math.atan2(py - ay, px - ax)
        tb = math.atan2(py - by, px - bx)
        if _on_arc(a, ta) and _on_arc(b, tb):
            out.append((ta, tb))
    return out


def _on_arc(arc: Arc, t: float, slack: float = ANGLE_TOL) -> bool:
    u = angle_offset(t, arc.phi0)
    return u <= arc.span + slack or u >= TWO_PI - slack


def _to_params(t: Array, k: IntArray, phi0: Array, span: Array) -> list[float]:
    """:func:`_to_param` of angles ``t[m]`` on arcs ``k[m]`` (starts and spans given), at once."""
    u = np.mod(t - phi0[k], TWO_PI)
    u = np.where((u > span[k]) & (u - span[k] > TWO_PI - u), 0.0, u)
    out: list[float] = (phi0[k] + np.minimum(u, span[k])).tolist()
    return out


def _to_param(arc: Arc, t: float) -> float:
    """Map an angle onto ``[t0, t1]`` of the arc (clamped to the nearer end when off it)."""
    u = angle_offset(t, arc.phi0)
    if u > arc.span and u - arc.span > TWO_PI - u:
        u = 0.0  # just before the start
    return arc.phi0 + min(u, arc.span)


def _nearest_on_segments(points: Array, a0: Array, a1: Array) -> Array:
    """Distance from each point to the nearest of the segments ``a0 -> a1``, shape (N,)."""
    d = a1 - a0
    len2 = np.einsum("ij,ij->i", d, d)
    rel = points[:, None, :] - a0[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.einsum("nij,ij->ni", rel, d) / np.where(len2 > 0, len2, 1.0)
        u = np.minimum(np.maximum(u, 0.0), 1.0)  # np.clip's values, without its overhead
    foot = a0[None] + u[..., None] * d[None]
    dist = np.hypot(points[:, None, 0] - foot[..., 0], points[:, None, 1] - foot[..., 1])
    return dist.min(axis=1)


def prefetch_samples(curves: Sequence[ParamCurve], scale: float) -> None:
    """Sample every curve for the meeting searches at once (one call per family and round).

    The finest of the searches' coarse polylines is sampled for all curves
    together (:func:`~ftws.batches.prefetch_coarse`); the coarser ones then
    look up its points, all curves side by side too
    (:func:`~ftws.batches.prefetch_coarser`).
    """
    errors = sorted({ARC_COARSE_ERROR, CURVE_COARSE_ERROR, SELF_COARSE_ERROR})
    prefetch_coarse(curves, errors[0] * scale)
    for error in errors[1:]:
        prefetch_coarser(curves, error * scale)


def curve_boxes_near(curves: Sequence[Curve], scale: float) -> npt.NDArray[np.bool_]:
    """Which pairs of curves that are not circles pass :func:`curve_curve_params`' box test.

    The same test on the same cached polylines, for all pairs at once (shape
    (n, n), False for pairs with an arc), so that pairs whose boxes lie apart
    are not visited.
    """
    n = len(curves)
    if sum(isinstance(c, ParamCurve) for c in curves) < 2:
        return np.zeros((n, n), dtype=bool)
    coarse = CURVE_COARSE_ERROR * scale
    lo = np.full((n, 2), np.inf)
    hi = np.full((n, 2), -np.inf)
    for k, c in enumerate(curves):
        if isinstance(c, ParamCurve):
            _, pts = _coarse(c, coarse)
            lo[k], hi[k] = pts.min(0), pts.max(0)
    apart = (lo[:, None, :] > hi[None, :, :] + 2 * coarse).any(-1)
    return ~(apart | apart.T)


def curve_curve_params(a: ParamCurve, b: ParamCurve, scale: float) -> list[tuple[float, float]]:
    """Meeting points of two curves that are not circles, crossings and tangencies alike.

    Local minima of the distance from ``a``'s samples to ``b`` that come close
    to zero are refined by least squares on both parameters; a refined gap
    below ``MEETING_TOL * scale`` is a meeting point (see :func:`curve_meetings`).
    """
    return curve_meetings([a, b], [(0, 1)], scale)[0]


def _polyline_data(curve: ParamCurve, scale: float) -> tuple[Array, ...]:
    """A curve's coarse polyline for the pair seeds and what every pair needs of it.

    ``(ts, pts, lo, hi, step, s0, s1, seg_lo, seg_hi, x, y, seg_lo_x, seg_lo_y,
    seg_hi_x, seg_hi_y)``: samples, points, the box, the longest chord, the
    chords' ends and their boxes, and the coordinates of the points and of the
    chords' boxes as columns (for the box tests, one coordinate at a time).
    """
    ts, pts = _coarse(curve, CURVE_COARSE_ERROR * scale)
    step = float(np.hypot(*np.diff(pts, axis=0).T).max()) if len(pts) > 1 else 0.0
    s0, s1 = pts[:-1], pts[1:]
    seg_lo, seg_hi = np.minimum(s0, s1), np.maximum(s0, s1)
    columns = [a[:, c].copy() for a in (pts, seg_lo, seg_hi) for c in (0, 1)]
    return (ts, pts, pts.min(0), pts.max(0), np.array(step), s0, s1, seg_lo, seg_hi, *columns)


def _pair_seeds(da: tuple[Array, ...], db: tuple[Array, ...], scale: float) -> tuple[Array, Array]:
    """Starts ``(s, t)`` of the meeting refinement of two curves: near local minima.

    ``da``, ``db`` are the curves' :func:`_polyline_data`.
    """
    none = np.zeros(0)
    coarse = CURVE_COARSE_ERROR * scale
    ta, pa, lo_a, hi_a, step, _, _, _, _, pax, pay, _, _, _, _ = da
    tb, pb, lo_b, hi_b, _, s0, s1, _, _, _, _, slox, sloy, shix, shiy = db
    # Cheap rejection: bounding boxes apart.
    if (lo_a > hi_b + 2 * coarse).any() or (lo_b > hi_a + 2 * coarse).any():
        return none, none
    reach = 2 * coarse + 0.5 * float(step)
    # Only points of a within `reach` of b's box can be near b, and only segments
    # of b within `reach` of a's box can be nearer than `reach` to a point of a:
    # the others keep an infinite distance (a near point's far neighbours stay
    # farther than it, so the seeds are the same).
    blo, bhi = lo_b - reach, hi_b + reach
    inside = (pax >= blo[0]) & (pax <= bhi[0]) & (pay >= blo[1]) & (pay <= bhi[1])
    points = np.flatnonzero(inside)
    if len(points) == 0:
        return none, none
    alo, ahi = lo_a - reach, hi_a + reach
    segs = (shix >= alo[0]) & (slox <= ahi[0]) & (shiy >= alo[1]) & (sloy <= ahi[1])
    if not segs.any():
        return none, none
    dist = np.full(len(pa), np.inf)
    dist[points] = _nearest_on_segments(pa[points], s0[segs], s1[segs])
    near = dist < reach
    left = np.concatenate([[np.inf], dist[:-1]])
    right = np.concatenate([dist[1:], [np.inf]])
    seeds = np.flatnonzero(near & (dist <= left) & (dist <= right))
    if len(seeds) == 0:
        return none, none
    nearest = np.argmin(
        np.hypot(pb[None, :, 0] - pa[seeds, None, 0], pb[None, :, 1] - pa[seeds, None, 1]), axis=1
    )
    return ta[seeds], tb[nearest]


def _ragged(starts: IntArray, counts: IntArray) -> tuple[IntArray, IntArray]:
    """``concatenate([arange(s, s + c) for s, c in zip(starts, counts)])`` and each one's row."""
    total = int(counts.sum())
    row = np.repeat(np.arange(len(counts), dtype=np.intp), counts)
    first = np.cumsum(counts) - counts
    return np.arange(total, dtype=np.intp) - first[row] + starts[row], row


def _all_pair_seeds(
    data: dict[int, tuple[Array, ...]], pairs: Sequence[tuple[int, int]], scale: float
) -> list[tuple[Array, Array]]:
    """:func:`_pair_seeds` of many pairs of curves ``(i, j)``, ``i != j``, in one array pass.

    Every pair's box tests, the distances of its points of ``a`` to its
    segments of ``b``, the local minima and the nearest samples of ``b`` are
    those of :func:`_pair_seeds` (the same float operations, element by
    element, on the pairs' entries side by side), so the seeds are the same.
    ``data`` holds each curve's :func:`_polyline_data`. Where a polyline holds
    a NaN (whose ``argmin`` rule the side-by-side search does not follow) the
    pairs go one at a time.
    """
    none = np.zeros(0)
    out: list[tuple[Array, Array]] = [(none, none)] * len(pairs)
    if not pairs:
        return out
    coarse = CURVE_COARSE_ERROR * scale
    # Cheap rejection: bounding boxes apart.
    keys = sorted(data)
    lo = np.array([data[k][2] for k in keys]).reshape(-1, 2)
    hi = np.array([data[k][3] for k in keys]).reshape(-1, 2)
    pos = {k: n for n, k in enumerate(keys)}
    ia = np.array([pos[i] for i, _ in pairs], dtype=np.intp)
    ib = np.array([pos[j] for _, j in pairs], dtype=np.intp)
    apart = (lo[ia] > hi[ib] + 2 * coarse).any(axis=1) | (lo[ib] > hi[ia] + 2 * coarse).any(axis=1)
    live = np.flatnonzero(~apart)
    if len(live) == 0:
        return out
    if any(not np.isfinite(data[k][1]).all() for k in keys):
        return [_pair_seeds(data[i], data[j], scale) for i, j in pairs]
    step = np.array([float(data[k][4]) for k in keys])
    n_pts = np.array([len(data[k][0]) for k in keys], dtype=np.intp)
    n_seg = np.array([len(data[k][5]) for k in keys], dtype=np.intp)
    pt_at = np.cumsum(n_pts) - n_pts
    seg_at = np.cumsum(n_seg) - n_seg
    ts = np.concatenate([data[k][0] for k in keys])
    pts = np.concatenate([data[k][1] for k in keys]).reshape(-1, 2)
    px, py = pts[:, 0].copy(), pts[:, 1].copy()
    s0 = np.concatenate([data[k][5] for k in keys]).reshape(-1, 2)
    s1 = np.concatenate([data[k][6] for k in keys]).reshape(-1, 2)
    slox, sloy, shix, shiy = (np.concatenate([data[k][c] for k in keys]) for c in (11, 12, 13, 14))
    ia, ib = ia[live], ib[live]
    reach = 2 * coarse + 0.5 * step[ia]
    blo, bhi = lo[ib] - reach[:, None], hi[ib] + reach[:, None]
    alo, ahi = lo[ia] - reach[:, None], hi[ia] + reach[:, None]
    # Every pair's points of a (entries e, pair pe) and segments of b (g, pg).
    e, pe = _ragged(pt_at[ia], n_pts[ia])
    inside = (px[e] >= blo[pe, 0]) & (px[e] <= bhi[pe, 0])
    inside &= (py[e] >= blo[pe, 1]) & (py[e] <= bhi[pe, 1])
    g, pg = _ragged(seg_at[ib], n_seg[ib])
    segs = (shix[g] >= alo[pg, 0]) & (slox[g] <= ahi[pg, 0])
    segs &= (shiy[g] >= alo[pg, 1]) & (sloy[g] <= ahi[pg, 1])
    # Distance of each point inside to the nearest of its pair's segments.
    sel_s = np.flatnonzero(segs)
    per_pair = np.bincount(pg[sel_s], minlength=len(live))
    first_s = np.cumsum(per_pair) - per_pair
    sel_p = np.flatnonzero(inside & (per_pair[pe] > 0))
    dist = np.full(len(e), np.inf)
    if len(sel_p):
        count = per_pair[pe[sel_p]]
        seg_c, row_c = _ragged(first_s[pe[sel_p]], count)
        gs = g[sel_s]
        a0_s = s0[gs]
        d_s = s1[gs] - a0_s
        len2_s = np.einsum("ij,ij->i", d_s, d_s)
        a0, d, len2 = a0_s[seg_c], d_s[seg_c], len2_s[seg_c]
        p = pts[e[sel_p]][row_c]
        rel = p - a0
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.einsum("ij,ij->i", rel, d) / np.where(len2 > 0, len2, 1.0)
            u = np.minimum(np.maximum(u, 0.0), 1.0)
        foot = a0 + u[:, None] * d
        dc = np.hypot(p[:, 0] - foot[:, 0], p[:, 1] - foot[:, 1])
        dist[sel_p] = np.minimum.reduceat(dc, np.cumsum(count) - count)
    # Near local minima along a, each pair's first and last point with one neighbour.
    near = dist < reach[pe]
    head = np.ones(len(e), dtype=bool)
    head[1:] = pe[1:] != pe[:-1]
    tail = np.ones(len(e), dtype=bool)
    tail[:-1] = pe[1:] != pe[:-1]
    left = np.concatenate([[np.inf], dist[:-1]])
    left[head] = np.inf
    right = np.concatenate([dist[1:], [np.inf]])
    right[tail] = np.inf
    seeds = np.flatnonzero(near & (dist <= left) & (dist <= right))
    if len(seeds) == 0:
        return out
    # The nearest sample of b to each seed (the first of equals, as argmin).
    ps = pe[seeds]
    cand, row = _ragged(pt_at[ib[ps]], n_pts[ib[ps]])
    sa = pts[e[seeds]]
    vals = np.hypot(px[cand] - sa[row, 0], py[cand] - sa[row, 1])
    starts = np.cumsum(n_pts[ib[ps]]) - n_pts[ib[ps]]
    best = np.minimum.reduceat(vals, starts)
    hit = np.flatnonzero(vals == best[row])
    nearest = cand[hit[np.searchsorted(hit, starts)]]
    s_all, t_all = ts[e[seeds]], ts[nearest]
    cuts = np.searchsorted(ps, np.arange(len(live) + 1)).tolist()
    for k, n in enumerate(live.tolist()):
        if cuts[k + 1] > cuts[k]:
            out[n] = (s_all[cuts[k] : cuts[k + 1]], t_all[cuts[k] : cuts[k + 1]])
    return out


def curve_meetings(
    curves: Sequence[ParamCurve], pairs: Sequence[tuple[int, int]], scale: float
) -> list[list[tuple[float, float]]]:
    """Meeting points of many pairs of curves that are not circles, refined together.

    A pair ``(i, j)``, ``i != j``, gives the meetings ``(s, t)`` of
    ``curves[i](s) = curves[j](t)`` (seeded by the near local minima of the
    distance between coarse polylines, see :func:`curve_curve_params`); a pair
    ``(i, i)`` the self-crossings ``s < t`` of ``curves[i]`` (seeded by
    crossing chords, see :func:`self_crossing_params`). Every start of every
    pair is refined in one Levenberg-Marquardt loop (each pair stopping where
    it would alone), its curves evaluated one family at a time
    (:class:`~ftws.curves.CurveBatch`). Returns, per pair, its meetings.
    """
    out: list[list[tuple[float, float]]] = [[] for _ in pairs]
    found: list[tuple[Array, Array]] = []
    data: dict[int, tuple[Array, ...]] = {}
    others = [(i, j) for i, j in pairs if i != j]
    for i, j in others:
        for k in (i, j):
            if k not in data:
                data[k] = _polyline_data(curves[k], scale)
    seeds = iter(_all_pair_seeds(data, others, scale))
    selves = [i for i, j in pairs if i == j]
    crossings = iter(_all_self_seeds([curves[i] for i in selves], scale))
    for i, j in pairs:
        found.append(next(crossings) if i == j else next(seeds))
    sizes = np.array([len(s0) for s0, _ in found], dtype=np.intp)
    if sizes.sum() == 0:
        return out
    batch = CurveBatch(curves)
    which = np.repeat(np.arange(len(pairs)), sizes)
    ia = np.repeat(np.array([i for i, _ in pairs], dtype=np.intp), sizes)
    ib = np.repeat(np.array([j for _, j in pairs], dtype=np.intp), sizes)
    s0 = np.concatenate([f[0] for f in found])
    t0 = np.concatenate([f[1] for f in found])
    s_, t_ = _refine_meetings(batch, ia, ib, s0, t0, which)
    n = len(s_)
    both = batch.points(np.concatenate([s_, t_]), np.concatenate([ia, ib]))
    gap = both[:n] - both[n:]
    ok = np.hypot(gap[:, 0], gap[:, 1]) < MEETING_TOL * scale
    self_pair = ia == ib
    ok &= ~self_pair | (np.abs(s_ - t_) > SELF_PARAM_GAP)
    for k, sv, tv, is_self in zip(
        which[ok].tolist(), s_[ok].tolist(), t_[ok].tolist(), self_pair[ok].tolist()
    ):
        hits = out[k]
        if is_self or not any(
            abs(sv - s1) < MEETING_PARAM_TOL and abs(tv - t1) < MEETING_PARAM_TOL for s1, t1 in hits
        ):
            hits.append((sv, tv))
    return out


def _chord_pairs(p0: Array, p1: Array, eps: float) -> tuple[IntArray, IntArray]:
    """Index pairs ``i < j - 1`` of chords ``p0 -> p1`` whose boxes (grown by ``eps``) overlap.

    Every pair of non-adjacent chords that can cross, in the order of
    ``np.triu_indices(m, 2)``, found block by block: only blocks of
    CHORD_BLOCK chords whose boxes overlap are paired up, so a curve that
    does not come back on itself costs O(m) pairs, not O(m**2).
    """
    m = len(p0)
    lo = np.minimum(p0, p1) - eps
    hi = np.maximum(p0, p1) + eps
    size = CHORD_BLOCK
    starts = np.arange(0, m, size)
    blo = np.minimum.reduceat(lo, starts, axis=0)
    bhi = np.maximum.reduceat(hi, starts, axis=0)
    bi, bj = _triu(len(starts), 0)
    near = np.all((blo[bi] <= bhi[bj]) & (blo[bj] <= bhi[bi]), axis=1)
    bi, bj = bi[near], bj[near]
    oi, oj = _block_offsets(size)
    i = (starts[bi][:, None] + oi[None]).ravel()
    j = (starts[bj][:, None] + oj[None]).ravel()
    keep = (j < m) & (j >= i + 2)
    i, j = i[keep], j[keep]
    # The boxes of chords i and j overlap, one coordinate at a time (columns).
    lox, loy, hix, hiy = lo[:, 0].copy(), lo[:, 1].copy(), hi[:, 0].copy(), hi[:, 1].copy()
    keep = (lox[i] <= hix[j]) & (lox[j] <= hix[i])
    keep &= loy[i] <= hiy[j]
    keep &= loy[j] <= hiy[i]
    i, j = i[keep], j[keep]
    order = np.lexsort((j, i))
    return i[order], j[order]


@functools.lru_cache(maxsize=256)
def _triu(n: int, k: int) -> tuple[IntArray, IntArray]:
    """``np.triu_indices(n, k)``, made once per size (read only)."""
    i, j = np.triu_indices(n, k)
    i.flags.writeable = False
    j.flags.writeable = False
    return i, j


@functools.lru_cache(maxsize=8)
def _block_offsets(size: int) -> tuple[IntArray, IntArray]:
    """Row and column of every entry of a ``size`` x ``size`` block, flat (read only)."""
    oi, oj = np.divmod(np.arange(size * size), size)
    oi.flags.writeable = False
    oj.flags.writeable = False
    return oi, oj


def self_crossing_params(a: ParamCurve, scale: float) -> list[float]:
    """Parameters where a curve crosses itself (both of each pair).

    Non-adjacent chords of a fine polyline that cross seed a refinement of
    ``a(s) = a(t)``, ``s < t`` (see :func:`curve_meetings`).
    """
    hits = curve_meetings([a], [(0, 0)], scale)[0]
    return [s for s, _ in hits] + [t for _, t in hits]


def _self_seeds(a: ParamCurve, scale: float) -> tuple[Array, Array]:
    """Starts ``(s, t)`` of the self-crossing refinement: crossing chords of a fine polyline."""
    none = np.zeros(0)
    ts, pts = _coarse(a, SELF_COARSE_ERROR * scale)
    p0, p1 = pts[:-1], pts[1:]
    m = len(p0)
    if m < 3:
        return none, none
    i, j = _chord_pairs(p0, p1, CHORD_BOX_SLACK * scale)
    i, j, u, v = _chord_crossings(p0, p1 - p0, i, j)
    if not len(i):
        return none, none
    return ts[i] + u * (ts[i + 1] - ts[i]), ts[j] + v * (ts[j + 1] - ts[j])


def _chord_crossings(
    p0: Array, d: Array, i: IntArray, j: IntArray
) -> tuple[IntArray, IntArray, Array, Array]:
    """The pairs of chords ``(i, j)`` (from ``p0``, along ``d``) that cross, and where.

    Returns the crossing pairs and, for each, the fraction along chord ``i`` and
    along chord ``j`` (both in [0, 1]); parallel chords do not cross.
    """
    r, q = d[i], d[j]
    w = p0[j] - p0[i]
    den = r[:, 0] * q[:, 1] - r[:, 1] * q[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (w[:, 0] * q[:, 1] - w[:, 1] * q[:, 0]) / den
        v = (w[:, 0] * r[:, 1] - w[:, 1] * r[:, 0]) / den
    hit = (den != 0) & (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)
    return i[hit], j[hit], u[hit], v[hit]


def _all_self_seeds(curves: Sequence[ParamCurve], scale: float) -> list[tuple[Array, Array]]:
    """:func:`_self_seeds` of many curves, in one array pass for all of them.

    The curves' fine polylines are laid end to end, each cut into its own
    blocks of CHORD_BLOCK chords, and the chord pairs of each curve found as
    :func:`_chord_pairs` finds them (blocks paired only within a curve); the
    crossings are then tested for all pairs together. The same pairs, in the
    same order, and the same float operations element by element: the same
    seeds as each curve alone.
    """
    none = np.zeros(0)
    out: list[tuple[Array, Array]] = [(none, none)] * len(curves)
    polys = [_coarse(c, SELF_COARSE_ERROR * scale) for c in curves]
    use = [k for k, (_, pts) in enumerate(polys) if len(pts) - 1 >= 3]
    if not use:
        return out
    ts = np.concatenate([polys[k][0] for k in use])
    pts = np.concatenate([polys[k][1] for k in use])
    m = np.array([len(polys[k][1]) - 1 for k in use], dtype=np.intp)
    pt_at = np.cumsum(m + 1) - (m + 1)
    ch_at = np.cumsum(m) - m
    start, owner = _ragged(pt_at, m)  # each chord's first point, and its curve
    p0, p1 = pts[start], pts[start + 1]
    eps = CHORD_BOX_SLACK * scale
    lo = np.minimum(p0, p1) - eps
    hi = np.maximum(p0, p1) + eps
    size = CHORD_BLOCK
    n_blocks = -(-m // size)
    local, block_owner = _ragged(np.zeros(len(m), dtype=np.intp), n_blocks)
    starts = ch_at[block_owner] + local * size
    blo = np.minimum.reduceat(lo, starts, axis=0)
    bhi = np.maximum.reduceat(hi, starts, axis=0)
    block_at = np.cumsum(n_blocks) - n_blocks
    tri = [_triu(int(nb), 0) for nb in n_blocks.tolist()]
    bi = np.concatenate([b0 + t[0] for b0, t in zip(block_at.tolist(), tri)])
    bj = np.concatenate([b0 + t[1] for b0, t in zip(block_at.tolist(), tri)])
    near = np.all((blo[bi] <= bhi[bj]) & (blo[bj] <= bhi[bi]), axis=1)
    bi, bj = bi[near], bj[near]
    oi, oj = _block_offsets(size)
    i = (starts[bi][:, None] + oi[None]).ravel()
    j = (starts[bj][:, None] + oj[None]).ravel()
    end = (ch_at + m)[block_owner[bi]]
    keep = (j < np.repeat(end, size * size)) & (j >= i + 2)
    i, j = i[keep], j[keep]
    lox, loy, hix, hiy = lo[:, 0].copy(), lo[:, 1].copy(), hi[:, 0].copy(), hi[:, 1].copy()
    keep = (lox[i] <= hix[j]) & (lox[j] <= hix[i])
    keep &= loy[i] <= hiy[j]
    keep &= loy[j] <= hiy[i]
    i, j = i[keep], j[keep]
    order = np.lexsort((j, i))
    i, j = i[order], j[order]
    i, j, u, v = _chord_crossings(p0, p1 - p0, i, j)  # as _self_seeds tests them
    if not len(i):
        return out
    si, sj = start[i], start[j]
    s_all = ts[si] + u * (ts[si + 1] - ts[si])
    t_all = ts[sj] + v * (ts[sj + 1] - ts[sj])
    cuts = np.searchsorted(owner[i], np.arange(len(use) + 1)).tolist()
    for n, k in enumerate(use):
        if cuts[n + 1] > cuts[n]:
            out[k] = (s_all[cuts[n] : cuts[n + 1]], t_all[cuts[n] : cuts[n + 1]])
    return out


def _coarse(curve: Curve, max_error: float) -> tuple[Array, Array]:
    """Samples and points of a curve for the meeting search (cached on ParamCurves)."""
    return curve.coarse(max_error)


def _refine_meetings(
    batch: CurveBatch,
    ia: IntArray,
    ib: IntArray,
    s: Array,
    t: Array,
    group: IntArray,
    iters: int = REFINE_MEETING_ITERS,
) -> tuple[Array, Array]:
    """Levenberg-Marquardt on ``a(s) - b(t) = 0`` for starts of many curve pairs at once.

    Start ``k`` refines ``batch`` entries ``ia[k]`` and ``ib[k]`` (within both
    ranges); ``group`` (non-decreasing) numbers the pairs. Each group has its
    own extent and stops, as if refined alone, once every start of it has met
    (gap ~ 1e-14 of the extent) or stalled far from a meeting. Converges
    quadratically at a crossing and linearly at a tangency.
    """
    s, t = s.astype(float).copy(), t.astype(float).copy()
    n = len(s)
    lam = np.full(n, LM_DAMPING_START)
    lo_s, hi_s = batch.t0[ia], batch.t1[ia]
    lo_t, hi_t = batch.t0[ib], batch.t1[ib]
    both = np.concatenate([ia, ib])
    p, jac = batch.points_and_tangents(np.concatenate([s, t]), both)
    pa, pb, ja, jb = p[:n], p[n:], jac[:n], -jac[n:]
    # Each group's extent (as the ptp of its points over both curves).
    heads = np.flatnonzero(np.concatenate([[True], group[1:] != group[:-1]]))
    lo = np.minimum(np.minimum.reduceat(pa, heads, axis=0), np.minimum.reduceat(pb, heads, axis=0))
    hi = np.maximum(np.maximum.reduceat(pa, heads, axis=0), np.maximum.reduceat(pb, heads, axis=0))
    extent = ((hi - lo).max(axis=1) + 1.0) ** 2
    scale2 = extent[np.searchsorted(heads, np.arange(n), side="right") - 1]
    g = pa - pb
    err = np.einsum("ij,ij->i", g, g)
    history = [err]
    live = np.arange(n)  # the starts of the groups still refining
    for _ in range(iters):
        lv = lam[live]
        jal, jbl, gl = ja[live], jb[live], g[live]
        a11 = np.einsum("ij,ij->i", jal, jal)
        a22 = np.einsum("ij,ij->i", jbl, jbl)
        a12 = np.einsum("ij,ij->i", jal, jbl)
        r1 = np.einsum("ij,ij->i", jal, gl)
        r2 = np.einsum("ij,ij->i", jbl, gl)
        d11 = a11 + lv * (a11 + TINY)
        d22 = a22 + lv * (a22 + TINY)
        det = d11 * d22 - a12 * a12
        det = np.where(np.abs(det) > 0, det, TINY)
        ds = -(d22 * r1 - a12 * r2) / det
        dt = -(d11 * r2 - a12 * r1) / det
        ns = np.clip(s[live] + ds, lo_s[live], hi_s[live])
        nt = np.clip(t[live] + dt, lo_t[live], hi_t[live])
        # Points and tangents at the new parameters in one evaluation per family:
        # the tangents serve the next step wherever the new point is accepted.
        m = len(live)
        p, jac = batch.points_and_tangents(
            np.concatenate([ns, nt]), np.concatenate([ia[live], ib[live]])
        )
        ng = p[:m] - p[m:]
        nerr = np.einsum("ij,ij->i", ng, ng)
        better = nerr < err[live]
        s[live] = np.where(better, ns, s[live])
        t[live] = np.where(better, nt, t[live])
        ja[live] = np.where(better[:, None], jac[:m], jal)
        jb[live] = np.where(better[:, None], -jac[m:], jbl)
        g[live] = np.where(better[:, None], ng, gl)
        err = err.copy()
        err[live] = np.where(better, nerr, err[live])
        lam[live] = np.where(better, lv * 0.3, lv * 10.0)
        # A start far from a meeting (gap above 1e-7 of the scale, 100 times what a
        # meeting may keep) that gained less than 1e-4 of its squared gap in the last
        # STALL_STEPS steps would need thousands more to meet: it has stalled
        # (typically pinned at a curve's end beside the other curve).
        history.append(err)
        el, sl = err[live], scale2[live]
        stalled = np.zeros(m, dtype=bool)
        if len(history) > STALL_STEPS:
            old = history[-1 - STALL_STEPS][live]
            stalled = (el > STALL_GAP2 * sl) & (el > (1.0 - STALL_GAIN) * old)
        # A group stops once every start of it has met (gap ~ 1e-14) or stalled.
        finished = (el < REFINED_GAP2 * sl) | (lam[live] > LM_DAMPING_STALL) | stalled
        gl_ = group[live]
        starts = np.flatnonzero(np.concatenate([[True], gl_[1:] != gl_[:-1]]))
        done = np.logical_and.reduceat(finished, starts)
        if done.all():
            break
        if done.any():
            live = live[np.repeat(~done, np.diff(np.append(starts, m)))]
    return s, t


def _roots_and_minima(
    g: Callable[[Array, IntArray], Array],
    brackets: Sequence[tuple[Array, Array, Array, Array, IntArray]],
    lo_min: Array,
    hi_min: Array,
    idx_min: IntArray,
    tol: float,
) -> tuple[tuple[Array, IntArray] | None, tuple[Array, IntArray] | None]:
    """Roots of ``g(t, idx)`` in sign-change brackets and its near-zero local minima, together.

    The roots by Illinois false position (up to ROOT_ITERS steps, each bracket
    frozen once it is narrower than ROOT_PARAM_TOL or hits a zero), the minima
    of ``|g|`` by TOUCH_SEARCH_ITERS multi-section steps on ``[lo_min,
    hi_min]`` (SECTIONS points each, keeping the two sub-intervals beside the
    smallest: ``8**-12``, finer than 40 golden-section steps), kept where
    ``|g| <= tol``. Every step evaluates ``g`` once for all brackets and
    section points. Returns ``(t, idx)`` of the roots and of the minima kept,
    None where there are none.
    """
    if brackets:
        lo = np.concatenate([b[0] for b in brackets]).astype(float)
        hi = np.concatenate([b[1] for b in brackets]).astype(float)
        glo = np.concatenate([b[2] for b in brackets]).astype(float)
        ghi = np.concatenate([b[3] for b in brackets]).astype(float)
        ridx = np.concatenate([b[4] for b in brackets])
    else:
        lo = hi = glo = ghi = np.zeros(0)
        ridx = np.zeros(0, dtype=np.intp)
    n_r, n_m = len(lo), len(lo_min)
    if n_r == 0 and n_m == 0:
        return None, None
    side = np.zeros(n_r, dtype=int)
    done = np.zeros(n_r, dtype=bool)
    mlo, mhi = lo_min.astype(float).copy(), hi_min.astype(float).copy()
    frac = np.arange(1, SECTIONS + 1) / (SECTIONS + 1)
    rows = np.arange(n_m)
    idx_sections = np.repeat(idx_min, SECTIONS)  # the minimum each section point belongs to
    for step in range(max(ROOT_ITERS, TOUCH_SEARCH_ITERS)):
        # Each part stops once it is done: the roots when every bracket is frozen
        # (or after ROOT_ITERS), the minima after TOUCH_SEARCH_ITERS (the state of
        # a finished part never changes).
        rooting = n_r > 0 and step < ROOT_ITERS and not done.all()
        minimise = n_m > 0 and step < TOUCH_SEARCH_ITERS
        if not rooting and not minimise:
            break
        parts_t: list[Array] = []
        parts_i: list[IntArray] = []
        n_live = 0
        if rooting:
            den = ghi - glo
            t = np.where(
                den != 0, (lo * ghi - hi * glo) / np.where(den != 0, den, 1.0), 0.5 * (lo + hi)
            )
            t = np.clip(t, np.minimum(lo, hi), np.maximum(lo, hi))
            # Only the live brackets are evaluated (a frozen one ignores its value).
            live_at = np.flatnonzero(~done)
            n_live = len(live_at)
            parts_t.append(t[live_at])
            parts_i.append(ridx[live_at])
        if minimise:
            xs = mlo[:, None] + frac[None, :] * (mhi - mlo)[:, None]
            parts_t.append(xs.ravel())
            parts_i.append(idx_sections)
        if len(parts_t) == 1:
            gall = g(parts_t[0], parts_i[0])
        else:
            gall = g(np.concatenate(parts_t), np.concatenate(parts_i))
        if rooting:
            gt = glo.copy()
            gt[live_at] = gall[:n_live]
            same_lo = np.sign(gt) == np.sign(glo)
            live = ~done
            # Move the end on the side of the new point; halve the stale end's value (Illinois).
            nlo = np.where(same_lo, t, lo)
            nglo = np.where(same_lo, gt, glo)
            nhi = np.where(same_lo, hi, t)
            nghi = np.where(same_lo, ghi, gt)
            nghi = np.where(same_lo & (side == 1), 0.5 * nghi, nghi)
            nglo = np.where(~same_lo & (side == -1), 0.5 * nglo, nglo)
            lo = np.where(live, nlo, lo)
            hi = np.where(live, nhi, hi)
            glo = np.where(live, nglo, glo)
            ghi = np.where(live, nghi, ghi)
            side = np.where(live, np.where(same_lo, 1, -1), side)
            done |= (np.abs(hi - lo) < ROOT_PARAM_TOL) | (gt == 0)
            # A bracket whose curve is undefined at the new point (NaN) has no root
            # to find: it would only step NaN to the last iteration. It ends as NaN.
            lost = live & np.isnan(gt)
            if lost.any():
                lo[lost] = hi[lost] = np.nan
                done |= lost
        if minimise:
            # Keep the two sub-intervals beside the smallest |g| (8 times narrower).
            gm = gall[n_live:]
            j = np.argmin(np.abs(gm.reshape(n_m, SECTIONS)), axis=1)
            nlo = np.where(j > 0, xs[rows, np.maximum(j - 1, 0)], mlo)
            mhi = np.where(j < SECTIONS - 1, xs[rows, np.minimum(j + 1, SECTIONS - 1)], mhi)
            mlo = nlo
    roots = None
    if n_r:
        roots = (np.where(np.abs(glo) < np.abs(ghi), lo, hi), ridx)
    minima = None
    if n_m:
        best = 0.5 * (mlo + mhi)
        near = np.abs(g(best, idx_min)) <= tol
        minima = (best[near], idx_min[near])
    return roots, minima


def curve_arc_params(
    curves: Sequence[ParamCurve], arcs: Sequence[Arc], scale: float
) -> list[list[list[tuple[float, float]]]]:
    """Meeting points of several curves that are not circles with each of several arcs.

    ``g(s) = |a(s) - centre| - radius`` is exact, so crossings are its sign
    changes (refined by false position) and tangencies its near-zero local
    minima (refined by multi-section search); each is kept where it lies on
    the arc. All curves and arcs are refined in one loop: the curves' coarse
    samples are searched side by side (no bracket spans two curves), and
    every refinement step evaluates each family of curves once for all its
    brackets (:class:`~ftws.curves.CurveBatch`). Returns, per curve, the
    meetings ``(t_curve, t_arc)`` with each arc.
    """
    out: list[list[list[tuple[float, float]]]] = [[[] for _ in arcs] for _ in curves]
    for (k, i), hits in curve_arc_hits(curves, arcs, scale).items():
        out[k][i] = hits
    return out


def curve_arc_hits(
    curves: Sequence[ParamCurve], arcs: Sequence[Arc], scale: float
) -> dict[tuple[int, int], list[tuple[float, float]]]:
    """:func:`curve_arc_params` where there are meetings: ``{(curve, arc): [(t_curve, t_arc)]}``.

    The keys in increasing order (curve, then arc); a pair that does not
    meet has none.
    """
    out: dict[tuple[int, int], list[tuple[float, float]]] = {}
    if not arcs or not curves:
        return out
    batch = CurveBatch(curves)
    coarse = [_coarse(c, ARC_COARSE_ERROR * scale) for c in curves]
    ts = np.concatenate([c[0] for c in coarse])
    pts = np.concatenate([c[1] for c in coarse])
    owner = np.repeat(np.arange(len(curves)), [len(c[0]) for c in coarse])
    pair = owner[:-1] == owner[1:]  # samples k and k + 1 lie on one curve
    cen = np.array([arc.center for arc in arcs])
    rad = np.array([arc.radius for arc in arcs])
    # Signed distances of every sample to every circle, and their signs and sizes,
    # each made once (in place where it can: these arrays are samples x arcs).
    vals = pts[:, None, 0] - cen[None, :, 0]
    np.hypot(vals, pts[:, None, 1] - cen[None, :, 1], out=vals)
    vals -= rad
    sign = np.sign(vals)
    absv = np.abs(vals)
    on = MEETING_TOL * scale
    n_arcs = len(arcs)

    def g(t: Array, idx: IntArray) -> Array:
        # idx = curve * n_arcs + arc: the signed distance of that curve to that circle.
        arc = idx % n_arcs
        p = batch.points(t, idx // n_arcs)
        return np.hypot(p[:, 0] - cen[arc, 0], p[:, 1] - cen[arc, 1]) - rad[arc]

    found_t: list[Array] = []
    found_i: list[IntArray] = []
    found_c: list[IntArray] = []
    zero = absv <= on
    ki, ai = np.nonzero(zero)
    found_t.append(ts[ki])
    found_i.append(ai)
    found_c.append(owner[ki])
    # Brackets of sign changes for the root finder: (lo, hi, g(lo), g(hi), arc index).
    brackets: list[tuple[Array, Array, Array, Array, IntArray]] = []
    ki, ai = np.nonzero((sign[:-1] * sign[1:] < 0) & pair[:, None])
    if len(ki):
        brackets.append(
            (ts[ki], ts[ki + 1], vals[ki, ai], vals[ki + 1, ai], owner[ki] * n_arcs + ai)
        )
    # A sample on the circle (often the curve's end, where it meets the arc) hides
    # a crossing between it and its neighbour: sample such intervals finer, evenly
    # and ever closer (fourfold) to the sample on the circle (a crossing next to it,
    # closer than the even spacing, shows between two of those).
    ki, ai = np.nonzero((zero[:-1] ^ zero[1:]) & pair[:, None])
    if len(ki):
        frac = _zero_end_fractions(zero[ki, ai])
        tt = ts[ki, None] + frac * (ts[ki + 1] - ts[ki])[:, None]
        gv = g(tt.ravel(), np.repeat(owner[ki] * n_arcs + ai, tt.shape[1])).reshape(tt.shape)
        gv[:, 0], gv[:, -1] = vals[ki, ai], vals[ki + 1, ai]
        live = np.abs(gv) > on
        r, c = np.nonzero(live[:, :-1] & live[:, 1:] & (np.sign(gv[:, :-1]) != np.sign(gv[:, 1:])))
        if len(r):
            idx = owner[ki[r]] * n_arcs + ai[r]
            brackets.append((tt[r, c], tt[r, c + 1], gv[r, c], gv[r, c + 1], idx))
    # Near-zero local minima of |g| (tangencies) for the multi-section search.
    gk = np.zeros(0, dtype=np.intp)
    ga = np.zeros(0, dtype=np.intp)
    if len(ts) > 2:
        mid_ok = (
            (absv[1:-1] <= absv[:-2])
            & (absv[1:-1] <= absv[2:])
            & (sign[:-2] == sign[2:])
            & (absv[1:-1] < TOUCH_SEED_TOL * scale)
            & (pair[:-1] & pair[1:])[:, None]
        )
        gk, ga = np.nonzero(mid_ok)
        gk = gk + 1
    lo_k, hi_k = gk - 1, gk + 1
    # A curve's first or last sample nearest the circle, off it, with |g| growing
    # inwards: a tangency may lie between it and its neighbour (a corner trace
    # that starts on one circle and touches another right after).
    if len(ts) > 1:
        first = np.flatnonzero(np.r_[True, ~pair])  # each curve's first sample
        last = np.flatnonzero(np.r_[~pair, True])
        ends, nexts = np.r_[first, last], np.r_[first + 1, last - 1]
        inside = (nexts >= 0) & (nexts < len(ts))
        inside[inside] &= owner[nexts[inside]] == owner[ends[inside]]
        ends, nexts = ends[inside], nexts[inside]
        end_ok = (
            (absv[ends] <= absv[nexts])
            & (sign[ends] == sign[nexts])
            & ~zero[ends]
            & (absv[ends] < TOUCH_SEED_TOL * scale)
        )
        ek, ea = np.nonzero(end_ok)
        if len(ek):
            # Only where |g| falls as the curve leaves that end can it touch zero
            # before the neighbour: one probe next to the end keeps those.
            probe = ts[ends[ek]] + END_PROBE * (ts[nexts[ek]] - ts[ends[ek]])
            falls = np.abs(g(probe, owner[ends[ek]] * n_arcs + ea)) < absv[ends[ek], ea]
            ek, ea = ek[falls], ea[falls]
        if len(ek):
            e_lo = np.minimum(ends[ek], nexts[ek])
            e_hi = np.maximum(ends[ek], nexts[ek])
            lo_k, hi_k = np.r_[lo_k, e_lo], np.r_[hi_k, e_hi]
            gk, ga = np.r_[gk, ends[ek]], np.r_[ga, ea]
    roots, tangent = _roots_and_minima(g, brackets, ts[lo_k], ts[hi_k], owner[gk] * n_arcs + ga, on)
    for found in (roots, tangent):
        if found is not None:
            found_t.append(found[0])
            found_i.append(found[1] % n_arcs)
            found_c.append(found[1] // n_arcs)
    t_all = np.concatenate(found_t)
    i_all = np.concatenate(found_i)
    c_all = np.concatenate(found_c)
    if len(t_all) == 0:
        return out
    p_all = batch.points(t_all, c_all)
    for t, i, k, p in zip(t_all.tolist(), i_all.tolist(), c_all.tolist(), p_all.tolist()):
        arc = arcs[i]
        phi = math.atan2(p[1] - arc.center[1], p[0] - arc.center[0])
        # A curve often ends on an arc's end or passes through it (a T-junction):
        # accept angles a little past the ends, where rounding puts them.
        if not _on_arc(arc, phi, JUNCTION_TOL):
            continue
        hits = out.setdefault((k, i), [])
        if any(abs(t - s0) < HIT_PARAM_TOL for s0, _ in hits):
            continue
        hits.append((t, _to_param(arc, phi)))
    return {key: out[key] for key in sorted(out)}


def _zero_end_fractions(zero_at_start: npt.NDArray[np.bool_]) -> Array:
    """Where to sample an interval one of whose ends is on the circle, as fractions, (K, M).

    Evenly spaced (ZERO_END_SAMPLES inside), and at ``4**-k`` of the interval
    from the end on the circle (k = 2 .. ZERO_END_QUARTERINGS + 1, from below the
    even spacing down to about 1e-9), in increasing order: each row starts at 0
    and ends at 1.
    """
    return np.where(zero_at_start[:, None], _FROM_START[None], _FROM_END[None])


_FROM_START = np.unique(
    np.concatenate(
        [
            np.linspace(0.0, 1.0, ZERO_END_SAMPLES + 2),
            np.ldexp(1.0, -2 * np.arange(2, ZERO_END_QUARTERINGS + 2)),
        ]
    )
)
_FROM_END = 1.0 - _FROM_START[::-1]


def intersection_params(a: Curve, b: Curve, scale: float) -> list[tuple[float, float]]:
    """Parameters ``(ta, tb)`` at which curves ``a`` and ``b`` meet.

    Arcs meet in closed form; a curve that is not a circle meets an arc at the
    roots and near-zero minima of its exact signed distance to the circle,
    and another such curve where their coarse polylines come close, refined
    by least squares on both parameters.
    """
    if isinstance(a, Arc) and isinstance(b, Arc):
        return [(_to_param(a, s), _to_param(b, t)) for s, t in _arc_arc_params(a, b, scale)]
    if isinstance(a, ParamCurve) and isinstance(b, Arc):
        return curve_arc_params([a], [b], scale)[0][0]
    if isinstance(a, Arc) and isinstance(b, ParamCurve):
        return [(t, s) for s, t in curve_arc_params([b], [a], scale)[0][0]]
    assert isinstance(a, ParamCurve) and isinstance(b, ParamCurve)
    return curve_curve_params(a, b, scale)


def arc_meetings(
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
    i, j = _triu(n, 1)
    dx, dy = cx[j] - cx[i], cy[j] - cy[i]
    d = np.hypot(dx, dy)
    near = TANGENT_TOL * scale
    same = (d <= near) & (np.abs(r[i] - r[j]) <= near)
    meet = (~same) & (d > near) & (d <= r[i] + r[j] + near) & (d >= np.abs(r[i] - r[j]) - near)
    parent = list(range(n))

    def root(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    same_i, same_j = i[same].tolist(), j[same].tolist()
    for a, b in zip(same_i, same_j):
        parent[root(a)] = root(b)
    groups = {index[k]: root(k) for k in set(same_i) | set(same_j)}
    if same_i:
        # Arcs on one circle: each split where the other starts or ends, as
        # _arc_arc_params and _to_param do pair by pair (the same floats: Python's
        # % on floats is numpy's mod), for all pairs at once.
        si, sj = i[same], j[same]
        ends = np.concatenate([phi0[sj], phi0[sj] + span[sj], phi0[si], phi0[si] + span[si]])
        on = np.concatenate([si, si, sj, sj])  # the arc each end is tested on
        u = np.mod(ends - phi0[on], TWO_PI)
        hit = (u <= span[on] + ANGLE_TOL) | (u >= TWO_PI - ANGLE_TOL)
        t = ends[hit]
        pair_a = np.concatenate([si, si, si, si])[hit]
        pair_b = np.concatenate([sj, sj, sj, sj])[hit]
        for k, v in zip(
            np.concatenate([pair_a, pair_b]).tolist(),
            _to_params(np.concatenate([t, t]), np.concatenate([pair_a, pair_b]), phi0, span),
        ):
            cuts[index[k]].append(v)
    i, j, dx, dy, d = i[meet], j[meet], dx[meet], dy[meet], d[meet]
    if len(i) == 0:
        return groups
    along = (d * d + r[i] ** 2 - r[j] ** 2) / (2 * d)
    h = np.sqrt(np.maximum(r[i] ** 2 - along**2, 0.0))
    h = np.where(h <= near, 0.0, h)
    ux, uy = dx / d, dy / d
    for sign in (1.0, -1.0):
        keep = np.ones(len(i), dtype=bool) if sign > 0 else h > 0
        px = cx[i] + along * ux - sign * h * uy
        py = cy[i] + along * uy + sign * h * ux
        pa = arc_param(np.arctan2(py - cy[i], px - cx[i]), phi0[i], span[i])
        pb = arc_param(np.arctan2(py - cy[j], px - cx[j]), phi0[j], span[j])
        keep &= np.isfinite(pa) & np.isfinite(pb)
        for a, b, sa, sb in zip(
            i[keep].tolist(), j[keep].tolist(), pa[keep].tolist(), pb[keep].tolist()
        ):
            cuts[index[a]].append(sa)
            cuts[index[b]].append(sb)
    return groups


def arc_end_junctions(
    arcs: Sequence[Arc], scale: float, index: Sequence[int], cuts: list[list[float]]
) -> None:
    """Cut every arc where another arc ends on it (a T-junction), at that end's exact angle.

    An arc that starts or ends on another one usually crosses it there, and
    the closed-form meeting finds the point. Where the two are tangent at the
    junction (a face arc touching the circle of its own ``nJ = 0`` point: W0 of
    a nearly straight arm) that meeting is ill-conditioned, off by 1e-8 along
    the curves, and the arc through the junction is cut elsewhere than the
    arcs that end there: their pieces, which trace one path, then no longer
    match as duplicates and the path is counted twice. The end itself is
    exact, so it is added as a cut of the arc it lies on.
    """
    n = len(arcs)
    if n < 2:
        return
    cx = np.array([a.center[0] for a in arcs])
    cy = np.array([a.center[1] for a in arcs])
    r = np.array([a.radius for a in arcs])
    phi0 = np.array([a.phi0 for a in arcs])
    span = np.array([a.span for a in arcs])
    ends = np.concatenate([phi0, phi0 + span])
    ex = np.concatenate([cx, cx]) + np.concatenate([r, r]) * np.cos(ends)
    ey = np.concatenate([cy, cy]) + np.concatenate([r, r]) * np.sin(ends)
    owner = np.concatenate([np.arange(n), np.arange(n)])
    dx, dy = ex[None, :] - cx[:, None], ey[None, :] - cy[:, None]
    on = np.abs(np.hypot(dx, dy) - r[:, None]) <= MEETING_TOL * scale
    on &= owner[None, :] != np.arange(n)[:, None]
    k, e = np.nonzero(on)
    if len(k) == 0:
        return
    param = arc_param(np.arctan2(dy[k, e], dx[k, e]), phi0[k], span[k])
    keep = np.isfinite(param)
    for a, t in zip(k[keep].tolist(), param[keep].tolist()):
        cuts[index[a]].append(t)


def arc_param(phi: Array, phi0: Array | float, span: Array | float) -> Array:
    """Arc parameters of angles ``phi`` (NaN where the angle is off the arc), vectorised."""
    u = np.mod(phi - phi0, TWO_PI)
    before = u >= TWO_PI - ANGLE_TOL  # just before the start: the start itself
    u = np.where(before, 0.0, u)
    on = u <= span + ANGLE_TOL
    return np.where(on, phi0 + np.minimum(u, span), np.nan)
