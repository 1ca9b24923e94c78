"""Plane curves of the arrangement: circular arcs and curves evaluated pointwise.

:class:`Arc` (a circle's arc, with the joint values that make it when a
candidate family does) and :class:`ParamCurve` (a configuration function and
a forward map) share one interface: ``t0``, ``t1``, ``point``, ``tangent``,
``joints``, ``samples`` (a polyline within a chord error) and ``green`` (the
contribution to Green's theorem, ``1/2 * integral (x dy - y dx)``). A
:class:`Piece` is a part of a curve between two parameters. No kinematics:
:mod:`ftws.arrangement` meets and splits these curves.

Angles and arc parameters are in radians; lengths in the units of the curves.

>>> arc = Arc.from_circle((0.0, 0.0), 1.0, 0.0, 2 * math.pi)
>>> round(Piece(arc, arc.t0, arc.t1).green(), 12) == round(math.pi, 12)  # the unit disc
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import numpy.typing as npt

from .tolerances import (
    CURVE_MAX_SAMPLES,
    CURVE_REFINE_ROUNDS,
    CURVE_START_SAMPLES,
    GREEN_CHORD_ERROR,
    MIN_PARAM_GAP,
    MIN_SAMPLE_STEP,
    TANGENT_STEP,
)

__all__ = [
    "Arc",
    "chord_deviation",
    "chord_green",
    "coarse_key",
    "ConfigFunction",
    "Curve",
    "FamilyFunction",
    "FamilyMember",
    "ForwardMap",
    "KinematicFamily",
    "ParamCurve",
    "Piece",
    "restrict_curve",
]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
ConfigFunction = Callable[[Array], Array]
ForwardMap = Callable[[Array], Array]
#: ``family(t, member)``: configurations of curve ``member[k]`` at ``t[k]``, shape (M, n_joints).
FamilyFunction = Callable[[Array, IntArray], Array]

_PI = math.pi


@dataclass(frozen=True, eq=False)
class Arc:
    """A circular arc ``center + radius * e(phi)``, ``phi`` in ``[phi0, phi0 + span]``.

    An arc of a candidate family is the image of configurations with every
    joint fixed but one, ``free``, turning: ``q_free = phi - offset``. An arc
    that no configuration makes (:meth:`from_circle`) has ``free = 0`` and no
    configurations.

    Attributes
    ----------
    center : tuple of float
    radius : float
    phi0, span : float
        Start angle and angular extent (radians), ``0 <= span <= 2 pi``.
    free : int
        The joint (1-based) that turns along the arc, 0 for none.
    fixed : tuple of float
        Joint angles (radians), one per joint; the entry of ``free`` is NaN.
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
    fixed: tuple[float, ...]
    offset: float
    family: str

    @classmethod
    def from_circle(
        cls, center: Sequence[float], radius: float, phi0: float, span: float, family: str = ""
    ) -> Arc:
        """An arc of a plain circle (no joints): ``center + radius e(phi)``, radians.

        Examples
        --------
        >>> Arc.from_circle((1.0, 0.0), 2.0, 0.0, math.pi).point(math.pi / 2).round(12)
        array([1., 2.])
        """
        return cls(
            center=(float(center[0]), float(center[1])),
            radius=float(radius),
            phi0=float(phi0),
            span=float(span),
            free=0,
            fixed=(),
            offset=0.0,
            family=family,
        )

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
        out = np.empty(t.shape + (2,))
        out[..., 0] = self.center[0] + self.radius * np.cos(t)
        out[..., 1] = self.center[1] + self.radius * np.sin(t)
        return out

    def tangent(self, t: npt.ArrayLike) -> Array:
        """Derivative ``d point / dt``."""
        t = np.asarray(t, dtype=float)
        out = np.empty(t.shape + (2,))
        out[..., 0] = self.radius * -np.sin(t)
        out[..., 1] = self.radius * np.cos(t)
        return out

    def point_and_tangent(self, t: Array) -> tuple[Array, Array]:
        """:meth:`point` and :meth:`tangent` at parameters ``t``."""
        return self.point(t), self.tangent(t)

    def joints(self, t: npt.ArrayLike) -> Array:
        """Configurations (radians) that map to ``point(t)``, shape ``t.shape + (n_joints,)``."""
        t = np.asarray(t, dtype=float)
        q = np.broadcast_to(np.array(self.fixed, dtype=float), t.shape + (len(self.fixed),)).copy()
        if self.free:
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
        return np.linspace(ta, tb, self.sample_count(ta, tb, max_error))

    def sample_count(self, ta: float, tb: float, max_error: float) -> int:
        """How many parameters :meth:`samples` takes from ``ta`` to ``tb`` (at least 2)."""
        if self.radius <= max_error:
            step = _PI / 2
        else:
            step = 2.0 * math.acos(max(1.0 - max_error / self.radius, -1.0))
        return max(1, math.ceil(abs(tb - ta) / max(step, MIN_SAMPLE_STEP))) + 1

    def coarse(self, max_error: float) -> tuple[Array, Array]:
        """Samples of the whole arc and their points, within ``max_error``."""
        ts = self.samples(self.t0, self.t1, max_error)
        return ts, self.point(ts)


