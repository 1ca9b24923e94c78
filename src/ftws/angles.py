"""Angle wrapping and circular intervals: the only place angles are wrapped."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .tolerances import TWO_PI

__all__ = ["wrap_angle", "interval_offset", "in_interval"]


def wrap_angle(q: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Wrap angles in radians to the interval ``[-pi, pi)``.

    Examples
    --------
    >>> float(wrap_angle(3 * np.pi / 2)) == -np.pi / 2
    True
    """
    q = np.asarray(q, dtype=float)
    return (q + np.pi) % TWO_PI - np.pi


def interval_offset(q: npt.ArrayLike, lower: float) -> npt.NDArray[np.float64]:
    """Return ``(q - lower) mod 2 pi`` in ``[0, 2 pi)``: where ``q`` sits after ``lower``.

    Examples
    --------
    >>> float(interval_offset(-np.pi / 2, np.pi / 2)) == np.pi
    True
    """
    return np.mod(np.asarray(q, dtype=float) - lower, TWO_PI)


def in_interval(q: npt.ArrayLike, lower: float, span: float) -> npt.NDArray[np.bool_]:
    """Test whether angles ``q`` (radians) lie on the circular interval ``[lower, lower + span]``.

    A span of ``2 pi`` or more is the full circle.

    Examples
    --------
    >>> bool(in_interval(np.pi, 3.0, 0.5))  # the interval crosses +-180 degrees
    True
    >>> bool(in_interval(0.0, 3.0, 0.5))
    False
    """
    if span >= TWO_PI:
        return np.ones(np.shape(q), dtype=bool)
    return interval_offset(q, lower) <= span
