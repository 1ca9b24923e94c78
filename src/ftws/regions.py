"""From candidate boundaries to exact regions: classify pieces, integrate areas, build polygons.

The paper's Section III-D: the candidates are split at their intersections
into simple pieces; each piece is tested with two points just off its middle,
one on each side; a piece whose two sides disagree is part of the true
boundary, with the region on the side that passed. The area then follows
exactly from Green's theorem summed over the oriented true boundary pieces
(arcs in closed form), and the shapely geometry from the faces that those
pieces enclose, each face kept or dropped by the exact membership test at
an interior point.

Nothing here knows a robot: the membership test comes in as a function, so
the same code assembles any region of any arrangement. An annulus from its
two circles:

>>> from ftws.curves import Arc
>>> circles = [Arc.from_circle((0.0, 0.0), r, 0.0, 2 * np.pi) for r in (1.0, 2.0)]
>>> def ring(p):
...     return (np.hypot(p[:, 0], p[:, 1]) >= 1.0) & (np.hypot(p[:, 0], p[:, 1]) <= 2.0)
>>> region = build_region("ring", circles, ring, scale=2.0, max_error=1e-3)
>>> round(region.area / np.pi, 12), region.components, region.exact_area
(3.0, 1, True)
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt
import shapely

from .angles import interval_offset
from .arrangement import Arc, Curve, ParamCurve, Piece, restrict_curve, split_into_pieces
from .batches import arc_polylines, param_points_and_tangents, pieces_green, sample_many
from .tolerances import (
    AREA_ROUNDING,
    BISECT_STEPS,
    CHECK_SAMPLES,
    CLOSED_TOL,
    DENSE_PAIRS,
    DUPLICATE_TOL,
    EPS_FRACTION,
    EPS_MAX,
    EPS_MIN,
    FACE_CLEARANCE,
    REFINE_STEPS,
    SIDE_POLYLINE_ERROR,
    SNAP_TOL,
    TANGENT_TOL,
    TWO_PI,
)

__all__ = ["BoundaryPiece", "Region", "build_region", "interior_points", "restrict_curve"]

Array = npt.NDArray[np.float64]
Membership = Callable[[Array], npt.NDArray[np.bool_]]

# Numbers the regions built without a key, so that each gets its own.
_UNKEYED = itertools.count()


@dataclass(frozen=True, eq=False)
class BoundaryPiece:
    """A piece of the true boundary of a region.

    ``orientation`` is +1 when the region lies to the left of the piece
    traversed with increasing parameter, -1 when it lies to the right.
    """

    piece: Piece
    orientation: int

    @property
    def family(self) -> str:
        """Candidate case the piece comes from (for example ``"W3:q3=a,nJ3=0"``)."""
        return self.piece.family

    @property
    def curve(self) -> Curve:
        """The candidate curve the piece lies on."""
        return self.piece.curve

    def polyline(self, max_error: float) -> Array:
        """Points along the piece with the region on the left, shape (M, 2)."""
        pts = self.piece.polyline(max_error)
        return pts if self.orientation > 0 else pts[::-1]

    def joints(self, n: int = 2) -> Array:
        """Configurations (radians) that trace the piece, shape (n, 3)."""
        return self.piece.joints(n)


@dataclass(frozen=True, eq=False)
class Region:
    """One computed region: exact area, polygon, pieces and the curves they came from.

    ``key`` is stable and hashable: the inputs the region depends on (for the
    regions of :func:`ftws.compute`, exactly the engine cache's key, see
    :func:`ftws.workspace.region_key`). Two regions with equal keys are the same
    region, so a layer above (the GUI's drawing cache) may cache data derived
    from a region on ``region.key``; a region built without a key gets a unique
    one.
    """

    name: str
    area: float
    geometry: shapely.Geometry
    components: int
    boundary: tuple[BoundaryPiece, ...]
    candidates: tuple[Curve, ...]
    n_pieces: int
    max_error: float
    #: False where the area comes from the finest polygon (within perimeter *
    #: max_error) because the piece tests and the enclosed faces disagreed.
    exact_area: bool = True
    #: The inputs the region depends on (see the class notes).
    key: Hashable = None


def _curve_distances(
    curves: Sequence[Curve], scale: float, within: float
) -> Callable[[Array], Array]:
    """Distance from points to each curve, (N, 2) to (N, C), as a function of the points.

    Arcs exactly, the others by their polylines (within SIDE_POLYLINE_ERROR).
    Distances beyond ``within`` (finite) may come back as infinity (the circle
    of an arc, or the segments of another curve's polyline, are farther). What
    depends on the curves alone (the arcs' arrays and distinct centres,
    the polylines' segment grid) is made once, for calls on many point sets
    (the bisection steps of :func:`split_where_tests_change`).
    """
    arcs = [k for k, c in enumerate(curves) if isinstance(c, Arc)]
    arc_list = [c for c in curves if isinstance(c, Arc)]  # in the order of arcs
    cen = np.array([a.center for a in arc_list]).reshape(-1, 2)
    rad = np.array([a.radius for a in arc_list])
    phi0 = np.array([a.phi0 for a in arc_list])
    span = np.array([a.span for a in arc_list])
    # Each point's distance from each distinct centre once (arcs of one family
    # share theirs exactly): the same floats as from each arc's own centre.
    index: dict[tuple[float, float], int] = {}
    centre_of = [index.setdefault(c, len(index)) for c in map(tuple, cen.tolist())]
    ucen = np.array(list(index)).reshape(-1, 2)
    others = [k for k, c in enumerate(curves) if not isinstance(c, Arc)]
    polys = [curves[k].coarse(SIDE_POLYLINE_ERROR * scale)[1] for k in others]
    polylines = _polyline_distances(polys, within) if others else None

    def distances(points: Array) -> Array:
        out = np.empty((len(points), len(curves)))
        if arcs:
            rho = np.hypot(
                points[:, 0, None] - ucen[None, :, 0], points[:, 1, None] - ucen[None, :, 1]
            )
            radial = np.abs(rho[:, centre_of] - rad[None])
            # No point of an arc is nearer than its circle: only the pairs within
            # reach of the circle are measured (the angle, the ends), the others
            # stay far.
            pi, ai = np.nonzero(radial <= within)
            near = np.full(radial.shape, np.inf)
            if len(pi):
                d = points[pi] - cen[ai]
                on = interval_offset(np.arctan2(d[:, 1], d[:, 0]), phi0[ai]) <= span[ai]
                ends = []
                for t in (phi0[ai], phi0[ai] + span[ai]):
                    ex = points[pi, 0] - (cen[ai, 0] + rad[ai] * np.cos(t))
                    ey = points[pi, 1] - (cen[ai, 1] + rad[ai] * np.sin(t))
                    ends.append(np.hypot(ex, ey))
                near[pi, ai] = np.where(on, radial[pi, ai], np.minimum(ends[0], ends[1]))
            out[:, arcs] = near
        if polylines is not None:
            out[:, others] = polylines(points)
        return out

    return distances


def _polyline_distances(polys: Sequence[Array], within: float) -> Callable[[Array], Array]:
    """Distance from points to each polyline, (N, 2) to (N, P); beyond ``within`` maybe infinity.

    ``within`` is finite.
    Only the segments whose box, grown by ``within``, holds the point are
    measured (found through a grid of cells as large as the largest grown
    box, made once: a segment lies in at most 2 x 2 cells, a point in one),
    each with GEOS's point-to-segment distance (the floats of
    ``shapely.distance``); a polyline's distance is the least over its
    segments, and every segment nearer than ``within`` is measured.
    """
    # The polylines with segments; one with a vertex that is not finite has no
    # box (shapely's distance was not asked for it): it stays far.
    used = [k for k, p in enumerate(polys) if len(p) > 1 and np.isfinite(p).all()]
    if not used:
        return lambda points: np.full((len(points), len(polys)), np.inf)
    sizes = np.array([len(polys[k]) - 1 for k in used], dtype=np.intp)
    verts = np.concatenate([polys[k] for k in used])
    last = np.cumsum(sizes + 1) - 1
    start = np.ones(len(verts), dtype=bool)
    start[last] = False  # segment k runs from vertex k to k + 1 within one polyline
    a = verts[start]
    b = verts[np.flatnonzero(start) + 1]
    owner = np.repeat(np.array(used, dtype=np.intp), sizes)
    lo = np.minimum(a, b) - within
    hi = np.maximum(a, b) + within
    origin = lo.min(axis=0)
    cell = float((hi - lo).max())
    if not (cell > 0 and np.isfinite(cell)):
        cell = 1.0
    c0 = np.floor((lo - origin) / cell).astype(np.intp)
    c1 = np.floor((hi - origin) / cell).astype(np.intp)
    rows = int(c1[:, 1].max()) + 2
    # Each segment in the cells its grown box touches (at most 2 x 2).
    keys = []
    segs = []
    for dx in (0, 1):
        for dy in (0, 1):
            ok = (c0[:, 0] + dx <= c1[:, 0]) & (c0[:, 1] + dy <= c1[:, 1])
            keys.append((c0[ok, 0] + dx) * rows + (c0[ok, 1] + dy))
            segs.append(np.flatnonzero(ok))
    key = np.concatenate(keys)
    seg = np.concatenate(segs)
    order = np.argsort(key, kind="stable")
    key, seg = key[order], seg[order]
    top = [float(c1[:, 0].max()) + 1, rows - 1]

    def distances(points: Array) -> Array:
        near = np.full((len(points), len(polys)), np.inf)
        if len(points) == 0:
            return near
        with np.errstate(invalid="ignore"):  # a point that is not finite is in no cell
            pc = np.floor((points - origin) / cell)
            inside = np.all((pc >= 0) & (pc < top), axis=1)
            pk = np.where(inside, pc[:, 0] * rows + pc[:, 1], -1).astype(np.intp)
        first = np.searchsorted(key, pk, side="left")
        count = np.searchsorted(key, pk, side="right") - first
        count[~inside] = 0
        total = int(count.sum())
        if total == 0:
            return near
        pi = np.repeat(np.arange(len(points)), count)
        # The segments of each point's cell: runs first[k] .. first[k] + count[k] of seg.
        run = np.arange(total) - np.repeat(np.cumsum(count) - count, count)
        si = seg[run + np.repeat(first, count)]
        p = points[pi]
        held = np.all((p >= lo[si]) & (p <= hi[si]), axis=1)
        pi, si, p = pi[held], si[held], p[held]
        d = _point_segment_distance(p, a[si], b[si])
        np.minimum.at(near, (pi, owner[si]), d)
        return near

    return distances


def _point_segment_distance(p: Array, a: Array, b: Array) -> Array:
    """Distance from points ``p`` to segments ``a b``, shape (N,), as GEOS computes it.

    GEOS's ``Distance::pointToSegment``, operation for operation: the
    projection ``r`` onto the segment; an end's distance where ``r`` falls
    outside (0, 1) or the segment is a point, else ``|s| sqrt(len2)``.
    """
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    len2 = abx * abx + aby * aby
    pax, pay = p[:, 0] - a[:, 0], p[:, 1] - a[:, 1]
    point = len2 == 0
    safe = np.where(point, 1.0, len2)
    r = (pax * abx + pay * aby) / safe
    s = ((a[:, 1] - p[:, 1]) * abx - (a[:, 0] - p[:, 0]) * aby) / safe
    to_a = np.sqrt(pax * pax + pay * pay)
    pbx, pby = p[:, 0] - b[:, 0], p[:, 1] - b[:, 1]
    to_b = np.sqrt(pbx * pbx + pby * pby)
    inner = np.abs(s) * np.sqrt(safe)
    return np.where(point | (r <= 0.0), to_a, np.where(r >= 1.0, to_b, inner))


def _side_tests(
    curves_of: Sequence[Curve],
    t: Array,
    curves: Sequence[Curve],
    membership: Membership,
    scale: float,
    distances: Callable[[Array], Array] | None = None,
) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.bool_], Array]:
    """Membership just left and right of ``curves_of[k]`` at parameter ``t[k]``.

    The offset is a fraction of the distance to the nearest other curve,
    clipped to ``[EPS_MIN, EPS_MAX] * scale``. Returns ``(in_left, in_right,
    tangent_norm)``. ``distances`` is :func:`_side_distances` of ``curves``
    where made already.
    """
    n = len(t)
    mid = np.empty((n, 2))
    tan = np.empty((n, 2))
    is_arc = np.array([isinstance(c, Arc) for c in curves_of], dtype=bool)
    if is_arc.any():
        arcs = [c for c in curves_of if isinstance(c, Arc)]
        cen = np.array([a.center for a in arcs])
        rad = np.array([a.radius for a in arcs])[:, None]
        e = np.stack([np.cos(t[is_arc]), np.sin(t[is_arc])], axis=-1)
        mid[is_arc] = cen + rad * e
        tan[is_arc] = rad * np.stack([-e[:, 1], e[:, 0]], axis=-1)
    others = np.flatnonzero(~is_arc)
    if len(others):
        mid[others], tan[others] = param_points_and_tangents(
            [_param(curves_of[k]) for k in others.tolist()], t[others]
        )
    norm = np.hypot(tan[:, 0], tan[:, 1])
    normal = np.stack([-tan[:, 1], tan[:, 0]], axis=-1) / np.where(norm > 0, norm, 1.0)[:, None]
    if distances is None:
        distances = _side_distances(curves, scale)
    dist = distances(mid)
    # The piece's own curve, and any lying on top of it: closer than the smallest
    # offset allows to stay on this side of (EPS_MIN / EPS_FRACTION), the two are
    # one boundary (nearly coincident circles from limits 1e-7 degrees apart).
    dist[dist < EPS_MIN * scale / EPS_FRACTION] = np.inf
    # Circles the splitter groups as one (centres and radii within TANGENT_TOL)
    # are one boundary too, however far apart their rounding puts them.
    col = [k for k, c in enumerate(curves) if isinstance(c, Arc)]
    if col and is_arc.any():
        near = TANGENT_TOL * scale
        own = np.flatnonzero(is_arc)
        own_arcs = [c for c in curves_of if isinstance(c, Arc)]  # in the order of own
        col_arcs = [c for c in curves if isinstance(c, Arc)]  # in the order of col
        oc = np.array([a.center for a in own_arcs])
        orad = np.array([a.radius for a in own_arcs])
        cc = np.array([a.center for a in col_arcs])
        crad = np.array([a.radius for a in col_arcs])
        d = np.hypot(oc[:, None, 0] - cc[None, :, 0], oc[:, None, 1] - cc[None, :, 1])
        same = (d <= near) & (np.abs(orad[:, None] - crad[None, :]) <= near)
        cols = np.array(col, dtype=np.intp)
        sub = dist[np.ix_(own, cols)]
        sub[same] = np.inf
        dist[np.ix_(own, cols)] = sub
    nearest = dist.min(axis=1) if dist.shape[1] else np.full(n, np.inf)
    eps = np.clip(EPS_FRACTION * nearest, EPS_MIN * scale, EPS_MAX * scale)
    inside = membership(np.concatenate([mid + eps[:, None] * normal, mid - eps[:, None] * normal]))
    return inside[:n], inside[n:], norm


def _side_distances(curves: Sequence[Curve], scale: float) -> Callable[[Array], Array]:
    """The distances :func:`_side_tests` takes its offsets from, as a function of the points.

    Only distances below EPS_MAX / EPS_FRACTION change an offset (it is clipped).
    """
    return _curve_distances(curves, scale, 2.0 * EPS_MAX * scale / EPS_FRACTION)


def _param(curve: Curve) -> ParamCurve:
    """A curve known not to be an arc, as a ParamCurve (for the type checker)."""
    assert isinstance(curve, ParamCurve)
    return curve


def classify_pieces(
    pieces: Sequence[Piece],
    curves: Sequence[Curve],
    membership: Membership,
    scale: float,
) -> list[BoundaryPiece]:
    """Keep the pieces whose two sides disagree, oriented with the region on the left."""
    return _classified(pieces, curves, membership, scale)[0]


def _classified(
    pieces: Sequence[Piece],
    curves: Sequence[Curve],
    membership: Membership,
    scale: float,
) -> tuple[list[BoundaryPiece], Array]:
    """:func:`classify_pieces` and the kept pieces' :func:`_oriented_points`."""
    if not pieces:
        return [], np.empty((0, 3, 2))
    t = np.array([p.midpoint_param() for p in pieces])
    in_left, in_right, norm = _side_tests([p.curve for p in pieces], t, curves, membership, scale)
    kept = [
        BoundaryPiece(p, 1 if in_left[k] else -1)
        for k, p in enumerate(pieces)
        if in_left[k] != in_right[k] and norm[k] > 0
    ]
    return _without_duplicates(kept, DUPLICATE_TOL * scale)


def _oriented_points(boundary: Sequence[BoundaryPiece]) -> Array:
    """Start, middle and end of each piece in its oriented direction, shape (N, 3, 2)."""
    ta = np.array([bp.piece.ta for bp in boundary])
    tb = np.array([bp.piece.tb for bp in boundary])
    t = np.stack([ta, 0.5 * (ta + tb), tb], axis=1)
    out = np.empty((len(boundary), 3, 2))
    is_arc = np.array([isinstance(bp.piece.curve, Arc) for bp in boundary], dtype=bool)
    if is_arc.any():
        arcs = [bp.piece.curve for bp in boundary if isinstance(bp.piece.curve, Arc)]
        cen = np.array([a.center for a in arcs])[:, None, :]
        rad = np.array([a.radius for a in arcs])[:, None, None]
        ang = t[is_arc]
        out[is_arc] = cen + rad * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    others = np.flatnonzero(~is_arc)
    if len(others):
        owners = [_param(boundary[k].piece.curve) for k in others.tolist() for _ in range(3)]
        pts, _ = param_points_and_tangents(owners, t[others].ravel(), tangents=False)
        out[others] = pts.reshape(len(others), 3, 2)
    backward = np.array([bp.orientation < 0 for bp in boundary], dtype=bool)
    out[backward] = out[backward, ::-1]
    return out


def _without_duplicates(
    boundary: list[BoundaryPiece], tol: float
) -> tuple[list[BoundaryPiece], Array]:
    """Keep one of boundary pieces that trace the same path; drop pairs traced both ways.

    Two curves that nearly coincide over a stretch (circles touching at a
    tangency, a trace that retraces an arc) give two pieces there, each
    passing the two-sided test because the offset crosses both. Counted
    twice, they would add their strip twice to Green's area; traced in
    opposite directions they bound nothing. Returns the kept pieces and their
    :func:`_oriented_points`.
    """
    path = _oriented_points(boundary) if boundary else np.empty((0, 3, 2))
    if len(boundary) < 2:
        return boundary, path
    fwd = path.reshape(len(boundary), 6)
    back = path[:, ::-1].reshape(len(boundary), 6)
    same = _close_pairs(fwd, fwd, tol)
    reverse = _close_pairs(fwd, back, tol)
    drop: set[int] = set()
    for i, j in same:
        if i < j and i not in drop:
            drop.add(j)
    for i, j in reverse:
        if i != j and i not in drop and j not in drop:
            drop.update((i, j))
    for i, j in _covered_pairs(boundary, path, tol):
        if i not in drop and j not in drop:
            drop.add(j)
    if not drop:
        return boundary, path
    keep = [k for k in range(len(boundary)) if k not in drop]
    return [boundary[k] for k in keep], path[keep]


def _covered_pairs(
    boundary: Sequence[BoundaryPiece], path: Array, tol: float
) -> list[tuple[int, int]]:
    """Pairs ``(i, j)``: piece ``j`` runs along part of piece ``i``, the same way, within ``tol``.

    Where curves nearly coincide only over part of a piece, their cuts differ
    and the two pieces do not match end to end: W0 of L = [0.905, 0.698,
    1.127] with A2 ending 2.4e-4 rad past 0 has a face arc 4e-9 from another
    along 1.5e-4 of its 4.4e-4, and that stretch was counted twice (W0 4e-5
    too big). ``j``'s start, middle and end must lie on ``i`` within ``tol``
    and in ``i``'s direction; ``i`` is then kept, ``j`` dropped.
    """
    n = len(boundary)
    pmin, pmax = path.min(axis=1), path.max(axis=1)
    lo = pmin - tol
    hi = pmax + tol
    box_lo = np.empty((n, 2))
    box_hi = np.empty((n, 2))
    is_arc = np.array([isinstance(bp.piece.curve, Arc) for bp in boundary], dtype=bool)
    if is_arc.any():
        # Each half of an arc piece under half a turn lies within its sagitta of
        # its chord, in the box of the piece's three points; a longer piece
        # within its diameter of any of them.
        bulge = np.array(
            [
                _arc_bulge(bp.piece.curve.radius, (bp.piece.tb - bp.piece.ta) / 4.0)
                for bp in boundary
                if isinstance(bp.piece.curve, Arc)
            ]
        )[:, None]
        box_lo[is_arc] = lo[is_arc] - bulge
        box_hi[is_arc] = hi[is_arc] + bulge
    others = np.flatnonzero(~is_arc).tolist()
    if others:
        coarse = [SIDE_POLYLINE_ERROR * boundary[k].piece.curve.scale for k in others]
        for k, poly, err in zip(others, _piece_polylines(boundary, others, coarse), coarse):
            box_lo[k] = poly.min(axis=0) - err - tol
            box_hi[k] = poly.max(axis=0) + err + tol
    # inside[i, j]: piece j's three points (their box) lie in piece i's box (all pairs at once).
    inside = np.all((pmin[None] >= box_lo[:, None]) & (pmax[None] <= box_hi[:, None]), axis=2)
    np.fill_diagonal(inside, False)
    out: list[tuple[int, int]] = []
    # The arcs' candidates, all pairs together: each point on the circle within
    # tol, at an angle within tol of the piece, in the piece's direction.
    ai, aj = np.nonzero(inside & is_arc[:, None])
    if len(ai):
        rows = [boundary[i] for i in ai.tolist()]
        arcs = [_arc(bp.piece.curve) for bp in rows]
        cen = np.array([a.center for a in arcs])
        rad = np.array([a.radius for a in arcs])
        ta = np.array([bp.piece.ta for bp in rows])
        width = np.array([bp.piece.tb - bp.piece.ta for bp in rows])
        rel = path[aj] - cen[:, None, :]
        near = np.abs(np.hypot(rel[..., 0], rel[..., 1]) - rad[:, None]) <= tol
        u = interval_offset(np.arctan2(rel[..., 1], rel[..., 0]), ta[:, None])
        u = np.where(u > (math.pi + 0.5 * width)[:, None], u - TWO_PI, u)
        slack = (tol / rad)[:, None]
        near &= (u >= -slack) & (u <= width[:, None] + slack)
        forward = np.array([bp.orientation > 0 for bp in rows], dtype=bool)[:, None]
        along = np.where(forward, u, -u)
        ok = near.all(axis=1) & (along[:, 0] < along[:, 1]) & (along[:, 1] < along[:, 2])
        out += [(i, j) for i, j in zip(ai[ok].tolist(), aj[ok].tolist())]
    fine_of = np.flatnonzero(inside.any(axis=1) & ~is_arc).tolist()
    fine = _piece_polylines(boundary, fine_of, [0.25 * tol] * len(fine_of))
    for i, poly in zip(fine_of, fine):
        js = np.flatnonzero(inside[i])
        line = shapely.LineString(poly)  # in the piece's direction
        points = shapely.points(path[js].reshape(-1, 2))
        near = (shapely.distance(points, line) <= tol).reshape(len(js), 3).all(axis=1)
        along = shapely.line_locate_point(line, points).reshape(len(js), 3)
        forward = (along[:, 0] < along[:, 1]) & (along[:, 1] < along[:, 2])
        out += [(i, int(j)) for j in js[near & forward]]
    return sorted(out)


def _arc(curve: Curve) -> Arc:
    """A curve known to be an arc (for the type checker)."""
    assert isinstance(curve, Arc)
    return curve


def _arc_bulge(radius: float, quarter: float) -> float:
    """How far an arc piece of a quarter-span ``quarter`` strays from the box of its 3 points."""
    return radius * (1.0 - math.cos(quarter) if quarter < math.pi / 4 else 2.0)


def _piece_polylines(
    boundary: Sequence[BoundaryPiece], which: Sequence[int], max_error: Sequence[float]
) -> list[Array]:
    """``boundary[k].polyline(max_error[i])`` for ``k = which[i]``, the pieces sampled together.

    Each has the samples and points of its own :meth:`Piece.polyline`
    (:func:`~ftws.batches.sample_many` refines side by side,
    :func:`~ftws.batches.arc_polylines` samples arcs together; same floats).
    """
    out: dict[int, Array] = {}
    params = [i for i, k in enumerate(which) if not isinstance(boundary[k].piece.curve, Arc)]
    for err in sorted({max_error[i] for i in params}):
        group = [i for i in params if max_error[i] == err]
        pieces = [boundary[which[i]].piece for i in group]
        sampled, _ = sample_many(
            [_param(p.curve) for p in pieces], [p.ta for p in pieces], [p.tb for p in pieces], err
        )
        for i, (_, pts) in zip(group, sampled):
            out[i] = pts if boundary[which[i]].orientation > 0 else pts[::-1]
    arcs = [i for i, k in enumerate(which) if isinstance(boundary[k].piece.curve, Arc)]
    for err in sorted({max_error[i] for i in arcs}):
        group = [i for i in arcs if max_error[i] == err]
        lines = arc_polylines([boundary[which[i]].piece for i in group], err)
        for i, pts in zip(group, lines):
            out[i] = pts if boundary[which[i]].orientation > 0 else pts[::-1]
    return [out[i] for i in range(len(which))]


def _close_pairs(a: Array, b: Array, tol: float) -> list[tuple[int, int]]:
    """Index pairs ``(i, j)``, ``i != j``, with ``|a[i] - b[j]| <= tol`` (rows are points)."""
    if len(a) <= DENSE_PAIRS:
        d = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1))
        np.fill_diagonal(d, np.inf)
        return [(int(i), int(j)) for i, j in np.argwhere(d <= tol)]
    from scipy.spatial import cKDTree  # imported here: scipy.spatial is slow to load

    near = cKDTree(b).query_ball_point(a, tol)
    return [(i, int(j)) for i, js in enumerate(near) for j in js if j != i]


