"""An independent brute-force reference: membership of grid points by dense angle sampling.

This module knows nothing of boundaries, breakpoints or the rest of the
engine. It decides membership straight from definitions (1)-(4) of the
paper with the closed forms of ``MATH.md``: one joint is held at each of
``samples`` evenly spaced angles of its range (ends included), the other two
form a 2R arm solved in closed form (both elbow branches), and

* ``x in W0`` when, holding *any one* of the three joints at *some* sampled
  angle of its artificial range, the other two reach ``x`` within theirs
  (each sampled success is a witness configuration in ``C_A``; trying all
  three joints keeps thin joint boxes from hiding the witnesses, since the
  self-motion always moves at least one joint at a rate of ``|nJ| / sqrt 3``);
* ``x in W_i`` when *every* sampled lock angle in ``A_i`` reaches ``x``
  with the other joints in their physical limits;
* ``WF = W0`` and every ``W_i``, ``i`` in the failure set.

Sampling makes it approximate near boundaries: a point can be misjudged only
if the set of lock angles that decides it is narrower than the sample
spacing ``h = span / (samples - 1)``, which mostly confines errors to a band
of width about ``reach * h`` around the true boundary. Not always: where the
set of points a 2R misses at one lock angle is thin in angle everywhere, a
window of failing lock angles narrower than ``h`` can span a wide band (W1
with both elbows a hair inside a gap of B2), so a disagreement far from any
boundary is judged again with finer samples. It is slow on purpose: it is
what the exact engine is checked and timed against.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .names import JOINTS, POST_FAILURE
from .robot import JointLimits, Robot

__all__ = ["reference_contains", "reference_grid", "reference_path", "sampling_band"]

Array = npt.NDArray[np.float64]
_CHUNK = 1 << 21  # points x samples evaluated at once
Limits = Sequence[JointLimits | None]


def _in_range(q: Array, lim: JointLimits | None) -> npt.NDArray[np.bool_]:
    if lim is None:
        return np.ones(q.shape, dtype=bool)
    lo, hi = lim.lower, lim.upper
    if hi - lo >= 2 * math.pi:
        return np.ones(q.shape, dtype=bool)
    return np.mod(q - lo, 2 * math.pi) <= hi - lo


def _two_link(
    a: Array, b: float | Array, x: Array, y: Array
) -> tuple[Array, Array, npt.NDArray[np.bool_]]:
    """Both elbow solutions of a 2R arm with links ``a``, ``b``: first angle, second angle, ok."""
    with np.errstate(divide="ignore", invalid="ignore"):
        c = (x * x + y * y - a * a - b * b) / (2 * a * b)
    ok = np.abs(c) <= 1.0
    e = np.arccos(np.clip(c, -1.0, 1.0))
    e = np.stack([e, -e])
    first = np.arctan2(y, x)[None] - np.arctan2(b * np.sin(e), a + b * np.cos(e))
    return first, e, ok


def _held(robot: Robot, held: int, theta: Array, x: Array, y: Array, limits: Limits):
    """Whether points (x, y) are reached with joint ``held`` at ``theta`` (arrays broadcast)."""
    l1, l2, l3 = robot.links
    if held == 1:
        bx, by = x - l1 * np.cos(theta), y - l1 * np.sin(theta)
        first, second, ok = _two_link(np.asarray(l2), l3, bx, by)
        qa, qb = first - theta, second
        ja, jb = 1, 2
    elif held == 2:
        sx, sy = l1 + l2 * np.cos(theta), l2 * np.sin(theta)
        s = np.hypot(sx, sy)
        first, second, ok = _two_link(s, l3, x, y)
        phi = np.arctan2(sy, sx)
        qa, qb = first - phi, second + phi - theta
        ja, jb = 0, 2
    else:
        tx, ty = l2 + l3 * np.cos(theta), l3 * np.sin(theta)
        t = np.hypot(tx, ty)
        first, second, ok = _two_link(np.asarray(l1), t, x, y)
        qa, qb = first, second - np.arctan2(ty, tx)
        ja, jb = 0, 1
    good = _in_range(qa, limits[ja]) & _in_range(qb, limits[jb])
    return ok & np.any(good, axis=0)


def _quantify(
    robot: Robot,
    held: int,
    points: Array,
    limits: Limits,
    samples: int,
    every: bool,
) -> npt.NDArray[np.bool_]:
    """Reachable for every (or some) sampled angle of joint ``held`` in its artificial range."""
    lim = robot.artificial[held - 1]
    span = min(lim.upper - lim.lower, 2 * math.pi)
    theta = lim.lower + np.linspace(0.0, span, samples)
    out = np.empty(len(points), dtype=bool)
    step = max(1, _CHUNK // samples)
    for start in range(0, len(points), step):
        p = points[start : start + step]
        x, y = p[:, 0:1], p[:, 1:2]
        hit = _held(robot, held, theta[None, :], x, y, limits)
        out[start : start + step] = hit.all(axis=1) if every else hit.any(axis=1)
    return out


def reference_contains(
    robot: Robot, points: npt.ArrayLike, samples: int = 721
) -> dict[str, npt.NDArray[np.bool_]]:
    """Brute-force membership of points in W0, W1, W2, W3 and WF.

    Parameters
    ----------
    robot : Robot
    points : array_like, shape (N, 2)
    samples : int
        Angles sampled over each held joint's artificial range (ends included).

    Returns
    -------
    dict
        Region name -> bool array of shape (N,).

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 1, 1], [(-180, 180)] * 3)
    >>> reference_contains(robot, [[0.5, 0.0], [3.5, 0.0]])["W0"].tolist()
    [True, False]
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    w0 = np.zeros(len(pts), dtype=bool)
    for held in JOINTS:
        todo = ~w0
        w0[todo] = _quantify(robot, held, pts[todo], robot.artificial, samples, every=False)
    out = {"W0": w0}
    for i, name in zip(JOINTS, POST_FAILURE):
        out[name] = _quantify(robot, i, pts, robot.physical, samples, every=True)
    wf = out["W0"].copy()
    for i in robot.failures:
        wf &= out[POST_FAILURE[i - 1]]
    out["WF"] = wf
    return out


