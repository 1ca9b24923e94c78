"""The optimiser: artificial joint limits (and link lengths) that maximise WF's exact area.

:func:`optimize` searches the artificial limits (optionally also the link
lengths, at a fixed total) that maximise the exact area of the
failure-tolerant workspace WF (or another :mod:`ftws.objectives` objective:
the expected surviving area, a task's margin), by differential evolution
followed by a bound-respecting Nelder-Mead polish, and returns an
:class:`OptimizeResult` holding the best :class:`~ftws.robot.Design`.

Angles are in **degrees** here, as in :func:`ftws.compute`: this is a
user-facing edge, and every evaluation goes through :func:`ftws.compute` so
that ``r.design.to_robot()`` (or ``compute(**r.design.compute_kwargs())``)
reproduces ``r.area`` exactly.
"""

from __future__ import annotations

import inspect
import math
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from . import validation
from .names import JOINTS, N_JOINTS
from .objectives import Evaluation, Objective, make_objective
from .robot import Design
from .search_space import MIN_LINK_FRACTION, SearchSpace, build_search_space, normalise_physical
from .tolerances import POLISH_FATOL, POLISH_MIN_FRACTION
from .workspace import Workspace, compute

__all__ = [
    "DEFAULT_MAXITER",
    "DEFAULT_POPSIZE",
    "DEFAULT_POLISH_EVALS",
    "MIN_LINK_FRACTION",
    "OptimizeResult",
    "optimize",
]

#: Generations of differential evolution after the initial population.
DEFAULT_MAXITER = 20
#: Population size per searched parameter (scipy's ``popsize`` multiplier).
DEFAULT_POPSIZE = 5
#: Largest number of evaluations of the Nelder-Mead polish.
DEFAULT_POLISH_EVALS = 150

# The polish (Nelder-Mead in the box scaled to unit width) starts from a
# simplex of this size, stops when it is below POLISH_MIN_FRACTION or its
# values agree within POLISH_FATOL (relative), and restarts while it improves.
_POLISH_START_FRACTION = 0.01
# Distinct engine errors and warnings kept in a result.
_MAX_MESSAGES = 20
# differential_evolution stops when std(energies) <= atol + tol * |mean|: with
# tol = 0 that is still true when every member scores the same, as when every
# design so far is unacceptable (score 0), which ended some searches after a
# third of their generations with area 0 (issue 13: cell l = (1.36, 1.36, 0.27)
# of the atlas gave 0 where the full search finds 0.40). A negative atol runs
# every generation.
_DE_ATOL = -1.0

Pair = tuple[float, float]
Progress = Callable[[float, float], object]


# -- results -------------------------------------------------------------------
@dataclass(frozen=True)
class OptimizeResult:
    """The best design :func:`optimize` found.

    Attributes
    ----------
    design : Design
        The best design, in degrees: links (the input ones unless
        ``optimize_links``), the best artificial limits, the physical limits
        searched inside and the failure set. ``links``, ``artificial``,
        ``physical`` and ``failures`` read its fields (``physical`` is None
        when no joint has physical limits).
    area : float
        Exact WF area of this design (whatever the objective);
        ``ftws.compute(**r.design.compute_kwargs())`` returns exactly this number.
    components : int
        Number of pieces of WF.
    success : bool
        Whether an acceptable design was found (with ``connected``, one whose
        WF is in one piece or empty). If not, the result is the best
        unacceptable design evaluated (for ``"WF"``, the largest WF,
        whatever its pieces).
    history : tuple of float
        Best acceptable score after each evaluation (non-decreasing; WF's
        area for ``objective="WF"``).
    evaluations : int
        Number of distinct designs evaluated.
    seconds : float
        Wall time of the search.
    stopped : bool
        Whether ``progress`` asked the search to stop early.
    engine_messages : tuple of str
        Distinct errors and warnings the engine raised on some designs (an
        error counts the design as unacceptable); empty when there were none.
    objective : str
        The objective's name: ``"WF"``, ``"expected"``, or a task objective
        of :func:`ftws.design_for_task`.
    score : float
        The objective's value for this design: ``area`` for ``"WF"``, the
        expected surviving area for ``"expected"``. NaN only in a record
        built by hand without it.
    record : dict of str to float
        Further numbers the objective kept for this design (for
        ``"expected"``: ``"expected"``, ``"WF"``, ``"pieces"``).
    """

    design: Design
    area: float
    components: int
    success: bool
    history: tuple[float, ...]
    evaluations: int
    seconds: float
    stopped: bool = False
    engine_messages: tuple[str, ...] = ()
    objective: str = "WF"
    score: float = math.nan
    record: Mapping[str, float] = field(default_factory=dict)

    @property
    def links(self) -> tuple[float, float, float]:
        """Link lengths of the best design."""
        return self.design.links

    @property
    def artificial(self) -> tuple[Pair, Pair, Pair]:
        """Best artificial limits ``(lo, hi)`` per joint, in degrees."""
        return self.design.artificial

    @property
    def physical(self) -> tuple[Pair | None, Pair | None, Pair | None] | None:
        """The physical limits searched inside (degrees), None when every joint is free."""
        phys = self.design.physical
        return None if all(b is None for b in phys) else phys

    @property
    def failures(self) -> tuple[int, ...]:
        """The failure set."""
        return self.design.failures

    def workspace(self) -> Workspace:
        """Compute the workspace of the best design (every region, cached by the engine)."""
        return compute(**self.design.compute_kwargs())  # type: ignore[arg-type]  # its own kwargs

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
            "objective": self.objective,
            "score": self.score,
        }