def split_where_tests_change(
    pieces: Sequence[Piece],
    curves: Sequence[Curve],
    membership: Membership,
    scale: float,
    samples: int = CHECK_SAMPLES,
) -> list[Piece]:
    """Split pieces whose two-sided test changes along them, where it changes.

    A piece should be simple: one verdict along its whole length. Where two
    nearly tangent curves meet, the splitter can miss the meeting point; the
    piece then changes from boundary to not-boundary part way. Each piece is
    tested at ``samples`` interior points; where consecutive verdicts differ,
    the change is located by bisection on the parameter (to
    ``2**-BISECT_STEPS`` of the gap) and the piece is cut there.
    """
    if not pieces:
        return []
    frac = (np.arange(samples) + 0.5) / samples
    ta = np.array([p.ta for p in pieces])
    tb = np.array([p.tb for p in pieces])
    t = (ta[:, None] + frac[None] * (tb - ta)[:, None]).ravel()
    owner = [p.curve for p in pieces for _ in range(samples)]
    distances = _side_distances(curves, scale)  # for every step below
    left, right, _ = _side_tests(owner, t, curves, membership, scale, distances)
    code = (left.astype(np.int8) * 2 + right.astype(np.int8)).reshape(len(pieces), samples)
    changes = np.argwhere(code[:, 1:] != code[:, :-1])
    if len(changes) == 0:
        return list(pieces)
    k_idx, s_idx = changes[:, 0], changes[:, 1]
    lo = ta[k_idx] + frac[s_idx] * (tb - ta)[k_idx]
    hi = ta[k_idx] + frac[s_idx + 1] * (tb - ta)[k_idx]
    code_lo = code[k_idx, s_idx]
    change_curves = [pieces[k].curve for k in k_idx]
    for _ in range(BISECT_STEPS):
        m = 0.5 * (lo + hi)
        left, right, _ = _side_tests(change_curves, m, curves, membership, scale, distances)
        same = (left.astype(np.int8) * 2 + right.astype(np.int8)) == code_lo
        lo = np.where(same, m, lo)
        hi = np.where(same, hi, m)
    cuts: dict[int, list[float]] = {}
    for k, c in zip(k_idx.tolist(), (0.5 * (lo + hi)).tolist()):
        cuts.setdefault(k, []).append(c)
    out: list[Piece] = []
    for k, p in enumerate(pieces):
        if k not in cuts:
            out.append(p)
            continue
        ends = [p.ta, *sorted(cuts[k]), p.tb]
        out.extend(replace(p, ta=a, tb=b) for a, b in zip(ends[:-1], ends[1:]) if b > a)
    return out


