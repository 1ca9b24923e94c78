"""Design tools: optimise artificial joint limits (and link lengths) for the largest WF, and sweeps.

:func:`optimize` searches the artificial limits (optionally also the link
lengths, at a fixed total) that maximise the exact area of the
failure-tolerant workspace WF, by differential evolution followed by a
bound-respecting Nelder-Mead polish. :func:`sweep` recomputes every region
while one parameter (a joint's half-width, lower or upper limit, or a link
length) runs over a list of values, and :func:`sweep_figure` plots WF's area
and pieces against it.

Angles are in **degrees** here, as in :func:`ftws.compute`: these functions
are user-facing edges, and every evaluation goes through :func:`ftws.compute`
so that ``compute(links=r.links, artificial=r.artificial, ...)`` reproduces
``r.area`` exactly. matplotlib is imported inside :func:`sweep_figure` only.
"""

from __future__ import annotations

import inspect
import math
import re
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .palette import WF_COLOR
from .robot import N_JOINTS, REGION_NAMES, JointLimits, Robot
from .workspace import Workspace, compute

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "DEFAULT_MAXITER",
    "DEFAULT_POPSIZE",
    "DEFAULT_POLISH_EVALS",
    "MIN_LINK_FRACTION",
    "OptimizeResult",
    "SweepRow",
    "optimize",
    "sweep",
    "sweep_figure",
    "sweep_values",
]

#: Generations of differential evolution after the initial population.
DEFAULT_MAXITER = 20
#: Population size per searched parameter (scipy's ``popsize`` multiplier).
DEFAULT_POPSIZE = 5
#: Largest number of evaluations of the Nelder-Mead polish.
DEFAULT_POLISH_EVALS = 150
#: With ``optimize_links``, no link is shorter than this fraction of the total length.
MIN_LINK_FRACTION = 0.02

# The polish (Nelder-Mead in the box scaled to unit width) starts from a
# simplex of this size, stops when it is below _POLISH_MIN_FRACTION or its
# values agree within _POLISH_FATOL (relative), and restarts while it improves.
_POLISH_START_FRACTION = 0.01
_POLISH_MIN_FRACTION = 1e-6
_POLISH_FATOL = 1e-10
# Searched limits are rounded to this many decimals of a degree (and lengths
# to _LINK_DECIMALS), so results print cleanly and repeat points are cached.
_DEG_DECIMALS = 6
_LINK_DECIMALS = 9
# differential_evolution stops when std(energies) <= atol + tol * |mean|: with
# tol = 0 that is still true when every member scores the same, as when every
# design so far is unacceptable (score 0), which ended some searches after a
# third of their generations with area 0 (issue 13: cell l = (1.36, 1.36, 0.27)
# of the atlas gave 0 where the full search finds 0.40). A negative atol runs
# every generation.
_DE_ATOL = -1.0
# Distinct engine errors and warnings kept in a result.
_MAX_MESSAGES = 20
# Largest number of values sweep_values() generates.
_MAX_SWEEP_VALUES = 10_000
# Tolerance (in steps) for the last value of sweep_values() landing on ``stop``.
_STEP_SLACK = 1e-9

_FULL_DEG = 360.0
_HALF_DEG = 180.0
# A range may exceed 360 degrees by this much (rounding) and count as the full circle.
_FULL_SLACK_DEG = 1e-9

Pair = tuple[float, float]
Progress = Callable[[float, float], object]


# -- results -------------------------------------------------------------------
@dataclass(frozen=True)
class OptimizeResult:
    """The best design :func:`optimize` found.

    Attributes
    ----------
    links : tuple of 3 floats
        Link lengths (the input ones unless ``optimize_links``).
    artificial : tuple of 3 pairs
        Best artificial limits ``(lo, hi)`` per joint, in degrees.
    physical : tuple of 3 (pair or None), or None
        The physical limits searched inside (degrees), as given.
    failures : tuple of int
        The failure set.
    area : float
        Exact WF area of this design; ``ftws.compute(links, artificial,
        physical, failures).area("WF")`` returns exactly this number.
    components : int
        Number of pieces of WF.
    success : bool
        Whether an acceptable design was found (with ``connected``, one whose
        WF is in one piece or empty). If not, the result is the largest-area
        design evaluated, whatever its pieces.
    history : tuple of float
        Best acceptable WF area after each evaluation (non-decreasing).
    evaluations : int
        Number of distinct designs evaluated.
    seconds : float
        Wall time of the search.
    stopped : bool
        Whether ``progress`` asked the search to stop early.
    engine_messages : tuple of str
        Distinct errors and warnings the engine raised on some designs (an
        error counts the design as unacceptable); empty when there were none.
    """

    links: tuple[float, float, float]
    artificial: tuple[Pair, Pair, Pair]
    physical: tuple[Pair | None, Pair | None, Pair | None] | None
    failures: tuple[int, ...]
    area: float
    components: int
    success: bool
    history: tuple[float, ...]
    evaluations: int
    seconds: float
    stopped: bool = False
    engine_messages: tuple[str, ...] = ()

    def workspace(self) -> Workspace:
        """Compute the workspace of the best design (every region, cached by the engine)."""
        return compute(self.links, self.artificial, self.physical, self.failures)

    def to_dict(self) -> dict[str, object]:
        """The result as plain data (lists, floats), ready for JSON."""
        return {
            "links": list(self.links),
            "artificial": [list(p) for p in self.artificial],
            "physical": None
            if self.physical is None
            else [None if p is None else list(p) for p in self.physical],
            "failures": list(self.failures),
            "area": self.area,
            "components": self.components,
            "success": self.success,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "stopped": self.stopped,
            "engine_messages": list(self.engine_messages),
        }