# -- evaluation ---------------------------------------------------------------------
class _Stop(Exception):
    """Raised inside the objective when ``progress`` asks to stop."""


class _Evaluator:
    """Evaluates designs through ftws.compute and the objective, caches them, tracks the best."""

    def __init__(
        self,
        space: SearchSpace,
        physical: tuple[Pair | None, Pair | None, Pair | None] | None,
        failures: tuple[int, ...],
        objective: Objective,
        progress: Progress | None,
        budget: int,
    ) -> None:
        self.space = space
        self.physical = physical
        self.failures = failures
        self.goal = objective
        self.progress = progress
        self.budget = max(budget, 1)
        self.memo: dict[tuple, _Scored] = {}
        self.history: list[float] = []
        self.messages: list[str] = []
        self.best: _Scored | None = None  # the acceptable design of highest score
        self.best_any: _Scored | None = None  # the design of highest fallback rank
        self.stopped = False

    def _note(self, message: str) -> None:
        message = " ".join(message.split())
        if message not in self.messages and len(self.messages) < _MAX_MESSAGES:
            self.messages.append(message)

    def evaluate(self, links: tuple, art: tuple) -> _Scored:
        key = (links, art)
        hit = self.memo.get(key)
        if hit is not None:
            return hit
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                ws = compute(links, art, self.physical, self.failures)
                area, pieces = ws.area("WF"), ws.components("WF")
                ev = self.goal.evaluate(ws)
            for w in caught:
                self._note(f"{type(w.message).__name__} at {_design_text(links, art)}: {w.message}")
        except Exception as exc:  # noqa: BLE001 - one failed design must not end a search
            self._note(f"{type(exc).__name__} at {_design_text(links, art)}: {exc}")
            area, pieces, ev = 0.0, 0, self.goal.failed
        scored = _Scored(ev, area, pieces, links, art)
        self.memo[key] = scored
        if ev.acceptable and (self.best is None or ev.score > self.best.evaluation.score):
            self.best = scored
        if self.best_any is None or ev.fallback > self.best_any.evaluation.fallback:
            self.best_any = scored
        best = self.best_score()
        self.history.append(best)
        if self.progress is not None:
            fraction = min(len(self.history) / self.budget, 1.0)
            if self.progress(fraction, best) is False:
                self.stopped = True
                raise _Stop
        return scored

    def best_score(self) -> float:
        """The best acceptable score so far (0 before any)."""
        return 0.0 if self.best is None else self.best.evaluation.score

    def objective(self, x: npt.NDArray[np.float64]) -> float:
        """The negative merit of a parameter vector's design, for minimisation."""
        links, art = self.space.design(x)
        return 0.0 - self.evaluate(links, art).evaluation.merit  # 0.0 - 0.0 is +0.0