def reference_grid(
    robot: Robot, n: int = 512, samples: int = 721, margin: float = 1.05
) -> tuple[Array, Array, dict[str, npt.NDArray[np.bool_]], float]:
    """Classify an ``n`` x ``n`` grid of cell centres covering the reach disc.

    Returns
    -------
    xs, ys : ndarray, shape (n,)
        Grid coordinates.
    masks : dict
        Region name -> bool array of shape (n, n), indexed ``[iy, ix]``.
    cell_area : float
        Area of one grid cell, so ``masks[name].sum() * cell_area`` estimates the area.
    """
    half = margin * robot.reach
    h = 2 * half / n
    xs = np.asarray(-half + h * (np.arange(n) + 0.5), dtype=float)
    gx, gy = np.meshgrid(xs, xs)
    flat = reference_contains(robot, np.stack([gx.ravel(), gy.ravel()], axis=1), samples)
    return xs, xs.copy(), {k: v.reshape(n, n) for k, v in flat.items()}, h * h


def sampling_band(robot: Robot, samples: int) -> float:
    """Width of the band about a true boundary inside which sampling may misjudge a point.

    A point is misjudged only when the lock angles deciding it form an
    interval narrower than the sample spacing ``h``; moving one joint by ``h``
    moves the arm's tip by at most ``reach * h``.
    """
    spans = [min(a.upper - a.lower, 2 * math.pi) for a in robot.artificial]
    h = max(spans) / max(samples - 1, 1)
    return robot.reach * h


def _healthy_solutions(robot: Robot, held: int, theta: Array, x: Array, y: Array):
    """Both elbow solutions of the healthy joints, joint ``held`` at ``theta``: (2, ...) each."""
    l1, l2, l3 = robot.links
    if held == 1:
        first, second, ok = _two_link(
            np.asarray(l2), l3, x - l1 * np.cos(theta), y - l1 * np.sin(theta)
        )
        return first - theta, second, ok, (1, 2)
    if held == 2:
        sx, sy = l1 + l2 * np.cos(theta), l2 * np.sin(theta)
        phi = np.arctan2(sy, sx)
        first, second, ok = _two_link(np.hypot(sx, sy), l3, x + 0 * theta, y + 0 * theta)
        return first - phi, second + phi - theta, ok, (0, 2)
    tx, ty = l2 + l3 * np.cos(theta), l3 * np.sin(theta)
    first, second, ok = _two_link(np.asarray(l1), np.hypot(tx, ty), x + 0 * theta, y + 0 * theta)
    return first, second - np.arctan2(ty, tx), ok, (0, 1)