@dataclass(frozen=True)
class SweepRow:
    """One row of :func:`sweep`: the parameter value and every region's area and pieces.

    Attributes
    ----------
    value : float
        The value of the varied parameter (degrees for limits, link-length
        units for lengths).
    areas : tuple of 5 floats
        Exact areas of W0, W1, W2, W3, WF (in that order, :data:`ftws.REGION_NAMES`).
    components : tuple of 5 int
        Their numbers of pieces.
    """

    value: float
    areas: tuple[float, ...]
    components: tuple[int, ...]

    def area(self, name: str) -> float:
        """Area of region ``name`` (``"W0"`` ... ``"WF"``)."""
        return self.areas[_region_index(name)]

    def pieces(self, name: str) -> int:
        """Number of pieces of region ``name``."""
        return self.components[_region_index(name)]

    def as_dict(self) -> dict[str, float | int]:
        """Flat plain data: ``value``, each region's area, and ``<region>_pieces``."""
        out: dict[str, float | int] = {"value": self.value}
        out.update(zip(REGION_NAMES, self.areas))
        out.update({f"{n}_pieces": c for n, c in zip(REGION_NAMES, self.components)})
        return out


def _region_index(name: str) -> int:
    if name not in REGION_NAMES:
        valid = ", ".join(REGION_NAMES)
        raise ValueError(f"region name must be one of {valid}, got {name!r}")
    return REGION_NAMES.index(name)


# -- validation ------------------------------------------------------------------
def _number(value: object, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{field} must be a number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{field} must be a finite number, got {value!r}")
    return out


def _pair(value: object, field: str) -> Pair:
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence | np.ndarray):
        raise ValueError(f"{field} must be a pair (lo, hi), got {value!r}")
    if len(value) != 2:
        raise ValueError(f"{field} must be a pair (lo, hi), got {value!r}")
    lo = _number(value[0], f"{field} lo")
    hi = _number(value[1], f"{field} hi")
    if lo > hi:
        raise ValueError(f"{field}: lo must be <= hi, got lo={lo!r}, hi={hi!r}")
    return lo, hi


def _joint_key(key: object, field: str) -> int:
    if isinstance(key, bool) or key not in (1, 2, 3):
        raise ValueError(f"{field}: unknown joint {key!r}; valid joints are 1, 2, 3")
    return int(key)  # type: ignore[call-overload]


def _limits(pair: Pair) -> JointLimits:
    lo, hi = pair
    if hi - lo >= _FULL_DEG:
        return JointLimits(math.radians(lo), math.radians(lo) + 2 * math.pi)
    return JointLimits(math.radians(lo), math.radians(hi))


def _fmt(pair: Pair) -> str:
    return f"({pair[0]:g}, {pair[1]:g})"