@dataclass(frozen=True)
class _Scored:
    """One evaluated design: the objective's evaluation, WF's area and pieces, the design."""

    evaluation: Evaluation
    area: float
    pieces: int
    links: tuple
    art: tuple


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
    fatol = POLISH_FATOL * max(abs(fz), 1.0)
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
                "xatol": POLISH_MIN_FRACTION,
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
    if isinstance(initial, str | bytes) or not isinstance(initial, Sequence | np.ndarray):
        raise ValueError(f"initial must be a sequence of designs (3 pairs each), got {initial!r}")
    out = []
    for d, design in enumerate(initial):
        if (
            isinstance(design, str | bytes)
            or not isinstance(design, Sequence | np.ndarray)
            or len(design) != N_JOINTS
        ):
            raise ValueError(f"initial[{d}] must be {N_JOINTS} pairs (lo, hi), got {design!r}")
        pairs = [
            validation.range_deg(p, f"initial[{d}][{k}] (joint {k + 1})")
            for k, p in enumerate(design)
        ]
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
    failures: Sequence[int] = JOINTS,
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
    objective: str | Objective = "WF",
    failure_probability: Sequence[float] | None = None,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> OptimizeResult:
    """Find artificial joint limits (and optionally link lengths) that maximise WF's area.

    A user-facing edge: every angle in and out is in **degrees** (radians
    only inside the engine).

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
    progress : callable(fraction, best_score), optional
        Called after every evaluation with the fraction of the evaluation
        budget used and the best acceptable score so far (WF's area for
        ``objective="WF"``), and once more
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
    objective : {"WF", "expected"} or Objective
        What to maximise: ``"WF"``, the exact area of WF (the default);
        ``"expected"``, the expected area that stays reachable after one
        joint of F fails, ``sum_i w_i area(W0 & W_i)``
        (:func:`ftws.tolerance.expected_area`), with ``w_i`` from
        ``failure_probability`` (or ``failure_rates`` and ``mission_time``)
        as in :func:`ftws.tolerance.failure_weights`, checked once. An
        :class:`ftws.objectives.Objective` is used as it is (the seam
        :func:`ftws.design_for_task` uses). ``connected`` applies to WF
        whatever the objective.
    failure_probability : sequence of 3 floats, optional
        ``p_i`` per joint, in ``[0, 1]``, for ``objective="expected"`` only.
    failure_rates : sequence of 3 floats, optional
        Instead of ``failure_probability``: failure rates per joint, with
        ``mission_time`` (``p_i = 1 - exp(-rate_i t)``).
    mission_time : float, optional
        Positive; goes with ``failure_rates``.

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
        ``popsize``, ``polish_evals`` out of range, a malformed ``initial``,
        an unknown ``objective``, ``"expected"`` without probabilities (or
        probabilities with ``"WF"``), or bad probabilities (negative, NaN,
        above 1, all zero over F, not one per joint: naming the field).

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
    >>> r = optimize((1, 2, 1), fixed=fixed, maxiter=0, popsize=2, polish_evals=0,
    ...              objective="expected", failure_probability=(0.5, 0.3, 0.2))
    >>> r.objective, r.score >= r.area  # WF lies in every W0 & W_i
    ('expected', True)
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
    phys, fails = normalise_physical(links, physical, failures)
    goal = make_objective(
        objective,
        fails,
        connected=bool(connected),
        failure_probability=failure_probability,
        failure_rates=failure_rates,
        mission_time=mission_time,
    )
    starts = _initial_designs(initial)
    link_tuple = (float(links[0]), float(links[1]), float(links[2]))  # checked above
    space = build_search_space(
        link_tuple,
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
            pre_space = build_search_space(
                link_tuple,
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
        goal,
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
                    **_de_seed_kwargs(int(seed)),
                )
                if polish_evals > 0:
                    _polish(evaluator.objective, pre.x, pre_space.bounds(), int(polish_evals))
                evaluator.space = space
                if evaluator.best is not None:
                    x0 = space.params(evaluator.best.links, evaluator.best.art)
            if starts and x0 is None and evaluator.best is not None:
                x0 = space.params(evaluator.best.links, evaluator.best.art)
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
                **_de_seed_kwargs(int(seed)),
            )
            if polish_evals > 0:
                # Start from the best acceptable design seen (DE's x is the same point
                # unless every design was unacceptable).
                _polish(evaluator.objective, de.x, box, int(polish_evals))
    except _Stop:
        pass
    if progress is not None and not evaluator.stopped:
        progress(1.0, evaluator.best_score())

    best, success = evaluator.best, True
    if best is None:
        assert evaluator.best_any is not None
        best, success = evaluator.best_any, False
    return OptimizeResult(
        design=Design.from_values(best.links, best.art, phys, fails),
        area=best.area,
        components=best.pieces,
        success=success,
        history=tuple(evaluator.history),
        evaluations=len(evaluator.history),
        seconds=time.perf_counter() - start,
        stopped=evaluator.stopped,
        engine_messages=tuple(evaluator.messages),
        objective=goal.name,
        score=best.evaluation.score,
        record=dict(best.evaluation.record),
    )