class KinematicFamily:
    """A family of curves that also maps its members' parameters straight to points.

    Called as ``family(t, member)`` it gives configurations, as any
    :data:`FamilyFunction`; ``points(t, member)`` gives the same as
    ``forward(family(t, member))`` bit for bit (the same float operations,
    each made once where both need it), for the family's own map
    ``forward``. Curves whose forward map is that one are evaluated through
    ``points`` where many are evaluated together
    (:class:`~ftws.batches.CurveBatch`).

    Examples
    --------
    >>> class Lines(KinematicFamily):  # member m is the line q = (t, m t); forward keeps q
    ...     def __init__(self):
    ...         self.forward = lambda q: q
    ...     def __call__(self, t, member):
    ...         return np.stack([t, member * t], axis=-1)
    ...     def points(self, t, member):
    ...         return self(t, member)
    >>> Lines().points(np.array([1.0]), np.array([3])).tolist()
    [[1.0, 3.0]]
    """

    forward: ForwardMap

    def __call__(self, t: Array, member: IntArray) -> Array:
        """Configurations of members ``member[k]`` at ``t[k]``, shape (M, n_joints)."""
        raise NotImplementedError

    def points(self, t: Array, member: IntArray) -> Array:
        """``forward(self(t, member))``, shape (M, 2), bit for bit."""
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class FamilyMember:
    """The configuration function of one curve of a family of curves evaluated together.

    ``family(t, member)`` gives the configurations of curve ``member[k]`` at
    ``t[k]``; calling this object evaluates curve ``member`` alone. Curves
    whose functions are members of one family (the corner traces of a region)
    are evaluated in one call, whichever member each parameter belongs to
    (:func:`param_points_and_tangents` and the meeting searches group curves
    by :func:`batch_key`).

    Examples
    --------
    >>> def lines(t, member):  # member m is the line q = (t, m t)
    ...     return np.stack([t, member * t], axis=-1)
    >>> FamilyMember(lines, 2)(np.array([1.0, 2.0])).tolist()
    [[1.0, 2.0], [2.0, 4.0]]
    """

    family: FamilyFunction
    member: int

    def __call__(self, t: Array) -> Array:
        """Configurations of this member at parameters ``t`` (any shape)."""
        t = np.asarray(t, dtype=float)
        q = self.family(t.ravel(), np.full(t.size, self.member, dtype=np.intp))
        return q.reshape(t.shape + q.shape[-1:])


