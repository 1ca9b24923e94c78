"""The robot: :class:`Robot` (radians, checked) and :class:`Design` (degrees, as a user gives it).

A :class:`Robot` is what the engine computes with: link lengths, artificial
limits ``A_i`` and physical limits ``B_i`` as :class:`JointLimits` in
radians, and the failure set. A :class:`Design` is the same robot as plain
data in degrees, the one record for a robot at the user-facing edges: the
GUI edits it and saves it (:meth:`Design.to_dict`, the ``"ftws-design"``
file format), :func:`ftws.optimize` returns one, and the CLI prints one.
Degrees turn into radians once, in :meth:`Robot.from_degrees`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from . import validation as check
from .angles import JointLimits
from .names import JOINTS, N_JOINTS, REGION_NAMES
from .tolerances import TWO_PI

__all__ = [
    "DESIGN_FORMAT",
    "DESIGN_VERSION",
    "Design",
    "JointLimits",
    "N_JOINTS",
    "REGION_NAMES",
    "Robot",
]

#: Tag and version written into saved design files.
DESIGN_FORMAT = "ftws-design"
DESIGN_VERSION = 1

Pair = tuple[float, float]


def _limits_from_degrees(lo: float, hi: float) -> JointLimits:
    if hi - lo >= 360.0:
        return JointLimits(math.radians(lo), math.radians(lo) + TWO_PI)
    return JointLimits(math.radians(lo), math.radians(hi))


@dataclass(frozen=True)
class Robot:
    """A planar 3R arm with artificial limits, optional physical limits and a failure set.

    Build it with :meth:`Robot.from_degrees` (checked input in degrees) or
    :meth:`Design.to_robot`; :meth:`design` gives it back in degrees.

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
        failures: Sequence[int] = JOINTS,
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
        lengths = check.link_lengths(links)
        art = []
        for k, pair in enumerate(check.entries(artificial, "artificial")):
            lo, hi = check.range_deg(pair, f"artificial[{k}] (joint {k + 1})")
            art.append(_limits_from_degrees(lo, hi))

        phys: list[JointLimits | None] = [None] * N_JOINTS
        if physical is not None:
            for k, pair in enumerate(check.entries(physical, "physical")):
                if pair is None:
                    continue
                lo, hi = check.range_deg(pair, f"physical[{k}] (joint {k + 1})")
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
        fails = check.failure_set(failures)
        return cls(
            links=(lengths[0], lengths[1], lengths[2]),
            artificial=(art[0], art[1], art[2]),
            physical=(phys[0], phys[1], phys[2]),
            failures=fails,
        )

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
        out = [self.healthy_limits(j) for j in JOINTS]
        out[locked - 1] = self.artificial[locked - 1]
        return (out[0], out[1], out[2])

    def design(self) -> Design:
        """The robot in degrees, as a :class:`Design` (rounded to 10 decimals of a degree).

        Examples
        --------
        >>> Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (0, 360)]).design().artificial
        ((-11.0, 11.0), (-100.0, 100.0), (0.0, 360.0))
        """

        def deg(lim: JointLimits) -> Pair:
            return (round(math.degrees(lim.lower), 10), round(math.degrees(lim.upper), 10))

        return Design(
            links=self.links,
            artificial=(deg(self.artificial[0]), deg(self.artificial[1]), deg(self.artificial[2])),
            physical=_triple(None if b is None else deg(b) for b in self.physical),
            failures=self.failures,
        )

    def to_degrees(self) -> dict[str, object]:
        """The robot as plain data in degrees (for JSON, titles and the GUI).

        The untagged :meth:`Design.to_dict` of :meth:`design`.
        """
        return self.design().to_dict(tagged=False)


def _triple(values: Iterable[Any]) -> tuple[Any, ...]:
    out = tuple(values)
    if len(out) != N_JOINTS:
        raise ValueError(f"expected {N_JOINTS} entries (one per joint), got {len(out)}")
    return out