def _snapped_points(lines: Sequence[Array], tol: float) -> tuple[Array, npt.NDArray[np.intp]]:
    """The lines' points in one array, ends that meet made exactly one coordinate.

    Returns the points and the line of each. Ends within ``tol`` are joined
    (union-find, the smallest index the root) and each takes its root's
    coordinates.
    """
    sizes = np.array([len(ln) for ln in lines], dtype=np.intp)
    points = np.concatenate(lines)
    last = np.cumsum(sizes) - 1
    first = last - sizes + 1
    ends = np.concatenate([points[first], points[last]])
    parent = list(range(len(ends)))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    if len(ends) <= 2 * DENSE_PAIRS:
        d2 = ((ends[:, None, :] - ends[None, :, :]) ** 2).sum(axis=-1)
        pairs = np.argwhere(np.triu(d2 <= tol * tol, 1)).tolist()
    else:
        from scipy.spatial import cKDTree  # imported here: scipy.spatial is slow to load

        pairs = cKDTree(ends).query_pairs(tol)
    for a, b in pairs:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([find(a) for a in range(len(ends))], dtype=np.intp)
    n = len(lines)
    points[first] = ends[roots[:n]]
    points[last] = ends[roots[n:]]  # after the first: a one-point line takes its end's root
    return points, np.repeat(np.arange(n), sizes)


