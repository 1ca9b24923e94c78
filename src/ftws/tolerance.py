"""Which joint failures each point survives, the exact map of them, and how likely survival is.

For a point ``x`` of W0, ``S(x) = {i in F : x in W_i}`` is the set of joint
failures it survives (``F`` is the robot's failure set); WF is where
``S(x) = F``. The sets partition W0 into *cells*, one per subset ``S`` of
``F``, bounded by pieces of the regions' boundaries.

Exact areas. For ``T`` a subset of ``F`` let ``I_T = W0 & W_i for i in T``
(``I_{}`` is W0; for ``T = F`` it is WF). Each ``I_T`` is built the way WF is:
:func:`ftws.regions.build_region` over the true boundary pieces of its two
parts ``I_{T - j}`` and ``W_j``, with the exact membership test of the
intersection, so its area is Green's integral over exact arcs. The cell of
``S`` then has area ``sum over T >= S of (-1)**(|T| - |S|) * area(I_T)``
(Moebius inversion over the subsets), exact as well, and the cells' areas sum
to W0's to rounding.

Polygons. The cells' polygons are the faces of the arrangement of the
polygon boundaries of W0 and of every ``W_i``, ``i`` in ``F``, each face put
in the cell of ``S(x)`` at one interior point ``x`` (the exact tests). Faces
are disjoint, so the cells overlap nowhere; they differ from the exact cells
only within the chord error.

Probabilities (the weights ``w_i`` of each joint being the one that failed)
are checked and computed in :mod:`ftws.probabilities`; here a point ``x``
of W0 survives with probability ``sum_{i in S(x)} w_i`` (0 outside W0), and
the expected surviving area is ``sum_i w_i area(W0 & W_i)``.
"""

from __future__ import annotations

import itertools
import threading
import weakref
from collections import OrderedDict
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import shapely

from . import validation
from .membership import in_w0, in_wi
from .names import JOINTS, N_JOINTS, POST_FAILURE, PRE_FAILURE, post_failure_region
from .probabilities import check_failure_probability, failure_weights, probability_from_rates
from .regions import Region, build_region, restrict_curve
from .tolerances import CELL_AREA_ROUNDING, FACE_CLEARANCE

if TYPE_CHECKING:
    from .boundaries import Curve
    from .workspace import Workspace

__all__ = [
    "ToleranceCell",
    "ToleranceMap",
    "cell_name",
    "check_failure_probability",
    "expected_area",
    "failure_weights",
    "intersection_region",
    "probability_from_rates",
    "survival",
    "tolerance_map",
    "tolerated",
    "tolerated_sets",
]

Array = npt.NDArray[np.float64]
Joints = frozenset[int]

#: Cell areas within this many reach**2 of zero are rounding (each is a signed
#: sum of up to 8 exact Green areas): the cell is empty. The value lives in
#: :mod:`ftws.tolerances`; this name is kept for the callers that read it here.
AREA_ROUNDING = CELL_AREA_ROUNDING

# The intersections I_T, keyed by the very Region objects of their parts (a
# Region is only ever equal to itself), so ``ftws.workspace.clear_cache()``,
# which makes the next compute build new parts, also makes these cold.
_CACHE_SIZE = 64
_cache: OrderedDict[Hashable, Region] = OrderedDict()
_cache_lock = threading.Lock()
# One map per Workspace (it is immutable), for repeated calls on it.
_maps: weakref.WeakKeyDictionary[Workspace, ToleranceMap] = weakref.WeakKeyDictionary()


# -- points -------------------------------------------------------------------
def _check_points(xy: npt.ArrayLike) -> Array:
    try:
        pts = np.asarray(xy, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"xy must be numbers of shape (N, 2), got {xy!r}") from None
    if pts.ndim == 1 and pts.shape == (2,):
        pts = pts.reshape(1, 2)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"xy must have shape (N, 2) (or (2,) for one point), got {pts.shape}")
    bad = np.flatnonzero(~np.isfinite(pts).all(axis=1))
    if len(bad):
        raise ValueError(f"xy must be finite, got {pts[bad[0]].tolist()} at row {bad[0]}")
    return pts


def _tolerated(ws: Workspace, pts: Array) -> npt.NDArray[np.bool_]:
    out = np.zeros((len(pts), N_JOINTS), dtype=bool)
    inside = np.flatnonzero(ws.contains(PRE_FAILURE, pts))
    if len(inside):
        for joint in ws.robot.failures:
            out[inside, joint - 1] = ws.contains(post_failure_region(joint), pts[inside])
    return out


