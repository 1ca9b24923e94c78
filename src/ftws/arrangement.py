"""Generic arrangement geometry: where plane curves meet, and their split into pieces.

An *arrangement* is a set of plane curves cut at every point where two of
them meet (or one meets itself) into simple :class:`Piece` objects. The
curves are those of :mod:`ftws.curves` (re-exported here): circular
:class:`Arc` objects (intersected in closed form) and :class:`ParamCurve`
objects (a configuration function and a forward map, evaluated pointwise,
met at the roots of an exact signed distance or by least squares). It has
no kinematics and no robot: the candidate families that produce the curves
live in :mod:`ftws.boundaries`, so another arm can reuse everything here.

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
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from .angles import interval_offset
from .curves import Arc, ConfigFunction, Curve, ForwardMap, ParamCurve, Piece, restrict_curve
from .tolerances import (
    ANGLE_TOL,
    ARC_COARSE_ERROR,
    COPY_BISECT_STEPS,
    COPY_SAMPLES,
    COPY_TOL,
    CURVE_COARSE_ERROR,
    GOLDEN_RATIO_INV,
    HIT_PARAM_TOL,
    JUNCTION_TOL,
    LM_DAMPING_STALL,
    LM_DAMPING_START,
    MEETING_PARAM_TOL,
    MEETING_TOL,
    MERGE_TOL,
    REFINE_MEETING_ITERS,
    REFINED_GAP2,
    ROOT_ITERS,
    ROOT_PARAM_TOL,
    SAME_PIECE_ANGLE,
    SAME_PIECE_FRACTION,
    SELF_COARSE_ERROR,
    SELF_PARAM_GAP,
    TANGENT_TOL,
    TINY,
    TOUCH_SEARCH_ITERS,
    TOUCH_SEED_TOL,
    TWO_PI,
    ZERO_END_SAMPLES,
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

_PI = math.pi


def without_arc_copies(curves: list[Curve], scale: float) -> list[Curve]:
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
    near = COPY_TOL * scale
    slack = near / np.maximum(rad, near)

    def on_an_arc(pts: Array) -> npt.NDArray[np.bool_]:
        rel = pts[:, None, :] - cen[None]
        with np.errstate(invalid="ignore"):
            on_circle = np.abs(np.hypot(rel[..., 0], rel[..., 1]) - rad[None]) <= near
        ang = np.arctan2(rel[..., 1], rel[..., 0])
        on_arc = interval_offset(ang + slack[None], phi0[None]) <= span[None] + 2 * slack[None]
        return np.any(on_circle & on_arc, axis=1)

    out: list[Curve] = []
    for c in curves:
        if isinstance(c, Arc):
            out.append(c)
            continue
        ts = np.linspace(c.t0, c.t1, COPY_SAMPLES)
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
            for _ in range(COPY_BISECT_STEPS):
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
                out.append(restrict_curve(c, float(lo), float(hi)))
    return out


# --------------------------------------------------------------------------- meetings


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
    u = float(interval_offset(t, arc.phi0))
    return u <= arc.span + slack or u >= TWO_PI - slack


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
    below ``MEETING_TOL * scale`` is a meeting point.
    """
    coarse = CURVE_COARSE_ERROR * scale
    ta, pa = _coarse(a, coarse)
    tb, pb = _coarse(b, coarse)
    # Cheap rejection: bounding boxes apart.
    if (pa.min(0) > pb.max(0) + 2 * coarse).any() or (pb.min(0) > pa.max(0) + 2 * coarse).any():
        return []
    dist = _nearest_on_polyline(pa, pb)
    step = float(np.hypot(*np.diff(pa, axis=0).T).max()) if len(pa) > 1 else 0.0
    near = dist < 2 * coarse + 0.5 * step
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
    ok = np.hypot(gap[:, 0], gap[:, 1]) < MEETING_TOL * scale
    out: list[tuple[float, float]] = []
    for sv, tv in zip(s_[ok], t_[ok]):
        if not any(
            abs(sv - s0) < MEETING_PARAM_TOL and abs(tv - t0) < MEETING_PARAM_TOL for s0, t0 in out
        ):
            out.append((float(sv), float(tv)))
    return out


