"""The robot description: link lengths, joint limits and the failure set.

Everything in this module is in radians and in the units of the link
lengths, except the :meth:`Robot.from_degrees` constructor, which is where
degrees given by a user are checked and converted, once.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .names import N_JOINTS, REGION_NAMES
from .tolerances import TWO_PI

__all__ = ["JointLimits", "Robot", "N_JOINTS", "REGION_NAMES"]


# A range may exceed 360 degrees by this much (rounding of user input) and
# still count as the full circle.
_FULL_SLACK_DEG = 1e-9


@dataclass(frozen=True)
class JointLimits:
    """A closed joint interval ``[lower, upper]`` in radians, ``upper - lower <= 2 pi``.

    The interval is circular: ``lower = 170 deg, upper = 190 deg`` crosses +-180 degrees.
    A span of ``2 pi`` is a joint that turns freely.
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
        if start > TWO_PI - 1e-12:
            start = 0.0
        return start + other.span <= self.span + 1e-12

    @classmethod
    def full(cls) -> JointLimits:
        """The full circle ``[-pi, pi]``: a joint without limits."""
        return cls(-math.pi, math.pi)


def _check_number(value: object, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise TypeError(f"{field} must be a number, got {value!r}") from None
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{field} must be a finite number, got {value!r}")
    return value


def _check_pair(pair: object, field: str) -> tuple[float, float]:
    if isinstance(pair, (str, bytes)) or not hasattr(pair, "__len__") or len(pair) != 2:
        raise ValueError(f"{field} must be a pair (lo, hi) in degrees, got {pair!r}")
    lo = _check_number(pair[0], f"{field} lo")
    hi = _check_number(pair[1], f"{field} hi")
    if lo > hi:
        raise ValueError(f"{field}: lo must be <= hi, got lo={lo!r}, hi={hi!r}")
    if hi - lo > 360.0 + _FULL_SLACK_DEG:
        raise ValueError(
            f"{field}: a joint range spans at most 360 degrees, got lo={lo!r}, hi={hi!r} "
            f"(span {hi - lo!r})"
        )
    return lo, hi


def _limits_from_degrees(lo: float, hi: float) -> JointLimits:
    if hi - lo >= 360.0:
        return JointLimits(math.radians(lo), math.radians(lo) + TWO_PI)
    return JointLimits(math.radians(lo), math.radians(hi))


def _check_joint_list(values: object, field: str) -> list[object]:
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise ValueError(f"{field} must be a sequence of {N_JOINTS} entries, got {values!r}")
    if len(values) != N_JOINTS:
        raise ValueError(
            f"{field} must have {N_JOINTS} entries (one per joint), got {len(values)}: {values!r}"
        )
    return list(values)


@dataclass(frozen=True)
class Robot:
    """A planar 3R arm with artificial limits, optional physical limits and a failure set.

    Build it with :meth:`Robot.from_degrees` (checked input in degrees) or
    :meth:`Robot.from_radians`.

    Attributes
    ----------
    links : tuple of float
        Link lengths ``(l1, l2, l3)``, all positive.
    artificial : tuple of JointLimits
        Artificial limits ``A_i`` (radians), imposed before any failure.
    physical : tuple of JointLimits or None
        Physical limits ``B_i`` (radians); ``None`` for a joint that turns freely.
    failures : tuple of int
        The failure-prone joints, a sorted subset of ``(1, 2, 3)``.
    """

    links: tuple[float, float, float]
    artificial: tuple[JointLimits, JointLimits, JointLimits]
    physical: tuple[JointLimits | None, JointLimits | None, JointLimits | None]
    failures: tuple[int, ...]

    @classmethod
    def from_degrees(
        cls,
        links: Sequence[float],
        artificial: Sequence[Sequence[float]],
        physical: Sequence[Sequence[float] | None] | None = None,
        failures: Sequence[int] = (1, 2, 3),
    ) -> Robot:
        """Check user input given in degrees and build the robot.

        Parameters
        ----------
        links : sequence of 3 floats
            Link lengths, positive and finite.
        artificial : sequence of 3 pairs
            Artificial limits ``(lo, hi)`` in degrees per joint, ``lo <= hi``,
            ``hi - lo <= 360``. Ranges may cross +-180 degrees (``(170, 190)``).
        physical : None or sequence of 3 (pair or None)
            Physical limits in degrees per joint, ``None`` for a free joint.
            ``None`` alone means no physical limits on any joint.
        failures : sequence of int
            Joints (1, 2, 3) that may lock.

        Raises
        ------
        ValueError
            For NaN or infinite numbers, non-positive lengths, ``lo > hi``,
            ranges over 360 degrees, artificial limits outside physical ones,
            unknown joints in ``failures``, or a wrong number of joints.

        Examples
        --------
        >>> Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)]).failures
        (1, 2, 3)
        >>> Robot.from_degrees([1, 0, 1], [(0, 1)] * 3)
        Traceback (most recent call last):
        ...
        ValueError: links[1] (l2) must be positive, got 0.0
        """
        link_list = _check_joint_list(links, "links")
        lengths = []
        for k, value in enumerate(link_list):
            length = _check_number(value, f"links[{k}] (l{k + 1})")
            if length <= 0.0:
                raise ValueError(f"links[{k}] (l{k + 1}) must be positive, got {length!r}")
            lengths.append(length)

        art_list = _check_joint_list(artificial, "artificial")
        art = []
        for k, pair in enumerate(art_list):
            lo, hi = _check_pair(pair, f"artificial[{k}] (joint {k + 1})")
            art.append(_limits_from_degrees(lo, hi))

        phys: list[JointLimits | None] = [None, None, None]
        if physical is not None:
            phys_list = _check_joint_list(physical, "physical")
            for k, pair in enumerate(phys_list):
                if pair is None:
                    continue
                lo, hi = _check_pair(pair, f"physical[{k}] (joint {k + 1})")
                phys[k] = _limits_from_degrees(lo, hi)

        for k in range(N_JOINTS):
            b = phys[k]
            if b is not None and not b.contains_interval(art[k]):
                a_deg = (math.degrees(art[k].lower), math.degrees(art[k].upper))
                b_deg = (math.degrees(b.lower), math.degrees(b.upper))
                raise ValueError(
                    f"artificial[{k}] (joint {k + 1}) = ({a_deg[0]:g}, {a_deg[1]:g}) deg must lie "
                    f"inside physical[{k}] = ({b_deg[0]:g}, {b_deg[1]:g}) deg"
                )

        if isinstance(failures, (str, bytes)) or not isinstance(failures, Sequence):
            try:
                failures = list(failures)  # type: ignore[call-overload]
            except TypeError:
                raise ValueError(
                    f"failures must be a collection of joints from (1, 2, 3), got {failures!r}"
                ) from None
        fails = set()
        for joint in failures:
            if isinstance(joint, bool) or joint not in (1, 2, 3):
                raise ValueError(f"failures: unknown joint {joint!r}; valid joints are 1, 2, 3")
            fails.add(int(joint))
        return cls(
            links=(lengths[0], lengths[1], lengths[2]),
            artificial=(art[0], art[1], art[2]),
            physical=(phys[0], phys[1], phys[2]),
            failures=tuple(sorted(fails)),
        )

    @classmethod
    def from_radians(
        cls,
        links: Sequence[float],
        artificial: Sequence[Sequence[float]],
        physical: Sequence[Sequence[float] | None] | None = None,
        failures: Sequence[int] = (1, 2, 3),
    ) -> Robot:
        """Like :meth:`from_degrees`, with every angle in radians."""

        def deg(pair: Sequence[float] | None) -> tuple[float, float] | None:
            if pair is None:
                return None
            if isinstance(pair, Sequence) and len(pair) == 2:
                return (math.degrees(float(pair[0])), math.degrees(float(pair[1])))
            return pair  # type: ignore[return-value]  # let from_degrees report it

        art = [deg(p) for p in artificial]
        phys = None if physical is None else [deg(p) for p in physical]
        return cls.from_degrees(links, art, phys, failures)  # type: ignore[arg-type]

    @property
    def reach(self) -> float:
        """The largest distance from the base: ``l1 + l2 + l3``."""
        return float(sum(self.links))

    def healthy_limits(self, joint: int) -> JointLimits:
        """Range of joint ``joint`` (1-based) once the artificial limits are released."""
        b = self.physical[joint - 1]
        return JointLimits.full() if b is None else b

    def ranges_locked(self, locked: int) -> tuple[JointLimits, JointLimits, JointLimits]:
        """Joint ranges once joint ``locked`` fails: ``A_locked`` for it, ``B_j`` for the rest."""
        out = [self.healthy_limits(j) for j in (1, 2, 3)]
        out[locked - 1] = self.artificial[locked - 1]
        return (out[0], out[1], out[2])

    def to_degrees(self) -> dict[str, object]:
        """The robot as plain data in degrees (for JSON, titles and the GUI)."""

        def pair(lim: JointLimits | None) -> list[float] | None:
            if lim is None:
                return None
            return [round(math.degrees(lim.lower), 10), round(math.degrees(lim.upper), 10)]

        return {
            "links": list(self.links),
            "artificial": [pair(a) for a in self.artificial],
            "physical": [pair(b) for b in self.physical],
            "failures": list(self.failures),
        }