def tolerated(ws: Workspace, xy: npt.ArrayLike) -> npt.NDArray[np.bool_]:
    """For each point, the joints of F whose failure it survives, shape (N, 2) -> (N, 3) bool.

    Column ``i - 1`` is joint ``i``: True when the point is in W0 and in
    ``W_i`` (the exact tests of :meth:`Workspace.contains`). Columns of
    joints outside the failure set are False, and so are points outside W0.

    Parameters
    ----------
    ws : Workspace
    xy : array_like, shape (N, 2) or (2,)
        Points, in the units of the link lengths.

    Returns
    -------
    ndarray of bool, shape (N, 3)

    Raises
    ------
    ValueError
        Points of the wrong shape, NaN or infinite.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], failures=(1, 3))
    >>> tolerated(ws, [[0.0, 2.1], [3.0, 0.0], [5.0, 0.0]]).tolist()  # joint 2 is not in F
    [[True, False, True], [True, False, False], [False, False, False]]
    """
    return _tolerated(ws, _check_points(xy))


def tolerated_sets(ws: Workspace, xy: npt.ArrayLike) -> list[Joints]:
    """For each point, the set of joints of F whose failure it survives (see :func:`tolerated`).

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> tolerated_sets(ws, [[0.0, 2.1], [3.9, 0.0], [-2.0, 2.0]])
    [frozenset({1, 2, 3}), frozenset({1}), frozenset()]
    """
    mask = tolerated(ws, xy)
    return [frozenset(int(j) + 1 for j in np.flatnonzero(row)) for row in mask]