def _self_params(a: ParamCurve, scale: float) -> list[float]:
    """Parameters where a curve crosses itself (both of each pair).

    Non-adjacent chords of a fine polyline that cross seed a refinement of
    ``a(s) = a(t)``, ``s < t``.
    """
    ts, pts = _coarse(a, SELF_COARSE_ERROR * scale)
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
    ok = (np.hypot(gap[:, 0], gap[:, 1]) < MEETING_TOL * scale) & (np.abs(s_ - t_) > SELF_PARAM_GAP)
    return [float(v) for v in np.concatenate([s_[ok], t_[ok]])]


def _coarse(curve: Curve, max_error: float) -> tuple[Array, Array]:
    """Samples and points of a curve for the meeting search (cached on ParamCurves)."""
    return curve.coarse(max_error)


def _refine_meeting(
    a: Curve, b: Curve, s: Array, t: Array, iters: int = REFINE_MEETING_ITERS
) -> tuple[Array, Array]:
    """Levenberg-Marquardt on ``a(s) - b(t) = 0`` for a batch of starts, within both ranges.

    Converges quadratically at a crossing and linearly at a tangency.
    """
    s, t = s.astype(float).copy(), t.astype(float).copy()
    lam = np.full(len(s), LM_DAMPING_START)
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
        d11 = a11 + lam * (a11 + TINY)
        d22 = a22 + lam * (a22 + TINY)
        det = d11 * d22 - a12 * a12
        det = np.where(np.abs(det) > 0, det, TINY)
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
        if np.all((err < REFINED_GAP2 * scale2) | (lam > LM_DAMPING_STALL)):
            break
    return s, t