@dataclass(eq=False)
class ParamCurve:
    """A curve that is not a circle, evaluated pointwise: ``forward(func(t))``.

    ``func(t)`` returns configurations of shape ``t.shape + (n_joints,)``
    (radians) and ``forward`` maps them to points ``(..., 2)``; the curve is
    defined for ``t`` in ``[t0, t1]``, where ``func`` is finite. ``scale`` is
    the length its tolerances are relative to (the robot's reach).
    """

    func: ConfigFunction
    forward: ForwardMap
    scale: float
    t0: float
    t1: float
    family: str
    _cache: dict[str, Array] = field(default_factory=dict, repr=False)

    def joints(self, t: npt.ArrayLike) -> Array:
        """Configurations (radians) along the curve."""
        return self.func(np.asarray(t, dtype=float))

    def point(self, t: npt.ArrayLike) -> Array:
        """Points at parameters ``t``."""
        return self.forward(self.joints(t))

    def tangent(self, t: npt.ArrayLike) -> Array:
        """Derivative ``d point / dt`` by a central difference."""
        t = np.asarray(t, dtype=float)
        h = TANGENT_STEP * max(1.0, self.t1 - self.t0)
        ta = np.clip(t - h, self.t0, self.t1)
        tb = np.clip(t + h, self.t0, self.t1)
        d = (tb - ta)[..., None]
        return (self.point(tb) - self.point(ta)) / np.where(d > 0, d, 1.0)

    def point_and_tangent(self, t: Array) -> tuple[Array, Array]:
        """:meth:`point` and :meth:`tangent` (the same values) from one evaluation of ``func``."""
        h = TANGENT_STEP * max(1.0, self.t1 - self.t0)
        ta = np.clip(t - h, self.t0, self.t1)
        tb = np.clip(t + h, self.t0, self.t1)
        n = len(t)
        p = self.point(np.concatenate([t, ta, tb]))
        d = (tb - ta)[..., None]
        return p[:n], (p[2 * n :] - p[n : 2 * n]) / np.where(d > 0, d, 1.0)

    def green(self, ta: float, tb: float) -> float:
        """``1/2 * integral (x dy - y dx)`` from ``ta`` to ``tb``.

        Sums the chords of a polyline refined until no chord deviates more than
        ``GREEN_CHORD_ERROR * scale`` from the curve, each corrected by the
        parabolic segment through its mid-parameter point (4/3 of the inscribed
        triangle, as Simpson's rule). The chords alone are already within
        ``GREEN_CHORD_ERROR * scale * length`` of the exact value.
        """
        ts, p = self.sampled_points(ta, tb, GREEN_CHORD_ERROR * self.scale)
        return chord_green(p, self.point(0.5 * (ts[:-1] + ts[1:])))

    def coarse(self, max_error: float) -> tuple[Array, Array]:
        """Samples of the whole curve and their points, within ``max_error`` (cached)."""
        key = coarse_key(self, max_error)
        if key not in self._cache:
            ts, pts = self.sampled_points(self.t0, self.t1, max_error, remember=True)
            self._cache[key] = np.concatenate([ts[:, None], pts], axis=1)
        data = self._cache[key]
        return data[:, 0], data[:, 1:]

    def samples(self, ta: float, tb: float, max_error: float) -> Array:
        """Parameters from ``ta`` to ``tb``, refined until chords deviate at most ``max_error``."""
        return self.sampled_points(ta, tb, max_error)[0]

    def _remembered_points(self, t: Array) -> Array:
        """``point(t)``, reusing the points :meth:`sampled_points` evaluated before.

        A coarser sampling of the same range tests a subtree of the chords of a
        finer one, so its points and mid-points were all evaluated already.
        """
        memo = self._cache.get("points")
        if memo is None:
            pts = self.point(t)
            order = np.argsort(t, kind="stable")
            self._cache["points"] = np.concatenate([t[order, None], pts[order]], axis=1)
            return pts
        known_t, known_p = memo[:, 0], memo[:, 1:]
        at = np.minimum(np.searchsorted(known_t, t), len(known_t) - 1)
        hit = known_t[at] == t
        if hit.all():
            return known_p[at]
        out = np.empty(t.shape + (2,))
        out[hit] = known_p[at[hit]]
        miss = ~hit
        out[miss] = self.point(t[miss])
        both = np.concatenate([memo, np.concatenate([t[miss, None], out[miss]], axis=1)])
        self._cache["points"] = both[np.argsort(both[:, 0], kind="stable")]
        return out

    def sampled_points(
        self, ta: float, tb: float, max_error: float, remember: bool = False
    ) -> tuple[Array, Array]:
        """:meth:`samples` and the points there, shape (M,) and (M, 2).

        Each round halves the chords that deviate too much; only the new
        chords are tested again (the others keep their verdict), so every
        parameter is evaluated once. With ``remember``, points are kept on the
        curve and reused by the next remembering call (the coarse samplings of
        the intersection search, at three tolerances over the whole curve).
        """
        point = self._remembered_points if remember else self.point
        ts = np.linspace(ta, tb, CURVE_START_SAMPLES)
        pts = point(ts)
        # Chords still to test: their start indices into ts.
        todo = np.arange(len(ts) - 1)
        for _ in range(CURVE_REFINE_ROUNDS):
            mid = 0.5 * (ts[todo] + ts[todo + 1])
            pm = point(mid)
            dev = chord_deviation(pts[todo], pts[todo + 1], pm)
            bad = (dev > max_error) & ((ts[todo + 1] - ts[todo]) > MIN_PARAM_GAP)
            if not bad.any() or len(ts) > CURVE_MAX_SAMPLES:
                break
            # Insert the bad chords' mid-points after their starts; the two halves
            # of each are the chords to test next.
            at = todo[bad] + 1
            ts = np.insert(ts, at, mid[bad])
            pts = np.insert(pts, at, pm[bad], axis=0)
            new = at + np.arange(len(at))  # positions of the inserted points
            todo = np.concatenate([new - 1, new])
            todo.sort()
        return ts, pts


