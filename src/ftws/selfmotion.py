"""Self-motion manifolds: the pre-image ``f^-1(x)`` of one workspace point.

For a planar 3R arm the pre-image of a point ``x`` is a union of closed curves
on the joint torus (one or two of them for a point that is not on a singular
circle). :func:`preimage` computes them in closed form; :func:`~ftws.nulltrace.trace_null_vector`
(in :mod:`ftws.nulltrace`) follows one of them by integrating the canonical null vector, the paper's
method, and serves as an independent check.

The closed form
---------------
Fix ``q1 = theta``. The 2R sub-chain ``(l2, l3)`` based at ``l1 e(theta)``
reaches ``x`` iff ``|l2 - l3| <= r(theta) <= l2 + l3`` with
``r(theta) = |x - l1 e(theta)|``, that is iff ``c_out <= cos(theta - phi) <= c_in``
where ``phi`` is the polar angle of ``x``. This set of ``theta`` is empty, the
whole circle, or one or two intervals with closed-form ends. On it the two
elbow branches give ``(q2, q3)`` as continuous functions of ``theta``. At the
end of an interval the sub-chain is stretched or folded and the branches
meet, so an interval yields one closed curve (branch ``q3 >= 0`` one way,
``q3 <= 0`` back). Over the whole circle the branches never meet, and each
is a closed curve of its own (two manifolds); ``q2`` may wind once around
the torus while ``q1`` does.

Each curve is sampled with a parameter that clusters samples at the interval
ends (where ``q3`` moves like a square root of ``theta``), with exact points
inserted where a joint is extremal along the curve (``nJ_i = 0``, so
projections are exact) and where it crosses a physical limit, and refined
until consecutive samples are at most ``max_step`` apart in joint space. The
limits cut each curve into its connected pieces inside them (a sample counts
as inside up to ``ANGLE_TOL``); every cut end is then bisected to rounding, so
pieces end on the limit (to ~1e-13 rad, measured; within ~1e-8 rad next to a
stretched or folded configuration, where ``q`` depends on ``x`` like a square
root).

Degenerate points
-----------------
* ``x`` at the base (``|x| <= DEGENERATE_TOL * reach`` is snapped to it):
  ``r = l1`` for every ``theta``, so the pre-image is empty or the whole
  circle of ``q1`` with ``q2, q3`` constant; one curve when the two branches
  coincide (``l1 = l2 + l3`` or ``l1 = |l2 - l3|``, every configuration
  singular).
* ``l2 = l3`` and ``|x| = l1`` (both within ``DEGENERATE_TOL * reach``,
  snapped): at ``q1 = phi`` the sub-chain folds onto its own base, so every
  ``q2`` works there. The pre-image is the circle
  ``{q1 = phi, q3 = pi, q2 free}`` plus one closed curve that crosses it
  twice; both are returned. This set is connected but not a manifold.
* ``x`` on a boundary circle where the ``q1`` set shrinks to one angle
  (``|x| = l1 + l2 + l3``, ``|x| = l1 - l2 - l3`` or ``|x| = |l2 - l3| - l1``):
  the pre-image is one configuration, returned as a closed manifold with
  ``N = 1``. Points within ``DEGENERATE_TOL * reach`` of such a circle, on
  either side, count as on it (``f(q)`` at full stretch rounds to either
  side, and the exact pre-image there would be a loop of about the square
  root of that distance, 1e-6 rad).
* ``x`` on another singular circle (``|x| = |l1 +- l2 +- l3|``): the curves
  returned cover the pre-image exactly but may touch at a singular
  configuration; they are not merged.

Angles are in radians; lengths are in the units of ``links``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from . import validation as check
from .angles import JointLimits, in_interval, wrap_angle
from .kinematics import forward_kinematics, ik_2r

# The null-vector trace (the paper's method, an independent check of preimage)
# lives in its own module; its names stay importable from here.
from .nulltrace import TRACE_STATUSES, NullTrace, trace_null_vector
from .tolerances import (
    ANGLE_TOL,
    COS_SLACK,
    DEGENERATE_TOL,
    PARAM_ULPS,
    PIN_FK_TOL,
    PIN_TOL,
    PREIMAGE_MAX_BISECT,
    PREIMAGE_MAX_REFINE,
    PREIMAGE_MAX_SPLIT,
    PREIMAGE_MIN_SAMPLES,
    TWO_PI,
)

__all__ = [
    "SelfMotionManifold",
    "NullTrace",
    "TRACE_STATUSES",
    "preimage",
    "trace_null_vector",
]

Array = npt.NDArray[np.float64]
LimitEntry = JointLimits | Sequence[float] | None


@dataclass(frozen=True, eq=False)
class SelfMotionManifold:
    """One connected curve of the pre-image of a point, sampled in joint space.

    Attributes
    ----------
    q : ndarray, shape (N, 3)
        Configurations in radians along the curve, read-only. The angles are
        unwrapped (consecutive rows differ by less than ``pi`` per joint, for
        continuous plots) and the first row lies in ``[-pi, pi)``. For a closed
        curve with ``N > 1`` the last row repeats the first, shifted by whole
        turns when the curve winds around the torus. ``N = 1`` is a pre-image
        made of one configuration.
    closed : bool
        Whether the curve is a whole self-motion manifold (a closed curve);
        ``False`` for an open piece cut out by physical limits.

    Examples
    --------
    >>> m = SelfMotionManifold(np.zeros((1, 3)), closed=True)
    >>> m.q.flags.writeable, m.projection(1)
    (False, JointLimits(lower=0.0, upper=0.0))
    """

    q: Array
    closed: bool

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", check.configuration_rows(self.q, "SelfMotionManifold.q"))
        object.__setattr__(self, "closed", bool(self.closed))

    @property
    def q_wrapped(self) -> Array:
        """The configurations wrapped to ``[-pi, pi)``, shape (N, 3)."""
        return wrap_angle(self.q)

    def projection(self, joint: int) -> JointLimits:
        """Return the range of angles joint ``joint`` (1, 2 or 3) covers along the curve.

        Parameters
        ----------
        joint : int
            The joint, 1-based.

        Returns
        -------
        JointLimits
            A circular interval in radians with ``lower`` in ``[-pi, pi)``, or
            :meth:`JointLimits.full` when the curve winds around this joint's
            circle or covers all of it.

        Raises
        ------
        ValueError
            If ``joint`` is not 1, 2 or 3.

        Examples
        --------
        >>> m = SelfMotionManifold([[3.0, 0.0, 0.0], [3.5, 0.0, 0.0]], closed=False)
        >>> lim = m.projection(1)  # crosses +-pi: lower wraps, the span stays 0.5
        >>> round(lim.lower, 6), round(lim.span, 6)
        (3.0, 0.5)
        >>> m.projection(4)
        Traceback (most recent call last):
        ...
        ValueError: joint must be 1, 2 or 3, got 4
        """
        values = self.q[:, check.joint(joint) - 1]
        if self.closed and abs(values[-1] - values[0]) > math.pi:
            return JointLimits.full()
        lo, hi = float(values.min()), float(values.max())
        if hi - lo >= TWO_PI:
            return JointLimits.full()
        start = float(wrap_angle(lo))
        return JointLimits(start, start + (hi - lo))


# --------------------------------------------------------------------------- closed form


@dataclass(frozen=True)
class _Curve:
    """One closed curve of the pre-image as a function of a parameter ``t``."""

    t0: float
    t1: float
    evaluate: Callable[[Array], Array]
    special: tuple[float, ...] = ()
    point: bool = False
    pin: Callable[[Array], Array] | None = None


def _law_angle(r: float, a: float, side: float) -> float:
    """Return the angle in ``[0, pi]`` opposite ``side`` in a triangle with sides ``r``, ``a``.

    ``cos = (r^2 + a^2 - side^2) / (2 a r)``, computed through half angles so that
    it stays accurate near 0 and pi; 0 or pi when the triangle is infeasible
    on that side.
    """
    sin2 = (side - abs(r - a)) * (side + abs(r - a))
    cos2 = ((r + a) - side) * ((r + a) + side)
    if sin2 <= 0.0:
        return 0.0
    if cos2 <= 0.0:
        return math.pi
    return 2.0 * math.atan2(math.sqrt(sin2), math.sqrt(cos2))


def _cos_solutions(shift: float, c: float) -> list[float]:
    """Solutions ``theta`` of ``cos(theta - shift) = c`` (a double root once)."""
    if not math.isfinite(c) or abs(c) > 1.0 + COS_SLACK:
        return []
    d = math.acos(max(-1.0, min(1.0, c)))
    return [shift + d, shift - d]


def _branch_q(
    l1: float,
    l2: float,
    l3: float,
    x: Array,
    theta: Array,
    sign: Array | float,
    r_exact: Array | None = None,
) -> Array:
    """Return configurations with ``q1 = theta`` on elbow branch ``sign`` (+1: ``q3 >= 0``).

    The 2R inverse of :func:`ftws.kinematics.ik_2r` (same branch convention),
    with both angles from half-angle formulas, which stay accurate where the
    sub-chain is stretched or folded, and ``r`` clipped to the reach of the
    sub-chain: callers pass ``theta`` inside the reachable set, so only
    rounding can leave it. Where ``r_exact`` is finite it replaces ``r``: at
    the ends of a ``q1`` interval the sub-chain is stretched or folded by
    construction, and the rounding of ``r`` there would show in ``q3`` as
    its square root (1e-8 rad).
    """
    dx = x[0] - l1 * np.cos(theta)
    dy = x[1] - l1 * np.sin(theta)
    r = np.hypot(dx, dy)
    if r_exact is not None:
        r = np.where(np.isfinite(r_exact), r_exact, r)
    outer = l2 + l3
    inner = abs(l2 - l3)
    sin2 = np.maximum((outer - r) * (outer + r), 0.0)
    cos2 = np.maximum((r - inner) * (r + inner), 0.0)
    half_s, half_c = np.sqrt(sin2), np.sqrt(cos2)
    a2 = sign * 2.0 * np.arctan2(half_s, half_c)
    # sin and cos of a2 from the same half angles: exactly 0 and -1 at a fold,
    # where np.sin(pi) = 1.2e-16 would turn link 2 when l2 ~ l3.
    norm = np.where(sin2 + cos2 > 0.0, sin2 + cos2, 1.0)
    sin_a2 = sign * 2.0 * half_s * half_c / norm
    cos_a2 = (cos2 - sin2) / norm
    a1 = np.arctan2(dy, dx) - np.arctan2(l3 * sin_a2, l2 + l3 * cos_a2)
    return np.stack([theta, a1 - theta, a2], axis=-1)


def _fold_q(
    l1: float,
    lk: float,
    phi: float,
    u: Array,
    sign: Array | float,
    r_exact: Array | None = None,
) -> Array:
    """Return configurations for ``l2 = l3 = lk``, ``x = l1 e(phi)``, ``q1 = phi + u``.

    The elbow label swaps where ``u`` changes sign (the sub-chain folds onto
    its base at ``u = 0``), which makes the curve of each ``sign`` continuous.
    ``r_exact`` is as in :func:`_branch_q`.
    """
    sig = np.where(u <= 0.0, 1.0, -1.0)
    r = 2.0 * l1 * np.abs(np.sin(u / 2.0))
    if r_exact is not None:
        r = np.where(np.isfinite(r_exact), r_exact, r)
    gamma = 2.0 * np.arctan2(np.sqrt(np.maximum(4.0 * lk * lk - r * r, 0.0)), r)
    q3 = sign * sig * gamma
    theta = phi + u
    a1 = phi + u / 2.0 + sig * (math.pi / 2.0) - sign * sig * gamma / 2.0
    return np.stack([theta, a1 - theta, q3], axis=-1)


def _special_thetas(
    l1: float, l2: float, l3: float, x: Array, limits: Sequence[JointLimits | None]
) -> list[float]:
    """Values of ``q1`` where a joint is extremal or crosses a physical limit."""
    big_r = float(math.hypot(x[0], x[1]))
    out: list[float] = []
    lim1 = limits[0]
    if lim1 is not None:
        out += [lim1.lower, lim1.upper]
    if big_r == 0.0:
        return out
    phi = math.atan2(x[1], x[0])
    # nJ3 = 0: joint 2 on the line through the base and x.
    out += [phi, phi + math.pi]
    # nJ2 = 0: link 3 on that line, joint 3 at x -+ l3 e(phi); solve (l1, l2) for it.
    ux, uy = x[0] / big_r, x[1] / big_r
    for s in (1.0, -1.0):
        p3 = np.array([x[0] - s * l3 * ux, x[1] - s * l3 * uy])
        a1, _, ok = ik_2r(l1, l2, p3)
        if bool(ok):
            out += [float(v) for v in a1]
    lim2, lim3 = limits[1], limits[2]
    if lim2 is not None:
        for b in (lim2.lower, lim2.upper):
            sx, sy = l1 + l2 * math.cos(b), l2 * math.sin(b)
            s_mag = math.hypot(sx, sy)
            if s_mag > DEGENERATE_TOL * (l1 + l2):
                c = (big_r * big_r + s_mag * s_mag - l3 * l3) / (2.0 * big_r * s_mag)
                out += _cos_solutions(phi - math.atan2(sy, sx), c)
    if lim3 is not None:
        for b in (lim3.lower, lim3.upper):
            r2 = l2 * l2 + l3 * l3 + 2.0 * l2 * l3 * math.cos(b)
            c = (big_r * big_r + l1 * l1 - r2) / (2.0 * l1 * big_r)
            out += _cos_solutions(phi, c)
    return [v for v in out if math.isfinite(v)]


def _pin_crossings(
    l1: float, l2: float, l3: float, x: Array, q: Array, limits: Sequence[JointLimits | None]
) -> Array:
    """Replace samples at a limit crossing of joint 2 or 3 by the exact crossing.

    Near a stretched or folded sub-chain ``q3`` moves like the square root of
    ``r``, so a crossing sample computed from ``q1`` can miss a limit close to
    0 or pi by up to 1e-8 rad. Here the crossing is rebuilt with the joint at
    its limit exactly; it is kept only if it still reaches ``x`` (then the
    sample was the inserted root), stays on the sample's elbow branch and
    inside all the limits.
    """
    out = q.copy()
    reach = l1 + l2 + l3
    for j in (1, 2):
        lim = limits[j]
        if lim is None:
            continue
        for b in (lim.lower, lim.upper):
            rows = np.flatnonzero(np.abs(wrap_angle(out[:, j] - b)) <= PIN_TOL)
            if rows.size == 0:
                continue
            theta = out[rows, 0]
            if j == 2:
                dx = x[0] - l1 * np.cos(theta)
                dy = x[1] - l1 * np.sin(theta)
                a1 = np.arctan2(dy, dx) - math.atan2(l3 * math.sin(b), l2 + l3 * math.cos(b))
                pinned = np.stack([theta, a1 - theta, np.full_like(theta, b)], axis=-1)
            else:
                px = x[0] - l1 * np.cos(theta) - l2 * np.cos(theta + b)
                py = x[1] - l1 * np.sin(theta) - l2 * np.sin(theta + b)
                q3 = np.arctan2(py, px) - theta - b
                pinned = np.stack([theta, np.full_like(theta, b), q3], axis=-1)
            err = np.max(np.abs(forward_kinematics((l1, l2, l3), pinned) - x), axis=-1)
            near = np.linalg.norm(wrap_angle(pinned - out[rows]), axis=-1) <= PIN_TOL
            side_old = np.sign(np.sin(out[rows, 2]))
            same = (side_old == 0.0) | (np.sign(np.sin(pinned[:, 2])) == side_old)
            # Near a stretched or folded chain two crossings can lie within
            # rounding of each other; never trade one limit for another.
            inside = _inside(pinned, limits)
            keep = (err <= PIN_FK_TOL * reach) & near & same & inside
            out[rows[keep]] = pinned[keep]
    return out


def _inside(
    q: Array, limits: Sequence[JointLimits | None], slack: float = ANGLE_TOL
) -> npt.NDArray[np.bool_]:
    """Whether each configuration lies inside ``limits``, up to ``slack`` radians."""
    ok = np.ones(len(q), dtype=bool)
    for j, lim in enumerate(limits):
        if lim is not None:
            ok &= in_interval(q[:, j], lim.lower - slack, lim.span + 2.0 * slack)
    return ok


def _interval_curve(
    theta0: float,
    theta1: float,
    r_ends: tuple[float, float],
    special: Sequence[float],
    evaluate: Callable[[Array, Array, Array], Array],
) -> _Curve:
    """Build the closed curve over ``q1 in [theta0, theta1]``: one branch there, one back.

    The parameter is ``psi in [0, 2 pi]`` with ``q1 = m + h cos(psi)``, which
    clusters samples at the ends, where the branches meet. ``r_ends`` are the
    exact sub-chain lengths at ``theta0`` and ``theta1`` (``l2 + l3`` where it
    is stretched, ``|l2 - l3|`` where folded), passed to ``evaluate`` there.
    """
    m = 0.5 * (theta0 + theta1)
    h = 0.5 * (theta1 - theta0)
    if h <= ANGLE_TOL:
        return _point_curve(m, r_ends[1], evaluate)
    ts: list[float] = [math.pi]
    for theta in special:
        shifted = theta0 + (theta - theta0) % TWO_PI
        if shifted <= theta1 + ANGLE_TOL:
            psi = math.acos(max(-1.0, min(1.0, (shifted - m) / h)))
            ts += [psi, TWO_PI - psi]

    def curve(t: Array) -> Array:
        r_exact = np.where(t == math.pi, r_ends[0], np.nan)
        r_exact = np.where((t == 0.0) | (t == TWO_PI), r_ends[1], r_exact)
        return evaluate(m + h * np.cos(t), np.where(t <= math.pi, 1.0, -1.0), r_exact)

    return _Curve(0.0, TWO_PI, curve, tuple(ts))


def _point_curve(
    theta: float, r_exact: float, evaluate: Callable[[Array, Array, Array], Array]
) -> _Curve:
    """Build a pre-image made of the one configuration with ``q1 = theta``."""

    def curve(t: Array) -> Array:
        return evaluate(np.full_like(t, theta), np.ones_like(t), np.full_like(t, r_exact))

    return _Curve(0.0, 0.0, curve, point=True)


def _circle_curve(
    start: float, special: Sequence[float], evaluate: Callable[[Array], Array]
) -> _Curve:
    """Build a closed curve over the whole circle ``q1 in [start, start + 2 pi]``."""
    ts = [start + (theta - start) % TWO_PI for theta in special]
    return _Curve(start, start + TWO_PI, evaluate, tuple(ts))


def _curves(
    links: tuple[float, float, float], x: Array, limits: Sequence[JointLimits | None]
) -> list[_Curve]:
    """Build the closed curves whose union is the pre-image of ``x`` (no limits applied)."""
    l1, l2, l3 = links
    tol = DEGENERATE_TOL * (l1 + l2 + l3)
    big_r = float(math.hypot(x[0], x[1]))
    if big_r <= tol:
        x = np.zeros(2)
        big_r = 0.0
    phi = math.atan2(x[1], x[0]) if big_r > 0.0 else 0.0
    special = _special_thetas(l1, l2, l3, x, limits)
    curves = _branch_curves(links, x, big_r, phi, special, limits)
    if any(lim is not None for lim in limits[1:]):

        def pin(q: Array) -> Array:
            return _pin_crossings(l1, l2, l3, x, q, limits)

        curves = [c if c.pin is not None else replace(c, pin=pin) for c in curves]
    return curves


def _branch_curves(
    links: tuple[float, float, float],
    x: Array,
    big_r: float,
    phi: float,
    special: Sequence[float],
    limits: Sequence[JointLimits | None],
) -> list[_Curve]:
    """Build the curves of :func:`_curves` once ``x`` is checked and snapped."""
    l1, l2, l3 = links
    tol = DEGENERATE_TOL * (l1 + l2 + l3)
    outer, inner = l2 + l3, abs(l2 - l3)

    def branch(sign: float) -> Callable[[Array], Array]:
        return lambda t: _branch_q(l1, l2, l3, x, t, sign)

    if big_r == 0.0:
        if not inner - tol <= l1 <= outer + tol:
            return []
        coincide = min(abs(l1 - inner), abs(l1 - outer)) <= tol
        signs = (1.0,) if coincide else (1.0, -1.0)
        return [_circle_curve(-math.pi, special, branch(s)) for s in signs]

    if abs(big_r - l1) > outer + tol or big_r + l1 < inner - tol:  # tol: rounding of f(q)
        return []

    if abs(l2 - l3) <= tol and abs(big_r - l1) <= tol:
        return _fold_curves(l1, 0.5 * (l2 + l3), phi, special, limits)

    def on_interval(theta: Array, sign: Array, r_exact: Array) -> Array:
        return _branch_q(l1, l2, l3, x, theta, sign, r_exact)

    # On (or within rounding of) a boundary circle where one q1 is left: the
    # pre-image is one configuration, stretched (|x - l1 e(phi)| = l2 + l3) or
    # folded (|x + l1 e(phi)| = |l2 - l3|).
    if abs(big_r - l1) >= outer - tol:
        return [_point_curve(phi, outer, on_interval)]
    if big_r + l1 <= inner + tol:
        return [_point_curve(phi + math.pi, inner, on_interval)]

    a_out = _law_angle(big_r, l1, outer)
    a_in = _law_angle(big_r, l1, inner)
    stretch_free = big_r + l1 < outer  # never stretched: cos(theta - phi) > c_out always
    fold_free = abs(big_r - l1) > inner  # never folded: cos(theta - phi) < c_in always

    if stretch_free and fold_free:
        return [_circle_curve(phi + math.pi, special, branch(s)) for s in (1.0, -1.0)]
    # (lo, hi, r at lo, r at hi), offsets from phi
    spans: list[tuple[float, float, float, float]]
    if fold_free:
        spans = [(-a_out, a_out, outer, outer)]
    elif stretch_free:
        spans = [(a_in, TWO_PI - a_in, inner, inner)]
    else:
        spans = [(a_in, a_out, inner, outer), (-a_out, -a_in, outer, inner)]
    return [
        _interval_curve(phi + lo, phi + hi, (r_lo, r_hi), special, on_interval)
        for lo, hi, r_lo, r_hi in spans
    ]


def _fold_curves(
    l1: float, lk: float, phi: float, special: Sequence[float], limits: Sequence[JointLimits | None]
) -> list[_Curve]:
    """Build the pre-image when ``l2 = l3 = lk`` and ``x = l1 e(phi)`` (see the module notes)."""
    curves: list[_Curve]
    if 2.0 * l1 >= 2.0 * lk:  # the q1-set is |q1 - phi| <= a_out, stretched at both ends
        a_out = _law_angle(l1, l1, 2.0 * lk)

        def on_interval(theta: Array, sign: Array, r_exact: Array) -> Array:
            return _fold_q(l1, lk, phi, theta - phi, sign, r_exact)

        ends = (2.0 * lk, 2.0 * lk)
        curves = [_interval_curve(phi - a_out, phi + a_out, ends, special, on_interval)]
    else:  # the whole circle; the curve goes round twice, swapping branches at the fold

        def twice(t: Array) -> Array:
            first = t <= TWO_PI
            u = np.where(first, t - math.pi, t - 3.0 * math.pi)
            return _fold_q(l1, lk, phi, u, np.where(first, 1.0, -1.0))

        ts: list[float] = []
        for theta in special:
            off = (theta - phi + math.pi) % TWO_PI
            ts += [off, off + TWO_PI]
        curves = [_Curve(0.0, 2.0 * TWO_PI, twice, tuple(ts))]
    lim2 = limits[1]
    q2_special = () if lim2 is None else (lim2.lower, lim2.upper)

    def circle(t: Array) -> Array:
        return np.stack([np.full_like(t, phi), t, np.full_like(t, math.pi)], axis=-1)

    curves.append(_circle_curve(-math.pi, q2_special, circle))
    # Not pinned: these formulas are not the 2R inverse _pin_crossings rebuilds.
    return [replace(c, pin=_identity) for c in curves]


def _identity(q: Array) -> Array:
    return q


def _unwrap(q: Array) -> Array:
    """Continuous angles: the first row wrapped to ``[-pi, pi)``, then wrapped steps."""
    out = np.empty_like(q)
    out[0] = wrap_angle(q[0])
    if len(q) > 1:
        out[1:] = out[0] + np.cumsum(wrap_angle(np.diff(q, axis=0)), axis=0)
    return out


def _sample(curve: _Curve, samples: int, max_step: float) -> tuple[Array, Array]:
    """Sample ``curve``: exact special points, gaps of at most ``max_step``.

    Returns the parameters and the configurations (not unwrapped).
    """
    if curve.point:
        t = np.array([curve.t0])
        return t, _evaluate(curve, t)
    t0, t1 = curve.t0, curve.t1
    knots = np.unique(np.clip(np.array([t0, *curve.special, t1]), t0, t1))
    mids = 0.5 * (knots[:-1] + knots[1:])  # a sample between any two special points
    t = np.unique(np.concatenate([np.linspace(t0, t1, samples), knots, mids]))
    q = curve.evaluate(t)
    for _ in range(PREIMAGE_MAX_REFINE):
        gap = np.linalg.norm(wrap_angle(np.diff(q, axis=0)), axis=1)
        dt = np.diff(t)
        ulp = np.spacing(np.maximum(np.abs(t[:-1]), np.abs(t[1:])))
        bad = np.flatnonzero((gap > max_step) & (dt > PARAM_ULPS * ulp))
        if bad.size == 0:
            break
        parts = np.minimum(np.ceil(gap[bad] / max_step), PREIMAGE_MAX_SPLIT).astype(int)
        extra = [t[i] + dt[i] * np.arange(1, k) / k for i, k in zip(bad, parts, strict=True)]
        t = np.unique(np.concatenate([t, *extra]))
        q = curve.evaluate(t)
    return t, q if curve.pin is None else curve.pin(q)


def _evaluate(curve: _Curve, t: Array) -> Array:
    q = curve.evaluate(t)
    return q if curve.pin is None else curve.pin(q)


def _last_inside(
    curve: _Curve, t_in: Array, t_out: Array, limits: Sequence[JointLimits | None]
) -> Array:
    """Bisect each ``[t_in, t_out]`` down to rounding; return the inside end's ``t``.

    The bisection moves ``t_in`` only to points strictly inside the limits, so
    an end never drifts into the ``ANGLE_TOL`` slack of the cut.

    The crossing samples inserted in closed form make most cut ends exact
    already; this catches the rest (roots lost to rounding near a singular
    configuration, or not computed, as for the degenerate fold curves).
    """
    t_in, t_out = t_in.copy(), t_out.copy()
    for _ in range(PREIMAGE_MAX_BISECT):
        mid = 0.5 * (t_in + t_out)
        moving = (mid != t_in) & (mid != t_out)
        if not moving.any():
            break
        ok = _inside(_evaluate(curve, mid), limits, slack=0.0)
        t_in = np.where(moving & ok, mid, t_in)
        t_out = np.where(moving & ~ok, mid, t_out)
    return t_in


def _restrict(
    curve: _Curve, t: Array, q: Array, limits: Sequence[JointLimits | None]
) -> list[SelfMotionManifold]:
    """Cut a sampled closed curve into the connected runs inside ``limits``."""
    if all(lim is None for lim in limits):
        return [SelfMotionManifold(_unwrap(q), True)]
    inside = _inside(q, limits)
    if inside.all():
        return [SelfMotionManifold(_unwrap(q), True)]
    if not inside.any():
        return []
    # Put an exact end point into every change between consecutive samples.
    change = np.flatnonzero(inside[:-1] != inside[1:])
    leaving = inside[change]  # inside at i, outside at i + 1
    t_in = np.where(leaving, t[change], t[change + 1])
    t_out = np.where(leaving, t[change + 1], t[change])
    t_end = _last_inside(curve, t_in, t_out, limits)
    fresh = t_end != t_in  # the bisection moved: a new sample
    t_all = np.concatenate([t, t_end[fresh]])
    q_all = np.concatenate([q, _evaluate(curve, t_end[fresh])])
    in_all = np.concatenate([inside, np.ones(int(fresh.sum()), dtype=bool)])
    order = np.argsort(t_all, kind="stable")
    q_all, in_all = q_all[order], in_all[order]
    edges = np.diff(np.concatenate([[0], in_all.astype(np.int8), [0]]))
    runs = [
        q_all[a:b]
        for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True)
    ]
    if len(runs) > 1 and in_all[0] and in_all[-1]:
        # The last sample repeats the first: the run through the seam is one piece.
        runs[0] = np.concatenate([runs.pop()[:-1], runs[0]])
    return [SelfMotionManifold(_unwrap(r), False) for r in runs]


def preimage(
    links: Sequence[float],
    point: npt.ArrayLike,
    physical: Sequence[LimitEntry] | None = None,
    *,
    samples: int = 721,
    max_step: float | None = None,
) -> list[SelfMotionManifold]:
    """Compute the self-motion manifolds of ``point``, cut by the physical limits.

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths ``(l1, l2, l3)``, positive.
    point : array_like, shape (2,)
        The workspace point ``x``, in the units of ``links``.
    physical : None or sequence of 3 entries
        Physical limits per joint: ``None`` (the joint turns freely), a pair
        ``(lo, hi)`` in radians with ``lo <= hi <= lo + 2 pi`` (a circular
        interval, as :class:`~ftws.robot.JointLimits`), or a ``JointLimits``.
        ``None`` alone means no limits.
    samples : int, optional
        Base number of samples per closed curve (at least 16).
    max_step : float, optional
        Largest joint-space distance in radians between consecutive samples
        after refinement; ``4 pi / (samples - 1)`` by default (1 degree for
        721 samples). Only a gap at a singular configuration of a degenerate
        point can stay wider.

    Returns
    -------
    list of SelfMotionManifold
        Without limits, the closed curves whose union is ``f^-1(x)``: none for
        an unreachable point, one or two for a generic one (see the module
        notes for singular points). With limits, each connected piece of
        ``f^-1(x)`` inside them: whole manifolds stay ``closed``, the others
        are open pieces whose ends lie on a limit. Every configuration maps to
        ``x`` up to rounding (``DEGENERATE_TOL * reach`` for snapped points).

    Raises
    ------
    ValueError
        For a wrong shape, non-finite numbers, non-positive links, ``lo > hi``
        or a range wider than ``2 pi``, ``samples < 16`` or ``max_step`` not in
        ``(0, pi)``.
    TypeError
        For arguments that are not numbers.

    Examples
    --------
    >>> preimage([1, 2, 1], [4.5, 0.0])  # beyond the reach
    []
    >>> [m.q.tolist() for m in preimage([1, 2, 1], [4.0, 0.0])]  # full stretch: one configuration
    [[[0.0, 0.0, 0.0]]]
    >>> preimage([1, 2, 1], [np.nan, 0.0])
    Traceback (most recent call last):
    ...
    ValueError: point must be finite, got [nan, 0.0]
    """
    lengths = check.link_lengths(links)
    x = check.vector(point, "point", 2)
    limits = check.physical_limits(physical)
    n = check.integer(samples, "samples", least=PREIMAGE_MIN_SAMPLES)
    if max_step is None:
        step = 2.0 * TWO_PI / (n - 1)
    else:
        step = check.positive(max_step, "max_step", upper=math.pi)
    out: list[SelfMotionManifold] = []
    for curve in _curves(lengths, x, limits):
        t, q = _sample(curve, n, step)
        out += _restrict(curve, t, q, limits)
    return out
