"""Self-motion manifolds traced by integrating the canonical null vector (the paper's method).

:func:`trace_null_vector` follows the self-motion manifold through one
configuration by integrating ``dq/ds = nJ / |nJ|``; it knows nothing of the
closed form of :mod:`ftws.selfmotion` and serves as its independent check.
Angles are in radians; lengths are in the units of ``links``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import validation as check
from .angles import wrap_angle
from .tolerances import (
    MAX_TURN,
    MIN_STEP_FRACTION,
    NEWTON_TOL,
    NULL_SINGULAR_TOL,
    TRACE_NEWTON_ITERS,
)

__all__ = ["NullTrace", "TRACE_STATUSES", "trace_null_vector"]

Array = npt.NDArray[np.float64]

#: Outcomes of :func:`trace_null_vector`.
TRACE_STATUSES = ("closed", "singular", "max_steps")


@dataclass(frozen=True, eq=False)
class NullTrace:
    """The result of :func:`trace_null_vector`.

    Attributes
    ----------
    q : ndarray, shape (N, 3)
        The traced configurations in radians, unwrapped, starting at ``q0``;
        read-only. When ``status == "closed"`` the last row is ``q0`` shifted by
        whole turns.
    status : str
        ``"closed"`` (returned to ``q0``), ``"singular"`` (stopped where the null
        vector vanishes, ``|nJ| < singular_tol * reach**2``) or ``"max_steps"``.

    Examples
    --------
    >>> NullTrace(np.zeros((1, 3)), "singular").closed
    False
    """

    q: Array
    status: str

    def __post_init__(self) -> None:
        q = check.configuration_rows(self.q, "NullTrace.q")
        if self.status not in TRACE_STATUSES:
            raise ValueError(
                f"NullTrace.status must be one of {', '.join(TRACE_STATUSES)}, got {self.status!r}"
            )
        object.__setattr__(self, "q", q)

    @property
    def closed(self) -> bool:
        """Whether the trace returned to its start."""
        return self.status == "closed"


_Q = tuple[float, float, float]


def _fk_scalar(links: _Q, q: _Q) -> tuple[float, float]:
    l1, l2, l3 = links
    a1 = q[0]
    a2 = a1 + q[1]
    a3 = a2 + q[2]
    return (
        l1 * math.cos(a1) + l2 * math.cos(a2) + l3 * math.cos(a3),
        l1 * math.sin(a1) + l2 * math.sin(a2) + l3 * math.sin(a3),
    )


def _unit_null(links: _Q, q: _Q, tol: float) -> _Q | None:
    """``nJ / |nJ|`` (the paper's eq. 10), ``None`` where ``|nJ| < tol``."""
    l1, l2, l3 = links
    s2, s3, s23 = math.sin(q[1]), math.sin(q[2]), math.sin(q[1] + q[2])
    n1 = l2 * l3 * s3
    n2 = -l2 * l3 * s3 - l1 * l3 * s23
    n3 = l1 * l2 * s2 + l1 * l3 * s23
    norm = math.sqrt(n1 * n1 + n2 * n2 + n3 * n3)
    if norm < tol:
        return None
    return (n1 / norm, n2 / norm, n3 / norm)


def _newton(links: _Q, q: _Q, target: tuple[float, float], tol: float, sing: float) -> _Q | None:
    """Move ``q`` back onto ``f(q) = target`` with pseudo-inverse Newton steps."""
    l1, l2, l3 = links
    for _ in range(TRACE_NEWTON_ITERS):
        fx, fy = _fk_scalar(links, q)
        ex, ey = fx - target[0], fy - target[1]
        if math.hypot(ex, ey) <= tol:
            return q
        a1 = q[0]
        a2 = a1 + q[1]
        a3 = a2 + q[2]
        s = (l1 * math.sin(a1), l2 * math.sin(a2), l3 * math.sin(a3))
        c = (l1 * math.cos(a1), l2 * math.cos(a2), l3 * math.cos(a3))
        jx = (-(s[0] + s[1] + s[2]), -(s[1] + s[2]), -s[2])
        jy = (c[0] + c[1] + c[2], c[1] + c[2], c[2])
        a = jx[0] ** 2 + jx[1] ** 2 + jx[2] ** 2
        b = jx[0] * jy[0] + jx[1] * jy[1] + jx[2] * jy[2]
        d = jy[0] ** 2 + jy[1] ** 2 + jy[2] ** 2
        det = a * d - b * b  # = |nJ|^2 (Cauchy-Binet)
        if det < sing * sing:
            return None
        w0 = (d * ex - b * ey) / det
        w1 = (a * ey - b * ex) / det
        q = (
            q[0] - jx[0] * w0 - jy[0] * w1,
            q[1] - jx[1] * w0 - jy[1] * w1,
            q[2] - jx[2] * w0 - jy[2] * w1,
        )
    fx, fy = _fk_scalar(links, q)
    return q if math.hypot(fx - target[0], fy - target[1]) <= tol else None


def _rk4(links: _Q, q: _Q, h: float, sing: float) -> tuple[_Q, _Q, _Q] | None:
    """One RK4 step of ``dq/ds = nJ/|nJ|``: the new point, the first and last slopes."""

    def at(k: _Q, f: float) -> _Q:
        return (q[0] + f * k[0], q[1] + f * k[1], q[2] + f * k[2])

    k1 = _unit_null(links, q, sing)
    if k1 is None:
        return None
    k2 = _unit_null(links, at(k1, h / 2.0), sing)
    if k2 is None:
        return None
    k3 = _unit_null(links, at(k2, h / 2.0), sing)
    if k3 is None:
        return None
    k4 = _unit_null(links, at(k3, h), sing)
    if k4 is None:
        return None
    new = tuple(q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) for i in range(3))
    return (new[0], new[1], new[2]), k1, k4