def _illinois(
    g: Callable[[Array, IntArray], Array],
    idx: IntArray,
    lo: Array,
    hi: Array,
    glo: Array,
    ghi: Array,
) -> Array:
    """Roots of ``g(t, idx)`` bracketed by ``[lo, hi]`` (Illinois false position, batched)."""
    lo, hi, glo, ghi = lo.copy(), hi.copy(), glo.copy(), ghi.copy()
    side = np.zeros(len(lo), dtype=int)
    for _ in range(ROOT_ITERS):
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
        if np.all((np.abs(hi - lo) < ROOT_PARAM_TOL) | (gt == 0)):
            break
    return np.where(np.abs(glo) < np.abs(ghi), lo, hi)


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
    ts, pts = _coarse(a, ARC_COARSE_ERROR * scale)
    cen = np.array([arc.center for arc in arcs])
    rad = np.array([arc.radius for arc in arcs])
    vals = np.hypot(pts[:, None, 0] - cen[None, :, 0], pts[:, None, 1] - cen[None, :, 1]) - rad
    on = MEETING_TOL * scale

    def g(t: Array, idx: IntArray) -> Array:
        p = a.point(t)
        return np.hypot(p[:, 0] - cen[idx, 0], p[:, 1] - cen[idx, 1]) - rad[idx]

    found_t: list[Array] = []
    found_i: list[IntArray] = []
    ki, ai = np.nonzero(np.abs(vals) <= on)
    found_t.append(ts[ki])
    found_i.append(ai)
    ki, ai = np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
    if len(ki):
        found_t.append(_illinois(g, ai, ts[ki], ts[ki + 1], vals[ki, ai], vals[ki + 1, ai]))
        found_i.append(ai)
    # A sample on the circle (often the curve's end, where it meets the arc) hides
    # a crossing between it and its neighbour: sample such intervals finer.
    zero = np.abs(vals) <= on
    ki, ai = np.nonzero(zero[:-1] ^ zero[1:])
    if len(ki):
        frac = np.linspace(0.0, 1.0, ZERO_END_SAMPLES + 2)
        tt = ts[ki, None] + frac[None] * (ts[ki + 1] - ts[ki])[:, None]
        gv = g(tt.ravel(), np.repeat(ai, len(frac))).reshape(tt.shape)
        gv[:, 0], gv[:, -1] = vals[ki, ai], vals[ki + 1, ai]
        live = np.abs(gv) > on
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
            & (absv[1:-1] < TOUCH_SEED_TOL * scale)
        )
        ki, ai = np.nonzero(mid_ok)
        ki = ki + 1
        if len(ki):
            lo, hi = ts[ki - 1].copy(), ts[ki + 1].copy()
            ratio = GOLDEN_RATIO_INV
            for _ in range(TOUCH_SEARCH_ITERS):
                x1 = hi - ratio * (hi - lo)
                x2 = lo + ratio * (hi - lo)
                keep_left = np.abs(g(x1, ai)) < np.abs(g(x2, ai))
                hi = np.where(keep_left, x2, hi)
                lo = np.where(keep_left, lo, x1)
            best = 0.5 * (lo + hi)
            near = np.abs(g(best, ai)) <= on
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
        if not _on_arc(arc, phi, JUNCTION_TOL):
            continue
        hits = out[int(i)]
        if any(abs(t - s0) < HIT_PARAM_TOL for s0, _ in hits):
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
    arcs = [c for c in curves if isinstance(c, Arc)]
    coincident = _arc_meetings(arcs, scale, arc_idx, cuts)
    _arc_end_junctions(arcs, scale, arc_idx, cuts)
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
    for grouped in members.values():
        angles = np.concatenate([np.array(cuts[k]) for k in grouped])
        for k in grouped:
            arc = curves[k]
            assert isinstance(arc, Arc)
            mapped = _arc_param(
                angles, np.full_like(angles, arc.phi0), np.full_like(angles, arc.span)
            )
            cuts[k].extend(float(v) for v in mapped[np.isfinite(mapped)])
    pieces: list[Piece] = []
    kept: dict[int, list[tuple[float, float, float, float, float]]] = {}
    same_circle = TANGENT_TOL * scale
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
                if any(_same_arc_piece(me, other, same_circle) for other in seen):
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
    near = TANGENT_TOL * scale
    same = (d <= near) & (np.abs(r[i] - r[j]) <= near)
    meet = (~same) & (d > near) & (d <= r[i] + r[j] + near) & (d >= np.abs(r[i] - r[j]) - near)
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
    h = np.where(h <= near, 0.0, h)
    ux, uy = dx / d, dy / d
    for sign in (1.0, -1.0):
        keep = np.ones(len(i), dtype=bool) if sign > 0 else h > 0
        px = cx[i] + along * ux - sign * h * uy
        py = cy[i] + along * uy + sign * h * ux
        pa = _arc_param(np.arctan2(py - cy[i], px - cx[i]), phi0[i], span[i])
        pb = _arc_param(np.arctan2(py - cy[j], px - cx[j]), phi0[j], span[j])
        keep &= np.isfinite(pa) & np.isfinite(pb)
        for a, b, sa, sb in zip(i[keep], j[keep], pa[keep], pb[keep]):
            cuts[index[a]].append(float(sa))
            cuts[index[b]].append(float(sb))
    return groups


def _arc_end_junctions(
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
    param = _arc_param(np.arctan2(dy[k, e], dx[k, e]), phi0[k], span[k])
    for a, t in zip(k.tolist(), param.tolist()):
        if math.isfinite(t):
            cuts[index[a]].append(t)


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
    same_circle: float,
) -> bool:
    """Whether two arc pieces (centre, radius, mid angle, span) are one piece of one circle.

    Their middles and spans must agree within ``SAME_PIECE_ANGLE`` and within a
    fraction of the shorter span: two pieces side by side differ by a whole
    span, which for pieces shorter than the angle (a 6e-8 rad piece next to a
    4e-8 one, WF rebuilt from W0's pieces) is below it.
    """
    if any(abs(a[k] - b[k]) > same_circle for k in range(3)):
        return False
    tol = min(SAME_PIECE_ANGLE, SAME_PIECE_FRACTION * min(a[4], b[4]))
    dmid = abs((a[3] - b[3] + math.pi) % TWO_PI - math.pi)
    return dmid < tol and abs(a[4] - b[4]) < tol
