"""The failure what-if and the end-effector drag: core solvers behind the point inspector.

* :func:`what_if`: lock one joint at an angle and find the post-failure
  configuration nearest the arm's pose that still reaches a point, or the
  closest point the crippled arm reaches (:class:`WhatIf`);
* :func:`ik_follow`: move the end effector to a target along inverse
  kinematics without leaving a box of joint limits, with
  :func:`clamp_pose` and :func:`interpolate` for poses and paths.

Angles are in radians (only the one-sentence messages speak degrees);
lengths are in the units of the link lengths. Joints are numbered 1, 2, 3.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import validation as check
from .angles import JointLimits, in_interval, interval_offset, wrap_angle
from .kinematics import forward_kinematics, jacobian
from .membership import locked_configurations
from .names import N_JOINTS
from .robot import Robot
from .selfmotion import preimage
from .tolerances import (
    AT_LIMIT,
    CLOSEST_FTOL,
    CLOSEST_GRID,
    CLOSEST_GTOL,
    CLOSEST_MAXITER,
    CLOSEST_STARTS,
    DLS_DAMPING,
    DLS_ITERS,
    DLS_MIN_DAMPING,
    FOLLOW_NEWTON_ITERS,
    MAX_JOINT_STEP,
    MIN_JOINT_STEP,
    NEWTON_TOL,
    REACHED_TOL,
    TWO_PI,
)

__all__ = [
    "WhatIf",
    "clamp_pose",
    "format_q_deg",
    "ik_follow",
    "interpolate",
    "what_if",
]

Array = npt.NDArray[np.float64]
LimitEntry = JointLimits | Sequence[float] | None


def _angular_distance(q: Array, ref: Array) -> Array:
    """Euclidean norm of the wrapped difference ``q - ref`` (radians), over the last axis."""
    return np.linalg.norm(wrap_angle(np.asarray(q) - ref), axis=-1)


def format_q_deg(q: npt.ArrayLike) -> str:
    """A configuration (radians) as text in degrees, wrapped: ``"(0.0, 90.0, -45.0)"``.

    Examples
    --------
    >>> format_q_deg([0.0, np.pi / 2, 2 * np.pi])
    '(0.0, 90.0, 0.0)'
    """
    return "(" + ", ".join(f"{math.degrees(float(v)):.1f}" for v in wrap_angle(q)) + ")"


# -- the failure what-if ---------------------------------------------------------


def _readonly(values: npt.ArrayLike, shape: tuple[int, ...], name: str) -> Array:
    arr = np.array(values, dtype=float)
    if arr.shape != shape:
        raise ValueError(f"WhatIf.{name} must have shape {shape}, got shape {arr.shape}")
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False)
class WhatIf:
    """What happens to a point when one joint locks: the result of :func:`what_if`.

    Attributes
    ----------
    joint : int
        The locked joint, 1, 2 or 3.
    lock : float
        The lock angle, radians.
    locked_q : ndarray, shape (3,)
        The current pose with the joint set to ``lock`` (radians), read-only.
    post_q : ndarray, shape (3,) or None
        The post-failure configuration (radians): the one reaching the point
        nearest ``locked_q``, else the one reaching closest to it; read-only.
        :func:`what_if` always sets it.
    reached : bool
        Whether the crippled arm reaches the point.
    closest : ndarray, shape (2,)
        The reachable end-effector position nearest the point (the point itself
        when reached), read-only.
    distance : float
        ``|closest - point|``, in link-length units.
    message : str
        One sentence for the GUI.

    Examples
    --------
    >>> w = WhatIf(3, 0.0, np.zeros(3), None, False, np.zeros(2), 1.0, "")
    >>> w.locked_q.flags.writeable, w.post_q
    (False, None)
    """

    joint: int
    lock: float
    locked_q: Array
    post_q: Array | None
    reached: bool
    closest: Array
    distance: float
    message: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "joint", check.joint(self.joint))
        object.__setattr__(self, "lock", check.number(self.lock, "WhatIf.lock", error=ValueError))
        object.__setattr__(self, "locked_q", _readonly(self.locked_q, (3,), "locked_q"))
        if self.post_q is not None:
            object.__setattr__(self, "post_q", _readonly(self.post_q, (3,), "post_q"))
        object.__setattr__(self, "reached", bool(self.reached))
        object.__setattr__(self, "closest", _readonly(self.closest, (2,), "closest"))
        object.__setattr__(self, "distance", float(self.distance))


def _grid_minima(values: Array, periodic: tuple[bool, bool]) -> list[tuple[int, int]]:
    """Indices of local minima of a 2D grid (ties kept), lowest first."""
    is_min = np.ones(values.shape, dtype=bool)
    for axis in range(2):
        for step in (-1, 1):
            if periodic[axis]:
                other = np.roll(values, step, axis=axis)
            else:
                pad = [(0, 0), (0, 0)]
                pad[axis] = (1, 0) if step == 1 else (0, 1)
                other = np.pad(values, pad, constant_values=np.inf)
                other = other[:-1] if axis == 0 and step == 1 else other
                other = other[1:] if axis == 0 and step == -1 else other
                other = other[:, :-1] if axis == 1 and step == 1 else other
                other = other[:, 1:] if axis == 1 and step == -1 else other
            is_min &= values <= other
    idx = np.argwhere(is_min)
    order = np.argsort(values[is_min], kind="stable")
    return [(int(i), int(k)) for i, k in idx[order]]


def _closest_configuration(
    links: tuple[float, float, float],
    x: Array,
    joint: int,
    lock: float,
    ranges: Sequence[JointLimits],
) -> Array:
    """The configuration with ``q_joint = lock``, the others in ``ranges``, nearest ``x``."""
    free = [k for k in range(N_JOINTS) if k != joint - 1]
    lims = [ranges[k] for k in free]
    periodic = (lims[0].is_full, lims[1].is_full)
    axes = [np.linspace(0.0, lim.span, CLOSEST_GRID, endpoint=not lim.is_full) for lim in lims]
    ga, gb = np.meshgrid(axes[0], axes[1], indexing="ij")

    def config(s: Array) -> Array:
        s = np.asarray(s, dtype=float)
        q = np.empty(s.shape[:-1] + (3,))
        q[..., joint - 1] = lock
        q[..., free[0]] = lims[0].lower + s[..., 0]
        q[..., free[1]] = lims[1].lower + s[..., 1]
        return q

    grid = config(np.stack([ga, gb], axis=-1))
    dist2 = np.sum((forward_kinematics(links, grid) - x) ** 2, axis=-1)
    starts = _grid_minima(dist2, periodic)[:CLOSEST_STARTS]

    l1, l2, l3 = links
    px, py = float(x[0]), float(x[1])

    def objective(s: Array) -> tuple[float, Array]:
        # Scalar forward kinematics and Jacobian (this runs a few hundred times).
        q = [lock, lock, lock]
        q[free[0]] = lims[0].lower + float(s[0])
        q[free[1]] = lims[1].lower + float(s[1])
        a1 = q[0]
        a2 = a1 + q[1]
        a3 = a2 + q[2]
        c1, c2, c3 = l1 * math.cos(a1), l2 * math.cos(a2), l3 * math.cos(a3)
        s1, s2, s3 = l1 * math.sin(a1), l2 * math.sin(a2), l3 * math.sin(a3)
        rx = c1 + c2 + c3 - px
        ry = s1 + s2 + s3 - py
        # d f / d q_k sums the links from joint k outward.
        jx = (-(s1 + s2 + s3), -(s2 + s3), -s3)
        jy = (c1 + c2 + c3, c2 + c3, c3)
        grad = np.array([jx[k] * rx + jy[k] * ry for k in free])
        return 0.5 * (rx * rx + ry * ry), grad

    from scipy.optimize import minimize  # imported here: `import ftws` stays light

    bounds = [(None, None) if lim.is_full else (0.0, lim.span) for lim in lims]
    best_s = np.array([ga[starts[0]], gb[starts[0]]])
    best_val = 0.5 * float(dist2[starts[0]])
    for start in starts:
        s0 = np.array([ga[start], gb[start]])
        res = minimize(
            objective,
            s0,
            jac=True,
            method="L-BFGS-B",
            bounds=bounds,
            options={"ftol": CLOSEST_FTOL, "gtol": CLOSEST_GTOL, "maxiter": CLOSEST_MAXITER},
        )
        s = np.asarray(res.x, dtype=float)
        for k, lim in enumerate(lims):
            if not lim.is_full:
                s[k] = min(max(s[k], 0.0), lim.span)
        val, _ = objective(s)
        if val < best_val:
            best_val, best_s = val, s
    return config(best_s)


def what_if(
    robot: Robot,
    point: npt.ArrayLike,
    joint: int,
    lock: float,
    from_q: npt.ArrayLike,
) -> WhatIf:
    """Lock joint ``joint`` at ``lock`` and ask whether the arm still reaches ``point``.

    After the failure the locked joint holds ``lock`` and the two healthy
    joints move within their physical limits (``robot.ranges_locked(joint)``).
    Of the closed-form post-failure configurations (both elbow branches) the
    one nearest ``locked_q`` in wrapped angular distance is returned. When
    none exists, the closest reachable point is found by minimising
    ``|f(q) - point|`` over the healthy joints: a 121 x 121 grid over their
    ranges, then L-BFGS-B from the grid's lowest local minima (deterministic).

    Parameters
    ----------
    robot : Robot
    point : array_like, shape (2,)
        The target, in link-length units.
    joint : int
        The locked joint, 1, 2 or 3.
    lock : float
        Lock angle in radians (any angle, not only inside ``A_joint``).
    from_q : array_like, shape (3,)
        The arm's current pose in radians.

    Returns
    -------
    WhatIf
        ``post_q`` has ``post_q[joint - 1] == lock`` and its other angles
        within a half turn of ``from_q``'s (up to whole turns for an angle
        clamped exactly onto a limit).

    Raises
    ------
    ValueError
        For an unknown joint, a non-finite lock angle or a malformed point or pose.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> w = what_if(robot, [3.0, 0.0], 3, np.radians(120), [0.0, 0.0, 0.0])
    >>> w.reached, round(w.distance, 3)
    (False, 0.268)
    >>> what_if(robot, [3.0, 0.0], 3, 0.0, [0.0, 0.0, 0.0]).reached
    True
    >>> what_if(robot, [3.0, 0.0], 4, 0.0, [0.0, 0.0, 0.0])
    Traceback (most recent call last):
    ...
    ValueError: joint must be 1, 2 or 3, got 4
    """
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a Robot, got {robot!r}")
    x = check.vector(point, "point", 2)
    j = check.joint(joint)
    theta = check.number(lock, "lock")
    q0 = check.configuration(from_q, "from_q")
    links = robot.links
    reach = robot.reach
    locked_q = q0.copy()
    locked_q[j - 1] = theta
    ranges = robot.ranges_locked(j)
    good, q = locked_configurations(links, x[None], j, np.array([[theta]]), ranges)
    cands = q[0, 0][good[0, 0]]
    free = [k + 1 for k in range(N_JOINTS) if k != j - 1]
    head = f"Joint {j} locked at {math.degrees(float(wrap_angle(theta))):.1f}°"
    target = f"({x[0]:.3f}, {x[1]:.3f})"
    if len(cands):
        best = cands[int(np.argmin(_angular_distance(cands, locked_q)))]
        post = locked_q + wrap_angle(best - locked_q)
        post[j - 1] = theta
        return WhatIf(
            j, theta, locked_q, post, True, x, 0.0,
            f"{head}: the arm reaches {target} with q = {format_q_deg(post)}°.",
        )  # fmt: skip
    post = _closest_configuration(links, x, j, theta, ranges)
    post = locked_q + wrap_angle(post - locked_q)
    post[j - 1] = theta
    healthy = list(ranges)
    healthy[j - 1] = JointLimits.full()
    post = clamp_pose(post, healthy)
    closest = forward_kinematics(links, post)
    distance = float(np.linalg.norm(closest - x))
    if distance <= REACHED_TOL * reach:
        return WhatIf(
            j, theta, locked_q, post, True, x, 0.0,
            f"{head}: the arm reaches {target} with q = {format_q_deg(post)}° "
            f"(joint {free[0]} or {free[1]} on a limit).",
        )  # fmt: skip
    limited = any(robot.physical[k - 1] is not None for k in free)
    how = "inside their physical limits" if limited else "turning freely"
    message = (
        f"{head}: no configuration with joints {free[0]} and {free[1]} {how} reaches "
        f"{target}; the closest reachable point is ({closest[0]:.3f}, {closest[1]:.3f}), "
        f"{distance:.3f} away."
    )
    return WhatIf(j, theta, locked_q, post, False, closest, distance, message)


# -- moving the arm --------------------------------------------------------------


def interpolate(q_from: npt.ArrayLike, q_to: npt.ArrayLike, steps: int) -> Array:
    """Joint-space path from ``q_from`` to ``q_to`` along the shortest wrapped difference.

    Parameters
    ----------
    q_from, q_to : array_like, shape (3,)
        Radians.
    steps : int
        Number of rows, at least 2.

    Returns
    -------
    ndarray, shape (steps, 3)
        Continuous rows (consecutive rows differ by at most ``pi / (steps - 1)``
        per joint). The first row is ``q_from``; the last is ``q_to`` shifted by
        whole turns where the short way crosses +-pi (``q_to`` itself otherwise).

    Raises
    ------
    ValueError
        For ``steps < 2`` or malformed poses.

    Examples
    --------
    >>> interpolate([3.0, 0.0, 0.0], [-3.0, 0.0, 1.0], 3)[1].round(4)  # across +-pi
    array([3.1416, 0.    , 0.5   ])
    >>> interpolate([0, 0, 0], [1, 1, 1], 1)
    Traceback (most recent call last):
    ...
    ValueError: steps must be an integer >= 2, got 1
    """
    a = check.configuration(q_from, "q_from")
    b = check.configuration(q_to, "q_to")
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 2:
        raise ValueError(f"steps must be an integer >= 2, got {steps!r}")
    d = wrap_angle(b - a)
    t = np.linspace(0.0, 1.0, int(steps))[:, None]
    out = a + t * d
    turns = np.round((a + d - b) / TWO_PI)
    out[0] = a
    out[-1] = b + TWO_PI * turns
    return out


def clamp_pose(q: npt.ArrayLike, limits: Sequence[LimitEntry]) -> Array:
    """Clamp each angle into its circular interval, to the circularly nearer end.

    Angles inside their interval are returned unchanged; an angle outside is
    replaced by the value of the nearer end (``lower`` or ``upper`` as given,
    the lower end on a tie), which :func:`ftws.angles.in_interval` accepts
    exactly.

    Parameters
    ----------
    q : array_like, shape (3,)
        Radians.
    limits : sequence of 3 JointLimits or None
        Radians; ``None`` is the full circle.

    Returns
    -------
    ndarray, shape (3,)

    Examples
    --------
    >>> clamp_pose([3.0, -2.5, 0.5], [(-1, 1), (2.5, 3.5), None]).tolist()  # -2.5 is near 3.5
    [1.0, 3.5, 0.5]
    """
    box = check.joint_limits(limits)
    arr = np.asarray(q, dtype=float)
    if arr.shape != (N_JOINTS,):
        raise ValueError(f"q must have shape (3,), got shape {arr.shape}: {q!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"q must be finite, got {arr.tolist()!r}")
    out = arr.copy()
    for k, lim in enumerate(box):
        if lim.is_full or bool(in_interval(arr[k], lim.lower, lim.span)):
            continue
        offset = float(interval_offset(arr[k], lim.lower))
        past_upper = offset - lim.span
        before_lower = TWO_PI - offset
        out[k] = lim.lower if before_lower <= past_upper else lim.upper
    return out


def _project_newton(
    links: tuple[float, float, float], q: Array, target: Array, reach: float
) -> Array | None:
    """A configuration reaching ``target`` near ``q`` by minimum-norm Newton steps, or None."""
    q = q.copy()
    for _ in range(FOLLOW_NEWTON_ITERS):
        e = target - forward_kinematics(links, q)
        if np.linalg.norm(e) <= NEWTON_TOL * reach:
            return q
        jac = jacobian(links, q)
        damp = (DLS_MIN_DAMPING * reach) ** 2
        dq = jac.T @ np.linalg.solve(jac @ jac.T + damp * np.eye(2), e)
        size = float(np.max(np.abs(dq)))
        if size > MAX_JOINT_STEP:
            dq *= MAX_JOINT_STEP / size
        q = q + dq
    e = target - forward_kinematics(links, q)
    return q if np.linalg.norm(e) <= NEWTON_TOL * reach else None


def _at_limit_outward(q: float, dq: float, lim: JointLimits) -> bool:
    if lim.is_full:
        return False
    offset = float(interval_offset(q, lim.lower))
    at_lower = offset <= AT_LIMIT or offset >= TWO_PI - AT_LIMIT
    at_upper = abs(offset - lim.span) <= AT_LIMIT
    return (at_lower and dq < 0) or (at_upper and dq > 0)


def _dls(
    links: tuple[float, float, float],
    box: Sequence[JointLimits],
    q: Array,
    target: Array,
    reach: float,
) -> Array:
    """Damped least squares toward ``target``, clamped into ``box``; the best pose found."""
    q = clamp_pose(q, box)
    err = float(np.linalg.norm(target - forward_kinematics(links, q)))
    damping = DLS_DAMPING * reach
    for _ in range(DLS_ITERS):
        e = target - forward_kinematics(links, q)
        jac = jacobian(links, q)
        active = np.ones(N_JOINTS, dtype=bool)
        dq = np.zeros(N_JOINTS)
        for _ in range(N_JOINTS):
            ja = jac * active
            dq = ja.T @ np.linalg.solve(ja @ ja.T + damping**2 * np.eye(2), e)
            blocked = np.array(
                [active[k] and _at_limit_outward(q[k], dq[k], box[k]) for k in range(N_JOINTS)]
            )
            if not blocked.any():
                break
            active &= ~blocked
            dq = np.zeros(N_JOINTS)
        size = float(np.max(np.abs(dq)))
        if size > MAX_JOINT_STEP:
            dq *= MAX_JOINT_STEP / size
        if size <= MIN_JOINT_STEP:
            break
        q_new = clamp_pose(q + dq, box)
        err_new = float(np.linalg.norm(target - forward_kinematics(links, q_new)))
        if err_new < err:
            q, err = q_new, err_new
            damping = max(0.5 * damping, DLS_MIN_DAMPING * reach)
        else:
            damping *= 4.0
    return q


def ik_follow(
    links: Sequence[float],
    limits: Sequence[LimitEntry],
    q_current: npt.ArrayLike,
    target: npt.ArrayLike,
) -> tuple[Array, bool]:
    """Move the arm's end effector to ``target`` without leaving ``limits``.

    If the pre-image of ``target`` meets the box (``preimage(links, target,
    physical=limits)`` is not empty), the configuration returned is the nearer
    (in wrapped distance to ``q_current``) of the nearest pre-image sample and
    a local minimum-norm Newton projection from ``q_current`` (which makes a
    drag smooth). Otherwise a damped least-squares iteration from
    ``q_current``, with the joints clamped into their intervals every step,
    brings the end effector as close as it gets (never farther than it
    started).

    Parameters
    ----------
    links : sequence of 3 floats
    limits : sequence of 3 JointLimits or None
        The box to stay in (the artificial limits), radians; ``None`` is the
        full circle.
    q_current : array_like, shape (3,)
        The current pose in radians; clamped into ``limits`` first.
    target : array_like, shape (2,)
        In link-length units.

    Returns
    -------
    q : ndarray, shape (3,)
        Radians inside ``limits`` (wrapped to ``[-pi, pi)``, except an angle
        exactly on a limit, which is that limit's value).
    reached : bool
        Whether ``f(q) = target`` (to rounding).

    Examples
    --------
    >>> q, ok = ik_follow([1, 1, 1], [(-1, 1)] * 3, [0.0, 0.0, 0.0], [2.9, 0.0])
    >>> ok, np.allclose(forward_kinematics([1, 1, 1], q), [2.9, 0.0])
    (True, True)
    >>> q, ok = ik_follow([1, 1, 1], [(-1, 1)] * 3, [0.0, 0.5, 0.0], [0.0, -3.5])
    >>> ok, round(float(q[0]), 6)  # out of reach: joint 1 ends on its lower limit
    (False, -1.0)
    """
    lengths = check.link_lengths(links)
    box = check.joint_limits(limits)
    q0 = clamp_pose(check.configuration(q_current, "q_current"), box)
    x = check.vector(target, "target", 2)
    reach = float(sum(lengths))
    manifolds = preimage(lengths, x, physical=list(box))
    if manifolds:
        samples = np.concatenate([m.q for m in manifolds])
        dist = _angular_distance(samples, q0)
        best = samples[int(np.argmin(dist))]
        best_dist = float(dist.min())
        local = _project_newton(lengths, q0, x, reach)
        if local is not None:
            clamped = clamp_pose(local, box)
            if np.all(np.abs(clamped - local) <= AT_LIMIT):
                d_local = float(_angular_distance(clamped, q0))
                if d_local <= best_dist:
                    best = clamped
        return clamp_pose(wrap_angle(best), box), True
    q = _dls(lengths, box, q0, x, reach)
    return clamp_pose(wrap_angle(q), box), False