def _segment_distance(q0: _Q, a: _Q, b: _Q) -> tuple[float, float]:
    """Distance on the torus from ``q0`` to the short segment ``a -> b``, and where.

    Returns the distance and the segment parameter in ``[0, 1]`` of the
    closest point.
    """
    rel = [float(wrap_angle(a[i] - q0[i])) for i in range(3)]
    seg = [b[i] - a[i] for i in range(3)]
    den = sum(v * v for v in seg)
    dot = sum(r * s for r, s in zip(rel, seg, strict=True))
    tau = 0.0 if den == 0.0 else max(0.0, min(1.0, -dot / den))
    dist = math.sqrt(sum((r + tau * s) ** 2 for r, s in zip(rel, seg, strict=True)))
    return dist, tau


def trace_null_vector(
    links: Sequence[float],
    q0: npt.ArrayLike,
    *,
    step: float = 0.01,
    max_steps: int = 20000,
    singular_tol: float = NULL_SINGULAR_TOL,
) -> NullTrace:
    """Follow the self-motion manifold through ``q0`` along the canonical null vector.

    Integrates ``dq/ds = nJ(q) / |nJ(q)|`` (arc length ``s`` in joint space)
    with fixed-step RK4, corrects each step back onto ``f(q) = f(q0)`` with
    Newton steps through the Jacobian pseudo-inverse, and stops when the path
    returns to ``q0`` (modulo whole turns), at a singularity, or after
    ``max_steps`` steps. A step is retried with half the length where the null
    vector turns quickly; ever shorter steps signal a singularity.

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths, positive.
    q0 : array_like, shape (3,)
        Start configuration in radians.
    step : float, optional
        Step length in radians of joint space, in ``(0, pi)``.
    max_steps : int, optional
        Largest number of accepted steps.
    singular_tol : float, optional
        The trace stops when ``|nJ| < singular_tol * reach**2``.

    Returns
    -------
    NullTrace
        The configurations and the status ``"closed"``, ``"singular"`` or
        ``"max_steps"``.

    Raises
    ------
    ValueError
        For non-finite numbers, a wrong shape, non-positive links or a step
        outside ``(0, pi)``.

    Examples
    --------
    >>> trace_null_vector([1, 2, 1], [0.0, 0.0, 0.0]).status  # stretched: nJ = 0
    'singular'
    >>> t = trace_null_vector([1, 2, 1], [0.1, 1.0, 1.0], step=0.05)
    >>> t.status, bool(np.allclose(wrap_angle(t.q[-1] - t.q[0]), 0.0))
    ('closed', True)
    """
    lengths = check.link_lengths(links)
    start = check.configuration(q0, "q0")
    h_max = check.positive(step, "step", upper=math.pi)
    max_steps = check.integer(max_steps, "max_steps", least=1)
    sing_rel = check.number(singular_tol, "singular_tol")
    if sing_rel < 0.0:
        raise ValueError(f"singular_tol must be >= 0, got {sing_rel!r}")
    reach = sum(lengths)
    sing = sing_rel * reach * reach
    newton_tol = NEWTON_TOL * reach
    q_start: _Q = (float(start[0]), float(start[1]), float(start[2]))
    target = _fk_scalar(lengths, q_start)
    points: list[_Q] = [q_start]
    if _unit_null(lengths, q_start, sing) is None:
        return NullTrace(np.array(points), "singular")
    status = "max_steps"
    h = h_max
    left = False
    min_turn = math.cos(MAX_TURN)
    while len(points) <= max_steps:
        q = points[-1]
        result = _rk4(lengths, q, h, sing)
        new = None
        if result is not None:
            guess, k1, k4 = result
            if sum(k1[i] * k4[i] for i in range(3)) >= min_turn:
                new = _newton(lengths, guess, target, newton_tol, sing)
        if new is None:
            h /= 2.0
            if h < MIN_STEP_FRACTION * h_max:
                status = "singular"
                break
            continue
        h = min(h_max, 2.0 * h)
        if left:
            dist, tau = _segment_distance(q_start, q, new)
            if dist < 0.5 * h_max:
                if tau >= 1.0:  # q0 lies just beyond the new point: keep it
                    points.append(new)
                last = points[-1]
                shift = [float(wrap_angle(q_start[i] - last[i])) for i in range(3)]
                points.append((last[0] + shift[0], last[1] + shift[1], last[2] + shift[2]))
                status = "closed"
                break
        points.append(new)
        if not left:
            off = [float(wrap_angle(new[i] - q_start[i])) for i in range(3)]
            left = math.sqrt(sum(v * v for v in off)) > h_max
    return NullTrace(np.array(points), status)
