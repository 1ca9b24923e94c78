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
spacing ``h = span / (samples - 1)``, which confines errors to a band of
width about ``reach * h`` around the true boundary. It is slow on purpose:
it is what the exact engine is checked and timed against.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .names import JOINTS, POST_FAILURE
from .robot import JointLimits, Robot

__all__ = ["reference_contains", "reference_grid", "sampling_band"]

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