def chord_deviation(p0: Array, p1: Array, pm: Array) -> Array:
    """How far each curve strays from its chord ``p0 -> p1`` at its middle point ``pm``.

    The distance of ``pm`` from the chord's line; for a chord of no length (a
    cusp-like end) the distance of ``pm`` from ``p0``. Rows are points, shape (N, 2).

    Examples
    --------
    >>> chord_deviation(np.array([[0.0, 0.0]]), np.array([[2.0, 0.0]]), np.array([[1.0, 0.5]]))
    array([0.5])
    """
    chord = p1 - p0
    length = np.hypot(chord[:, 0], chord[:, 1])
    rel = pm - p0
    dev = np.abs(chord[:, 0] * rel[:, 1] - chord[:, 1] * rel[:, 0]) / np.where(
        length > 0, length, 1.0
    )
    # A chord much shorter than its mid-point offset is a cusp-like end: refine it too.
    return np.maximum(dev, np.where(length > 0, 0.0, np.hypot(rel[:, 0], rel[:, 1])))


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
        if isinstance(self.curve, ParamCurve):
            return self.curve.sampled_points(self.ta, self.tb, max_error)[1]
        return self.curve.point(self.curve.samples(self.ta, self.tb, max_error))

    def green(self) -> float:
        """The piece's contribution ``1/2 * integral (x dy - y dx)`` along increasing parameter."""
        return self.curve.green(self.ta, self.tb)

    def joints(self, n: int = 2) -> Array:
        """``n`` configurations (radians) evenly along the piece, shape (n, n_joints)."""
        return self.curve.joints(np.linspace(self.ta, self.tb, n))


def coarse_key(curve: ParamCurve, max_error: float) -> str:
    """The cache key of :meth:`ParamCurve.coarse` at ``max_error``."""
    return f"coarse:{max_error!r}:{curve.t0!r}:{curve.t1!r}"


def chord_green(p: Array, pm: Array) -> float:
    """Green's sum over the chords of ``p`` with the parabolic correction through ``pm``."""
    p0, p1 = p[:-1], p[1:]
    chords = 0.5 * (p0[:, 0] * p1[:, 1] - p0[:, 1] * p1[:, 0])
    d1, dm = p1 - p0, pm - p0
    # The parabolic segment between a chord and the curve is 4/3 of the triangle
    # (p0, pm, p1); it adds to the area where the curve bulges to the right of the
    # chord (outwards along a counter-clockwise loop): (2/3) * cross(dm, d1).
    bulge = (2.0 / 3.0) * (dm[:, 0] * d1[:, 1] - dm[:, 1] * d1[:, 0])
    return float(np.sum(chords) + np.sum(bulge))


def restrict_curve(curve: Curve, ta: float, tb: float) -> Curve:
    """The part of ``curve`` between parameters ``ta < tb``.

    Examples
    --------
    >>> arc = Arc.from_circle((0.0, 0.0), 1.0, 0.0, math.pi)
    >>> restrict_curve(arc, 0.5, 1.0).span
    0.5
    """
    if isinstance(curve, Arc):
        return replace(curve, phi0=ta, span=tb - ta)
    return ParamCurve(
        func=curve.func, forward=curve.forward, scale=curve.scale, t0=ta, t1=tb, family=curve.family
    )