def polygons_from_boundary(
    boundary: Sequence[BoundaryPiece], membership: Membership, scale: float, max_error: float
) -> tuple[shapely.Geometry, float]:
    """Polygons enclosed by the true boundary, each face kept by an exact membership test.

    Returns the geometry and the total length of the boundary polylines.
    """
    if not boundary:
        return shapely.Polygon(), 0.0
    lines = _piece_polylines(boundary, range(len(boundary)), [max_error] * len(boundary))
    length = _total_length(lines)
    points, owner = _snapped_points(lines, SNAP_TOL * scale)
    noded = shapely.unary_union(shapely.linestrings(points, indices=owner))
    faces = shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))
    faces = faces[shapely.area(faces) > 0]
    if len(faces) == 0:
        return shapely.Polygon(), length
    keep = membership(interior_points(faces, max_error))
    if not keep.any():
        return shapely.Polygon(), length
    merged = shapely.unary_union(faces[keep])
    return shapely.normalize(merged), length


def interior_points(faces: npt.NDArray[np.object_], max_error: float) -> Array:
    """One point inside each polygon face, farther than the chord error from its edges if it can be.

    A face's edges are polylines within ``max_error`` of exact curves, so a
    point farther than that from them lies on the same side of every exact
    curve as the face: the exact test there labels the whole face.
    ``point_on_surface`` is cheap but can land next to an edge of a thin,
    curved face (a crescent 3 chord errors thick: 0.9 of one from its chords,
    outside the exact region, and the face was dropped); where it lands closer
    than ``FACE_CLEARANCE`` chord errors, the point farthest from the edges
    (the centre of the largest inscribed circle) is taken when it is farther.

    Parameters
    ----------
    faces : ndarray of shapely Polygons, shape (N,)
    max_error : float
        Largest distance of the faces' edges from the exact curves.

    Returns
    -------
    ndarray, shape (N, 2)

    Examples
    --------
    >>> thin = shapely.box(0.0, 0.0, 10.0, 0.01)
    >>> interior_points(np.array([thin]), 1e-3).round(6).tolist()
    [[5.0, 0.005]]
    """
    points = shapely.point_on_surface(faces)
    clearance = shapely.distance(points, shapely.boundary(faces))
    close = np.flatnonzero(clearance < FACE_CLEARANCE * max_error)
    if len(close):
        circles = shapely.maximum_inscribed_circle(faces[close])
        centres = shapely.get_point(circles, 0)
        better = shapely.length(circles) > clearance[close]
        points[close[better]] = centres[better]
    return shapely.get_coordinates(points)


