"""Angle wrapping and circular intervals (:class:`JointLimits`): the only place angles wrap."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .tolerances import LIMITS_ROUNDING, TWO_PI

__all__ = ["JointLimits", "wrap_angle", "interval_offset", "angle_offset", "in_interval"]

#: Up to this many angles, :func:`interval_offset` reduces them all in one call.
_SMALL = 64


def wrap_angle(q: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Wrap angles in radians to the interval ``[-pi, pi)``.

    Examples
    --------
    >>> float(wrap_angle(3 * np.pi / 2)) == -np.pi / 2
    True
    """
    q = np.asarray(q, dtype=float)
    return (q + np.pi) % TWO_PI - np.pi


def interval_offset(q: npt.ArrayLike, lower: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Return ``(q - lower) mod 2 pi`` in ``[0, 2 pi)``: where ``q`` sits after ``lower``.

    Examples
    --------
    >>> float(interval_offset(-np.pi / 2, np.pi / 2)) == np.pi
    True
    """
    u = np.subtract(q, lower, dtype=float)
    if u.size <= _SMALL:
        # A few entries: NaN costs nothing noticeable; infinities give NaN quietly.
        with np.errstate(invalid="ignore"):
            return np.mod(u, TWO_PI)
    finite = np.isfinite(u)
    if finite.all():
        return np.mod(u, TWO_PI)
    # np.mod is about ten times slower on NaN (often half of a breakpoint array):
    # reduce the finite entries only; the others stay NaN, as np.mod leaves them.
    out = np.full(u.shape, np.nan)
    out[finite] = np.mod(u[finite], TWO_PI)
    return out


def angle_offset(q: float, lower: float) -> float:
    """:func:`interval_offset` of one angle, in plain Python (no numpy call per value).

    Python's ``%`` on floats is numpy's ``mod``: the two give the same float.

    Examples
    --------
    >>> angle_offset(-np.pi / 2, np.pi / 2) == float(interval_offset(-np.pi / 2, np.pi / 2))
    True
    """
    return (float(q) - float(lower)) % TWO_PI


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


@dataclass(frozen=True)
class JointLimits:
    """A closed joint interval ``[lower, upper]`` in radians, ``upper - lower <= 2 pi``.

    The interval is circular: ``lower = 170 deg, upper = 190 deg`` crosses +-180 degrees.
    A span of ``2 pi`` is a joint that turns freely.

    Examples
    --------
    >>> JointLimits(-1.0, 1.0).contains_interval(JointLimits(0.0, 0.5))
    True
    >>> JointLimits.full().is_full, JointLimits.full().ends()
    (True, ())
    """

    lower: float
    upper: float

    @property
    def span(self) -> float:
        """Width of the interval in radians (``2 pi`` for a full circle)."""
        return min(self.upper - self.lower, TWO_PI)

    @property
    def is_full(self) -> bool:
        """Whether the interval is the whole circle."""
        return self.upper - self.lower >= TWO_PI

    def ends(self) -> tuple[float, ...]:
        """The limit angles a joint can stop at: none for a full circle."""
        if self.is_full:
            return ()
        if self.upper == self.lower:
            return (self.lower,)
        return (self.lower, self.upper)

    def contains_interval(self, other: JointLimits) -> bool:
        """Whether ``other`` lies inside this interval (modulo ``2 pi``)."""
        if self.is_full:
            return True
        if other.is_full:
            return False
        start = (other.lower - self.lower) % TWO_PI
        # Tolerate rounding of limits given in degrees.
        if start > TWO_PI - LIMITS_ROUNDING:
            start = 0.0
        return start + other.span <= self.span + LIMITS_ROUNDING

    @classmethod
    def full(cls) -> JointLimits:
        """The full circle ``[-pi, pi]``: a joint without limits."""
        return cls(-math.pi, math.pi)