def reference_path(
    robot: Robot, path: npt.ArrayLike, joint: int, samples: int = 721, spacing: float | None = None
) -> tuple[Array, npt.NDArray[np.bool_], Array]:
    """Brute force, per lock angle: whether the healthy joints follow a path after ``joint`` locks.

    For ``samples`` evenly spaced lock angles of ``A_joint`` (ends included),
    the path is sampled at its vertices and at points at most ``spacing``
    apart between them. From each of the two elbow solutions at the first
    point, the healthy joints are traced by continuity: at each next point the
    solution nearest (in joint space, modulo 2 pi) to the previous one is
    taken. A trace is alive while the point is reachable and both healthy
    joints are within their physical limits. No breakpoints, no branch labels.

    Parameters
    ----------
    robot : Robot
    path : array_like, shape (N, 2)
    joint : int
        The locked joint, 1, 2 or 3.
    samples : int
        Lock angles sampled over ``A_joint``.
    spacing : float, optional
        Largest distance between path samples; default the path length / 2000.

    Returns
    -------
    theta : ndarray, shape (samples,)
        The sampled lock angles (radians).
    followable : ndarray of bool, shape (samples,)
        Some trace is alive at every path sample.
    broken_at : ndarray, shape (samples,)
        Arc length of the first path sample where the trace that lasts
        longest dies (the path's length when followable). The true break lies
        between the previous sample and this one.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 1, 1], [(0, 0)] * 3)
    >>> _, ok, at = reference_path(robot, [[1.5, 0.0], [3.5, 0.0]], 1, samples=1, spacing=0.1)
    >>> bool(ok[0]), round(float(at[0]), 9)  # x = 3 is the reach: the sample at 3.1 fails
    (False, 1.6)
    """
    xy = np.asarray(path, dtype=float).reshape(-1, 2)
    seg = np.hypot(*np.diff(xy, axis=0).T)
    h = float(seg.sum()) / 2000 if spacing is None else float(spacing)
    pts = [xy[:1]]
    for k, length in enumerate(seg):
        n = max(1, math.ceil(length / h))
        u = np.arange(1, n + 1)[:, None] / n
        pts.append(xy[k] + u * (xy[k + 1] - xy[k]))
    pts_all = np.concatenate(pts)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts_all, axis=0).T))])
    lim = robot.artificial[joint - 1]
    theta = lim.lower + np.linspace(0.0, min(lim.upper - lim.lower, 2 * math.pi), samples)

    def inside(qa: Array, qb: Array, idx: tuple[int, int]) -> npt.NDArray[np.bool_]:
        return _in_range(qa, robot.physical[idx[0]]) & _in_range(qb, robot.physical[idx[1]])

    def wrap(d: Array) -> Array:
        return (d + math.pi) % (2 * math.pi) - math.pi

    # Every solution at every (point, lock angle) at once: (2, M, K); then trace.
    qa, qb, ok, idx = _healthy_solutions(
        robot, joint, theta[None, :], pts_all[:, :1], pts_all[:, 1:]
    )
    usable = ok[None] & inside(qa, qb, idx)
    cols = np.arange(samples)
    best = np.full(samples, -1)
    followable = np.zeros(samples, dtype=bool)
    for start in (0, 1):
        prev_a, prev_b = qa[start, 0], qb[start, 0]
        alive = usable[start, 0].copy()
        last = np.where(alive, 0, -1)
        for m in range(1, len(pts_all)):
            dist = wrap(qa[:, m] - prev_a) ** 2 + wrap(qb[:, m] - prev_b) ** 2
            pick = np.argmin(np.where(np.isnan(dist), np.inf, dist), axis=0)
            prev_a, prev_b = qa[pick, m, cols], qb[pick, m, cols]
            alive &= usable[pick, m, cols]
            last = np.where(alive, m, last)
        best = np.maximum(best, last)
        followable |= alive
    broken_at = np.where(followable, s[-1], s[np.minimum(best + 1, len(s) - 1)])
    return theta, followable, broken_at
