"""The public entry point: :func:`compute` and the :class:`Workspace` it returns."""

from __future__ import annotations

import threading
import warnings
from collections import OrderedDict
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import shapely

from .arrangement import Curve, restrict_curve
from .boundaries import candidates
from .membership import check_region_name, lock_angle_report, region_contains
from .names import (
    FAILURE_TOLERANT,
    JOINTS,
    POST_FAILURE,
    PRE_FAILURE,
    REGION_NAMES,
    locked_joint,
    post_failure_region,
)
from .regions import BoundaryPiece, Membership, Region, build_region
from .robot import Robot
from .tolerances import CACHE_SIZE, DEFAULT_RESOLUTION

if TYPE_CHECKING:
    from .gradient import AreaGradient
    from .tasks import Task, TaskReport
    from .tolerance import ToleranceMap

__all__ = ["Verdict", "Workspace", "clear_cache", "compute", "compute_robot", "region_key"]

# Recently computed regions, keyed by exactly the inputs each depends on
# (region_key), so that dragging one slider recomputes only the regions that
# slider changes. A hit returns the same Region object; its key is region.key.
_cache: OrderedDict[Hashable, Region] = OrderedDict()
_cache_lock = threading.Lock()


def clear_cache() -> None:
    """Forget the regions kept from earlier calls (for benchmarks)."""
    with _cache_lock:
        _cache.clear()


def _cached(key: Hashable, build: Callable[[], Region]) -> Region:
    with _cache_lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit
    region = build()
    with _cache_lock:
        _cache[key] = region
        while len(_cache) > CACHE_SIZE:
            _cache.popitem(last=False)
    return region


def region_key(robot: Robot, name: str, max_error: float) -> Hashable:
    """The inputs region ``name`` of ``robot`` depends on: the engine's cache key.

    W0 depends on the links and every ``A_j``; ``W_i`` on the links, ``A_i``
    and the other joints' ``B_j``; WF on the whole robot (its failure set
    included). Every region also depends on ``max_error``. The key is stored
    as :attr:`Region.key`: equal keys mean the same region, so drawing data
    may be cached on it.

    Examples
    --------
    >>> a = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> b = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-90, 90)])
    >>> region_key(a, "W1", 1e-3) == region_key(b, "W1", 1e-3)  # W1 ignores A3
    True
    >>> region_key(a, "W3", 1e-3) == region_key(b, "W3", 1e-3)
    False
    """
    check_region_name(name)
    if name == PRE_FAILURE:
        return (name, robot.links, robot.artificial, max_error)
    if name == FAILURE_TOLERANT:
        return (name, robot, max_error)
    i = locked_joint(name)
    others = tuple(robot.physical[j - 1] for j in JOINTS if j != i)
    return (name, robot.links, robot.artificial[i - 1], others, max_error)


@dataclass(frozen=True)
class Verdict:
    """Why a point is, or is not, in one region (see :meth:`Workspace.explain`).

    Every angle is in radians; only ``reason`` (text for a person) speaks degrees.

    Attributes
    ----------
    region : str
    member : bool
        Always equal to ``ws.contains(region, [point])[0]``.
    reason : str
        One sentence for a person.
    configuration : tuple of float or None
        W0: a configuration (radians) inside the artificial limits that reaches
        the point, if any.
    uncovered_locks : tuple of (lo, hi)
        W1-W3: the lock angles (radians) of ``A_i`` after which the point is
        out of reach, as intervals.
    post_failure_configs : tuple of (lock angle, configuration)
        W1-W3: for each covered stretch of ``A_i``, a lock angle (radians) and
        a post-failure configuration (radians, healthy joints within their
        physical limits) that reaches the point.

    Examples
    --------
    >>> v = Verdict("W3", False, "lost", uncovered_locks=((-np.pi / 2, -np.pi / 4),))
    >>> v.uncovered_locks[0][0] == -np.pi / 2
    True
    """

    region: str
    member: bool
    reason: str
    configuration: tuple[float, float, float] | None = None
    uncovered_locks: tuple[tuple[float, float], ...] = ()
    post_failure_configs: tuple[tuple[float, tuple[float, float, float]], ...] = ()

    @property
    def uncovered(self) -> tuple[tuple[float, float], ...]:
        """Deprecated: :attr:`uncovered_locks` in degrees (use ``uncovered_locks``, radians)."""
        warnings.warn(
            "Verdict.uncovered (degrees) is deprecated; use Verdict.uncovered_locks (radians)",
            DeprecationWarning,
            stacklevel=2,
        )
        return tuple((float(np.degrees(a)), float(np.degrees(b))) for a, b in self.uncovered_locks)

    @property
    def post_failure(self) -> tuple[tuple[float, tuple[float, float, float]], ...]:
        """Deprecated: :attr:`post_failure_configs` with the lock angle in degrees."""
        warnings.warn(
            "Verdict.post_failure (lock angles in degrees) is deprecated; use "
            "Verdict.post_failure_configs (radians)",
            DeprecationWarning,
            stacklevel=2,
        )
        return tuple((float(np.degrees(a)), q) for a, q in self.post_failure_configs)