def _normalise_physical(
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
        pair = _pair(p, f"physical[{k}] (joint {k + 1})")
        if pair[1] - pair[0] > _FULL_DEG + _FULL_SLACK_DEG:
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
class _JointSpace:
    """How one joint's limits come from the parameter vector."""

    mode: str  # "fixed", "half" (±a), "span" (centred span), "start" (start, span), "box"
    lo: float
    hi: float
    fixed: Pair | None = None

    @property
    def n_params(self) -> int:
        return {"fixed": 0, "half": 1, "span": 1, "start": 2, "box": 2}[self.mode]

    def bounds(self) -> list[Pair]:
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
class _Space:
    joints: tuple[_JointSpace, _JointSpace, _JointSpace]
    links: tuple[float, float, float]
    total: float | None  # None: links are not searched
    link_bounds: tuple[Pair, Pair, Pair] = ((0.0, 0.0),) * 3  # type: ignore[assignment]

    def bounds(self) -> list[Pair]:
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


def _build_space(
    links: tuple[float, float, float],
    physical: tuple[Pair | None, Pair | None, Pair | None] | None,
    symmetric: bool,
    fixed: Mapping[int, Sequence[float]] | None,
    optimize_links: bool,
    total_length: float | None,
    bounds: Mapping[int | str, Sequence[float]] | None,
) -> _Space:
    phys = (None, None, None) if physical is None else physical
    pinned: dict[int, Pair] = {}
    if fixed is not None:
        if not isinstance(fixed, Mapping):
            raise ValueError(f"fixed must be a dict joint -> (lo, hi) in degrees, got {fixed!r}")
        for key, value in fixed.items():
            joint = _joint_key(key, "fixed")
            pair = _pair(value, f"fixed[{joint}]")
            if pair[1] - pair[0] > _FULL_DEG + _FULL_SLACK_DEG:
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
        for key, value in bounds.items():
            if isinstance(key, str) and re.fullmatch(r"L[123]", key):
                link_user[int(key[1])] = _pair(value, f"bounds[{key!r}]")
                continue
            if isinstance(key, bool) or key not in (1, 2, 3):
                raise ValueError(
                    f"bounds: unknown key {key!r}; valid keys are joints 1, 2, 3 and "
                    "'L1', 'L2', 'L3'"
                )
            joint = int(key)
            if joint in pinned:
                raise ValueError(f"bounds[{joint}]: joint {joint} is also in fixed")
            joint_bounds[joint] = _pair(value, f"bounds[{joint}]")

    spaces = []
    for joint in (1, 2, 3):
        b = phys[joint - 1]
        if b is not None and b[1] - b[0] >= _FULL_DEG:
            b = None  # a full-circle physical range is a free joint
        if joint in pinned:
            spaces.append(_JointSpace("fixed", 0.0, 0.0, pinned[joint]))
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
            spaces.append(_JointSpace("half", lo, hi))
            continue
        if user is not None:
            if user[1] - user[0] > _FULL_DEG:
                raise ValueError(f"bounds[{joint}] = {_fmt(user)} deg spans more than 360 degrees")
            if b is not None and not _limits(b).contains_interval(_limits(user)):
                raise ValueError(
                    f"bounds[{joint}] = {_fmt(user)} deg must lie inside physical[{joint - 1}] "
                    f"= {_fmt(b)} deg"
                )
            spaces.append(_JointSpace("box", user[0], user[1]))
        elif b is not None:
            spaces.append(_JointSpace("box", b[0], b[1]))
        elif joint == 1:
            # Joint 1 turns freely after a failure: turning A1 turns W0 and W1
            # about the base and leaves the annuli W2, W3 alone, so only A1's
            # width matters and it is searched centred on 0.
            spaces.append(_JointSpace("span", 0.0, _FULL_DEG))
        else:
            spaces.append(_JointSpace("start", -_HALF_DEG, _HALF_DEG))

    total: float | None = None
    link_bounds = ((0.0, 0.0),) * 3
    if optimize_links:
        total = float(sum(links)) if total_length is None else _number(total_length, "total_length")
        if total <= 0.0:
            raise ValueError(f"total_length must be positive, got {total!r}")
        default = (MIN_LINK_FRACTION * total, total)
        lb = []
        for k in (1, 2, 3):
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
    return _Space(
        joints=(spaces[0], spaces[1], spaces[2]),
        links=links,
        total=total,
        link_bounds=link_bounds,  # type: ignore[arg-type]
    )


# -- evaluation ---------------------------------------------------------------------
class _Stop(Exception):
    """Raised inside the objective when ``progress`` asks to stop."""


class _Evaluator:
    """Evaluates designs through ftws.compute, caches them, tracks the best and progress."""

    def __init__(
        self,
        space: _Space,
        physical: tuple[Pair | None, Pair | None, Pair | None] | None,
        failures: tuple[int, ...],
        connected: bool,
        progress: Progress | None,
        budget: int,
    ) -> None:
        self.space = space
        self.physical = physical
        self.failures = failures
        self.connected = connected
        self.progress = progress
        self.budget = max(budget, 1)
        self.memo: dict[tuple, tuple[float, int, bool]] = {}
        self.history: list[float] = []
        self.messages: list[str] = []
        self.best: tuple[float, tuple, tuple] | None = None  # (area, links, artificial)
        self.best_any: tuple[float, int, tuple, tuple] | None = None
        self.best_components = 0
        self.stopped = False

    def _note(self, message: str) -> None:
        message = " ".join(message.split())
        if message not in self.messages and len(self.messages) < _MAX_MESSAGES:
            self.messages.append(message)

    def evaluate(self, links: tuple, art: tuple) -> tuple[float, int, bool]:
        key = (links, art)
        hit = self.memo.get(key)
        if hit is not None:
            return hit
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                ws = compute(links, art, self.physical, self.failures)
                area, pieces = ws.area("WF"), ws.components("WF")
            for w in caught:
                self._note(f"{type(w.message).__name__} at {_design_text(links, art)}: {w.message}")
            ok = pieces <= 1 or not self.connected
        except Exception as exc:  # noqa: BLE001 - one failed design must not end a search
            self._note(f"{type(exc).__name__} at {_design_text(links, art)}: {exc}")
            area, pieces, ok = 0.0, 0, False
        self.memo[key] = (area, pieces, ok)
        if ok and (self.best is None or area > self.best[0]):
            self.best = (area, links, art)
            self.best_components = pieces
        if self.best_any is None or area > self.best_any[0]:
            self.best_any = (area, pieces, links, art)
        best = 0.0 if self.best is None else self.best[0]
        self.history.append(best)
        if self.progress is not None:
            fraction = min(len(self.history) / self.budget, 1.0)
            if self.progress(fraction, best) is False:
                self.stopped = True
                raise _Stop
        return area, pieces, ok

    def objective(self, x: npt.NDArray[np.float64]) -> float:
        """Negative acceptable WF area (0 for an unacceptable design), for minimisation."""
        links, art = self.space.design(x)
        area, _, ok = self.evaluate(links, art)
        return -area if ok else 0.0


def _design_text(links: tuple, art: tuple) -> str:
    return f"links={list(links)}, artificial={[list(p) for p in art]}"


def _polish(
    f: Callable[[npt.NDArray[np.float64]], float],
    x0: npt.NDArray[np.float64],
    bounds: Sequence[Pair],
    max_evals: int,
) -> npt.NDArray[np.float64]:
    """Nelder-Mead inside ``bounds``, restarted from its best point while it improves.

    The search runs in the unit box (each parameter scaled by its bound
    width), from a simplex of ``_POLISH_START_FRACTION`` of the box. WF's
    area often has a kinked ridge (for instance where two joints' annuli
    bound WF together), which defeats coordinate searches; the simplex adapts
    to it, and a restart renews a simplex that has collapsed across it (the
    search ends after two restarts in a row, one mirrored, gain nothing).
    Deterministic and derivative-free; calls ``f`` at most ``max_evals`` times.
    """
    from scipy.optimize import minimize

    lo = np.array([b[0] for b in bounds], dtype=float)
    width = np.array([b[1] for b in bounds], dtype=float) - lo
    free = width > 0.0
    x = np.clip(np.array(x0, dtype=float), lo, lo + width)
    if not free.any() or max_evals < 1:
        return x
    calls = 0

    def g(z: npt.NDArray[np.float64]) -> float:
        nonlocal calls
        calls += 1
        point = x.copy()
        point[free] = lo[free] + width[free] * np.clip(z, 0.0, 1.0)
        return f(point)

    z = (x[free] - lo[free]) / width[free]
    fz = g(z)
    fatol = _POLISH_FATOL * max(abs(fz), 1.0)
    unit = [(0.0, 1.0)] * int(free.sum())
    eye = np.eye(len(z))
    sign, failed = 1.0, 0
    while calls < max_evals and failed < 2:
        # The simplex spans +-_POLISH_START_FRACTION along each axis; a vertex
        # clipped back onto z (z on a bound) steps the other way instead.
        simplex = [z]
        for e in eye:
            vertex = np.clip(z + sign * _POLISH_START_FRACTION * e, 0.0, 1.0)
            if np.array_equal(vertex, z):
                vertex = np.clip(z - sign * _POLISH_START_FRACTION * e, 0.0, 1.0)
            simplex.append(vertex)
        result = minimize(
            g,
            z,
            method="Nelder-Mead",
            bounds=unit,
            options={
                "maxfev": max_evals - calls,
                "xatol": _POLISH_MIN_FRACTION,
                "fatol": fatol,
                "initial_simplex": np.array(simplex),
            },
        )
        if result.fun < fz:
            z, fz, failed = np.clip(result.x, 0.0, 1.0), float(result.fun), 0
        else:
            # Stuck: try once more with the simplex mirrored, then give up.
            sign, failed = -sign, failed + 1
    x[free] = lo[free] + width[free] * z
    return x


def _initial_designs(initial: object) -> list[tuple[Pair, Pair, Pair]]:
    """Check ``optimize(initial=...)``: a sequence of designs of 3 pairs (degrees) each."""
    if initial is None:
        return []
    if isinstance(initial, (str, bytes)) or not isinstance(initial, Sequence | np.ndarray):
        raise ValueError(f"initial must be a sequence of designs (3 pairs each), got {initial!r}")
    out = []
    for d, design in enumerate(initial):
        if (
            isinstance(design, (str, bytes))
            or not isinstance(design, Sequence | np.ndarray)
            or len(design) != N_JOINTS
        ):
            raise ValueError(f"initial[{d}] must be {N_JOINTS} pairs (lo, hi), got {design!r}")
        pairs = [_pair(p, f"initial[{d}][{k}] (joint {k + 1})") for k, p in enumerate(design)]
        out.append((pairs[0], pairs[1], pairs[2]))
    return out


def _de_seed_kwargs(seed: int) -> dict[str, object]:
    """Seed differential evolution with a Generator under the keyword this scipy knows."""
    from scipy.optimize import differential_evolution

    rng = np.random.default_rng(seed)
    names = inspect.signature(differential_evolution).parameters
    return {"rng": rng} if "rng" in names else {"seed": rng}


# -- the public functions ---------------------------------------------------------
def optimize(
    links: Sequence[float],
    failures: Sequence[int] = (1, 2, 3),
    physical: Sequence[Sequence[float] | None] | None = None,
    symmetric: bool = True,
    connected: bool = True,
    fixed: Mapping[int, Sequence[float]] | None = None,
    optimize_links: bool = False,
    total_length: float | None = None,
    *,
    seed: int = 0,
    maxiter: int = DEFAULT_MAXITER,
    popsize: int = DEFAULT_POPSIZE,
    polish_evals: int = DEFAULT_POLISH_EVALS,
    bounds: Mapping[int | str, Sequence[float]] | None = None,
    progress: Progress | None = None,
    initial: Sequence[Sequence[Sequence[float]]] | None = None,
) -> OptimizeResult:
    """Find artificial joint limits (and optionally link lengths) that maximise WF's area.

    The objective, the exact area of WF, is piecewise smooth with jumps where
    WF's boundary changes cases, so the search is global first
    (:func:`scipy.optimize.differential_evolution`, seeded, ``polish=False``)
    and then a bound-respecting Nelder-Mead search, restarted while it
    gains, refines the best design. Both are deterministic for a given
    ``seed``. One evaluation is one :func:`ftws.compute` call: about 30 ms
    for ``L = [1, 1, 1]`` without physical limits (the defaults evaluate
    about 460 designs), but 0.2-1 s or more with physical limits.

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths; with ``optimize_links`` only their sum is used (as the
        default ``total_length``).
    failures : sequence of int
        Joints that may lock, from 1, 2, 3.
    physical : None, or sequence of 3 (pair or None)
        Physical limits in degrees (``None`` for a free joint). Searched
        artificial limits stay inside them.
    symmetric : bool
        Search limits ``(-a_i, a_i)`` with ``a_i`` in ``[0, 180]`` (or the
        largest half-width inside ``physical``); otherwise any ``(lo, hi)``.
        Without physical limits on joint 1, an asymmetric A1 is searched
        centred on 0: turning A1 only turns WF about the base. Unless
        ``bounds`` are given (or no symmetric design fits the physical limits),
        an asymmetric search first runs a symmetric one for ``maxiter // 2``
        generations, polishes its best design and puts it in the initial
        population.
    connected : bool
        Only accept designs whose WF is in one piece (or empty).
    fixed : dict joint -> (lo, hi), optional
        Joints whose artificial limits (degrees) are pinned, not searched.
    optimize_links : bool
        Also search the link lengths, with their sum held at ``total_length``
        and each at least ``MIN_LINK_FRACTION`` of it.
    total_length : float, optional
        Sum of the link lengths with ``optimize_links``; defaults to ``sum(links)``.
    seed : int
        Seed of the search; the same seed gives the same result.
    maxiter, popsize : int
        Generations and population size per parameter of differential evolution.
    polish_evals : int
        Largest number of evaluations of the polish (0 to skip it).
    bounds : dict, optional
        Search ranges in degrees per joint (key 1, 2, 3): with ``symmetric``
        the range of the half-width ``a_i``, otherwise a box ``(lo, hi)`` the
        limits must lie in. Keys ``"L1"``-``"L3"`` bound the link lengths.
    progress : callable(fraction, best_area), optional
        Called after every evaluation with the fraction of the evaluation
        budget used and the best acceptable WF area so far, and once more
        with fraction 1.0 at the end (the polish may stop before its budget).
        Returning ``False`` stops the search (the result then has
        ``stopped=True``).
    initial : sequence of designs, optional
        Starting designs (warm starts, for instance the optima of similar
        robots), each 3 artificial-limit pairs ``(lo, hi)`` in degrees. Each
        is mapped into the search space (clipped to its bounds; a symmetric
        search keeps a pair's half-width, a fixed joint its pinned limits)
        and evaluated first, in order; the best acceptable one joins
        differential evolution's initial population (scipy's ``x0``), so the
        result is at least as good as every starting design.

    Returns
    -------
    OptimizeResult

    Raises
    ------
    ValueError
        For invalid links, physical limits or failures (the engine's
        messages), an unknown joint in ``fixed`` or ``bounds``, fixed limits
        or bounds outside the physical limits, ``symmetric`` with a physical
        range not containing 0, ``total_length <= 0``, ``total_length``
        without ``optimize_links``, malformed bounds, or ``maxiter``,
        ``popsize``, ``polish_evals`` out of range, or a malformed ``initial``.

    Examples
    --------
    >>> fixed = {1: (-11, 11), 2: (-100, 100)}  # search A3 only, briefly
    >>> r = optimize((1, 2, 1), fixed=fixed, maxiter=1, popsize=3, polish_evals=4)
    >>> r.artificial[:2], r.components
    (((-11.0, 11.0), (-100.0, 100.0)), 1)
    >>> optimize((1, 1, 1), fixed={4: (-10, 10)})
    Traceback (most recent call last):
    ...
    ValueError: fixed: unknown joint 4; valid joints are 1, 2, 3
    """
    start = time.perf_counter()
    for name, value, least in (("maxiter", maxiter, 0), ("popsize", popsize, 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise ValueError(f"{name} must be an integer >= {least}, got {value!r}")
    if isinstance(polish_evals, bool) or not isinstance(polish_evals, (int, np.integer)):
        raise ValueError(f"polish_evals must be an integer >= 0, got {polish_evals!r}")
    if polish_evals < 0:
        raise ValueError(f"polish_evals must be an integer >= 0, got {polish_evals!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    if progress is not None and not callable(progress):
        raise ValueError(f"progress must be callable(fraction, best_area), got {progress!r}")
    phys, fails = _normalise_physical(links, physical, failures)
    starts = _initial_designs(initial)
    link_tuple = tuple(float(v) for v in links)
    space = _build_space(
        link_tuple,  # type: ignore[arg-type]
        phys,
        bool(symmetric),
        fixed,
        bool(optimize_links),
        total_length,
        bounds,
    )
    box = space.bounds()
    n = len(box)
    de_budget = 0 if n == 0 else (int(maxiter) + 1) * int(popsize) * n
    # An asymmetric search starts from the best symmetric design: the asymmetric
    # space holds every symmetric one, but is too large for the same budget to
    # find the symmetric optimum by itself (L = [1, 1, 1]: 3.548 against 3.562).
    pre_space = None
    if not symmetric and n > 0 and bounds is None:
        try:
            pre_space = _build_space(
                link_tuple,  # type: ignore[arg-type]
                phys,
                True,
                fixed,
                bool(optimize_links),
                total_length,
                None,
            )
        except ValueError:  # a physical range without 0: no symmetric designs
            pre_space = None
    pre_iter = max(1, int(maxiter) // 2)
    pre_budget = (
        0
        if pre_space is None
        else (pre_iter + 1) * int(popsize) * len(pre_space.bounds()) + int(polish_evals)
    )
    evaluator = _Evaluator(
        space,
        phys,
        fails,
        bool(connected),
        progress,
        len(starts) + pre_budget + de_budget + (polish_evals if n else 1),
    )

    try:
        if n == 0:
            evaluator.objective(np.zeros(0))
        else:
            from scipy.optimize import differential_evolution

            x0 = None
            for art in starts:
                evaluator.evaluate(*space.design(space.params(link_tuple, art)))
            if pre_space is not None and len(pre_space.bounds()) > 0:
                evaluator.space = pre_space
                pre = differential_evolution(
                    evaluator.objective,
                    pre_space.bounds(),
                    maxiter=pre_iter,
                    popsize=int(popsize),
                    tol=0.0,
                    atol=_DE_ATOL,
                    polish=False,
                    init="latinhypercube",
                    **_de_seed_kwargs(int(seed)),  # type: ignore[arg-type]
                )
                if polish_evals > 0:
                    _polish(evaluator.objective, pre.x, pre_space.bounds(), int(polish_evals))
                evaluator.space = space
                if evaluator.best is not None:
                    x0 = space.params(evaluator.best[1], evaluator.best[2])
            if starts and x0 is None and evaluator.best is not None:
                x0 = space.params(evaluator.best[1], evaluator.best[2])
            de = differential_evolution(
                evaluator.objective,
                box,
                maxiter=int(maxiter),
                popsize=int(popsize),
                tol=0.0,
                atol=_DE_ATOL,
                polish=False,
                init="latinhypercube",
                x0=x0,
                **_de_seed_kwargs(int(seed)),  # type: ignore[arg-type]
            )
            if polish_evals > 0:
                # Start from the best acceptable design seen (DE's x is the same point
                # unless every design was unacceptable).
                _polish(evaluator.objective, de.x, box, int(polish_evals))
    except _Stop:
        pass
    if progress is not None and not evaluator.stopped:
        progress(1.0, 0.0 if evaluator.best is None else evaluator.best[0])

    if evaluator.best is not None:
        area, best_links, best_art = evaluator.best
        pieces, success = evaluator.best_components, True
    else:
        assert evaluator.best_any is not None
        area, pieces, best_links, best_art = evaluator.best_any
        success = False
    return OptimizeResult(
        links=best_links,  # type: ignore[arg-type]
        artificial=best_art,  # type: ignore[arg-type]
        physical=phys,
        failures=fails,
        area=area,
        components=pieces,
        success=success,
        history=tuple(evaluator.history),
        evaluations=len(evaluator.history),
        seconds=time.perf_counter() - start,
        stopped=evaluator.stopped,
        engine_messages=tuple(evaluator.messages),
    )


_VARY_RE = re.compile(r"^(?:(A)([123])(?:\.(lo|hi))?|(L)([123]))$", re.IGNORECASE)
_VARY_HELP = "A1, A2, A3 (half-width), A1.lo ... A3.hi, L1, L2, L3"


def _parse_vary(vary: object) -> tuple[str, int, str]:
    """``"A3"`` -> ("A", 3, "half"); ``"A2.lo"`` -> ("A", 2, "lo"); ``"L1"`` -> ("L", 1, "")."""
    match = _VARY_RE.match(vary) if isinstance(vary, str) else None
    if match is None:
        raise ValueError(f"vary must be one of {_VARY_HELP}; got {vary!r}")
    if match.group(1):
        return "A", int(match.group(2)), (match.group(3) or "half").lower()
    return "L", int(match.group(5)), ""


def _vary_label(vary: str) -> str:
    kind, k, part = _parse_vary(vary)
    if kind == "L":
        return f"l{k} (link-length units)"
    if part == "half":
        return f"A{k} half-width a (limits ±a, degrees)"
    return f"A{k} {'lower' if part == 'lo' else 'upper'} limit (degrees)"


def sweep(
    links: Sequence[float],
    artificial: Sequence[Sequence[float]],
    vary: str,
    values: Sequence[float],
    physical: Sequence[Sequence[float] | None] | None = None,
    failures: Sequence[int] = (1, 2, 3),
) -> list[SweepRow]:
    """Recompute every region while one parameter runs over ``values``.

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths.
    artificial : sequence of 3 pairs
        Artificial limits in degrees; the varied entry is replaced.
    vary : str
        ``"A<k>"`` sets joint k's limits to ``(-v, v)``; ``"A<k>.lo"`` or
        ``"A<k>.hi"`` sets one end; ``"L<k>"`` sets link k's length
        (k = 1, 2, 3).
    values : sequence of float
        The values of the parameter, in degrees for limits and link-length
        units for lengths.
    physical, failures
        As in :func:`ftws.compute`.

    Returns
    -------
    list of SweepRow
        One row per value, in order. Regions not changed by the parameter
        are reused from the engine's cache.

    Raises
    ------
    ValueError
        For an unknown ``vary``, or a value giving an invalid robot (the
        message names ``vary``, the value and the engine's reason); every
        value is checked before anything is computed.

    Examples
    --------
    >>> rows = sweep((1, 2, 1), [(-11, 11), (-100, 100), (0, 0)], "A3", [100, 90])
    >>> [row.pieces("WF") for row in rows]
    [1, 2]
    >>> sweep((1, 2, 1), [(-11, 11), (-100, 100), (0, 0)], "B3", [100])
    Traceback (most recent call last):
    ...
    ValueError: vary must be one of A1, A2, A3 (half-width), A1.lo ... A3.hi, L1, L2, L3; got 'B3'
    """
    kind, k, part = _parse_vary(vary)
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise ValueError(f"values must be a sequence of numbers, got {values!r}")
    numbers = [_number(v, f"values[{i}]") for i, v in enumerate(values)]
    if isinstance(artificial, (str, bytes)) or not hasattr(artificial, "__len__"):
        raise ValueError(f"artificial must be a sequence of 3 pairs, got {artificial!r}")
    if not hasattr(links, "__len__"):
        raise ValueError(f"links must be a sequence of 3 lengths, got {links!r}")
    other = (0.0, 0.0)  # the end of a joint's range that "A<k>.lo" or "A<k>.hi" keeps
    if kind == "A" and part != "half":
        if len(artificial) != N_JOINTS:
            raise ValueError(f"artificial must have {N_JOINTS} pairs, got {artificial!r}")
        other = _pair(artificial[k - 1], f"artificial[{k - 1}] (joint {k})")
    robots = []
    for v in numbers:
        new_links = list(links)
        new_art = list(artificial)
        if kind == "L":
            new_links[k - 1] = v
        elif part == "half":
            new_art[k - 1] = (-v, v)
        elif part == "lo":
            new_art[k - 1] = (v, other[1])
        else:
            new_art[k - 1] = (other[0], v)
        try:
            Robot.from_degrees(new_links, new_art, physical, failures)
        except ValueError as exc:
            raise ValueError(f"sweep {vary}={v:g}: {exc}") from None
        robots.append((v, new_links, new_art))
    rows = []
    for v, new_links, new_art in robots:
        ws = compute(new_links, new_art, physical, failures)  # type: ignore[arg-type]
        rows.append(
            SweepRow(
                value=v,
                areas=tuple(ws.area(n) for n in REGION_NAMES),
                components=tuple(ws.components(n) for n in REGION_NAMES),
            )
        )
    return rows


def sweep_values(start: float, stop: float, step: float) -> list[float]:
    """Values from ``start`` towards ``stop`` (inclusive when it lands) in steps of ``step``.

    The direction follows ``stop - start``; ``step`` is its size. Values are
    ``start + k * step`` rounded to 10 decimals, so ``150, 145, ..., 20`` print cleanly.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``step``, or more than 10 000 values.

    Examples
    --------
    >>> sweep_values(150, 135, 5)
    [150.0, 145.0, 140.0, 135.0]
    >>> sweep_values(0, 1, 0)
    Traceback (most recent call last):
    ...
    ValueError: step must be positive, got 0.0
    """
    start = _number(start, "start")
    stop = _number(stop, "stop")
    step = _number(step, "step")
    if step <= 0.0:
        raise ValueError(f"step must be positive, got {step!r}")
    count = math.floor(abs(stop - start) / step + _STEP_SLACK) + 1
    if count > _MAX_SWEEP_VALUES:
        raise ValueError(
            f"start={start:g}, stop={stop:g}, step={step:g} gives {count} values; "
            f"at most {_MAX_SWEEP_VALUES} are allowed"
        )
    sign = 1.0 if stop >= start else -1.0
    return [round(start + sign * k * step, 10) for k in range(count)]


def sweep_figure(rows: Sequence[SweepRow], vary: str, *, title: str | None = None) -> Figure:
    """Plot WF's area (left axis) and number of pieces (right axis) against the parameter.

    Parameters
    ----------
    rows : sequence of SweepRow
        The output of :func:`sweep`.
    vary : str
        The swept parameter (labels the x axis).
    title : str, optional
        Figure title; none by default.

    Returns
    -------
    matplotlib.figure.Figure
        A headless figure (no pyplot); save it with ``fig.savefig(...)``.

    Examples
    --------
    >>> fig = sweep_figure([], "A3")  # no rows: empty axes
    >>> fig.axes[0].get_ylabel()
    'WF area'
    """
    _parse_vary(vary)
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    fig = Figure(figsize=(7.0, 4.0))
    ax = fig.add_subplot()
    x = [r.value for r in rows]
    ax.plot(x, [r.area("WF") for r in rows], "o-", color=WF_COLOR, ms=3, label="WF area")
    ax.set_xlabel(_vary_label(vary))
    ax.set_ylabel("WF area")
    ax.grid(True, alpha=0.3)
    twin = ax.twinx()
    pieces = [r.pieces("WF") for r in rows]
    twin.step(x, pieces, "s-", where="mid", color="#0072B2", ms=3, label="WF pieces")
    twin.set_ylabel("WF pieces")
    twin.yaxis.set_major_locator(MaxNLocator(integer=True))
    twin.set_ylim(bottom=0)
    handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    ax.legend(handles=handles, loc="best", fontsize="small")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig
