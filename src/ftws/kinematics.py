"""Forward kinematics, Jacobian, canonical null vector and the closed-form 2R inverse.

All angles are in radians; lengths are in the units of ``links``. Batches put
the batch axes first: configurations are ``(..., 3)``, points ``(..., 2)``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

__all__ = [
    "forward_kinematics",
    "joint_positions",
    "jacobian",
    "null_vector",
    "ik_2r",
]

Array = npt.NDArray[np.float64]
#: Link lengths: a sequence of 3 floats or an array of shape (3,).
Links = Sequence[float] | npt.NDArray[np.floating]


def _links(links: Links) -> tuple[float, float, float]:
    l1, l2, l3 = links
    return float(l1), float(l2), float(l3)


def forward_kinematics(links: Links, q: npt.ArrayLike) -> Array:
    """End-effector position ``f(q)`` of a planar 3R arm.

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths ``(l1, l2, l3)``.
    q : array_like, shape (..., 3)
        Joint angles in radians.

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> forward_kinematics([1, 2, 1], [0, 0, 0])
    array([4., 0.])
    """
    l1, l2, l3 = _links(links)
    q = np.asarray(q, dtype=float)
    a1 = q[..., 0]
    a2 = a1 + q[..., 1]
    a3 = a2 + q[..., 2]
    # Written into one array (np.stack costs more than the arithmetic on small batches).
    out = np.empty(q.shape[:-1] + (2,))
    out[..., 0] = l1 * np.cos(a1) + l2 * np.cos(a2) + l3 * np.cos(a3)
    out[..., 1] = l1 * np.sin(a1) + l2 * np.sin(a2) + l3 * np.sin(a3)
    return out


def joint_positions(links: Links, q: npt.ArrayLike) -> Array:
    """Positions of the base, joints 2 and 3 and the end effector.

    Parameters
    ----------
    links : sequence of 3 floats
    q : array_like, shape (..., 3)
        Joint angles in radians.

    Returns
    -------
    ndarray, shape (..., 4, 2)

    Examples
    --------
    >>> joint_positions([1, 1, 1], [0, np.pi / 2, 0]).round(12)[-1]
    array([1., 2.])
    """
    l1, l2, l3 = _links(links)
    q = np.asarray(q, dtype=float)
    angles = np.cumsum(q, axis=-1)
    steps = np.stack([np.cos(angles), np.sin(angles)], axis=-1) * np.array([l1, l2, l3])[:, None]
    zero = np.zeros(q.shape[:-1] + (1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def jacobian(links: Links, q: npt.ArrayLike) -> Array:
    """The 2x3 Jacobian ``df/dq``.

    Parameters
    ----------
    links : sequence of 3 floats
    q : array_like, shape (..., 3)
        Joint angles in radians.

    Returns
    -------
    ndarray, shape (..., 2, 3)

    Examples
    --------
    >>> jacobian([1, 1, 1], [np.pi / 2, 0, 0]).round(12) + 0.0
    array([[-3., -2., -1.],
           [ 0.,  0.,  0.]])
    """
    l1, l2, l3 = _links(links)
    q = np.asarray(q, dtype=float)
    a1 = q[..., 0]
    a2 = a1 + q[..., 1]
    a3 = a2 + q[..., 2]
    s = [l1 * np.sin(a1), l2 * np.sin(a2), l3 * np.sin(a3)]
    c = [l1 * np.cos(a1), l2 * np.cos(a2), l3 * np.cos(a3)]
    row_x = np.stack([-(s[0] + s[1] + s[2]), -(s[1] + s[2]), -s[2]], axis=-1)
    row_y = np.stack([c[0] + c[1] + c[2], c[1] + c[2], c[2]], axis=-1)
    return np.stack([row_x, row_y], axis=-2)


def null_vector(links: Links, q: npt.ArrayLike) -> Array:
    """Canonical null vector ``nJ`` of the Jacobian (the paper's eq. 10).

    ``nJ = (l2 l3 s3, -l2 l3 s3 - l1 l3 s23, l1 l2 s2 + l1 l3 s23)``; it is zero
    exactly at the kinematic singularities (q2, q3 in {0, pi}), and
    ``jacobian(q) @ nJ = 0`` everywhere.

    Parameters
    ----------
    links : sequence of 3 floats
    q : array_like, shape (..., 3)
        Joint angles in radians (only q2 and q3 matter).

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> null_vector([1, 2, 1], [0.3, 0.0, np.pi]).round(12) + 0.0
    array([0., 0., 0.])
    """
    l1, l2, l3 = _links(links)
    q = np.asarray(q, dtype=float)
    s2 = np.sin(q[..., 1])
    s3 = np.sin(q[..., 2])
    s23 = np.sin(q[..., 1] + q[..., 2])
    return np.stack(
        [l2 * l3 * s3, -l2 * l3 * s3 - l1 * l3 * s23, l1 * l2 * s2 + l1 * l3 * s23], axis=-1
    )


def ik_2r(a: npt.ArrayLike, b: npt.ArrayLike, target: npt.ArrayLike) -> tuple[Array, Array, Array]:
    """Closed-form inverse of a 2R arm with links ``a``, ``b`` based at the origin.

    Parameters
    ----------
    a, b : array_like
        Link lengths (broadcast against ``target[..., 0]``).
    target : array_like, shape (..., 2)
        Points to reach.

    Returns
    -------
    alpha1, alpha2 : ndarray, shape (..., 2)
        Absolute angle of link ``a`` and relative angle of link ``b``, in
        radians, for the two elbow branches (``alpha2 >= 0`` first). NaN where
        unreachable.
    reachable : ndarray of bool, shape (...)
        ``|a - b| <= |target| <= a + b`` (and a link length positive).

    Examples
    --------
    >>> a1, a2, ok = ik_2r(1.0, 1.0, [2.0, 0.0])  # at full stretch both branches agree
    >>> bool(ok), (a1 + 0.0).tolist(), (a2 + 0.0).tolist()
    (True, [0.0, 0.0], [0.0, 0.0])
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    target = np.asarray(target, dtype=float)
    x = target[..., 0]
    y = target[..., 1]
    r2 = x * x + y * y
    denom = 2.0 * a * b
    with np.errstate(divide="ignore", invalid="ignore"):
        c = (r2 - a * a - b * b) / denom
    reachable = (denom > 0) & (c >= -1.0) & (c <= 1.0)
    up = np.arccos(np.where(reachable, c, np.nan))  # within [-1, 1] where reachable
    alpha2 = np.empty(up.shape + (2,))
    alpha2[..., 0] = up
    alpha2[..., 1] = -up
    bb = b[..., None] if b.ndim else b
    aa = a[..., None] if a.ndim else a
    base = np.arctan2(y, x)[..., None]
    alpha1 = base - np.arctan2(bb * np.sin(alpha2), aa + bb * np.cos(alpha2))
    return alpha1, alpha2, reachable