def survival(
    ws: Workspace,
    xy: npt.ArrayLike,
    failure_probability: Sequence[float] | None = None,
    *,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> Array:
    """Probability that each point stays reachable, given that exactly one joint of F fails.

    With ``w_i`` from :func:`failure_weights` (joint ``i`` fails with
    probability ``p_i``, independently, ``p_i = 1 - exp(-rate_i t)`` from
    rates), a point ``x`` of W0 survives with probability ``sum of w_i over
    the joints i of F with x in W_i``; points outside W0 with 0.

    Parameters
    ----------
    ws : Workspace
    xy : array_like, shape (N, 2) or (2,)
    failure_probability : sequence of 3 floats, optional
        ``p_i`` per joint, in ``[0, 1]``.
    failure_rates : sequence of 3 floats, optional
        Instead of ``failure_probability``: rates per joint, with ``mission_time``.
    mission_time : float, optional

    Returns
    -------
    ndarray, shape (N,)

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> survival(ws, [[0.0, 2.1], [3.0, 0.0], [0.0, 3.0]], (0.5, 0.25, 0.25)).round(6).tolist()
    [1.0, 0.8, 0.2]
    """
    w = failure_weights(
        ws.robot.failures,
        failure_probability,
        failure_rates=failure_rates,
        mission_time=mission_time,
    )
    return tolerated(ws, xy).astype(float) @ np.array(w)


# -- exact intersections ------------------------------------------------------
def _check_joint_set(joints: Iterable[int], field: str = "joints") -> Joints:
    return frozenset(validation.failure_set(joints, field))


def _true_boundary_curves(region: Region) -> list[Curve]:
    """The curves a region's intersections can be bounded by (as ``compute_robot`` gives WF)."""
    # A region whose area came from the arrangement-wide fallback has piece
    # verdicts that cannot be trusted: hand on all of its candidate curves.
    if not region.exact_area:
        return list(region.candidates)
    return [restrict_curve(bp.curve, bp.piece.ta, bp.piece.tb) for bp in region.boundary]


def _intersection_name(joints: Joints) -> str:
    return "&".join([PRE_FAILURE, *(POST_FAILURE[j - 1] for j in sorted(joints))])


def intersection_region(ws: Workspace, joints: Iterable[int]) -> Region:
    """The exact region ``I_T = W0 & W_i for every i in T`` (``T = joints``).

    ``I_{}`` is W0 itself and, for ``T`` equal to the failure set, ``I_T`` is
    WF. Otherwise ``I_T`` is built like WF: from the true boundary pieces of
    ``I_{T - j}`` and ``W_j`` (the ``j`` that gives the fewest curves), each
    piece classified by the exact membership test of the intersection, the
    area from Green's theorem on the exact arcs. Results are cached.

    Parameters
    ----------
    ws : Workspace
    joints : iterable of int
        Any subset of ``(1, 2, 3)``.

    Returns
    -------
    Region

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> region = intersection_region(ws, {3})
    >>> region.name, bool(region.area <= min(ws.area("W0"), ws.area("W3")))
    ('W0&W3', True)
    """
    return _intersection(ws, _check_joint_set(joints))


def _intersection(ws: Workspace, joints: Joints) -> Region:
    if not joints:
        return ws.regions[PRE_FAILURE]
    if joints == frozenset(ws.robot.failures):
        return ws.regions["WF"]
    parts = (ws.regions[PRE_FAILURE], *(ws.regions[POST_FAILURE[j - 1]] for j in sorted(joints)))
    key = (parts, joints, ws.max_error)
    with _cache_lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit
    # I_T = I_{T - j} & W_j, so its boundary lies on theirs: pick the j that
    # hands on the fewest curves.
    options = []
    for j in sorted(joints):
        base = _intersection(ws, joints - {j})
        curves = _true_boundary_curves(base) + _true_boundary_curves(
            ws.regions[POST_FAILURE[j - 1]]
        )
        options.append((len(curves), j, curves))
    _, _, curves = min(options, key=lambda option: option[:2])
    robot = ws.robot

    def member(pts: Array) -> npt.NDArray[np.bool_]:
        result = in_w0(robot, pts)
        for joint in sorted(joints):
            idx = np.flatnonzero(result)
            if len(idx) == 0:
                break
            result[idx] = in_wi(robot, joint, pts[idx])
        return result

    region = build_region(_intersection_name(joints), curves, member, robot.reach, ws.max_error)
    with _cache_lock:
        _cache[key] = region
        while len(_cache) > _CACHE_SIZE:
            _cache.popitem(last=False)
    return region


def expected_area(
    ws: Workspace,
    failure_probability: Sequence[float] | None = None,
    *,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> float:
    """Expected area that stays reachable after one joint of F fails: ``sum_i w_i area(W0 & W_i)``.

    The integral of :func:`survival` over W0, exact (Green's theorem on the
    exact arcs of ``W0 & W_i``). ``w_i`` as in :func:`failure_weights`. Only
    the intersections with ``w_i > 0`` are built.

    Parameters
    ----------
    ws : Workspace
    failure_probability : sequence of 3 floats, optional
        ``p_i`` per joint, in ``[0, 1]``.
    failure_rates : sequence of 3 floats, optional
        Instead of ``failure_probability``: rates per joint, with ``mission_time``.
    mission_time : float, optional

    Returns
    -------
    float
        In the square of the link-length unit.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> abs(expected_area(ws, (0, 0, 0.1)) - ws.area("WF")) < 1e-12  # W0 & W3 is WF here
    True
    >>> expected_area(ws, (0, 0, -0.1))
    Traceback (most recent call last):
    ...
    ValueError: failure_probability[2] (joint 3) must be >= 0, got -0.1
    """
    w = failure_weights(
        ws.robot.failures,
        failure_probability,
        failure_rates=failure_rates,
        mission_time=mission_time,
    )
    return float(
        sum(w[j - 1] * _intersection(ws, frozenset({j})).area for j in JOINTS if w[j - 1] > 0)
    )


# -- the map ------------------------------------------------------------------
def cell_name(survives: Iterable[int]) -> str:
    """The name of the cell whose points survive exactly the failures of ``survives``.

    Examples
    --------
    >>> cell_name({3, 1}), cell_name(())
    ('S{1,3}', 'S{}')
    """
    return "S{" + ",".join(str(j) for j in sorted(survives)) + "}"


@dataclass(frozen=True, eq=False)
class ToleranceCell:
    """The part of W0 whose points survive exactly the failures of joints ``survives``.

    Attributes
    ----------
    survives : frozenset of int
        A subset of the failure set F.
    area : float
        Exact (Moebius inversion of the exact areas of the ``I_T``), in the
        square of the link-length unit; 0.0 for an empty cell.
    geometry : shapely.Geometry
        Polygon or MultiPolygon within the chord error of the exact cell
        (empty for an empty cell, or one thinner than the chord error).
    pieces : int
        Connected parts of ``geometry``.
    exact_area : bool
        False when one of the regions it comes from took its area from the
        polygon (a near-degenerate arrangement; then it is within the chord
        error), or when their exact areas contradict each other so that the
        inversion came out negative (the area is then set to 0).
    """

    survives: Joints
    area: float
    geometry: shapely.Geometry
    pieces: int
    exact_area: bool = True

    @property
    def name(self) -> str:
        """``"S{1,3}"`` for the cell surviving the failures of joints 1 and 3."""
        return cell_name(self.survives)


@dataclass(frozen=True, eq=False)
class ToleranceMap:
    """The partition of W0 by the set of joint failures each point survives.

    Build it with :func:`tolerance_map` (or ``ws.tolerance_map()``).

    Attributes
    ----------
    failures : tuple of int
        The failure set F; the cells are keyed by its subsets.
    cells : mapping of frozenset to ToleranceCell
        One cell per subset of F, empty ones included.
    intersection_areas : mapping of frozenset to float
        Exact ``area(I_T)``, ``I_T = W0 & W_i for i in T``, for every subset ``T`` of F.
    max_error : float
        Largest distance of a polygon edge from the exact boundary.
    """

    failures: tuple[int, ...]
    cells: Mapping[Joints, ToleranceCell]
    intersection_areas: Mapping[Joints, float]
    max_error: float

    def _key(self, survives: Iterable[int]) -> Joints:
        key = _check_joint_set(survives, "survives")
        outside = sorted(key - set(self.failures))
        if outside:
            raise ValueError(
                f"survives: joint {outside[0]} is not in the failure set {self.failures}"
            )
        return key

    def cell(self, survives: Iterable[int]) -> ToleranceCell:
        """The cell of the points that survive exactly the failures of ``survives``."""
        return self.cells[self._key(survives)]

    def area(self, survives: Iterable[int]) -> float:
        """Exact area of the cell of ``survives`` (a subset of the failure set).

        Examples
        --------
        >>> import ftws
        >>> tm = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)]).tolerance_map()
        >>> tm.area({1, 2, 3}) == tm.cell({1, 2, 3}).area, tm.area({3})
        (True, 0.0)
        >>> tm.area({4})
        Traceback (most recent call last):
        ...
        ValueError: survives: unknown joint 4; valid joints are 1, 2, 3
        """
        return self.cell(survives).area

    @property
    def total_area(self) -> float:
        """Exact area of W0, which the cells partition."""
        return self.intersection_areas[frozenset()]

    def rows(self) -> list[dict[str, object]]:
        """The cell table as plain data, largest survival set first.

        Each row has ``survives`` (sorted list of joints), ``name``, ``area``
        (exact), ``fraction`` (of W0's area; 0 when W0 is empty) and ``pieces``.

        Examples
        --------
        >>> import ftws
        >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], failures=(3,))
        >>> [(row["name"], row["pieces"]) for row in ws.tolerance_map().rows()]
        [('S{3}', 1), ('S{}', 3)]
        """
        total = self.total_area
        return [
            {
                "survives": sorted(c.survives),
                "name": c.name,
                "area": c.area,
                "fraction": c.area / total if total > 0 else 0.0,
                "pieces": c.pieces,
            }
            for c in self.ordered_cells()
        ]

    def ordered_cells(self) -> list[ToleranceCell]:
        """The cells, largest survival set first (then by their joints)."""
        return sorted(self.cells.values(), key=lambda c: (-len(c.survives), sorted(c.survives)))

    def expected_area(
        self,
        failure_probability: Sequence[float] | None = None,
        *,
        failure_rates: Sequence[float] | None = None,
        mission_time: float | None = None,
    ) -> float:
        """``sum over cells of area * sum_{i in survives} w_i`` (equal to :func:`expected_area`).

        Examples
        --------
        >>> import ftws
        >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> tm = ws.tolerance_map()
        >>> abs(tm.expected_area((0.3, 0.2, 0.1)) - ws.expected_area((0.3, 0.2, 0.1))) < 1e-12
        True
        """
        w = failure_weights(
            self.failures,
            failure_probability,
            failure_rates=failure_rates,
            mission_time=mission_time,
        )
        return float(sum(c.area * sum(w[j - 1] for j in c.survives) for c in self.cells.values()))


def _subsets(joints: Sequence[int]) -> list[Joints]:
    return [frozenset(c) for r in range(len(joints) + 1) for c in itertools.combinations(joints, r)]


def _interior_points(faces: npt.NDArray[np.object_], max_error: float) -> Array:
    """One point inside each face, farther than the chord error from its edges where it can be.

    A face's edges are within ``max_error`` of the exact boundaries, so a point
    farther than that from them lies in the face's exact cell. ``point_on_surface``
    is cheap but can land next to an edge of a thin, curved face (a point
    7e-5 from W0's chords, outside the exact W0, once emptied a whole cell):
    there the point farthest from the edges (the centre of the largest
    inscribed circle) is taken instead.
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


def _cell_polygons(ws: Workspace) -> dict[Joints, shapely.Geometry]:
    """Faces of the arrangement of the parts' polygon boundaries, merged by their survival set."""
    names = [PRE_FAILURE] + [POST_FAILURE[j - 1] for j in ws.robot.failures]
    if ws.geometry(PRE_FAILURE).is_empty:
        return {}
    rings: list[shapely.Geometry] = []
    for name in names:
        ring = shapely.boundary(ws.geometry(name))
        # Two regions with one boundary (W2 = W3 when l1 = l3 and A2 = A3) have
        # polylines sampled apart, which cross hundreds of times: keep one.
        # (A cell between boundaries that close is thinner than the chords.)
        if ring.is_empty or any(
            shapely.hausdorff_distance(ring, kept) <= 2 * ws.max_error for kept in rings
        ):
            continue
        rings.append(ring)
    noded = shapely.unary_union(rings)
    faces = shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))
    faces = faces[shapely.area(faces) > 0]
    if len(faces) == 0:
        return {}
    reps = _interior_points(faces, ws.max_error)
    in_w0_mask = ws.contains(PRE_FAILURE, reps)
    code = (_tolerated(ws, reps) * (1 << np.arange(N_JOINTS))).sum(axis=1)
    out: dict[Joints, shapely.Geometry] = {}
    for value in np.unique(code[in_w0_mask]):
        keep = faces[in_w0_mask & (code == value)]
        key = frozenset(j for j in JOINTS if int(value) >> (j - 1) & 1)
        # Faces of one polygonization share their edges exactly (a coverage),
        # which coverage_union merges several times faster than unary_union.
        out[key] = shapely.normalize(shapely.coverage_union_all(keep))
    return out