def _as_q(q: npt.NDArray[np.float64]) -> tuple[float, float, float]:
    return (float(q[0]), float(q[1]), float(q[2]))


@dataclass(frozen=True, eq=False)
class Workspace:
    """The regions W0, W1, W2, W3 and WF of one robot, computed exactly.

    Areas are in the square of the link-length unit; geometries are shapely
    (Multi)Polygons whose edges are polylines within ``max_error`` of the
    exact arcs (the areas themselves are integrated exactly on the arcs).
    """

    robot: Robot
    regions: dict[str, Region]
    max_error: float
    _polylines: dict[str, list[npt.NDArray[np.float64]]] = field(default_factory=dict, repr=False)

    # -- the fixed public API ------------------------------------------------
    def area(self, name: str) -> float:
        """Exact area of a region (link-length units squared).

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> round(ws.area("W3") / np.pi, 6)  # annulus, radii 2 and 1 + sqrt(5 - 2 sqrt 3)
        1.014526
        """
        return self.regions[check_region_name(name)].area

    def components(self, name: str) -> int:
        """Number of connected pieces of a region (0 when it is empty)."""
        return self.regions[check_region_name(name)].components

    def geometry(self, name: str) -> shapely.Geometry:
        """The region as a shapely Polygon or MultiPolygon (empty when the region is empty)."""
        return self.regions[check_region_name(name)].geometry

    def area_gradient(self, name: str) -> AreaGradient:
        """The derivative of a region's exact area by each link length and joint limit.

        A boundary integral over the region's true pieces (each moves with the
        limits and lengths that generate it, :mod:`ftws.gradient`): links per
        unit length, limits ``(d/d lower, d/d upper)`` **per degree**. Where the
        area has a kink in a parameter (listed in ``kinks``) that one gets the
        central finite difference.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> g = ws.area_gradient("W1")
        >>> round(g.artificial[0][0], 4), round(g.artificial[0][1], 4)  # narrower A1: W1 grows
        (0.1379, -0.1379)
        """
        from .gradient import area_gradient

        return area_gradient(self.robot, check_region_name(name), self.regions)

    def contains(self, name: str, xy: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Exact membership of points, shape (N, 2) -> (N,) bool, by definitions (1)-(4).

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> ws.contains("W0", [[4.0 - 1e-9, 0.0], [0.0, 4.0]]).tolist()
        [True, False]
        """
        return region_contains(self.robot, check_region_name(name), xy)

    def explain(self, point: Sequence[float]) -> dict[str, Verdict]:
        """Say, region by region, why ``point`` is or is not a member.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> why = ws.explain((3.0, 0.0))
        >>> lo, hi = why["W3"].uncovered_locks[0]  # radians: joint 3 locked in [-150, -97.2] deg
        >>> why["W3"].member, round(float(np.degrees(lo)), 6)
        (False, -150.0)
        """
        xy = np.asarray(point, dtype=float).reshape(1, 2)
        if not np.all(np.isfinite(xy)):
            raise ValueError(f"point must be two finite numbers, got {point!r}")
        out: dict[str, Verdict] = {}
        for name in (PRE_FAILURE, *POST_FAILURE):
            member = bool(self.contains(name, xy)[0])
            spans, configs = lock_angle_report(self.robot, name, xy[0])
            if name == PRE_FAILURE:
                found = [c for (_, _, ok), c in zip(spans, configs) if ok and len(c)]
                q = _as_q(found[0]) if found else None
                reason = (
                    "reached inside the artificial limits"
                    if member
                    else "no configuration inside the artificial limits reaches it"
                )
                out[name] = Verdict(name, member, reason, configuration=q)
                continue
            joint = locked_joint(name)
            uncovered = tuple((float(a), float(b)) for a, b, ok in spans if not ok)
            post = tuple(
                (float(c[joint - 1]), _as_q(c))
                for (_, _, ok), c in zip(spans, configs)
                if ok and len(c)
            )
            if member:
                reason = f"reachable for every lock angle of joint {joint} in A{joint}"
            else:
                ranges = ", ".join(
                    f"[{np.degrees(a):.2f}, {np.degrees(b):.2f}]" for a, b in uncovered
                )
                reason = f"out of reach after joint {joint} locks in {ranges} deg"
            out[name] = Verdict(
                name,
                member,
                reason,
                uncovered_locks=uncovered,
                post_failure_configs=post,
            )
        member = bool(self.contains(FAILURE_TOLERANT, xy)[0])
        parts = [PRE_FAILURE, *(post_failure_region(i) for i in self.robot.failures)]
        failing = [n for n in parts if not out[n].member]
        reason = (
            "in W0 and in every W_i of the failure set"
            if member
            else "not in " + ", ".join(failing)
        )
        out[FAILURE_TOLERANT] = Verdict(FAILURE_TOLERANT, member, reason)
        return out

    # -- inspection ----------------------------------------------------------
    def boundary(self, name: str) -> tuple[BoundaryPiece, ...]:
        """True boundary pieces of a region, with their curves and joint-space parameters."""
        return self.regions[check_region_name(name)].boundary

    def candidates(self, name: str) -> tuple[Curve, ...]:
        """Candidate boundary curves of a region (for WF: the true boundaries of its parts)."""
        return self.regions[check_region_name(name)].candidates

    def boundary_polylines(self, name: str) -> list[npt.NDArray[np.float64]]:
        """True boundary of a region as polylines (region on the left), each shape (M, 2)."""
        key = f"b:{name}"
        if key not in self._polylines:
            error = self.regions[check_region_name(name)].max_error
            self._polylines[key] = [bp.polyline(error) for bp in self.boundary(name)]
        return self._polylines[key]

    def candidate_polylines(self, name: str) -> list[npt.NDArray[np.float64]]:
        """Candidate curves of a region as polylines, each shape (M, 2)."""
        key = f"c:{name}"
        if key not in self._polylines:
            self._polylines[key] = [
                c.point(c.samples(c.t0, c.t1, self.max_error)) for c in self.candidates(name)
            ]
        return self._polylines[key]

    @property
    def reach(self) -> float:
        """``l1 + l2 + l3``."""
        return self.robot.reach

    def summary(self) -> dict[str, object]:
        """Areas, pieces and the robot (in degrees) as plain data, ready for JSON."""
        return {
            "robot": self.robot.to_degrees(),
            "areas": {name: self.area(name) for name in REGION_NAMES},
            "components": {name: self.components(name) for name in REGION_NAMES},
        }

    # -- tasks ---------------------------------------------------------------
    def check_task(self, task: Task, *, after_failure: bool = True) -> TaskReport:
        """Check points, a path or an area against WF (see :func:`ftws.tasks.check_task`).

        Examples
        --------
        >>> from ftws import Task
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> ws.check_task(Task(points=[(3.7, 1.3)])).ok  # in W0 but not in WF
        False
        """
        from .tasks import check_task

        return check_task(self, task, after_failure=after_failure)

    # -- failure tolerance map (logic in ftws.tolerance and ftws.geojson) ---------
    # Imported inside the methods: those modules take a Workspace and may import
    # this one, so importing them here at the top could make a cycle.
    def tolerated(self, xy: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Joints of F whose failure each point survives, (N, 2) -> (N, 3) bool.

        Column ``i - 1`` is joint ``i``; False for joints outside F and for
        points outside W0. See :func:`ftws.tolerance.tolerated`.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> ws.tolerated([[0.0, 2.1], [3.0, 0.0]]).tolist()
        [[True, True, True], [True, True, False]]
        """
        from .tolerance import tolerated

        return tolerated(self, xy)

    def tolerated_sets(self, xy: npt.ArrayLike) -> list[frozenset[int]]:
        """Joints of F whose failure each point survives, as frozensets (see :meth:`tolerated`).

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> ws.tolerated_sets([[3.9, 0.0], [5.0, 0.0]])
        [frozenset({1}), frozenset()]
        """
        from .tolerance import tolerated_sets

        return tolerated_sets(self, xy)

    def tolerance_map(self) -> ToleranceMap:
        """W0 partitioned by the set of failures each point survives (exact cell areas).

        See :func:`ftws.tolerance.tolerance_map`.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> tm = ws.tolerance_map()
        >>> tm.area({1, 2, 3}) == ws.area("WF")
        True
        """
        from .tolerance import tolerance_map

        return tolerance_map(self)

    def survival(
        self,
        xy: npt.ArrayLike,
        failure_probability: Sequence[float] | None = None,
        *,
        failure_rates: Sequence[float] | None = None,
        mission_time: float | None = None,
    ) -> npt.NDArray[np.float64]:
        """Probability that each point stays reachable, given that exactly one joint of F fails.

        Joint ``i`` fails with probability ``p_i`` (or ``1 - exp(-rate_i t)``
        from ``failure_rates`` and ``mission_time``), independently; the
        failed joint is ``i`` with probability ``w_i = p_i prod_{j != i}
        (1 - p_j) / sum_k p_k prod_{j != k} (1 - p_j)`` (products over F), and
        a point of W0 survives with ``sum of w_i over i in F with the point in
        W_i`` (0 outside W0). See :func:`ftws.tolerance.survival`.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> ws.survival([[0.0, 2.1]], failure_rates=(1e-3, 1e-3, 1e-3), mission_time=10).tolist()
        [1.0]
        """
        from .tolerance import survival

        return survival(
            self,
            xy,
            failure_probability,
            failure_rates=failure_rates,
            mission_time=mission_time,
        )

    def expected_area(
        self,
        failure_probability: Sequence[float] | None = None,
        *,
        failure_rates: Sequence[float] | None = None,
        mission_time: float | None = None,
    ) -> float:
        """Integral of :meth:`survival` over W0: ``sum_i w_i area(W0 & W_i)``, exact.

        See :func:`ftws.tolerance.expected_area`.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> ws.area("WF") <= ws.expected_area((0.2, 0.1, 0.1)) <= ws.area("W0")
        True
        """
        from .tolerance import expected_area

        return expected_area(
            self, failure_probability, failure_rates=failure_rates, mission_time=mission_time
        )

    def to_geojson(
        self,
        failure_probability: Sequence[float] | None = None,
        *,
        failure_rates: Sequence[float] | None = None,
        mission_time: float | None = None,
    ) -> dict[str, object]:
        """The regions and the tolerance cells as a GeoJSON FeatureCollection (plain data).

        See :func:`ftws.geojson.workspace_geojson`.

        Examples
        --------
        >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
        >>> [f["properties"]["name"] for f in ws.to_geojson()["features"]][:5]
        ['W0', 'W1', 'W2', 'W3', 'WF']
        """
        from .geojson import workspace_geojson

        return workspace_geojson(
            self, failure_probability, failure_rates=failure_rates, mission_time=mission_time
        )


def compute_robot(robot: Robot, *, resolution: float | None = None) -> Workspace:
    """Compute every region of an already validated :class:`Robot` (radians inside).

    Parameters
    ----------
    robot : Robot
    resolution : float, optional
        Largest distance of a drawn polyline from its exact arc, in link-length
        units. Defaults to ``2e-4 * reach``. Areas do not depend on it.
    """
    scale = robot.reach
    max_error = DEFAULT_RESOLUTION * scale if resolution is None else float(resolution)
    if not max_error > 0:
        raise ValueError(f"resolution must be positive, got {resolution!r}")
    regions: dict[str, Region] = {}
    for name in (PRE_FAILURE, *POST_FAILURE):

        def member(pts: npt.NDArray[np.float64], name: str = name) -> npt.NDArray[np.bool_]:
            return region_contains(robot, name, pts)

        key = region_key(robot, name, max_error)

        def build(name: str = name, member: Membership = member, key: Hashable = key) -> Region:
            return build_region(name, candidates(robot, name), member, scale, max_error, key=key)

        regions[name] = _cached(key, build)
    parts = [PRE_FAILURE, *(post_failure_region(i) for i in robot.failures)]

    def member_wf(pts: npt.NDArray[np.float64]) -> npt.NDArray[np.bool_]:
        return region_contains(robot, FAILURE_TOLERANT, pts)

    def build_wf() -> Region:
        # WF's boundary lies on its parts' boundaries. A part whose area came from
        # the arrangement-wide fallback has piece verdicts that cannot be trusted:
        # give WF all of that part's candidate curves instead.
        # The true pieces of one part meet only at their ends: label them by part,
        # so that only meetings between different parts are searched.
        curves: list[Curve] = []
        groups: list[int] = []
        for label, part in enumerate(parts):
            region = regions[part]
            if region.exact_area:
                curves += [
                    restrict_curve(bp.curve, bp.piece.ta, bp.piece.tb) for bp in region.boundary
                ]
                groups += [label] * len(region.boundary)
            else:
                curves += list(region.candidates)
                groups += [-1] * len(region.candidates)
        if len(parts) == 1:
            # No joint may fail: WF is W0 by definition, not a rebuild of it (which
            # can only add rounding, or lose a piece).
            w0 = regions[PRE_FAILURE]
            return replace(w0, name=FAILURE_TOLERANT, candidates=tuple(curves), key=wf_key)
        return build_region(
            FAILURE_TOLERANT, curves, member_wf, scale, max_error, key=wf_key, groups=groups
        )

    wf_key = region_key(robot, FAILURE_TOLERANT, max_error)
    regions[FAILURE_TOLERANT] = _cached(wf_key, build_wf)
    return Workspace(robot=robot, regions=regions, max_error=max_error)


def compute(
    links: Sequence[float],
    artificial: Sequence[Sequence[float]],
    physical: Sequence[Sequence[float] | None] | None = None,
    failures: Sequence[int] = JOINTS,
    *,
    resolution: float | None = None,
) -> Workspace:
    """Compute the pre-failure, post-failure and failure-tolerant workspaces of a planar 3R arm.

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths ``(l1, l2, l3)``, positive.
    artificial : sequence of 3 pairs
        Artificial joint limits ``(lo, hi)`` in **degrees**, per joint.
    physical : None, or sequence of 3 (pair or None)
        Physical joint limits in degrees; ``None`` for a joint that turns
        freely, and ``None`` alone for no physical limits at all.
    failures : sequence of int
        The joints that may lock (any subset of 1, 2, 3). WF intersects W0 with
        ``W_i`` for ``i`` in ``failures``; W1-W3 are computed for every joint.
    resolution : float, optional
        Largest distance (link-length units) of drawn polylines from the exact
        arcs; areas are exact regardless.

    Returns
    -------
    Workspace

    Raises
    ------
    ValueError
        For invalid input, naming the field and the value.

    Examples
    --------
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> ws.components("W3"), ws.area("WF") < ws.area("W3")
    (1, True)
    >>> compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], failures=(4,))
    Traceback (most recent call last):
    ...
    ValueError: failures: unknown joint 4; valid joints are 1, 2, 3
    """
    robot = Robot.from_degrees(links, artificial, physical, failures)
    return compute_robot(robot, resolution=resolution)