@dataclass(frozen=True)
class Design:
    """A planar 3R design in degrees: the record users, files, the GUI and the CLI exchange.

    No range checks happen here (a GUI may hold a design it is still
    editing); :meth:`to_robot` checks everything, as :func:`ftws.compute`
    does.

    Attributes
    ----------
    links : tuple of 3 float
        Link lengths ``(l1, l2, l3)``.
    artificial : tuple of 3 (lo, hi)
        Artificial limits per joint, in degrees.
    physical : tuple of 3 ((lo, hi) or None)
        Physical limits per joint in degrees, ``None`` for a free joint.
    failures : tuple of int
        The failure-prone joints, a sorted subset of ``(1, 2, 3)``.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> Design.from_json(d.to_json()) == d, d.to_robot().design() == d
    (True, True)
    """

    links: tuple[float, float, float]
    artificial: tuple[Pair, Pair, Pair]
    physical: tuple[Pair | None, Pair | None, Pair | None] = (None, None, None)
    failures: tuple[int, ...] = JOINTS

    @classmethod
    def from_values(
        cls,
        links: Sequence[float],
        artificial: Sequence[Sequence[float]],
        physical: Sequence[Sequence[float] | None] | None = None,
        failures: Sequence[int] = JOINTS,
    ) -> Design:
        """Build a design from plain sequences (no range checks; see :meth:`to_robot`).

        Examples
        --------
        >>> Design.from_values([1, 1, 1], [(-10, 10)] * 3).physical
        (None, None, None)
        """
        phys = [None] * N_JOINTS if physical is None else list(physical)
        return cls(
            links=_triple(float(x) for x in links),
            artificial=_triple((float(a[0]), float(a[1])) for a in artificial),
            physical=_triple(None if b is None else (float(b[0]), float(b[1])) for b in phys),
            failures=tuple(sorted({int(j) for j in failures})),
        )

    @classmethod
    def from_dict(cls, data: object, *, error: type[Exception] = ValueError) -> Design:
        """Read a design from plain data: :meth:`to_dict`'s, or ``Workspace.summary()["robot"]``.

        Checks the structure (keys, entry counts, numbers, ``lo <= hi``, known
        joints) and raises ``ValueError`` naming the field; ``error`` is
        raised for a value that is not a number (``ValueError`` by default,
        as a file reader wants). The engine's checks are :meth:`to_robot`'s.

        Examples
        --------
        >>> Design.from_dict({"links": [1, 2, 1], "artificial": [[-1, 1]] * 3}).failures
        (1, 2, 3)
        >>> Design.from_dict({"links": [1, 2], "artificial": [[-1, 1]] * 3})
        Traceback (most recent call last):
        ...
        ValueError: links must have 3 entries (one per joint), got 2: [1, 2]
        """
        if not isinstance(data, Mapping):
            raise ValueError(f"a design must be a JSON object, got {type(data).__name__}")
        fmt = data.get("format", DESIGN_FORMAT)
        if fmt != DESIGN_FORMAT:
            raise ValueError(f"format must be {DESIGN_FORMAT!r}, got {fmt!r}")
        version = data.get("version", DESIGN_VERSION)
        if version != DESIGN_VERSION:
            raise ValueError(f"version must be {DESIGN_VERSION}, got {version!r}")
        for key in ("links", "artificial"):
            if key not in data:
                raise ValueError(f"design is missing the key {key!r}")
        links = [
            check.number(v, f"links[{k}]", error=error)
            for k, v in enumerate(check.entries(data["links"], "links"))
        ]
        artificial = [
            check.pair(v, f"artificial[{k}]", unit="degrees", error=error)
            for k, v in enumerate(check.entries(data["artificial"], "artificial"))
        ]
        physical: list[Pair | None] = [None] * N_JOINTS
        if data.get("physical") is not None:
            physical = [
                None if v is None else check.pair(v, f"physical[{k}]", unit="degrees", error=error)
                for k, v in enumerate(check.entries(data["physical"], "physical"))
            ]
        failures_raw = data.get("failures", list(JOINTS))
        if not isinstance(failures_raw, list | tuple):
            raise ValueError(f"failures must be a list of joints {JOINTS}, got {failures_raw!r}")
        return cls.from_values(links, artificial, physical, check.failure_set(failures_raw))

    @classmethod
    def from_json(cls, text: str | bytes) -> Design:
        """Parse a saved design file (see :meth:`from_dict`).

        Examples
        --------
        >>> Design.from_json("[1, 2")
        Traceback (most recent call last):
        ...
        ValueError: design file is not valid JSON: Expecting ',' delimiter at line 1 column 6
        """
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise ValueError(
                f"design file is not valid JSON: {err.msg} at line {err.lineno} column {err.colno}"
            ) from None
        return cls.from_dict(data)

    @property
    def reach(self) -> float:
        """``l1 + l2 + l3``."""
        return float(sum(self.links))

    def compute_kwargs(self) -> dict[str, object]:
        """Keyword arguments for :func:`ftws.compute` (degrees, as it expects)."""
        physical = None if all(b is None for b in self.physical) else list(self.physical)
        return {
            "links": self.links,
            "artificial": list(self.artificial),
            "physical": physical,
            "failures": self.failures,
        }

    def to_robot(self) -> Robot:
        """The checked :class:`Robot` (radians); ``ValueError`` naming the field when invalid.

        Examples
        --------
        >>> Design.from_values([1, 2, 1], [(-11, 11), (100, -100), (0, 0)]).to_robot()
        Traceback (most recent call last):
        ...
        ValueError: artificial[1] (joint 2): lo must be <= hi, got lo=100.0, hi=-100.0
        """
        physical = None if all(b is None for b in self.physical) else self.physical
        return Robot.from_degrees(self.links, self.artificial, physical, self.failures)

    def to_dict(self, *, tagged: bool = True) -> dict[str, object]:
        """Return the design as plain JSON data, tagged with its format and version.

        ``tagged=False`` leaves the tag out (the ``"robot"`` entry of
        :meth:`ftws.Workspace.summary`); :meth:`from_dict` reads both.
        """
        out: dict[str, object] = (
            {"format": DESIGN_FORMAT, "version": DESIGN_VERSION} if tagged else {}
        )
        out.update(
            links=list(self.links),
            artificial=[list(a) for a in self.artificial],
            physical=[None if b is None else list(b) for b in self.physical],
            failures=list(self.failures),
        )
        return out

    def to_json(self) -> str:
        """Return the design as an indented JSON document."""
        return json.dumps(self.to_dict(), indent=2) + "\n"