def _count_pieces(geometry: shapely.Geometry) -> int:
    return 0 if geometry.is_empty else len(shapely.get_parts(geometry))


def tolerance_map(ws: Workspace) -> ToleranceMap:
    """The partition of W0 into cells by the set of joint failures their points survive.

    Cell areas are exact (Moebius inversion of the exact areas of the
    intersections ``I_T``, see the module docstring), their polygons within
    the chord error. The cells' areas sum to W0's to rounding. The map is
    computed once per workspace.

    Parameters
    ----------
    ws : Workspace

    Returns
    -------
    ToleranceMap

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], failures=(2, 3))
    >>> tm = tolerance_map(ws)
    >>> sorted(sorted(s) for s in tm.cells)
    [[], [2], [2, 3], [3]]
    >>> abs(sum(c.area for c in tm.cells.values()) - ws.area("W0")) < 1e-9
    True
    """
    with _cache_lock:
        hit = _maps.get(ws)
    if hit is not None:
        return hit
    failures = tuple(ws.robot.failures)
    subsets = _subsets(failures)
    regions = {t: _intersection(ws, t) for t in subsets}
    areas = {t: regions[t].area for t in subsets}
    polygons = _cell_polygons(ws)
    rounding = AREA_ROUNDING * ws.robot.reach**2 * len(subsets)
    cells: dict[Joints, ToleranceCell] = {}
    for s in subsets:
        above = [t for t in subsets if s <= t]
        area = sum((-1) ** (len(t) - len(s)) * areas[t] for t in above)
        geometry = polygons.get(s, shapely.Polygon())
        exact = all(regions[t].exact_area for t in above)
        if area < -rounding:
            # The intersections' areas contradict each other (I_T larger than a
            # region containing it): an engine error on a near-degenerate
            # arrangement. A cell cannot be negative; say it is not exact.
            area, exact = 0.0, False
        if abs(area) <= rounding:
            area, geometry = 0.0, shapely.Polygon()
        cells[s] = ToleranceCell(
            survives=s,
            area=float(area),
            geometry=geometry,
            pieces=_count_pieces(geometry),
            exact_area=exact,
        )
    result = ToleranceMap(
        failures=failures,
        cells=MappingProxyType(cells),
        intersection_areas=MappingProxyType(areas),
        max_error=ws.max_error,
    )
    with _cache_lock:
        _maps[ws] = result
    return result