def count_components(geometry: shapely.Geometry) -> int:
    """Number of connected polygons of a geometry (0 for an empty one)."""
    if geometry.is_empty:
        return 0
    return len(shapely.get_parts(geometry))


def build_region(
    name: str,
    curves: Sequence[Curve],
    membership: Membership,
    scale: float,
    max_error: float,
    *,
    key: Hashable = None,
    groups: Sequence[int] | None = None,
) -> Region:
    """Split, classify and assemble one region from its candidate curves.

    ``membership`` is the exact test of the region (points ``(N, 2)`` to
    ``(N,)`` bool): this module knows no kinematics. ``key`` becomes
    :attr:`Region.key` (a unique key when it is None). ``groups`` labels
    curves already split against each other (see
    :func:`ftws.arrangement.split_into_pieces`).

    The polygon's area must match the exact area within ``perimeter *
    max_error`` (its chords' deviation). Where a region has features thinner
    than the chord error the polygon can lose faces; it is then rebuilt with a
    finer ``max_error`` (up to 10**-4 of the first). If it still disagrees, the
    polygon is rebuilt from every face of the whole arrangement, each kept by
    the exact test, and the area taken from it (``exact_area`` False).

    Examples
    --------
    >>> from ftws.curves import Arc
    >>> disc = Arc.from_circle((0.0, 0.0), 1.0, 0.0, 2 * np.pi)
    >>> empty = build_region("none", [disc], lambda p: np.zeros(len(p), bool), 1.0, 1e-3)
    >>> empty.area, empty.components, empty.geometry.is_empty
    (0.0, 0, True)
    """
    pieces = split_into_pieces(curves, scale, groups)
    boundary, path = _classified(pieces, curves, membership, scale)
    gaps, closing = _loop_closures(boundary, path)
    area = _green_area(boundary, scale, closing)
    closed = bool(np.all(gaps <= CLOSED_TOL * scale))  # as boundary_is_closed
    error = max_error
    exact = True
    checked = False
    fallback = True
    for step in range(REFINE_STEPS):
        geometry, perimeter = polygons_from_boundary(boundary, membership, scale, error)
        agrees = abs(geometry.area - area) <= perimeter * error + AREA_ROUNDING * scale * scale
        if agrees and closed:
            fallback = False
            break
        if not checked:
            # First suspect a meeting point the splitter missed: cut the pieces
            # where their two-sided test changes, and classify again.
            checked = True
            finer = split_where_tests_change(pieces, curves, membership, scale)
            if len(finer) != len(pieces):
                pieces = finer
                boundary, path = _classified(pieces, curves, membership, scale)
                gaps, closing = _loop_closures(boundary, path)
                area = _green_area(boundary, scale, closing)
                closed = bool(np.all(gaps <= CLOSED_TOL * scale))
                continue
        error /= 10.0
        if not closed:
            # No finer polygon can close the pieces (closure does not depend on
            # the resolution): the remaining steps would only end in the fallback,
            # so go there at the resolution they would reach.
            for _ in range(step + 1, REFINE_STEPS):
                error /= 10.0
            break
    if fallback:
        # The pieces' two-sided tests disagree with the faces they enclose (a
        # near-degenerate arrangement). Fall back on the whole arrangement: every
        # face of all candidate pieces is kept or dropped by the exact test, which
        # needs no piece to be classified; its area at this resolution is within
        # perimeter * error (below 1e-6 relative here) of the true area.
        every = [BoundaryPiece(p, 1) for p in pieces]
        geometry, perimeter = polygons_from_boundary(every, membership, scale, error)
        area = float(geometry.area)
        exact = False
    return Region(
        name=name,
        area=area,
        geometry=geometry,
        components=count_components(geometry),
        boundary=tuple(boundary),
        candidates=tuple(curves),
        n_pieces=len(pieces),
        max_error=error,
        exact_area=exact,
        key=("unkeyed", name, next(_UNKEYED)) if key is None else key,
    )


