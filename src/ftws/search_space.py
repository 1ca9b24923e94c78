"""The optimiser's search space: how a parameter vector becomes a design, and back.

:func:`build_search_space` turns the options of :func:`ftws.optimize`
(symmetric limits or not, pinned joints, bounds, link lengths at a fixed
total) into a :class:`SearchSpace`: its box of bounds, the design of a
parameter vector (:meth:`SearchSpace.design`) and the parameters of a design
(:meth:`SearchSpace.params`). Angles are in degrees, as at every user edge.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import validation as check
from .names import JOINTS, N_JOINTS
from .robot import JointLimits, Robot
from .tolerances import FULL_CIRCLE_SLACK_DEG

__all__ = [
    "MIN_LINK_FRACTION",
    "JointSpace",
    "SearchSpace",
    "build_search_space",
    "normalise_physical",
]

#: With ``optimize_links``, no link is shorter than this fraction of the total length.
MIN_LINK_FRACTION = 0.02
# Searched limits are rounded to this many decimals of a degree (and lengths
# to _LINK_DECIMALS), so results print cleanly and repeat points are cached.
_DEG_DECIMALS = 6
_LINK_DECIMALS = 9

_FULL_DEG = 360.0
_HALF_DEG = 180.0

Pair = tuple[float, float]


def _joint_key(key: object, field: str) -> int:
    return check.failure_set([key], field)[0]


def _limits(pair: Pair) -> JointLimits:
    lo, hi = pair
    if hi - lo >= _FULL_DEG:
        return JointLimits(math.radians(lo), math.radians(lo) + 2 * math.pi)
    return JointLimits(math.radians(lo), math.radians(hi))


def _fmt(pair: Pair) -> str:
    return f"({pair[0]:g}, {pair[1]:g})"


def normalise_physical(
    links: Sequence[float],
    physical: Sequence[Sequence[float] | None] | None,
    failures: Sequence[int],
) -> tuple[tuple[Pair | None, Pair | None, Pair | None] | None, tuple[int, ...]]:
    """Check links, physical limits and failures (links and failures by the engine's rules)."""
    robot = Robot.from_degrees(links, [(0.0, 0.0)] * N_JOINTS, None, failures)
    if physical is None:
        return None, robot.failures
    if isinstance(physical, (str, bytes)) or not hasattr(physical, "__len__"):
        raise ValueError(f"physical must be None or {N_JOINTS} entries, got {physical!r}")
    if len(physical) != N_JOINTS:
        raise ValueError(
            f"physical must have {N_JOINTS} entries (one per joint), got {len(physical)}: "
            f"{physical!r}"
        )
    phys: list[Pair | None] = []
    for k, p in enumerate(physical):
        if p is None:
            phys.append(None)
            continue
        pair = check.pair(p, f"physical[{k}] (joint {k + 1})")
        if pair[1] - pair[0] > _FULL_DEG + FULL_CIRCLE_SLACK_DEG:
            raise ValueError(
                f"physical[{k}] (joint {k + 1}): a joint range spans at most 360 degrees, "
                f"got {_fmt(pair)}"
            )
        phys.append(pair)
    # The physical limits are themselves a valid artificial range inside them.
    Robot.from_degrees(links, [(0.0, 0.0) if p is None else p for p in phys], phys, failures)
    return (phys[0], phys[1], phys[2]), robot.failures


def _symmetric_max(phys: Pair | None, joint: int) -> float:
    """Largest half-width ``a`` with ``(-a, a)`` inside the physical range."""
    if phys is None or phys[1] - phys[0] >= _FULL_DEG:
        return _HALF_DEG
    lo, hi = phys
    offset = (0.0 - lo) % _FULL_DEG
    span = hi - lo
    if offset > span:
        raise ValueError(
            f"symmetric=True needs physical[{joint - 1}] (joint {joint}) = {_fmt(phys)} deg to "
            "contain 0; use symmetric=False"
        )
    return min(offset, span - offset)


# -- the search space ------------------------------------------------------------
@dataclass(frozen=True)
class JointSpace:
    """How one joint's limits come from the parameter vector."""

    mode: str  # "fixed", "half" (±a), "span" (centred span), "start" (start, span), "box"
    lo: float
    hi: float
    fixed: Pair | None = None

    @property
    def n_params(self) -> int:
        """How many parameters this joint takes from the vector."""
        return {"fixed": 0, "half": 1, "span": 1, "start": 2, "box": 2}[self.mode]

    def bounds(self) -> list[Pair]:
        """The search range of each of its parameters."""
        if self.mode in ("half", "span"):
            return [(self.lo, self.hi)]
        if self.mode == "start":
            return [(-_HALF_DEG, _HALF_DEG), (0.0, _FULL_DEG)]
        if self.mode == "box":
            return [(self.lo, self.hi), (self.lo, self.hi)]
        return []

    def params(self, pair: Pair) -> list[float]:
        """The parameters giving ``pair`` (the inverse of :meth:`limits`)."""
        lo, hi = pair
        if self.mode == "fixed":
            return []
        if self.mode == "half":
            return [(hi - lo) / 2.0]
        if self.mode == "span":
            return [hi - lo]
        if self.mode == "start":
            return [lo, hi - lo]
        return [lo, hi]

    def limits(self, p: Sequence[float] | npt.NDArray[np.float64]) -> Pair:
        """The joint's limits ``(lo, hi)`` in degrees from its parameters (rounded)."""
        if self.mode == "fixed":
            assert self.fixed is not None
            return self.fixed
        r = [round(float(v), _DEG_DECIMALS) for v in p]
        if self.mode == "half":
            return (-r[0], r[0])
        if self.mode == "span":
            return (-r[0] / 2.0, r[0] / 2.0)
        if self.mode == "start":
            return (r[0], round(r[0] + r[1], _DEG_DECIMALS))
        return (min(r), max(r))


@dataclass(frozen=True)
class SearchSpace:
    """The whole search: one :class:`JointSpace` per joint and, optionally, the link lengths."""

    joints: tuple[JointSpace, JointSpace, JointSpace]
    links: tuple[float, float, float]
    total: float | None  # None: links are not searched
    link_bounds: tuple[Pair, Pair, Pair] = ((0.0, 0.0),) * 3

    def bounds(self) -> list[Pair]:
        """The box of the parameter vector (links first, then each joint's)."""
        out: list[Pair] = []
        if self.total is not None:
            (lo1, hi1), (lo2, hi2), (lo3, hi3) = self.link_bounds
            t = self.total
            out.append((max(lo1, t - hi2 - hi3), min(hi1, t - lo2 - lo3)))
            out.append((0.0, 1.0))
        for js in self.joints:
            out.extend(js.bounds())
        return out

    def params(self, links: Sequence[float], art: Sequence[Pair]) -> npt.NDArray[np.float64]:
        """Parameters of a design, clipped into :meth:`bounds` (the inverse of :meth:`design`)."""
        x: list[float] = []
        if self.total is not None:
            (_, _), (lo2, hi2), (lo3, hi3) = self.link_bounds
            t = self.total
            l1, l2 = float(links[0]), float(links[1])
            low, high = max(lo2, t - l1 - hi3), min(hi2, t - l1 - lo3)
            x += [l1, (l2 - low) / (high - low) if high > low else 0.0]
        for js, pair in zip(self.joints, art):
            x += js.params(pair)
        box = np.array(self.bounds(), dtype=float).reshape(-1, 2)
        return np.clip(np.array(x, dtype=float), box[:, 0], box[:, 1])

    def design(
        self, x: Sequence[float] | npt.NDArray[np.float64]
    ) -> tuple[tuple[float, float, float], tuple[Pair, ...]]:
        """The links and artificial limits (degrees) of a parameter vector."""
        k = 0
        links = self.links
        if self.total is not None:
            (lo1, _), (lo2, hi2), (lo3, hi3) = self.link_bounds
            t = self.total
            l1 = round(float(x[0]), _LINK_DECIMALS)
            low = max(lo2, t - l1 - hi3)
            high = min(hi2, t - l1 - lo3)
            l2 = round(low + float(x[1]) * max(high - low, 0.0), _LINK_DECIMALS)
            links = (l1, l2, t - l1 - l2)
            k = 2
        art = []
        for js in self.joints:
            art.append(js.limits(x[k : k + js.n_params]))
            k += js.n_params
        return links, tuple(art)


def build_search_space(
    links: tuple[float, float, float],
    physical: tuple[Pair | None, Pair | None, Pair | None] | None,
    symmetric: bool,
    fixed: Mapping[int, Sequence[float]] | None,
    optimize_links: bool,
    total_length: float | None,
    bounds: Mapping[int | str, Sequence[float]] | None,
) -> SearchSpace:
    """The search space of :func:`ftws.optimize`'s options (checked; ``ValueError`` naming them).

    Examples
    --------
    >>> space = build_search_space((1.0, 1.0, 1.0), None, True, {1: (-10, 10)}, False, None, None)
    >>> space.bounds(), space.design([90.0, 45.0])[1]
    ([(0.0, 180.0), (0.0, 180.0)], ((-10.0, 10.0), (-90.0, 90.0), (-45.0, 45.0)))
    """
    phys = (None, None, None) if physical is None else physical
    pinned: dict[int, Pair] = {}
    if fixed is not None:
        if not isinstance(fixed, Mapping):
            raise ValueError(f"fixed must be a dict joint -> (lo, hi) in degrees, got {fixed!r}")
        for key, value in fixed.items():
            joint = _joint_key(key, "fixed")
            pair = check.pair(value, f"fixed[{joint}]")
            if pair[1] - pair[0] > _FULL_DEG + FULL_CIRCLE_SLACK_DEG:
                raise ValueError(
                    f"fixed[{joint}]: a joint range spans at most 360 degrees, got {_fmt(pair)}"
                )
            b = phys[joint - 1]
            if b is not None and not _limits(b).contains_interval(_limits(pair)):
                raise ValueError(
                    f"fixed[{joint}] = {_fmt(pair)} deg must lie inside physical[{joint - 1}] "
                    f"= {_fmt(b)} deg"
                )
            pinned[joint] = pair

    joint_bounds: dict[int, Pair] = {}
    link_user: dict[int, Pair] = {}
    if bounds is not None:
        if not isinstance(bounds, Mapping):
            raise ValueError(
                f"bounds must be a dict (joint 1-3 or 'L1'-'L3') -> (lo, hi), got {bounds!r}"
            )
        for bound_key, value in bounds.items():
            if isinstance(bound_key, str) and re.fullmatch(r"L[123]", bound_key):
                link_user[int(bound_key[1])] = check.pair(value, f"bounds[{bound_key!r}]")
                continue
            if isinstance(bound_key, bool) or bound_key not in JOINTS:
                raise ValueError(
                    f"bounds: unknown key {bound_key!r}; valid keys are joints 1, 2, 3 and "
                    "'L1', 'L2', 'L3'"
                )
            joint = check.joint(bound_key, "bounds")
            if joint in pinned:
                raise ValueError(f"bounds[{joint}]: joint {joint} is also in fixed")
            joint_bounds[joint] = check.pair(value, f"bounds[{joint}]")

    spaces = []
    for joint in JOINTS:
        b = phys[joint - 1]
        if b is not None and b[1] - b[0] >= _FULL_DEG:
            b = None  # a full-circle physical range is a free joint
        if joint in pinned:
            spaces.append(JointSpace("fixed", 0.0, 0.0, pinned[joint]))
            continue
        user = joint_bounds.get(joint)
        if symmetric:
            a_max = _symmetric_max(b, joint)
            lo, hi = (0.0, a_max) if user is None else user
            if user is not None and not 0.0 <= lo <= hi <= a_max:
                raise ValueError(
                    f"bounds[{joint}] = {_fmt(user)} deg: with symmetric=True a bound is on the "
                    f"half-width and must satisfy 0 <= lo <= hi <= {a_max:g}"
                )
            spaces.append(JointSpace("half", lo, hi))
            continue
        if user is not None:
            if user[1] - user[0] > _FULL_DEG:
                raise ValueError(f"bounds[{joint}] = {_fmt(user)} deg spans more than 360 degrees")
            if b is not None and not _limits(b).contains_interval(_limits(user)):
                raise ValueError(
                    f"bounds[{joint}] = {_fmt(user)} deg must lie inside physical[{joint - 1}] "
                    f"= {_fmt(b)} deg"
                )
            spaces.append(JointSpace("box", user[0], user[1]))
        elif b is not None:
            spaces.append(JointSpace("box", b[0], b[1]))
        elif joint == 1:
            # Joint 1 turns freely after a failure: turning A1 turns W0 and W1
            # about the base and leaves the annuli W2, W3 alone, so only A1's
            # width matters and it is searched centred on 0.
            spaces.append(JointSpace("span", 0.0, _FULL_DEG))
        else:
            spaces.append(JointSpace("start", -_HALF_DEG, _HALF_DEG))

    total: float | None = None
    link_bounds = ((0.0, 0.0),) * 3
    if optimize_links:
        total = (
            float(sum(links))
            if total_length is None
            else check.number(total_length, "total_length")
        )
        if total <= 0.0:
            raise ValueError(f"total_length must be positive, got {total!r}")
        default = (MIN_LINK_FRACTION * total, total)
        lb = []
        for k in JOINTS:
            lo, hi = link_user.get(k, default)
            if not 0.0 < lo <= hi:
                raise ValueError(
                    f"bounds['L{k}'] = {_fmt((lo, hi))}: link bounds need 0 < lo <= hi"
                )
            lb.append((lo, hi))
        if not sum(p[0] for p in lb) <= total <= sum(p[1] for p in lb):
            raise ValueError(
                f"total_length = {total:g} cannot be split into links within bounds "
                f"{', '.join(_fmt(p) for p in lb)}"
            )
        link_bounds = (lb[0], lb[1], lb[2])
    else:
        if total_length is not None:
            raise ValueError(
                f"total_length={total_length!r} needs optimize_links=True (links are not searched)"
            )
        if link_user:
            keys = ", ".join(f"'L{k}'" for k in sorted(link_user))
            raise ValueError(f"bounds: {keys} need optimize_links=True")
    return SearchSpace(
        joints=(spaces[0], spaces[1], spaces[2]),
        links=links,
        total=total,
        link_bounds=link_bounds,
    )
