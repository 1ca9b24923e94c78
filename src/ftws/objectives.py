"""What a design search maximises: the one seam between :func:`ftws.optimize` and its goals.

An :class:`Objective` looks at one design's :class:`~ftws.workspace.Workspace`
(one :func:`ftws.compute`) and returns an :class:`Evaluation`:

* ``score``: the objective's value, what a result reports (WF's area, the
  expected surviving area, a task's margin, ...);
* ``acceptable``: whether the design counts (WF in one piece, the task
  inside WF, ...); the search returns the acceptable design of highest score;
* ``merit``: what the search maximises, its value for unacceptable designs
  included (0 for them when only acceptable designs matter; a penalty that
  grows towards acceptability when the search must first find one);
* ``fallback``: how unacceptable designs rank when no design is acceptable
  (the result is then the best of them, with ``success=False``);
* ``record``: further numbers worth keeping for that design.

Its ``failed`` evaluation stands for a design the engine raises on.

:func:`make_objective` builds the two objectives of ``optimize(objective=...)``:
``"WF"`` (WF's exact area, today's default) and ``"expected"`` (the expected
area that survives one failure, ``sum_i w_i area(W0 & W_i)``, with the weights
of :func:`ftws.tolerance.failure_weights` checked once). The task objectives
of :func:`ftws.design_for_task` live in :mod:`ftws.taskdesign` on the same seam.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from .names import FAILURE_TOLERANT, JOINTS
from .probabilities import failure_weights
from .tolerance import intersection_region

if TYPE_CHECKING:
    from .workspace import Workspace

__all__ = [
    "OBJECTIVES",
    "Evaluation",
    "ExpectedArea",
    "Objective",
    "WFArea",
    "make_objective",
]

#: The objectives :func:`ftws.optimize` takes by name.
OBJECTIVES = ("WF", "expected")


@dataclass(frozen=True)
class Evaluation:
    """What an :class:`Objective` makes of one design (see the module docstring).

    Attributes
    ----------
    score : float
        The objective's value.
    acceptable : bool
    merit : float
        What the search maximises.
    fallback : tuple of float
        Rank among unacceptable designs (compared as a tuple, larger is better).
    record : mapping of str to float
        Further numbers kept for the design.
    """

    score: float
    acceptable: bool
    merit: float
    fallback: tuple[float, ...]
    record: Mapping[str, float] = field(default_factory=dict)


@runtime_checkable
class Objective(Protocol):
    """A goal of the design search: a name, a label and :meth:`evaluate`.

    ``name`` identifies it in results and files (``"WF"``, ``"expected"``,
    ``"margin"``, ``"area"``); ``label`` words its score for people (``"WF
    area"``). ``evaluate`` must be deterministic: the search caches it per
    design. An exception it raises counts the design as unacceptable.
    """

    @property
    def name(self) -> str:
        """The objective's name (``"WF"``, ``"expected"``, ``"margin"``, ``"area"``)."""
        ...

    @property
    def label(self) -> str:
        """What its score is, for people (``"WF"``, ``"expected area"``)."""
        ...

    def evaluate(self, ws: Workspace) -> Evaluation:
        """Score one design's workspace."""
        ...

    @property
    def failed(self) -> Evaluation:
        """The evaluation of a design the engine (or :meth:`evaluate`) fails on."""
        ...


#: A design the engine fails on, for the area objectives: as an empty WF, unacceptable.
_FAILED = Evaluation(score=0.0, acceptable=False, merit=0.0, fallback=(0.0,))


def _pieces_ok(ws: Workspace, connected: bool) -> tuple[float, int, bool]:
    area, pieces = ws.area(FAILURE_TOLERANT), ws.components(FAILURE_TOLERANT)
    return area, pieces, pieces <= 1 or not connected


@dataclass(frozen=True)
class WFArea:
    """Maximise WF's exact area; with ``connected``, only designs whose WF is one piece count.

    Examples
    --------
    >>> import ftws
    >>> e = WFArea().evaluate(ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)]))
    >>> round(e.score, 6), e.acceptable, e.merit == e.score
    (1.788092, True, True)
    """

    connected: bool = True
    name: str = "WF"
    label: str = "WF"

    @property
    def failed(self) -> Evaluation:
        """Score 0, unacceptable."""
        return _FAILED

    def evaluate(self, ws: Workspace) -> Evaluation:
        """Score: WF's area; merit 0 for an unacceptable design; fallback: the area."""
        area, pieces, ok = _pieces_ok(ws, self.connected)
        return Evaluation(
            score=area,
            acceptable=ok,
            merit=area if ok else 0.0,
            fallback=(area,),
            record={"WF": area, "pieces": float(pieces)},
        )


@dataclass(frozen=True)
class ExpectedArea:
    """Maximise the expected area that stays reachable after one joint of F fails.

    ``sum_i w_i area(W0 & W_i)`` (:func:`ftws.tolerance.expected_area`) with
    the weights ``w_i`` given here, already checked (build it with
    :func:`make_objective`). ``connected`` still asks WF to be one piece.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> e = ExpectedArea((0.0, 0.0, 1.0)).evaluate(ws)  # all weight on joint 3: W0 & W3 = WF
    >>> abs(e.score - ws.area("WF")) < 1e-12, e.record["WF"] == ws.area("WF")
    (True, True)
    """

    weights: tuple[float, float, float]
    connected: bool = True
    name: str = "expected"
    label: str = "expected area"

    @property
    def failed(self) -> Evaluation:
        """Score 0, unacceptable."""
        return _FAILED

    def evaluate(self, ws: Workspace) -> Evaluation:
        """Score: the expected surviving area; merit 0 for an unacceptable design."""
        area, pieces, ok = _pieces_ok(ws, self.connected)
        expected = float(
            sum(
                self.weights[j - 1] * intersection_region(ws, {j}).area
                for j in JOINTS
                if self.weights[j - 1] > 0
            )
        )
        return Evaluation(
            score=expected,
            acceptable=ok,
            merit=expected if ok else 0.0,
            fallback=(expected,),
            record={"WF": area, "pieces": float(pieces), "expected": expected},
        )


def make_objective(
    objective: object,
    failures: Sequence[int],
    *,
    connected: bool = True,
    failure_probability: Sequence[float] | None = None,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> Objective:
    """The objective of ``optimize(objective=...)``: a name of :data:`OBJECTIVES` or an Objective.

    Parameters
    ----------
    objective : str or Objective
        ``"WF"``: WF's area. ``"expected"``: the expected surviving area,
        which needs ``failure_probability`` (or ``failure_rates`` with
        ``mission_time``). An :class:`Objective` is used as it is.
    failures : sequence of int
        The failure set (checked), for the weights.
    connected : bool
        WF must be one piece for a design to count.
    failure_probability, failure_rates, mission_time
        As in :func:`ftws.tolerance.failure_weights`, which checks them.

    Raises
    ------
    ValueError
        An unknown name; probabilities with ``"WF"`` or an Objective;
        ``"expected"`` without them; bad probabilities (naming the field).

    Examples
    --------
    >>> make_objective("expected", (1, 2, 3), failure_probability=(0.5, 0.5, 0))
    ExpectedArea(weights=(0.5, 0.5, 0.0), connected=True, name='expected', label='expected area')
    >>> make_objective("expected", (1, 2, 3))
    Traceback (most recent call last):
    ...
    ValueError: objective='expected' needs failure_probability (p_i per joint) or failure_rates with mission_time
    >>> make_objective("area", (1, 2, 3))
    Traceback (most recent call last):
    ...
    ValueError: objective must be one of WF, expected (or an ftws.objectives.Objective), got 'area'
    """  # noqa: E501
    given = failure_probability is not None or failure_rates is not None
    if isinstance(objective, str) and objective == "expected":
        if not given:
            raise ValueError(
                "objective='expected' needs failure_probability (p_i per joint) or "
                "failure_rates with mission_time"
            )
        weights = failure_weights(
            failures,
            failure_probability,
            failure_rates=failure_rates,
            mission_time=mission_time,
        )
        return ExpectedArea(weights, connected=bool(connected))
    if given or mission_time is not None:
        raise ValueError(
            "failure_probability, failure_rates and mission_time go with "
            f"objective='expected', got objective={objective!r}"
        )
    if isinstance(objective, str) and objective == "WF":
        return WFArea(connected=bool(connected))
    if not isinstance(objective, str) and isinstance(objective, Objective):
        return objective
    raise ValueError(
        f"objective must be one of {', '.join(OBJECTIVES)} (or an ftws.objectives.Objective), "
        f"got {objective!r}"
    )