def boundary_is_closed(boundary: Sequence[BoundaryPiece], tol: float) -> bool:
    """Whether the oriented pieces form closed loops: each end meets its own start within ``tol``.

    Green's theorem gives the area only over closed loops; a piece missing
    from the boundary (a meeting point the splitter missed, a misjudged piece)
    leaves an end with no start, and a piece too many (a stray piece along
    another) a start with no end; the polygon check alone can miss either
    when the piece is short. Every end is matched to a different start (see
    :func:`_loop_closures`), so both show.
    """
    if not boundary:
        return True
    gaps, _ = _loop_closures(boundary)
    return bool(np.all(gaps <= tol))


def _loop_closures(
    boundary: Sequence[BoundaryPiece], path: Array | None = None
) -> tuple[Array, Array]:
    """Close the loops: each piece's end joined to a different piece's start.

    Ends meet starts only to within the splitter's rounding (and, where curves
    are nearly tangent, to 1e-8). The match is each end's nearest start where
    no other end claims it, the fewest total gap for the rest. Returns the
    gaps' lengths, shape (N,), and Green's term of the straight segment that
    closes each gap, ``1/2 (e x s)``, shape (N,): with them the pieces form
    closed loops whose area does not depend on where the origin is (an open
    gap g at distance |x| from it would add about ``|x| g / 2``). ``path`` is
    the pieces' :func:`_oriented_points` where known already.
    """
    if not boundary:
        return np.empty(0), np.empty(0)
    if path is None:
        path = _oriented_points(boundary)
    starts, stops = path[:, 0], path[:, 2]
    n = len(boundary)
    if n <= DENSE_PAIRS:
        dist = np.sqrt(((stops[:, None, :] - starts[None, :, :]) ** 2).sum(axis=-1))
        match = dist.argmin(axis=1)
    else:
        from scipy.spatial import cKDTree  # imported here: scipy.spatial is slow to load

        _, match = cKDTree(starts).query(stops)
    claims = np.bincount(match, minlength=n)
    open_stops = np.flatnonzero(claims[match] > 1)
    if len(open_stops):
        taken = np.zeros(n, dtype=bool)
        taken[match[claims[match] == 1]] = True
        free = np.flatnonzero(~taken)
        rest = stops[open_stops]
        cost = np.sqrt(((rest[:, None, :] - starts[free][None, :, :]) ** 2).sum(axis=-1))
        from scipy.optimize import linear_sum_assignment  # imported here: slow to load

        rows, cols = linear_sum_assignment(cost)
        match = match.copy()
        match[open_stops[rows]] = free[cols]
    to = starts[match]
    gaps = np.hypot(to[:, 0] - stops[:, 0], to[:, 1] - stops[:, 1])
    closing = 0.5 * (stops[:, 0] * to[:, 1] - stops[:, 1] * to[:, 0])
    return gaps, closing


def _green_area(boundary: Sequence[BoundaryPiece], scale: float, closing: Array) -> float:
    """Green's area of the pieces closed into loops (``closing``: :func:`_loop_closures`)."""
    greens = pieces_green([bp.piece for bp in boundary])
    area = float(sum(bp.orientation * g for bp, g in zip(boundary, greens)))
    if boundary:
        area += float(closing.sum())
    return max(area, 0.0) if area > -AREA_ROUNDING * scale * scale else area


def _total_length(lines: Sequence[Array]) -> float:
    """Total length of polylines: each one's sum of segment lengths, added up in order.

    One ``hypot`` for the segments of all of them; each line's sum is taken
    over its own segments alone, as it would be from its own array.
    """
    if not lines:
        return 0.0
    d = np.diff(np.concatenate(lines), axis=0)
    seg = np.hypot(d[:, 0], d[:, 1])
    ends = np.cumsum([len(ln) for ln in lines])
    # Piece k's segments are seg[ends[k-1] : ends[k] - 1] (the one between pieces is left out).
    return sum(float(seg[a : b - 1].sum()) for a, b in zip([0, *ends[:-1].tolist()], ends.tolist()))
